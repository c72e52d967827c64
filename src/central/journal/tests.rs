use super::*;
use crate::central::{Central, CentralConfig};
use crate::control::recovery::RECOVERY_MARGIN_S;
use crate::geometry::Pose;
use crate::mission::{load_mission, RobotId};
use proptest::prelude::*;
use std::path::Path;

fn test_e() -> (Mission, Map) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/test-e.toml");
    load_mission(&path, None).expect("mission loads")
}

/// Test E with robot 1 heard, then lost (as in `central`'s own tests), robot 2 heard throughout.
fn faulted_central() -> (Central, Mission, Map) {
    let (mission, map) = test_e();
    let mut central = Central::new(map.clone(), &mission, 0.0).expect("plans");
    let start = |i: usize| {
        let p = map.position(mission.robots[i].start);
        Pose::new(p.x_m, p.y_m, mission.robots[i].heading.to_radians())
    };
    for k in 0..12 {
        let t = 0.125 * f64::from(k);
        if k < 2 {
            central.localise(RobotId(1), start(0), t);
        }
        for i in 1..mission.robots.len() {
            central.localise(mission.robots[i].id, start(i), t);
        }
        central.cycle(t);
    }
    assert!(central.robots()[0].is_silent(), "robot 1 is lost");
    (central, mission, map)
}

#[test]
fn the_bytes_read_back_to_the_same_journal() {
    let (central, ..) = faulted_central();
    let journal = central.journal(1.375);
    assert!(!journal.communication.faults.is_empty());
    let bytes = journal.to_bytes();
    assert_eq!(bytes.iter().filter(|b| **b == b'\n').count(), 1, "one line");
    assert_eq!(bytes.last(), Some(&b'\n'));
    assert_eq!(Journal::from_bytes(&bytes), Ok(journal));
}

#[test]
fn another_version_is_refused_before_its_fields_are_read() {
    let text = r#"{"version": 7, "whatever": true}"#;
    assert_eq!(
        Journal::from_bytes(text.as_bytes()),
        Err(JournalError::Version {
            found: 7,
            supported: JOURNAL_VERSION
        })
    );
    let message = Journal::from_bytes(b"{}").unwrap_err().to_string();
    assert!(message.contains("missing field `version`"), "{message}");
}

#[test]
fn a_wrong_field_is_named() {
    let (central, ..) = faulted_central();
    let text = String::from_utf8(central.journal(1.375).to_bytes()).unwrap();
    let broken = text.replacen("\"goals_reached\":", "\"goals_reched\":", 1);
    let message = Journal::from_bytes(broken.as_bytes())
        .unwrap_err()
        .to_string();
    assert!(message.contains("goals_reched"), "{message}");
    assert!(message.contains("line 1 column"), "{message}");
    let wrong_type = text.replacen("\"silent\":false", "\"silent\":\"no\"", 1);
    let message = Journal::from_bytes(wrong_type.as_bytes())
        .unwrap_err()
        .to_string();
    assert!(message.contains("invalid type"), "{message}");
}

#[test]
fn a_journal_that_does_not_fit_the_map_is_refused() {
    let (central, mission, map) = faulted_central();
    let config = CentralConfig::from_mission(&mission, &map);
    let mut journal = central.journal(1.375);
    journal.robots[0].reserved.push(9999);
    let error = Central::resume(map.clone(), &mission, config.clone(), journal, 0.0).err();
    assert_eq!(
        error,
        Some(JournalError::UnknownNode {
            field: "robots.reserved",
            node: 9999
        })
    );
    let mut journal = central.journal(1.375);
    journal.robots[1].steps[0].heading = 8;
    let error = Central::resume(map.clone(), &mission, config.clone(), journal, 0.0).err();
    assert!(matches!(
        error,
        Some(JournalError::Heading { heading: 8, .. })
    ));
    let mut journal = central.journal(1.375);
    journal.robots[1].current = 1000;
    let error = Central::resume(map.clone(), &mission, config.clone(), journal, 0.0).err();
    assert!(matches!(
        error,
        Some(JournalError::Current { robot: 2, .. })
    ));
    let mut journal = central.journal(1.375);
    journal.communication.lost[0].fault = 42;
    let error = Central::resume(map.clone(), &mission, config.clone(), journal, 0.0).err();
    assert!(matches!(error, Some(JournalError::Communication(_))));
    let mut journal = central.journal(1.375);
    journal.robots[0].seen_s = f64::NAN;
    let error = Central::resume(map, &mission, config, journal, 0.0).err();
    assert!(matches!(
        error,
        Some(JournalError::NotFinite {
            field: "robots.seen_s",
            ..
        })
    ));
}

#[test]
fn the_communication_state_comes_back_whole() {
    let (central, _, map) = faulted_central();
    let state = central.communication().state();
    assert!(!state.lost.is_empty() && !state.stays.is_empty());
    let back = CommunicationSupervisor::from_state(&map, state.clone()).unwrap();
    assert_eq!(&back, central.communication());
    let mut short = state;
    short.visits.pop();
    assert!(matches!(
        CommunicationSupervisor::from_state(&map, short),
        Err(CommStateError::Length {
            field: "visits",
            ..
        })
    ));
}

use crate::supervise::communication::{CommStateError, CommunicationSupervisor};

proptest! {
    /// Every float comes back with the same bits, through the journal's text.
    #[test]
    fn floats_are_exact(bits in any::<u64>()) {
        let x = f64::from_bits(bits);
        prop_assume!(!x.is_nan());
        let pose = PoseRecord { x_m: x, y_m: -x, theta_rad: x / 3.0 };
        let text = serde_json::to_string(&pose).unwrap();
        let back: PoseRecord = serde_json::from_str(&text).unwrap();
        prop_assert_eq!(back.x_m.to_bits(), pose.x_m.to_bits());
        prop_assert_eq!(back.y_m.to_bits(), pose.y_m.to_bits());
        prop_assert_eq!(back.theta_rad.to_bits(), pose.theta_rad.to_bits());
    }
}

/// Resumed after a known downtime, a robot the journal had connected keeps the Recovery Mode
/// timer it would have had from the journal's moment, one step shorter (the robots' own ran
/// through the downtime, from a list that may have lost a step since the journal), while the
/// wait for a fresh pose starts at the restart (the silence was the central's): it is not lost
/// at once.
#[test]
fn a_resume_after_downtime_keeps_the_timers_and_waits_for_a_pose() {
    let (central, mission, map) = faulted_central();
    let config = central.config().clone();
    let journal = central.journal(1.375);
    let connected = 1;
    let remaining = central.robots()[connected].remaining_steps() as f64 - 1.0;
    assert!(remaining >= 1.0, "the connected robot has steps left");
    let (taken_s, now_s) = (10.0, 13.0);
    let mut resumed = Central::resume_after_downtime(
        map.clone(),
        &mission,
        config.clone(),
        journal.clone(),
        taken_s,
        now_s,
    )
    .unwrap();
    let expected = taken_s + remaining * config.step_time_s + RECOVERY_MARGIN_S;
    let deadline = resumed.recovery[connected].deadline_s.unwrap();
    assert!(
        (deadline - expected).abs() < 1e-9,
        "{deadline} against {expected}"
    );
    let plain = Central::resume(map, &mission, config, journal, now_s).unwrap();
    assert!(plain.recovery[connected].deadline_s.unwrap() > deadline);
    resumed.cycle(now_s + 0.08);
    assert!(
        resumed.robots()[connected]
            .link()
            .held_since_restart()
            .is_some(),
        "still waiting for a fresh pose, not lost"
    );
}

/// The mission's clock goes on across restarts: a journal taken at 50 s and resumed on a new
/// clock where its moment is 2 s puts the mission at 51 s at 3 s, and a second restart keeps
/// adding up; a central never resumed has the process's clock.
#[test]
fn the_mission_clock_goes_on_across_restarts() {
    let (central, mission, map) = faulted_central();
    let config = central.config().clone();
    assert_eq!(central.mission_time_s(7.5), 7.5);
    let journal = central.journal(50.0);
    let first =
        Central::resume_after_downtime(map.clone(), &mission, config.clone(), journal, 2.0, 3.0)
            .unwrap();
    assert!((first.mission_time_s(3.0) - 51.0).abs() < 1e-9);
    let journal = first.journal(10.0);
    let bytes = journal.to_bytes();
    let journal = Journal::from_bytes(&bytes).unwrap();
    let second = Central::resume_after_downtime(map, &mission, config, journal, 1.0, 1.0).unwrap();
    assert!(
        (second.mission_time_s(1.0) - 58.0).abs() < 1e-9,
        "{}",
        second.mission_time_s(1.0)
    );
}
