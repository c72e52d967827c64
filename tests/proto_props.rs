//! Properties of the wire formats (`src/proto`): format-then-parse is the identity for every
//! packet and the envelope, on values already at the precision each format writes; and no input
//! (any string, any bytes, a valid packet with one byte changed) makes a parser panic.

use agv_supervisor::control::CommandList;
use agv_supervisor::geometry::Heading;
use agv_supervisor::proto::auth::AuthKey;
use agv_supervisor::proto::command::{CommandPacket, CommandStep};
use agv_supervisor::proto::limits::{MAX_MARKERS, MAX_STEPS};
use agv_supervisor::proto::localisation::{LocalisationPacket, MarkerPose};
use agv_supervisor::proto::odometry::Odometry;
use agv_supervisor::proto::sequence::{open, open_bytes, seal, Envelope, Seq};
use agv_supervisor::proto::wheels::WheelCommand;
use proptest::prelude::*;
use std::collections::BTreeMap;

/// A value with `places` decimals that fits the 16-character number cap with room to spare:
/// the integer k / 10^places, which is the f64 nearest that decimal (as the parser reads it).
fn rounded(places: u32, max_abs: i64) -> impl Strategy<Value = f64> {
    (-max_abs..=max_abs).prop_map(move |k| k as f64 / 10f64.powi(places as i32))
}

fn marker_pose() -> impl Strategy<Value = MarkerPose> {
    (
        any::<u32>(),
        rounded(1, 1_000_000_000_000),
        rounded(1, 1_000_000_000_000),
        rounded(1, 10_000),
        rounded(1, 3_600),
    )
        .prop_map(|(marker, x_cm, y_cm, z_cm, theta_deg)| MarkerPose {
            marker,
            x_cm,
            y_cm,
            z_cm,
            theta_deg,
        })
}

fn localisation() -> impl Strategy<Value = LocalisationPacket> {
    // Ids are unique within a packet: collect by id.
    proptest::collection::vec(marker_pose(), 0..=MAX_MARKERS).prop_map(|poses| {
        let by_id: BTreeMap<u32, MarkerPose> = poses.into_iter().map(|p| (p.marker, p)).collect();
        LocalisationPacket {
            markers: by_id.into_values().collect(),
        }
    })
}

/// Steps of realistic width (ids below 65536, coordinates within 100 m, limits.rs), so that
/// 256 of them fit the datagram cap.
fn command_step() -> impl Strategy<Value = CommandStep> {
    (0u32..65_536, rounded(3, 99_999), rounded(3, 99_999), 0u8..8).prop_map(
        |(index, x_m, y_m, d)| CommandStep {
            index,
            x_m,
            y_m,
            heading: Heading::new(d).expect("0-7"),
        },
    )
}

fn command() -> impl Strategy<Value = CommandPacket> {
    (
        any::<u32>(),
        any::<u32>(),
        proptest::collection::vec(command_step(), 0..=MAX_STEPS),
        any::<bool>(),
    )
        .prop_map(|(robot, priority, steps, at_destination)| CommandPacket {
            robot,
            priority,
            steps,
            at_destination,
        })
}

fn wheels() -> impl Strategy<Value = WheelCommand> {
    (
        any::<u32>(),
        rounded(1, 1_000_000_000_000),
        rounded(1, 1_000_000_000_000),
    )
        .prop_map(|(robot, left_mmps, right_mmps)| WheelCommand {
            robot,
            left_mmps,
            right_mmps,
        })
}

fn odometry() -> impl Strategy<Value = Odometry> {
    (
        any::<u32>(),
        rounded(1, 1_000_000_000_000),
        rounded(1, 1_000_000_000_000),
        any::<u64>(),
        proptest::option::of(any::<bool>()),
    )
        .prop_map(
            |(robot, left_travel_mm, right_travel_mm, clock_ms, scanner_held)| Odometry {
                robot,
                left_travel_mm,
                right_travel_mm,
                clock_ms,
                scanner_held,
            },
        )
}

/// Any packet of ours, as text.
fn any_body() -> impl Strategy<Value = String> {
    prop_oneof![
        localisation().prop_map(|p| p.to_string()),
        command().prop_map(|p| p.to_string()),
        wheels().prop_map(|p| p.to_string()),
        odometry().prop_map(|p| p.to_string()),
    ]
}

/// Runs every parser on `text`; only a panic fails.
fn parse_all(text: &str) {
    let _ = LocalisationPacket::parse(text);
    let _ = CommandPacket::parse(text);
    let _ = WheelCommand::parse(text);
    let _ = Odometry::parse(text);
    let _ = Envelope::parse(text);
    let key = AuthKey::new(&[7; 32]).expect("32 bytes");
    for key in [None, Some(&key)] {
        if let Ok(opened) = open(text, key) {
            let _ = CommandPacket::parse(opened.body).map_err(|e| e.shifted(opened.body_offset));
            let _ = LocalisationPacket::parse(opened.body);
        }
    }
}

fn parse_all_bytes(bytes: &[u8]) {
    let _ = LocalisationPacket::parse_bytes(bytes);
    let _ = CommandPacket::parse_bytes(bytes);
    let _ = WheelCommand::parse_bytes(bytes);
    let _ = Odometry::parse_bytes(bytes);
    let _ = open_bytes(bytes, None);
}

proptest! {
    #[test]
    fn localisation_round_trips(packet in localisation()) {
        prop_assert_eq!(LocalisationPacket::parse(&packet.to_string()), Ok(packet));
    }

    #[test]
    fn command_round_trips(packet in command()) {
        let text = packet.to_string();
        prop_assert_eq!(CommandPacket::parse(&text), Ok(packet.clone()));
        // Through the domain and back is the identity too.
        let list: CommandList = packet.to_list();
        prop_assert_eq!(CommandPacket::from_list(packet.robot, packet.priority, &list), packet);
    }

    #[test]
    fn wheels_round_trip(packet in wheels()) {
        prop_assert_eq!(WheelCommand::parse(&packet.to_string()), Ok(packet));
    }

    #[test]
    fn odometry_round_trips(packet in odometry()) {
        prop_assert_eq!(Odometry::parse(&packet.to_string()), Ok(packet));
    }

    #[test]
    fn envelope_round_trips(
        epoch in any::<u64>(),
        counter in any::<u64>(),
        body in any_body(),
        keyed in any::<bool>(),
    ) {
        let key = AuthKey::new(&[0x5a; 32]).expect("32 bytes");
        let key = keyed.then_some(&key);
        let seq = Seq { epoch, counter };
        let datagram = seal(seq, &body, key);
        let opened = open(&datagram, key).expect("opens");
        prop_assert_eq!(opened.seq, Some(seq));
        prop_assert_eq!(opened.body, body.as_str());
        prop_assert_eq!(opened.authenticated, keyed);
        prop_assert_eq!(&datagram[opened.body_offset..][..body.len()], body.as_str());
    }

    #[test]
    fn tampering_with_a_sealed_datagram_is_detected(
        body in any_body(),
        position in any::<prop::sample::Index>(),
        replacement in any::<u8>(),
    ) {
        let key = AuthKey::new(&[0x5a; 32]).expect("32 bytes");
        let datagram = seal(Seq { epoch: 1, counter: 2 }, &body, Some(&key));
        let mut bytes = datagram.clone().into_bytes();
        let i = position.index(bytes.len());
        prop_assume!(bytes[i] != replacement);
        bytes[i] = replacement;
        prop_assert!(open_bytes(&bytes, Some(&key)).is_err(), "{}", String::from_utf8_lossy(&bytes));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2_000))]

    #[test]
    fn no_string_panics_a_parser(text in "\\PC{0,300}") {
        parse_all(&text);
    }

    #[test]
    fn no_packet_like_string_panics_a_parser(text in "[iNxyztPSIXYDTFWLROEQH|;.0-9a-f-]{0,300}") {
        parse_all(&text);
    }

    #[test]
    fn no_bytes_panic_a_parser(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        parse_all_bytes(&bytes);
    }

    #[test]
    fn a_valid_packet_with_one_byte_changed_panics_nothing(
        body in any_body(),
        position in any::<prop::sample::Index>(),
        replacement in any::<u8>(),
        delete in any::<bool>(),
    ) {
        let mut bytes = seal(Seq { epoch: 3, counter: 4 }, &body, None).into_bytes();
        let i = position.index(bytes.len());
        if delete {
            bytes.remove(i);
        } else {
            bytes[i] = replacement;
        }
        parse_all_bytes(&bytes);
        parse_all_bytes(body.as_bytes());
        if let Ok(text) = std::str::from_utf8(&bytes) {
            parse_all(text);
        }
    }
}

#[test]
fn oversized_datagrams_are_refused_before_parsing() {
    let huge = "i1x1y1z1t1;".repeat(10_000);
    assert!(LocalisationPacket::parse(&huge).is_err());
    assert!(open(&huge, None).is_err());
}
