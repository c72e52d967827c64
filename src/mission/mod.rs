//! Missions: which robots start where, which workstations each visits in order, where each
//! rests, and the supervisor, planner and kinematic parameters of the run (thesis 4.1, 4.2, 5).

mod file;
mod lifelong;

pub use file::{load_mission, parse_mission, LoadError, MissionError, MissionFile};
pub use lifelong::Lifelong;

use crate::geometry::Heading;
use crate::map::{NodeIdx, StationId};
use std::fmt;
use std::path::PathBuf;

/// A robot's number, as in the mission file and the command packet's N field.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct RobotId(pub u32);

impl fmt::Display for RobotId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "R{}", self.0)
    }
}

/// How the Planning Supervision Sub-Module reacts to robots drifting out of sync (thesis 4.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SupervisorMode {
    /// Replan only on the three critical conditions (Tests A, C, D, D').
    #[default]
    Critical,
    /// Replan whenever any robot is out of sync (Test B).
    Strict,
    /// Never replan for synchronisation.
    Off,
}

#[derive(Clone, Debug, PartialEq)]
pub struct SupervisorConfig {
    pub mode: SupervisorMode,
    /// Condition 1 of thesis 4.1: 10 cm in Tests A-C, 15 cm in D, 13 cm in D'.
    pub distance_threshold_m: f64,
    /// Condition 2 of thesis 4.1.
    pub max_step_difference: u32,
    /// How the Communication Supervision locks the nodes around a silent robot.
    pub lock_mode: LockMode,
    /// Whose rest stations inside a mapped fault are moved (`[supervisor] move_rests`).
    pub move_rests: MoveRests,
    /// What the Planning Supervision does while a robot is silent
    /// (`[supervisor] planning_while_lost`).
    pub planning_while_lost: PlanningWhileLost,
    /// A connected robot with goals that completes no step for this long raises the stuck
    /// alarm (`[supervisor] stuck_alarm_s`); none: the watchdog's 6 step times.
    pub stuck_alarm_s: Option<f64>,
}

/// What the Planning Supervision does while a robot is silent (`[supervisor]
/// planning_while_lost`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PlanningWhileLost {
    /// Beyond the thesis: it keeps watching the connected robots (the silent ones, whose
    /// progress nobody knows, are left out, and their nodes stay locked in every replan).
    /// Left unwatched through a long silence, connected robots drift out of step and collide.
    #[default]
    Connected,
    /// The thesis (4.2): overruled until every robot is heard again.
    Overruled,
}

/// Whose rest station is moved out of a mapped fault to the closest station with
/// communication (`[supervisor] move_rests`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MoveRests {
    /// Our reading of thesis 5.1: the rest station of a robot that just exited a fault. The
    /// thesis's Tests G and H need it: there the other robot still goes to its rest station
    /// inside the fault and is brought out by Recovery Mode.
    #[default]
    Exiting,
    /// Beyond the thesis (its 6.2): every robot's, as soon as the fault is mapped, so no robot
    /// is sent into a known fault to rest.
    All,
}

/// How the nodes around a silent robot are locked for the others (`[supervisor] lock`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LockMode {
    /// The thesis (4.2.1): the whole estimated fault and its entry/exit nodes.
    #[default]
    Area,
    /// Ours (thesis 6.2 future work): the silent robot's reserved nodes and the faulted nodes,
    /// but an entry/exit node only while the robot's predicted position is within one link of
    /// it; the others are freed.
    Window,
}

impl Default for SupervisorConfig {
    fn default() -> Self {
        Self {
            mode: SupervisorMode::Critical,
            distance_threshold_m: 0.10,
            max_step_difference: 1,
            lock_mode: LockMode::Area,
            move_rests: MoveRests::Exiting,
            planning_while_lost: PlanningWhileLost::Connected,
            stuck_alarm_s: None,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct PlannerConfig {
    /// COST of thesis eq. 4.2, in plan steps per unit of fault probability; 0 disables it.
    pub fault_cost: f64,
    /// Weight on TEA*'s heuristic (`PlanRequest::heuristic_weight`); `None`: the planner's
    /// default (1, each robot planned optimally, as the thesis).
    pub heuristic_weight: Option<f64>,
    /// Plans keep one step of slack between robots (`PlanRequest::one_step_robust`).
    pub one_step_robust: bool,
    /// Expansions of one robot's search and of one whole replan, at most; `None`: the
    /// planner's defaults (`plan::Budget`).
    pub search_expansions: Option<u32>,
    pub plan_expansions: Option<u64>,
    /// Robots with goals from which the complete planner plans first; `None`: the planner's
    /// default (`plan::DENSE_FLEET_ROBOTS`).
    pub dense_fleet_robots: Option<u32>,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        Self {
            fault_cost: 10.0,
            heuristic_weight: None,
            one_step_robust: true,
            search_expansions: None,
            plan_expansions: None,
            dense_fleet_robots: None,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Kinematics {
    /// 800 steps/s of the thesis's stepper motors = 4.09 cm/s (thesis 3.4.3).
    pub linear_speed_mps: f64,
    /// Nominal angular speed of the velocity control (WNOM). The thesis's quarter turn takes
    /// about 4.3 s (Table 3.2) once acceleration and the final-rotation slow-down are added; the
    /// simulator's calibration against that figure belongs to the simulator.
    pub angular_speed_radps: f64,
}

impl Default for Kinematics {
    fn default() -> Self {
        Self {
            linear_speed_mps: 0.0409,
            angular_speed_radps: 0.4,
        }
    }
}

/// One robot's assignment, resolved against the map.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotTask {
    pub id: RobotId,
    pub start: NodeIdx,
    pub start_station: Option<StationId>,
    pub heading: Heading,
    /// Visited in order (thesis Table 5.6 gives robots several).
    pub workstations: Vec<StationId>,
    pub rest: StationId,
    /// Whether `rest` was chosen as the nearest free station rather than named in the file.
    pub rest_is_nearest: bool,
}

impl RobotTask {
    /// The nodes the robot must reach, in order: its workstations, then its rest station.
    pub fn goal_nodes(&self, map: &crate::map::Map) -> Vec<NodeIdx> {
        self.workstations
            .iter()
            .chain(std::iter::once(&self.rest))
            .filter_map(|s| map.station_node(*s))
            .collect()
    }
}

/// A mission resolved against its map.
#[derive(Clone, Debug, PartialEq)]
pub struct Mission {
    pub name: String,
    pub source: PathBuf,
    pub map_path: PathBuf,
    pub faults_path: Option<PathBuf>,
    pub supervisor: SupervisorConfig,
    pub planner: PlannerConfig,
    pub kinematics: Kinematics,
    pub robots: Vec<RobotTask>,
    /// A lifelong mission's shift: robots are given new tasks until it is over.
    pub lifelong: Option<Lifelong>,
}
