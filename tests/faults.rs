//! Fault injection on the simulated floor, through the library: the thesis's induced faults are
//! crossed, a dead floor silences the central, an empty fault set changes nothing, and faulted
//! runs replay per seed.

use agv_supervisor::map::{read_map, Map};
use agv_supervisor::mission::{load_mission, parse_mission, LockMode, Mission};
use agv_supervisor::sim::{
    load_faults, parse_faults, FaultSet, PacketFaults, RunSummary, World, WorldConfig, ZoneArea,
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
    let entries = zone_log.iter().filter(|l| l.contains(" in ")).count();
    assert_eq!(entries as u32, summary.fault_crossings, "{zone_log:?}");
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
    let file = parse_mission(mission_text, &root.join("missions/inline.toml")).unwrap();
    let map = read_map(&file.map_path).unwrap();
    let mission = file.resolve(&map).unwrap();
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
