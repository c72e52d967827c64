//! Every run ends in one honest outcome, with the robots that kept it from completing: a robot
//! forced to stand still is reported as a deadlock naming it, a robot left silent as stranded,
//! a run out of time as a timeout; and a completed run has every robot done.

use agv_supervisor::central::CentralEvent;
use agv_supervisor::map::Map;
use agv_supervisor::mission::{load_mission, Mission, RobotId};
use agv_supervisor::sim::{
    FaultSet, Outcome, RunSummary, StuckReason, StuckRobot, World, WorldConfig,
};
use std::path::Path;

fn mission(name: &str) -> (Mission, Map) {
    load_mission(&Path::new(env!("CARGO_MANIFEST_DIR")).join(name), None).unwrap()
}

/// Test A's world on `seed`, with `max_time_s` if given.
fn test_a(seed: u64, max_time_s: Option<f64>) -> (World, Mission, Map) {
    let (mission, map) = mission("missions/test-a.toml");
    let defaults = WorldConfig::new(&mission, &map, seed);
    let config = WorldConfig {
        max_time_s: max_time_s.unwrap_or(defaults.max_time_s),
        ..defaults
    };
    let world = World::new(map.clone(), &mission, config).unwrap();
    (world, mission, map)
}

fn run_until(world: &mut World, t_s: f64) {
    while world.time_s() < t_s {
        world.tick();
    }
}

/// Robot `id` as the central has it.
fn track(world: &World, id: u32) -> &agv_supervisor::central::RobotTrack {
    let robots = world.central().robots();
    robots.iter().find(|t| t.id == RobotId(id)).unwrap()
}

fn stuck(summary: &RunSummary, robot: u32) -> Option<&StuckRobot> {
    summary.stuck.iter().find(|s| s.robot == RobotId(robot))
}

#[test]
fn a_completed_run_has_no_stuck_robot_and_every_task_done() {
    let (mut world, _, _) = test_a(3, None);
    let summary = world.run();
    assert_eq!(summary.outcome, Outcome::Complete, "{summary:?}");
    assert!(summary.stuck.is_empty());
    assert_eq!(summary.tasks_completed, 1.0);
}

/// Robot 2's drives fail 20 s into Test A, radio on: it stands on its node for good. The run
/// must end as a deadlock naming robot 2, where it stands, since its last step, and must not
/// count its tasks done.
#[test]
fn a_robot_that_breaks_down_is_reported_as_a_deadlock_naming_it() {
    let (mut world, _, _) = test_a(1, None);
    run_until(&mut world, 20.0);
    world.floor_mut().break_down(RobotId(2)).unwrap();
    let summary = world.run();
    assert_eq!(summary.outcome, Outcome::Deadlock, "{summary:?}");
    assert_eq!(summary.collisions, 0);
    let r2 = stuck(&summary, 2).expect("robot 2 is named");
    assert_eq!(r2.reason, StuckReason::NoProgress);
    assert!(
        r2.since_s <= 26.0,
        "its last step was before it broke: {r2:?}"
    );
    let track = track(&world, 2);
    assert_eq!(r2.node, track.node);
    assert!(!track.done);
    assert!(summary.tasks_completed < 1.0, "{summary:?}");
}

/// A whole-floor fault from 30 s on: nobody is heard again, the run stops at its time limit
/// with every unfinished robot silent.
#[test]
fn robots_silent_at_the_end_are_stranded() {
    let (mut world, _, map) = test_a(1, Some(60.0));
    run_until(&mut world, 30.0);
    let zone = FaultSet::whole_floor(&map).zones.remove(0);
    world.inject_zone(zone);
    let summary = world.run();
    assert_eq!(summary.outcome, Outcome::Stranded, "{summary:?}");
    assert!(!summary.stuck.is_empty());
    for s in &summary.stuck {
        assert_eq!(s.reason, StuckReason::Silent, "{s:?}");
        assert!(
            (29.0..31.0).contains(&s.since_s),
            "last heard at 30 s: {s:?}"
        );
    }
}

#[test]
fn a_run_out_of_time_is_a_timeout_with_the_unfinished_robots() {
    let (mut world, mission, _) = test_a(1, Some(30.0));
    let summary = world.run();
    assert_eq!(summary.outcome, Outcome::Timeout, "{summary:?}");
    assert_eq!(summary.stuck.len(), mission.robots.len());
    assert!(summary
        .stuck
        .iter()
        .all(|s| s.reason == StuckReason::Unfinished && s.since_s > 0.0));
}

/// A robot that Recovery Mode moved and that was heard again is no longer recovering once its
/// link is trusted: at the end of a Test G run every robot heard is shown online (the console
/// used to show a robot back from its fault as `recovering` after the run was over).
#[test]
fn a_robot_heard_again_after_recovery_is_no_longer_recovering() {
    let (mission, map) = mission("missions/test-g.toml");
    let faults =
        agv_supervisor::sim::load_faults(mission.faults_path.as_deref().unwrap(), &map).unwrap();
    let mut recovered = 0;
    for seed in 1..=10 {
        let config = WorldConfig {
            faults: Some(faults.clone()),
            ..WorldConfig::new(&mission, &map, seed)
        };
        let mut world = World::new(map.clone(), &mission, config).unwrap();
        let summary = world.run();
        recovered += summary.recovered_robots;
        for track in world.central().robots() {
            let timer = world.central().recovery_timer(track.id).unwrap();
            assert!(
                track.is_silent() || !timer.active,
                "seed {seed}: R{} heard but still recovering",
                track.id.0
            );
        }
    }
    assert!(recovered >= 1, "some robot came back from Recovery Mode");
}

/// The progress watchdog: robot 2, broken down 20 s into Test A, raises one alarm (it never
/// completes a step again) naming its node, a watchdog time after its last step and well
/// before the run's deadlock rule.
#[test]
fn a_robot_that_completes_no_step_raises_one_alarm() {
    let (mut world, mission, map) = test_a(1, None);
    let deadlock_after_s = WorldConfig::new(&mission, &map, 1).deadlock_after_s;
    run_until(&mut world, 20.0);
    world.floor_mut().break_down(RobotId(2)).unwrap();
    let mut alarms = Vec::new();
    while !world.is_over() {
        for event in world.tick().events {
            if let CentralEvent::Alarm {
                t_s,
                robot: RobotId(2),
                node,
                since_s,
            } = event
            {
                alarms.push((t_s, node, since_s));
            }
        }
    }
    assert_eq!(alarms.len(), 1, "{alarms:?}");
    let (t_s, node, since_s) = alarms[0];
    let watchdog_s = world.central().config().watchdog_s;
    assert!(since_s <= 26.0, "{alarms:?}");
    assert!((t_s - since_s - watchdog_s).abs() < 0.1, "{alarms:?}");
    assert!(watchdog_s < deadlock_after_s);
    let track = track(&world, 2);
    assert_eq!(node, track.node);
}

/// Runs that used to end stuck, now complete: the fault mission's seeds of issue 14 (robots
/// stranded or deadlocked), 1346 (a robot stopped 10.6 cm short of node 21 after its estimate
/// drifted offline) and Test G seed 173 (robot 2 stood on node 2 from 101 s on).
#[test]
fn runs_that_used_to_end_stuck_complete() {
    let cases = [
        ("missions/fault-mission.toml", 1011),
        ("missions/fault-mission.toml", 1060),
        ("missions/fault-mission.toml", 1095),
        ("missions/fault-mission.toml", 1109),
        ("missions/fault-mission.toml", 1142),
        ("missions/fault-mission.toml", 1196),
        ("missions/fault-mission.toml", 1287),
        ("missions/fault-mission.toml", 1346),
        ("missions/test-g.toml", 173),
    ];
    for (name, seed) in cases {
        let (mission, map) = mission(name);
        let faults = mission
            .faults_path
            .as_deref()
            .map(|path| agv_supervisor::sim::load_faults(path, &map).unwrap());
        let config = WorldConfig {
            faults,
            ..WorldConfig::new(&mission, &map, seed)
        };
        let summary = World::new(map.clone(), &mission, config).unwrap().run();
        assert_eq!(
            summary.outcome,
            Outcome::Complete,
            "{name} seed {seed}: {summary:?}"
        );
        assert_eq!(summary.collisions, 0);
    }
}
