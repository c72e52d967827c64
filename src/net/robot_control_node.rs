//! `agv robot-control`: the Robot Control Module of every robot of the fleet as one process
//! (thesis 3.4): per robot the command-list executor with its online and offline modes
//! (3.4.2-3.4.3), the Velocity Control Function (Fig. 3.9) and the robot's own Recovery Mode
//! (5.1). It hears command lists and camera poses over the robots' radio, reads each robot's
//! odometry and sends it wheel speeds, every control period.
//!
//! Online or offline is decided by real datagram timing: a robot whose lists stop arriving
//! for `offline_after_cycles` cycles runs its last list on its own time slots.
//!
//! `RobotControlNode` is the process without sockets and timers; `run` is the shell.

use super::config::FleetConfig;
use crate::control::recovery::RobotRecovery;
use crate::control::wheels::wheel_speeds;
use crate::control::{ExecutorParams, RobotController, VelocityParams};
use crate::geometry::Pose;
use crate::map::Map;
use crate::mission::Mission;
use crate::proto::auth::AuthKey;
use crate::proto::sequence::{SeqCounter, SeqFilter};
use crate::proto::wire::{self, Inbound};
use crate::sim::kinematics::{integrate_arc, BodyParams};
use crate::supervise::recovery::RecoveryRules;
use serde::Serialize;
use std::net::SocketAddr;

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RobotControlStats {
    pub lists: u64,
    pub poses: u64,
    pub odometry: u64,
    /// Datagrams that did not parse or failed authentication: counted and dropped.
    pub malformed: u64,
    /// Command lists or odometry older than one already applied (late or duplicated).
    pub stale: u64,
    pub wheel_commands: u64,
    /// Recovery paths the robots planned by themselves (thesis 5.1).
    pub own_recoveries: u64,
}

struct RobotSide {
    id: u32,
    controller: RobotController,
    /// The last camera pose advanced by odometry since (as on the thesis's robots).
    estimate: Pose,
    /// The central's newest command list applied: a late or duplicated one is dropped, also
    /// after an outage (the central's sequence numbers only grow, restarts included).
    commands: SeqFilter,
    odometry_seq: SeqFilter,
    /// The newest cumulative wheel travel, metres.
    last_travel: Option<(f64, f64)>,
    /// The safety scanner's newest output (it held the drives on the last tick), if the robot
    /// reports one; passed to the Velocity Control every cycle, as in the embedded simulator.
    scanner_held: Option<bool>,
}

pub struct RobotControlNode {
    robots: Vec<RobotSide>,
    config: FleetConfig,
    velocity: VelocityParams,
    executor: ExecutorParams,
    wheel_base_m: f64,
    /// Where wheel commands go: the robots' on-board bus (the simulated fleet in tests).
    bus: SocketAddr,
    wheel_seq: SeqCounter,
    key: Option<AuthKey>,
    stats: RobotControlStats,
}

impl RobotControlNode {
    /// `epoch`: this process start's, for the wheel commands' sequence numbers.
    pub fn new(config: FleetConfig, map: &Map, mission: &Mission, epoch: u64) -> Self {
        let step_time_s = crate::central::step_time_s(map, mission.kinematics.linear_speed_mps);
        let executor = ExecutorParams {
            cycle_s: f64::from(config.timing.control_period_ms) / 1000.0,
            offline_after_cycles: config.timing.offline_after_cycles,
            step_time_s,
        };
        let robots = mission
            .robots
            .iter()
            .map(|task| {
                let p = map.position(task.start);
                RobotSide {
                    id: task.id.0,
                    controller: RobotController::with_recovery(RobotRecovery::new(
                        map.clone(),
                        RecoveryRules::for_robot(mission, map, task.id),
                    )),
                    estimate: Pose::new(p.x_m, p.y_m, task.heading.to_radians()),
                    commands: SeqFilter::new(),
                    odometry_seq: SeqFilter::new(),
                    last_travel: None,
                    scanner_held: None,
                }
            })
            .collect();
        let key = config
            .command_key
            .as_deref()
            .and_then(|k| AuthKey::new(k).ok());
        Self {
            robots,
            bus: config.sim_fleet_bus,
            wheel_seq: SeqCounter::new(epoch),
            key,
            config,
            velocity: VelocityParams::from_kinematics(&mission.kinematics),
            executor,
            wheel_base_m: BodyParams::default().wheel_base_m,
            stats: RobotControlStats::default(),
        }
    }

    fn robot_mut(&mut self, id: u32) -> Option<&mut RobotSide> {
        self.robots.iter_mut().find(|r| r.id == id)
    }

    /// A datagram: a command list or a camera pose by radio, or odometry from a robot.
    pub fn receive(&mut self, bytes: &[u8], now_s: f64) {
        let inbound = match wire::decode(bytes, self.key.as_ref()) {
            Ok(inbound) => inbound,
            Err(_) => {
                self.stats.malformed += 1;
                return;
            }
        };
        match inbound {
            Inbound::Localisation(markers) => {
                for (marker, pose) in markers {
                    let Some(id) = self.config.robot_of_marker(marker) else {
                        self.stats.malformed += 1;
                        continue;
                    };
                    if let Some(robot) = self.robot_mut(id) {
                        robot.estimate = pose;
                        robot.controller.receive_pose(now_s);
                        self.stats.poses += 1;
                    }
                }
            }
            Inbound::Command { robot, seq, list } => {
                let Some(side) = self.robots.iter_mut().find(|r| r.id == robot) else {
                    self.stats.malformed += 1;
                    return;
                };
                // A late or duplicated list is never applied over a newer one.
                if seq.is_some_and(|seq| !side.commands.accept(seq)) {
                    self.stats.stale += 1;
                    return;
                }
                side.controller.receive(list, now_s);
                self.stats.lists += 1;
            }
            Inbound::Odometry {
                robot,
                seq,
                left_m,
                right_m,
                scanner_held,
            } => {
                let wheel_base_m = self.wheel_base_m;
                let Some(side) = self.robots.iter_mut().find(|r| r.id == robot) else {
                    self.stats.malformed += 1;
                    return;
                };
                if seq.is_some_and(|seq| !side.odometry_seq.accept(seq)) {
                    self.stats.stale += 1;
                    return;
                }
                // Cumulative travel: a lost reading loses nothing.
                if let Some((l0, r0)) = side.last_travel {
                    let (dl, dr) = (left_m - l0, right_m - r0);
                    side.estimate =
                        integrate_arc(side.estimate, (dl + dr) / 2.0, (dr - dl) / wheel_base_m);
                }
                side.last_travel = Some((left_m, right_m));
                side.scanner_held = scanner_held;
                self.stats.odometry += 1;
            }
            Inbound::Wheels { .. } => self.stats.malformed += 1,
        }
    }

    /// One control cycle of every robot: the wheel commands to send.
    pub fn cycle(&mut self, now_s: f64) -> Vec<(SocketAddr, Vec<u8>)> {
        let mut out = Vec::new();
        for robot in &mut self.robots {
            if let Some(held) = robot.scanner_held {
                robot.controller.scanner_held(held);
            }
            let command =
                robot
                    .controller
                    .cycle(robot.estimate, now_s, &self.velocity, &self.executor);
            let w = wheel_speeds(command.linear_mps, command.angular_radps, self.wheel_base_m);
            out.push((
                self.bus,
                wire::encode_wheels(robot.id, self.wheel_seq.next_seq(), w.left_mps, w.right_mps),
            ));
        }
        self.stats.wheel_commands += out.len() as u64;
        out
    }

    /// The counters, with the recovery paths the robots planned so far (read from their logs
    /// when asked, not every cycle).
    pub fn stats(&self) -> RobotControlStats {
        RobotControlStats {
            own_recoveries: self
                .robots
                .iter()
                .filter_map(|r| r.controller.recovery())
                .map(|r| r.log.len() as u64)
                .sum(),
            ..self.stats.clone()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{CommandList, TargetStep};
    use crate::net::config::parse_fleet_config;
    use std::path::Path;

    /// Robot 1 of Test A told to reach a target 10 cm behind it: it turns on the spot. The
    /// scanner's `S1` in the odometry holds the turn, and the Velocity Control settles onto
    /// the target along its axis instead, as in the embedded simulator; without `S1` it goes
    /// on turning.
    fn wheels_after_a_report(scanner_held: Option<bool>) -> (f64, f64) {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let (mission, map) =
            crate::mission::load_mission(&root.join("missions/test-a.toml"), None).unwrap();
        let mut text = String::from("[central]\nbind = \"127.0.0.1:47100\"\n\n");
        for task in &mission.robots {
            let id = task.id.0;
            text += &format!(
                "[[robots]]\nid = {id}\naruco = {}\naddress = \"127.0.0.1:{}\"\n\n",
                13 + 10 * id,
                47120 + id
            );
        }
        let config = parse_fleet_config(&text, Path::new("fleet.toml")).unwrap();
        let mut node = RobotControlNode::new(config, &map, &mission, 1);
        let start = node.robots[0].estimate;
        let (sin, cos) = start.theta_rad.sin_cos();
        // Forward is (cos, -sin) on the map (its Y axis points down).
        let behind = TargetStep {
            index: 1,
            x_m: start.x_m - 0.1 * cos,
            y_m: start.y_m + 0.1 * sin,
            heading: mission.robots[0].heading,
        };
        let list = CommandList {
            steps: vec![behind],
            at_destination: false,
        };
        let mut central_seq = SeqCounter::new(1);
        let mut board_seq = SeqCounter::new(1);
        node.receive(
            &wire::encode_command(1, central_seq.next_seq(), &list, None),
            0.0,
        );
        let (left, right) = robot_1_wheels(&node.cycle(0.08));
        assert!(left * right < 0.0, "turning on the spot first");
        let odometry = wire::encode_odometry(1, board_seq.next_seq(), (0.0, 0.0), 80, scanner_held);
        node.receive(&odometry, 0.09);
        robot_1_wheels(&node.cycle(0.16))
    }

    /// Robot 1's wheel speeds (left, right) in a cycle's datagrams.
    fn robot_1_wheels(out: &[(SocketAddr, Vec<u8>)]) -> (f64, f64) {
        match wire::decode(&out[0].1, None) {
            Ok(Inbound::Wheels {
                robot: 1,
                left_mps,
                right_mps,
                ..
            }) => (left_mps, right_mps),
            other => panic!("robot 1's wheel command, not {other:?}"),
        }
    }

    #[test]
    fn the_scanner_output_in_the_odometry_reaches_the_velocity_control() {
        let (left, right) = wheels_after_a_report(Some(true));
        assert!(
            (left - right).abs() < 1e-9 && left < 0.0,
            "backs onto it: {left} {right}"
        );
        for report in [Some(false), None] {
            let (left, right) = wheels_after_a_report(report);
            assert!(left * right < 0.0, "{report:?}: still turning");
        }
    }
}
