//! `agv console` (and `agv` alone), `agv console --attach` and `agv replay`: find the files
//! or the central, build the engine, hand the terminal to the console.

use crate::console::snapshot::Speed;
use crate::tui::remote::RemoteEngine;
use crate::tui::replay::Replay;
use crate::tui::{run_console, Engine, Setup};
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// How long `--attach` waits for the central's first state.
const ATTACH_WITHIN: Duration = Duration::from_secs(5);

/// The default mission: Test A (thesis Table 4.1) beside the working directory, as in a clone
/// of the repository, or else where this binary was built from.
fn default_mission() -> PathBuf {
    let here = Path::new("missions/test-a.toml");
    if here.exists() {
        here.to_path_buf()
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/test-a.toml")
    }
}

pub fn console(
    mission: Option<PathBuf>,
    faults: Option<PathBuf>,
    seed: u64,
    speed: Speed,
    paused: bool,
) -> Result<()> {
    let setup = Setup {
        mission: mission.unwrap_or_else(default_mission),
        faults,
        seed,
        speed,
        paused,
    };
    // Loaded before the terminal is taken, so a bad file is reported on a normal screen.
    let engine = Engine::new(&setup)?;
    run_console(engine)
}

/// `agv console --attach ADDR [--key-file FILE]`: the console on `agv central` in another
/// process.
pub fn attach(address: &str, key_file: Option<&Path>) -> Result<()> {
    let key = match key_file {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading the console key {}", path.display()))?;
            Some(
                crate::proto::auth::AuthKey::from_hex(text.trim())
                    .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?,
            )
        }
        None => None,
    };
    // Connected before the terminal is taken, so a wrong address is reported on a normal screen.
    let remote = RemoteEngine::attach(address, key, ATTACH_WITHIN)?;
    run_console(remote)
}

pub fn replay(file: &Path, map: Option<&Path>, run: Option<u32>) -> Result<()> {
    let replay = Replay::load(file, map, run)?;
    run_console(replay)
}
