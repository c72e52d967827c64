//! Fault injection on the simulated floor, through the library: the thesis's induced faults are
//! crossed, a dead floor silences the central, an empty fault set changes nothing, and faulted
//! runs replay per seed.

use agv_supervisor::map::{read_map, Map, NodeId};
use agv_supervisor::mission::{load_mission, parse_mission, LockMode, Mission, MoveRests};
use agv_supervisor::sim::{
    load_faults, parse_faults, Activity, CentralRestart, FaultSet, FaultZone, Outcome,
    PacketFaults, RunSummary, World, WorldConfig, ZoneArea, ZoneKind,
};
use std::path::Path;

fn mission(name: &str) -> (Mission, Map) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(name);
    load_mission(&path, None).unwrap()
}

/// Runs to the end, returning the summary and the number of localisations the central got.
fn run(mission: &Mission, map: &Map, config: WorldConfig) -> (RunSummary, usize, Vec<String>) {
    let mut world = World::new(map.clone(), mission, config).unwrap();
    world.set_recording(true);
    let mut heard = 0;
    let mut zone_log = Vec::new();
    while !world.is_over() {
        let outcome = world.tick();
        heard += outcome.localisations.len();
        for (robot, z) in outcome.zone_entries {
            zone_log.push(format!("{:.2} {} in {z}", outcome.t_s, robot.0));
        }
        for (robot, z) in outcome.zone_exits {
            zone_log.push(format!("{:.2} {} out {z}", outcome.t_s, robot.0));
        }
    }
    (world.summary(), heard, zone_log)
}

/// A mission given as text, as if it were a file in `missions/` (its map path is relative to
/// that folder).
fn inline_mission(root: &Path, text: &str) -> (Mission, Map) {
    let file = parse_mission(text, &root.join("missions/inline.toml")).unwrap();
    let map = read_map(&file.map_path).unwrap();
    let mission = file.resolve(&map).unwrap();
    (mission, map)
}

/// Runs `mission` with `faults` on `seed` to the end: the world as it ended, and its summary.
fn run_with(mission: &Mission, map: &Map, faults: &FaultSet, seed: u64) -> (World, RunSummary) {
    let config = WorldConfig {
        faults: Some(faults.clone()),
        ..WorldConfig::new(mission, map, seed)
    };
    let mut world = World::new(map.clone(), mission, config).unwrap();
    let summary = world.run();
    (world, summary)
}

#[test]
fn every_fault_file_loads_against_the_shop_floor() {
    let (_, map) = mission("missions/test-g.toml");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/faults");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let set = load_faults(&path, &map).unwrap_or_else(|e| panic!("{e}"));
            assert!(!set.zones.is_empty(), "{}", path.display());
            count += 1;
        }
    }
    assert_eq!(count, 5);
}

#[test]
fn test_g_crosses_its_induced_fault() {
    let (mission, map) = mission("missions/test-g.toml");
    let faults = load_faults(mission.faults_path.as_deref().unwrap(), &map).unwrap();
    let ids: Vec<u32> = match &faults.zones[0].area {
        ZoneArea::Nodes(nodes) => nodes.iter().map(|&n| map.id(n).0).collect(),
        other => panic!("{other:?}"),
    };
    assert_eq!(
        ids,
        [16, 2],
        "thesis Fig. 5.2 (docs/thesis-notes.md section 5)"
    );
    let config = WorldConfig {
        faults: Some(faults),
        max_time_s: 900.0,
        ..WorldConfig::new(&mission, &map, 1)
    };
    let (summary, heard, zone_log) = run(&mission, &map, config);
    assert!(summary.fault_crossings >= 1, "{summary:?}");
    assert!(heard > 0);
    // A crossing is at least one entry; re-entries within 0.51 s are the same crossing.
    let entries = zone_log.iter().filter(|l| l.contains(" in ")).count();
    assert!(entries as u32 >= summary.fault_crossings, "{zone_log:?}");
}

/// Thesis 4.2.3: with the dynamic cost of eq. 4.2 (Test F) robot 2 keeps to its detour after
/// robot 1 has mapped the fault, so the fault is crossed once (by robot 1); without it (Test E)
/// robot 2 turns back onto its shorter path through the fault. Robot 2 pays with time.
#[test]
fn dynamic_cost_keeps_robot_2_out_of_the_fault_in_test_f() {
    let mut crossings = [0, 0];
    let mut robot_2_done_s = [0.0, 0.0];
    for (i, name) in ["missions/test-e.toml", "missions/test-f.toml"]
        .iter()
        .enumerate()
    {
        let (mission, map) = mission(name);
        let faults = load_faults(mission.faults_path.as_deref().unwrap(), &map).unwrap();
        for seed in 1..=3 {
            let (world, s) = run_with(&mission, &map, &faults, seed);
            let what = format!("{name} seed {seed}: {s:?}");
            assert_eq!((s.collisions, s.deadlocks), (0, 0), "{what}");
            assert_eq!(s.tasks_completed, 1.0, "{what}");
            crossings[i] += s.fault_crossings;
            robot_2_done_s[i] += world.central().robots()[1]
                .done_at_s
                .expect("robot 2 finishes");
        }
    }
    assert_eq!(crossings, [6, 3], "E crosses twice per run, F once");
    assert!(
        robot_2_done_s[1] > robot_2_done_s[0] + 15.0,
        "robot 2's detour in F is longer: {robot_2_done_s:?}"
    );
}

#[test]
fn a_dead_floor_silences_the_central_from_the_start() {
    let (mission, map) = mission("missions/test-a.toml");
    let config = WorldConfig {
        faults: Some(FaultSet::whole_floor(&map)),
        max_time_s: 5.0,
        ..WorldConfig::new(&mission, &map, 1)
    };
    let (summary, heard, zone_log) = run(&mission, &map, config);
    assert_eq!(heard, 0, "the central heard a robot inside the dead zone");
    // Every robot is inside at t = 0: one entry each, and none leaves.
    assert_eq!(summary.fault_crossings as usize, mission.robots.len());
    assert!(zone_log
        .iter()
        .all(|l| l.starts_with("0.00 ") && l.ends_with(" in 0")));
}

#[test]
fn an_empty_fault_set_changes_nothing() {
    let (mission, map) = mission("missions/test-a.toml");
    let plain = run(&mission, &map, WorldConfig::new(&mission, &map, 2));
    let empty = WorldConfig {
        faults: Some(FaultSet::default()),
        ..WorldConfig::new(&mission, &map, 2)
    };
    assert_eq!(run(&mission, &map, empty), plain);
    // A lossy radio does change the run, and the central hears fewer localisations.
    let lossy = WorldConfig {
        faults: Some(FaultSet {
            zones: Vec::new(),
            packets: PacketFaults {
                loss: 0.3,
                delay_s: 0.0,
                duplicate: 0.0,
            },
            central_restarts: Vec::new(),
            heal_at_s: None,
        }),
        max_time_s: plain.0.exec_time_s,
        ..WorldConfig::new(&mission, &map, 2)
    };
    let (_, heard, _) = run(&mission, &map, lossy);
    let ratio = heard as f64 / plain.1 as f64;
    assert!(
        (0.6..0.8).contains(&ratio),
        "heard {ratio} of the localisations"
    );
}

#[test]
fn faulted_runs_replay_per_seed() {
    let (mission, map) = mission("missions/test-a.toml");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/faults/sporadic-example.toml");
    let faults = load_faults(&path, &map).unwrap();
    let config = |seed| WorldConfig {
        faults: Some(faults.clone()),
        ..WorldConfig::new(&mission, &map, seed)
    };
    let first = run(&mission, &map, config(4));
    assert_eq!(run(&mission, &map, config(4)), first);
    assert_ne!(run(&mission, &map, config(5)), first);
}

/// Thesis 5.2: in Tests G and H a robot ends its mission silent inside the induced fault;
/// Recovery Mode moves it to a station with communication, the robot plans that same path by
/// itself (thesis 5.1, "ideal"), and the runs stay safe and complete.
#[test]
fn tests_g_and_h_recover_the_silent_robot_safely() {
    for name in ["missions/test-g.toml", "missions/test-h.toml"] {
        let (mission, map) = mission(name);
        let fault_path = mission
            .faults_path
            .clone()
            .expect("the mission names its faults");
        for seed in 1..=3 {
            let config = WorldConfig {
                faults: Some(load_faults(&fault_path, &map).unwrap()),
                ..WorldConfig::new(&mission, &map, seed)
            };
            let (s, _, _) = run(&mission, &map, config);
            let what = format!("{name} seed {seed}: {s:?}");
            assert!(s.finished, "{what}");
            assert_eq!(s.collisions, 0, "{what}");
            assert_eq!(s.deadlocks, 0, "{what}");
            assert_eq!(s.tasks_completed, 1.0, "{what}");
            assert!(s.recovery_activations >= 1, "{what}");
            assert_eq!(s.recovered_robots, s.recovery_activations, "{what}");
            // The robot really planned its own way out, and it was the central's prediction.
            assert!(s.robot_recoveries >= 1, "{what}");
            assert_eq!(s.recovery_mismatches, 0, "{what}");
            assert_eq!(s.silent_at_end, 0, "{what}");
            // Entering and leaving the fault are replans of the Communication Supervision.
            assert!(s.interventions_communication >= 2, "{what}");
        }
    }
}

/// Beyond the thesis (its 6.2): the time-window lock frees the entry/exit nodes a silent robot
/// is not near, and must stay as safe as the area lock on Test H. It replans when its window
/// moves, so it intervenes at least as often for the Communication Supervision.
#[test]
fn the_window_lock_is_as_safe_as_the_area_lock_on_test_h() {
    let (mut mission, map) = mission("missions/test-h.toml");
    let fault_path = mission.faults_path.clone().unwrap();
    let mut extra_replans = 0;
    for seed in 1..=3 {
        let mut runs = Vec::new();
        for lock in [LockMode::Area, LockMode::Window] {
            mission.supervisor.lock_mode = lock;
            let config = WorldConfig {
                faults: Some(load_faults(&fault_path, &map).unwrap()),
                ..WorldConfig::new(&mission, &map, seed)
            };
            let (s, _, _) = run(&mission, &map, config);
            let what = format!("{lock:?} seed {seed}: {s:?}");
            assert!(s.finished && s.tasks_completed == 1.0, "{what}");
            assert_eq!((s.collisions, s.deadlocks), (0, 0), "{what}");
            assert!(
                s.recovery_activations >= 1 && s.recovery_mismatches == 0,
                "{what}"
            );
            runs.push(s);
        }
        extra_replans +=
            runs[1].interventions_communication as i64 - runs[0].interventions_communication as i64;
    }
    assert!(extra_replans > 0, "the window never moved");
}

/// Beyond the thesis (its 6.2): with `move_rests = "all"` a rest station that a fault already
/// covers is moved before its robot goes there. In Test G robot 3 maps the fault over robot
/// 2's rest station (node 16) first on these seeds, so robot 2 never enters it: no Recovery
/// Mode, one crossing instead of two, and robot 2 still ends its mission.
#[test]
fn moving_every_rest_out_of_a_known_fault_spares_test_g_its_recovery() {
    let (mut mission, map) = mission("missions/test-g.toml");
    let faults = load_faults(mission.faults_path.as_deref().unwrap(), &map).unwrap();
    for (move_rests, recoveries) in [(MoveRests::Exiting, 1), (MoveRests::All, 0)] {
        mission.supervisor.move_rests = move_rests;
        for seed in 2..=4 {
            let (world, s) = run_with(&mission, &map, &faults, seed);
            let what = format!("{move_rests:?} seed {seed}: {s:?}");
            assert_eq!((s.collisions, s.deadlocks), (0, 0), "{what}");
            assert_eq!(s.tasks_completed, 1.0, "{what}");
            assert_eq!(s.silent_at_end, 0, "{what}");
            assert_eq!(s.recovery_activations, recoveries, "{what}");
            let robot_2_rest = world.central().robots()[1].node;
            let rest_16 = map.index_of(NodeId(16)).unwrap();
            assert_ne!(robot_2_rest, rest_16, "{what}: robot 2 ends off node 16");
        }
    }
}

/// Beyond the thesis (issue: a robot that starts its mission inside a fault): robot 1 of Test
/// A starts on station 8 inside a persistent zone, so the central never hears it and it never
/// gets a command list. When its timer runs out, Recovery Mode sends it to the nearest station
/// where it can be heard, the robot plans that same path by itself, and once heard it goes on
/// with its whole mission.
#[test]
fn a_robot_silent_from_the_start_is_brought_out_and_finishes_its_mission() {
    let (mission, map) = mission("missions/test-a.toml");
    let start = mission.robots[0].start;
    let faults = FaultSet {
        zones: vec![FaultZone {
            name: "dead start station".into(),
            kind: ZoneKind::Persistent,
            area: ZoneArea::Nodes(vec![start]),
            activity: Activity::Always,
        }],
        packets: PacketFaults::default(),
        central_restarts: Vec::new(),
        heal_at_s: None,
    };
    for seed in 1..=3 {
        let (_, s) = run_with(&mission, &map, &faults, seed);
        let what = format!("seed {seed}: {s:?}");
        assert_eq!((s.collisions, s.deadlocks), (0, 0), "{what}");
        assert!(s.recovery_activations >= 1, "{what}");
        assert!(s.robot_recoveries >= 1, "{what}");
        assert_eq!(s.recovery_mismatches, 0, "{what}");
        assert_eq!(s.silent_at_end, 0, "{what}");
        assert_eq!(s.tasks_completed, 1.0, "{what}");
        assert!(s.finished, "{what}");
    }
}

/// A robot silent from the start never had a list of the central's: Recovery Mode sends it to
/// the nearest free station (2, dead too), and the next activation must start where that path
/// ended, on both sides (thesis 5.1), not where the central last saw it (nowhere: its start).
#[test]
fn a_robot_silent_from_the_start_recovers_again_from_where_its_path_ended() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mission_text = r#"
        name = "silent from the start"
        map = "../maps/shopfloor.xml"
        [[robots]]
        id = 1
        start = 5
        heading_deg = 180
        rest = 5
        [[robots]]
        id = 2
        start = 7
        heading_deg = 0
        workstations = [9]
        rest = 7
    "#;
    // Stations 5 (node 18) and 2 (node 12) are both dead.
    let faults_text = r#"
        [[zones]]
        name = "stations 5 and 2"
        kind = "persistent"
        nodes = [18, 12, 11]
    "#;
    let (mission, map) = inline_mission(root, mission_text);
    let faults = parse_faults(faults_text, Path::new("inline-faults.toml"), &map).unwrap();
    for seed in 1..=3 {
        let config = WorldConfig {
            faults: Some(faults.clone()),
            ..WorldConfig::new(&mission, &map, seed)
        };
        let (s, _, _) = run(&mission, &map, config);
        let what = format!("seed {seed}: {s:?}");
        assert!(s.recovery_activations >= 2, "{what}");
        assert_eq!(s.recovery_mismatches, 0, "{what}");
        assert!(s.finished && s.tasks_completed == 1.0, "{what}");
        assert_eq!(
            (s.collisions, s.deadlocks, s.silent_at_end),
            (0, 0, 0),
            "{what}"
        );
    }
}

/// Test G over 100 seeds. Before the central held a move until the node ahead was clear
/// (`central::NODE_CLEAR_M`), seeds 6, 53, 73, 75 and 86 collided: a robot entered a node one
/// step after another left it while that one ran a step late, the desync condition 2 allows.
#[test]
fn test_g_is_safe_over_a_hundred_seeds() {
    let (mission, map) = mission("missions/test-g.toml");
    let faults = load_faults(mission.faults_path.as_deref().unwrap(), &map).unwrap();
    let colliding: Vec<u64> = (1..=100)
        .filter(|&seed| run_with(&mission, &map, &faults, seed).1.collisions > 0)
        .collect();
    assert_eq!(colliding, Vec::<u64>::new());
}

/// Seeded fault-safety case 88, distilled: robot 2 rests on station 7 (node 23) when a zone
/// over nodes 23 and 22 switches on. With no steps left it gets Recovery Mode at once, to the
/// nearest free station by 23-22-15-16, and plans the same path itself a second later. Then the
/// zone blinks off for 30 ms and one list gets through: the central's copy of the path, which it
/// has not advanced since it has not localised the robot. Taken as a fresh list, it pulled the
/// robot back to node 23 and restarted its timers there, so it stayed in the zone while the
/// central counted on it at node 16 and, still silent, sent it on to another station (in case
/// 88 one robot 1 rested on).
#[test]
fn a_blink_of_the_zone_does_not_pull_a_recovering_robot_back_into_it() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mission_text = r#"
        name = "fault-safety case 88, distilled"
        map = "../maps/shopfloor.xml"
        [[robots]]
        id = 1
        start = 8
        heading_deg = -90
        rest = 4
        [[robots]]
        id = 2
        start = 3
        heading_deg = 0
        rest = 7
    "#;
    let (mission, map) = inline_mission(root, mission_text);
    // On at 40 s, with robot 2 long at rest; the blink comes as it drives from 23 to 22, between
    // two camera frames (every 170 ms), so only a list gets through: the central does not
    // localise the robot.
    for blink_s in [56.8, 58.0, 59.2] {
        let faults_text = format!(
            "[[zones]]\nname = \"rest of robot 2\"\nkind = \"sporadic\"\nnodes = [23, 22]\n\
             windows = [[40.0, {blink_s}], [{}, 150.0]]\n",
            blink_s + 0.03
        );
        let faults = parse_faults(&faults_text, Path::new("inline-faults.toml"), &map).unwrap();
        let config = WorldConfig {
            faults: Some(faults),
            ..WorldConfig::new(&mission, &map, 88)
        };
        let mut world = World::new(map.clone(), &mission, config).unwrap();
        let s = world.run();
        let (_, pose) = world.poses().nth(1).unwrap();
        let rests_on = map.id(map.nearest_node(pose.position())).0;
        let what = format!("blink at {blink_s} s: {s:?}, robot 2 rests on node {rests_on}");
        // It reached the station of the first activation, so none other was needed.
        assert_eq!((s.recovery_activations, rests_on), (1, 16), "{what}");
        assert!(
            s.robot_recoveries == 1 && s.recovery_mismatches == 0,
            "{what}"
        );
        assert!(s.finished && s.tasks_completed == 1.0, "{what}");
        assert_eq!(
            (s.collisions, s.deadlocks, s.silent_at_end),
            (0, 0, 0),
            "{what}"
        );
    }
}

/// Seeded fault-safety case 58: robot 4 is silent in a fault for longer than the deadlock rule's
/// 12 steps while the others wait at rest. Its steps are seen only once it is heard again, but
/// the central has it on its schedule (its last list, then its Recovery Mode path) all along:
/// that is no deadlock.
#[test]
fn a_robot_silent_on_its_schedule_is_no_deadlock() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mission_text = r#"
        name = "fault-safety case 58"
        map = "../maps/shopfloor.xml"
        [[robots]]
        id = 1
        start = 3
        heading_deg = -90
        rest = 7
        [[robots]]
        id = 2
        start = 6
        heading_deg = 90
        rest = 4
        [[robots]]
        id = 3
        start = 10
        heading_deg = 180
        rest = 6
        [[robots]]
        id = 4
        start = 2
        heading_deg = 90
        workstations = [3, 3]
        rest = 9
    "#;
    let faults_text = r#"
        [[zones]]
        name = "zone 0"
        kind = "persistent"
        nodes = [15]

        [[zones]]
        name = "zone 1"
        kind = "persistent"
        nodes = [5, 29]
    "#;
    let (mission, map) = inline_mission(root, mission_text);
    let faults = parse_faults(faults_text, Path::new("inline-faults.toml"), &map).unwrap();
    let config = WorldConfig {
        faults: Some(faults),
        ..WorldConfig::new(&mission, &map, 58)
    };
    let (s, _, _) = run(&mission, &map, config);
    assert!(s.recovery_activations >= 1, "{s:?}");
    assert!(s.finished && s.tasks_completed == 1.0, "{s:?}");
    assert_eq!(
        (
            s.collisions,
            s.deadlocks,
            s.silent_at_end,
            s.recovery_mismatches
        ),
        (0, 0, 0, 0),
        "{s:?}"
    );
}

/// Recovery Mode sends robot 2, silent at rest, to a station at once; the zone goes off before
/// the robot's own timer runs out, so the robot follows the central's list there instead of
/// planning the path itself. That prediction is closed when the central hears the robot: the
/// path the robot plans by itself at its next silence is compared with the next prediction,
/// not with the one it never needed to plan.
#[test]
fn a_prediction_closes_when_the_robot_is_heard_again() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mission_text = r#"
        name = "recovered online, then by itself"
        map = "../maps/shopfloor.xml"
        [[robots]]
        id = 1
        start = 8
        heading_deg = -90
        rest = 4
        [[robots]]
        id = 2
        start = 3
        heading_deg = 0
        rest = 7
    "#;
    // Robot 2's rest (node 23) goes dead for 1.2 s (longer than a loss takes to be sure,
    // `FALSE_LOSS_WITHIN_S`, shorter than the robot's own timer), the station it is sent to
    // (node 16, its start) from 55 s on, as it drives there.
    let faults_text = r#"
        [[zones]]
        name = "a blink on the rest"
        kind = "sporadic"
        nodes = [23]
        windows = [[40.0, 41.2]]

        [[zones]]
        name = "the recovery station"
        kind = "sporadic"
        nodes = [16]
        windows = [[55.0, 400.0]]
    "#;
    let (mission, map) = inline_mission(root, mission_text);
    let faults = parse_faults(faults_text, Path::new("inline-faults.toml"), &map).unwrap();
    let config = WorldConfig {
        faults: Some(faults),
        ..WorldConfig::new(&mission, &map, 5)
    };
    let (s, _, _) = run(&mission, &map, config);
    assert!(
        s.recovery_activations >= 2 && s.robot_recoveries >= 1,
        "{s:?}"
    );
    assert_eq!(s.recovery_mismatches, 0, "{s:?}");
    assert!(s.finished && s.tasks_completed == 1.0, "{s:?}");
}

/// The central killed mid-mission and resumed from its journal (written every second) as
/// `agv central` is after a crash: Test G still completes, with Recovery Mode, and no
/// collision; the restart is counted and changed the run (its robots went unheard and were
/// held until a fresh pose), from the first seconds to a 10 s outage past Recovery Mode.
#[test]
fn test_g_completes_through_central_restarts() {
    let (mission, map) = mission("missions/test-g.toml");
    let zones = load_faults(mission.faults_path.as_deref().unwrap(), &map).unwrap();
    for seed in 1..=3 {
        let (_, plain) = run_with(&mission, &map, &zones, seed);
        let restarted = FaultSet {
            central_restarts: vec![
                CentralRestart {
                    at_s: 0.5,
                    down_s: 1.0,
                },
                CentralRestart {
                    at_s: 45.0,
                    down_s: 3.0,
                },
                CentralRestart {
                    at_s: 120.0,
                    down_s: 10.0,
                },
            ],
            ..zones.clone()
        };
        let (world, s) = run_with(&mission, &map, &restarted, seed);
        let what = format!("seed {seed}: {s:?}");
        assert_eq!(world.central_restarts(), (3, &[][..]), "{what}");
        assert_eq!(s.outcome, Outcome::Complete, "{what}");
        assert_eq!(s.collisions, 0, "{what}");
        assert!(s.recovery_activations >= 1, "{what}");
        assert_eq!(s.recovery_mismatches, 0, "{what}");
        assert_ne!(s, plain, "the restarts changed the run");
    }
}
