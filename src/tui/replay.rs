//! `agv replay FILE.jsonl`: the console on a recording of `agv run --record` (one run of it,
//! read through `console::record`, on the map its header names).
//! It shows what the central received and did, not the true bodies: each robot where its last
//! recorded localisation put it, the events up to the time shown, the locked nodes and the
//! faults as the Communication Supervision's events drew them, and the replans with the
//! command lists before and after each. Time plays at the chosen speed, `<` and `>` scrub
//! 5 s, `.` and `s` step; fault injection and replans need a live run and are refused.

use super::engine::EngineCommand;
use super::shell::Driven;
use crate::central::LOST_AFTER_S;
use crate::console::alarms::{Alarm, AlarmKind};
use crate::console::log::{EventLog, Severity};
use crate::console::record::{
    map_candidates, read_record, sha256_hex, CentralLine, Command, Line, Typed,
};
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
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// `<` and `>` move this much recorded time.
pub const SCRUB_S: f64 = 5.0;

pub struct Replay {
    map: Arc<Map>,
    path: PathBuf,
    seed: u64,
    /// The mission as the header names it, and which run of the file this is.
    title: String,
    lines: Vec<Line>,
    robots: Vec<RobotId>,
    t_s: f64,
    end_s: f64,
    paused: bool,
    speed: Speed,
    message: Option<String>,
    /// Said once, when the recording opens: its header, or why there is none.
    notice: String,
    version: u64,
}

impl Replay {
    /// Reads run `run` (1-based; the first if `None`) of a recording. The map is `map` if
    /// given, else the one its header names (checked against the header's SHA-256); a
    /// recording without a header (version 1) is drawn on the shop floor.
    pub fn load(file: &Path, map: Option<&Path>, run: Option<u32>) -> Result<Self> {
        let text =
            std::fs::read_to_string(file).with_context(|| format!("reading {}", file.display()))?;
        let runs = read_record(&text).map_err(|e| anyhow::anyhow!("{}: {e}", file.display()))?;
        let index = run.unwrap_or(1);
        let Some(chosen) = index
            .checked_sub(1)
            .and_then(|i| runs.get(i as usize))
            .cloned()
        else {
            bail!(
                "{}: no run {index}: the recording has runs 1 to {}",
                file.display(),
                runs.len()
            );
        };
        let others = if runs.len() > 1 {
            format!(
                "; run {index} of {} (agv replay FILE --run N opens another)",
                runs.len()
            )
        } else {
            String::new()
        };
        let (map_path, notice, title) = match (&chosen.header, map) {
            (_, Some(path)) => (
                path.to_path_buf(),
                format!("map {} as given with --map{others}", path.display()),
                format!("replay {}", file.display()),
            ),
            (Some(header), None) => {
                let candidates = map_candidates(header, file);
                let Some(found) = candidates.iter().find(|p| p.exists()).cloned() else {
                    bail!(
                        "{}: the recorded map {} is not found (looked at {}); --map PATH names it",
                        file.display(),
                        header.map,
                        candidates
                            .iter()
                            .map(|p| p.display().to_string())
                            .collect::<Vec<_>>()
                            .join(", ")
                    );
                };
                let (hash, short) = match std::fs::read(&found).map(|b| sha256_hex(&b)) {
                    Ok(h) if h == header.map_sha256 => {
                        ("its SHA-256 matches".to_string(), "map as recorded")
                    }
                    Ok(_) => (
                        "CHANGED since the recording (SHA-256 differs)".to_string(),
                        "MAP CHANGED since",
                    ),
                    Err(e) => (format!("not readable: {e}"), "map unreadable"),
                };
                (
                    found.clone(),
                    format!(
                        "recording v{} by agv {}: {}, seed {}, map {} ({hash}){others}",
                        header.version,
                        header.agv,
                        header.mission_name,
                        header.seed,
                        found.display()
                    ),
                    format!(
                        "replay {} run {}/{} ({short})",
                        header.mission_name, header.run, header.runs
                    ),
                )
            }
            (None, None) => (
                Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/shopfloor.xml"),
                format!("a version 1 recording (no header): drawn on the shop floor{others}"),
                format!("replay {}", file.display()),
            ),
        };
        let map = read_map(&map_path)?;
        let robots: BTreeSet<u32> = chosen
            .lines
            .iter()
            .filter_map(|l| match l {
                Line::Typed(Typed::Localisation(l)) => Some(l.robot),
                _ => None,
            })
            .collect();
        let end_s = chosen.lines.iter().map(Line::t_s).fold(0.0, f64::max);
        Ok(Self {
            map: Arc::new(map),
            path: file.to_path_buf(),
            seed: chosen.seed,
            title,
            lines: chosen.lines,
            robots: robots.into_iter().map(RobotId).collect(),
            t_s: 0.0,
            end_s,
            paused: true,
            speed: Speed::Factor(1.0),
            message: Some(notice.clone()),
            notice,
            version: 0,
        })
    }

    /// What the recording's header said (or why it had none).
    pub fn notice(&self) -> &str {
        &self.notice
    }

    fn seek(&mut self, t_s: f64) {
        self.t_s = t_s.clamp(0.0, self.end_s);
        self.version += 1;
    }

    fn upto(&self) -> impl Iterator<Item = &Line> {
        let t = self.t_s;
        self.lines.iter().take_while(move |l| l.t_s() <= t + 1e-9)
    }

    fn ids(&self, ids: &[u32]) -> Vec<NodeIdx> {
        ids.iter()
            .filter_map(|&id| self.map.index_of(NodeId(id)))
            .collect()
    }

    /// A recorded command list as the nodes it visits.
    fn list_nodes(&self, command: &Command) -> Vec<NodeIdx> {
        let mut nodes: Vec<NodeIdx> = Vec::new();
        for &(_, x, y, _) in &command.steps {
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
        _ => Module::Communication,
    }
}

/// A version 1 line in words: its event name and its fields.
fn describe(line: &CentralLine) -> String {
    let fields: Vec<String> = line
        .fields
        .iter()
        .map(|(k, v)| format!("{k} {v}"))
        .collect();
    format!("{}: {}", line.event, fields.join(", "))
}

/// The cause in a replan's words: `replanned (R1 lost): ...` -> `R1 lost`.
fn cause_of(text: &str) -> Option<&str> {
    let rest = text.strip_prefix("replanned (")?;
    rest.rfind("): ").map(|end| &rest[..end])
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
                    .find(|l| {
                        l.t_s() > self.t_s + 1e-9
                            && matches!(l, Line::Central(c) if c.event == "step_done")
                    })
                    .map(Line::t_s);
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
        let mut steps: BTreeMap<RobotId, (usize, usize)> = BTreeMap::new();
        let mut done: BTreeSet<RobotId> = BTreeSet::new();
        let mut states = vec![NodeState::NotMapped; n];
        let mut faults: BTreeMap<u64, BTreeSet<NodeIdx>> = BTreeMap::new();
        let mut entries: BTreeSet<NodeIdx> = BTreeSet::new();
        let mut locked = Vec::new();
        let mut events = EventLog::new();
        let mut alarms = Vec::new();
        let mut history: Vec<Arc<ReplanRecord>> = Vec::new();
        let mut collisions = 0;
        for line in self.upto() {
            let central = match line {
                Line::Typed(Typed::Localisation(l)) => {
                    let pose = l.pose();
                    poses.insert(RobotId(l.robot), (l.t_s, pose));
                    states[map.nearest_node(pose.position()).index()] = NodeState::Unfaulted;
                    continue;
                }
                Line::Typed(Typed::Command(c)) => {
                    let robot = RobotId(c.robot);
                    lists.insert(robot, self.list_nodes(c));
                    // As the live console counts: step k + 1 of the plan's steps.
                    let first = c.steps.first().map_or(0, |s| s.0 as usize);
                    let entry = steps.entry(robot).or_insert((first + 1, 0));
                    entry.1 = c.steps.last().map_or(entry.1, |s| s.0 as usize + 1);
                    continue;
                }
                Line::Typed(Typed::Contact(c)) => {
                    collisions += 1;
                    events.push(
                        EventLine::new(c.t_s, Module::Sim, "two robots touched".into())
                            .with_severity(Severity::Alarm),
                    );
                    continue;
                }
                Line::Typed(Typed::ZoneEntered(z) | Typed::ZoneLeft(z)) => {
                    let verb = if matches!(line, Line::Typed(Typed::ZoneEntered(_))) {
                        "entered"
                    } else {
                        "left"
                    };
                    events.push(EventLine::new(
                        z.t_s,
                        Module::Sim,
                        format!("R{} {verb} zone {}", z.robot, z.zone),
                    ));
                    continue;
                }
                Line::Typed(Typed::AlarmRaised(a)) => {
                    let kind = AlarmKind::from_name(&a.kind).unwrap_or(AlarmKind::Stuck);
                    events.push(
                        EventLine::new(
                            a.t_s,
                            Module::Operator,
                            format!("ALARM #{} {}", a.number, a.text),
                        )
                        .with_severity(Severity::Alarm),
                    );
                    alarms.push(Alarm {
                        number: a.number,
                        t_s: a.t_s,
                        kind,
                        robot: a.robot.map(RobotId),
                        text: a.text.clone(),
                        acknowledged_s: None,
                    });
                    continue;
                }
                Line::Typed(Typed::Header(_)) => continue,
                Line::Central(c) => c,
            };
            let robot = RobotId(central.u64("robot").unwrap_or(0) as u32);
            let fault = central.u64("fault").unwrap_or(0);
            match central.event.as_str() {
                "fault_detected" | "fault_extended" | "fault_merged" | "fault_recovery_path" => {
                    let set = faults.entry(fault).or_default();
                    set.extend(self.ids(&central.ids("nodes")));
                    set.extend(self.ids(&central.ids("added")));
                    entries.extend(self.ids(&central.ids("entry_exit")));
                }
                "fault_corrected" => {
                    if let Some(set) = faults.get_mut(&fault) {
                        for node in self.ids(&central.ids("removed")) {
                            set.remove(&node);
                        }
                    }
                }
                "fault_removed" => {
                    faults.remove(&fault);
                }
                "locks" => locked = self.ids(&central.ids("nodes")),
                "mission_done" => {
                    done.insert(robot);
                }
                "step_done" => {
                    if let (Some(k), Some(entry)) = (central.u64("k"), steps.get_mut(&robot)) {
                        entry.0 = k as usize + 2;
                    }
                    continue;
                }
                _ => {}
            }
            let mut event = central.words.clone().unwrap_or_else(|| {
                EventLine::new(central.t_s, module_of(&central.event), describe(central))
            });
            if central.event == "replanned" {
                let initial = central
                    .fields
                    .get("cause")
                    .and_then(|c| c.get("kind"))
                    .is_some_and(|k| k == "initial");
                if !initial {
                    let number = history.len() as u32 + 1;
                    let cause =
                        cause_of(&event.text).map_or_else(|| describe(central), str::to_string);
                    if let Some(rest) = event.text.strip_prefix("replanned") {
                        event.text = format!("replan #{number}{rest}");
                    }
                    history.push(Arc::new(ReplanRecord {
                        number,
                        t_s: central.t_s,
                        module: event.module,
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
                    }));
                }
            }
            events.push(event);
        }
        // Each replan's "after": the first list each robot got once it was made.
        for record in &mut history {
            let mut after = Vec::new();
            for &robot in &self.robots {
                let list = self.lines.iter().find_map(|l| match l {
                    Line::Typed(Typed::Command(c)) if c.t_s >= record.t_s && c.robot == robot.0 => {
                        Some(c)
                    }
                    _ => None,
                });
                if let Some(command) = list {
                    after.push(PlannedPath {
                        robot,
                        nodes: self.list_nodes(command),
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
                let (step, last) = steps.get(&id).copied().unwrap_or((0, 0));
                RobotSnapshot {
                    id,
                    status: if self.t_s - seen_s > LOST_AFTER_S {
                        RobotStatus::Lost
                    } else {
                        RobotStatus::Online
                    },
                    done: done.contains(&id),
                    step: step.min(last),
                    steps: last,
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
            mission_name: self.title.clone(),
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
            events,
            alarms: Arc::new(alarms),
            replans: history.len() as u32,
            history: Arc::new(history),
            collisions,
            message: self.message.clone(),
            replay: true,
            attached: false,
            robot_side: false,
            stale: None,
        }
    }
}
