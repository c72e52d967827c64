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

mod track;

pub use track::{RobotTrack, StepDone};

use crate::control::{CommandList, TargetStep};
use crate::geometry::{Heading, Pose};
use crate::map::{Map, NodeIdx};
use crate::mission::{Mission, RobotId, SupervisorConfig};
use crate::plan::{FleetPlan, PlanError, PlanRequest, Planner, RobotRequest};
use crate::supervise::association::associate;
use crate::supervise::planning::{self, RobotProgress, Trigger};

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
}

impl CentralConfig {
    pub fn from_mission(mission: &Mission, map: &Map) -> Self {
        Self {
            supervisor: mission.supervisor.clone(),
            fault_cost: mission.planner.fault_cost,
            step_time_s: step_time_s(map, mission.kinematics.linear_speed_mps),
            arrived_within_m: 0.04,
            heading_within_rad: 10f64.to_radians(),
            association_jump_m: 0.3,
            one_step_robust: true,
        }
    }
}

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
}

/// The Central Control Module of one mission.
pub struct Central {
    map: Map,
    planner: Planner,
    config: CentralConfig,
    robots: Vec<RobotTrack>,
    /// Replans the Planning Supervision asked for (the thesis's "supervisor interventions").
    planning_interventions: u32,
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
        let planner = Planner::new(&map);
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
        let mut central = Self {
            map,
            planner,
            config,
            robots,
            planning_interventions: 0,
            events: Vec::new(),
        };
        central.replan(ReplanCause::Initial, now_s)?;
        Ok(central)
    }

    pub fn robots(&self) -> &[RobotTrack] {
        &self.robots
    }

    pub fn planning_interventions(&self) -> u32 {
        self.planning_interventions
    }

    /// Takes the events recorded since the last call.
    pub fn drain_events(&mut self) -> Vec<CentralEvent> {
        std::mem::take(&mut self.events)
    }

    pub fn all_done(&self) -> bool {
        self.robots.iter().all(|r| r.done)
    }

    /// A localisation for `robot` (thesis 3.3, every 170 ms). Unknown robots are ignored.
    pub fn localise(&mut self, robot: RobotId, pose: Pose, now_s: f64) {
        let (map, config) = (&self.map, &self.config);
        if let Some(track) = self.robots.iter_mut().find(|r| r.id == robot) {
            track.node = associate(
                map,
                pose.position(),
                Some(track.node),
                config.association_jump_m,
            );
            track.pose = pose;
            track.seen_s = now_s;
        }
    }

    /// One control cycle (thesis 3.4.2: every 80 ms): advance steps, supervise, maybe replan, and
    /// return every robot's command list.
    pub fn cycle(&mut self, now_s: f64) -> Vec<(RobotId, CommandList)> {
        for track in &mut self.robots {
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
                if done.mission_done {
                    self.events.push(CentralEvent::MissionDone {
                        t_s: now_s,
                        robot: track.id,
                    });
                }
            }
        }
        let triggers = {
            let fleet: Vec<RobotProgress> = self.robots.iter().map(RobotTrack::progress).collect();
            planning::check(&self.map, &self.config.supervisor, &fleet)
        };
        if !triggers.is_empty() {
            self.planning_interventions += 1;
            // A failed replan keeps the old plans; the next cycle asks again.
            let _ = self.replan(ReplanCause::Planning(triggers), now_s);
        }
        self.robots
            .iter()
            .map(|r| (r.id, r.command_list(&self.map)))
            .collect()
    }

    /// Plans every robot from where it stands now (thesis 4.1: all plans restart at k = 0).
    fn replan(&mut self, cause: ReplanCause, now_s: f64) -> Result<(), PlanError> {
        let request = PlanRequest {
            robots: self
                .robots
                .iter()
                .enumerate()
                .map(|(i, r)| RobotRequest {
                    id: r.id,
                    node: r.node,
                    heading: Heading::nearest(r.pose.theta_rad),
                    goals: if r.done { Vec::new() } else { r.goals.clone() },
                    priority: i as u32 + 1,
                    ignore_faults: false,
                })
                .collect(),
            fault_probability: Vec::new(),
            fault_cost: self.config.fault_cost,
            locked: Vec::new(),
            heuristic_weight: 1.0,
            one_step_robust: self.config.one_step_robust,
        };
        match self.planner.plan(&request) {
            Ok(plan) => {
                self.install(&plan, now_s);
                self.events.push(CentralEvent::Replanned {
                    t_s: now_s,
                    cause,
                    makespan: plan.makespan.0,
                    priority_raises: plan.priority_raises,
                    expansions: plan.expansions,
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

    fn install(&mut self, plan: &FleetPlan, now_s: f64) {
        for (track, robot_plan) in self.robots.iter_mut().zip(&plan.robots) {
            track.install(robot_plan, now_s);
        }
    }
}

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
