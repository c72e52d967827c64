//! `agv central`, `agv robot-control`, `agv sim-fleet`: the thesis's modules as processes on
//! UDP (thesis Fig. 3.1). Each prints what it counted as one JSON line when it stops.

use crate::net::central_node::CentralOptions;
use crate::net::config::{load_fleet_config, FleetConfig};
use crate::net::impair::Impairment;
use crate::net::shell;
use crate::net::sim_fleet_node::SimFleetOptions;
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// The mission: `--mission`, else the fleet file's.
fn mission_of(config: &FleetConfig, mission: Option<PathBuf>) -> Result<PathBuf> {
    match mission {
        Some(path) => Ok(path),
        None => config
            .mission
            .as_ref()
            .map(|m| config.resolve(m))
            .with_context(|| {
                format!(
                    "{}: no mission: give --mission or set `mission` in the file",
                    config.path.display()
                )
            }),
    }
}

fn print_json(value: &impl serde::Serialize) -> Result<()> {
    super::emit(&format!("{}\n", serde_json::to_string(value)?))
}

pub fn central(
    config: &Path,
    mission: Option<PathBuf>,
    exit_when_done: bool,
    fresh: bool,
) -> Result<()> {
    let config = load_fleet_config(config)?;
    let options = CentralOptions {
        mission: mission_of(&config, mission)?,
        exit_when_done,
        fresh,
    };
    let stats = shell::block_on(shell::run_central(config, options))??;
    print_json(&stats)
}

pub fn robot_control(config: &Path, mission: Option<PathBuf>) -> Result<()> {
    let config = load_fleet_config(config)?;
    let mission = mission_of(&config, mission)?;
    let stats = shell::block_on(shell::run_robot_control(config, &mission))??;
    print_json(&stats)
}

pub fn sim_fleet(
    config: &Path,
    mission: Option<PathBuf>,
    faults: Option<PathBuf>,
    seed: u64,
    radio: Impairment,
) -> Result<()> {
    let config = load_fleet_config(config)?;
    let options = SimFleetOptions {
        mission: mission_of(&config, mission)?,
        faults,
        seed,
        radio,
    };
    let stats = shell::block_on(shell::run_sim_fleet(config, options))??;
    print_json(&stats)
}
