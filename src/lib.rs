//! agv-supervisor: the control stack of a fleet of automated guided vehicles that stays safe
//! when the radio fails, after the FEUP 2021 thesis "Multi AGV Communication Failure Tolerant
//! Industrial Supervisory System". See ARCHITECTURE.md for the map of modules.
//!
//! Pure core (no I/O, no clock, no randomness): [`geometry`], [`map`], [`mission`], [`plan`],
//! [`control`].
//! Edges: [`proto`] (wire formats), [`cli`] (files, terminal, clock).

pub mod central;
pub mod cli;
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
