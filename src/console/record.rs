//! The `agv run --record` file, with one owner: this module writes it (`RecordWriter`, for
//! `agv run`) and reads it (`read_record`, for `agv replay`). JSON lines, each with the run's
//! `seed`, the simulated time `t_s` and its `event`. Each run opens with a versioned `header`
//! naming the map file and its SHA-256, the mission and the seed, so a replay draws the map
//! the run had, and says so when the file has changed since. The central's events carry
//! their fields (node ids) and the console's words for them (`module`, `severity`, `text`), so
//! a replay reads as the live console did.

use super::alarms::Alarm;
use super::log::Severity;
use super::snapshot::{EventLine, Module};
use crate::central::{Central, CentralEvent, ReplanCause};
use crate::control::CommandList;
use crate::geometry::Pose;
use crate::map::{Map, NodeIdx};
use crate::mission::RobotId;
use crate::supervise::communication::CommEvent;
use crate::supervise::planning::Trigger;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use sha2::{Digest, Sha256};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// The header's `format`.
pub const RECORD_FORMAT: &str = "agv-record";
/// Version 2: the header, the console's words on the central's events, `alarm_raised`. A file
/// without a header is read as version 1 (the shop floor, no words).
pub const RECORD_VERSION: u32 = 2;

/// The first line of each run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Header {
    pub seed: u64,
    pub t_s: f64,
    pub format: String,
    pub version: u32,
    /// The `agv` that wrote it.
    pub agv: String,
    /// The mission file and its name.
    pub mission: String,
    pub mission_name: String,
    /// The map file as the mission resolved it, its name and the SHA-256 of its bytes.
    pub map: String,
    pub map_name: String,
    pub map_sha256: String,
    /// This run (1-based) of how many in the file.
    pub run: u32,
    pub runs: u32,
}

impl Header {
    /// The header of run `run` of `runs`, seed `seed`, of `mission` on the map file
    /// `map_path` whose bytes hash to `map_sha256` (`sha256_hex`; the shell reads the file).
    pub fn new(
        mission: &crate::mission::Mission,
        map: &Map,
        map_path: &Path,
        map_sha256: String,
        seed: u64,
        (run, runs): (u32, u32),
    ) -> Self {
        Self {
            seed,
            t_s: 0.0,
            format: RECORD_FORMAT.into(),
            version: RECORD_VERSION,
            agv: env!("CARGO_PKG_VERSION").into(),
            mission: mission.source.display().to_string(),
            mission_name: mission.name.clone(),
            map: map_path.display().to_string(),
            map_name: map.name.clone(),
            map_sha256,
            run,
            runs,
        }
    }
}

/// The SHA-256 of a file's bytes, as lowercase hex (the header's `map_sha256`).
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Localisation {
    pub seed: u64,
    pub t_s: f64,
    pub robot: u32,
    pub x_m: f64,
    pub y_m: f64,
    pub theta_deg: f64,
}

impl Localisation {
    pub fn pose(&self) -> Pose {
        Pose::new(self.x_m, self.y_m, self.theta_deg.to_radians())
    }
}

/// A command list as sent: each step `[k, x_m, y_m, compass D]` (thesis Fig. 3.10).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Command {
    pub seed: u64,
    pub t_s: f64,
    pub robot: u32,
    pub steps: Vec<(u32, f64, f64, u8)>,
    pub at_destination: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyPose {
    pub robot: u32,
    pub x_m: f64,
    pub y_m: f64,
    pub theta_deg: f64,
}

/// Two bodies touched: their true poses.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    pub seed: u64,
    pub t_s: f64,
    pub robots: Vec<Option<BodyPose>>,
}

/// A robot's body centre entered or left a fault zone (ground truth).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ZoneChange {
    pub seed: u64,
    pub t_s: f64,
    pub robot: u32,
    pub zone: String,
    pub zone_index: usize,
}

/// An alarm the run raised (`console::alarms`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AlarmRaised {
    pub seed: u64,
    pub t_s: f64,
    pub number: u32,
    pub kind: String,
    pub robot: Option<u32>,
    pub text: String,
}

/// The lines this module types field by field.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum Typed {
    Header(Header),
    Localisation(Localisation),
    Command(Command),
    Contact(Contact),
    ZoneEntered(ZoneChange),
    ZoneLeft(ZoneChange),
    AlarmRaised(AlarmRaised),
}

/// One of the central's events: its name, the console's words for it (absent in version 1)
/// and its fields (node ids), as `central_event_value` writes them.
#[derive(Clone, Debug, PartialEq)]
pub struct CentralLine {
    pub seed: u64,
    pub t_s: f64,
    pub event: String,
    pub words: Option<EventLine>,
    pub fields: serde_json::Map<String, Value>,
}

impl CentralLine {
    pub fn u64(&self, key: &str) -> Option<u64> {
        self.fields.get(key).and_then(Value::as_u64)
    }

    /// A list of node ids (or robot ids) under `key`; empty if absent.
    pub fn ids(&self, key: &str) -> Vec<u32> {
        self.fields
            .get(key)
            .and_then(Value::as_array)
            .map(|a| {
                a.iter()
                    .filter_map(Value::as_u64)
                    .map(|v| v as u32)
                    .collect()
            })
            .unwrap_or_default()
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Line {
    Typed(Typed),
    Central(CentralLine),
}

impl Line {
    pub fn t_s(&self) -> f64 {
        match self {
            Line::Typed(t) => match t {
                Typed::Header(h) => h.t_s,
                Typed::Localisation(l) => l.t_s,
                Typed::Command(c) => c.t_s,
                Typed::Contact(c) => c.t_s,
                Typed::ZoneEntered(z) | Typed::ZoneLeft(z) => z.t_s,
                Typed::AlarmRaised(a) => a.t_s,
            },
            Line::Central(c) => c.t_s,
        }
    }
}

/// One run of a record file: its header (none in version 1) and its lines after it.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordRun {
    pub header: Option<Header>,
    pub seed: u64,
    pub lines: Vec<Line>,
}

/// Reads a record's text into its runs. An error names the line and what was wrong.
pub fn read_record(text: &str) -> Result<Vec<RecordRun>, String> {
    let mut runs: Vec<RecordRun> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        if raw.trim().is_empty() {
            continue;
        }
        let at = |what: String| format!("line {}: {what}", i + 1);
        let value: Value =
            serde_json::from_str(raw).map_err(|e| at(format!("not a JSON line: {e}")))?;
        let line = parse_line(value).map_err(at)?;
        let seed = match &line {
            Line::Typed(Typed::Header(h)) => {
                runs.push(RecordRun {
                    header: Some(h.clone()),
                    seed: h.seed,
                    lines: Vec::new(),
                });
                continue;
            }
            Line::Typed(Typed::Localisation(l)) => l.seed,
            Line::Typed(Typed::Command(c)) => c.seed,
            Line::Typed(Typed::Contact(c)) => c.seed,
            Line::Typed(Typed::ZoneEntered(z) | Typed::ZoneLeft(z)) => z.seed,
            Line::Typed(Typed::AlarmRaised(a)) => a.seed,
            Line::Central(c) => c.seed,
        };
        // Version 1 has no headers: a new seed starts a new run.
        if runs
            .last()
            .is_none_or(|r| r.header.is_none() && r.seed != seed)
        {
            runs.push(RecordRun {
                header: None,
                seed,
                lines: Vec::new(),
            });
        }
        if let Some(run) = runs.last_mut() {
            run.lines.push(line);
        }
    }
    if runs.iter().all(|r| r.lines.is_empty()) {
        return Err("no recorded events".into());
    }
    Ok(runs)
}

fn parse_line(value: Value) -> Result<Line, String> {
    let event = value
        .get("event")
        .and_then(Value::as_str)
        .ok_or("no \"event\" field")?
        .to_string();
    let typed = matches!(
        event.as_str(),
        "header"
            | "localisation"
            | "command"
            | "contact"
            | "zone_entered"
            | "zone_left"
            | "alarm_raised"
    );
    if typed {
        return serde_json::from_value::<Typed>(value)
            .map(Line::Typed)
            .map_err(|e| format!("{event}: {e}"));
    }
    let Value::Object(mut fields) = value else {
        return Err("not a JSON object".into());
    };
    let number = |fields: &serde_json::Map<String, Value>, key: &str| {
        fields
            .get(key)
            .and_then(Value::as_f64)
            .ok_or(format!("{event}: no number \"{key}\""))
    };
    let seed = number(&fields, "seed")? as u64;
    let t_s = number(&fields, "t_s")?;
    for key in ["seed", "t_s", "event"] {
        fields.remove(key);
    }
    let words = match (
        fields.remove("module"),
        fields.remove("severity"),
        fields.remove("text"),
    ) {
        (Some(Value::String(module)), Some(Value::String(severity)), Some(Value::String(text))) => {
            let module =
                Module::from_name(&module).ok_or(format!("{event}: no sub-module \"{module}\""))?;
            let severity = Severity::from_name(&severity)
                .ok_or(format!("{event}: no severity \"{severity}\""))?;
            Some(EventLine::new(t_s, module, text).with_severity(severity))
        }
        _ => None,
    };
    Ok(Line::Central(CentralLine {
        seed,
        t_s,
        event,
        words,
        fields,
    }))
}

/// Where a record's map is: `--map` if given, else the header's path as written (relative to
/// the working directory), else beside the record file. `None` for a version 1 record.
pub fn map_candidates(header: &Header, record: &Path) -> Vec<PathBuf> {
    let written = PathBuf::from(&header.map);
    let mut candidates = vec![written.clone()];
    if written.is_relative() {
        if let Some(dir) = record.parent() {
            candidates.push(dir.join(&written));
            if let Some(name) = written.file_name() {
                candidates.push(dir.join(name));
            }
        }
    }
    candidates
}

/// Writes a record, line by line.
pub struct RecordWriter<W: Write> {
    out: W,
}

impl<W: Write> RecordWriter<W> {
    pub fn new(out: W) -> Self {
        Self { out }
    }

    fn typed(&mut self, line: Typed) -> io::Result<()> {
        let text = serde_json::to_string(&line).map_err(io::Error::other)?;
        writeln!(self.out, "{text}")
    }

    pub fn header(&mut self, header: Header) -> io::Result<()> {
        self.typed(Typed::Header(header))
    }

    pub fn localisation(
        &mut self,
        seed: u64,
        t_s: f64,
        robot: RobotId,
        pose: Pose,
    ) -> io::Result<()> {
        self.typed(Typed::Localisation(Localisation {
            seed,
            t_s,
            robot: robot.0,
            x_m: pose.x_m,
            y_m: pose.y_m,
            theta_deg: pose.theta_rad.to_degrees(),
        }))
    }

    pub fn command(
        &mut self,
        seed: u64,
        t_s: f64,
        robot: RobotId,
        list: &CommandList,
    ) -> io::Result<()> {
        self.typed(Typed::Command(Command {
            seed,
            t_s,
            robot: robot.0,
            steps: list
                .steps
                .iter()
                .map(|s| (s.index, s.x_m, s.y_m, s.heading.compass()))
                .collect(),
            at_destination: list.at_destination,
        }))
    }

    /// Two bodies touched: their true poses (not the camera's).
    pub fn contact(
        &mut self,
        seed: u64,
        t_s: f64,
        bodies: [Option<(RobotId, Pose)>; 2],
    ) -> io::Result<()> {
        self.typed(Typed::Contact(Contact {
            seed,
            t_s,
            robots: bodies
                .iter()
                .map(|b| {
                    b.map(|(id, p)| BodyPose {
                        robot: id.0,
                        x_m: p.x_m,
                        y_m: p.y_m,
                        theta_deg: p.theta_rad.to_degrees(),
                    })
                })
                .collect(),
        }))
    }

    pub fn zone(
        &mut self,
        seed: u64,
        t_s: f64,
        entered: bool,
        robot: RobotId,
        zone: &str,
        zone_index: usize,
    ) -> io::Result<()> {
        let change = ZoneChange {
            seed,
            t_s,
            robot: robot.0,
            zone: zone.into(),
            zone_index,
        };
        self.typed(if entered {
            Typed::ZoneEntered(change)
        } else {
            Typed::ZoneLeft(change)
        })
    }

    pub fn alarm(&mut self, seed: u64, alarm: &Alarm) -> io::Result<()> {
        self.typed(Typed::AlarmRaised(AlarmRaised {
            seed,
            t_s: alarm.t_s,
            number: alarm.number,
            kind: alarm.kind.name().into(),
            robot: alarm.robot.map(|r| r.0),
            text: alarm.text.clone(),
        }))
    }

    /// One of the central's events: its fields and the console's words for it.
    pub fn central_event(
        &mut self,
        seed: u64,
        central: &Central,
        event: &CentralEvent,
    ) -> io::Result<()> {
        let mut value = central_event_value(seed, central.map(), event);
        let (module, mut text) = super::events::event_in_words(central, event);
        if let CentralEvent::Replanned {
            cause: ReplanCause::Initial,
            ..
        } = event
        {
            // As the live console says it: no replan number for the first plan.
            let (_, why) = super::events::cause_text(central.map(), &ReplanCause::Initial);
            text = format!("{why}: {}", super::events::describe(central.map(), event));
        }
        value["module"] = module.name().into();
        value["severity"] = super::events::severity(event).name().into();
        value["text"] = text.into();
        writeln!(self.out, "{value}")
    }

    pub fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

/// One supervisor condition as a record object: `condition` is 1, 2, 3 (thesis 4.1) or
/// "strict", with the robots and figures that made it fire.
fn trigger_value(map: &Map, trigger: &Trigger) -> Value {
    match *trigger {
        Trigger::AheadOfFleet {
            robot,
            distance_m,
            lowest_step,
        } => serde_json::json!({
            "condition": 1, "robot": robot.0, "distance_m": distance_m, "lowest_step": lowest_step.0,
        }),
        Trigger::StepDifference {
            ahead,
            behind,
            difference,
        } => serde_json::json!({
            "condition": 2, "ahead": ahead.0, "behind": behind.0, "difference": difference,
        }),
        Trigger::NodeOccupied { robot, other, node } => serde_json::json!({
            "condition": 3, "robot": robot.0, "other": other.0, "node": map.id(node).0,
        }),
        Trigger::OutOfSync { ahead, behind } => serde_json::json!({
            "condition": "strict", "ahead": ahead.0, "behind": behind.0,
        }),
    }
}

/// Node indices as the map's node ids.
fn node_ids<'a>(map: &Map, nodes: impl IntoIterator<Item = &'a NodeIdx>) -> Vec<u32> {
    nodes.into_iter().map(|n| map.id(*n).0).collect()
}

fn robot_ids(robots: &[RobotId]) -> Vec<u32> {
    robots.iter().map(|r| r.0).collect()
}

/// A Communication Supervision event (thesis 4.2) as a record object, nodes by id.
fn comm_event_value(map: &Map, event: &CommEvent) -> Value {
    let ids = |nodes: &[NodeIdx]| node_ids(map, nodes);
    match event {
        CommEvent::Detected {
            robot,
            fault,
            nodes,
            entry_exit,
        } => serde_json::json!({
            "event": "fault_detected", "robot": robot.0, "fault": fault,
            "nodes": ids(nodes), "entry_exit": ids(entry_exit),
        }),
        CommEvent::Extended {
            robot,
            fault,
            added,
        } => serde_json::json!({
            "event": "fault_extended", "robot": robot.0, "fault": fault, "added": ids(added),
        }),
        CommEvent::Merged {
            robot,
            into,
            from,
            added,
        } => serde_json::json!({
            "event": "fault_merged", "robot": robot.0, "fault": into, "from": from,
            "added": ids(added),
        }),
        CommEvent::Corrected {
            robot,
            fault,
            exit,
            removed,
        } => serde_json::json!({
            "event": "fault_corrected", "robot": robot.0, "fault": fault,
            "exit": map.id(*exit).0, "removed": ids(removed),
        }),
        CommEvent::Removed { fault, by, node } => serde_json::json!({
            "event": "fault_removed", "robot": by.0, "fault": fault, "node": map.id(*node).0,
        }),
        CommEvent::Cleared { fault, by, node } => serde_json::json!({
            "event": "fault_node_cleared", "robot": by.0, "fault": fault, "node": map.id(*node).0,
        }),
        CommEvent::RecoveryPathAdded {
            robot,
            fault,
            added,
        } => serde_json::json!({
            "event": "fault_recovery_path", "robot": robot.0, "fault": fault, "added": ids(added),
        }),
    }
}

fn cause_value(map: &Map, cause: &ReplanCause) -> Value {
    match cause {
        ReplanCause::Initial => serde_json::json!({"kind": "initial"}),
        ReplanCause::Planning(triggers) => serde_json::json!({
            "kind": "planning",
            "conditions": triggers.iter().map(|t| trigger_value(map, t)).collect::<Vec<_>>(),
        }),
        ReplanCause::RobotsLost(robots) => serde_json::json!({
            "kind": "communication", "what": "robots_lost", "robots": robot_ids(robots),
        }),
        ReplanCause::RobotsFound(robots) => serde_json::json!({
            "kind": "communication", "what": "robots_found", "robots": robot_ids(robots),
        }),
        ReplanCause::Recovery(robot) => serde_json::json!({
            "kind": "communication", "what": "recovery", "robots": [robot.0],
        }),
        ReplanCause::LockWindow => serde_json::json!({
            "kind": "communication", "what": "lock_window",
        }),
        ReplanCause::Operator => serde_json::json!({"kind": "operator"}),
        ReplanCause::Stalled { robot, since_s } => serde_json::json!({
            "kind": "stalled", "robots": [robot.0], "since_s": since_s,
        }),
        ReplanCause::Watchdog {
            robot,
            since_s,
            aside,
        } => serde_json::json!({
            "kind": "watchdog", "robots": [robot.0], "since_s": since_s,
            "aside": aside
                .iter()
                .map(|(r, n)| serde_json::json!({"robot": r.0, "node": map.id(*n).0}))
                .collect::<Vec<_>>(),
        }),
        ReplanCause::AsideOver => serde_json::json!({"kind": "watchdog", "what": "aside_over"}),
        ReplanCause::NewTasks(tasks) => serde_json::json!({
            "kind": "lifelong", "what": "new_tasks",
            "tasks": tasks
                .iter()
                .map(|(r, n)| serde_json::json!({"robot": r.0, "node": map.id(*n).0}))
                .collect::<Vec<_>>(),
        }),
    }
}

/// A central event's record object: `seed`, `t_s`, `event` and its fields, nodes by id.
pub fn central_event_value(seed: u64, map: &Map, event: &CentralEvent) -> Value {
    let ids = |nodes: &[NodeIdx]| node_ids(map, nodes);
    match event {
        CentralEvent::Replanned {
            t_s,
            cause,
            makespan,
            priority_raises,
            expansions,
            fallback,
        } => {
            let mut value = serde_json::json!({
                "seed": seed, "t_s": t_s, "event": "replanned", "cause": cause_value(map, cause),
                "makespan": makespan, "priority_raises": priority_raises, "expansions": expansions,
            });
            if *fallback {
                value["planner"] = "complete".into();
            }
            value
        }
        CentralEvent::ReplanFailed { t_s, cause, error } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "replan_failed", "cause": cause_value(map, cause),
            "error": error.to_string(),
        }),
        CentralEvent::StepDone { t_s, robot, done } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "step_done", "robot": robot.0, "k": done.k.0,
        }),
        CentralEvent::GoalReached { t_s, robot, node } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "goal_reached", "robot": robot.0, "node": map.id(*node).0,
        }),
        CentralEvent::MissionDone { t_s, robot } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "mission_done", "robot": robot.0,
        }),
        CentralEvent::Communication { t_s, event } => {
            let mut value = comm_event_value(map, event);
            value["seed"] = serde_json::json!(seed);
            value["t_s"] = serde_json::json!(t_s);
            value
        }
        CentralEvent::RecoveryActivated {
            t_s,
            robot,
            from,
            station,
            steps,
        }
        | CentralEvent::RecoveryForeseen {
            t_s,
            robot,
            from,
            station,
            steps,
        } => serde_json::json!({
            "seed": seed, "t_s": t_s, "robot": robot.0,
            "event": if matches!(event, CentralEvent::RecoveryForeseen { .. }) {
                "recovery_foreseen"
            } else {
                "recovery"
            },
            "from": map.id(*from).0, "station_node": map.id(*station).0,
            "path": ids(&steps.iter().map(|s| s.node).collect::<Vec<_>>()),
        }),
        CentralEvent::Locks { t_s, nodes } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "locks", "nodes": ids(nodes),
        }),
        CentralEvent::Alarm {
            t_s,
            robot,
            node,
            since_s,
        } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "alarm", "robot": robot.0,
            "node": map.id(*node).0, "since_s": since_s,
        }),
        CentralEvent::RecoveryImpossible { t_s, robot } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "recovery_impossible", "robot": robot.0,
        }),
        CentralEvent::RestReassigned {
            t_s,
            robot,
            from,
            to,
        } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "rest_reassigned", "robot": robot.0,
            "from": map.id(*from).0, "to": map.id(*to).0,
        }),
        CentralEvent::FalseLoss {
            t_s,
            robot,
            silent_s,
        } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "false_loss", "robot": robot.0,
            "silent_s": silent_s,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What the writer writes, the reader reads back: typed lines field for field, a central
    /// event with its words, runs split at headers.
    #[test]
    fn a_record_round_trips_through_its_one_owner() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let (mission, map) =
            crate::mission::load_mission(&root.join("missions/test-a.toml"), None).unwrap();
        let central = Central::new(map.clone(), &mission, 0.0).unwrap();
        let mut bytes = Vec::new();
        let mut writer = RecordWriter::new(&mut bytes);
        for run in 1..=2 {
            let seed = u64::from(run) + 6;
            let hash = sha256_hex(b"the map's bytes");
            let header = Header::new(&mission, &map, &mission.map_path, hash, seed, (run, 2));
            assert_eq!(header.map_sha256.len(), 64);
            writer.header(header).unwrap();
            writer
                .localisation(seed, 0.17, RobotId(1), Pose::new(1.0, 2.0, 0.5))
                .unwrap();
            let event = CentralEvent::MissionDone {
                t_s: 3.0,
                robot: RobotId(1),
            };
            writer.central_event(seed, &central, &event).unwrap();
        }
        writer.flush().unwrap();
        let runs = read_record(std::str::from_utf8(&bytes).unwrap()).unwrap();
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[1].seed, 8);
        assert_eq!(runs[1].header.as_ref().unwrap().run, 2);
        let Line::Typed(Typed::Localisation(l)) = &runs[0].lines[0] else {
            panic!("{:?}", runs[0].lines[0]);
        };
        assert!((l.pose().theta_rad - 0.5).abs() < 1e-12);
        let Line::Central(done) = &runs[0].lines[1] else {
            panic!("{:?}", runs[0].lines[1]);
        };
        assert_eq!(done.event, "mission_done");
        assert_eq!(done.u64("robot"), Some(1));
        assert_eq!(
            done.words.as_ref().map(|w| w.text.as_str()),
            Some("R1 finished its mission")
        );
    }

    /// A bad line is an error naming the line and what was wrong, never a panic.
    #[test]
    fn a_bad_line_is_named() {
        let err = read_record("{\"event\":\"localisation\",\"seed\":1,\"t_s\":0}\n").unwrap_err();
        assert!(err.starts_with("line 1: localisation:"), "{err}");
        let err = read_record("\n\nnot json\n").unwrap_err();
        assert!(err.starts_with("line 3: not a JSON line"), "{err}");
        let err = read_record("{\"seed\":1}\n").unwrap_err();
        assert!(err.contains("no \"event\" field"), "{err}");
    }
}
