//! The Central Control Module (thesis 3.1, 4): the control cycle that ingests localisation,
//! places each robot on a node, tracks each robot's current step, runs the Planning
//! Supervision Sub-Module, replans with TEA* when it asks, and produces each robot's command
//! list (the content of the thesis Fig. 3.10 packet).
//!
//! Pure: the caller passes localisation and time in and carries the command lists out, so the
//! same code drives the simulator, real robots over UDP and the console.
//!
//! Execution semantics: each robot advances through its own steps without waiting for the
//! others. A move step is done when the robot is within `arrived_within_m` of the step's node, a
//! rotate step when its heading is within `heading_within_rad`, a wait step after the nominal
//! step time. So delays and desynchronisation arise as they did on the thesis's floor, and the
//! supervisor must catch them.
//!
//! Communication (thesis 4.2, 5.1): a robot not localised for `lost_after_s` is silent. The
//! Communication Supervision Sub-Module maps the fault; the central stops tracking the silent
//! robot's steps, reserves every node of its last command list (and the node it was last seen
//! on) until a fresh pose shows it elsewhere, locks the fault, replans the others around it and
//! overrules the Planning Supervision until every robot is heard again. A silent robot whose
//! timer (its remaining steps x the step time) runs out gets Recovery Mode.
//!
//! Restart (issue 6): `journal` holds what the central needs to resume after its process is
//! restarted (`Central::journal`, `Central::resume`); a resumed central holds every robot it
//! had connected as silent until a fresh pose shows where it is.

pub mod journal;
pub mod link;
pub mod operator;
mod track;

pub use journal::{Journal, JournalError};
pub use link::Link;
pub use operator::{OperatorError, RecoveryTimer};
pub use track::{RobotTrack, StepDone};

use crate::control::{CommandList, TargetStep};
use crate::geometry::{Heading, NearIndex, Point, Pose};
use crate::map::{Map, NodeIdx};
pub use crate::mission::{LockMode, MoveRests, PlanningWhileLost};
use crate::mission::{Mission, RobotId, SupervisorConfig, SupervisorMode};
use crate::plan::{FleetPlan, PlanError, PlanRequest, PlanStep, Planner, RobotPlan, RobotRequest};
use crate::supervise::association::associate;
use crate::supervise::communication::{CommEvent, CommunicationSupervisor};
use crate::supervise::planning::{self, RobotProgress, Trigger};
use crate::supervise::recovery::RecoveryRules;
use std::collections::{BTreeMap, BTreeSet};

/// Parameters of the control cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct CentralConfig {
    pub supervisor: SupervisorConfig,
    pub fault_cost: f64,
    /// Nominal duration of one plan step (thesis 3.4.4: 5000 ms).
    pub step_time_s: f64,
    /// A robot this close to a step's node has arrived. The robot control stops once within its
    /// TOL_FINDIST (3 cm, thesis 3.4.4) by its own estimate and then holds still, so the central,
    /// which sees the camera's pose, must accept a little more or wait for ever: 4 cm.
    pub arrived_within_m: f64,
    /// A rotate step is done within this heading error: the robot control's THETA_DA (5 degrees,
    /// thesis 3.4.4) plus room for camera jitter and turning slip, for the same reason: 10.
    pub heading_within_rad: f64,
    /// Farther than this from its node and the node's neighbours, a robot is placed afresh.
    pub association_jump_m: f64,
    /// Plan 1-robust (the default; `PlanRequest::one_step_robust`).
    pub one_step_robust: bool,
    /// The mission's `[planner] heuristic_weight` (`PlanRequest::heuristic_weight`).
    pub heuristic_weight: f64,
    /// The mission's planner budget.
    pub plan_budget: crate::plan::Budget,
    /// A robot not localised for this long is inside a communication fault (thesis 4.2: three
    /// localisation cycles, 3 x 170 ms).
    pub lost_after_s: f64,
    /// A connected robot with goals and no plan to them is planned again this often
    /// (`ReplanCause::Stalled`): one step time.
    pub stall_retry_s: f64,
    /// A connected robot with goals that completes no step for this long raises an alarm
    /// (`CentralEvent::Alarm`): 6 step times, half the time that makes a
    /// deadlock of the run (`sim::world::DEADLOCK_AFTER_STEPS`).
    pub watchdog_s: f64,
    /// A lifelong mission's shift (`Mission::lifelong`): robots done are given new tasks.
    pub lifelong: Option<crate::mission::Lifelong>,
}

impl CentralConfig {
    pub fn from_mission(mission: &Mission, map: &Map) -> Self {
        let step_time_s = step_time_s(map, mission.kinematics.linear_speed_mps);
        Self {
            supervisor: mission.supervisor.clone(),
            fault_cost: mission.planner.fault_cost,
            step_time_s,
            stall_retry_s: step_time_s,
            watchdog_s: mission
                .supervisor
                .stuck_alarm_s
                .unwrap_or(WATCHDOG_STEPS * step_time_s),
            arrived_within_m: 0.04,
            heading_within_rad: 10f64.to_radians(),
            association_jump_m: 0.3,
            one_step_robust: mission.planner.one_step_robust,
            heuristic_weight: mission
                .planner
                .heuristic_weight
                .unwrap_or(crate::plan::DEFAULT_HEURISTIC_WEIGHT),
            plan_budget: crate::plan::Budget::of_mission(&mission.planner),
            lost_after_s: LOST_AFTER_S,
            lifelong: mission.lifelong.clone(),
        }
    }
}

/// The progress watchdog of one robot.
#[derive(Clone, Copy, Debug, Default)]
struct Watch {
    since_s: f64,
    alarmed: bool,
    /// When the watchdog last sent robots aside for it (`Central::send_aside`).
    escalated_s: Option<f64>,
}

/// A robot the progress watchdog sent aside: it is planned to `exit`, clear of a robot that has
/// completed no step for `watchdog_s`, until `until_s`, and then back to its goals.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Detour {
    robot: RobotId,
    exit: NodeIdx,
    until_s: f64,
}

/// A body this close to a robot that has completed no step for `watchdog_s` may be what holds
/// it: the circle a turn on the spot sweeps (half the body's diagonal, 7.1 cm) and the other
/// body's own, each robot up to TOL_FINDIST (3 cm, thesis 3.4.4) off its node, and 1 cm. Robots
/// on neighbouring nodes 16 cm apart are within it; the plans hold them there, and the safety
/// scanner then holds the turn (soak case 5541: a robot turning on node 22 for good beside one
/// waiting on node 15 for it to leave).
pub const ASIDE_WITHIN_M: f64 = 0.21;

/// Step times a robot sent aside stays aside.
pub const ASIDE_STEPS: f64 = 3.0;

/// Step times without a completed step that raise the progress watchdog's alarm.
pub const WATCHDOG_STEPS: f64 = 6.0;

/// A node is clear for a robot to move into once every other robot's centre is this far from
/// it: a body length (11 cm, thesis 3.2.1) and 2 cm, so the two bodies cannot touch there.
pub const NODE_CLEAR_M: f64 = 0.13;

/// The robot's body, thesis 3.2.1: 11 cm long, 9 cm wide.
const BODY_LENGTH_M: f64 = 0.11;
const BODY_WIDTH_M: f64 = 0.09;

/// How far a robot strays sideways from the line between two nodes while it drives it (the
/// Velocity Control steers back within this; soak case 9335 measured 1.8 cm).
const LINE_ERROR_M: f64 = 0.02;

/// The node fewest links from `from` that `accept`s, of several as few links away the one
/// nearest `body` (then the lower index); the search goes on only through `passable` nodes
/// (`from` itself always). `None` when no such node is reachable.
fn nearest_by_links(
    map: &Map,
    from: NodeIdx,
    body: Point,
    accept: impl Fn(NodeIdx) -> bool,
    passable: impl Fn(NodeIdx) -> bool,
) -> Option<NodeIdx> {
    let mut seen = vec![false; map.node_count()];
    seen[from.index()] = true;
    let mut level = vec![from];
    while !level.is_empty() {
        let nearest = level.iter().copied().filter(|&n| accept(n)).min_by(|a, b| {
            let (da, db) = (
                map.position(*a).distance_m(body),
                map.position(*b).distance_m(body),
            );
            da.total_cmp(&db).then(a.cmp(b))
        });
        if nearest.is_some() {
            return nearest;
        }
        let mut next = Vec::new();
        for &n in &level {
            for (m, _) in map.neighbours(n) {
                if !seen[m.index()] && passable(m) {
                    seen[m.index()] = true;
                    next.push(m);
                }
            }
        }
        level = next;
    }
    None
}

/// Whether a body at `other` stands where a robot driving from `from` to `to` would sweep it:
/// beside the line ahead of the robot (from half a body behind its centre on), nearer the line
/// than the two half-widths across it and the line error. The other body's width across the
/// line depends on how it is turned: one standing diagonally off its node reaches 7 cm out
/// (soak case 9335: a robot turned 112 degrees 12 cm from the line was clipped; soak case 747:
/// one 10 cm off its node, 12.5 cm from the line).
fn in_the_way_of_move(other: Pose, from: Point, to: Point) -> bool {
    let (dx, dy) = (to.x_m - from.x_m, to.y_m - from.y_m);
    let length_m = dx.hypot(dy);
    if length_m <= f64::EPSILON {
        return false;
    }
    let (ux, uy) = (dx / length_m, dy / length_m);
    let (ox, oy) = (other.x_m - from.x_m, other.y_m - from.y_m);
    let along_m = ox * ux + oy * uy;
    let across_m = (ox * uy - oy * ux).abs();
    // The angle between the other body's length and the line (the sign of Y does not matter).
    let relative = other.theta_rad + uy.atan2(ux);
    let reach_m =
        (BODY_LENGTH_M / 2.0 * relative.sin()).abs() + (BODY_WIDTH_M / 2.0 * relative.cos()).abs();
    along_m > -BODY_LENGTH_M / 2.0
        && along_m < length_m
        && across_m < BODY_WIDTH_M / 2.0 + reach_m + LINE_ERROR_M
}

/// From this many robots the watchdog's escalations are at most one a step time, fleet-wide.
/// In a large fleet some robot is nearly always due, and each escalation replans the whole
/// fleet twice (aside, then back): a 500-robot warehouse mission made 3,778 of them in its first
/// 600 s, 70 with the limit. The soak and safety campaigns (at most 8 robots) were measured
/// with an escalation every cycle, which they keep (on the held-out soak cases 61001-63000 the
/// limit for every fleet failed 7 cases, none a collision, against 8 without).
const ASIDE_LIMITED_FROM_ROBOTS: usize = 20;

/// Thesis 4.2: no localisation for 3 cycles of 170 ms.
pub const LOST_AFTER_S: f64 = 3.0 * 0.170;

/// How long a robot must stay heard after its link is confirmed before the central stops
/// foreseeing retreats from the stations it may still count as tried (`Recovery::tried_alt`):
/// ten times the half second either side waits before it forgets them, so that a robot whose
/// lists were lost now and then has surely heard them for that long.
const ALT_TRIED_FORGET_S: f64 = 5.0;

/// A robot unheard for longer than this (one camera period and a little) is not replanned: a
/// new plan could not reach it, so its old plan, the one it executes, stays in force.
const STALE_AFTER_S: f64 = 0.2;

/// The nominal duration of one plan step: the thesis's 5000 ms (3.4.4), chosen for its
/// 15.6-25 cm links, or longer on a floor whose median link takes longer to cross, so a wait
/// step lasts about as long as a move on any map.
pub fn step_time_s(map: &Map, linear_speed_mps: f64) -> f64 {
    const THESIS_STEP_TIME_S: f64 = 5.0;
    let mut lengths: Vec<f64> = map.links().iter().map(|l| l.length_m).collect();
    lengths.sort_by(f64::total_cmp);
    match lengths.get(lengths.len() / 2) {
        Some(median) if linear_speed_mps > 0.0 => {
            THESIS_STEP_TIME_S.max(1.05 * median / linear_speed_mps)
        }
        _ => THESIS_STEP_TIME_S,
    }
}

/// Why a plan was made.
#[derive(Clone, Debug, PartialEq)]
pub enum ReplanCause {
    /// The mission's first plan.
    Initial,
    /// The Planning Supervision Sub-Module (thesis 4.1) found these conditions.
    Planning(Vec<Trigger>),
    /// The Communication Supervision Sub-Module (thesis 4.2.1): robots went silent.
    RobotsLost(Vec<RobotId>),
    /// Silent robots were heard again.
    RobotsFound(Vec<RobotId>),
    /// Recovery Mode planned a robot's shift of rest station (thesis 5.1).
    Recovery(RobotId),
    /// The time-window lock freed or took entry/exit nodes.
    LockWindow,
    /// An operator asked for it at the console.
    Operator,
    /// A connected robot with goals has had no plan to them (it was planned without them,
    /// cut off by locks or held nodes) since `since_s`: the central tries again.
    Stalled { robot: RobotId, since_s: f64 },
    /// The progress watchdog: `robot` has completed no step since `since_s`, and the robots
    /// beside it are sent aside to these nodes for a while (`Central::send_aside`).
    Watchdog {
        robot: RobotId,
        since_s: f64,
        aside: Vec<(RobotId, NodeIdx)>,
    },
    /// The robots the watchdog sent aside go back to their goals.
    AsideOver,
    /// A lifelong mission gave these robots, done with their tasks, a new one each: the
    /// station's node.
    NewTasks(Vec<(RobotId, NodeIdx)>),
}

/// What the central did, for reports, recordings and the console.
#[derive(Clone, Debug, PartialEq)]
pub enum CentralEvent {
    Replanned {
        t_s: f64,
        cause: ReplanCause,
        makespan: u32,
        priority_raises: u32,
        expansions: u64,
        /// Planned by the complete fallback (`plan::complete`), TEA* having found no plan.
        fallback: bool,
    },
    ReplanFailed {
        t_s: f64,
        cause: ReplanCause,
        error: PlanError,
    },
    StepDone {
        t_s: f64,
        robot: RobotId,
        done: StepDone,
    },
    GoalReached {
        t_s: f64,
        robot: RobotId,
        node: NodeIdx,
    },
    MissionDone {
        t_s: f64,
        robot: RobotId,
    },
    /// The Communication Supervision Sub-Module changed the fault map.
    Communication {
        t_s: f64,
        event: CommEvent,
    },
    /// Recovery Mode sent a silent robot from `from` to the station at `station` along
    /// `steps` (thesis 5.1).
    RecoveryActivated {
        t_s: f64,
        robot: RobotId,
        from: NodeIdx,
        station: NodeIdx,
        steps: Vec<PlanStep>,
    },
    /// A robot fell silent before any pose showed it had the list it was last sent (installed
    /// after its last pose, through a radio that may already have been cut): it may run the
    /// list before, whose Recovery Mode would take it from `from` to `station` along `steps`
    /// when that list's timer runs out. Those nodes are held as a recovery path's are.
    RecoveryForeseen {
        t_s: f64,
        robot: RobotId,
        from: NodeIdx,
        station: NodeIdx,
        steps: Vec<PlanStep>,
    },
    /// The nodes locked for the plans changed (thesis 4.2.1 locking; empty = all unlocked).
    Locks {
        t_s: f64,
        nodes: Vec<NodeIdx>,
    },
    /// Recovery Mode found no station to send a silent robot to.
    RecoveryImpossible {
        t_s: f64,
        robot: RobotId,
    },
    /// The progress watchdog: a connected robot with goals has completed no step since
    /// `since_s` (`CentralConfig::watchdog_s`). Raised once per stall, for the operator.
    Alarm {
        t_s: f64,
        robot: RobotId,
        node: NodeIdx,
        since_s: f64,
    },
    /// A rest station inside a mapped fault was moved to the closest one with communication
    /// (thesis 5.1, after a robot exits a fault).
    RestReassigned {
        t_s: f64,
        robot: RobotId,
        from: NodeIdx,
        to: NodeIdx,
    },
    /// A loss that was a run of lost datagrams, not a fault: the robot was heard again within
    /// `FALSE_LOSS_WITHIN_S` of its last pose, so what its loss mapped was taken back.
    FalseLoss {
        t_s: f64,
        robot: RobotId,
        silent_s: f64,
    },
}

/// Recovery Mode's state for one robot.
#[derive(Clone, Debug)]
struct Recovery {
    rules: RecoveryRules,
    /// When the timer runs out, while the robot is silent.
    deadline_s: Option<f64>,
    /// After an activation: when the robot, had it heard the path as a list, could plan its
    /// next retreat by itself (`Central::foresee_next_retreats`). Not journaled: a resumed
    /// central foresees it at the deadline instead.
    foresee_next_s: Option<f64>,
    /// Stations it was sent to (so a second activation does not send it back).
    tried: Vec<NodeIdx>,
    /// The stations the robot's own Recovery Mode may count as tried instead of `tried`. Each
    /// side forgets its list once the link is back for about half a second, the central on
    /// hearing the robot (`confirm_relinks`), the robot on hearing lists
    /// (`control::recovery::RobotRecovery::link_back`): the two directions of a radio are lost
    /// apart, and a robot is Online for a few cycles after its last list, so either side may
    /// forget while the other keeps (held-out soak cases 12168, 12187, 12552, 12624, 12681:
    /// the central forgot, the robot went on to the next station). Every retreat is foreseen
    /// from this list too, its nodes held, until the link has lasted `ALT_TRIED_FORGET_S`.
    tried_alt: Option<Vec<NodeIdx>>,
    /// When `tried_alt` is forgotten, if the robot stays heard until then.
    tried_alt_until_s: Option<f64>,
    /// The station of the last activation, when the robot was heard again after it: the
    /// robot's own timer runs out a little after the central's, so heard in between it never
    /// planned that retreat nor counted the station as tried (held-out soak case 18265).
    /// Retreats are also foreseen from `tried` and `tried_alt` without it, until `tried_alt`
    /// is forgotten. Not journaled: a resumed central foresees a little less.
    maybe_untried: Option<NodeIdx>,
}

impl Recovery {
    /// The lists of tried stations the robot may hold besides `tried` and `tried_alt`: each of
    /// them without `maybe_untried`, where that differs from both.
    fn untried_variants(&self) -> Vec<Vec<NodeIdx>> {
        let Some(station) = self.maybe_untried else {
            return Vec::new();
        };
        let mut variants: Vec<Vec<NodeIdx>> = Vec::new();
        for tried in std::iter::once(&self.tried).chain(self.tried_alt.as_ref()) {
            let without: Vec<NodeIdx> = tried.iter().copied().filter(|&n| n != station).collect();
            let known = without == self.tried
                || self.tried_alt.as_ref() == Some(&without)
                || variants.contains(&without);
            if !known {
                variants.push(without);
            }
        }
        variants
    }
}

/// The Central Control Module of one mission.
pub struct Central {
    map: Map,
    planner: Planner,
    config: CentralConfig,
    robots: Vec<RobotTrack>,
    /// Replans the Planning Supervision asked for (the thesis's "supervisor interventions").
    planning_interventions: u32,
    /// Replans the Communication Supervision asked for.
    communication_interventions: u32,
    comm: CommunicationSupervisor,
    recovery: Vec<Recovery>,
    recovery_activations: u32,
    recovered_robots: BTreeSet<RobotId>,
    /// Entry/exit nodes the window lock holds now (to replan when they change).
    window_locks: Vec<NodeIdx>,
    /// Stations no robot works at (for moving a rest station out of a fault).
    free_stations: Vec<NodeIdx>,
    /// The nodes locked in the last plan.
    locked: Vec<NodeIdx>,
    false_losses: u32,
    /// Plans refused because they broke the planner's rules (`plan::verify`; must stay 0).
    plans_refused: u32,
    /// The mission's clock minus this process's: 0 until a resume from a journal, then how
    /// much mission time had passed when this clock started (journaled, so it adds up across
    /// restarts; `Central::mission_time_s`).
    mission_clock_offset_s: f64,
    /// No stall retry (`stalled`) before this time.
    stall_retry_at_s: f64,
    /// In a large fleet the watchdog sends robots aside at most once a step time, fleet-wide
    /// (`send_aside`, `ASIDE_LIMITED_FROM_ROBOTS`): not before this time.
    aside_at_s: f64,
    /// Per robot (mission order), the progress watchdog: since when it has completed no step
    /// (its last step, or when it was last silent, done or resumed), and whether its alarm for
    /// that stall was raised.
    watch: Vec<Watch>,
    /// Robots the watchdog sent aside, while they stay aside.
    detours: Vec<Detour>,
    /// Per robot (mission order), the step it was held before last cycle (`node_ahead_taken`):
    /// until released, that move has not begun, wherever the robot's pose drifts.
    held_at: Vec<Option<usize>>,
    /// Which mission this is, for its journal.
    identity: journal::MissionIdentity,
    events: Vec<CentralEvent>,
}

impl Central {
    /// Plans the mission from the robots' start states at time `now_s`.
    pub fn new(map: Map, mission: &Mission, now_s: f64) -> Result<Self, PlanError> {
        let config = CentralConfig::from_mission(mission, &map);
        Self::with_config(map, mission, config, now_s)
    }

    /// As `new`, with the cycle's parameters given.
    pub fn with_config(
        map: Map,
        mission: &Mission,
        config: CentralConfig,
        now_s: f64,
    ) -> Result<Self, PlanError> {
        let mut central = Self::unplanned(map, mission, config);
        central.replan(ReplanCause::Initial, now_s)?;
        Ok(central)
    }

    /// The central of `mission` before its first plan: robots at their starts, nothing learned.
    fn unplanned(map: Map, mission: &Mission, config: CentralConfig) -> Self {
        let mut planner = Planner::new(&map);
        planner.set_budget(config.plan_budget);
        let robots = mission
            .robots
            .iter()
            .map(|task| {
                let goals = task.goal_nodes(&map);
                let p = map.position(task.start);
                RobotTrack::new(
                    task.id,
                    Pose::new(p.x_m, p.y_m, task.heading.to_radians()),
                    task.start,
                    goals,
                )
            })
            .collect();
        let recovery = mission
            .robots
            .iter()
            .map(|task| Recovery {
                rules: RecoveryRules::for_robot(mission, &map, task.id),
                deadline_s: None,
                foresee_next_s: None,
                tried: Vec::new(),
                tried_alt: None,
                tried_alt_until_s: None,
                maybe_untried: None,
            })
            .collect();
        let workstations: Vec<NodeIdx> = mission
            .robots
            .iter()
            .flat_map(|t| t.workstations.iter().filter_map(|s| map.station_node(*s)))
            .collect();
        let free_stations = map
            .stations()
            .values()
            .copied()
            .filter(|n| !workstations.contains(n))
            .collect();
        let comm = CommunicationSupervisor::new(&map);
        let identity = journal::MissionIdentity::of(mission, &map);
        Self {
            map,
            planner,
            config,
            robots,
            planning_interventions: 0,
            communication_interventions: 0,
            comm,
            recovery,
            recovery_activations: 0,
            recovered_robots: BTreeSet::new(),
            window_locks: Vec::new(),
            free_stations,
            locked: Vec::new(),
            false_losses: 0,
            plans_refused: 0,
            mission_clock_offset_s: 0.0,
            stall_retry_at_s: 0.0,
            aside_at_s: 0.0,
            watch: vec![Watch::default(); mission.robots.len()],
            detours: Vec::new(),
            held_at: vec![None; mission.robots.len()],
            identity,
            events: Vec::new(),
        }
    }

    pub fn robots(&self) -> &[RobotTrack] {
        &self.robots
    }

    /// The cycle's parameters.
    pub fn config(&self) -> &CentralConfig {
        &self.config
    }

    pub fn planning_interventions(&self) -> u32 {
        self.planning_interventions
    }

    pub fn communication_interventions(&self) -> u32 {
        self.communication_interventions
    }

    pub fn recovery_activations(&self) -> u32 {
        self.recovery_activations
    }

    /// Plans the planner made that `plan::verify` refused (a fault of ours: must be 0).
    pub fn plans_refused(&self) -> u32 {
        self.plans_refused
    }

    /// Losses taken back because the robot was heard again too soon to have been in a fault.
    pub fn false_losses(&self) -> u32 {
        self.false_losses
    }

    /// Robots Recovery Mode moved that were heard again afterwards.
    pub fn recovered_robots(&self) -> usize {
        self.recovered_robots.len()
    }

    /// The Communication Supervision Sub-Module: fault map and silent robots.
    pub fn communication(&self) -> &CommunicationSupervisor {
        &self.comm
    }

    /// Takes the events recorded since the last call.
    pub fn drain_events(&mut self) -> Vec<CentralEvent> {
        std::mem::take(&mut self.events)
    }

    /// Every robot has finished its mission, and none waits, silent, for Recovery Mode: a robot
    /// that went silent at rest is not done until it is brought back (thesis 5.1).
    pub fn all_done(&self) -> bool {
        self.robots
            .iter()
            .zip(&self.recovery)
            .all(|(r, recovery)| r.done && !(r.is_silent() && recovery.deadline_s.is_some()))
    }

    /// A localisation for `robot` (thesis 3.3, every 170 ms). Unknown robots are ignored.
    pub fn localise(&mut self, robot: RobotId, pose: Pose, now_s: f64) {
        let Some(i) = self.robots.iter().position(|r| r.id == robot) else {
            return;
        };
        // A Recovery Mode timer that ran out before this pose came is acted on first, as a
        // cycle between the two would have: the robot's own timer, no earlier, may have sent
        // it on its path by now, and the central predicts that path before it hears where the
        // robot is (soak case 1599: a central back from an outage heard a robot 30 ms before
        // its first cycle, 4 s after the robot planned its path).
        if self.recovery_due(i, now_s) {
            self.recover(i, now_s);
        }
        let (map, config) = (&self.map, &self.config);
        let silent_s = now_s - self.robots[i].seen_s;
        let track = &mut self.robots[i];
        // Not heard since a restart of the central: its silence was the central's, not a fault's.
        let restart_hold = track.link.held_since_restart().is_some();
        // After a silence the node it was last heard on says nothing about where it is now
        // (it may be several links on), so it is placed on the nearest node of the whole map.
        // After a restart it says as much as ever: a robot farther on is placed afresh anyway.
        let last_node = (!track.is_silent() || restart_hold).then_some(track.node);
        track.node = associate(map, pose.position(), last_node, config.association_jump_m);
        track.pose = pose;
        track.seen_s = now_s;
        // A relink still to be confirmed is not trusted yet (`confirm_relinks`); the first
        // frame after a silence opens one below.
        if track.link.trusted() {
            track.trusted_s = now_s;
        }
        // Heard for the first time after Recovery Mode sent it off silent from the start: the
        // station in front of its mission was only where it could be heard, and it is heard
        // now, so it goes on with the mission from here (see `recover_due`). Kept, it would
        // send the robot to a station another may rest on for good (soak case 5343). A robot
        // whose mission was already over (at rest from the start) has only that station left:
        // it is its new rest station, as for a robot heard before (thesis 5.1).
        if !track.heard() && track.link.recovering() && track.goals.len() > 1 {
            track.goals.remove(0);
        }
        let recovering = track.link.recovering();
        let node = track.node;
        let events = if restart_hold {
            // Heard after the restart: positive evidence of where it is. It kept to its list
            // meanwhile, so the steps before this node are done. While the others still follow
            // the plan made with it, it goes on with that plan; once they were planned around
            // it, it is replanned as a robot heard again after a silence is, its held nodes
            // kept until the link is confirmed (`Link::heard_again`).
            track.link.heard_again(now_s + config.lost_after_s);
            let caught_up = track.catch_up(node, now_s);
            self.push_steps_done(robot, &caught_up, now_s);
            let recovery = &mut self.recovery[i];
            recovery.deadline_s = None;
            recovery.foresee_next_s = None;
            if recovering {
                self.recovered_robots.insert(robot);
            }
            // It was connected when the central stopped, and is now: no fault to correct.
            self.comm.observe_connected(robot, node)
        } else if track.is_silent() {
            // Heard again: positive evidence of where it is (thesis 4.2.1 correction), and it
            // is planned again at once. One frame heard through a flickering link says where
            // the robot is, not that the new list will reach it: until it has stayed heard for
            // as long as a loss takes, the nodes it held are remembered, and held again if it
            // falls silent (it may still be driving its old list).
            track.link.heard_again(now_s + config.lost_after_s);
            let caught_up = track.catch_up(node, now_s);
            self.push_steps_done(robot, &caught_up, now_s);
            let recovery = &mut self.recovery[i];
            recovery.deadline_s = None;
            recovery.foresee_next_s = None;
            if recovering {
                self.recovered_robots.insert(robot);
            }
            // Lost again before the link is confirmed, the robot may yet have heard lists for
            // long enough to forget the stations it tried.
            if !recovery.tried.is_empty() && recovery.tried_alt.is_none() {
                recovery.tried_alt = Some(Vec::new());
            }
            if recovering {
                recovery.maybe_untried = recovery.tried.last().copied();
            }
            // Random datagram loss makes a few losses an hour (3 frames in a row go at 10 %
            // loss about 20 times an hour): heard again this soon, it never left radio, so its
            // loss maps no fault and costs its node nothing (eq. 4.2), whoever else is silent.
            let taken_back = if silent_s <= FALSE_LOSS_WITHIN_S {
                self.comm.take_back(robot, node)
            } else {
                None
            };
            match taken_back {
                Some(events) => {
                    self.false_losses += 1;
                    self.events.push(CentralEvent::FalseLoss {
                        t_s: now_s,
                        robot,
                        silent_s,
                    });
                    events
                }
                None => self.comm.robot_found(robot, node),
            }
        } else {
            track.link.first_heard();
            self.comm.observe_connected(robot, node)
        };
        for event in events {
            self.events
                .push(CentralEvent::Communication { t_s: now_s, event });
        }
    }

    /// Records the steps `robot` completed, with the goals and mission ends among them.
    fn push_steps_done(&mut self, robot: RobotId, steps: &[StepDone], now_s: f64) {
        for &done in steps {
            self.events.push(CentralEvent::StepDone {
                t_s: now_s,
                robot,
                done,
            });
            if let Some(node) = done.goal {
                self.events.push(CentralEvent::GoalReached {
                    t_s: now_s,
                    robot,
                    node,
                });
            }
            if done.mission_done {
                self.events
                    .push(CentralEvent::MissionDone { t_s: now_s, robot });
            }
        }
    }

    /// One control cycle (thesis 3.4.2: every 80 ms): advance steps, supervise, maybe replan, and
    /// return every robot's command list.
    pub fn cycle(&mut self, now_s: f64) -> Vec<(RobotId, CommandList)> {
        self.separate_shared_nodes();
        let mut communication_cause = None;
        let lost = self.detect_losses(now_s);
        // Taken before the relinks are confirmed: a cycle that comes late (a busy process
        // over UDP) may confirm a relink in the cycle that first sees it, and the robot heard
        // again is still replanned.
        let found: Vec<RobotId> = self
            .robots
            .iter_mut()
            .filter(|t| t.link.replan_due())
            .map(|t| {
                t.link.replanned();
                t.id
            })
            .collect();
        self.confirm_relinks(now_s);
        if !lost.is_empty() {
            communication_cause = Some(ReplanCause::RobotsLost(lost));
        }
        if !found.is_empty() {
            self.reassign_rests_in_faults(Some(&found), now_s);
            communication_cause = Some(ReplanCause::RobotsFound(found));
        } else if communication_cause.is_some()
            && self.config.supervisor.move_rests == MoveRests::All
        {
            // A new loss maps a fault too: move every rest station it now covers.
            self.reassign_rests_in_faults(None, now_s);
        }
        // Every robot whose timer has run out, in one cycle: their own timers ran out too (a
        // central resumed after an outage may find several due at once, held-out soak case
        // 12139), and the replan is named after the first.
        let mut recovered = None;
        while let Some(robot) = self.recover_due(now_s) {
            recovered.get_or_insert(robot);
        }
        self.foresee_next_retreats(now_s);
        if let Some(robot) = recovered {
            communication_cause = Some(ReplanCause::Recovery(robot));
        }
        if communication_cause.is_none() && self.config.supervisor.lock_mode == LockMode::Window {
            let window = self.window_entries(now_s);
            if window != self.window_locks {
                communication_cause = Some(ReplanCause::LockWindow);
            }
        }
        for track in self.robots.iter_mut().filter(|t| !t.is_silent()) {
            for done in track.advance(&self.map, &self.config, now_s) {
                self.events.push(CentralEvent::StepDone {
                    t_s: now_s,
                    robot: track.id,
                    done,
                });
                if let Some(node) = done.goal {
                    self.events.push(CentralEvent::GoalReached {
                        t_s: now_s,
                        robot: track.id,
                        node,
                    });
                }
                let shift_on = (self.config.lifelong.as_ref()).is_some_and(|l| l.on_shift(now_s));
                if done.mission_done && !shift_on {
                    self.events.push(CentralEvent::MissionDone {
                        t_s: now_s,
                        robot: track.id,
                    });
                }
            }
        }
        let new_tasks = self.give_new_tasks(now_s);
        if let Some(cause) = communication_cause {
            self.communication_interventions += 1;
            // A failed replan keeps the old plans; robots the planner cannot route hold still.
            let _ = self.replan(cause, now_s);
        } else if !new_tasks.is_empty() {
            // The mission's own replan, not a supervisor's intervention. A failed one leaves
            // the robots with their new goals and no plan to them: the stall retry asks again.
            let _ = self.replan(ReplanCause::NewTasks(new_tasks), now_s);
        } else if !self.robots.iter().any(|t| t.link.is_lost())
            || self.config.supervisor.planning_while_lost == PlanningWhileLost::Connected
        {
            // Thesis 4.2 overrules the Planning Supervision while a robot is silent; by default
            // it keeps watching the connected robots (`PlanningWhileLost`).
            let triggers = {
                let fleet: Vec<RobotProgress> = self
                    .robots
                    .iter()
                    .filter(|r| !r.is_silent())
                    .map(RobotTrack::progress)
                    .collect();
                planning::check(&self.map, &self.config.supervisor, &fleet)
            };
            if !triggers.is_empty() {
                self.planning_interventions += 1;
                // A failed replan keeps the old plans; the next cycle asks again.
                let _ = self.replan(ReplanCause::Planning(triggers), now_s);
            } else if let Some(cause) = self.stalled(now_s) {
                self.planning_interventions += 1;
                self.stall_retry_at_s = now_s + self.config.stall_retry_s;
                let _ = self.replan(cause, now_s);
            }
        }
        // The watchdog's escalation sends the robots beside a stuck one aside. (Replanning with
        // the stuck robot planned first made the random fault runs worse, `AGV_FAULT_CASES=1000`:
        // 32 failures of 1009 against 29 without; the Planning Supervision already raises it.)
        let stuck = self.watchdog(now_s);
        self.end_detours(now_s);
        let limited = self.robots.len() >= ASIDE_LIMITED_FROM_ROBOTS;
        if let Some((i, since_s)) = stuck.filter(|_| !limited || now_s >= self.aside_at_s) {
            self.aside_at_s = now_s + self.config.step_time_s;
            self.send_aside(i, since_s, now_s);
        }
        self.stop_short_of_unplanned_drives(now_s);
        // Beyond the thesis: a move starts only once the node ahead is clear of every other
        // robot heard. A plan lets a robot enter a node one step after another left it, and
        // the Planning Supervision lets the other run a step late (condition 2); a move takes
        // time, so at that limit the two bodies would still meet at the node.
        let holds = self.holds();
        for ((held_at, track), &hold) in self.held_at.iter_mut().zip(&mut self.robots).zip(&holds) {
            if held_at.is_some() && !hold {
                track.hold_ended(now_s);
            }
            *held_at = hold.then_some(track.current);
        }
        self.robots
            .iter()
            .zip(holds)
            .map(|(r, hold)| {
                let list = if hold {
                    r.hold_list(&self.map)
                } else {
                    r.command_list(&self.map)
                };
                (r.id, list)
            })
            .collect()
    }

    /// A connected robot whose plan was kept through a replan (cut off on a locked node, see
    /// `replan`) was planned with the silent robots' lists as they were. Replans keep every
    /// robot out of the nodes held for silent robots, as they are locked; a kept plan is
    /// stopped short of them here, and the robot holds where it is until the silent robot is
    /// heard again:
    /// - always short of where a silent robot drives as no plan foresaw: the path of one in
    ///   Recovery Mode (it planned that path alone, thesis 5.1), or the start of one never
    ///   heard (it got no list; soak case 91);
    /// - short of the nodes of a silent robot's list, which it runs at its own pace (thesis
    ///   3.4.3; soak case 474). A robot standing on a node of that list is in the silent
    ///   robot's way: its kept plan, made with that list, is its way out, so it is stopped
    ///   only short of the nodes the silent robot passes before reaching it, where the two
    ///   would meet head on (soak case 31).
    fn stop_short_of_unplanned_drives(&mut self, now_s: f64) {
        let Some(avoid) = self.ways_of_silent_robots() else {
            return;
        };
        let within_m = self.config.arrived_within_m;
        for (track, avoid) in self.robots.iter_mut().zip(avoid) {
            if !track.is_silent() {
                track.stop_short_of(&avoid, &self.map, within_m, now_s);
            }
        }
    }

    /// Per robot, the nodes a silent robot may drive onto before it: every node of one whose
    /// list is unknown (in Recovery Mode, or never heard), and of a known list the nodes it
    /// reaches before the robot's own node. `None` when nobody is silent.
    fn ways_of_silent_robots(&self) -> Option<Vec<BTreeSet<NodeIdx>>> {
        let mut unforeseen = BTreeSet::new();
        // Per silent robot running its list: each node it holds, with the place in its list
        // where it reaches it (0: where it is, or held from before).
        let mut lists: Vec<std::collections::BTreeMap<NodeIdx, usize>> = Vec::new();
        for track in &self.robots {
            if !track.is_silent() {
                continue;
            }
            if track.link.recovering() {
                unforeseen.insert(track.node);
                unforeseen.extend(track.remaining_nodes());
                // Lost again before its link was trusted, it may still run the path it was
                // on: those nodes are held (`RobotTrack::hold`) and no less in its way.
                unforeseen.extend(track.reserved_nodes());
            } else if !track.heard() {
                unforeseen.insert(track.node);
            } else {
                let mut order = std::collections::BTreeMap::from([(track.node, 0)]);
                for (place, n) in track.remaining_nodes().into_iter().enumerate() {
                    order.entry(n).or_insert(place + 1);
                }
                for n in track.reserved_nodes() {
                    order.entry(n).or_insert(0);
                }
                lists.push(order);
            }
        }
        if unforeseen.is_empty() && lists.is_empty() {
            return None;
        }
        let per_robot = self
            .robots
            .iter()
            .map(|track| {
                let mut avoid = unforeseen.clone();
                for order in &lists {
                    let reached_at = order.get(&track.node).copied().unwrap_or(usize::MAX);
                    avoid.extend(
                        order
                            .iter()
                            .filter(|&(_, &place)| place < reached_at)
                            .map(|(&n, _)| n),
                    );
                }
                avoid
            })
            .collect();
        Some(per_robot)
    }

    /// A lifelong mission, within its shift: every connected robot done with its tasks is given
    /// the next of its stream (`Lifelong::task`, numbered by the goals it has reached), on a
    /// station no other robot is bound for or stands on. Returns the robots and their new goals.
    fn give_new_tasks(&mut self, now_s: f64) -> Vec<(RobotId, NodeIdx)> {
        let Some(lifelong) = self.config.lifelong.as_ref() else {
            return Vec::new();
        };
        let due = |t: &RobotTrack| t.done && t.heard() && !t.is_silent() && !t.held_by_operator;
        if !lifelong.on_shift(now_s) || !self.robots.iter().any(due) {
            return Vec::new();
        }
        let mut taken: BTreeSet<NodeIdx> = self
            .robots
            .iter()
            .flat_map(|t| t.goals.iter().copied().chain([t.node]))
            .collect();
        taken.extend(self.detours.iter().map(|d| d.exit));
        let mut given = Vec::new();
        for track in self.robots.iter_mut().filter(|t| due(t)) {
            let map = &self.map;
            let refused = |s| map.station_node(s).is_none_or(|n| taken.contains(&n));
            let Some(node) = lifelong
                .task(track.id, track.goals_reached, refused)
                .and_then(|s| map.station_node(s))
            else {
                continue;
            };
            taken.insert(node);
            track.reopen(vec![node]);
            given.push((track.id, node));
        }
        given
    }

    /// The progress watchdog: every connected robot with goals that has completed no step for
    /// `watchdog_s` since its last step (or since it was last silent, done or resumed) raises
    /// its alarm, once per stall. Thesis 4.1's conditions watch robots against each other; this
    /// watches each against the clock, so a robot the others wait for is not forgotten.
    ///
    /// Returns the first robot due for an escalation (`send_aside`): stuck for `watchdog_s`,
    /// and for as long again since its last escalation.
    fn watchdog(&mut self, now_s: f64) -> Option<(usize, f64)> {
        let mut due = None;
        for (i, (track, watch)) in self.robots.iter().zip(&mut self.watch).enumerate() {
            if track.is_silent()
                || track.done
                || track.held_by_operator
                || track.goals.is_empty()
                || !track.heard()
            {
                *watch = Watch {
                    since_s: now_s,
                    ..Watch::default()
                };
                continue;
            }
            if track.last_step_s > watch.since_s {
                *watch = Watch {
                    since_s: track.last_step_s,
                    ..Watch::default()
                };
            }
            let last_s = watch.escalated_s.unwrap_or(watch.since_s);
            if now_s - last_s < self.config.watchdog_s {
                continue;
            }
            if due.is_none() {
                due = Some((i, watch.since_s));
            }
            if watch.alarmed {
                continue;
            }
            watch.alarmed = true;
            self.events.push(CentralEvent::Alarm {
                t_s: now_s,
                robot: track.id,
                node: track.node,
                since_s: watch.since_s,
            });
        }
        due
    }

    /// The watchdog's escalation for robot `i`, stuck since `since_s`: every connected robot
    /// whose body is within `ASIDE_WITHIN_M` of it is sent to the nearest node clear of it
    /// (`aside_exit`) for `ASIDE_STEPS` step times, and the fleet is replanned. A turn on the
    /// spot sweeps a circle the planner does not model (it keeps robots off each other's nodes,
    /// not out of each other's reach), so a robot can be planned to wait beside one that must
    /// turn first, and the safety scanner holds the turn as long as it waits: every replan
    /// finds the same plan. A robot at rest goes back to its station afterwards.
    fn send_aside(&mut self, i: usize, since_s: f64, now_s: f64) {
        self.watch[i].escalated_s = Some(now_s);
        let stuck = &self.robots[i];
        let (stuck_id, body) = (stuck.id, stuck.pose.position());
        let mut aside = Vec::new();
        for j in 0..self.robots.len() {
            let other = &self.robots[j];
            if j == i
                || other.is_silent()
                || other.held_by_operator
                || !other.heard()
                || other.pose.position().distance_m(body) > ASIDE_WITHIN_M
                || self.detours.iter().any(|d| d.robot == other.id)
            {
                continue;
            }
            let Some(exit) = self.aside_exit(i, j, &aside) else {
                continue;
            };
            aside.push((other.id, exit));
        }
        if aside.is_empty() {
            return;
        }
        let until_s = now_s + ASIDE_STEPS * self.config.step_time_s;
        let kept = self.detours.len();
        for &(robot, exit) in &aside {
            if let Some(track) = self.robots.iter_mut().find(|t| t.id == robot) {
                if track.done {
                    let rest = track.node;
                    track.reopen(vec![rest]);
                }
            }
            self.detours.push(Detour {
                robot,
                exit,
                until_s,
            });
        }
        self.planning_interventions += 1;
        let cause = ReplanCause::Watchdog {
            robot: stuck_id,
            since_s,
            aside,
        };
        if self.replan(cause, now_s).is_err() {
            // Aside, they would hold a way some robot needs for good: they stay where they are.
            self.detours.truncate(kept);
        }
    }

    /// Where robot `j` goes aside for robot `i`: the node fewest links from it (then nearest
    /// its body) whose centre is farther than `ASIDE_WITHIN_M` from robot `i`'s body, reached
    /// without crossing a locked node, a silent robot's held node or robot `i`'s node, and on
    /// which no robot stands, ends, or is sent aside to; not on robot `i`'s remaining path.
    fn aside_exit(&self, i: usize, j: usize, aside: &[(RobotId, NodeIdx)]) -> Option<NodeIdx> {
        let (stuck, mover) = (&self.robots[i], &self.robots[j]);
        let body = stuck.pose.position();
        let mut closed: BTreeSet<NodeIdx> = self.locked.iter().copied().collect();
        closed.insert(stuck.node);
        for track in self.robots.iter().filter(|t| t.is_silent()) {
            closed.insert(track.node);
            closed.extend(track.reserved_nodes());
            closed.extend(track.remaining_nodes());
        }
        let mut taken: BTreeSet<NodeIdx> = stuck.remaining_nodes().into_iter().collect();
        taken.extend(stuck.goals.iter().copied());
        taken.extend(aside.iter().map(|&(_, exit)| exit));
        taken.extend(self.detours.iter().map(|d| d.exit));
        for (k, track) in self.robots.iter().enumerate() {
            if k != j {
                taken.insert(track.node);
                taken.extend(track.goals.last().copied());
            }
        }
        let clear = |n: NodeIdx| self.map.position(n).distance_m(body) > ASIDE_WITHIN_M;
        nearest_by_links(
            &self.map,
            mover.node,
            mover.pose.position(),
            |n| clear(n) && !taken.contains(&n) && !closed.contains(&n),
            |n| !closed.contains(&n),
        )
    }

    /// Robots sent aside whose time is up go back to their goals: the fleet is replanned.
    fn end_detours(&mut self, now_s: f64) {
        let before = self.detours.len();
        self.detours.retain(|d| now_s < d.until_s);
        if self.detours.len() == before {
            return;
        }
        self.planning_interventions += 1;
        // A failed replan keeps the plans to the exits; the stall retry asks again.
        let _ = self.replan(ReplanCause::AsideOver, now_s);
    }

    /// The first connected robot that has done every step of its plan with goals left, for
    /// `stall_retry_s` and since the last retry: a plan to its goals may be possible now (a
    /// lock lifted, a robot moved off its goal). The Planning Supervision does not see such a
    /// robot (`RobotProgress::plan_over`), so without this it would wait for good.
    fn stalled(&self, now_s: f64) -> Option<ReplanCause> {
        // While a robot is silent, its loss, its return and its Recovery Mode replan anyway;
        // retries then made robots' own recovery paths differ from the central's prediction
        // (random fault case 91 of `tests/fault_safety.rs`).
        if now_s < self.stall_retry_at_s || self.robots.iter().any(|t| t.is_silent()) {
            return None;
        }
        self.robots
            .iter()
            .find(|t| {
                t.heard()
                    && !t.is_silent()
                    && !t.done
                    && !t.held_by_operator
                    && !t.goals.is_empty()
                    && t.current >= t.steps.len()
                    && now_s - t.step_started_s >= self.config.stall_retry_s
            })
            .map(|t| ReplanCause::Stalled {
                robot: t.id,
                since_s: t.step_started_s,
            })
    }

    /// Per robot (mission order), whether it is held this cycle (`node_ahead_taken`). The
    /// bodies and the moves under way are indexed once, so a cycle costs about linear time in
    /// robots, not a pass over the fleet for each robot (500 robots: a quarter of a million
    /// distance checks a cycle).
    fn holds(&self) -> Vec<bool> {
        let bodies = NearIndex::new(self.robots.iter().map(|r| r.pose.position()));
        let mut moves_into: BTreeMap<NodeIdx, Vec<usize>> = BTreeMap::new();
        for (j, other) in self.robots.iter().enumerate() {
            if let Some(step) = other.steps.get(other.current) {
                if step.action == crate::plan::Action::Move {
                    moves_into.entry(step.node).or_default().push(j);
                }
            }
        }
        let mut near = Vec::new();
        (0..self.robots.len())
            .map(|i| self.node_ahead_taken(i, &bodies, &moves_into, &mut near))
            .collect()
    }

    /// Whether robot `i` is about to begin a move into a node that another robot's body, as
    /// last seen, is still within `NODE_CLEAR_M` of, or that takes it past such a body.
    /// `bodies` indexes every robot's last-seen centre, `moves_into` the robots whose current
    /// step is a move, by the node it moves into; `near` is scratch.
    fn node_ahead_taken(
        &self,
        i: usize,
        bodies: &NearIndex,
        moves_into: &BTreeMap<NodeIdx, Vec<usize>>,
        near: &mut Vec<usize>,
    ) -> bool {
        // Part of the supervision: `mode = "off"` runs the plans unwatched, as the thesis's
        // supervisor-off comparison does.
        if self.config.supervisor.mode == SupervisorMode::Off {
            return false;
        }
        let track = &self.robots[i];
        // A robot not heard since a restart is probably still listening: it is held as it
        // would have been, from where it was last seen.
        let ahead = if track.link.held_since_restart().is_some() {
            track.move_not_begun_if_heard(&self.map, self.config.arrived_within_m)
        } else {
            track.move_not_begun(&self.map, self.config.arrived_within_m)
        };
        // Held last cycle at this step, it has not begun the move, though its pose may have
        // drifted past `arrived_within_m` of the node it holds on: released then, it crept a
        // little further at every release (soak case 9335).
        let ahead = ahead.or_else(|| {
            let step = track.steps.get(track.current)?;
            (!track.is_silent()
                && self.held_at[i] == Some(track.current)
                && step.action == crate::plan::Action::Move)
                .then_some(step.node)
        });
        let Some(ahead) = ahead else {
            return false;
        };
        let at = self.map.position(ahead);
        let here = track.pose.position();
        // Every body within `NODE_CLEAR_M` of the node or in the way of the move is within
        // this reach of the robot's centre (`in_the_way_of_move`: at most half a body behind,
        // the move's length ahead, and a body's width, a body's reach and the line error across).
        let reach_m =
            here.distance_m(at) + NODE_CLEAR_M + BODY_LENGTH_M + BODY_WIDTH_M + LINE_ERROR_M;
        bodies.within_x(here, reach_m, near);
        let taken = |j: usize| j != i && self.robots[j].heard();
        near.iter().any(|&j| {
            let other = &self.robots[j];
            taken(j)
                && (other.pose.position().distance_m(at) < NODE_CLEAR_M
                    || in_the_way_of_move(other.pose, here, at))
        }) || moves_into.get(&ahead).is_some_and(|movers| {
            movers
                .iter()
                .any(|&j| taken(j) && self.moving_into(j, ahead, i))
        })
    }

    /// Whether connected robot `j`'s current step is a move into `node` that goes before robot
    /// `i`'s: begun already, or not begun and `j` comes first in mission order. Two robots more
    /// than `NODE_CLEAR_M` from a node could begin their moves into it in the same second, out
    /// of step while the Planning Supervision was overruled by a silent robot (thesis 4.2), and
    /// meet there (Test G seed 1787 with the plan-run-out hold).
    fn moving_into(&self, j: usize, node: NodeIdx, i: usize) -> bool {
        let other = &self.robots[j];
        let Some(step) = other.steps.get(other.current) else {
            return false;
        };
        if other.is_silent() || other.done || step.action != crate::plan::Action::Move {
            return false;
        }
        let not_begun = other
            .move_not_begun(&self.map, self.config.arrived_within_m)
            .is_some()
            || self.held_at[j] == Some(other.current);
        step.node == node && (!not_begun || j < i)
    }

    /// Two connected robots that the association puts on one node, each short of it on another
    /// link (held there by each other's scanner field), cannot both be planned from it: the
    /// planner refuses the request and the Planning Supervision's condition 3 asks again every
    /// cycle (held-out soak case 23212: R5 8.4 cm from node 18 toward 12, R6 8.8 cm from it
    /// toward 42, for good). The farther one belongs to the other end of its link, the free
    /// neighbour nearest its body, while they share the node.
    fn separate_shared_nodes(&mut self) {
        // One pass: the first connected robot on each node (a fleet of hundreds each cycle).
        let mut first_on: BTreeMap<NodeIdx, usize> = BTreeMap::new();
        for i in 0..self.robots.len() {
            if self.robots[i].is_silent() {
                continue;
            }
            let node = self.robots[i].node;
            let Some(&j) = first_on.get(&node) else {
                first_on.insert(node, i);
                continue;
            };
            let from_node = |k: usize| {
                self.map
                    .position(node)
                    .distance_m(self.robots[k].pose.position())
            };
            let farther = if (from_node(i), i) > (from_node(j), j) {
                i
            } else {
                j
            };
            let body = self.robots[farther].pose.position();
            let taken: BTreeSet<NodeIdx> = self.robots.iter().map(|t| t.node).collect();
            let other_end = self
                .map
                .neighbours(node)
                .map(|(n, _)| n)
                .filter(|n| !taken.contains(n))
                .min_by(|a, b| {
                    let (da, db) = (
                        self.map.position(*a).distance_m(body),
                        self.map.position(*b).distance_m(body),
                    );
                    da.total_cmp(&db).then(a.cmp(b))
                });
            if let Some(n) = other_end {
                self.robots[farther].node = n;
                // The one left on the node is its first robot now.
                first_on.insert(node, if farther == i { j } else { i });
            }
        }
    }

    /// Plans every robot from where it stands now (thesis 4.1: all plans restart at k = 0).
    /// Silent robots (and robots not heard for a moment) keep their plans: the others are
    /// planned around their reserved nodes and the locked faults. So does a robot the planner
    /// cannot route now.
    fn replan(&mut self, cause: ReplanCause, now_s: f64) -> Result<(), PlanError> {
        self.separate_shared_rests(now_s);
        let stale: Vec<bool> = self
            .robots
            .iter()
            .map(|r| {
                r.is_silent()
                    || (!matches!(cause, ReplanCause::Initial) && now_s - r.seen_s > STALE_AFTER_S)
            })
            .collect();
        let mut locked: BTreeSet<NodeIdx> = self.comm.locked_nodes().into_iter().collect();
        for (track, &stale) in self.robots.iter().zip(&stale) {
            if stale {
                locked.insert(track.node);
                locked.extend(track.reserved_nodes());
                // A robot unheard for a moment (a lost frame) is no silent robot: nothing is
                // reserved for it, but it drives on along its list all the same (soak case 480:
                // only its node was locked, and the replan sent another robot onto its next).
                locked.extend(track.remaining_nodes());
            }
        }
        match self.config.supervisor.lock_mode {
            LockMode::Area => locked.extend(self.comm.locked_entries()),
            LockMode::Window => {
                self.window_locks = self.window_entries(now_s);
                locked.extend(self.window_locks.iter().copied());
            }
        }
        let locked_now: Vec<NodeIdx> = locked.iter().copied().collect();
        if locked_now != self.locked {
            self.events.push(CentralEvent::Locks {
                t_s: now_s,
                nodes: locked_now.clone(),
            });
            self.locked = locked_now;
        }
        let fault_probability = if self.config.fault_cost > 0.0 {
            self.comm.fault_probability()
        } else {
            Vec::new()
        };
        let mut request = PlanRequest {
            robots: self
                .robots
                .iter()
                .enumerate()
                .filter(|(i, _)| !stale[*i])
                .map(|(i, r)| RobotRequest {
                    id: r.id,
                    node: r.node,
                    heading: Heading::nearest(r.pose.theta_rad),
                    goals: match self.detours.iter().find(|d| d.robot == r.id) {
                        Some(detour) => vec![detour.exit],
                        None if r.done || r.held_by_operator => Vec::new(),
                        None => r.goals.clone(),
                    },
                    priority: i as u32 + 1,
                    ignore_faults: false,
                })
                .collect(),
            fault_probability,
            fault_cost: self.config.fault_cost,
            locked: locked.into_iter().collect(),
            heuristic_weight: self.config.heuristic_weight,
            one_step_robust: self.config.one_step_robust,
            rotations: true,
        };
        let sent_off = self.send_off_locked_nodes(&mut request);
        let mut result = self.planner.plan(&request);
        // With nodes locked, a robot the planner cannot route now (its goal cut off or held)
        // waits where it is while the others are planned around it. One retry per robot.
        for _ in 0..request.robots.len() {
            let Err(error) = &result else { break };
            if request.locked.is_empty() {
                // Nothing is locked: the old plans, made together, stay and the next cycle
                // asks again (holding a robot here makes the next check fire again at once).
                break;
            }
            let Some(blocked) = error.robot() else { break };
            let Some(at) = request.robots.iter().position(|r| r.id == blocked) else {
                break;
            };
            if request.locked.contains(&request.robots[at].node) {
                // Still on a locked node: `send_off_locked_nodes` found no way out, or the way
                // out failed. It keeps the plan it has, made together with the silent robot's
                // (held still it would be in that robot's way); the others are planned around
                // that plan's nodes.
                request.robots.remove(at);
                if let Some(track) = self.robots.iter().find(|t| t.id == blocked) {
                    let mut locked: BTreeSet<NodeIdx> = request.locked.iter().copied().collect();
                    locked.insert(track.node);
                    locked.extend(track.remaining_nodes());
                    request.locked = locked.into_iter().collect();
                }
            } else if request.robots[at].goals.is_empty() {
                break;
            } else {
                request.robots[at].goals.clear();
            }
            result = self.planner.plan(&request);
        }
        // No plan through every robot's goals, from TEA* or from the complete fallback within
        // its budget (a crowd sharing workstations; soak case 479: eight robots, five to visit
        // the same two stations, and the fallback out of budget at every replan): each robot
        // is planned to its next goal alone, and on from there once it has arrived (`stalled`).
        // Of robots with the same next goal, the first in priority goes; the others wait.
        let cut_off = matches!(
            result,
            Err(PlanError::CutOff { .. } | PlanError::Unreachable { .. })
        );
        if result.is_err() && !cut_off && request.robots.iter().any(|r| r.goals.len() > 1) {
            let mut next_goals = request.clone();
            let mut claimed = BTreeSet::new();
            for robot in &mut next_goals.robots {
                robot.goals.truncate(1);
                if robot.goals.first().is_some_and(|g| !claimed.insert(*g)) {
                    robot.goals.clear();
                }
            }
            if let Ok(plan) = self.planner.plan(&next_goals) {
                result = Ok(plan);
                request = next_goals;
            }
        }
        let result = result.and_then(|plan| self.checked(&request, plan));
        match result {
            Ok(plan) => {
                self.install(&plan, &sent_off, now_s);
                self.events.push(CentralEvent::Replanned {
                    t_s: now_s,
                    cause,
                    makespan: plan.makespan.0,
                    priority_raises: plan.priority_raises,
                    expansions: plan.expansions,
                    fallback: plan.fallback,
                });
                Ok(())
            }
            Err(error) => {
                self.events.push(CentralEvent::ReplanFailed {
                    t_s: now_s,
                    cause,
                    error: error.clone(),
                });
                Err(error)
            }
        }
    }

    /// No plan reaches a robot unchecked: one that breaks the planner's own rules
    /// (`plan::verify`) is refused, and the robots keep the lists they have (a fault of ours,
    /// counted in `plans_refused`).
    fn checked(&mut self, request: &PlanRequest, plan: FleetPlan) -> Result<FleetPlan, PlanError> {
        match crate::plan::verify(&self.map, request, &plan) {
            Ok(()) => Ok(plan),
            Err(breach) => {
                self.plans_refused += 1;
                Err(PlanError::Breach(breach))
            }
        }
    }

    /// A connected robot standing on a locked node, at work or at rest, is in a silent robot's
    /// way (it may drive there blind, thesis 3.4.3) or at a fault's door: it is sent to the
    /// nearest free node first and waits there while the lock lasts. One at rest keeps its
    /// station as its goal, so it goes back once the lock is gone. Returns the robots sent off.
    fn send_off_locked_nodes(&mut self, request: &mut PlanRequest) -> Vec<RobotId> {
        let mut sent_off = Vec::new();
        for at in 0..request.robots.len() {
            let (id, node) = (request.robots[at].id, request.robots[at].node);
            if !request.locked.contains(&node) {
                continue;
            }
            let Some(exit) = self.nearest_free_node(node, request, id) else {
                continue;
            };
            if let Some(track) = self.robots.iter_mut().find(|t| t.id == id) {
                if track.done {
                    track.reopen(vec![node]);
                }
            }
            request.robots[at].goals = vec![exit];
            sent_off.push(id);
        }
        sent_off
    }

    /// The free node fewest links from `from` that a path from `from` reaches without entering
    /// a locked node, and that no other robot of `request` stands on or ends on; of several as
    /// few links away, the one nearest the robot's body. A robot stopped between two nodes
    /// belongs to the nearer, but the other may be the free one it was driving to: sent back
    /// across its own node instead, it would drive toward a silent robot's next node (soak
    /// case 5746).
    fn nearest_free_node(
        &self,
        from: NodeIdx,
        request: &PlanRequest,
        robot: RobotId,
    ) -> Option<NodeIdx> {
        let taken: BTreeSet<NodeIdx> = request
            .robots
            .iter()
            .filter(|r| r.id != robot)
            .flat_map(|r| std::iter::once(r.node).chain(r.goals.last().copied()))
            .collect();
        let locked: BTreeSet<NodeIdx> = request.locked.iter().copied().collect();
        let body = self
            .robots
            .iter()
            .find(|t| t.id == robot)
            .map(|t| t.pose.position())
            .unwrap_or_else(|| self.map.position(from));
        nearest_by_links(
            &self.map,
            from,
            body,
            |n| !locked.contains(&n) && !taken.contains(&n),
            |n| !locked.contains(&n),
        )
    }

    fn install(&mut self, plan: &FleetPlan, sent_off: &[RobotId], now_s: f64) {
        self.planned_around_restart_holds();
        for track in &mut self.robots {
            match plan.robots.iter().find(|p| p.id == track.id) {
                Some(robot_plan) if sent_off.contains(&track.id) => {
                    track.install_way_out(robot_plan, now_s)
                }
                Some(robot_plan) => {
                    // The complete fallback may send a robot at rest aside and back: until it
                    // is back it has its rest node to reach again.
                    let start = robot_plan.steps.first().map(|s| s.node);
                    if track.done && robot_plan.steps.iter().any(|s| Some(s.node) != start) {
                        track.reopen(start.into_iter().collect());
                    }
                    track.install(robot_plan, now_s)
                }
                None => track.rebase(),
            }
        }
    }

    /// New plans were made without the robots not heard since a restart: once heard, they are
    /// replanned too.
    fn planned_around_restart_holds(&mut self) {
        for track in &mut self.robots {
            track.link.planned_around();
        }
    }

    /// A robot heard again for `lost_after_s` (as long as a silence takes to count as a loss)
    /// has its link back: the nodes it held while silent are forgotten.
    /// Recovery Mode forgets the stations it tried, as the robot's own does when Online as
    /// long (`control::recovery::RobotRecovery::link_back`).
    fn confirm_relinks(&mut self, now_s: f64) {
        for (track, recovery) in self.robots.iter_mut().zip(&mut self.recovery) {
            if track.is_silent() {
                recovery.tried_alt_until_s = None;
            } else if recovery
                .tried_alt_until_s
                .is_some_and(|until| now_s >= until)
            {
                recovery.tried_alt = None;
                recovery.tried_alt_until_s = None;
                recovery.maybe_untried = None;
            }
            let Some(at) = track
                .link
                .relink()
                .map(|r| r.confirm_at_s)
                .filter(|&at| now_s >= at)
            else {
                continue;
            };
            // Heard through to the end: after the first frame of the relink, and not already
            // unheard for as long as a loss takes (soak fault case 260: a robot heard for one
            // frame had its relink confirmed 0.51 s later, one cycle before its loss).
            let lost_after_s = self.config.lost_after_s;
            let heard_since = track.seen_s > at - lost_after_s;
            if !heard_since || now_s - track.seen_s >= lost_after_s {
                continue;
            }
            track.trusted_s = now_s;
            // The robot may not have heard the central for long enough to forget them.
            if !recovery.tried.is_empty() {
                recovery.tried_alt = Some(std::mem::take(&mut recovery.tried));
            }
            recovery.tried_alt_until_s = Some(now_s + ALT_TRIED_FORGET_S);
            // Its held nodes are forgotten, and its Recovery Mode is over: the robot takes the
            // central's lists again, and the console no longer shows it recovering.
            track.link.confirm();
        }
    }

    /// Robots unheard for `lost_after_s` go silent: the sub-module estimates their fault and
    /// their Recovery Mode timer starts (thesis 4.2.1, 5.1).
    fn detect_losses(&mut self, now_s: f64) -> Vec<RobotId> {
        let mut lost = Vec::new();
        let mut foreseen = Vec::new();
        for (i, track) in self.robots.iter_mut().enumerate() {
            if track.is_silent() && now_s - track.seen_s > FALSE_LOSS_WITHIN_S {
                // Silent too long for lost datagrams: its loss stands.
                self.comm.settle(track.id);
            }
            // A robot held since a restart is silent already; unheard for as long after the
            // restart, it is lost as any other (the central is back, so the silence is a fault).
            let unheard = match track.link.held_since_restart() {
                Some((since_s, _)) => now_s - since_s > self.config.lost_after_s,
                None => !track.is_silent() && now_s - track.seen_s > self.config.lost_after_s,
            };
            if !unheard {
                continue;
            }
            // A robot held since a restart stopped hearing lists when the central went down,
            // not now: its own Recovery Mode timer has run since then, and so has the one
            // `hold_until_heard` set, which stays if it is the earlier.
            let held_since_restart_due_s = track
                .link
                .held_since_restart()
                .and(self.recovery[i].deadline_s);
            // Lost again before the link was trusted: the old list's nodes are held again (on
            // top of those held since a restart).
            track.lose(now_s);
            let path = track.remaining_nodes();
            let remaining_steps = track.remaining_steps();
            let mut lists_before = track.lists_maybe_held();
            // Held where it stands when it fell silent, it may hold the hold list, or the plan
            // it was sent before the hold (which the central predicts from, as its own).
            if self.held_at[i].is_some() {
                lists_before.extend(track.hold_step().map(|step| (vec![step], 0)));
            }
            let events = self.comm.robot_lost(track.id, track.node, &path);
            for event in events {
                self.events
                    .push(CentralEvent::Communication { t_s: now_s, event });
            }
            // Lists that end alike lead to the same retreat: foreseen once, from the first;
            // the rest of each is held all the same, as the robot may be driving it.
            let mut ends = Vec::new();
            for (steps, current) in lists_before {
                let end = steps.last().map(|s| (s.node, s.heading));
                if ends.contains(&end) {
                    let rest = steps[current.min(steps.len())..].iter().map(|s| s.node);
                    track.hold(rest);
                } else {
                    ends.push(end);
                    foreseen.push((i, (steps, current)));
                }
            }
            // Thesis 5.1: the timer is the robot's remaining steps times the step time; and
            // not before the loss could still prove false (`FALSE_LOSS_WITHIN_S`), so lost
            // datagrams never send a robot at rest to another station. The robot's own timer
            // runs out later still (`control::recovery::RECOVERY_MARGIN_S`).
            let proven_s = (FALSE_LOSS_WITHIN_S - self.config.lost_after_s).max(0.0);
            let due_s = now_s + remaining_steps as f64 * self.config.step_time_s + proven_s;
            self.recovery[i].deadline_s =
                Some(held_since_restart_due_s.map_or(due_s, |held_s| held_s.min(due_s)));
            lost.push(track.id);
        }
        for (i, (steps, current)) in foreseen {
            self.foresee_recovery(i, &steps, current, now_s);
        }
        lost
    }

    /// Robot `i` fell silent holding, maybe, the list of `steps` (from `current`) rather than
    /// the one it was last sent: its own Recovery Mode would then plan from that list's end
    /// (`control::recovery`). The central cannot tell which list it holds (no robot
    /// acknowledges a list, thesis 3.4.2), so it foresees that path too and holds its nodes,
    /// and the others are planned around both.
    fn foresee_recovery(&mut self, i: usize, steps: &[PlanStep], current: usize, now_s: f64) {
        let track = &self.robots[i];
        let (from, heading) = match steps.last() {
            Some(step) => (step.node, step.heading),
            None => (track.node, Heading::nearest(track.pose.theta_rad)),
        };
        let held: Vec<NodeIdx> = steps[current.min(steps.len())..]
            .iter()
            .map(|s| s.node)
            .collect();
        let recovery = &mut self.recovery[i];
        let mut retreats = Vec::new();
        let variants = recovery.untried_variants();
        let lists = std::iter::once(&recovery.tried)
            .chain(recovery.tried_alt.as_ref())
            .chain(&variants);
        for tried in lists {
            let mut tried = tried.clone();
            if let Some(retreat) =
                recovery
                    .rules
                    .retreat(&self.map, &mut self.planner, from, heading, &mut tried)
            {
                retreats.push(retreat);
            }
        }
        retreats.dedup_by(|a, b| a.1.steps == b.1.steps);
        for (station, plan) in retreats {
            self.foreseen_retreat(i, from, station, &plan, held.clone(), now_s);
        }
    }

    /// A retreat robot `i` may plan by itself from `from`: its nodes are held (with `held`, the
    /// rest of the list it would end first) and join its fault, and the event tells.
    fn foreseen_retreat(
        &mut self,
        i: usize,
        from: NodeIdx,
        station: NodeIdx,
        plan: &RobotPlan,
        mut held: Vec<NodeIdx>,
        now_s: f64,
    ) {
        let robot = self.robots[i].id;
        held.extend(plan.steps.iter().map(|s| s.node));
        self.robots[i].hold(held);
        self.events.push(CentralEvent::RecoveryForeseen {
            t_s: now_s,
            robot,
            from,
            station,
            steps: plan.steps.clone(),
        });
        let path: Vec<NodeIdx> = plan.steps.iter().map(|s| s.node).collect();
        for event in self.comm.add_recovery_path(robot, &path) {
            self.events
                .push(CentralEvent::Communication { t_s: now_s, event });
        }
    }

    /// Silent robots on a recovery path whose `Recovery::foresee_next_s` has come: the retreat
    /// each may plan from the path's end is foreseen (its nodes held, the others planned
    /// around it) before the robot could plan it, had it heard the path as a list.
    fn foresee_next_retreats(&mut self, now_s: f64) {
        for i in 0..self.robots.len() {
            let due = self.recovery[i].foresee_next_s.is_some_and(|d| now_s >= d);
            if !due || !self.robots[i].is_silent() {
                continue;
            }
            self.recovery[i].foresee_next_s = None;
            let (steps, current) = (self.robots[i].steps.clone(), self.robots[i].current);
            self.foresee_recovery(i, &steps, current, now_s);
        }
    }

    /// Recovery Mode (thesis 5.1) for the first silent robot whose timer ran out; `cycle` calls
    /// it until none is left.
    fn recover_due(&mut self, now_s: f64) -> Option<RobotId> {
        let i = (0..self.robots.len()).find(|&i| self.recovery_due(i, now_s))?;
        self.recover(i, now_s)
    }

    /// Whether silent robot `i`'s Recovery Mode timer has run out by `now_s`.
    fn recovery_due(&self, i: usize, now_s: f64) -> bool {
        self.robots[i].is_silent() && self.recovery[i].deadline_s.is_some_and(|d| now_s >= d)
    }

    /// Recovery Mode for silent robot `i`, whose timer ran out: its station and path, held for
    /// it and announced; `None` when no station is left (also announced).
    fn recover(&mut self, i: usize, now_s: f64) -> Option<RobotId> {
        let robot = self.robots[i].id;
        // After an activation the robot's last list is the recovery path (it planned the same
        // one), so the next starts where that path ends, as the robot's own does; also for a
        // robot never heard, which `final_pose_of_plan` places at its start.
        let (from, heading) = match self.robots[i].steps.last() {
            Some(step) if self.robots[i].link.recovering() => (step.node, step.heading),
            _ => self.robots[i].final_pose_of_plan(),
        };
        let recovery = &mut self.recovery[i];
        let variants = recovery.untried_variants();
        let retreat = recovery.rules.retreat(
            &self.map,
            &mut self.planner,
            from,
            heading,
            &mut recovery.tried,
        );
        let Some((station, plan)) = retreat else {
            recovery.deadline_s = None;
            recovery.foresee_next_s = None;
            self.events
                .push(CentralEvent::RecoveryImpossible { t_s: now_s, robot });
            return None;
        };
        let alternative = recovery.tried_alt.as_mut().and_then(|tried| {
            recovery
                .rules
                .retreat(&self.map, &mut self.planner, from, heading, tried)
        });
        let mut alternatives: Vec<_> = alternative.into_iter().collect();
        for mut tried in variants {
            alternatives.extend(recovery.rules.retreat(
                &self.map,
                &mut self.planner,
                from,
                heading,
                &mut tried,
            ));
        }
        let sent_before = self.robots[i].link.recovering();
        let step_s = self.config.step_time_s;
        recovery.deadline_s = Some(now_s + plan.steps.len() as f64 * step_s);
        // A robot that hears the path as a list (its start step done at once, so the list
        // holds the steps after it) and falls silent again at once counts one slot fewer than
        // the central: its next retreat is foreseen by then, and activated at the deadline if
        // the robot is still silent (soak case 473: the robot planned it 2.3 s before the
        // central predicted it; activated that early, a robot that planned the path itself
        // was sent on from a station it was about to reach).
        recovery.foresee_next_s = Some(now_s + plan.steps.len().saturating_sub(1) as f64 * step_s);
        // Its path joins the fault: no longer a loss that could be taken back.
        self.comm.settle(robot);
        self.recovery_activations += 1;
        // The robot cannot hear that a connected robot was sent to this station since the
        // mission began; the connected one can be told, so it is the one that moves.
        self.move_rests_off(station, robot, now_s);
        let track = &mut self.robots[i];
        let goals = if track.heard() {
            // Its timer ran out: it has run its whole list, so its sub-missions count as done
            // and the shift of rest station is its new one (thesis 5.1).
            track.goals_reached += track.goals.len() as u32;
            vec![station]
        } else {
            // Silent from the start: it never had a list, so it has done nothing yet; it goes
            // where it can be heard, then on with its mission. A station it was sent to before
            // is replaced, not kept in front of the mission: it was silent there too.
            if sent_before && !track.goals.is_empty() {
                track.goals.remove(0);
            }
            std::iter::once(station)
                .chain(track.goals.drain(..))
                .collect()
        };
        track.reopen(goals);
        track.install(&plan, now_s);
        track.recovering_along_plan(now_s);
        let path = track.remaining_nodes();
        self.planned_around_restart_holds();
        self.events.push(CentralEvent::RecoveryActivated {
            t_s: now_s,
            robot,
            from,
            station,
            steps: plan.steps.clone(),
        });
        for event in self.comm.add_recovery_path(robot, &path) {
            self.events
                .push(CentralEvent::Communication { t_s: now_s, event });
        }
        alternatives.retain(|(_, a)| a.steps != plan.steps);
        alternatives.dedup_by(|a, b| a.1.steps == b.1.steps);
        for (station, alternative) in alternatives {
            self.foreseen_retreat(i, from, station, &alternative, Vec::new(), now_s);
        }
        Some(robot)
    }

    /// Gives every connected robot other than `keep` whose rest is `station`, or that already
    /// rests there, the closest free station with communication instead. The silent robot
    /// cannot know where the others rest now (only the mission's stations), so it is the
    /// connected one, which can be told, that moves out of its way.
    fn move_rests_off(&mut self, station: NodeIdx, keep: RobotId, now_s: f64) {
        for i in 0..self.robots.len() {
            let track = &self.robots[i];
            let heading_there = track.goals.last() == Some(&station);
            let resting_there = track.done && track.node == station;
            if track.id == keep || track.is_silent() || !(heading_there || resting_there) {
                continue;
            }
            let Some(to) = self.free_station_near(station, i, &[station]) else {
                continue;
            };
            self.move_rest(i, station, to, now_s);
        }
    }

    /// Robot `i`'s rest station (its last goal) becomes `to`; one resting already drives there.
    fn move_rest(&mut self, i: usize, from: NodeIdx, to: NodeIdx, now_s: f64) {
        let track = &mut self.robots[i];
        match track.goals.last_mut() {
            Some(last) => *last = to,
            None => track.reopen(vec![to]),
        }
        self.events.push(CentralEvent::RestReassigned {
            t_s: now_s,
            robot: track.id,
            from,
            to,
        });
    }

    /// The free station nearest `from` for robot `i`: no workstation, not inside a mapped fault,
    /// not another robot's rest or resting place, not in `avoid`.
    fn free_station_near(&self, from: NodeIdx, i: usize, avoid: &[NodeIdx]) -> Option<NodeIdx> {
        let faulted = self.comm.faulted_nodes();
        let taken: BTreeSet<NodeIdx> = self
            .robots
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .flat_map(|(_, r)| r.goals.last().copied().into_iter().chain([r.node]))
            .collect();
        let distances = self.map.distances_m(from);
        // A station where robots were lost before (eq. 4.2's estimate, which outlives the
        // fault's removal) comes after every station never lost at: a sporadic fault that is
        // off now is no place to rest (a robot sent back and forth between two such stations
        // went silent at each, for ever, in seeded fault-safety case 91).
        let lost_at = self.comm.fault_probability();
        let rank = |n: &NodeIdx| {
            (
                lost_at.get(n.index()).is_some_and(|p| *p > 0.0),
                distances[n.index()],
            )
        };
        self.free_stations
            .iter()
            .copied()
            .filter(|n| !faulted.contains(n) && !taken.contains(n) && !avoid.contains(n))
            .filter(|n| distances[n.index()].is_finite())
            .min_by(|a, b| {
                let (ra, rb) = (rank(a), rank(b));
                ra.0.cmp(&rb.0).then(ra.1.total_cmp(&rb.1))
            })
    }

    /// Thesis 5.1: after a robot exits a fault, its rest station, if inside a mapped fault,
    /// moves to the closest station with communication that no other robot works or rests at.
    /// By default only the exiting robots' own: read as "every robot's", the thesis's Tests G
    /// and H could not have happened (in both, the robot that maps the fault first exits before
    /// the other robot's rest station inside it is reached, and that robot still ends its
    /// mission there and needs Recovery Mode, thesis 5.2). `MoveRests::All` moves every one.
    /// `found`: the robots just heard again; with `move_rests = "all"` every robot is moved,
    /// whether found or not (`None` asks for that when nobody was found).
    fn reassign_rests_in_faults(&mut self, found: Option<&[RobotId]>, now_s: f64) {
        let every_robot = self.config.supervisor.move_rests == MoveRests::All;
        let faulted = self.comm.faulted_nodes();
        for i in 0..self.robots.len() {
            let Some(&rest) = self.robots[i].goals.last() else {
                continue;
            };
            let id = self.robots[i].id;
            let just_found = found.is_some_and(|f| f.contains(&id));
            // A silent robot's own recovery took this station while this one was silent too
            // (`move_rests_off` skips silent robots): the silent one cannot be told, so the
            // one heard again gives way.
            let claimed = just_found
                && (self.claimed_by_silent_robot(rest, i) || self.still_needed_by_other(rest, i));
            let concerned = every_robot || just_found;
            if self.robots[i].is_silent() || !((faulted.contains(&rest) && concerned) || claimed) {
                continue;
            }
            let lost_at = self.comm.fault_probability();
            let lossy = |n: NodeIdx| lost_at.get(n.index()).is_some_and(|p| *p > 0.0);
            let target = match self.free_station_near(rest, i, &[rest]) {
                Some(to) if !lossy(to) => Some(to),
                best => {
                    // Only stations robots were lost at are left: a robot heard where it stands
                    // is better parked there, if nobody needs that node, than sent back into
                    // silence (seeded fault-safety case 91 sent one between two such stations
                    // for an hour).
                    match self.rest_where_it_stands(i) {
                        Some(here) if claimed => Some(here),
                        _ => best,
                    }
                }
            };
            if let Some(to) = target {
                self.move_rest(i, rest, to, now_s);
            }
        }
    }

    /// Whether a robot other than `i` still has `station` among its goals or rests on it: a
    /// robot that Recovery Mode sent to another's workstation or rest station (when the
    /// thesis's rule left none, `supervise::recovery`, or the robot could not know the station
    /// was taken since) must leave it once heard.
    fn still_needed_by_other(&self, station: NodeIdx, i: usize) -> bool {
        self.robots.iter().enumerate().any(|(j, r)| {
            j != i
                && ((!r.done && r.goals.contains(&station))
                    || r.goals.last() == Some(&station)
                    || (r.done && r.node == station))
        })
    }

    /// No two robots end on one node: a connected robot still bound for a rest station that
    /// another robot rests on, or that a silent robot (which cannot be told) or one earlier in
    /// the mission is bound for, gets the nearest free station instead, or, with none free,
    /// rests where it stands if no other robot needs that node. Soak case 1895: Recovery Mode
    /// sent a silent robot to a connected robot's rest station while no station was free
    /// (`move_rests_off` found none), and every replan after it failed, "two robots end on one
    /// node", for the rest of the run.
    fn separate_shared_rests(&mut self, now_s: f64) {
        for i in 0..self.robots.len() {
            let track = &self.robots[i];
            let Some(&rest) = track.goals.last() else {
                continue;
            };
            if track.is_silent() || track.done {
                continue;
            }
            let claimed = self.claimed_by_silent_robot(rest, i)
                || self.robots.iter().enumerate().any(|(j, other)| {
                    j != i
                        && ((other.done && other.node == rest)
                            || (j < i && other.goals.last() == Some(&rest)))
                });
            if !claimed {
                continue;
            }
            let to = self
                .free_station_near(rest, i, &[rest])
                .or_else(|| self.rest_where_it_stands(i));
            if let Some(to) = to {
                self.move_rest(i, rest, to, now_s);
            }
        }
    }

    /// Robot `i`'s node, if it may rest there: outside every mapped fault and needed by no
    /// other robot. The last resort when no free station is left.
    fn rest_where_it_stands(&self, i: usize) -> Option<NodeIdx> {
        let here = self.robots[i].node;
        let parkable =
            !self.comm.faulted_nodes().contains(&here) && !self.still_needed_by_other(here, i);
        parkable.then_some(here)
    }

    /// Whether a silent robot other than `i` is bound for `station`: it is the last goal of its
    /// mission or of its recovery path.
    fn claimed_by_silent_robot(&self, station: NodeIdx, i: usize) -> bool {
        self.robots
            .iter()
            .enumerate()
            .any(|(j, r)| j != i && r.is_silent() && r.goals.last() == Some(&station))
    }

    /// The entry/exit nodes the window lock holds now: those within one link of where a
    /// silent robot is predicted to be (its reserved step at the elapsed step count).
    fn window_entries(&self, now_s: f64) -> Vec<NodeIdx> {
        // Checked every cycle in window mode: nothing to hold, nothing to allocate, while
        // every robot is heard.
        if !self.robots.iter().any(|t| t.link.is_lost()) {
            return Vec::new();
        }
        let entries = self.comm.locked_entries();
        let mut held = BTreeSet::new();
        for track in self.robots.iter().filter(|t| t.is_silent()) {
            let predicted = track.predicted_node(now_s, self.config.step_time_s);
            for &e in &entries {
                let near = e == predicted || self.map.neighbours(predicted).any(|(n, _)| n == e);
                if near {
                    held.insert(e);
                }
            }
        }
        held.into_iter().collect()
    }
}

/// A robot heard again within this of its last pose was never out of radio: its loss was
/// lost datagrams (at 10 % loss, 3 in a row happen about 20 times an hour per robot, 5 in a
/// row about once in 5 hours; 5 missed frames are 1.02 s of silence). A fault is a place, and
/// a robot crossing one at 0.1 m/s is silent for longer.
pub const FALSE_LOSS_WITHIN_S: f64 = 1.0;

/// The command list of one step sequence: the current step first (thesis Fig. 3.10 content).
pub fn command_list(map: &Map, steps: &[crate::plan::PlanStep], done: bool) -> CommandList {
    let steps = steps
        .iter()
        .map(|s| {
            let p = map.position(s.node);
            TargetStep {
                index: s.k.0,
                x_m: p.x_m,
                y_m: p.y_m,
                heading: s.heading,
            }
        })
        .collect();
    CommandList {
        steps,
        at_destination: done,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::NodeId;
    use crate::mission::load_mission;
    use std::path::Path;

    fn central(mission: &str) -> Central {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(mission);
        let (mission, map) = load_mission(&path, None).expect("mission loads");
        Central::new(map, &mission, 0.0).expect("plans")
    }

    /// A plan that breaks the planner's rules (here two robots' plans swapped, so neither
    /// starts where its robot stands) is refused and counted; the planner's own plan passes.
    #[test]
    fn a_plan_that_breaks_the_rules_is_refused_and_counted() {
        let mut central = central("missions/test-a.toml");
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/test-a.toml");
        let (mission, map) = load_mission(&path, None).unwrap();
        let request = PlanRequest::from_mission(&mission, &map);
        let mut plan = Planner::new(&map).plan(&request).unwrap();
        assert!(central.checked(&request, plan.clone()).is_ok());
        let first = plan.robots[0].steps.clone();
        plan.robots[0].steps = plan.robots[1].steps.clone();
        plan.robots[1].steps = first;
        match central.checked(&request, plan) {
            Err(PlanError::Breach(crate::plan::PlanBreach::Start { robot })) => {
                assert_eq!(robot, mission.robots[0].id)
            }
            other => panic!("refused for a wrong start, not {other:?}"),
        }
        assert_eq!(central.plans_refused(), 1);
    }

    /// Two robots whose current steps are moves into node 20 of Test G from 21 and from 8, each
    /// more than `NODE_CLEAR_M` from it: of two not begun, the first in mission order goes and
    /// the other is held; once the second has begun its move, the first is held instead.
    #[test]
    fn of_two_moves_into_one_node_the_one_begun_goes_first() {
        use crate::plan::{Action, Step};
        let mut central = central("missions/test-g.toml");
        let n = |c: &Central, id| c.map.index_of(NodeId(id)).unwrap();
        let (from_south, from_east, into) = (n(&central, 21), n(&central, 8), n(&central, 20));
        let step = |k, node, compass, action| PlanStep {
            k: Step(k),
            node,
            heading: Heading::new(compass).unwrap(),
            action,
        };
        let plans = [
            (0, Pose::new(0.58, 1.21, 0.0), from_south, 4),
            (1, Pose::new(0.76, 1.0, std::f64::consts::PI), from_east, 6),
        ];
        for (i, pose, start, compass) in plans {
            let id = central.robots[i].id;
            central.localise(id, pose, 1.0);
            let track = &mut central.robots[i];
            track.steps = vec![
                step(0, start, compass, Action::Start),
                step(1, into, compass, Action::Move),
            ];
            track.current = 1;
            track.done = false;
        }
        assert!(!central.holds()[0], "first in mission order");
        assert!(central.holds()[1], "robot 1 waits for robot 0");
        // Robot 1 has left node 8 (4.5 cm on), still 13.5 cm from node 20.
        let id = central.robots[1].id;
        central.localise(id, Pose::new(0.715, 1.0, std::f64::consts::PI), 1.1);
        assert!(central.holds()[0], "robot 1 has begun: robot 0 waits");
        assert!(!central.holds()[1]);
    }

    /// The central forgets the stations a robot tried once it has heard it again for as long
    /// as a loss takes; the robot may not have heard the central for as long, and keep them.
    /// Lost again, the robot is sent to the nearest station and a retreat to the next is
    /// foreseen (its nodes held) until the link has lasted `ALT_TRIED_FORGET_S`.
    #[test]
    fn a_retreat_is_foreseen_from_the_stations_a_robot_may_still_count_as_tried() {
        let mut central = central("missions/test-h.toml");
        heard_where_they_are(&mut central, 1.0);
        let (i, id) = (0, central.robots[0].id);
        // Recovery Mode plans from where the robot's plan ends.
        let (node, _) = central.robots[i].final_pose_of_plan();
        let nearest = central.recovery[i]
            .rules
            .choose_station(&central.map, node, &[])
            .expect("a station");
        central.recovery[i].tried = vec![nearest];
        central.robots[i].link.lose(1.5, []);
        let pose = central.robots[i].pose;
        central.localise(id, pose, 2.0);
        central.localise(id, pose, 2.0 + LOST_AFTER_S);
        central.confirm_relinks(2.0 + LOST_AFTER_S + 0.01);
        assert!(central.recovery[i].tried.is_empty());
        assert_eq!(central.recovery[i].tried_alt, Some(vec![nearest]));

        let others: Vec<(RobotId, Pose)> =
            central.robots[1..].iter().map(|t| (t.id, t.pose)).collect();
        for (robot, pose) in others {
            central.localise(robot, pose, 3.9);
        }
        assert_eq!(central.detect_losses(4.0), vec![id]);
        let due_s = central.recovery[i].deadline_s.expect("timer armed");
        central.drain_events();
        assert_eq!(central.recover_due(due_s), Some(id));
        let stations: Vec<(bool, NodeIdx)> = central
            .drain_events()
            .into_iter()
            .filter_map(|e| match e {
                CentralEvent::RecoveryActivated { robot, station, .. } if robot == id => {
                    Some((true, station))
                }
                CentralEvent::RecoveryForeseen { robot, station, .. } if robot == id => {
                    Some((false, station))
                }
                _ => None,
            })
            .collect();
        assert_eq!(stations.len(), 2, "{stations:?}");
        assert_eq!(stations[0], (true, nearest), "its own list forgotten");
        assert!(!stations[1].0 && stations[1].1 != nearest, "{stations:?}");
        let (_, next) = stations[1];
        assert!(
            central.robots[i].reserved_nodes().any(|n| n == next),
            "foreseen nodes held"
        );

        // Heard again and for good: the alternative is forgotten once the link has lasted.
        let pose = central.robots[i].pose;
        central.localise(id, pose, 10.0);
        central.localise(id, pose, 10.0 + LOST_AFTER_S);
        central.confirm_relinks(10.0 + LOST_AFTER_S + 0.01);
        assert!(central.recovery[i].tried_alt.is_some());
        central.confirm_relinks(10.0 + LOST_AFTER_S + 0.01 + ALT_TRIED_FORGET_S);
        assert!(central.recovery[i].tried_alt.is_none());
    }

    /// Heard again after an activation, a robot may never have planned that retreat (its own
    /// timer runs out later): the station may be missing from its tried list, so each list is
    /// also taken without it, until the alternative is forgotten.
    #[test]
    fn a_robot_heard_after_an_activation_may_not_count_its_station_as_tried() {
        let mut central = central("missions/test-h.toml");
        heard_where_they_are(&mut central, 1.0);
        let (i, id) = (0, central.robots[0].id);
        let (a, b) = (NodeIdx(1), NodeIdx(2));
        central.recovery[i].tried = vec![a, b];
        central.robots[i].link.lose(1.5, []);
        central.robots[i].link.start_recovery(1.5, []);
        let pose = central.robots[i].pose;
        central.localise(id, pose, 2.0);
        let recovery = &central.recovery[i];
        assert_eq!(recovery.maybe_untried, Some(b));
        assert_eq!(recovery.tried_alt, Some(Vec::new()), "or forgot them all");
        assert_eq!(recovery.untried_variants(), vec![vec![a]]);
        // Once the link has lasted, the central forgets the lists and the doubt with them.
        central.localise(id, pose, 2.0 + LOST_AFTER_S);
        central.confirm_relinks(2.0 + LOST_AFTER_S + 0.01);
        assert_eq!(central.recovery[i].tried_alt, Some(vec![a, b]));
        assert_eq!(central.recovery[i].untried_variants(), vec![vec![a]]);
        central.confirm_relinks(2.0 + LOST_AFTER_S + 0.01 + ALT_TRIED_FORGET_S);
        assert_eq!(central.recovery[i].maybe_untried, None);
        assert!(central.recovery[i].untried_variants().is_empty());
    }

    /// A relink is confirmed only for a robot heard through it: after its first frame, and not
    /// already unheard for as long as a loss takes when the confirmation is due.
    #[test]
    fn a_relink_is_confirmed_only_for_a_robot_heard_through_it() {
        let mut central = central("missions/test-h.toml");
        heard_where_they_are(&mut central, 1.0);
        let id = central.robots[0].id;
        let pose = central.robots[0].pose;
        central.robots[0].link.lose(1.5, []);
        central.localise(id, pose, 2.0);
        let due = 2.0 + LOST_AFTER_S;
        central.confirm_relinks(due + 0.01);
        assert!(
            central.robots[0].link.relink().is_some(),
            "one frame heard: not confirmed"
        );
        assert_eq!(central.robots[0].trusted_s, 1.0);
        central.localise(id, pose, due - 0.1);
        central.confirm_relinks(due + 0.01);
        assert_eq!(central.robots[0].link, Link::Connected);
        assert_eq!(central.robots[0].trusted_s, due + 0.01);
    }

    /// Localises every robot where the central last saw it, at `t_s`, so none is stale.
    fn heard_where_they_are(central: &mut Central, t_s: f64) {
        let poses: Vec<(RobotId, Pose)> = central.robots.iter().map(|t| (t.id, t.pose)).collect();
        for (robot, pose) in poses {
            central.localise(robot, pose, t_s);
        }
    }

    /// A robot whose list is cut short of a silent robot's way after it was last heard, and
    /// which falls silent before it is heard again, may never have heard the cut: it runs the
    /// whole list and its own Recovery Mode plans from that list's end, so that retreat is
    /// foreseen (soak case 7397: the robot planned it 4.6 s before the central's prediction).
    #[test]
    fn a_robot_lost_after_its_list_was_cut_short_has_the_uncut_lists_retreat_foreseen() {
        let mut central = central("missions/test-a.toml");
        heard_where_they_are(&mut central, 1.0);
        let (a, b) = (0, 1);
        let id = central.robots[a].id;
        let start = central.robots[a].node;
        let uncut_end = central.robots[a].steps.last().expect("a plan").node;
        let on_the_way = central.robots[a].steps[central.robots[a].current..]
            .iter()
            .map(|s| s.node)
            .find(|&n| n != start && n != uncut_end)
            .expect("a node between start and end");
        // Robot 2 falls silent standing on that node: its way is cut out of robot 1's list.
        central.robots[b].node = on_the_way;
        central.robots[b].link.lose(1.5, []);
        central.stop_short_of_unplanned_drives(2.0);
        let cut_end = central.robots[a].steps.last().expect("a plan").node;
        assert_ne!(cut_end, uncut_end, "the list was cut");
        let others: Vec<(RobotId, Pose)> =
            central.robots[2..].iter().map(|t| (t.id, t.pose)).collect();
        for (robot, pose) in others {
            central.localise(robot, pose, 2.5);
        }
        central.drain_events();
        assert_eq!(central.detect_losses(1.0 + LOST_AFTER_S + 0.1), vec![id]);
        let foreseen_from: Vec<NodeIdx> = central
            .drain_events()
            .into_iter()
            .filter_map(|e| match e {
                CentralEvent::RecoveryForeseen { robot, from, .. } if robot == id => Some(from),
                _ => None,
            })
            .collect();
        assert!(
            foreseen_from.contains(&uncut_end),
            "foreseen from {foreseen_from:?}, the uncut list ends at {uncut_end:?}"
        );
    }

    /// No two robots end on one node (soak case 1895): before a replan, a connected robot
    /// bound for the node another robot rests on is given another station; one whose rest
    /// nobody else claims keeps it.
    #[test]
    fn a_robot_bound_for_the_node_another_rests_on_is_given_another_station() {
        let mut central = central("missions/test-a.toml");
        heard_where_they_are(&mut central, 1.0);
        let taken = central.robots[0].node;
        central.robots[0].goals.clear();
        central.robots[0].done = true;
        let own_rest = *central.robots[1].goals.last().unwrap();
        central.separate_shared_rests(2.0);
        assert_eq!(
            central.robots[1].goals.last(),
            Some(&own_rest),
            "nobody rests there"
        );
        *central.robots[1].goals.last_mut().unwrap() = taken;
        central.drain_events();
        central.separate_shared_rests(3.0);
        let moved_to = *central.robots[1].goals.last().unwrap();
        assert_ne!(moved_to, taken);
        assert!(central.drain_events().iter().any(|e| matches!(
            e,
            CentralEvent::RestReassigned { robot, from, to, .. }
                if *robot == central.robots[1].id && *from == taken && *to == moved_to
        )));
        // Bound for the rest station of a silent robot, which cannot be told, it gives way
        // too; of two connected robots bound for one station, the later in the mission does.
        let station = moved_to;
        central.robots[0].reopen(vec![station]);
        central.robots[0].link.lose(4.0, []);
        central.separate_shared_rests(4.0);
        assert_ne!(
            central.robots[1].goals.last(),
            Some(&station),
            "the silent one's"
        );
        assert_eq!(central.robots[0].goals.last(), Some(&station));
        let (first, second) = (0, 1);
        central.robots[first] = {
            let mut heard = central.robots[first].clone();
            heard.link = Link::Connected;
            heard
        };
        let shared = *central.robots[second].goals.last().unwrap();
        *central.robots[first].goals.last_mut().unwrap() = shared;
        central.separate_shared_rests(5.0);
        assert_eq!(
            central.robots[first].goals.last(),
            Some(&shared),
            "the first keeps it"
        );
        assert_ne!(central.robots[second].goals.last(), Some(&shared));
    }

    /// The watchdog's escalation: a robot standing beside one that is stuck is sent to a node
    /// clear of it, is planned there and kept there while the detour lasts, and is planned back
    /// to its goals once it is over; a robot out of reach is left alone.
    #[test]
    fn the_watchdog_sends_a_robot_beside_a_stuck_one_aside_and_back() {
        let mut central = central("missions/test-a.toml");
        let (stuck, here) = (central.robots[0].id, central.robots[0].node);
        let body = central.robots[0].pose.position();
        let beside = central
            .map
            .neighbours(here)
            .map(|(n, _)| n)
            .find(|n| {
                central.map.position(*n).distance_m(body) <= ASIDE_WITHIN_M
                    && central.robots.iter().all(|t| t.node != *n)
            })
            .expect("a free node beside robot 1");
        let mover = central.robots[1].id;
        let at = central.map.position(beside);
        central.localise(mover, Pose::new(at.x_m, at.y_m, 0.0), 0.1);
        heard_where_they_are(&mut central, 0.1);
        central.cycle(0.1);
        assert_eq!(central.robots[1].node, beside);
        central.drain_events();

        heard_where_they_are(&mut central, 31.0);
        central.send_aside(0, 0.0, 31.0);
        let aside = central
            .drain_events()
            .into_iter()
            .find_map(|e| match e {
                CentralEvent::Replanned {
                    cause: ReplanCause::Watchdog { robot, aside, .. },
                    ..
                } => Some((robot, aside)),
                _ => None,
            })
            .expect("the escalation replans");
        assert_eq!(aside.0, stuck);
        let exits: Vec<NodeIdx> = aside
            .1
            .iter()
            .filter(|(r, _)| *r == mover)
            .map(|&(_, n)| n)
            .collect();
        assert_eq!(exits.len(), 1, "{aside:?}");
        let exit = exits[0];
        assert!(central.map.position(exit).distance_m(body) > ASIDE_WITHIN_M);
        assert!(
            aside.1.iter().all(|(r, _)| {
                let track = central.robots.iter().find(|t| t.id == *r).unwrap();
                track.pose.position().distance_m(body) <= ASIDE_WITHIN_M
            }),
            "only robots within reach go aside: {aside:?}"
        );
        assert_eq!(central.robots[1].steps.last().map(|s| s.node), Some(exit));
        assert_eq!(central.watch[0].escalated_s, Some(31.0));

        // Replans while it lasts keep it aside.
        heard_where_they_are(&mut central, 32.0);
        central.replan(ReplanCause::Operator, 32.0).unwrap();
        assert_eq!(central.robots[1].steps.last().map(|s| s.node), Some(exit));

        let over_s = 31.0 + ASIDE_STEPS * central.config.step_time_s;
        heard_where_they_are(&mut central, over_s);
        central.end_detours(over_s);
        assert!(central.detours.is_empty());
        assert!(central.drain_events().iter().any(|e| matches!(
            e,
            CentralEvent::Replanned {
                cause: ReplanCause::AsideOver,
                ..
            }
        )));
        let goal = central.robots[1].goals.last().copied();
        assert_eq!(central.robots[1].steps.last().map(|s| s.node), goal);
    }

    /// Robot 1 of Test E is last heard on node 22 and heard again just past the middle of link
    /// 15-16. Node 16 is no neighbour of 22, but that is where it is: after a silence the robot
    /// is placed on the nearest node of the map, not near the node it was last heard on.
    #[test]
    fn a_robot_heard_again_is_placed_on_its_nearest_node() {
        let mut central = central("missions/test-e.toml");
        let robot = RobotId(1);
        // From its start on 21 down the column: 20, then 22.
        central.localise(robot, Pose::new(0.58, 1.0, 0.0), 0.0);
        central.localise(robot, Pose::new(0.58, 0.77, 0.0), 0.1);
        central.cycle(0.1);
        assert_eq!(central.map.id(central.robots()[0].node), NodeId(22));
        central.cycle(1.0);
        assert!(central.robots()[0].is_silent(), "no pose for 1 s: lost");
        central.localise(robot, Pose::new(0.86, 0.77, 0.0), 1.1);
        assert!(!central.robots()[0].is_silent());
        assert_eq!(
            central.map.id(central.robots()[0].node),
            NodeId(16),
            "not 15, the neighbour of 22 nearest to it"
        );
    }

    /// Two robots stopped short of node 18 on two of its links (held-out soak case 23212) are
    /// both nearest to it; the farther belongs to the other end of its link, so the fleet can
    /// be planned (the planner refuses two robots on one node).
    #[test]
    fn two_robots_short_of_one_node_are_placed_apart() {
        let mut central = central("missions/test-a.toml");
        let node = |id: u32| central.map.index_of(NodeId(id)).unwrap();
        let (n18, n42) = (node(18), node(42));
        let (r1, r2) = (central.robots[0].id, central.robots[1].id);
        central.localise(r1, Pose::new(1.024, 0.22, std::f64::consts::PI), 0.1);
        central.localise(r2, Pose::new(0.94, 0.308, 0.0), 0.1);
        assert_eq!((central.robots[0].node, central.robots[1].node), (n18, n18));
        central.cycle(0.1);
        assert_eq!(central.robots[0].node, n18, "the nearer keeps the node");
        assert_eq!(
            central.robots[1].node, n42,
            "the farther is on its link's other end"
        );
    }

    /// The complete fallback may send a robot at rest aside and back: installing such a plan
    /// reopens it with its rest node as its goal, so it is not done until it is back; a plan
    /// that keeps it on its node leaves it done.
    #[test]
    fn a_robot_at_rest_the_fallback_sends_aside_is_reopened_until_it_is_back() {
        use crate::plan::{Action, FleetPlan, PlanStep, RobotPlan, Step};
        let mut central = central("missions/test-a.toml");
        let (id, rest) = (central.robots[0].id, central.robots[0].node);
        let aside = central.map.neighbours(rest).next().expect("a neighbour").0;
        central.robots[0].reopen(Vec::new());
        central.robots[0].done = true;
        let heading = Heading::new(0).unwrap();
        let step = |k: u32, node: NodeIdx, action: Action| PlanStep {
            k: Step(k),
            node,
            heading,
            action,
        };
        let plan = |steps: Vec<PlanStep>| FleetPlan {
            robots: vec![RobotPlan {
                id,
                priority: 1,
                steps,
            }],
            makespan: Step(2),
            priority_raises: 0,
            expansions: 0,
            fallback: true,
        };
        central.install(
            &plan(vec![
                step(0, rest, Action::Start),
                step(1, rest, Action::Wait),
            ]),
            &[],
            1.0,
        );
        assert!(central.robots[0].done, "kept on its node, it stays done");
        let there_and_back = vec![
            step(0, rest, Action::Start),
            step(1, aside, Action::Move),
            step(2, rest, Action::Move),
        ];
        central.install(&plan(there_and_back), &[], 2.0);
        let track = &central.robots[0];
        assert!(!track.done, "sent aside, it is not done");
        assert_eq!(track.goals, vec![rest], "its rest node is its goal again");
    }

    /// A link that flickers at a fault's edge: one frame heard says where the robot is, not
    /// that it got the new list, so if it falls silent again before the relink is confirmed
    /// the nodes of the list it held stay held (seeded fault-safety case 3: a robot parked on
    /// one of them stood in the silent robot's way for good).
    #[test]
    fn a_flicker_of_radio_frees_no_node_the_silent_robot_held() {
        let mut central = central("missions/test-e.toml");
        let robot = RobotId(1);
        central.localise(robot, Pose::new(0.58, 1.0, 0.0), 0.0);
        central.cycle(0.08);
        central.cycle(1.0);
        assert!(central.robots()[0].is_silent());
        let held: Vec<NodeIdx> = central.robots()[0].reserved_nodes().collect();
        assert!(held.len() > 1, "its list's nodes are held: {held:?}");
        // Heard for one frame, then silent again.
        central.localise(robot, Pose::new(0.58, 1.0, 0.0), 1.1);
        central.cycle(1.12);
        assert!(!central.robots()[0].is_silent());
        central.cycle(1.7);
        assert!(central.robots()[0].is_silent(), "lost again");
        let held_again: Vec<NodeIdx> = central.robots()[0].reserved_nodes().collect();
        for n in &held {
            assert!(
                held_again.contains(n),
                "node {n:?} of the old list was freed"
            );
        }
        // Heard for as long as a loss takes: the link is back and the old holds are gone.
        for k in 0..8 {
            let t = 2.0 + 0.1 * f64::from(k);
            central.localise(robot, Pose::new(0.58, 1.0, 0.0), t);
            central.cycle(t);
        }
        let track = &central.robots()[0];
        assert_eq!(track.link, Link::Connected, "the relink is confirmed");
    }

    /// Three camera frames lost in a row (random loss, not a fault): the loss is taken back,
    /// no fault stays mapped and the node's fault probability is what it was.
    /// The swept-path test of a move about to begin: a body standing diagonally 12 cm beside
    /// the line ahead is in the way (soak case 9335), one square on the neighbouring node of a
    /// parallel line (15.6 cm, the shop floor's closest) is not, nor is one behind.
    #[test]
    fn a_move_is_held_for_a_body_its_sweep_would_reach() {
        use std::f64::consts::FRAC_PI_2;
        let (from, to) = (Point::new(0.78, 0.447), Point::new(0.94, 0.42));
        let diagonal = Pose::new(0.872, 0.541, 112.75f64.to_radians());
        assert!(in_the_way_of_move(diagonal, from, to));
        let square_beside = Pose::new(0.86, 0.42 + 0.156 + 0.01, 0.0);
        assert!(!in_the_way_of_move(square_beside, from, to));
        let turned_beside = Pose::new(0.86, 0.42 + 0.156 + 0.01, FRAC_PI_2);
        assert!(!in_the_way_of_move(turned_beside, from, to));
        let behind = Pose::new(0.6, 0.447, 0.0);
        assert!(!in_the_way_of_move(behind, from, to));
        let on_the_line = Pose::new(0.9, 0.43, 0.0);
        assert!(in_the_way_of_move(on_the_line, from, to));
    }

    /// A robot in Recovery Mode heard again and lost again before its link was trusted may
    /// still drive the recovery path it was on: the nodes held for it are in every connected
    /// robot's way, not only those of the list it was sent last (soak case 20530).
    #[test]
    fn the_held_path_of_a_robot_lost_again_in_recovery_is_avoided() {
        let mut central = central("missions/test-g.toml");
        assert_eq!(central.ways_of_silent_robots(), None, "nobody silent");
        let held = central.map.index_of(NodeId(16)).unwrap();
        let recovering = 1;
        central.robots[recovering].link.lose(0.0, []);
        central.robots[recovering].link.start_recovery(0.0, []);
        central.robots[recovering].hold([held]);
        let ways = central.ways_of_silent_robots().unwrap();
        for (i, avoid) in ways.iter().enumerate() {
            if i != recovering {
                assert!(avoid.contains(&held), "robot {i} avoids {avoid:?}");
            }
        }
    }

    #[test]
    fn a_loss_heard_again_within_a_second_is_taken_back() {
        let mut central = central("missions/test-a.toml");
        let robot = RobotId(1);
        let poses: Vec<(RobotId, Pose)> = central.robots().iter().map(|r| (r.id, r.pose)).collect();
        let start = poses[0].1;
        let mut t = 0.0;
        while t < 1.0 {
            for &(id, pose) in &poses {
                central.localise(id, pose, t);
            }
            central.cycle(t);
            t += 0.08;
        }
        let before = central.communication().fault_probability();
        // Robot 1 silent for 0.68 s: lost at the cycle after 0.51 s; the others heard.
        let last = t - 0.08;
        while t < last + 0.68 {
            for &(id, pose) in &poses[1..] {
                central.localise(id, pose, t);
            }
            central.cycle(t);
            t += 0.08;
        }
        assert!(central.robots()[0].is_silent(), "lost after 3 frames");
        assert!(
            !central.communication().faults().is_empty(),
            "its loss mapped a fault"
        );
        central.localise(robot, start, t);
        central.cycle(t);
        assert!(!central.robots()[0].is_silent());
        assert_eq!(central.false_losses(), 1);
        assert!(
            central.communication().faults().is_empty(),
            "the fault is taken back"
        );
        assert_eq!(central.communication().fault_probability(), before);
        assert!(central
            .drain_events()
            .iter()
            .any(|e| matches!(e, CentralEvent::FalseLoss { robot: r, .. } if *r == robot)));
    }
}
