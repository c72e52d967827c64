//! The physical shop floor alone: each robot's body, wheels and safety scanner, the simulated
//! overhead camera (thesis 3.3) and the places where the radio is cut (the fault model's zones),
//! on the simulator's 10 ms clock. No Central Control Module and no Robot Control Module live
//! here: a robot drives on the wheel command it was last given ([`Floor::set_wheels`]), and what
//! leaves the floor is what the real hardware of thesis 3.2.1 and 3.3 would report:
//!
//! - every 170 ms a camera frame: each robot's true pose plus seeded jitter, and whether its
//!   body centre is in an active fault zone, where no radio packet reaches it or leaves it;
//! - at any time each robot's odometry: the cumulative travel of each wheel as its stepper
//!   counts it (the commanded speeds, blind to slip), and whether its scanner holds it;
//! - zone entries and exits, new contacts, safety stops and zone crossings, for the figures.
//!
//! This is the part of the simulation the process `agv sim-fleet` serves over UDP (thesis
//! Fig. 3.1): the Robot Control Module sends it wheel commands and reads odometry, the camera
//! frames go to the Central Control Module and on to the robots, and the datagrams of a robot for
//! which [`Floor::radio_cut`] holds are dropped. [`super::World`] adds, in one process on the
//! same clock, the central, one [`crate::control::RobotController`] per robot (whose pose estimate
//! is the last camera pose advanced by this odometry) and the seeded [`super::PacketShim`] links
//! between them.
//!
//! A tick is, in order: zones (on the true poses at the tick's time), the camera, then the
//! scanner and the wheels, then contacts. `World` runs its whole control stack between the camera
//! and the wheels (the two halves `observe` and `actuate`), so a wheel command given in a control
//! cycle moves the body in that same tick; [`Floor::tick`] runs both halves at once, for a shell
//! whose wheel commands arrive between ticks.
//!
//! A floor is a function of the map, the mission's start poses and the seed: nothing here reads
//! a clock.

use super::clock::{Tick, LOCALISATION_PERIOD_MS, TICK_S};
use super::faults::{FaultInjector, FaultSet, FaultZone};
use super::footprint::{footprint, overlapping_pairs, ContactCounter};
use super::kinematics::{Body, BodyParams, WheelCommand};
use super::noise::{Noise, NoiseParams};
use super::scanner::{
    drive_into_turn, field_blocked, is_turning_on_the_spot, reach_m, ScannerParams,
};
use crate::geometry::NearIndex;
use crate::geometry::{wrap_angle_rad, Point, Pose};
use crate::map::Map;
use crate::mission::{Mission, RobotId};

/// Everything about the floor besides the map and the mission's robots.
#[derive(Clone, Debug)]
pub struct FloorConfig {
    pub seed: u64,
    pub noise: NoiseParams,
    pub body: BodyParams,
    /// The fault set whose zones cut the radio; `None` is a perfect radio. Its packet faults are
    /// not the floor's business: whoever carries the packets applies them.
    pub faults: Option<FaultSet>,
    /// Each robot's safety scanner, or none, as on the thesis's robots.
    pub scanner: Option<ScannerParams>,
}

/// What one robot's wheel encoders report: the steppers' view, which counts the commanded
/// travel and knows nothing of slip (thesis 3.2.1: the robots drive stepper motors).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Odometry {
    /// The left wheel's travel since the start, metres (backwards counts negative).
    pub left_m: f64,
    /// The right wheel's travel since the start, metres.
    pub right_m: f64,
    /// The speeds the steppers ran at over the last tick: the robot's wheel command, or a stop
    /// while the scanner held the drives.
    pub last_tick: WheelCommand,
    /// The safety scanner held the drives over the last tick.
    pub held: bool,
}

/// The camera's measurement of one robot in one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraFix {
    pub robot: RobotId,
    /// The true pose plus seeded jitter (thesis 3.3).
    pub pose: Pose,
    /// The robot's body centre is in an active fault zone: the radio cannot carry this fix to
    /// the central, nor anything to or from the robot.
    pub radio_cut: bool,
}

/// What one tick of the floor did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FloorTick {
    /// The simulated time of this tick.
    pub t_s: f64,
    /// Every 170 ms (`LOCALISATION_PERIOD_MS`), tick 0 included: one fix per robot, in mission
    /// order, measured before the bodies moved this tick.
    pub camera: Option<Vec<CameraFix>>,
    /// Robots whose body centre entered an active zone this tick, with the zone's index in
    /// [`FaultSet::zones`]; a robot that starts inside a zone enters it at t = 0.
    pub zone_entries: Vec<(RobotId, usize)>,
    /// Robots whose body centre left an active zone (or whose zone went inactive).
    pub zone_exits: Vec<(RobotId, usize)>,
    /// Robot index pairs (mission order) that came into contact this tick.
    pub new_contacts: Vec<(usize, usize)>,
}

/// A wheel command for a robot the mission does not have.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("robot {0} is not on this floor")]
pub struct UnknownRobot(pub RobotId);

/// A robot back in the zone it left less than this ago is still on the same crossing: the
/// central could not even have noticed the gap (it needs 3 missed camera frames, 0.51 s), and
/// a body wobbling on a zone's edge would otherwise count many crossings.
const SAME_CROSSING_S: f64 = 0.51;

struct FloorRobot {
    id: RobotId,
    body: Body,
    noise: Noise,
    /// The latest wheel command.
    wheels: WheelCommand,
    odometry: Odometry,
    /// The active zone the body centre is in, as of the current tick.
    zone: Option<usize>,
    /// The zone the body centre last left, and when.
    left_zone: Option<(usize, f64)>,
    /// Its drives have failed (`Floor::break_down`): it stands where it is, radio on.
    broken_down: bool,
}

pub struct Floor {
    /// In mission order.
    robots: Vec<FloorRobot>,
    body: BodyParams,
    scanner: Option<ScannerParams>,
    seed: u64,
    /// The tick the next call to `observe` (or [`Floor::tick`]) runs.
    tick: Tick,
    contacts: ContactCounter,
    safety_stops: u32,
    /// `None` until the run has a fault set or a zone is injected: no zones are tracked.
    faults: Option<FaultSet>,
    /// Always the zones of `faults` (none without it), prepared for queries.
    injector: FaultInjector,
    /// Zones of the fault file; those after them in `faults` were injected at run time.
    file_zones: usize,
    fault_crossings: u32,
}

impl Floor {
    /// The mission's robots at rest on their start nodes, wheels stopped.
    pub fn new(map: &Map, mission: &Mission, config: &FloorConfig) -> Self {
        let robots = mission
            .robots
            .iter()
            .enumerate()
            .map(|(i, task)| {
                let p = map.position(task.start);
                FloorRobot {
                    id: task.id,
                    body: Body::at_rest(Pose::new(p.x_m, p.y_m, task.heading.to_radians())),
                    noise: Noise::new(config.seed, i as u32, config.noise),
                    wheels: WheelCommand::STOP,
                    odometry: Odometry::default(),
                    zone: None,
                    left_zone: None,
                    broken_down: false,
                }
            })
            .collect();
        let faults = config.faults.clone();
        let injector = FaultInjector::new(
            faults.as_ref().unwrap_or(&FaultSet::default()),
            map,
            config.seed,
        );
        Self {
            robots,
            body: config.body,
            scanner: config.scanner,
            seed: config.seed,
            tick: Tick::ZERO,
            contacts: ContactCounter::new(),
            safety_stops: 0,
            file_zones: faults.as_ref().map_or(0, |set| set.zones.len()),
            faults,
            injector,
            fault_crossings: 0,
        }
    }

    /// Sets the wheel speeds `robot` drives at from the next tick on, until the next command.
    pub fn set_wheels(&mut self, robot: RobotId, cmd: WheelCommand) -> Result<(), UnknownRobot> {
        let i = self.index(robot).ok_or(UnknownRobot(robot))?;
        self.set_wheels_at(i, cmd);
        Ok(())
    }

    /// A mechanical breakdown, for tests of what the fleet does about a robot that cannot move:
    /// from the next tick `robot`'s drives stop for good, whatever it is commanded; its radio
    /// and its camera marker keep working.
    pub fn break_down(&mut self, robot: RobotId) -> Result<(), UnknownRobot> {
        let i = self.index(robot).ok_or(UnknownRobot(robot))?;
        self.robots[i].broken_down = true;
        self.set_wheels_at(i, WheelCommand::STOP);
        Ok(())
    }

    /// Advances the floor by one 10 ms tick on the wheel commands it has.
    pub fn tick(&mut self) -> FloorTick {
        let mut tick = self.observe();
        tick.new_contacts = self.actuate();
        tick
    }

    /// What `robot`'s wheel encoders and scanner report now (`None` for a robot not here).
    pub fn odometry(&self, robot: RobotId) -> Option<Odometry> {
        self.index(robot).map(|i| *self.odometry_at(i))
    }

    /// Whether `robot`'s true body centre is in an active fault zone as of the current tick, so
    /// that no datagram reaches it or leaves it (false for a robot not here).
    pub fn radio_cut(&self, robot: RobotId) -> bool {
        self.index(robot).is_some_and(|i| self.radio_cut_at(i))
    }

    /// The wheel command `robot` drives at (`None` for a robot not here).
    pub fn wheels(&self, robot: RobotId) -> Option<WheelCommand> {
        self.index(robot).map(|i| self.wheels_at(i))
    }

    /// Robot poses as the bodies really are (not as measured), in mission order.
    pub fn poses(&self) -> impl Iterator<Item = (RobotId, Pose)> + '_ {
        self.robots.iter().map(|r| (r.id, r.body.pose))
    }

    /// The tick the floor is at: the next [`Floor::tick`] runs it.
    pub fn now(&self) -> Tick {
        self.tick
    }

    pub fn time_s(&self) -> f64 {
        self.tick.seconds()
    }

    /// Collisions so far (a contact that lasts counts once).
    pub fn collisions(&self) -> u64 {
        self.contacts.total()
    }

    /// Whether the robots carry safety scanners (`FloorConfig::scanner`).
    pub fn has_scanner(&self) -> bool {
        self.scanner.is_some()
    }

    /// Times a robot's safety scanner cut its drives.
    pub fn safety_stops(&self) -> u32 {
        self.safety_stops
    }

    /// Times a robot's body centre entered an active zone, a re-entry within 0.51 s of leaving
    /// the same zone not counted again.
    pub fn fault_crossings(&self) -> u32 {
        self.fault_crossings
    }

    /// The run's fault set with the zones injected so far, if any.
    pub fn fault_set(&self) -> Option<&FaultSet> {
        self.faults.as_ref()
    }

    /// Adds a communication dead spot from now on (the console's operator-injected zones),
    /// after every zone of the fault file; returns its index in [`Floor::fault_set`]. A floor
    /// with a perfect radio gets a fault set from here on, with no packet faults.
    pub fn inject_zone(&mut self, zone: FaultZone) -> usize {
        let set = self.faults.get_or_insert_with(FaultSet::default);
        self.injector.push_zone(&zone, self.seed);
        set.zones.push(zone);
        set.zones.len() - 1
    }

    /// Removes every zone [`Floor::inject_zone`] added (the fault file's stay); returns how
    /// many. A robot inside one leaves it on the next tick.
    pub fn clear_injected_zones(&mut self) -> usize {
        let Some(set) = self.faults.as_mut() else {
            return 0;
        };
        let removed = set.zones.len().saturating_sub(self.file_zones);
        set.zones.truncate(self.file_zones);
        self.injector.truncate_zones(self.file_zones);
        removed
    }

    /// Clears injected zone `z` (of [`Floor::fault_set`]): never active again, the others
    /// keep their indices. False for a fault file's zone or an unknown one.
    pub fn clear_injected_zone(&mut self, z: usize) -> bool {
        z >= self.file_zones && self.injector.clear_zone(z)
    }

    /// Whether zone `z` was cleared by [`Floor::clear_injected_zone`].
    pub fn zone_cleared(&self, z: usize) -> bool {
        self.injector.is_cleared(z)
    }

    /// How many zones came from the fault file (the rest of [`Floor::fault_set`] are injected).
    pub fn file_zone_count(&self) -> usize {
        self.file_zones
    }

    /// Whether zone `z` of [`Floor::fault_set`] is active now.
    pub fn zone_active(&mut self, z: usize) -> bool {
        let now_s = self.time_s();
        self.faults.is_some() && self.injector.is_active(z, now_s)
    }

    /// The first half of a tick: the zones each body centre is in now, and the camera frame if
    /// one is due. Exactly one `actuate` follows each call.
    #[inline]
    pub(super) fn observe(&mut self) -> FloorTick {
        let now_s = self.tick.seconds();
        let mut tick = FloorTick {
            t_s: now_s,
            ..FloorTick::default()
        };
        self.update_zones(now_s, &mut tick);
        if self.tick.is_every(LOCALISATION_PERIOD_MS) {
            let frame = self.robots.iter_mut().map(|robot| {
                // The jitter is drawn whether or not the radio carries the fix, so faults shift
                // no noise.
                let (dx, dy, dtheta) = robot.noise.jitter();
                let p = robot.body.pose;
                CameraFix {
                    robot: robot.id,
                    pose: Pose::new(p.x_m + dx, p.y_m + dy, wrap_angle_rad(p.theta_rad + dtheta)),
                    radio_cut: robot.zone.is_some(),
                }
            });
            tick.camera = Some(frame.collect());
        }
        tick
    }

    /// The second half of a tick: each scanner decides on the true bodies, each body moves under
    /// its wheel command (or stands, held), the encoders count, contacts are counted, and the
    /// clock moves on. Returns the new contacts.
    #[inline]
    pub(super) fn actuate(&mut self) -> Vec<(usize, usize)> {
        let now_s = self.tick.seconds();
        let body_params = self.body;
        let bodies: Vec<_> = self
            .robots
            .iter()
            .map(|r| footprint(r.body.pose, body_params.length_m, body_params.width_m))
            .collect();
        // The centres of the robots commanded to turn on the spot (held or not), whose swept
        // circles a driving robot keeps out of.
        let turning: Vec<Option<Point>> = self
            .robots
            .iter()
            .map(|r| {
                let (v, w) = r.wheels.twist(body_params.wheel_base_m);
                is_turning_on_the_spot(v, w).then(|| r.body.pose.position())
            })
            .collect();
        // Only robots within the scanner's reach can hold one another: found through an index
        // of the centres, so a tick costs about the fleet's size, not its square.
        let near = NearIndex::new(self.robots.iter().map(|r| r.body.pose.position()));
        let reach = self.scanner.as_ref().map_or(0.0, |s| {
            reach_m(body_params.length_m, body_params.width_m, s)
        });
        let mut nearby = Vec::new();
        for (i, robot) in self.robots.iter_mut().enumerate() {
            let (v, w) = robot.wheels.twist(body_params.wheel_base_m);
            // The scanner acts below the control module, every tick, on the true bodies.
            let held = self.scanner.as_ref().is_some_and(|scanner| {
                near.within_x(robot.body.pose.position(), reach, &mut nearby);
                nearby.retain(|&j| j != i);
                let others = nearby.iter().map(|&j| &bodies[j]);
                field_blocked(
                    robot.body.pose,
                    v,
                    w,
                    body_params.length_m,
                    body_params.width_m,
                    others,
                    scanner,
                ) || drive_into_turn(
                    robot.body.pose,
                    v,
                    body_params.length_m,
                    body_params.width_m,
                    nearby.iter().filter_map(|&j| turning[j]),
                    scanner,
                )
            });
            if held && !robot.odometry.held {
                self.safety_stops += 1;
            }
            let wheels = if held {
                WheelCommand::STOP
            } else {
                robot.wheels
            };
            let disturbance = robot.noise.wheel_disturbance(now_s);
            robot.body.step(wheels, TICK_S, &body_params, &disturbance);
            // The encoders count the commanded travel, not the slip (the steppers do not know).
            let odometry = &mut robot.odometry;
            odometry.left_m += wheels.left_mps * TICK_S;
            odometry.right_m += wheels.right_mps * TICK_S;
            odometry.last_tick = wheels;
            odometry.held = held;
        }
        let shapes: Vec<_> = self
            .robots
            .iter()
            .map(|r| footprint(r.body.pose, body_params.length_m, body_params.width_m))
            .collect();
        let new_contacts = self.contacts.update(overlapping_pairs(&shapes));
        self.tick = self.tick.next();
        new_contacts
    }

    pub(super) fn set_wheels_at(&mut self, i: usize, cmd: WheelCommand) {
        let robot = &mut self.robots[i];
        robot.wheels = if robot.broken_down {
            WheelCommand::STOP
        } else {
            cmd
        };
    }

    pub(super) fn odometry_at(&self, i: usize) -> &Odometry {
        &self.robots[i].odometry
    }

    pub(super) fn radio_cut_at(&self, i: usize) -> bool {
        self.robots[i].zone.is_some()
    }

    pub(super) fn wheels_at(&self, i: usize) -> WheelCommand {
        self.robots[i].wheels
    }

    pub(super) fn pose_at(&self, i: usize) -> Pose {
        self.robots[i].body.pose
    }

    fn index(&self, robot: RobotId) -> Option<usize> {
        self.robots.iter().position(|r| r.id == robot)
    }

    /// Finds the active zone of each robot's true body centre at `now_s` and reports entries
    /// and exits.
    #[inline]
    fn update_zones(&mut self, now_s: f64, tick: &mut FloorTick) {
        if self.faults.is_none() {
            return;
        }
        for robot in &mut self.robots {
            let zone = self
                .injector
                .active_zone_at(robot.body.pose.position(), now_s);
            if zone == robot.zone {
                continue;
            }
            if let Some(left) = robot.zone {
                tick.zone_exits.push((robot.id, left));
                robot.left_zone = Some((left, now_s));
            }
            if let Some(entered) = zone {
                tick.zone_entries.push((robot.id, entered));
                let same_crossing = robot
                    .left_zone
                    .is_some_and(|(z, t)| z == entered && now_s - t < SAME_CROSSING_S);
                if !same_crossing {
                    self.fault_crossings += 1;
                }
            }
            robot.zone = zone;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Heading, Point};
    use crate::map::{MapBuilder, NodeId, NodeIdx, StationId};
    use crate::mission::{Kinematics, PlannerConfig, RobotTask, SupervisorConfig};
    use crate::sim::faults::{Activity, ZoneArea, ZoneKind};

    /// Nodes 1 (0.5, 0.5), 2 (1.5, 0.5), 3 (2.5, 0.5) in a line on a 3 m x 1 m floor.
    fn line() -> Map {
        let mut b = MapBuilder::new("line", 3.0, 1.0);
        for (id, x) in [(1, 0.5), (2, 1.5), (3, 2.5)] {
            b.node(NodeId(id), Point::new(x, 0.5)).unwrap();
        }
        b.link(NodeId(1), NodeId(2)).unwrap();
        b.link(NodeId(2), NodeId(3)).unwrap();
        b.build().unwrap()
    }

    /// Robots at the given nodes and compass headings (D = 2 faces +X, D = 6 faces -X).
    fn mission(starts: &[(u32, u8)]) -> Mission {
        let robots = starts
            .iter()
            .enumerate()
            .map(|(i, &(node, compass))| RobotTask {
                id: RobotId(i as u32 + 1),
                start: NodeIdx(node),
                start_station: None,
                heading: Heading::new(compass).unwrap(),
                workstations: Vec::new(),
                rest: StationId(1),
                rest_is_nearest: false,
            })
            .collect();
        Mission {
            name: "floor".into(),
            source: "floor.toml".into(),
            map_path: "line.xml".into(),
            faults_path: None,
            supervisor: SupervisorConfig::default(),
            planner: PlannerConfig::default(),
            kinematics: Kinematics::default(),
            robots,
            lifelong: None,
        }
    }

    fn config(noise: NoiseParams) -> FloorConfig {
        FloorConfig {
            seed: 7,
            noise,
            body: BodyParams::default(),
            faults: None,
            scanner: Some(ScannerParams::default()),
        }
    }

    const SPEED_MPS: f64 = 0.04;
    const STRAIGHT: WheelCommand = WheelCommand {
        left_mps: SPEED_MPS,
        right_mps: SPEED_MPS,
    };

    /// A noiseless floor on `map` with robots at `starts` (as `mission`), every one of them
    /// driving straight ahead at `SPEED_MPS`.
    fn all_driving_straight(map: &Map, starts: &[(u32, u8)]) -> Floor {
        let mut floor = Floor::new(map, &mission(starts), &config(NoiseParams::none()));
        for id in 1..=starts.len() as u32 {
            floor.set_wheels(RobotId(id), STRAIGHT).unwrap();
        }
        floor
    }

    /// The distance a body covers from rest in `t_s` at `SPEED_MPS`, ramping at the default
    /// acceleration limit first.
    fn ramped_distance_m(t_s: f64) -> f64 {
        let ramp_s = SPEED_MPS / BodyParams::default().max_wheel_accel_mps2;
        SPEED_MPS * (t_s - ramp_s / 2.0)
    }

    #[test]
    fn equal_wheel_speeds_drive_straight_at_that_speed() {
        let mut floor = all_driving_straight(&line(), &[(0, 2)]);
        for _ in 0..500 {
            floor.tick();
        }
        let (_, pose) = floor.poses().next().unwrap();
        assert!(
            (pose.x_m - 0.5 - ramped_distance_m(5.0)).abs() < 1e-9,
            "{pose:?}"
        );
        assert!((pose.y_m - 0.5).abs() < 1e-12 && pose.theta_rad.abs() < 1e-12);
        assert!((floor.time_s() - 5.0).abs() < 1e-9);
    }

    #[test]
    fn with_noise_the_speed_stays_within_the_slip_and_pace_bounds() {
        let mut floor = Floor::new(
            &line(),
            &mission(&[(0, 2)]),
            &config(NoiseParams::default()),
        );
        floor.set_wheels(RobotId(1), STRAIGHT).unwrap();
        let t_s = 2.0;
        for _ in 0..200 {
            floor.tick();
        }
        // The knots are clamped at 3 sigma: pace within 36 %, each wheel's slip within 6 %, the
        // ripple within 3 %.
        let p = NoiseParams::default();
        let pace = 3.0 * p.pace_sigma;
        let wheel = 3.0 * p.wheel_slip_sigma + p.speed_ripple_amplitude;
        let (low, high) = ((1.0 - pace) * (1.0 - wheel), (1.0 + pace) * (1.0 + wheel));
        let (_, pose) = floor.poses().next().unwrap();
        let travelled_m = Point::new(0.5, 0.5).distance_m(pose.position());
        let nominal_m = ramped_distance_m(t_s);
        assert!(
            travelled_m >= low * nominal_m && travelled_m <= high * nominal_m,
            "{travelled_m} m against {nominal_m} m"
        );
        // The wheels differ by at most twice the per-wheel bound, scaled by the pace.
        let max_turn_rad =
            (1.0 + pace) * 2.0 * wheel * SPEED_MPS * t_s / BodyParams::default().wheel_base_m;
        assert!(pose.theta_rad.abs() <= max_turn_rad, "{pose:?}");
    }

    #[test]
    fn camera_frames_come_every_170_ms_with_jitter_around_the_true_pose() {
        let mut floor = Floor::new(
            &line(),
            &mission(&[(0, 2), (2, 6)]),
            &config(NoiseParams::default()),
        );
        floor.set_wheels(RobotId(1), STRAIGHT).unwrap();
        floor.set_wheels(RobotId(2), STRAIGHT).unwrap();
        let mut frames_ms = Vec::new();
        for _ in 0..100 {
            let before: Vec<Pose> = floor.poses().map(|(_, p)| p).collect();
            let now = floor.now();
            let tick = floor.tick();
            assert!((tick.t_s - now.seconds()).abs() < 1e-12);
            let Some(frame) = tick.camera else {
                continue;
            };
            frames_ms.push(now.ms());
            let robots: Vec<RobotId> = frame.iter().map(|fix| fix.robot).collect();
            assert_eq!(robots, vec![RobotId(1), RobotId(2)]);
            for (fix, truth) in frame.iter().zip(&before) {
                // 5 sigma of the 3 mm jitter, measured before the bodies moved.
                assert!(fix.pose.position().distance_m(truth.position()) < 0.015);
                assert!(!fix.radio_cut);
            }
        }
        assert_eq!(frames_ms, vec![0, 170, 340, 510, 680, 850]);
    }

    #[test]
    fn a_robot_in_an_injected_zone_has_its_radio_cut() {
        let mut floor = Floor::new(
            &line(),
            &mission(&[(0, 2), (2, 6)]),
            &config(NoiseParams::none()),
        );
        assert!(floor.fault_set().is_none());
        let around_node_1 = ZoneArea::Polygon(vec![
            Point::new(0.3, 0.3),
            Point::new(0.7, 0.3),
            Point::new(0.7, 0.7),
            Point::new(0.3, 0.7),
        ]);
        let z = floor.inject_zone(FaultZone {
            name: "operator".into(),
            kind: ZoneKind::Persistent,
            area: around_node_1,
            activity: Activity::Always,
        });
        assert_eq!((z, floor.file_zone_count()), (0, 0));
        assert!(
            !floor.radio_cut(RobotId(1)),
            "zones are found on the next tick"
        );
        let tick = floor.tick();
        assert_eq!(tick.zone_entries, vec![(RobotId(1), 0)]);
        let frame = tick.camera.unwrap();
        assert!(frame[0].radio_cut && !frame[1].radio_cut);
        assert!(floor.radio_cut(RobotId(1)) && !floor.radio_cut(RobotId(2)));
        assert!(!floor.radio_cut(RobotId(9)));
        assert!(floor.zone_active(0));
        assert_eq!(floor.fault_crossings(), 1);

        assert_eq!(floor.clear_injected_zones(), 1);
        let tick = floor.tick();
        assert_eq!(tick.zone_exits, vec![(RobotId(1), 0)]);
        assert!(!floor.radio_cut(RobotId(1)));
    }

    #[test]
    fn odometry_counts_the_commanded_travel_not_the_slip() {
        let mut floor = Floor::new(
            &line(),
            &mission(&[(0, 2)]),
            &config(NoiseParams::default()),
        );
        let arc = WheelCommand {
            left_mps: 0.02,
            right_mps: 0.04,
        };
        floor.set_wheels(RobotId(1), arc).unwrap();
        for _ in 0..300 {
            floor.tick();
        }
        let odometry = floor.odometry(RobotId(1)).unwrap();
        assert!((odometry.left_m - 300.0 * 0.02 * TICK_S).abs() < 1e-12);
        assert!((odometry.right_m - 300.0 * 0.04 * TICK_S).abs() < 1e-12);
        assert_eq!(odometry.last_tick, arc);
        assert!(!odometry.held);
        assert_eq!(floor.wheels(RobotId(1)), Some(arc));
        assert_eq!(floor.odometry(RobotId(9)), None);
        assert_eq!(
            floor.set_wheels(RobotId(9), arc),
            Err(UnknownRobot(RobotId(9)))
        );
    }

    /// Two robots driving blind at right angles into one junction (two silent robots on
    /// recovery paths planned apart, thesis 5.1: nothing but the scanners keeps them apart)
    /// never touch, whichever arrives first: each enters the other's lane from the side, so
    /// each field must reach past the body's sides by more than a braking body coasts (soak
    /// case 1904 under a planner variant not kept: corner to corner with a 5 mm margin, and
    /// here with R2 3 mm ahead of R1).
    #[test]
    fn robots_crossing_at_right_angles_stop_apart_whichever_comes_first() {
        for offset_mm in -60..=60 {
            let offset_m = f64::from(offset_mm) / 1000.0;
            let mut map = MapBuilder::new("cross", 2.0, 2.0);
            map.node(NodeId(1), Point::new(0.8, 0.5)).unwrap();
            map.node(NodeId(2), Point::new(0.5, 0.5)).unwrap();
            map.node(NodeId(3), Point::new(0.5, 0.8 + offset_m))
                .unwrap();
            map.link(NodeId(1), NodeId(2)).unwrap();
            map.link(NodeId(2), NodeId(3)).unwrap();
            // R1 faces -X toward the junction, R2 faces -Y toward it.
            let mut floor = all_driving_straight(&map.build().unwrap(), &[(0, 6), (2, 4)]);
            for _ in 0..1500 {
                floor.tick();
            }
            assert_eq!(floor.collisions(), 0, "R2 {offset_mm} mm farther");
            assert!(floor.safety_stops() >= 1, "they met at {offset_mm} mm");
        }
    }

    #[test]
    fn a_held_robot_counts_no_travel() {
        // Face to face 20 cm apart, both driving at each other: the scanners hold them.
        let mut map = MapBuilder::new("pair", 1.0, 1.0);
        map.node(NodeId(1), Point::new(0.4, 0.5)).unwrap();
        map.node(NodeId(2), Point::new(0.6, 0.5)).unwrap();
        map.link(NodeId(1), NodeId(2)).unwrap();
        let mut floor = all_driving_straight(&map.build().unwrap(), &[(0, 2), (1, 6)]);
        for _ in 0..1000 {
            assert!(floor.tick().new_contacts.is_empty());
        }
        let odometry = floor.odometry(RobotId(1)).unwrap();
        assert!(odometry.held && odometry.last_tick == WheelCommand::STOP);
        // Less than the 10 s of commanded travel: the scanner stopped the counting too.
        assert!(odometry.left_m < 0.1 && odometry.left_m > 0.0);
        assert_eq!(floor.safety_stops(), 2);
        assert_eq!(floor.collisions(), 0);
    }
}
