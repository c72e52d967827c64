//! The central's journal through the library (issue 6): a faulted thesis mission is journaled
//! mid-run, the central resumed from the bytes in place of the one that ran, and the run goes on
//! on the simulated floor. Round trip, resume equivalence, another mission refused, corrupt
//! bytes refused without a panic, and silent robots' reserved nodes kept across the restart.

use agv_supervisor::central::journal::{Journal, MissionIdentity};
use agv_supervisor::central::{Central, CentralConfig, JournalError};
use agv_supervisor::control::CommandList;
use agv_supervisor::map::{Map, NodeIdx};
use agv_supervisor::mission::{load_mission, Mission, RobotId};
use agv_supervisor::sim::{load_faults, World, WorldConfig};
use proptest::prelude::*;
use std::path::Path;

fn mission(name: &str) -> (Mission, Map) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(name);
    load_mission(&path, None).unwrap()
}

/// Test G with its induced fault (thesis Fig. 5.2) on seed 1.
fn test_g_world() -> (World, Mission, Map) {
    let (mission, map) = mission("missions/test-g.toml");
    let faults = load_faults(mission.faults_path.as_deref().unwrap(), &map).unwrap();
    let config = WorldConfig {
        faults: Some(faults),
        ..WorldConfig::new(&mission, &map, 1)
    };
    let mut world = World::new(map.clone(), &mission, config).unwrap();
    world.set_recording(true);
    (world, mission, map)
}

/// The central's configuration as `World::new` makes it.
fn central_config(mission: &Mission, map: &Map) -> CentralConfig {
    CentralConfig::from_mission(mission, map)
}

/// Runs until a robot is silent inside a mapped fault (after at least `min_cycles` cycles).
fn run_until_silent(world: &mut World, min_cycles: u32) -> u32 {
    let mut cycles = 0;
    while cycles < min_cycles || !world.central().robots().iter().any(|r| r.is_silent()) {
        assert!(!world.is_over(), "the run ended with nobody silent");
        if world.tick().central_cycle {
            cycles += 1;
        }
    }
    assert!(!world.central().communication().faults().is_empty());
    cycles
}

/// The journal through its bytes, resumed at `now_s`.
fn restart(central: &Central, mission: &Mission, map: &Map, at_s: f64, now_s: f64) -> Central {
    let bytes = central.journal(at_s).to_bytes();
    let journal = Journal::from_bytes(&bytes).unwrap();
    Central::resume(
        map.clone(),
        mission,
        central_config(mission, map),
        journal,
        now_s,
    )
    .unwrap()
}

/// The nodes of a track's remaining steps and the node it was last seen on.
fn list_nodes(central: &Central, i: usize) -> Vec<NodeIdx> {
    let track = &central.robots()[i];
    let mut nodes = vec![track.node];
    nodes.extend(
        track.steps[track.current.min(track.steps.len())..]
            .iter()
            .map(|s| s.node),
    );
    nodes
}

#[test]
fn a_resumed_central_journals_what_it_was_given() {
    let (mut world, mission, map) = test_g_world();
    let cycles = run_until_silent(&mut world, 300);
    assert!(cycles >= 300);
    let t = world.time_s();
    let original = world.central().journal(t);
    assert_eq!(
        Journal::from_bytes(&original.to_bytes()).as_ref(),
        Ok(&original)
    );
    // A new process: its clock starts at 0.
    let resumed = restart(world.central(), &mission, &map, t, 0.0);
    let again = resumed.journal(0.0);
    // Everything is as journaled, times re-based, except the safety choice for the robots that
    // were connected: silent until heard, their lists' nodes held, their timers running.
    let mut expected = original.clone();
    expected.now_s = 0.0;
    // The mission's clock goes on: the new clock's 0 is the mission's `t`.
    assert!((resumed.mission_time_s(0.0) - t).abs() < 1e-9);
    expected.mission_offset_s = again.mission_offset_s;
    expected.restart_holds = again.restart_holds.clone();
    let mut held_ids = Vec::new();
    for (i, (want, got)) in expected.robots.iter_mut().zip(&again.robots).enumerate() {
        if want.silent {
            continue;
        }
        assert!(got.silent, "R{} is held until heard", got.id);
        let held: Vec<u32> = list_nodes(&resumed, i)
            .iter()
            .map(|n| map.id(*n).0)
            .collect();
        for n in held.iter().chain(&want.relink_reserved) {
            assert!(got.reserved.contains(n), "R{}: node {n} not held", got.id);
        }
        assert!(got.recovery.deadline_s.is_some());
        assert!(again.restart_holds.iter().any(|h| h.robot == got.id));
        // A relink the restart interrupted is held with the rest: no relink, no replan due.
        want.silent = true;
        want.reserved = got.reserved.clone();
        want.relink_confirm_at_s = None;
        want.relink_reserved.clear();
        held_ids.push(want.id);
        want.schedule_start_s = got.schedule_start_s;
        want.recovery.deadline_s = got.recovery.deadline_s;
    }
    expected.found.retain(|r| !held_ids.contains(r));
    assert_eq!(again, expected);
    // And a second restart changes nothing more.
    let twice = restart(&resumed, &mission, &map, 0.0, 0.0);
    assert_eq!(twice.journal(0.0), again);
    assert_eq!(
        resumed.communication().fault_probability(),
        world.central().communication().fault_probability()
    );
}

/// The command lists of every cycle from the tick after `from` to the end of the run, and the
/// run's summary. `swap_at`: the tick after which the central is replaced by one resumed from
/// its journal.
fn lists_after(swap_at: Option<usize>, from: usize) -> (Vec<Vec<(RobotId, CommandList)>>, World) {
    let (mut world, mission, map) = test_g_world();
    let mut lists = Vec::new();
    let mut tick = 0;
    while !world.is_over() {
        let outcome = world.tick();
        tick += 1;
        if tick > from && outcome.central_cycle {
            lists.push(outcome.commands);
        }
        if Some(tick) == swap_at {
            let t = world.time_s();
            let resumed = restart(world.central(), &mission, &map, t, t);
            *world.central_mut() = resumed;
        }
    }
    (lists, world)
}

#[test]
fn a_restart_changes_no_command_list_when_every_robot_is_heard_at_once() {
    // Find a tick in a faulted stretch after which the next camera frame hears every robot
    // that is connected: the resumed central, holding them until then, sends what the
    // original sends.
    let (mut world, ..) = test_g_world();
    let mut swap_at = None;
    let mut tick = 0;
    let mut connected: Vec<RobotId> = Vec::new();
    while !world.is_over() {
        let outcome = world.tick();
        tick += 1;
        let heard: Vec<RobotId> = outcome.localisations.iter().map(|(r, _)| *r).collect();
        let faulted = world.central().robots().iter().any(|r| r.is_silent());
        if swap_at.is_none()
            && tick > 1500
            && !connected.is_empty()
            && !outcome.central_cycle
            && connected.iter().all(|r| heard.contains(r))
            && faulted
        {
            swap_at = Some(tick - 1);
            break;
        }
        connected = world
            .central()
            .robots()
            .iter()
            .filter(|r| !r.is_silent())
            .map(|r| r.id)
            .collect();
    }
    let swap_at = swap_at.expect("a frame hearing every connected robot while one is silent");
    let (plain, plain_world) = lists_after(None, swap_at);
    let (resumed, resumed_world) = lists_after(Some(swap_at), swap_at);
    assert!(plain.len() > 100, "the run went on after the restart");
    assert_eq!(plain.len(), resumed.len());
    for (k, (a, b)) in plain.iter().zip(&resumed).enumerate() {
        assert_eq!(a, b, "cycle {k} after the restart");
    }
    assert_eq!(plain_world.summary(), resumed_world.summary());
    let (a, b) = (plain_world.central(), resumed_world.central());
    assert_eq!(a.communication().faults(), b.communication().faults());
    assert_eq!(
        a.communication().fault_probability(),
        b.communication().fault_probability()
    );
}

#[test]
fn a_restart_mid_mission_loses_no_task_and_no_fault() {
    let (mut world, mission, map) = test_g_world();
    run_until_silent(&mut world, 200);
    // Between two camera frames, at a control cycle: the robots are held until heard.
    while !world.tick().central_cycle {}
    let t = world.time_s();
    let faults_before = world.central().communication().faults().to_vec();
    let reached_before: u32 = world
        .central()
        .robots()
        .iter()
        .map(|r| r.goals_reached)
        .sum();
    let resumed = restart(world.central(), &mission, &map, t, t);
    assert_eq!(resumed.communication().faults(), faults_before.as_slice());
    *world.central_mut() = resumed;
    let summary = world.run();
    assert!(summary.finished, "{summary:?}");
    assert_eq!(summary.tasks_completed, 1.0);
    assert_eq!(summary.collisions, 0);
    assert_eq!(summary.recovery_mismatches, 0);
    assert_eq!(summary.silent_at_end, 0);
    let reached: u32 = world
        .central()
        .robots()
        .iter()
        .map(|r| r.goals_reached)
        .sum();
    assert!(reached >= reached_before);
}

#[test]
fn a_journal_of_another_mission_is_refused() {
    let (mut world, mission, map) = test_g_world();
    for _ in 0..100 {
        world.tick();
    }
    let journal = world.central().journal(world.time_s());
    let (other, other_map) = mission_h();
    let error = Central::resume(
        other_map.clone(),
        &other,
        central_config(&other, &other_map),
        journal.clone(),
        0.0,
    )
    .err()
    .unwrap();
    assert!(matches!(error, JournalError::OtherMission { .. }));
    let message = error.to_string();
    assert!(
        message.contains("Test G") && message.contains("Test H"),
        "{message}"
    );
    // Same name, one robot resting elsewhere: another mission too.
    let mut changed = mission.clone();
    changed.robots[0].rest = changed.robots[1].rest;
    assert_ne!(
        MissionIdentity::of(&changed, &map),
        MissionIdentity::of(&mission, &map)
    );
    let error = Central::resume(
        map.clone(),
        &changed,
        central_config(&changed, &map),
        journal,
        0.0,
    );
    assert!(matches!(
        error.err(),
        Some(JournalError::OtherMission { .. })
    ));
}

fn mission_h() -> (Mission, Map) {
    mission("missions/test-h.toml")
}

#[test]
fn a_truncated_journal_is_refused() {
    let (mut world, mission, map) = test_g_world();
    run_until_silent(&mut world, 50);
    let bytes = world.central().journal(world.time_s()).to_bytes();
    let whole = bytes.len() - 1;
    for len in (0..whole).step_by(7) {
        assert!(Journal::from_bytes(&bytes[..len]).is_err(), "{len} bytes");
    }
    assert!(
        Journal::from_bytes(&bytes[..whole]).is_ok(),
        "without the newline"
    );
    let journal = Journal::from_bytes(&bytes).unwrap();
    let config = central_config(&mission, &map);
    assert!(Central::resume(map, &mission, config, journal, 0.0).is_ok());
}

/// A silent robot's reserved nodes, and every node of the connected robots' last lists, stay
/// locked for the others across the restart until a fresh pose shows where each robot is.
#[test]
fn silent_robots_keep_their_nodes_across_a_restart() {
    let (mut world, mission, map) = test_g_world();
    run_until_silent(&mut world, 100);
    let t = world.time_s();
    let before = world.central();
    let silent: Vec<usize> = (0..before.robots().len())
        .filter(|&i| before.robots()[i].is_silent())
        .collect();
    let mut resumed = restart(before, &mission, &map, t, t);
    for &i in &silent {
        assert_eq!(
            resumed.robots()[i].link().reserved(),
            before.robots()[i].link().reserved()
        );
        assert!(!resumed.robots()[i].link().reserved().is_empty());
    }
    let held: Vec<(usize, Vec<NodeIdx>)> = (0..before.robots().len())
        .filter(|i| !silent.contains(i))
        .map(|i| (i, list_nodes(before, i)))
        .collect();
    assert!(!held.is_empty());
    for (i, _) in &held {
        assert!(resumed.robots()[*i].is_silent(), "held until heard");
    }
    // A replan before anyone is heard plans nobody through those nodes.
    resumed.force_replan(t + 0.01).unwrap();
    let locked = resumed.locked_nodes().to_vec();
    for &i in &silent {
        for n in before.robots()[i].link().reserved() {
            assert!(locked.contains(n), "silent robot's node {n:?} freed");
        }
    }
    for (_, nodes) in &held {
        for n in nodes {
            assert!(locked.contains(n), "held robot's node {n:?} freed");
        }
    }
    // A fresh pose of a held robot: it is heard again; since the others were replanned around
    // it, it is replanned too at the next cycle, and its old nodes are kept until the link is
    // confirmed.
    let (i, _) = held[0];
    let id = resumed.robots()[i].id;
    let pose = resumed.robots()[i].pose;
    resumed.localise(id, pose, t + 0.02);
    assert!(!resumed.robots()[i].is_silent());
    assert!(resumed.robots()[i]
        .link()
        .relink()
        .is_some_and(|r| !r.held.is_empty()));
    // The silent robot in the fault stays silent and keeps its nodes.
    for &i in &silent {
        assert!(resumed.robots()[i].is_silent());
        assert_eq!(
            resumed.robots()[i].link().reserved(),
            before.robots()[i].link().reserved()
        );
    }
}

/// A held robot never heard after the restart is lost as any robot is, after `lost_after_s`.
#[test]
fn a_robot_unheard_after_the_restart_is_lost() {
    let (mission, map) = mission("missions/test-g.toml");
    let central = Central::new(map.clone(), &mission, 0.0).unwrap();
    let mut resumed = restart(&central, &mission, &map, 0.0, 0.0);
    assert!(resumed.robots().iter().all(|r| r.is_silent()));
    assert!(resumed.communication().lost().is_empty(), "no fault mapped");
    // Robot 1 is heard, the others are not.
    let first = resumed.robots()[0].clone();
    for k in 0..8 {
        let t = 0.08 * f64::from(k);
        resumed.localise(first.id, first.pose, t);
        resumed.cycle(t);
    }
    assert!(!resumed.robots()[0].is_silent());
    let lost: Vec<RobotId> = resumed
        .communication()
        .lost()
        .iter()
        .map(|l| l.robot)
        .collect();
    assert_eq!(lost, vec![RobotId(2), RobotId(3)]);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Random bytes: an error, never a panic.
    #[test]
    fn random_bytes_are_refused(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        prop_assert!(Journal::from_bytes(&bytes).is_err());
    }

    /// A journal with one byte changed: read and resumed, or refused, never a panic.
    #[test]
    fn a_corrupted_journal_never_panics(at in 0usize..100_000, byte in any::<u8>()) {
        let (bytes, mission, map) = &*JOURNAL;
        let mut bytes = bytes.clone();
        let at = at % bytes.len();
        bytes[at] = byte;
        if let Ok(journal) = Journal::from_bytes(&bytes) {
            let config = central_config(mission, map);
            if let Ok(mut central) = Central::resume(map.clone(), mission, config, journal, 0.0) {
                central.cycle(0.08);
            }
        }
    }
}

static JOURNAL: std::sync::LazyLock<(Vec<u8>, Mission, Map)> = std::sync::LazyLock::new(|| {
    let (mut world, mission, map) = test_g_world();
    run_until_silent(&mut world, 50);
    (
        world.central().journal(world.time_s()).to_bytes(),
        mission,
        map,
    )
});
