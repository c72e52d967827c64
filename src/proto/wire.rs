//! The processes' view of the wire: domain values in and out of datagrams. The other modules of
//! `proto` own each format; this is the one place that maps them to poses, command lists and
//! wheel speeds, so a process never touches a packet's text.

use crate::control::CommandList;
use crate::geometry::Pose;

/// What a datagram said, once opened and parsed.
#[derive(Clone, Debug, PartialEq)]
pub enum Inbound {
    /// A camera frame (thesis Fig. 3.8): marker id and pose in the map frame.
    Localisation(Vec<(u32, Pose)>),
    /// A command list for one robot (Fig. 3.10), with the sender's sequence number.
    Command {
        robot: u32,
        seq: Option<Seq>,
        list: CommandList,
    },
    /// Wheel speeds for one robot, m/s.
    Wheels {
        robot: u32,
        seq: Option<Seq>,
        left_mps: f64,
        right_mps: f64,
    },
    /// Cumulative commanded wheel travel of one robot since it started, metres, and its
    /// safety scanner's output on the last tick if it has one.
    Odometry {
        robot: u32,
        seq: Option<Seq>,
        left_m: f64,
        right_m: f64,
        scanner_held: Option<bool>,
    },
}

/// Why a datagram was dropped (it is counted, never applied).
#[derive(Clone, Debug, PartialEq)]
pub struct Rejected(pub String);

impl std::fmt::Display for Rejected {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

use crate::proto::auth::AuthKey;
use crate::proto::command::CommandPacket;
use crate::proto::localisation::{LocalisationPacket, MarkerPose};
use crate::proto::odometry::Odometry;
use crate::proto::sequence::{open_bytes, seal, Seq};
use crate::proto::wheels::WheelCommand;

/// The camera's height above the floor in the thesis's Fig. 3.8 example (cm): the `z` our
/// simulated camera writes.
pub const CAMERA_Z_CM: f64 = 194.0;

/// Opens and parses a datagram. With a key, a command list must be sealed with it and
/// sequenced; camera frames and odometry come unsigned from the camera and the robots' boards.
pub fn decode(bytes: &[u8], key: Option<&AuthKey>) -> Result<Inbound, Rejected> {
    let opened = open_bytes(bytes, None).map_err(|e| Rejected(e.to_string()))?;
    let at = opened.body_offset;
    let shifted = |e: crate::proto::ParseError| Rejected(e.shifted(at).to_string());
    match opened.body.as_bytes().first() {
        Some(b'N') => {
            let seq = match key {
                Some(key) => {
                    let checked =
                        open_bytes(bytes, Some(key)).map_err(|e| Rejected(e.to_string()))?;
                    checked.seq
                }
                None => opened.seq,
            };
            let packet = CommandPacket::parse(opened.body).map_err(shifted)?;
            Ok(Inbound::Command {
                robot: packet.robot,
                seq,
                list: packet.to_list(),
            })
        }
        Some(b'i') | None => {
            let packet = LocalisationPacket::parse(opened.body).map_err(shifted)?;
            Ok(Inbound::Localisation(
                packet
                    .markers
                    .iter()
                    .map(|m| {
                        (
                            m.marker,
                            Pose::new(m.x_cm / 100.0, m.y_cm / 100.0, m.theta_deg.to_radians()),
                        )
                    })
                    .collect(),
            ))
        }
        Some(b'W') => {
            let packet = WheelCommand::parse(opened.body).map_err(shifted)?;
            let speeds = packet.to_speeds();
            Ok(Inbound::Wheels {
                robot: packet.robot,
                seq: opened.seq,
                left_mps: speeds.left_mps,
                right_mps: speeds.right_mps,
            })
        }
        Some(b'O') => {
            let packet = Odometry::parse(opened.body).map_err(shifted)?;
            Ok(Inbound::Odometry {
                robot: packet.robot,
                seq: opened.seq,
                left_m: packet.left_travel_mm / 1000.0,
                right_m: packet.right_travel_mm / 1000.0,
                scanner_held: packet.scanner_held,
            })
        }
        Some(_) => Err(Rejected(format!(
            "at byte {at}: expected a packet ('N', 'i', 'W' or 'O'), found {:?}",
            opened.body.chars().next().unwrap_or(' ')
        ))),
    }
}

/// A command list for `robot`, sealed with `seq` (and the key, if any).
pub fn encode_command(robot: u32, seq: Seq, list: &CommandList, key: Option<&AuthKey>) -> Vec<u8> {
    // The thesis's priority field: the robot's rank in the plan, which our lists do not carry;
    // 1 for every robot (the Robot Control Module does not use it, thesis 3.4.2).
    let packet = CommandPacket::from_list(robot, 1, list);
    seal(seq, &packet.to_string(), key).into_bytes()
}

/// One camera frame of the simulated camera: the markers it saw, at the thesis's depth.
pub fn encode_localisation(markers: &[(u32, Pose)]) -> Vec<u8> {
    encode_camera_frame(
        markers
            .iter()
            .map(|(marker, pose)| (*marker, *pose, CAMERA_Z_CM / 100.0)),
    )
}

/// One camera frame: marker id, pose on the map and the marker's depth below the camera
/// (metres; the packet's `z`, which the receivers drop).
pub fn encode_camera_frame(markers: impl IntoIterator<Item = (u32, Pose, f64)>) -> Vec<u8> {
    let packet = LocalisationPacket {
        markers: markers
            .into_iter()
            .map(|(marker, pose, depth_m)| MarkerPose {
                marker,
                x_cm: pose.x_m * 100.0,
                y_cm: pose.y_m * 100.0,
                z_cm: depth_m * 100.0,
                theta_deg: pose.theta_rad.to_degrees(),
            })
            .collect(),
    };
    packet.to_string().into_bytes()
}

pub fn encode_wheels(robot: u32, seq: Seq, left_mps: f64, right_mps: f64) -> Vec<u8> {
    let packet = WheelCommand {
        robot,
        left_mmps: left_mps * 1000.0,
        right_mmps: right_mps * 1000.0,
    };
    seal(seq, &packet.to_string(), None).into_bytes()
}

pub fn encode_odometry(
    robot: u32,
    seq: Seq,
    (left_m, right_m): (f64, f64),
    clock_ms: u64,
    scanner_held: Option<bool>,
) -> Vec<u8> {
    let packet = Odometry {
        robot,
        left_travel_mm: left_m * 1000.0,
        right_travel_mm: right_m * 1000.0,
        clock_ms,
        scanner_held,
    };
    seal(seq, &packet.to_string(), None).into_bytes()
}

/// An operator's fault zone for the simulated fleet (`agv sim-fleet`'s control port), as one
/// JSON datagram: `{"zone":"inject","name":"Z1","nodes":[35,36],"period_s":null}` or
/// `{"zone":"clear"}`. Node ids are the map's. Only the simulator has such a port: on a real
/// floor a fault is where the radio is.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "zone", rename_all = "snake_case")]
pub enum OperatorZone {
    Inject {
        name: String,
        nodes: Vec<u32>,
        period_s: Option<f64>,
    },
    Clear,
}

impl OperatorZone {
    pub fn to_datagram(&self) -> Vec<u8> {
        serde_json::to_vec(self).unwrap_or_default()
    }

    pub fn from_datagram(bytes: &[u8]) -> Result<Self, Rejected> {
        if bytes.len() > crate::proto::limits::MAX_DATAGRAM_BYTES {
            return Err(Rejected("operator zone datagram too long".into()));
        }
        serde_json::from_slice(bytes).map_err(|e| Rejected(format!("operator zone: {e}")))
    }
}
