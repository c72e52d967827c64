//! The simulated shop floor: robot bodies, a simulated overhead camera (thesis 3.3) and the
//! Robot Control Module of each robot (thesis 3.4), wired to the Central Control Module exactly
//! as the thesis's UDP packets wire them (Fig. 3.1), on one virtual clock:
//!
//! - every 10 ms tick: each body moves under its wheel command, with seeded slip and ripple;
//! - every 170 ms: the camera measures each robot (seeded jitter) and the central and the robot
//!   control receive that pose (the Fig. 3.8 packet's content);
//! - every 80 ms: the central runs its cycle and sends each robot its command list; each robot
//!   control runs its cycle on its latest pose estimate (the last camera pose advanced by the
//!   wheels' odometry) and sets new wheel speeds.
//!
//! A run is a function of the mission, the map and the seed: nothing here reads a clock.

use super::clock::{Tick, CONTROL_PERIOD_MS, LOCALISATION_PERIOD_MS, TICK_S};
use super::footprint::{footprint, overlapping_pairs, ContactCounter};
use super::kinematics::{integrate_arc, Body, BodyParams, WheelCommand};
use super::noise::{Noise, NoiseParams};
use crate::central::{Central, CentralConfig, CentralEvent};
use crate::control::recovery::RobotRecovery;
use crate::control::wheels::wheel_speeds;
use crate::control::{CommandList, ExecutorParams, RobotController, VelocityParams};
use crate::geometry::{wrap_angle_rad, Heading, Pose};
use crate::map::{Map, NodeIdx};
use crate::mission::{Mission, RobotId};
use crate::plan::PlanError;
use crate::supervise::recovery::RecoveryRules;

/// Everything about a simulated run besides the mission and the map.
#[derive(Clone, Debug)]
pub struct WorldConfig {
    pub seed: u64,
    pub noise: NoiseParams,
    pub body: BodyParams,
    pub velocity: VelocityParams,
    pub executor: ExecutorParams,
    /// No robot completing a step for this long, with a mission unfinished, is a deadlock.
    pub deadlock_after_s: f64,
    /// A run stops here whatever happens.
    pub max_time_s: f64,
    /// The central plans 1-robust (default) or as the thesis's TEA* (for experiments).
    pub one_step_robust: bool,
}

impl WorldConfig {
    pub fn new(mission: &Mission, map: &Map, seed: u64) -> Self {
        Self {
            seed,
            noise: NoiseParams::default(),
            body: BodyParams::default(),
            velocity: VelocityParams::from_kinematics(&mission.kinematics),
            // The offline timer keeps the central's step time (thesis 3.4.3-3.4.4).
            executor: ExecutorParams {
                step_time_s: crate::central::step_time_s(map, mission.kinematics.linear_speed_mps),
                ..ExecutorParams::default()
            },
            deadlock_after_s: 60.0,
            max_time_s: 3600.0,
            one_step_robust: true,
        }
    }
}

struct SimRobot {
    id: RobotId,
    body: Body,
    noise: Noise,
    controller: RobotController,
    /// The robot control's pose estimate: the last camera pose plus odometry since.
    estimate: Pose,
    wheels: WheelCommand,
}

/// What one tick did, for the shell (timing replans, recording, drawing).
#[derive(Debug, Default)]
pub struct TickOutcome {
    /// The simulated time of this tick.
    pub t_s: f64,
    pub events: Vec<CentralEvent>,
    /// Robot index pairs that came into contact this tick.
    pub new_contacts: Vec<(usize, usize)>,
    /// The central ran its cycle this tick.
    pub central_cycle: bool,
    /// With recording on: the camera's measurements this tick.
    pub localisations: Vec<(RobotId, Pose)>,
    /// With recording on: the command lists the central sent this tick.
    pub commands: Vec<(RobotId, CommandList)>,
}

/// The outcome of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    pub interventions_planning: u32,
    /// Simulated time until every robot finished (or the run stopped).
    pub exec_time_s: f64,
    pub collisions: u64,
    pub deadlocks: u32,
    /// Goals (workstations and rest stations) reached over goals assigned.
    pub tasks_completed: f64,
    pub finished: bool,
    pub interventions_communication: u32,
    pub recovery_activations: u32,
    pub recovered_robots: u32,
    /// Recovery paths a robot planned for itself that differ from the central's prediction
    /// (thesis 5.1; must be 0).
    pub recovery_mismatches: u32,
    /// Robots silent at the end of the run (must be 0 in a finished run).
    pub silent_at_end: u32,
}

pub struct World {
    central: Central,
    robots: Vec<SimRobot>,
    config: WorldConfig,
    tick: Tick,
    contacts: ContactCounter,
    goals_total: u32,
    /// When a robot last completed a plan step.
    progress_s: f64,
    deadlocked: bool,
    /// Whether ticks report localisations and command lists (for `--record` and replay).
    recording: bool,
    /// The central's Recovery Mode predictions not yet matched by the robot's own path.
    predicted_recoveries: Vec<(RobotId, Vec<(NodeIdx, Heading)>)>,
    /// Per robot, how many entries of its own recovery log were compared.
    recoveries_checked: Vec<usize>,
    recovery_mismatches: u32,
}

impl World {
    pub fn new(map: Map, mission: &Mission, config: WorldConfig) -> Result<Self, PlanError> {
        let robots = mission
            .robots
            .iter()
            .enumerate()
            .map(|(i, task)| {
                let p = map.position(task.start);
                let pose = Pose::new(p.x_m, p.y_m, task.heading.to_radians());
                SimRobot {
                    id: task.id,
                    body: Body::at_rest(pose),
                    noise: Noise::new(config.seed, i as u32, config.noise),
                    // Each robot carries the map and the mission's stations for its own
                    // Recovery Mode (thesis 5.1).
                    controller: RobotController::with_recovery(RobotRecovery::new(
                        map.clone(),
                        RecoveryRules::for_robot(mission, &map, task.id),
                    )),
                    estimate: pose,
                    wheels: WheelCommand::STOP,
                }
            })
            .collect::<Vec<_>>();
        let goals_total = mission
            .robots
            .iter()
            .map(|t| t.workstations.len() as u32 + 1)
            .sum();
        let central_config = CentralConfig {
            one_step_robust: config.one_step_robust,
            ..CentralConfig::from_mission(mission, &map)
        };
        let central = Central::with_config(map, mission, central_config, 0.0)?;
        Ok(Self {
            central,
            robots,
            config,
            tick: Tick::ZERO,
            contacts: ContactCounter::new(),
            goals_total,
            progress_s: 0.0,
            deadlocked: false,
            recording: false,
            predicted_recoveries: Vec::new(),
            recoveries_checked: vec![0; mission.robots.len()],
            recovery_mismatches: 0,
        })
    }

    /// Makes each tick report the localisations and command lists it carried.
    pub fn set_recording(&mut self, on: bool) {
        self.recording = on;
    }

    pub fn central(&self) -> &Central {
        &self.central
    }

    pub fn time_s(&self) -> f64 {
        self.tick.seconds()
    }

    /// Robot poses as the bodies really are (not as measured).
    pub fn poses(&self) -> impl Iterator<Item = (RobotId, Pose)> + '_ {
        self.robots.iter().map(|r| (r.id, r.body.pose))
    }

    pub fn is_over(&self) -> bool {
        self.central.all_done() || self.deadlocked || self.time_s() >= self.config.max_time_s
    }

    /// Advances the world by one 10 ms tick.
    pub fn tick(&mut self) -> TickOutcome {
        let now_s = self.tick.seconds();
        let mut outcome = TickOutcome {
            t_s: now_s,
            ..TickOutcome::default()
        };
        if self.tick.is_every(LOCALISATION_PERIOD_MS) {
            for robot in &mut self.robots {
                // The simulated camera: the true pose plus seeded jitter (thesis 3.3). The later
                // fault issue cuts these packets inside fault zones here.
                let (dx, dy, dtheta) = robot.noise.jitter();
                let p = robot.body.pose;
                let measured =
                    Pose::new(p.x_m + dx, p.y_m + dy, wrap_angle_rad(p.theta_rad + dtheta));
                self.central.localise(robot.id, measured, now_s);
                if self.recording {
                    outcome.localisations.push((robot.id, measured));
                }
                robot.estimate = measured;
            }
        }
        if self.tick.is_every(CONTROL_PERIOD_MS) {
            outcome.central_cycle = true;
            for (id, list) in self.central.cycle(now_s) {
                if self.recording {
                    outcome.commands.push((id, list.clone()));
                }
                if let Some(robot) = self.robots.iter_mut().find(|r| r.id == id) {
                    robot.controller.receive(list, now_s);
                }
            }
            for robot in &mut self.robots {
                let out = robot.controller.cycle(
                    robot.estimate,
                    now_s,
                    &self.config.velocity,
                    &self.config.executor,
                );
                let w = wheel_speeds(
                    out.linear_mps,
                    out.angular_radps,
                    self.config.body.wheel_base_m,
                );
                robot.wheels = WheelCommand {
                    left_mps: w.left_mps,
                    right_mps: w.right_mps,
                };
            }
            outcome.events = self.central.drain_events();
            self.check_recoveries(&outcome.events);
        }
        for robot in &mut self.robots {
            let disturbance = robot.noise.wheel_disturbance(now_s);
            robot
                .body
                .step(robot.wheels, TICK_S, &self.config.body, &disturbance);
            // Odometry counts commanded wheel travel, not the slip (the steppers do not know).
            let v = (robot.wheels.left_mps + robot.wheels.right_mps) / 2.0;
            let w =
                (robot.wheels.right_mps - robot.wheels.left_mps) / self.config.body.wheel_base_m;
            robot.estimate = integrate_arc(robot.estimate, v * TICK_S, w * TICK_S);
        }
        let shapes: Vec<_> = self
            .robots
            .iter()
            .map(|r| {
                footprint(
                    r.body.pose,
                    self.config.body.length_m,
                    self.config.body.width_m,
                )
            })
            .collect();
        outcome.new_contacts = self.contacts.update(overlapping_pairs(&shapes));

        // Deadlock rule: no robot completes a plan step for `deadlock_after_s` while some mission
        // is unfinished. Replans restart every plan at k = 0, so step indices alone cannot tell
        // progress; completed steps can.
        if outcome
            .events
            .iter()
            .any(|e| matches!(e, CentralEvent::StepDone { .. }))
        {
            self.progress_s = now_s;
        } else if !self.central.all_done() && now_s - self.progress_s > self.config.deadlock_after_s
        {
            self.deadlocked = true;
        }
        self.tick = self.tick.next();
        outcome
    }

    /// Thesis 5.1 as the thesis calls ideal: each path a silent robot plans for itself must be
    /// the path the central predicted for it. Predictions are queued from the central's events;
    /// each new entry of a robot's own log is compared with its oldest open prediction.
    fn check_recoveries(&mut self, events: &[CentralEvent]) {
        for event in events {
            if let CentralEvent::RecoveryActivated { robot, steps, .. } = event {
                let path = steps.iter().map(|s| (s.node, s.heading)).collect();
                self.predicted_recoveries.push((*robot, path));
            }
        }
        for (i, robot) in self.robots.iter().enumerate() {
            let Some(recovery) = robot.controller.recovery() else {
                continue;
            };
            let planned = recovery.log.len();
            while self.recoveries_checked[i] < planned {
                let own = &recovery.log[self.recoveries_checked[i]].steps;
                self.recoveries_checked[i] += 1;
                match self
                    .predicted_recoveries
                    .iter()
                    .position(|(r, _)| *r == robot.id)
                {
                    Some(at) => {
                        let (_, predicted) = self.predicted_recoveries.remove(at);
                        if &predicted != own {
                            self.recovery_mismatches += 1;
                        }
                    }
                    // The robot planned a path the central never predicted.
                    None => self.recovery_mismatches += 1,
                }
            }
        }
    }

    /// Runs to the end (every robot done, a deadlock, or the time limit).
    pub fn run(&mut self) -> RunSummary {
        while !self.is_over() {
            self.tick();
        }
        self.summary()
    }

    pub fn summary(&self) -> RunSummary {
        let reached: u32 = self.central.robots().iter().map(|r| r.goals_reached).sum();
        RunSummary {
            interventions_planning: self.central.planning_interventions(),
            exec_time_s: self.time_s(),
            collisions: self.contacts.total(),
            deadlocks: u32::from(self.deadlocked),
            tasks_completed: if self.goals_total == 0 {
                1.0
            } else {
                // A recovered robot's shift of rest station is one goal more than assigned.
                (f64::from(reached) / f64::from(self.goals_total)).min(1.0)
            },
            finished: self.central.all_done(),
            interventions_communication: self.central.communication_interventions(),
            recovery_activations: self.central.recovery_activations(),
            recovered_robots: self.central.recovered_robots() as u32,
            recovery_mismatches: self.recovery_mismatches,
            silent_at_end: self.central.robots().iter().filter(|r| r.silent).count() as u32,
        }
    }
}
