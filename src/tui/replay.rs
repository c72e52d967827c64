//! `agv replay FILE.jsonl`: the console on a recording of `agv run --record`.

use super::engine::EngineCommand;
use super::shell::Driven;
use super::snapshot::{Snapshot, Speed};
use anyhow::{bail, Result};
use std::path::Path;

pub struct Replay {
    snapshot: Snapshot,
}

impl Replay {
    pub fn load(file: &Path) -> Result<Self> {
        bail!("{}: replay is not built yet", file.display())
    }
}

impl Driven for Replay {
    fn running(&self) -> bool {
        false
    }
    fn speed(&self) -> Speed {
        self.snapshot.speed
    }
    fn time_s(&self) -> f64 {
        self.snapshot.t_s
    }
    fn advance(&mut self, _ticks: u64) {}
    fn apply(&mut self, _command: EngineCommand) {}
    fn version(&self) -> u64 {
        0
    }
    fn snapshot(&mut self) -> Snapshot {
        self.snapshot.clone()
    }
}
