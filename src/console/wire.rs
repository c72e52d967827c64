//! The console link's format (`agv central` <-> `agv console --attach`): JSON lines over TCP,
//! because a state message (events, replan history) is far larger than a UDP datagram. This
//! module owns the format; the feed (`console::feed`) and the console (`tui::remote`) only call
//! it. Domain values are mapped here, never serialised directly.
//!
//! Central to console, one object per line, tagged by `"type"`:
//! - `hello`, once per connection: mission name and path, the fleet's time scale and the map as
//!   the map file's XML (so a console needs no files of its own);
//! - `state`, at most every 200 ms of wall time: simulated time, robots, node states (one
//!   letter per node, see [`node_state_letter`]), locked nodes, the last 500 events as the
//!   console's sentences and the last 500 replans.
//!
//! Console to central, one object per line, tagged by `"command"`: `{"command":"replan"}`,
//! `{"command":"send","robot":1,"station":3}`. A line that does not parse is counted and
//! ignored.

use crate::console::log::Severity;
use crate::console::snapshot::{
    EventLine, FaultAssociation, Module, PlannedPath, ReplanRecord, RobotSnapshot, RobotStatus,
    ZoneSnapshot,
};
use crate::geometry::Pose;
use crate::map::{Map, NodeIdx};
use crate::mission::RobotId;
use crate::proto::auth::AuthKey;
use crate::sim::ZoneKind;
use crate::supervise::communication::NodeState;
use serde::{Deserialize, Serialize};

/// The format's version, in `hello`: a console refuses a central that speaks another. 2: robot
/// statuses `relinking` and `held`.
pub const CONSOLE_WIRE_VERSION: u32 = 2;
/// A command line longer than this is dropped (the longest real one is under 60 bytes).
pub const MAX_COMMAND_LINE: usize = 4096;
/// A state line longer than this ends the connection (500 replans of a large floor fit).
pub const MAX_STATE_LINE: usize = 64 << 20;

/// What the operator at an attached console asks of the central.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "command", rename_all = "snake_case")]
pub enum ConsoleCommand {
    /// Replan the fleet now (`central::operator`, `Central::force_replan`).
    Replan,
    /// One more station for a robot, before its rest station.
    Send { robot: u32, station: u32 },
    /// A fault zone over these nodes (map ids), persistent or on and off every `period_s`,
    /// injected in the simulated fleet (`agv sim-fleet`).
    Inject {
        nodes: Vec<u32>,
        period_s: Option<f64>,
    },
    /// Clear the zones injected so far.
    ClearZones,
    /// Hold a robot at its node, the others planned around it (`Central::hold`).
    Hold { robot: u32 },
    /// Let a held robot go on (`Central::release`).
    Release { robot: u32 },
    /// Send a robot to its rest station, its remaining work dropped (`Central::withdraw`).
    Withdraw { robot: u32 },
}

impl ConsoleCommand {
    pub fn to_line(&self) -> String {
        // Integers and finite numbers only: serialising it cannot fail.
        let mut line = serde_json::to_string(self).unwrap_or_default();
        line.push('\n');
        line
    }
}

/// One command line from a console (without its newline).
pub fn parse_command(line: &str) -> Result<ConsoleCommand, String> {
    serde_json::from_str(line.trim()).map_err(|e| e.to_string())
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Hello {
    pub version: u32,
    pub mission: String,
    pub mission_path: String,
    /// Simulated seconds per wall second of the fleet.
    pub time_scale: f64,
    /// The map, as `map::file::write_map` writes it.
    pub map_xml: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WireEvent {
    pub t_s: f64,
    pub module: String,
    pub text: String,
    /// `console::log::Severity::name`; absent from older centrals: the module's usual one.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub severity: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WireAssociation {
    pub fault: u32,
    pub entry: u32,
    pub path: Vec<u32>,
    pub estimated_exit: Option<u32>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WireRobot {
    pub id: u32,
    /// `online`, `lost` or `recovering` (the central cannot see a robot's offline mode).
    pub status: String,
    pub done: bool,
    pub step: usize,
    pub steps: usize,
    pub node: u32,
    pub goals: Vec<u32>,
    /// The central's last localisation: x m, y m, theta rad.
    pub pose: [f64; 3],
    pub path: Vec<u32>,
    pub packet: String,
    pub association: Option<WireAssociation>,
    pub seen_s: f64,
    pub recovery_deadline_s: Option<f64>,
    /// Held at its node by the operator; absent from older centrals.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub held: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WirePath {
    pub robot: u32,
    pub nodes: Vec<u32>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WireReplan {
    pub number: u32,
    pub t_s: f64,
    pub module: String,
    pub cause: String,
    pub before: Vec<WirePath>,
    pub after: Vec<WirePath>,
    pub changed: Vec<u32>,
    pub poses: Vec<(u32, [f64; 3])>,
    pub node_states: String,
    pub locked: Vec<u32>,
}

/// The small part of a state message; events and history follow it on the line.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StateHead {
    pub t_s: f64,
    pub over: bool,
    pub replans: u32,
    pub robots: Vec<WireRobot>,
    pub node_states: String,
    pub locked: Vec<u32>,
    /// The zones consoles asked the simulated fleet for (absent from older centrals).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub zones: Vec<WireZone>,
}

/// An operator's fault zone as the central asked the simulated fleet for it: its name, its
/// nodes (indices) and, if sporadic, its period.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WireZone {
    pub name: String,
    pub nodes: Vec<u32>,
    pub period_s: Option<f64>,
}

#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct StateMessage {
    #[serde(flatten)]
    pub head: StateHead,
    pub events: Vec<WireEvent>,
    pub history: Vec<WireReplan>,
}

/// Any line from the central, as the console reads it.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ServerMessage {
    Hello(Hello),
    /// Right after the hello: what this connection may do, and its nonce.
    Access(Access),
    State(StateMessage),
}

/// What a connection may ask of the central, told to the console after the hello.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Access {
    /// `open` (a Unix socket: its file permissions are the gate), `keyed` (TCP with
    /// `[security] console_key`: every command signed, `SignedCommand`) or `watch_only` (TCP
    /// without a key: every command refused and counted).
    pub commands: String,
    /// This connection's nonce: signatures cover it, so a command seen on one connection
    /// cannot be played on another.
    pub nonce: String,
}

impl Access {
    pub fn to_line(&self) -> String {
        let body = serde_json::to_string(self).unwrap_or_default();
        format!("{{\"type\":\"access\",{}\n", &body[1..])
    }
}

/// Where consoles attach: a Unix socket (`unix:PATH`, the default; owner-only) or a TCP
/// address (`HOST:PORT`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ConsoleEndpoint {
    Unix(std::path::PathBuf),
    Tcp(String),
}

impl ConsoleEndpoint {
    pub fn parse(text: &str) -> Self {
        match text.strip_prefix("unix:") {
            Some(path) => ConsoleEndpoint::Unix(path.into()),
            None => ConsoleEndpoint::Tcp(text.to_string()),
        }
    }
}

impl std::fmt::Display for ConsoleEndpoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ConsoleEndpoint::Unix(path) => write!(f, "unix:{}", path.display()),
            ConsoleEndpoint::Tcp(address) => f.write_str(address),
        }
    }
}

/// A command with its sequence number and its HMAC-SHA256 (hex) over the connection's
/// nonce, the sequence number and the command's JSON (`command_mac`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SignedCommand {
    pub seq: u64,
    pub mac: String,
    pub command: ConsoleCommand,
}

/// The bytes a command's signature covers.
fn signed_bytes(nonce: &str, seq: u64, command: &ConsoleCommand) -> Vec<u8> {
    let json = serde_json::to_string(command).unwrap_or_default();
    format!("{nonce}\n{seq}\n{json}").into_bytes()
}

pub fn command_mac(key: &AuthKey, nonce: &str, seq: u64, command: &ConsoleCommand) -> String {
    key.mac(&signed_bytes(nonce, seq, command))
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// A command line signed for a keyed connection.
pub fn signed_line(key: &AuthKey, nonce: &str, seq: u64, command: &ConsoleCommand) -> String {
    let signed = SignedCommand {
        seq,
        mac: command_mac(key, nonce, seq, command),
        command: command.clone(),
    };
    let mut line = serde_json::to_string(&signed).unwrap_or_default();
    line.push('\n');
    line
}

/// What gates a connection's commands.
#[derive(Clone)]
pub enum CommandGate {
    /// Every well-formed command (a Unix socket's permissions are the gate).
    Open,
    /// Only commands signed with the key over this nonce, each with a higher `seq`.
    Keyed { key: AuthKey, nonce: String },
    /// None (TCP without a key).
    WatchOnly,
}

/// Why a command line was not taken.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CommandRefused {
    /// Not a command at all (counted as a bad line).
    Malformed(String),
    /// A command the gate does not let through (counted as refused).
    Refused(&'static str),
}

impl CommandGate {
    pub fn access(&self) -> Access {
        let (commands, nonce) = match self {
            CommandGate::Open => ("open", ""),
            CommandGate::Keyed { nonce, .. } => ("keyed", nonce.as_str()),
            CommandGate::WatchOnly => ("watch_only", ""),
        };
        Access {
            commands: commands.into(),
            nonce: nonce.into(),
        }
    }

    /// The command of `line` if this gate lets it through; `last_seq` is the connection's
    /// highest sequence number taken so far.
    pub fn check(&self, line: &str, last_seq: &mut u64) -> Result<ConsoleCommand, CommandRefused> {
        let signed = serde_json::from_str::<SignedCommand>(line.trim());
        match self {
            CommandGate::Open => signed
                .map(|s| s.command)
                .or_else(|_| parse_command(line))
                .map_err(CommandRefused::Malformed),
            CommandGate::WatchOnly => match parse_command(line).is_ok() || signed.is_ok() {
                true => Err(CommandRefused::Refused(
                    "this console port takes no commands",
                )),
                false => Err(CommandRefused::Malformed("not a command".into())),
            },
            CommandGate::Keyed { key, nonce } => {
                let signed = signed.map_err(|e| {
                    if parse_command(line).is_ok() {
                        CommandRefused::Refused("an unsigned command on a keyed port")
                    } else {
                        CommandRefused::Malformed(e.to_string())
                    }
                })?;
                if signed.seq <= *last_seq {
                    return Err(CommandRefused::Refused("a sequence number already used"));
                }
                let tag =
                    hex_bytes(&signed.mac).ok_or(CommandRefused::Refused("a bad signature"))?;
                key.verify(&signed_bytes(nonce, signed.seq, &signed.command), &tag)
                    .map_err(|_| CommandRefused::Refused("a bad signature"))?;
                *last_seq = signed.seq;
                Ok(signed.command)
            }
        }
    }
}

fn hex_bytes(text: &str) -> Option<Vec<u8>> {
    if text.len() % 2 != 0 {
        return None;
    }
    (0..text.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(text.get(i..i + 2)?, 16).ok())
        .collect()
}

pub fn hello_line(hello: &Hello) -> String {
    let body = serde_json::to_string(hello).unwrap_or_default();
    format!("{{\"type\":\"hello\",{}\n", &body[1..])
}

/// A state line from its head and the events and replans already serialised one by one (the
/// feed serialises each once, when it happens, so a line costs a copy, not a walk).
pub fn state_line<'a>(
    head: &StateHead,
    events: impl Iterator<Item = &'a str>,
    history: impl Iterator<Item = &'a str>,
) -> String {
    let body = serde_json::to_string(head).unwrap_or_default();
    let mut line = String::with_capacity(body.len() + 4096);
    line.push_str("{\"type\":\"state\",");
    // The head's object without its closing brace.
    line.push_str(&body[1..body.len() - 1]);
    line.push_str(",\"events\":[");
    join_into(&mut line, events);
    line.push_str("],\"history\":[");
    join_into(&mut line, history);
    line.push_str("]}\n");
    line
}

fn join_into<'a>(out: &mut String, items: impl Iterator<Item = &'a str>) {
    for (i, item) in items.enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push_str(item);
    }
}

pub fn parse_server_line(line: &str) -> Result<ServerMessage, String> {
    serde_json::from_str(line.trim()).map_err(|e| e.to_string())
}

/// Splits a byte stream into lines, bounded: a line longer than `max` is dropped whole (and
/// reported once as `Err`), so a peer that never sends a newline cannot grow the buffer.
#[derive(Debug)]
pub struct LineSplitter {
    buffer: Vec<u8>,
    max: usize,
    overlong: bool,
}

impl LineSplitter {
    pub fn new(max: usize) -> Self {
        Self {
            buffer: Vec::new(),
            max,
            overlong: false,
        }
    }

    /// The complete lines in `bytes` (with what came before), without their newlines.
    pub fn push(&mut self, bytes: &[u8]) -> Vec<Result<String, String>> {
        let mut lines = Vec::new();
        for chunk in bytes.split_inclusive(|&b| b == b'\n') {
            let complete = chunk.last() == Some(&b'\n');
            let body = if complete {
                &chunk[..chunk.len() - 1]
            } else {
                chunk
            };
            if !self.overlong {
                if self.buffer.len() + body.len() > self.max {
                    self.overlong = true;
                    self.buffer.clear();
                    lines.push(Err(format!("a line longer than {} bytes", self.max)));
                } else {
                    self.buffer.extend_from_slice(body);
                }
            }
            if complete {
                if !self.overlong {
                    let line = std::mem::take(&mut self.buffer);
                    lines.push(String::from_utf8(line).map_err(|e| e.to_string()));
                }
                self.overlong = false;
            }
        }
        lines
    }
}

/// Node states as one letter per node: `n` not mapped, `u` unfaulted, `f` faulted, `e`
/// entry/exit, `r` frontier.
pub fn node_state_letter(state: NodeState) -> char {
    match state {
        NodeState::NotMapped => 'n',
        NodeState::Unfaulted => 'u',
        NodeState::Faulted => 'f',
        NodeState::EntryExit => 'e',
        NodeState::Frontier => 'r',
    }
}

pub fn node_states_text(states: &[NodeState]) -> String {
    states.iter().map(|s| node_state_letter(*s)).collect()
}

fn node_states_of(text: &str, map: &Map) -> Result<Vec<NodeState>, String> {
    let states: Vec<NodeState> = text
        .chars()
        .map(|c| match c {
            'n' => Ok(NodeState::NotMapped),
            'u' => Ok(NodeState::Unfaulted),
            'f' => Ok(NodeState::Faulted),
            'e' => Ok(NodeState::EntryExit),
            'r' => Ok(NodeState::Frontier),
            other => Err(format!("no node state {other:?}")),
        })
        .collect::<Result<_, _>>()?;
    if states.len() != map.node_count() {
        return Err(format!(
            "{} node states for a map of {} nodes",
            states.len(),
            map.node_count()
        ));
    }
    Ok(states)
}

fn module_of(name: &str) -> Result<Module, String> {
    Module::from_name(name).ok_or_else(|| format!("no module {name:?}"))
}

/// A node index the console may draw: one of the map's.
fn node(map: &Map, n: u32) -> Result<NodeIdx, String> {
    if (n as usize) < map.node_count() {
        Ok(NodeIdx(n))
    } else {
        Err(format!("node index {n} is not on the map"))
    }
}

fn nodes(map: &Map, ns: &[u32]) -> Result<Vec<NodeIdx>, String> {
    ns.iter().map(|&n| node(map, n)).collect()
}

fn indices(ns: &[NodeIdx]) -> Vec<u32> {
    ns.iter().map(|n| n.0).collect()
}

fn pose_of(p: [f64; 3]) -> Result<Pose, String> {
    if p.iter().all(|x| x.is_finite()) {
        Ok(Pose::new(p[0], p[1], p[2]))
    } else {
        Err("a pose that is not finite".into())
    }
}

fn pose_array(p: Pose) -> [f64; 3] {
    [p.x_m, p.y_m, p.theta_rad]
}

impl WireEvent {
    pub fn of(event: &EventLine) -> Self {
        Self {
            t_s: event.t_s,
            module: event.module.name().into(),
            text: event.text.clone(),
            severity: event.severity.name().into(),
        }
    }

    pub fn to_event(&self) -> Result<EventLine, String> {
        let event = EventLine::new(self.t_s, module_of(&self.module)?, self.text.clone());
        Ok(match self.severity.as_str() {
            "" => event,
            name => event.with_severity(
                Severity::from_name(name).ok_or_else(|| format!("unknown severity {name:?}"))?,
            ),
        })
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }
}

fn wire_paths(paths: &[PlannedPath]) -> Vec<WirePath> {
    paths
        .iter()
        .map(|p| WirePath {
            robot: p.robot.0,
            nodes: indices(&p.nodes),
        })
        .collect()
}

fn planned_paths(map: &Map, paths: &[WirePath]) -> Result<Vec<PlannedPath>, String> {
    paths
        .iter()
        .map(|p| {
            Ok(PlannedPath {
                robot: RobotId(p.robot),
                nodes: nodes(map, &p.nodes)?,
            })
        })
        .collect()
}

impl WireReplan {
    pub fn of(record: &ReplanRecord) -> Self {
        Self {
            number: record.number,
            t_s: record.t_s,
            module: record.module.name().into(),
            cause: record.cause.clone(),
            before: wire_paths(&record.before),
            after: wire_paths(&record.after),
            changed: record.changed.iter().map(|r| r.0).collect(),
            poses: record
                .poses
                .iter()
                .map(|(r, p)| (r.0, pose_array(*p)))
                .collect(),
            node_states: node_states_text(&record.node_states),
            locked: indices(&record.locked),
        }
    }

    pub fn to_record(&self, map: &Map) -> Result<ReplanRecord, String> {
        Ok(ReplanRecord {
            number: self.number,
            t_s: self.t_s,
            module: module_of(&self.module)?,
            cause: self.cause.clone(),
            before: planned_paths(map, &self.before)?,
            after: planned_paths(map, &self.after)?,
            changed: self.changed.iter().map(|&r| RobotId(r)).collect(),
            poses: self
                .poses
                .iter()
                .map(|(r, p)| Ok((RobotId(*r), pose_of(*p)?)))
                .collect::<Result<_, String>>()?,
            node_states: node_states_of(&self.node_states, map)?,
            locked: nodes(map, &self.locked)?,
        })
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }
}

impl WireRobot {
    pub fn of(robot: &RobotSnapshot) -> Self {
        Self {
            id: robot.id.0,
            status: robot.status.name().into(),
            done: robot.done,
            step: robot.step,
            steps: robot.steps,
            node: robot.node.0,
            goals: indices(&robot.goals),
            pose: pose_array(robot.pose),
            path: indices(&robot.path),
            packet: robot.packet.clone(),
            association: robot.association.as_ref().map(|a| WireAssociation {
                fault: a.fault,
                entry: a.entry.0,
                path: indices(&a.path),
                estimated_exit: a.estimated_exit.map(|n| n.0),
            }),
            seen_s: robot.seen_s,
            recovery_deadline_s: robot.recovery_deadline_s,
            held: robot.held,
        }
    }

    /// The console's robot; what only the robot knows (its motion state, wheel speeds,
    /// offline mode) the central cannot tell, so it is left at rest.
    pub fn to_robot(&self, map: &Map) -> Result<RobotSnapshot, String> {
        let status = match self.status.as_str() {
            "online" => RobotStatus::Online,
            "offline" => RobotStatus::Offline,
            "lost" => RobotStatus::Lost,
            "relinking" => RobotStatus::Relinking,
            "held" => RobotStatus::Held,
            "recovering" => RobotStatus::Recovering,
            other => return Err(format!("no robot status {other:?}")),
        };
        let goals = nodes(map, &self.goals)?;
        Ok(RobotSnapshot {
            id: RobotId(self.id),
            status,
            done: self.done,
            step: self.step,
            steps: self.steps,
            node: node(map, self.node)?,
            next_goal: goals.first().copied(),
            goals,
            motion: Default::default(),
            wheel_left_mps: 0.0,
            wheel_right_mps: 0.0,
            pose: pose_of(self.pose)?,
            last_seen_pose: pose_of(self.pose)?,
            held: self.held,
            path: nodes(map, &self.path)?,
            packet: self.packet.clone(),
            association: match &self.association {
                Some(a) => Some(FaultAssociation {
                    fault: a.fault,
                    entry: node(map, a.entry)?,
                    path: nodes(map, &a.path)?,
                    estimated_exit: a.estimated_exit.map(|n| node(map, n)).transpose()?,
                }),
                None => None,
            },
            seen_s: self.seen_s,
            recovery_deadline_s: self.recovery_deadline_s,
            offline_since_s: None,
        })
    }
}

/// A state message's parts as the console draws them, checked against the map (an index off
/// the map would otherwise reach the drawing code).
#[derive(Clone, Debug, PartialEq)]
pub struct ConsoleState {
    pub t_s: f64,
    pub over: bool,
    pub replans: u32,
    pub robots: Vec<RobotSnapshot>,
    pub node_states: Vec<NodeState>,
    pub locked: Vec<NodeIdx>,
    pub zones: Vec<ZoneSnapshot>,
    pub events: Vec<EventLine>,
    pub history: Vec<ReplanRecord>,
}

impl StateMessage {
    pub fn to_state(&self, map: &Map) -> Result<ConsoleState, String> {
        Ok(ConsoleState {
            t_s: self.head.t_s,
            over: self.head.over,
            replans: self.head.replans,
            robots: self
                .head
                .robots
                .iter()
                .map(|r| r.to_robot(map))
                .collect::<Result<_, _>>()?,
            node_states: node_states_of(&self.head.node_states, map)?,
            locked: nodes(map, &self.head.locked)?,
            zones: self
                .head
                .zones
                .iter()
                .map(|z| {
                    Ok(ZoneSnapshot {
                        name: z.name.clone(),
                        kind: if z.period_s.is_some() {
                            ZoneKind::Sporadic
                        } else {
                            ZoneKind::Persistent
                        },
                        nodes: nodes(map, &z.nodes)?,
                        // The central does not see a sporadic zone's phase: drawn as active.
                        active: true,
                        injected: true,
                    })
                })
                .collect::<Result<_, String>>()?,
            events: self
                .events
                .iter()
                .map(WireEvent::to_event)
                .collect::<Result<_, _>>()?,
            history: self
                .history
                .iter()
                .map(|h| h.to_record(map))
                .collect::<Result<_, _>>()?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_round_trip_and_bad_lines_are_errors_not_panics() {
        for command in [
            ConsoleCommand::Replan,
            ConsoleCommand::Send {
                robot: 2,
                station: 7,
            },
        ] {
            let line = command.to_line();
            assert!(line.ends_with('\n'));
            assert_eq!(parse_command(&line), Ok(command));
        }
        assert_eq!(
            parse_command(r#"{"command":"replan"}"#),
            Ok(ConsoleCommand::Replan)
        );
        for bad in [
            "",
            "not json",
            "{",
            r#"{"command":"fly"}"#,
            r#"{"command":"send","robot":1}"#,
            r#"{"command":"send","robot":-1,"station":2}"#,
            "[1,2,3]",
            "\u{0}\u{ff}",
        ] {
            assert!(parse_command(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn lines_are_split_across_reads_and_an_overlong_one_is_dropped_whole() {
        let mut lines = LineSplitter::new(8);
        assert!(lines.push(b"abc").is_empty());
        assert_eq!(lines.push(b"de\nf"), vec![Ok("abcde".to_string())]);
        assert_eq!(lines.push(b"\n"), vec![Ok("f".to_string())]);
        // Too long: reported once, then skipped up to its newline; the next line is whole.
        let out = lines.push(b"0123456789");
        assert_eq!(out.len(), 1);
        assert!(out[0].is_err());
        assert!(lines.push(b"more and more").is_empty());
        assert_eq!(lines.push(b"\nok\n"), vec![Ok("ok".to_string())]);
        assert!(lines.push(&[0xff, b'\n'])[0].is_err());
    }

    #[test]
    fn node_states_are_one_letter_each_and_checked_against_the_map() {
        let states = [
            NodeState::NotMapped,
            NodeState::Unfaulted,
            NodeState::Faulted,
            NodeState::EntryExit,
            NodeState::Frontier,
        ];
        assert_eq!(node_states_text(&states), "nufer");
    }
}

#[cfg(test)]
mod gate_tests {
    use super::*;

    fn key() -> AuthKey {
        AuthKey::from_hex("00112233445566778899aabbccddeeff").unwrap()
    }

    /// A keyed gate takes a command signed over its nonce with a new sequence number, and
    /// refuses an unsigned one, one signed over another nonce, a replay and a bad tag; a
    /// watch-only gate refuses every command; an open one takes a bare or a signed command.
    #[test]
    fn each_gate_takes_what_it_should_and_refuses_the_rest() {
        let gate = CommandGate::Keyed {
            key: key(),
            nonce: "n-1".into(),
        };
        let mut seq = 0;
        let signed = signed_line(&key(), "n-1", 1, &ConsoleCommand::Replan);
        assert_eq!(gate.check(&signed, &mut seq), Ok(ConsoleCommand::Replan));
        assert_eq!(seq, 1);
        let refused = |gate: &CommandGate, line: &str, seq: &mut u64| {
            matches!(gate.check(line, seq), Err(CommandRefused::Refused(_)))
        };
        assert!(refused(&gate, &signed, &mut seq), "a replay");
        assert!(refused(&gate, &ConsoleCommand::Replan.to_line(), &mut seq));
        let elsewhere = signed_line(&key(), "n-2", 2, &ConsoleCommand::Replan);
        assert!(refused(&gate, &elsewhere, &mut seq), "another connection's");
        let tampered = signed_line(&key(), "n-1", 3, &ConsoleCommand::Replan)
            .replace("\"replan\"", "\"clear_zones\"");
        assert!(refused(&gate, &tampered, &mut seq), "{tampered}");
        assert!(matches!(
            gate.check("{not json", &mut seq),
            Err(CommandRefused::Malformed(_))
        ));
        let watch = CommandGate::WatchOnly;
        assert!(refused(&watch, &ConsoleCommand::Replan.to_line(), &mut 0));
        assert!(refused(&watch, &signed, &mut 0));
        let open = CommandGate::Open;
        assert_eq!(
            open.check(&ConsoleCommand::ClearZones.to_line(), &mut 0),
            Ok(ConsoleCommand::ClearZones)
        );
        assert_eq!(open.check(&signed, &mut 0), Ok(ConsoleCommand::Replan));
        assert_eq!(
            ConsoleEndpoint::parse("unix:/run/agv.sock").to_string(),
            "unix:/run/agv.sock"
        );
        assert_eq!(
            ConsoleEndpoint::parse("127.0.0.1:47101"),
            ConsoleEndpoint::Tcp("127.0.0.1:47101".into())
        );
    }
}
