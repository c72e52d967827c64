//! The whole simulated system in one process: the physical floor ([`Floor`]: robot bodies and
//! the simulated overhead camera, thesis 3.3), the Robot Control Module of each robot (thesis
//! 3.4) and the Central Control Module, wired exactly as the thesis's UDP packets wire them
//! (Fig. 3.1), on one virtual clock:
//!
//! - every 10 ms tick: each body moves under its wheel command, with seeded slip and ripple;
//! - every 170 ms: the camera measures each robot (seeded jitter) and the central and the robot
//!   control receive that pose (the Fig. 3.8 packet's content);
//! - every 80 ms: the central runs its cycle and sends each robot its command list; each robot
//!   control runs its cycle on its latest pose estimate (the last camera pose advanced by the
//!   wheels' odometry) and sets new wheel speeds.
//!
//! With a fault set ([`WorldConfig::faults`]) both radio directions go through the fault model:
//! while a robot's true body centre is in an active zone ([`Floor::radio_cut`]), the central
//! gets no localisation of it and the robot gets neither command lists nor camera poses (the
//! overhead camera's pose reaches the robot by radio too), so it runs on odometry; a packet is
//! delivered only if the robot is outside every active zone both when it is sent and when it
//! arrives. Outside zones each robot's uplink and downlink are seeded [`PacketShim`]s (loss,
//! fixed delay, duplicates). Without a fault set the packets go straight through, exactly as
//! before faults existed.
//!
//! What is physical (bodies, scanners, camera, zones, contacts) is the [`Floor`]'s; the world
//! adds the central, the robot controllers with their pose estimates, the packet links and the
//! run's rules (deadlock, time limit, the recovery check).
//!
//! A run is a function of the mission, the map and the seed: nothing here reads a clock.

use super::clock::{CONTROL_PERIOD_MS, TICK_S};
use super::faults::{CentralRestart, FaultSet, FaultZone, PacketFaults, PacketShim};
use super::floor::{Floor, FloorConfig, FloorTick};
use super::kinematics::{integrate_arc, BodyParams, WheelCommand};
use super::noise::NoiseParams;
use super::outcome::{Outcome, StuckReason, StuckRobot};
use super::scanner::ScannerParams;
use crate::central::journal::JOURNAL_EVERY_S;
use crate::central::{Central, CentralConfig, CentralEvent, Journal};
use crate::control::recovery::RobotRecovery;
use crate::control::velocity::MotionState;
use crate::control::wheels::wheel_speeds;
use crate::control::{CommandList, ExecutorParams, LinkMode, RobotController, VelocityParams};
use crate::geometry::{wrap_angle_rad, Heading, Pose};
use crate::map::{Map, NodeIdx};
use crate::mission::{Mission, RobotId};
use crate::plan::PlanError;
use crate::supervise::recovery::RecoveryRules;

/// Plan steps (of the map's step time) with none completed, a mission unfinished, that make a
/// deadlock.
pub const DEADLOCK_AFTER_STEPS: f64 = 12.0;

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
    /// Injected communication faults; `None` (the default) is a perfect radio.
    pub faults: Option<FaultSet>,
    /// Each robot's safety scanner (`sim::scanner`), or none, as on the thesis's robots.
    pub scanner: Option<ScannerParams>,
}

impl WorldConfig {
    pub fn new(mission: &Mission, map: &Map, seed: u64) -> Self {
        let step_time_s = crate::central::step_time_s(map, mission.kinematics.linear_speed_mps);
        Self {
            seed,
            noise: NoiseParams::default(),
            body: BodyParams::default(),
            velocity: VelocityParams::from_kinematics(&mission.kinematics),
            // The offline timer keeps the central's step time (thesis 3.4.3-3.4.4).
            executor: ExecutorParams {
                step_time_s,
                ..ExecutorParams::default()
            },
            // Counted in steps: 60 s on the shop floor's 5 s steps. On a floor with longer
            // steps (the warehouse's 1 m links take 25.7 s) 60 s is two wait steps, less than
            // one robot may spend silent in a fault while the others wait for it.
            deadlock_after_s: DEADLOCK_AFTER_STEPS * step_time_s,
            max_time_s: 3600.0,
            one_step_robust: mission.planner.one_step_robust,
            faults: None,
            scanner: Some(ScannerParams::default()),
        }
    }

    /// The physical part of the run: what a [`Floor`] of it needs.
    pub fn floor(&self) -> FloorConfig {
        FloorConfig {
            seed: self.seed,
            noise: self.noise,
            body: self.body,
            faults: self.faults.clone(),
            scanner: self.scanner,
        }
    }
}

/// One robot's Robot Control Module (its body is on the [`Floor`]).
struct SimRobot {
    id: RobotId,
    controller: RobotController,
    /// The robot control's pose estimate: the last camera pose plus odometry since.
    estimate: Pose,
    /// The Velocity Control Function's state (Fig. 3.9) after the last control cycle.
    motion: MotionState,
}

/// One simulated robot as the console shows it: the true body and what its Robot Control
/// Module is doing.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotView {
    pub id: RobotId,
    /// The true body pose (not the camera's measurement).
    pub pose: Pose,
    pub wheels: WheelCommand,
    /// The Velocity Control Function's state (thesis Fig. 3.9).
    pub motion: MotionState,
    /// Whether the robot hears the central (thesis 3.4.2) or runs its last list alone (3.4.3).
    pub link: LinkMode,
    /// The safety scanner holds its drives.
    pub held: bool,
    /// The command list it executes (the last one it received).
    pub list: Option<CommandList>,
}

/// What travels on a robot's downlink.
#[derive(Clone, Debug)]
enum Downlink {
    /// The camera's measurement of the robot, relayed to it (it resets the odometry estimate).
    Pose(Pose),
    /// The `number`th list the central sent this robot (from 1, across central restarts).
    Commands { number: u64, list: CommandList },
}

/// A body that moved this far, or turned this much, since the last progress is progress.
const DEADLOCK_MOVE_M: f64 = 0.02;
const DEADLOCK_TURN_RAD: f64 = 10.0 * std::f64::consts::PI / 180.0;

/// One robot's radio links under the fault model; the floor says when the radio is cut.
struct Radio {
    /// Camera -> central localisation packets.
    up: PacketShim<Pose>,
    /// Central -> robot: camera poses and command lists.
    down: PacketShim<Downlink>,
}

/// Robot `i`'s uplink is stream `PACKET_STREAM | 2i`, its downlink `PACKET_STREAM | 2i + 1`,
/// disjoint from the noise and zone streams.
const PACKET_STREAM: u64 = 4 << 32;

/// Each robot's links, in mission order.
fn radios(packets: PacketFaults, seed: u64, robots: usize) -> Vec<Radio> {
    (0..robots as u64)
        .map(|i| Radio {
            up: PacketShim::new(packets, seed, PACKET_STREAM | (2 * i)),
            down: PacketShim::new(packets, seed, PACKET_STREAM | (2 * i + 1)),
        })
        .collect()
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
    /// With recording on: the localisations the central received this tick (with faults, fewer
    /// than the camera measured, and possibly late or twice).
    pub localisations: Vec<(RobotId, Pose)>,
    /// With recording on: the command lists the central sent this tick (before the fault model).
    pub commands: Vec<(RobotId, CommandList)>,
    /// Robots whose body centre entered an active fault zone this tick, with the zone's index in
    /// [`FaultSet::zones`].
    pub zone_entries: Vec<(RobotId, usize)>,
    /// Robots whose body centre left an active fault zone (or whose zone went inactive).
    pub zone_exits: Vec<(RobotId, usize)>,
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
    /// Times a robot's body centre entered an active fault zone (one per entry).
    pub fault_crossings: u32,
    pub interventions_communication: u32,
    pub recovery_activations: u32,
    pub recovered_robots: u32,
    /// Recovery paths a robot planned for itself that differ from every path the central
    /// predicted for it (thesis 5.1): how closely the central follows the robot.
    pub recovery_mismatches: u32,
    /// Of those, the paths with a node the central did not hold for the robot when it planned
    /// them: the other robots may be planned onto that node (thesis 5.1; must be 0).
    pub recovery_paths_unguarded: u32,
    /// Robots silent at the end of the run (must be 0 in a finished run).
    pub silent_at_end: u32,
    /// Recovery paths the robots planned by themselves (thesis 5.1).
    pub robot_recoveries: u32,
    /// Times a robot's safety scanner cut its drives (`WorldConfig::scanner`).
    pub safety_stops: u32,
    /// Plans the central refused because they broke the planner's rules (`plan::verify`;
    /// must be 0).
    pub plans_refused: u32,
    /// Command lists a robot applied after a newer one (must be 0).
    pub lists_out_of_order: u32,
    /// Goals every robot reached, over the run (a lifelong mission's throughput).
    pub goals_reached: u32,
    /// How the run ended.
    pub outcome: Outcome,
    /// The robots that had not finished, in mission order.
    pub stuck: Vec<StuckRobot>,
}

pub struct World {
    floor: Floor,
    central: Central,
    /// In mission order, as on the floor.
    robots: Vec<SimRobot>,
    config: WorldConfig,
    goals_total: u32,
    /// Each robot's tasks: its workstations and its rest arrival, in mission order.
    goals_per_robot: Vec<u32>,
    /// When a robot last completed a plan step.
    progress_s: f64,
    /// Each robot's body pose when progress was last seen.
    progress_poses: Vec<Pose>,
    deadlocked: bool,
    /// Whether ticks report localisations and command lists (for `--record` and replay).
    recording: bool,
    /// The packet links; `None` (a perfect radio) until the run has a fault set.
    radios: Option<Vec<Radio>>,
    /// The central's Recovery Mode predictions not yet matched by the robot's own path.
    predicted_recoveries: Vec<(RobotId, Vec<(NodeIdx, Heading)>)>,
    /// Per robot, how many entries of its own recovery log were compared.
    recoveries_checked: Vec<usize>,
    recovery_mismatches: u32,
    recovery_paths_unguarded: u32,
    restarts: CentralRestarts,
    /// Per robot, the command lists the central sent it, and the newest number it applied.
    lists_sent: Vec<u64>,
    lists_applied: Vec<u64>,
    /// Lists a robot applied after a newer one (must be 0).
    lists_out_of_order: u32,
    /// Plans refused by the centrals replaced at a restart (`Central::plans_refused`).
    plans_refused_before: u32,
}

/// The central's restarts of a run (`FaultSet::central_restarts`): what it needs to resume
/// the central as `agv central` does, from the journal written last.
struct CentralRestarts {
    mission: Mission,
    /// In order; `done` of them have begun.
    due: Vec<CentralRestart>,
    done: usize,
    /// The journal written last (every `JOURNAL_EVERY_S`), and when.
    journal: Option<(f64, Vec<u8>)>,
    /// While the central is down: when it is back.
    down_until_s: Option<f64>,
    /// Journals that could not be resumed from (a fault of ours: the run is judged failed).
    failures: Vec<String>,
}

impl World {
    pub fn new(map: Map, mission: &Mission, mut config: WorldConfig) -> Result<Self, PlanError> {
        // A lifelong mission ends with its shift, however long: the time limit is for missions
        // that should have ended.
        if let Some(lifelong) = &mission.lifelong {
            config.max_time_s = config.max_time_s.max(lifelong.duration_s);
        }
        let floor = Floor::new(&map, mission, &config.floor());
        let robots = mission
            .robots
            .iter()
            .zip(floor.poses())
            .map(|(task, (id, pose))| SimRobot {
                id,
                // Each robot carries the map and the mission's stations for its own Recovery
                // Mode (thesis 5.1).
                controller: RobotController::with_recovery(RobotRecovery::new(
                    map.clone(),
                    RecoveryRules::for_robot(mission, &map, task.id),
                )),
                estimate: pose,
                motion: MotionState::Stop,
            })
            .collect::<Vec<_>>();
        let goals_per_robot: Vec<u32> = mission
            .robots
            .iter()
            .map(|t| t.workstations.len() as u32 + 1)
            .collect();
        let goals_total = goals_per_robot.iter().sum();
        let central_config = CentralConfig {
            one_step_robust: config.one_step_robust,
            ..CentralConfig::from_mission(mission, &map)
        };
        let radios = config
            .faults
            .as_ref()
            .map(|set| radios(set.packets, config.seed, robots.len()));
        let restarts = CentralRestarts {
            mission: mission.clone(),
            due: config
                .faults
                .as_ref()
                .map(|set| set.central_restarts.clone())
                .unwrap_or_default(),
            done: 0,
            journal: None,
            down_until_s: None,
            failures: Vec::new(),
        };
        let central = Central::with_config(map, mission, central_config, 0.0)?;
        let progress_poses = floor.poses().map(|(_, pose)| pose).collect();
        let robots_len = robots.len();
        Ok(Self {
            floor,
            central,
            recoveries_checked: vec![0; robots.len()],
            robots,
            config,
            goals_total,
            goals_per_robot,
            progress_s: 0.0,
            progress_poses,
            deadlocked: false,
            recording: false,
            radios,
            predicted_recoveries: Vec::new(),
            recovery_mismatches: 0,
            recovery_paths_unguarded: 0,
            restarts,
            lists_sent: vec![0; robots_len],
            lists_applied: vec![0; robots_len],
            lists_out_of_order: 0,
            plans_refused_before: 0,
        })
    }

    /// The physical floor: bodies, camera, zones.
    pub fn floor(&self) -> &Floor {
        &self.floor
    }

    /// The physical floor, for tests that break it (`Floor::break_down`).
    pub fn floor_mut(&mut self) -> &mut Floor {
        &mut self.floor
    }

    /// Adds a communication dead spot from now on (the console's operator-injected zones),
    /// after every zone of the fault file; returns its index in [`World::fault_set`]. A world
    /// that ran with a perfect radio gets the fault model from here on, with no packet faults.
    pub fn inject_zone(&mut self, zone: FaultZone) -> usize {
        let z = self.floor.inject_zone(zone);
        if self.radios.is_none() {
            let packets = self
                .floor
                .fault_set()
                .map_or_else(PacketFaults::default, |set| set.packets);
            self.radios = Some(radios(packets, self.config.seed, self.robots.len()));
        }
        z
    }

    /// Removes every zone [`World::inject_zone`] added (the fault file's stay); returns how
    /// many. A robot inside one leaves it on the next tick.
    pub fn clear_injected_zones(&mut self) -> usize {
        self.floor.clear_injected_zones()
    }

    /// Clears the injected zone named `name` (the others stay); false if no injected zone not
    /// cleared yet has that name.
    pub fn clear_injected_zone(&mut self, name: &str) -> bool {
        let file_zones = self.floor.file_zone_count();
        let found = self.floor.fault_set().and_then(|set| {
            set.zones
                .iter()
                .enumerate()
                .skip(file_zones)
                .position(|(z, zone)| zone.name == name && !self.floor.zone_cleared(z))
                .map(|i| i + file_zones)
        });
        found.is_some_and(|z| self.floor.clear_injected_zone(z))
    }

    /// Whether zone `z` of [`World::fault_set`] was cleared by the operator.
    pub fn zone_cleared(&self, z: usize) -> bool {
        self.floor.zone_cleared(z)
    }

    /// How many zones came from the fault file (the rest of [`World::fault_set`] are injected).
    pub fn file_zone_count(&self) -> usize {
        self.floor.file_zone_count()
    }

    /// Whether zone `z` of [`World::fault_set`] is active now.
    pub fn zone_active(&mut self, z: usize) -> bool {
        self.floor.zone_active(z)
    }

    /// The central, for an operator's commands (the console's forced replans and new goals).
    pub fn central_mut(&mut self) -> &mut Central {
        &mut self.central
    }

    /// Each robot's body and Robot Control Module, in mission order.
    pub fn robot_views(&self) -> impl Iterator<Item = RobotView> + '_ {
        self.robots.iter().enumerate().map(|(i, r)| RobotView {
            id: r.id,
            pose: self.floor.pose_at(i),
            wheels: self.floor.wheels_at(i),
            motion: r.motion,
            link: r.controller.mode(),
            held: self.floor.odometry_at(i).held,
            list: r.controller.list().cloned(),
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
        self.floor.time_s()
    }

    /// Robot poses as the bodies really are (not as measured).
    pub fn poses(&self) -> impl Iterator<Item = (RobotId, Pose)> + '_ {
        self.floor.poses()
    }

    /// The fault set of the run, if any (zone names and areas).
    pub fn fault_set(&self) -> Option<&FaultSet> {
        self.floor.fault_set()
    }

    /// When the fault set's zones heal (`FaultSet::heal_at_s`), 0 without.
    fn heal_at_s(&self) -> f64 {
        self.config
            .faults
            .as_ref()
            .and_then(|f| f.heal_at_s)
            .unwrap_or(0.0)
    }

    pub fn is_over(&self) -> bool {
        self.central.all_done()
            || self.deadlocked
            || self.shift_over()
            || self.time_s() >= self.config.max_time_s
    }

    /// Advances the world by one 10 ms tick.
    pub fn tick(&mut self) -> TickOutcome {
        let control = self.floor.now().is_every(CONTROL_PERIOD_MS);
        let FloorTick {
            t_s: now_s,
            camera,
            zone_entries,
            zone_exits,
            ..
        } = self.floor.observe();
        let mut outcome = TickOutcome {
            t_s: now_s,
            zone_entries,
            zone_exits,
            ..TickOutcome::default()
        };
        self.restart_central_if_due(now_s);
        let central_up = self.restarts.down_until_s.is_none();
        for (i, fix) in camera.iter().flatten().enumerate() {
            let robot = &mut self.robots[i];
            match self.radios.as_mut().map(|radios| &mut radios[i]) {
                None => {
                    if central_up {
                        self.central.localise(robot.id, fix.pose, now_s);
                    }
                    if self.recording {
                        outcome.localisations.push((robot.id, fix.pose));
                    }
                    robot.estimate = fix.pose;
                }
                Some(radio) => {
                    if !fix.radio_cut {
                        radio.up.send(now_s, fix.pose);
                        radio.down.send(now_s, Downlink::Pose(fix.pose));
                    }
                }
            }
        }
        self.deliver_uplinks(now_s, central_up, &mut outcome);
        if control && central_up {
            outcome.central_cycle = true;
            let lists = self.central.cycle(now_s);
            self.journal_if_due(now_s);
            for (id, list) in lists {
                if self.recording {
                    outcome.commands.push((id, list.clone()));
                }
                let Some(i) = self.robots.iter().position(|r| r.id == id) else {
                    continue;
                };
                match self.radios.as_mut().map(|radios| &mut radios[i]) {
                    None => self.robots[i].controller.receive(list, now_s),
                    Some(radio) => {
                        self.lists_sent[i] += 1;
                        if !self.floor.radio_cut_at(i) {
                            let number = self.lists_sent[i];
                            radio.down.send(now_s, Downlink::Commands { number, list });
                        }
                    }
                }
            }
        }
        self.deliver_downlinks(now_s);
        if control {
            for (i, robot) in self.robots.iter_mut().enumerate() {
                // The scanner's output reaches the control module as on an industrial AGV:
                // whether it held the drives on the last tick.
                robot
                    .controller
                    .scanner_held(self.floor.odometry_at(i).held);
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
                self.floor.set_wheels_at(
                    i,
                    WheelCommand {
                        left_mps: w.left_mps,
                        right_mps: w.right_mps,
                    },
                );
                robot.motion = out.state;
            }
            outcome.events = self.central.drain_events();
            self.check_recoveries(&outcome.events, central_up);
        }
        outcome.new_contacts = self.floor.actuate();
        for (i, robot) in self.robots.iter_mut().enumerate() {
            // Odometry: the wheels' commanded travel over the tick, as the steppers count it.
            let (v, w) = self
                .floor
                .odometry_at(i)
                .last_tick
                .twist(self.config.body.wheel_base_m);
            robot.estimate = integrate_arc(robot.estimate, v * TICK_S, w * TICK_S);
        }

        // Deadlock rule: no robot completes a plan step for `deadlock_after_s` while some mission
        // is unfinished. Replans restart every plan at k = 0, so step indices alone cannot tell
        // progress; completed steps can. The central sees no step of a silent robot, so a body
        // that moved (2 cm, or turned 10 degrees) since the last progress counts too, and so
        // does a silent robot the central still has on its schedule (its last list or its
        // Recovery Mode path, one step per step time, thesis 3.4.3 and 5.1).
        let moved = self
            .floor
            .poses()
            .zip(&self.progress_poses)
            .any(|((_, pose), p)| {
                pose.position().distance_m(p.position()) >= DEADLOCK_MOVE_M
                    || wrap_angle_rad(pose.theta_rad - p.theta_rad).abs() >= DEADLOCK_TURN_RAD
            });
        let step_time_s = self.config.executor.step_time_s;
        let silent_on_schedule = self.central.robots().iter().any(|t| {
            t.link()
                .schedule_start_s()
                .is_some_and(|start_s| now_s < start_s + t.remaining_steps() as f64 * step_time_s)
        });
        // A robot the operator holds stands by the operator's choice: the fleet waiting on it
        // is no deadlock of the system, and the clock starts again when it is released.
        let operator_hold = self.central.robots().iter().any(|t| t.held_by_operator);
        if moved
            || silent_on_schedule
            || operator_hold
            || outcome
                .events
                .iter()
                .any(|e| matches!(e, CentralEvent::StepDone { .. }))
        {
            self.progress_s = now_s;
            for (p, (_, pose)) in self.progress_poses.iter_mut().zip(self.floor.poses()) {
                *p = pose;
            }
        } else if !self.central.all_done()
            && now_s - self.progress_s.max(self.heal_at_s()) > self.config.deadlock_after_s
        {
            // A fleet may stand while faults that heal later last (robots wait for a lock to
            // lift): with a heal time the deadlock clock starts no earlier than the heal.
            self.deadlocked = true;
        }
        outcome
    }

    /// With faults: hands the central the localisations that arrive now, unless the robot is in
    /// a zone.
    #[inline]
    fn deliver_uplinks(&mut self, now_s: f64, central_up: bool, outcome: &mut TickOutcome) {
        let Some(radios) = self.radios.as_mut() else {
            return;
        };
        for (i, (robot, radio)) in self.robots.iter().zip(radios).enumerate() {
            for pose in radio.up.deliver(now_s) {
                // A central that is down hears nothing; the datagram is gone.
                if central_up && !self.floor.radio_cut_at(i) {
                    self.central.localise(robot.id, pose, now_s);
                    if self.recording {
                        outcome.localisations.push((robot.id, pose));
                    }
                }
            }
        }
    }

    /// The central goes down at a restart's time, and is back `down_s` later resumed from the
    /// journal it wrote last (a fresh central of the mission if it had written none), as
    /// `agv central` started again resumes from its file.
    fn restart_central_if_due(&mut self, now_s: f64) {
        let restarts = &mut self.restarts;
        match restarts.down_until_s {
            None => {
                if restarts
                    .due
                    .get(restarts.done)
                    .is_some_and(|r| now_s >= r.at_s)
                {
                    let restart = restarts.due[restarts.done];
                    restarts.done += 1;
                    restarts.down_until_s = Some(restart.at_s + restart.down_s);
                }
            }
            Some(back_s) if now_s >= back_s => {
                restarts.down_until_s = None;
                let map = self.central.map().clone();
                let config = self.central.config().clone();
                // The world's clock ran on while the central was down, so the journal's
                // moment on it is when it was taken: its timers keep their times, as the
                // robots' own offline schedules and Recovery Mode timers did meanwhile (the
                // central's predictions must come no later than the robots' own).
                let resumed = match &restarts.journal {
                    Some((taken_s, bytes)) => Journal::from_bytes(bytes)
                        .map_err(|e| e.to_string())
                        .and_then(|journal| {
                            Central::resume_after_downtime(
                                map,
                                &restarts.mission,
                                config,
                                journal,
                                *taken_s,
                                now_s,
                            )
                            .map_err(|e| e.to_string())
                        }),
                    None => Central::with_config(map, &restarts.mission, config, now_s)
                        .map_err(|e| e.to_string()),
                };
                match resumed {
                    Ok(central) => {
                        self.plans_refused_before += self.central.plans_refused();
                        self.central = central;
                    }
                    Err(e) => restarts
                        .failures
                        .push(format!("the central could not resume at {now_s:.2} s: {e}")),
                }
            }
            Some(_) => {}
        }
    }

    /// Every `JOURNAL_EVERY_S`, after a cycle, the journal a restart would resume from (only
    /// in runs that have restarts still to come).
    fn journal_if_due(&mut self, now_s: f64) {
        let restarts = &mut self.restarts;
        if restarts.done >= restarts.due.len() {
            return;
        }
        if restarts
            .journal
            .as_ref()
            .is_some_and(|(at_s, _)| now_s - at_s < JOURNAL_EVERY_S)
        {
            return;
        }
        restarts.journal = Some((now_s, self.central.journal(now_s).to_bytes()));
    }

    /// The central restarts begun so far, and the resumes that failed (each a fault of ours).
    pub fn central_restarts(&self) -> (usize, &[String]) {
        (self.restarts.done, &self.restarts.failures)
    }

    /// With faults: hands each robot the poses and command lists that arrive now, unless it is in
    /// a zone.
    #[inline]
    fn deliver_downlinks(&mut self, now_s: f64) {
        let Some(radios) = self.radios.as_mut() else {
            return;
        };
        for (i, (robot, radio)) in self.robots.iter_mut().zip(radios).enumerate() {
            let applied = &mut self.lists_applied[i];
            for packet in radio.down.deliver(now_s) {
                if self.floor.radio_cut_at(i) {
                    continue;
                }
                match packet {
                    Downlink::Pose(pose) => {
                        robot.estimate = pose;
                        robot.controller.receive_pose(now_s);
                    }
                    Downlink::Commands { number, list } => {
                        // A safety rule the soak checks: a list never replaces a newer one
                        // (the processes' `SeqFilter`, invariant 12; a copy of the newest is
                        // harmless).
                        if number < *applied {
                            self.lists_out_of_order += 1;
                        }
                        *applied = number.max(*applied);
                        robot.controller.receive(list, now_s);
                    }
                }
            }
        }
    }

    /// The central's events since the last tick, taken now: after an operator's command, so a
    /// console logs what it did without waiting for the next tick. They are checked as a
    /// tick's are (`check_recoveries`).
    pub fn take_central_events(&mut self) -> Vec<CentralEvent> {
        let events = self.central.drain_events();
        let central_up = self.restarts.down_until_s.is_none();
        self.check_recoveries(&events, central_up);
        events
    }

    /// Thesis 5.1: each path a silent robot plans for itself should be one the central
    /// predicted (`recovery_mismatches` counts those that are not), and must be predicted or
    /// lie on nodes the central holds for it (`recovery_paths_unguarded`). Predictions are
    /// queued from the central's events; each new entry of a robot's own log is compared with
    /// its open predictions, and a robot's open predictions close once the central hears it
    /// again.
    fn check_recoveries(&mut self, events: &[CentralEvent], central_up: bool) {
        for event in events {
            if let CentralEvent::RecoveryActivated { robot, steps, .. }
            | CentralEvent::RecoveryForeseen { robot, steps, .. } = event
            {
                let path = steps.iter().map(|s| (s.node, s.heading)).collect();
                self.predicted_recoveries.push((*robot, path));
            }
        }
        // A path a robot plans while the central is down waits for the central's return: no
        // central predicts anything meanwhile, and the one resumed from the journal predicts
        // the paths due by then at once, before any other robot is planned.
        let robots = if central_up { &self.robots[..] } else { &[] };
        for (i, robot) in robots.iter().enumerate() {
            let Some(recovery) = robot.controller.recovery() else {
                continue;
            };
            let planned = recovery.log.len();
            while self.recoveries_checked[i] < planned {
                let own = &recovery.log[self.recoveries_checked[i]].steps;
                self.recoveries_checked[i] += 1;
                // The robot's own path must be one the central predicted for it: the one it
                // activated, or one it foresaw for a list the robot may have held instead.
                let matching = self
                    .predicted_recoveries
                    .iter()
                    .position(|(r, predicted)| *r == robot.id && predicted == own);
                match matching {
                    Some(at) => {
                        self.predicted_recoveries.remove(at);
                    }
                    None => {
                        // The robot planned a path the central never predicted. Still safe if
                        // every node of it is held for the robot: no other robot is planned
                        // onto a held node (the central holds every path it foresees, and the
                        // rest of each list the robot may hold).
                        let held = self
                            .central
                            .robots()
                            .iter()
                            .find(|t| t.id == robot.id)
                            .is_some_and(|t| {
                                t.is_silent()
                                    && own.iter().all(|(n, _)| t.reserved_nodes().any(|r| r == *n))
                            });
                        if !held {
                            self.recovery_paths_unguarded += 1;
                        }
                        if let Some(at) = self
                            .predicted_recoveries
                            .iter()
                            .position(|(r, _)| *r == robot.id)
                        {
                            self.predicted_recoveries.remove(at);
                        }
                        self.recovery_mismatches += 1;
                    }
                }
            }
        }
        // A robot the central hears again no longer needs to plan the predicted path by
        // itself: it follows the central's list (the predicted path, if it got it while the
        // central still had it silent). Only a path it plans while the central hears it, or
        // plans by itself later, is compared against the central's later predictions.
        let central = &self.central;
        self.predicted_recoveries.retain(|(id, _)| {
            central
                .robots()
                .iter()
                .find(|t| t.id == *id)
                .is_some_and(|t| t.is_silent())
        });
    }

    /// The share of the tasks done: each workstation, and each robot's arrival at rest, is one
    /// task (`RobotTrack::tasks_done`).
    fn tasks_completed(&self) -> f64 {
        if self.goals_total == 0 {
            return 1.0;
        }
        let done: u32 = self
            .central
            .robots()
            .iter()
            .zip(&self.goals_per_robot)
            .map(|(t, &tasks)| {
                // A lifelong robot is never done: its share is the mission file's first tasks
                // it has reached (the tasks drawn after them are `goals_reached`).
                if self.central.config().lifelong.is_some() {
                    t.goals_reached.min(tasks)
                } else {
                    t.tasks_done(tasks)
                }
            })
            .sum();
        f64::from(done) / f64::from(self.goals_total)
    }

    /// Runs to the end (every robot done, a deadlock, or the time limit).
    pub fn run(&mut self) -> RunSummary {
        while !self.is_over() {
            self.tick();
        }
        self.summary()
    }

    /// Whether a lifelong mission's shift is over: the run ends there, as a mission does once
    /// every robot rests.
    pub fn shift_over(&self) -> bool {
        (self.central.config().lifelong.as_ref()).is_some_and(|l| !l.on_shift(self.time_s()))
    }

    pub fn summary(&self) -> RunSummary {
        let tracks = self.central.robots();
        let collisions = self.floor.collisions();
        let shift_over = self.shift_over();
        let outcome = Outcome::judge(
            collisions,
            self.central.all_done()
                || (shift_over && !self.deadlocked && !tracks.iter().any(|t| t.is_silent())),
            tracks.iter().any(|t| t.is_silent()),
            self.deadlocked,
        );
        let stuck: Vec<StuckRobot> = tracks
            .iter()
            // At the end of a shift every robot is at work: only the silent ones are stuck
            // (and all of them, if the fleet deadlocked).
            .filter(|t| (!t.done && (!shift_over || self.deadlocked)) || t.is_silent())
            .map(|t| StuckRobot {
                robot: t.id,
                node: t.node,
                since_s: if t.is_silent() {
                    t.seen_s
                } else {
                    t.last_step_s
                },
                reason: if t.is_silent() {
                    StuckReason::Silent
                } else if self.deadlocked {
                    StuckReason::NoProgress
                } else {
                    StuckReason::Unfinished
                },
            })
            .collect();
        RunSummary {
            outcome,
            stuck,
            interventions_planning: self.central.planning_interventions(),
            exec_time_s: self.time_s(),
            collisions,
            deadlocks: u32::from(self.deadlocked),
            tasks_completed: self.tasks_completed(),
            finished: self.central.all_done() || (shift_over && !self.deadlocked),
            interventions_communication: self.central.communication_interventions(),
            recovery_activations: self.central.recovery_activations(),
            recovered_robots: self.central.recovered_robots() as u32,
            recovery_mismatches: self.recovery_mismatches,
            recovery_paths_unguarded: self.recovery_paths_unguarded,
            silent_at_end: self
                .central
                .robots()
                .iter()
                .filter(|r| r.is_silent())
                .count() as u32,
            robot_recoveries: self.recoveries_checked.iter().sum::<usize>() as u32,
            safety_stops: self.floor.safety_stops(),
            fault_crossings: self.floor.fault_crossings(),
            plans_refused: self.plans_refused_before + self.central.plans_refused(),
            lists_out_of_order: self.lists_out_of_order,
            goals_reached: tracks.iter().map(|t| t.goals_reached).sum(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::load_mission;
    use crate::sim::FaultSet;
    use std::path::Path;

    /// Test A with a perfect radio that still goes through the packet links.
    fn world_with_radios() -> World {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/test-a.toml");
        let (mission, map) = load_mission(&path, None).unwrap();
        let config = WorldConfig {
            faults: Some(FaultSet::default()),
            ..WorldConfig::new(&mission, &map, 1)
        };
        World::new(map, &mission, config).unwrap()
    }

    #[test]
    fn a_command_list_applied_after_a_newer_one_is_counted_and_a_copy_is_not() {
        let mut world = world_with_radios();
        while world.lists_sent[0] < 3 {
            world.tick();
        }
        assert_eq!(world.summary().lists_out_of_order, 0);
        let now_s = world.time_s();
        let newest = world.lists_sent[0];
        let list = world.robots[0].controller.list().cloned().unwrap();
        let radio = &mut world.radios.as_mut().unwrap()[0];
        // A copy of the newest list, then one older: only the older counts.
        let copy = Downlink::Commands {
            number: newest,
            list: list.clone(),
        };
        radio.down.send(now_s, copy);
        let older = Downlink::Commands {
            number: newest - 1,
            list,
        };
        radio.down.send(now_s, older);
        world.deliver_downlinks(now_s);
        assert_eq!(world.summary().lists_out_of_order, 1);
    }
}
