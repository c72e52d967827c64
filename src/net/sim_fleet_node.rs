//! `agv sim-fleet`: the simulated robots, their radios and the overhead camera as UDP peers,
//! for the other processes to run against as they would against a real floor.
//!
//! - The robots' on-board bus: wheel commands from the Robot Control Module in, each robot's
//!   odometry (cumulative commanded wheel travel) out, every 10 ms tick. Never cut: it is on
//!   board.
//! - The robots' radios: a command list the central sends to a robot's address is relayed to
//!   the Robot Control Module, and each camera frame reaches the central and the Robot Control
//!   Module as one Fig. 3.8 packet per robot whose radio works: a robot whose centre is inside
//!   an active fault zone is neither localised nor commanded (both directions cut, as
//!   `sim::World` models it). Everything on the radio goes through a seeded impairment (loss,
//!   delay, jitter that reorders, duplication), each datagram on its own.
//!
//! `SimFleetNode` is the process without sockets and timers; `shell::run_sim_fleet` runs it.

use super::config::FleetConfig;
use super::impair::{ImpairedLink, Impairment};
use crate::geometry::Pose;
use crate::map::Map;
use crate::mission::{Mission, RobotId};
use crate::proto::sequence::{SeqCounter, SeqFilter};
use crate::proto::wire::{self, Inbound};
use crate::sim::floor::{Floor, FloorConfig};
use crate::sim::kinematics::WheelCommand;
use serde::Serialize;
use std::net::SocketAddr;
use std::path::PathBuf;

/// How `agv sim-fleet` was asked to run.
#[derive(Clone, Debug)]
pub struct SimFleetOptions {
    pub mission: PathBuf,
    pub faults: Option<PathBuf>,
    pub seed: u64,
    pub radio: Impairment,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct SimFleetStats {
    pub simulated_s: f64,
    pub collisions: u64,
    pub safety_stops: u32,
    pub fault_crossings: u32,
    pub camera_frames: u64,
    /// Radio datagrams (command lists, localisations) of robots inside active zones: cut.
    pub radio_cut: u64,
    pub radio_relayed: u64,
    pub radio_lost: u64,
    pub radio_duplicated: u64,
    /// Times the radio dropped more of one robot's camera frames in a row, on their way to
    /// the central, than make a loss (`[timing] lost_after_frames`): silences that jitter
    /// and a busy machine can stretch past `central::FALSE_LOSS_WITHIN_S`, so the central
    /// may rightly take them for a fault (4 missed frames at 170 ms are 0.85 s unheard).
    pub radio_long_gaps: u64,
    pub wheel_commands: u64,
    /// Operator fault zones injected through the control port.
    pub zones_injected: u64,
    /// Datagrams that did not parse, or were wheel commands older than one applied.
    pub malformed: u64,
    pub stale: u64,
}

pub struct SimFleetNode {
    floor: Floor,
    map: Map,
    /// The mission's robots, in mission order (the floor's order).
    robot_ids: Vec<RobotId>,
    config: FleetConfig,
    radio: ImpairedLink,
    /// Per robot (mission order): its camera frames the radio dropped in a row on their way
    /// to the central, so far.
    frames_dropped_in_a_row: Vec<u32>,
    wheel_seq: Vec<SeqFilter>,
    odometry_seq: SeqCounter,
    pub stats: SimFleetStats,
}

impl SimFleetNode {
    /// `epoch`: this process start's, for the odometry's sequence numbers.
    pub fn new(
        config: FleetConfig,
        map: &Map,
        mission: &Mission,
        floor_config: FloorConfig,
        options: &SimFleetOptions,
        epoch: u64,
    ) -> Self {
        let floor = Floor::new(map, mission, &floor_config);
        Self {
            map: map.clone(),
            robot_ids: mission.robots.iter().map(|t| t.id).collect(),
            wheel_seq: vec![SeqFilter::new(); mission.robots.len()],
            frames_dropped_in_a_row: vec![0; mission.robots.len()],
            floor,
            config,
            // Its own stream of the seed, apart from the floor's noise.
            radio: ImpairedLink::new(options.radio, options.seed ^ 0x5241_4449_4f00),
            odometry_seq: SeqCounter::new(epoch),
            stats: SimFleetStats::default(),
        }
    }

    pub fn time_s(&self) -> f64 {
        self.floor.time_s()
    }

    fn robot_index(&self, id: u32) -> Option<usize> {
        self.robot_ids.iter().position(|r| r.0 == id)
    }

    /// A datagram on the on-board bus: a wheel command.
    pub fn receive_bus(&mut self, bytes: &[u8]) {
        match wire::decode(bytes, None) {
            Ok(Inbound::Wheels {
                robot,
                seq,
                left_mps,
                right_mps,
            }) => {
                let Some(i) = self.robot_index(robot) else {
                    self.stats.malformed += 1;
                    return;
                };
                if seq.is_some_and(|seq| !self.wheel_seq[i].accept(seq)) {
                    self.stats.stale += 1;
                    return;
                }
                let command = WheelCommand {
                    left_mps,
                    right_mps,
                };
                if self.floor.set_wheels(RobotId(robot), command).is_ok() {
                    self.stats.wheel_commands += 1;
                }
            }
            _ => self.stats.malformed += 1,
        }
    }

    /// An operator's fault zone (`proto::wire::OperatorZone`) from the control port.
    pub fn receive_control(&mut self, bytes: &[u8]) {
        use crate::sim::faults::{Activity, FaultZone, ZoneArea, ZoneKind};
        match wire::OperatorZone::from_datagram(bytes) {
            Ok(wire::OperatorZone::Inject {
                name,
                nodes,
                period_s,
            }) => {
                let indices: Option<Vec<_>> = nodes
                    .iter()
                    .map(|n| self.map.index_of(crate::map::NodeId(*n)))
                    .collect();
                let valid_period = period_s.is_none_or(|p| p.is_finite() && p > 0.0);
                let (Some(indices), true) = (indices, valid_period) else {
                    self.stats.malformed += 1;
                    return;
                };
                if indices.is_empty() {
                    self.stats.malformed += 1;
                    return;
                }
                let (kind, activity) = match period_s {
                    None => (ZoneKind::Persistent, Activity::Always),
                    Some(period_s) => (
                        ZoneKind::Sporadic,
                        Activity::Periodic {
                            start_s: self.floor.time_s(),
                            period_s,
                        },
                    ),
                };
                self.floor.inject_zone(FaultZone {
                    name,
                    kind,
                    area: ZoneArea::Nodes(indices),
                    activity,
                });
                self.stats.zones_injected += 1;
            }
            Ok(wire::OperatorZone::Clear) => {
                self.floor.clear_injected_zones();
            }
            Err(_) => self.stats.malformed += 1,
        }
    }

    /// A datagram for robot `id`'s radio (a command list from the central): relayed to the
    /// Robot Control Module unless the robot is inside an active zone. Its content is not
    /// looked at: the radio carries what it is given, signed or not.
    pub fn receive_radio(&mut self, id: u32, bytes: &[u8], now_s: f64) {
        if self.floor.radio_cut(RobotId(id)) {
            self.stats.radio_cut += 1;
            return;
        }
        self.radio
            .send(now_s, self.config.robot_control.bind, bytes.to_vec());
        self.stats.radio_relayed += 1;
    }

    /// Advances the floor to `now_s` (whole 10 ms ticks); returns the bus datagrams
    /// (odometry) to send at once. Camera frames go out on the radio.
    pub fn advance(&mut self, now_s: f64) -> Vec<(SocketAddr, Vec<u8>)> {
        let mut bus = Vec::new();
        let mut ticked = false;
        while self.floor.time_s() + crate::sim::clock::TICK_S <= now_s + 1e-9 {
            let tick = self.floor.tick();
            ticked = true;
            if let Some(frame) = tick.camera {
                self.stats.camera_frames += 1;
                // The frame goes on the radio when the camera took it, not when this process
                // woke up: a late wake-up (a busy machine) is not a silence of the robots, and
                // the radio's delay absorbs it.
                let taken_s = self.floor.time_s();
                // One Fig. 3.8 packet per robot: each robot's pose travels over its own radio
                // (as `sim::World` models it), so a lost datagram silences one robot, not the
                // whole fleet.
                for fix in &frame {
                    if fix.radio_cut {
                        self.stats.radio_cut += 1;
                        continue;
                    }
                    let Some(robot) = self.config.robot(fix.robot.0) else {
                        continue;
                    };
                    let packet: Vec<(u32, Pose)> = vec![(robot.aruco, fix.pose)];
                    let packet = wire::encode_localisation(&packet);
                    let robot_index = self.robot_index(fix.robot.0);
                    // By index: the loop also counts into `self`, and a copy of the address
                    // list per frame would allocate on the simulator's tick.
                    for k in 0..self.config.camera_send_to.len() {
                        let to = self.config.camera_send_to[k];
                        let delivered = self.radio.send(taken_s, to, packet.clone());
                        if let (true, Some(i)) = (to == self.config.central.bind, robot_index) {
                            self.count_dropped_frame(i, delivered);
                        }
                    }
                }
            }
        }
        if ticked {
            let clock_ms = (self.floor.time_s() * 1000.0).round() as u64;
            for &id in &self.robot_ids {
                let Some(odometry) = self.floor.odometry(id) else {
                    continue;
                };
                let seq = self.odometry_seq.next_seq();
                // The scanner's output travels with the encoders on the robot's bus, as an
                // industrial AGV's safety controller reports to its control module.
                let held = self.floor.has_scanner().then_some(odometry.held);
                bus.push((
                    self.config.robot_control.bind,
                    wire::encode_odometry(
                        id.0,
                        seq,
                        (odometry.left_m, odometry.right_m),
                        clock_ms,
                        held,
                    ),
                ));
            }
        }
        bus
    }

    /// Counts a long gap when robot `i`'s run of dropped frames grows past a loss.
    fn count_dropped_frame(&mut self, i: usize, delivered: bool) {
        let long_gap = self.config.timing.lost_after_frames + 1;
        let in_a_row = &mut self.frames_dropped_in_a_row[i];
        if delivered {
            *in_a_row = 0;
            return;
        }
        *in_a_row += 1;
        if *in_a_row == long_gap {
            self.stats.radio_long_gaps += 1;
        }
    }

    /// The radio datagrams due by `now_s`.
    pub fn radio_due(&mut self, now_s: f64) -> Vec<(SocketAddr, Vec<u8>)> {
        self.radio.due(now_s)
    }

    pub fn refresh_stats(&mut self) {
        self.stats.simulated_s = self.floor.time_s();
        self.stats.collisions = self.floor.collisions();
        self.stats.safety_stops = self.floor.safety_stops();
        self.stats.fault_crossings = self.floor.fault_crossings();
        self.stats.radio_lost = self.radio.dropped;
        self.stats.radio_duplicated = self.radio.duplicated;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::net::config::parse_fleet_config;
    use std::path::Path;

    fn node(radio: Impairment) -> SimFleetNode {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let (mission, map) =
            crate::mission::load_mission(&root.join("missions/test-a.toml"), None).unwrap();
        let mut text = String::from("[central]\nbind = \"127.0.0.1:47100\"\n\n");
        for id in 1..=3 {
            text += &format!(
                "[[robots]]\nid = {id}\naruco = {}\naddress = \"127.0.0.1:{}\"\n\n",
                13 + 10 * id,
                47120 + id
            );
        }
        let config = parse_fleet_config(&text, Path::new("fleet.toml")).unwrap();
        let floor = FloorConfig {
            seed: 1,
            noise: crate::sim::NoiseParams::default(),
            body: crate::sim::BodyParams::default(),
            faults: None,
            scanner: None,
        };
        let options = SimFleetOptions {
            mission: root.join("missions/test-a.toml"),
            faults: None,
            seed: 1,
            radio,
        };
        SimFleetNode::new(config, &map, &mission, floor, &options, 0)
    }

    #[test]
    fn a_late_wake_up_sends_each_frame_when_the_camera_took_it() {
        let mut node = node(Impairment {
            delay_s: 0.2,
            ..Impairment::default()
        });
        // Woken a whole second late: the frames of that second keep their camera time, so
        // those taken by 0.8 s are due now, through a radio with 0.2 s of delay.
        node.advance(1.0);
        let due = node.radio_due(1.0).len();
        assert!(
            due >= 3 * 4,
            "frames taken by 0.8 s are due at 1.0 s: {due}"
        );
        assert!(node.radio_due(1.0).is_empty());
        assert!(!node.radio_due(1.3).is_empty(), "the later frames follow");
    }

    #[test]
    fn a_long_gap_is_a_run_of_dropped_frames_longer_than_a_loss() {
        let mut node = node(Impairment {
            loss: 1.0,
            ..Impairment::default()
        });
        // Frames every 170 ms: 3 dropped in a row make a loss, a 4th a long gap, once per
        // run and robot however long the run goes on.
        let mut now_s = 0.0;
        while node.stats.camera_frames < 3 {
            now_s += 0.01;
            node.advance(now_s);
        }
        assert_eq!(node.stats.radio_long_gaps, 0);
        while node.stats.camera_frames < 4 {
            now_s += 0.01;
            node.advance(now_s);
        }
        assert_eq!(node.stats.radio_long_gaps, 3);
        node.advance(10.0);
        assert_eq!(node.stats.radio_long_gaps, 3);
    }
}
