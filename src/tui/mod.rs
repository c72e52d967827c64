//! The operator console (`agv console`, and `agv` alone): a terminal UI that embeds the whole
//! control stack on the simulated floor and draws the node graph with its Communication
//! Supervision states (thesis Figs. 4.5-4.10), the robots and their plans, and the supervisor
//! events; keys load missions, inject communication faults and step through replans.
//!
//! Elm-like: [`app::App`] is the state, [`action::Action`] the operator's intents,
//! [`app::update`] a pure function from one to the other, [`view::view`] draws and only draws,
//! and [`keymap`] is the one key table (the help screen and hints read it). The
//! [`engine::Engine`] owns the `World` and everything recorded about the run; [`shell`] joins
//! engine and UI with channels, the terminal and the wall clock. [`replay`] drives the same UI
//! from an `agv run --record` file, [`remote`] from a central in another process
//! (`agv console --attach`).

pub mod action;
pub mod app;
pub mod engine;
pub mod keymap;
pub mod log_view;
pub mod remote;
pub mod replay;
pub mod shell;
pub mod view;

pub use engine::{Engine, EngineCommand, Setup};
pub use shell::run_console;
