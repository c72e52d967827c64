//! Shared by the seeded randomised tests (`tests/safety.rs`, `tests/fault_safety.rs`): the
//! tests' own generator and the random missions, so both draw missions the same way and a
//! failing case replays from its seed alone.

// Each test crate compiles this module on its own and uses only part of it.
#![allow(dead_code)]

pub mod fleet;
pub mod tmux;

use agv_supervisor::geometry::Heading;
use agv_supervisor::map::{read_map, Map, StationId};
use agv_supervisor::mission::{
    Kinematics, Mission, PlannerConfig, RobotId, RobotTask, SupervisorConfig,
};
use std::path::{Path, PathBuf};

/// SplitMix64: the tests' own seeded generator, so a failing case replays from its number
/// whatever the `rand` crate does between versions.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `0..bound` (`bound` > 0).
    pub fn below(&mut self, bound: usize) -> usize {
        (self.next_u64() % bound as u64) as usize
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        // The top 53 bits give every double in [0, 1) a multiple of 2^-53 can hold.
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * unit
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.uniform(0.0, 1.0) < p
    }

    pub fn shuffle<T>(&mut self, items: &mut [T]) {
        for i in (1..items.len()).rev() {
            items.swap(i, self.below(i + 1));
        }
    }
}

pub fn map_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("maps")
        .join(name)
}

pub fn map(name: &str) -> Map {
    read_map(&map_path(name)).unwrap()
}

/// Robots start on distinct stations and rest on distinct stations; workstations are drawn from
/// the stations nobody rests on, so no workstation is another robot's rest station.
pub fn random_mission(map: &Map, rng: &mut Rng, max_robots: usize) -> Mission {
    let mut stations: Vec<StationId> = map.stations().keys().copied().collect();
    let robots = 2 + rng.below(max_robots - 1);
    rng.shuffle(&mut stations);
    let rests: Vec<StationId> = stations[..robots].to_vec();
    let pool: Vec<StationId> = stations[robots..].to_vec();
    rng.shuffle(&mut stations);
    let starts: Vec<StationId> = stations[..robots].to_vec();
    let tasks = (0..robots)
        .map(|i| {
            let workstations = (0..rng.below(3))
                .map(|_| pool[rng.below(pool.len())])
                .collect();
            RobotTask {
                id: RobotId(i as u32 + 1),
                start: map.station_node(starts[i]).unwrap(),
                start_station: Some(starts[i]),
                heading: Heading::new(2 * rng.below(4) as u8).unwrap(),
                workstations,
                rest: rests[i],
                rest_is_nearest: false,
            }
        })
        .collect();
    Mission {
        name: "random".into(),
        source: PathBuf::new(),
        map_path: PathBuf::new(),
        faults_path: None,
        supervisor: SupervisorConfig::default(),
        planner: PlannerConfig::default(),
        kinematics: Kinematics::default(),
        robots: tasks,
    }
}
