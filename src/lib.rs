//! agv-supervisor: the control stack of a fleet of automated guided vehicles that stays safe
//! when the radio fails, after the FEUP 2021 thesis "Multi AGV Communication Failure Tolerant
//! Industrial Supervisory System". See ARCHITECTURE.md for the map of modules.
//!
//! Pure core (no I/O, no clock, no randomness): [`geometry`], [`map`], [`mission`], [`plan`],
//! [`supervise`], [`control`], [`central`]; [`sim`] draws seeded randomness only.
//! The console model below both console shells: [`console`].
//! Edges: [`proto`] (wire formats), [`net`] (processes on UDP), [`tui`] (the terminal UI),
//! [`vision`] (the camera), [`cli`] (files, terminal, clock). ARCHITECTURE.md states which
//! module may use which, and `tests/tidy.rs` checks it.

pub mod central;
pub mod cli;
pub mod console;
pub mod control;
pub mod geometry;
pub mod map;
pub mod mission;
pub mod net;
pub mod plan;
pub mod proto;
pub mod sim;
pub mod soak;
pub mod supervise;
pub mod toml_position;
pub mod tui;
pub mod vision;
