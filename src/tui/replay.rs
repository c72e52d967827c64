//! `agv replay FILE.jsonl`: the console on a recording of `agv run --record` (its first run).
//! It shows what the central received and did, not the true bodies: each robot where its last
//! recorded localisation put it, the events up to the time shown, the locked nodes and the
//! faults as the Communication Supervision's events drew them, and the replans with the
//! command lists before and after each. Time plays at the chosen speed, `<` and `>` scrub
//! 5 s, `.` and `s` step; fault injection and replans need a live run and are refused.

use super::engine::EngineCommand;
use super::shell::Driven;
use crate::central::LOST_AFTER_S;
use crate::console::snapshot::{
    EventLine, Module, PlannedPath, ReplanRecord, RobotSnapshot, RobotStatus, Snapshot, Speed,
};
use crate::control::velocity::MotionState;
use crate::geometry::{Point, Pose};
use crate::map::{read_map, Map, NodeId, NodeIdx};
use crate::mission::RobotId;
use crate::sim::TICK_S;
use crate::supervise::communication::NodeState;
use anyhow::{bail, Context, Result};
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// `<` and `>` move this much recorded time.
pub const SCRUB_S: f64 = 5.0;

struct Line {
    t_s: f64,
    value: Value,
}

pub struct Replay {
    map: Arc<Map>,
    path: PathBuf,
    seed: u64,
    lines: Vec<Line>,
    robots: Vec<RobotId>,
    t_s: f64,
    end_s: f64,
    paused: bool,
    speed: Speed,
    message: Option<String>,
    version: u64,
}

impl Replay {
    /// Reads a recording; the map is the shop floor unless `map` names another.
    pub fn load(file: &Path, map: Option<&Path>) -> Result<Self> {
        let default_map = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/shopfloor.xml");
        let map_path = map.map_or(default_map, Path::to_path_buf);
        let map = read_map(&map_path)?;
        let text =
            std::fs::read_to_string(file).with_context(|| format!("reading {}", file.display()))?;
        let mut lines = Vec::new();
        let mut seed = None;
        for (i, raw) in text.lines().enumerate() {
            if raw.trim().is_empty() {
                continue;
            }
            let value: Value = serde_json::from_str(raw)
                .with_context(|| format!("{}:{}: not a JSON line", file.display(), i + 1))?;
            let line_seed = value["seed"].as_u64();
            // Only the first run of a multi-run recording.
            if seed.is_none() {
                seed = line_seed;
            } else if line_seed != seed {
                break;
            }
            let t_s = value["t_s"].as_f64().unwrap_or(0.0);
            lines.push(Line { t_s, value });
        }
        if lines.is_empty() {
            bail!("{}: no recorded events", file.display());
        }
        let robots: BTreeSet<u32> = lines
            .iter()
            .filter(|l| l.value["event"] == "localisation")
            .filter_map(|l| l.value["robot"].as_u64().map(|r| r as u32))
            .collect();
        let end_s = lines.iter().map(|l| l.t_s).fold(0.0, f64::max);
        Ok(Self {
            map: Arc::new(map),
            path: file.to_path_buf(),
            seed: seed.unwrap_or(0),
            lines,
            robots: robots.into_iter().map(RobotId).collect(),
            t_s: 0.0,
            end_s,
            paused: true,
            speed: Speed::Factor(1.0),
            message: None,
            version: 0,
        })
    }

    fn seek(&mut self, t_s: f64) {
        self.t_s = t_s.clamp(0.0, self.end_s);
        self.version += 1;
    }

    fn upto(&self) -> impl Iterator<Item = &Line> {
        let t = self.t_s;
        self.lines.iter().take_while(move |l| l.t_s <= t + 1e-9)
    }

    fn ids(&self, value: &Value) -> Vec<NodeIdx> {
        value
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|v| v.as_u64())
                    .filter_map(|id| self.map.index_of(NodeId(id as u32)))
                    .collect()
            })
            .unwrap_or_default()
    }

    /// A recorded command list as the nodes it visits.
    fn list_nodes(&self, value: &Value) -> Vec<NodeIdx> {
        let mut nodes: Vec<NodeIdx> = Vec::new();
        for step in value["steps"].as_array().into_iter().flatten() {
            let (Some(x), Some(y)) = (step[1].as_f64(), step[2].as_f64()) else {
                continue;
            };
            let n = self.map.nearest_node(Point::new(x, y));
            if nodes.last() != Some(&n) {
                nodes.push(n);
            }
        }
        nodes
    }
}

fn module_of(event: &str) -> Module {
    match event {
        "replanned" | "replan_failed" => Module::Planner,
        "recovery" | "recovery_impossible" | "rest_reassigned" => Module::Recovery,
        "step_done" | "goal_reached" | "mission_done" => Module::Mission,
        "zone_entered" | "zone_left" | "contact" => Module::Sim,
        _ => Module::Communication,
    }
}

/// A recorded line in words: its event name and its fields.
fn describe(value: &Value) -> String {
    let mut fields = Vec::new();
    if let Some(map) = value.as_object() {
        for (k, v) in map {
            if !matches!(k.as_str(), "seed" | "t_s" | "event") {
                fields.push(format!("{k} {v}"));
            }
        }
    }
    format!(
        "{}: {}",
        value["event"].as_str().unwrap_or("?"),
        fields.join(", ")
    )
}

impl Driven for Replay {
    fn running(&self) -> bool {
        !self.paused && self.t_s < self.end_s
    }
    fn speed(&self) -> Speed {
        self.speed
    }
    fn time_s(&self) -> f64 {
        self.t_s
    }
    fn advance(&mut self, ticks: u64) {
        let t = self.t_s + ticks as f64 * TICK_S;
        self.seek(t);
        if self.t_s >= self.end_s {
            self.paused = true;
        }
    }
    fn apply(&mut self, command: EngineCommand) {
        self.message = None;
        self.version += 1;
        match command {
            EngineCommand::TogglePause => self.paused = !self.paused,
            EngineCommand::SetSpeed(speed) => self.speed = speed,
            EngineCommand::Scrub { by_s } => {
                self.paused = true;
                self.seek(self.t_s + by_s);
            }
            EngineCommand::StepCycle => {
                self.paused = true;
                self.seek(self.t_s + 0.08);
            }
            EngineCommand::StepToNextPlanStep => {
                self.paused = true;
                let next = self
                    .lines
                    .iter()
                    .find(|l| l.t_s > self.t_s + 1e-9 && l.value["event"] == "step_done")
                    .map(|l| l.t_s);
                match next {
                    Some(t) => self.seek(t),
                    None => self.message = Some("no later step in the recording".into()),
                }
            }
            EngineCommand::Restart => self.seek(0.0),
            _ => self.message = Some("a replay shows a recorded run: that needs a live one".into()),
        }
    }
    fn version(&self) -> u64 {
        self.version
    }
    fn snapshot(&mut self) -> Snapshot {
        let map = Arc::clone(&self.map);
        let n = map.node_count();
        let mut poses: BTreeMap<RobotId, (f64, Pose)> = BTreeMap::new();
        let mut lists: BTreeMap<RobotId, Vec<NodeIdx>> = BTreeMap::new();
        let mut states = vec![NodeState::NotMapped; n];
        let mut faults: BTreeMap<u64, BTreeSet<NodeIdx>> = BTreeMap::new();
        let mut entries: BTreeSet<NodeIdx> = BTreeSet::new();
        let mut locked = Vec::new();
        let mut events = Vec::new();
        let mut history: Vec<Arc<ReplanRecord>> = Vec::new();
        let mut collisions = 0;
        for line in self.upto() {
            let v = &line.value;
            let event = v["event"].as_str().unwrap_or("");
            let robot = RobotId(v["robot"].as_u64().unwrap_or(0) as u32);
            let fault = v["fault"].as_u64().unwrap_or(0);
            match event {
                "localisation" => {
                    let theta = v["theta_deg"].as_f64().unwrap_or(0.0).to_radians();
                    let pose = Pose::new(
                        v["x_m"].as_f64().unwrap_or(0.0),
                        v["y_m"].as_f64().unwrap_or(0.0),
                        theta,
                    );
                    poses.insert(robot, (line.t_s, pose));
                    states[map.nearest_node(pose.position()).index()] = NodeState::Unfaulted;
                    continue;
                }
                "command" => {
                    let nodes = self.list_nodes(v);
                    lists.insert(robot, nodes);
                    continue;
                }
                "fault_detected" | "fault_extended" | "fault_merged" | "fault_recovery_path" => {
                    let set = faults.entry(fault).or_default();
                    set.extend(self.ids(&v["nodes"]));
                    set.extend(self.ids(&v["added"]));
                    entries.extend(self.ids(&v["entry_exit"]));
                }
                "fault_corrected" => {
                    if let Some(set) = faults.get_mut(&fault) {
                        for node in self.ids(&v["removed"]) {
                            set.remove(&node);
                        }
                    }
                }
                "fault_removed" => {
                    faults.remove(&fault);
                }
                "locks" => locked = self.ids(&v["nodes"]),
                "contact" => collisions += 1,
                "replanned" => {
                    let cause = v["cause"].to_string();
                    let record = ReplanRecord {
                        number: history.len() as u32 + 1,
                        t_s: line.t_s,
                        module: Module::Planner,
                        cause,
                        before: lists
                            .iter()
                            .map(|(&robot, nodes)| PlannedPath {
                                robot,
                                nodes: nodes.clone(),
                            })
                            .collect(),
                        after: Vec::new(),
                        changed: Vec::new(),
                        poses: poses.iter().map(|(&id, &(_, p))| (id, p)).collect(),
                        node_states: states.clone(),
                        locked: locked.clone(),
                    };
                    history.push(Arc::new(record));
                }
                "step_done" => continue,
                _ => {}
            }
            events.push(EventLine::new(line.t_s, module_of(event), describe(v)));
        }
        // Each replan's "after": the first list each robot got once it was made.
        for record in &mut history {
            let mut after = Vec::new();
            for &robot in &self.robots {
                let list = self.lines.iter().find(|l| {
                    l.t_s >= record.t_s
                        && l.value["event"] == "command"
                        && l.value["robot"].as_u64() == Some(u64::from(robot.0))
                });
                if let Some(line) = list {
                    after.push(PlannedPath {
                        robot,
                        nodes: self.list_nodes(&line.value),
                    });
                }
            }
            let r = Arc::make_mut(record);
            r.changed = after
                .iter()
                .filter(|a| r.before.iter().find(|b| b.robot == a.robot) != Some(a))
                .map(|a| a.robot)
                .collect();
            r.after = after;
        }
        for set in faults.values() {
            for node in set {
                states[node.index()] = NodeState::Faulted;
            }
        }
        for node in entries {
            if faults.values().any(|s| !s.is_empty()) {
                states[node.index()] = NodeState::EntryExit;
            }
        }
        let robots = self
            .robots
            .iter()
            .map(|&id| {
                let (seen_s, pose) = poses
                    .get(&id)
                    .copied()
                    .unwrap_or((0.0, Pose::new(0.0, 0.0, 0.0)));
                let path = lists.get(&id).cloned().unwrap_or_default();
                RobotSnapshot {
                    id,
                    status: if self.t_s - seen_s > LOST_AFTER_S {
                        RobotStatus::Lost
                    } else {
                        RobotStatus::Online
                    },
                    done: false,
                    step: 0,
                    steps: path.len(),
                    node: map.nearest_node(pose.position()),
                    next_goal: None,
                    goals: Vec::new(),
                    motion: MotionState::Stop,
                    wheel_left_mps: 0.0,
                    wheel_right_mps: 0.0,
                    pose,
                    last_seen_pose: pose,
                    held: false,
                    path,
                    packet: String::new(),
                    association: None,
                    seen_s,
                    recovery_deadline_s: None,
                    offline_since_s: None,
                }
            })
            .collect();
        Snapshot {
            map,
            mission_name: format!("replay {}", self.path.display()),
            mission_path: self.path.clone(),
            seed: self.seed,
            t_s: self.t_s,
            paused: self.paused,
            speed: self.speed,
            over: self.t_s >= self.end_s,
            break_on_replan: false,
            robots,
            node_states: states,
            locked,
            zones: Vec::new(),
            events: events.into(),
            alarms: Arc::new(Vec::new()),
            replans: history.len() as u32,
            history: Arc::new(history),
            collisions,
            message: self.message.clone(),
            replay: true,
            attached: false,
        }
    }
}
