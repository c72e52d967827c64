//! What the console draws, copied out of the engine: the fleet, the fault map, the events and
//! the replan history at one simulated instant. The UI never touches the `World`; it reads the
//! latest `Snapshot` the engine published, so drawing can never hold up the control loop.

use super::alarms::Alarm;
use super::log::{EventLog, Severity};
use crate::central::Link;
use crate::control::velocity::MotionState;
use crate::geometry::Pose;
use crate::map::{Map, NodeIdx};
use crate::mission::RobotId;
use crate::sim::ZoneKind;
use crate::supervise::communication::NodeState;
use std::fmt;
use std::path::PathBuf;
use std::sync::Arc;

/// How fast simulated time runs against wall time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Speed {
    /// Simulated seconds per wall second.
    Factor(f64),
    /// As fast as the CPU allows.
    Max,
}

/// The speeds `+` and `-` step through.
pub const SPEED_LADDER: [Speed; 10] = [
    Speed::Factor(0.25),
    Speed::Factor(0.5),
    Speed::Factor(1.0),
    Speed::Factor(2.0),
    Speed::Factor(4.0),
    Speed::Factor(8.0),
    Speed::Factor(16.0),
    Speed::Factor(32.0),
    Speed::Factor(64.0),
    Speed::Max,
];

impl Speed {
    fn rung(self) -> usize {
        match self {
            Speed::Max => SPEED_LADDER.len() - 1,
            Speed::Factor(x) => SPEED_LADDER
                .iter()
                .position(|s| matches!(s, Speed::Factor(y) if *y >= x))
                .unwrap_or(SPEED_LADDER.len() - 2),
        }
    }

    pub fn faster(self) -> Self {
        SPEED_LADDER[(self.rung() + 1).min(SPEED_LADDER.len() - 1)]
    }

    pub fn slower(self) -> Self {
        SPEED_LADDER[self.rung().saturating_sub(1)]
    }
}

impl fmt::Display for Speed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Speed::Factor(x) => write!(f, "{x}x"),
            Speed::Max => f.write_str("max"),
        }
    }
}

/// A robot's link as the console names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RobotStatus {
    /// The central hears it and it hears the central.
    Online,
    /// The central hears it, but it missed enough lists to run its last one alone (thesis 3.4.3).
    Offline,
    /// The central has not localised it for 3 camera frames (thesis 4.2).
    Lost,
    /// Heard again after a loss, not yet for as long as a loss takes: the nodes it held while
    /// silent stay held in case it falls silent again.
    Relinking,
    /// Not heard since the central resumed from its journal: held as silent, no fault mapped.
    Held,
    /// On a Recovery Mode path or resting at its end (thesis 5.1).
    Recovering,
}

impl RobotStatus {
    pub fn name(self) -> &'static str {
        match self {
            RobotStatus::Online => "online",
            RobotStatus::Offline => "offline",
            RobotStatus::Lost => "lost",
            RobotStatus::Relinking => "relinking",
            RobotStatus::Held => "held",
            RobotStatus::Recovering => "recovering",
        }
    }
}

/// Where a silent robot is in the fault map (thesis 4.2.1).
#[derive(Clone, Debug, PartialEq)]
pub struct FaultAssociation {
    pub fault: u32,
    pub entry: NodeIdx,
    pub path: Vec<NodeIdx>,
    pub estimated_exit: Option<NodeIdx>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct RobotSnapshot {
    pub id: RobotId,
    pub status: RobotStatus,
    pub done: bool,
    /// The step being executed (1-based) and the plan's step count.
    pub step: usize,
    pub steps: usize,
    /// The node the central places it on.
    pub node: NodeIdx,
    pub next_goal: Option<NodeIdx>,
    /// Remaining goals, in order (the last is the rest station).
    pub goals: Vec<NodeIdx>,
    pub motion: MotionState,
    pub wheel_left_mps: f64,
    pub wheel_right_mps: f64,
    /// Where it is drawn: the true body pose in the simulator, the central's last
    /// localisation over the wire.
    pub pose: Pose,
    /// The central's last localisation of it (where a lost robot was last seen).
    pub last_seen_pose: Pose,
    /// Held at its node by the operator (`Central::hold`).
    pub held: bool,
    /// The nodes still ahead on its plan, from the node it is on.
    pub path: Vec<NodeIdx>,
    /// The central's command list for it, as the thesis Fig. 3.10 packet.
    pub packet: String,
    pub association: Option<FaultAssociation>,
    pub seen_s: f64,
    pub recovery_deadline_s: Option<f64>,
    /// When its own executor went offline (robot side, thesis 3.4.3).
    pub offline_since_s: Option<f64>,
}

impl RobotSnapshot {
    /// Robot `i` of `central` as the central sees it: its last localisation for a pose, and
    /// nothing of the robot's own side (wheels, Velocity Control state, offline mode), which
    /// the embedded engine fills in from the simulator.
    pub fn as_the_central_sees_it(central: &crate::central::Central, i: usize) -> Option<Self> {
        let map = central.map();
        let track = central.robots().get(i)?;
        // Derived from the central's one link state per robot (`central::Link`).
        let status = match track.link() {
            link if link.recovering() => RobotStatus::Recovering,
            Link::Silent(_) => RobotStatus::Lost,
            Link::HeldSinceRestart { .. } => RobotStatus::Held,
            Link::Relinking(_) => RobotStatus::Relinking,
            Link::NeverHeard | Link::Connected => RobotStatus::Online,
        };
        let association = central
            .communication()
            .lost()
            .iter()
            .find(|l| l.robot == track.id)
            .map(|l| FaultAssociation {
                fault: l.fault,
                entry: l.entry,
                path: l.path.clone(),
                estimated_exit: l.estimated_exit,
            });
        let packet = crate::proto::command::CommandPacket::from_list(
            track.id.0,
            i as u32 + 1,
            &track.command_list(map),
        );
        Some(Self {
            id: track.id,
            status,
            done: track.done,
            step: (track.current + 1).min(track.steps.len()),
            steps: track.steps.len(),
            node: track.node,
            next_goal: track.goals.first().copied(),
            goals: track.goals.clone(),
            motion: MotionState::default(),
            wheel_left_mps: 0.0,
            wheel_right_mps: 0.0,
            pose: track.pose,
            last_seen_pose: track.pose,
            held: track.held_by_operator,
            path: path_of(track),
            packet: packet.to_string(),
            association,
            seen_s: track.seen_s,
            recovery_deadline_s: central.recovery_timer(track.id).and_then(|t| t.deadline_s),
            offline_since_s: None,
        })
    }
}

/// A communication dead spot of the simulated floor (from the fault file or injected).
#[derive(Clone, Debug, PartialEq)]
pub struct ZoneSnapshot {
    pub name: String,
    pub kind: ZoneKind,
    pub nodes: Vec<NodeIdx>,
    pub active: bool,
    pub injected: bool,
}

/// Which part of the supervisory system an event came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Module {
    /// Planning Supervision Sub-Module (thesis 4.1).
    Planning,
    /// Communication Supervision Sub-Module (thesis 4.2).
    Communication,
    /// Recovery Mode (thesis 5.1).
    Recovery,
    /// Path Planning Sub-Module (TEA*).
    Planner,
    /// Goals and missions.
    Mission,
    /// The simulated floor itself (zone entries: ground truth the central does not see).
    Sim,
    /// The operator's own actions and their errors.
    Operator,
}

impl Module {
    pub const ALL: [Module; 7] = [
        Module::Planning,
        Module::Communication,
        Module::Recovery,
        Module::Planner,
        Module::Mission,
        Module::Sim,
        Module::Operator,
    ];

    /// The module `name` names (`Module::name`).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    pub fn name(self) -> &'static str {
        match self {
            Module::Planning => "Planning",
            Module::Communication => "Communication",
            Module::Recovery => "Recovery",
            Module::Planner => "Planner",
            Module::Mission => "Mission",
            Module::Sim => "Sim",
            Module::Operator => "Operator",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct EventLine {
    pub t_s: f64,
    pub module: Module,
    pub text: String,
    pub severity: Severity,
}

impl EventLine {
    /// An event with its module's usual severity (`Severity::of_module`).
    pub fn new(t_s: f64, module: Module, text: String) -> Self {
        Self {
            t_s,
            module,
            text,
            severity: Severity::of_module(module),
        }
    }

    pub fn with_severity(mut self, severity: Severity) -> Self {
        self.severity = severity;
        self
    }
}

/// One robot's plan as a node sequence, from where it stood.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedPath {
    pub robot: RobotId,
    pub nodes: Vec<NodeIdx>,
}

/// One replan of the run: the fleet's plans before and after it and what caused it.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplanRecord {
    /// 1 for the first replan after the mission's first plan.
    pub number: u32,
    pub t_s: f64,
    pub module: Module,
    pub cause: String,
    pub before: Vec<PlannedPath>,
    pub after: Vec<PlannedPath>,
    /// Robots whose path changed.
    pub changed: Vec<RobotId>,
    pub poses: Vec<(RobotId, Pose)>,
    pub node_states: Vec<NodeState>,
    pub locked: Vec<NodeIdx>,
}

impl ReplanRecord {
    /// The record of replan `number` made by `central` at `t_s`, from the plans before and
    /// after it; `poses` are where the robots stood (true poses in the simulator, the central's
    /// last localisations over the wire).
    pub fn of(
        central: &crate::central::Central,
        number: u32,
        t_s: f64,
        cause: &crate::central::ReplanCause,
        before: Vec<PlannedPath>,
        after: Vec<PlannedPath>,
        poses: Vec<(RobotId, Pose)>,
    ) -> Self {
        let map = central.map();
        let (module, cause) = super::events::cause_text(map, cause);
        let changed = after
            .iter()
            .filter(|a| {
                before
                    .iter()
                    .find(|b| b.robot == a.robot)
                    .is_none_or(|b| b.nodes != a.nodes)
            })
            .map(|a| a.robot)
            .collect();
        Self {
            number,
            t_s,
            module,
            cause,
            before,
            after,
            changed,
            poses,
            node_states: central.communication().node_states(map),
            locked: central.locked_nodes().to_vec(),
        }
    }
}

/// Everything the console draws.
#[derive(Clone, Debug)]
pub struct Snapshot {
    pub map: Arc<Map>,
    pub mission_name: String,
    pub mission_path: PathBuf,
    pub seed: u64,
    pub t_s: f64,
    pub paused: bool,
    pub speed: Speed,
    /// Every robot done, a deadlock or the time limit.
    pub over: bool,
    pub break_on_replan: bool,
    pub robots: Vec<RobotSnapshot>,
    pub node_states: Vec<NodeState>,
    pub locked: Vec<NodeIdx>,
    pub zones: Vec<ZoneSnapshot>,
    /// The whole run's events, the newest last.
    pub events: EventLog,
    /// Every alarm of the run, acknowledged or not, oldest first.
    pub alarms: Arc<Vec<Alarm>>,
    /// The last replans of the run, oldest first (bounded).
    pub history: Arc<Vec<Arc<ReplanRecord>>>,
    /// Replans so far (the history may hold fewer).
    pub replans: u32,
    pub collisions: u64,
    /// The engine's answer to the last command that went wrong.
    pub message: Option<String>,
    /// A recording being replayed rather than a live run (`agv replay`).
    pub replay: bool,
    /// A central in another process (`agv console --attach`): quitting leaves it running.
    pub attached: bool,
    /// The robots' own side (Velocity Control state, wheel speeds) is known: the embedded
    /// simulator's; a central over the wire and a recording do not have it.
    pub robot_side: bool,
    /// Why what is drawn is not live any more (an attached console's lost link).
    pub stale: Option<String>,
}

impl Snapshot {
    pub fn robot(&self, id: RobotId) -> Option<&RobotSnapshot> {
        self.robots.iter().find(|r| r.id == id)
    }
}

/// The nodes still ahead of a robot on its plan, from the node it is on.
pub fn path_of(track: &crate::central::RobotTrack) -> Vec<NodeIdx> {
    let mut nodes = vec![track.node];
    if track.done {
        return nodes;
    }
    for step in track.steps.iter().skip(track.current) {
        if nodes.last() != Some(&step.node) {
            nodes.push(step.node);
        }
    }
    nodes
}

/// Every robot's path still ahead, as the replan history records it.
pub fn planned_paths(central: &crate::central::Central) -> Vec<PlannedPath> {
    central
        .robots()
        .iter()
        .map(|t| PlannedPath {
            robot: t.id,
            nodes: path_of(t),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The console's status is the central's link state: lost, relinking once heard again,
    /// online once the relink is confirmed.
    #[test]
    fn a_robot_status_follows_the_central_link_state() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/test-e.toml");
        let (mission, map) = crate::mission::load_mission(&path, None).expect("mission loads");
        let mut central = crate::central::Central::new(map, &mission, 0.0).unwrap();
        let status = |c: &crate::central::Central| {
            RobotSnapshot::as_the_central_sees_it(c, 0).unwrap().status
        };
        let (robot, pose) = (RobotId(1), Pose::new(0.58, 1.0, 0.0));
        central.localise(robot, pose, 0.0);
        central.cycle(0.1);
        assert_eq!(status(&central), RobotStatus::Online);
        central.cycle(1.0);
        assert_eq!(status(&central), RobotStatus::Lost, "no pose for 1 s");
        central.localise(robot, pose, 1.1);
        assert_eq!(status(&central), RobotStatus::Relinking);
        central.localise(robot, pose, 1.5);
        central.cycle(1.7);
        assert_eq!(
            status(&central),
            RobotStatus::Online,
            "heard through the relink"
        );
    }

    #[test]
    fn speed_steps_along_the_ladder_and_stops_at_its_ends() {
        let one = Speed::Factor(1.0);
        assert_eq!(one.faster(), Speed::Factor(2.0));
        assert_eq!(one.slower(), Speed::Factor(0.5));
        assert_eq!(Speed::Factor(0.25).slower(), Speed::Factor(0.25));
        assert_eq!(Speed::Factor(64.0).faster(), Speed::Max);
        assert_eq!(Speed::Max.faster(), Speed::Max);
        assert_eq!(Speed::Max.slower(), Speed::Factor(64.0));
        // An odd speed from the command line joins the ladder at the next rung.
        assert_eq!(Speed::Factor(3.0).faster(), Speed::Factor(8.0));
    }
}
