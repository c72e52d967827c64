//! Shared by the seeded randomised tests (`tests/safety.rs`, `tests/fault_safety.rs`): the
//! tests' own generator and the random missions, so both draw missions the same way and a
//! failing case replays from its seed alone.

// Each test crate compiles this module on its own and uses only part of it.
#![allow(dead_code)]

pub mod fleet;
pub mod tmux;

use agv_supervisor::map::{read_map, Map};
use std::path::{Path, PathBuf};

/// The campaign's seeded generator and random missions (`agv soak`), shared with the tests so
/// a failing case replays from its seed alone.
#[allow(unused_imports)]
pub use agv_supervisor::soak::{random_mission, Rng};

pub fn map_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("maps")
        .join(name)
}

pub fn map(name: &str) -> Map {
    read_map(&map_path(name)).unwrap()
}
