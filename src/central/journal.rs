//! The central's journal (issue 6): the state the Central Control Module needs to resume after
//! a restart in the middle of a mission without losing a task or a learned fault, as plain data
//! and as bytes.
//!
//! In it, per robot: its last pose and node and when it was seen, its goals still to do and the
//! count reached, done and when, its plan steps and the index of the current one (the plan is
//! kept, not remade: a silent robot keeps its plan, and its nodes stay reserved, ARCHITECTURE.md
//! invariant 6, so a plan made on resume could not even include it), the silent and heard flags,
//! the nodes reserved for it, the relink holds, and its Recovery Mode state (stations tried,
//! active, deadline). Then the counters (interventions, activations, recovered robots), the whole
//! Communication Supervision state (fault map with ids, unfaulted nodes, entry/exit nodes, lost
//! robots with their estimates, the per-node lost and heard stays of eq. 4.2's estimator, each
//! connected robot's ongoing stay), the window and plan locks, the robots heard again whose
//! replan is due, the robots not heard since an earlier restart, and the mission's identity.
//! The link fields (silent, heard, reserved, relink, Recovery Mode active, found, restart
//! holds) are a flat view of each robot's `central::Link`, taken from it and turned back into
//! it on resume.
//!
//! Not in it: the planner's caches (rebuilt from the map), each robot's Recovery Mode rules and
//! the free stations (rebuilt from the mission), the configuration (the caller's, from the
//! mission file again) and the undrained events (the shell drains them every cycle).
//!
//! Identity: the mission and map names and a fingerprint (FNV-1a over the map's nodes, links and
//! stations and the robots' starts, headings, workstations and rests, not over file paths), so
//! a journal is never applied to another mission (`JournalError::OtherMission`).
//!
//! Time: the central's clock restarts with the process, so every time is stored relative to the
//! journal's `now_s` (a `seen_s` of -0.12 means 0.12 s before the journal was taken; a deadline
//! is positive) and re-based on resume to the new clock's `now_s`. The central cannot see how
//! long it was down; a shell that knows (`agv central` from the journal file's age, the
//! simulator from its clock) resumes with `Central::resume_after_downtime`, placing the
//! journal's moment that much before now, so the timers that ran on the robots meanwhile (their
//! offline schedules and their own Recovery Mode, `control::recovery`) are not paused in the
//! central's predictions, which must come no later than the robots' own.
//!
//! Safety choice: on resume every robot the journal has connected is taken as silent until a
//! fresh pose, not as heard at resume time. The central does not know where a robot drove while
//! it was down, so, as for any silent robot, every node of its last command list, the node it
//! was last seen on and any relink holds stay reserved, its steps are not advanced, nobody is
//! planned through them, and its Recovery Mode timer runs (its remaining steps times the step
//! time, plus the margin a robot waits before planning by itself). Unlike a loss this maps no
//! fault: the silence was the central's. Heard again, a robot catches up with its plan to the
//! node it is seen on and goes on with it, unless the others were replanned around it meanwhile;
//! then it is replanned as a robot heard again after a silence is. Still unheard `lost_after_s`
//! after the restart, it is lost as any robot is: the central is back, so the silence is a
//! fault, and it is mapped. Robots silent in a fault when the journal was taken stay as they
//! were, reserved nodes, estimate and timer included. Considering robots heard at resume time
//! would have replanned them from where they were before the restart, freeing nodes they may
//! be on by then, and detected their loss if the first frame came late.
//!
//! Encoding: one line of JSON per journal (`to_bytes`), read back with errors that name the
//! line, column and field (`from_bytes`); a journal of an unknown `version` is refused before
//! its fields are read. Floats are written as strings of their shortest exact form ("0.17"),
//! because serde_json without its `float_roundtrip` feature may parse a number one unit in the
//! last place off, and a resume must restore the state bit for bit; numbers are accepted too.
//! Writing the file is the shell's: the intended protocol is write a temporary file in the same
//! directory, fsync it, rename it over the journal (and fsync the directory), so a crash leaves
//! the old journal or the new one, never half of one.

mod exact;
mod restore;

use crate::geometry::Heading;
use crate::map::Map;
use crate::mission::Mission;
use crate::supervise::communication::CommStateError;
use serde::{Deserialize, Serialize};

/// The journal format this build writes and reads.
pub const JOURNAL_VERSION: u32 = 1;

/// How often the central writes its journal, in seconds of its clock: `agv central` to its
/// file, the simulated world to memory (for its central restarts, `sim::faults::CentralRestart`).
pub const JOURNAL_EVERY_S: f64 = 1.0;

/// Everything the central needs to resume (see the module doc). Node ids are the map's
/// (`NodeId`), robot ids the mission's; times are relative to `now_s`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Journal {
    pub version: u32,
    pub mission: MissionIdentity,
    /// The central's clock when the journal was taken.
    #[serde(with = "exact")]
    pub now_s: f64,
    /// In the mission's order.
    pub robots: Vec<RobotRecord>,
    pub counters: Counters,
    pub communication: CommRecord,
    /// Robots heard again since the last cycle: their replan is due.
    pub found: Vec<u32>,
    /// Entry/exit nodes the window lock holds.
    pub window_locks: Vec<u32>,
    /// The nodes locked in the last plan.
    pub locked: Vec<u32>,
    /// Robots not heard since an earlier restart.
    pub restart_holds: Vec<RestartHold>,
    /// The mission's clock minus the central's when the journal was taken (0 before any
    /// restart; absent in older journals).
    #[serde(default, with = "exact", skip_serializing_if = "is_zero")]
    pub mission_offset_s: f64,
}

fn is_zero(value: &f64) -> bool {
    *value == 0.0
}

/// Which mission a journal belongs to.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionIdentity {
    pub mission: String,
    pub map: String,
    /// 16 hex digits (see the module doc).
    pub fingerprint: String,
}

#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Counters {
    pub planning_interventions: u32,
    pub communication_interventions: u32,
    pub recovery_activations: u32,
    /// Robots Recovery Mode moved that were heard again afterwards.
    pub recovered_robots: Vec<u32>,
}

/// One robot's `RobotTrack` and Recovery Mode state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotRecord {
    pub id: u32,
    pub pose: PoseRecord,
    pub node: u32,
    #[serde(with = "exact")]
    pub seen_s: f64,
    /// Workstations still to visit, then the rest station.
    pub goals: Vec<u32>,
    pub goals_reached: u32,
    pub done: bool,
    #[serde(with = "exact::option")]
    pub done_at_s: Option<f64>,
    pub steps: Vec<StepRecord>,
    /// Index into `steps` of the step being executed.
    pub current: u32,
    #[serde(with = "exact")]
    pub step_started_s: f64,
    pub silent: bool,
    pub heard: bool,
    #[serde(with = "exact")]
    pub schedule_start_s: f64,
    pub reserved: Vec<u32>,
    #[serde(with = "exact::option")]
    pub relink_confirm_at_s: Option<f64>,
    pub relink_reserved: Vec<u32>,
    pub recovery: RecoveryState,
    /// Held at its node by the operator (`Central::hold`); absent in older journals.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub held_by_operator: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseRecord {
    #[serde(with = "exact")]
    pub x_m: f64,
    #[serde(with = "exact")]
    pub y_m: f64,
    #[serde(with = "exact")]
    pub theta_rad: f64,
}

/// A plan step: time layer, node id, compass heading (0-7), action.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepRecord {
    pub k: u32,
    pub node: u32,
    pub heading: u8,
    pub action: ActionRecord,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ActionRecord {
    Start,
    Wait,
    Rotate,
    Move,
}

/// Recovery Mode's state for one robot (thesis 5.1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecoveryState {
    /// Stations (node ids) it was sent to.
    pub tried: Vec<u32>,
    /// The stations the robot may count as tried instead (`Recovery::tried_alt`); absent
    /// when there is no such doubt, so older journals read the same.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tried_alt: Option<Vec<u32>>,
    pub active: bool,
    #[serde(with = "exact::option")]
    pub deadline_s: Option<f64>,
}

/// The Communication Supervision Sub-Module's state (`supervise::communication::CommState`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommRecord {
    /// Nodes a connected robot was seen on.
    pub unfaulted: Vec<u32>,
    pub faults: Vec<FaultRecord>,
    pub next_fault_id: u32,
    pub lost: Vec<LostRecord>,
    /// Nodes with lost or heard stays (eq. 4.2); nodes not listed have none.
    pub stays_counted: Vec<NodeCounts>,
    pub stays: Vec<StayRecord>,
}

#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultRecord {
    pub id: u32,
    pub nodes: Vec<u32>,
    pub entry_exit: Vec<u32>,
    /// Silent robots inside it.
    pub inside: Vec<u32>,
}

#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LostRecord {
    pub robot: u32,
    pub fault: u32,
    pub entry: u32,
    pub path: Vec<u32>,
    pub estimated_exit: Option<u32>,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeCounts {
    pub node: u32,
    #[serde(with = "exact")]
    pub losses: f64,
    #[serde(with = "exact")]
    pub visits: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StayRecord {
    pub robot: u32,
    pub node: u32,
    #[serde(with = "exact")]
    pub heard_share: f64,
}

/// A robot not heard since a restart, and whether the others were planned around it since.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RestartHold {
    pub robot: u32,
    /// When the central resumed.
    #[serde(with = "exact")]
    pub since_s: f64,
    pub planned_around: bool,
}

/// Why a journal cannot be read or resumed from. Nothing is resumed then.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum JournalError {
    /// Not JSON, truncated, a field missing, unknown or of the wrong type (serde_json's message
    /// names the field, line and column).
    #[error("the journal cannot be read: {0}")]
    Decode(String),
    #[error("journal version {found} is not supported: this build reads version {supported}")]
    Version { found: u32, supported: u32 },
    #[error("the journal is of mission `{journal}`, not of `{this}`")]
    OtherMission { journal: String, this: String },
    #[error("the journal's robots {journal:?} are not the mission's {mission:?}")]
    Robots {
        journal: Vec<u32>,
        mission: Vec<u32>,
    },
    #[error("`{field}`: robot R{robot} is not in the mission")]
    UnknownRobot { field: &'static str, robot: u32 },
    #[error("`{field}`: node {node} is not on the map")]
    UnknownNode { field: &'static str, node: u32 },
    #[error("`{field}`: node {node} is listed twice")]
    DuplicateNode { field: &'static str, node: u32 },
    #[error("`{field}`: heading {heading} is not a compass direction 0-7")]
    Heading { field: &'static str, heading: u8 },
    #[error("robot R{robot}: current step {current} is past its {steps} steps")]
    Current {
        robot: u32,
        current: u32,
        steps: usize,
    },
    #[error("`{field}`: {value} is not finite")]
    NotFinite { field: &'static str, value: f64 },
    #[error("communication state: {0}")]
    Communication(#[from] CommStateError),
}

impl Journal {
    /// One line of JSON, newline-terminated.
    pub fn to_bytes(&self) -> Vec<u8> {
        // Only structs, strings, integers and booleans: serde_json cannot fail on them.
        let mut bytes = serde_json::to_vec(self).expect("a journal always serialises");
        bytes.push(b'\n');
        bytes
    }

    /// Reads a journal written by `to_bytes`. The version is checked first, so a journal of
    /// another version is refused as such, whatever its fields.
    pub fn from_bytes(bytes: &[u8]) -> Result<Journal, JournalError> {
        #[derive(Deserialize)]
        struct Header {
            version: u32,
        }
        let decode = |e: serde_json::Error| JournalError::Decode(e.to_string());
        let header: Header = serde_json::from_slice(bytes).map_err(decode)?;
        if header.version != JOURNAL_VERSION {
            return Err(JournalError::Version {
                found: header.version,
                supported: JOURNAL_VERSION,
            });
        }
        serde_json::from_slice(bytes).map_err(decode)
    }
}

impl MissionIdentity {
    /// The identity of `mission` on `map`.
    pub fn of(mission: &Mission, map: &Map) -> Self {
        let mut h = Fnv::new();
        h.str(&map.name);
        h.u32(map.node_count() as u32);
        for node in map.nodes() {
            h.u32(node.id.0);
            h.f64(node.position.x_m);
            h.f64(node.position.y_m);
        }
        h.u32(map.links().len() as u32);
        for link in map.links() {
            h.u32(map.id(link.a).0);
            h.u32(map.id(link.b).0);
        }
        h.u32(map.stations().len() as u32);
        for (station, node) in map.stations() {
            h.u32(station.0);
            h.u32(map.id(*node).0);
        }
        h.str(&mission.name);
        h.u32(mission.robots.len() as u32);
        for task in &mission.robots {
            h.u32(task.id.0);
            h.u32(map.id(task.start).0);
            h.u32(u32::from(task.heading.compass()));
            h.u32(task.workstations.len() as u32);
            for s in &task.workstations {
                h.u32(s.0);
            }
            h.u32(task.rest.0);
        }
        Self {
            mission: mission.name.clone(),
            map: map.name.clone(),
            fingerprint: format!("{:016x}", h.0),
        }
    }

    fn describe(&self) -> String {
        format!("{} on {} ({})", self.mission, self.map, self.fingerprint)
    }
}

/// FNV-1a, 64 bits: stable across builds and platforms, unlike `std`'s hasher.
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }

    fn bytes(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 ^= u64::from(*b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    fn u32(&mut self, v: u32) {
        self.bytes(&v.to_le_bytes());
    }

    fn f64(&mut self, v: f64) {
        self.bytes(&v.to_bits().to_le_bytes());
    }

    fn str(&mut self, s: &str) {
        self.u32(s.len() as u32);
        self.bytes(s.as_bytes());
    }
}

impl ActionRecord {
    fn of(action: crate::plan::Action) -> Self {
        use crate::plan::Action;
        match action {
            Action::Start => Self::Start,
            Action::Wait => Self::Wait,
            Action::Rotate => Self::Rotate,
            Action::Move => Self::Move,
        }
    }

    fn action(self) -> crate::plan::Action {
        use crate::plan::Action;
        match self {
            Self::Start => Action::Start,
            Self::Wait => Action::Wait,
            Self::Rotate => Action::Rotate,
            Self::Move => Action::Move,
        }
    }
}

fn heading(field: &'static str, compass: u8) -> Result<Heading, JournalError> {
    Heading::new(compass).ok_or(JournalError::Heading {
        field,
        heading: compass,
    })
}

#[cfg(test)]
#[path = "journal/tests.rs"]
mod tests;
