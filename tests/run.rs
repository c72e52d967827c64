//! `agv run` end to end on the simulated fleet: the JSON report's layout, the safety figures of
//! a thesis mission, byte-for-byte determinism per seed, and fault zones in the report.

use serde_json::Value;
use std::path::Path;
use std::process::Command;

/// `agv run ARGS`: the JSON report. It exits 0 when every run completed and 3 when some did
/// not, and the report agrees.
fn agv_run(args: &[&str]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_agv"))
        .arg("run")
        .args(args)
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")))
        .output()
        .expect("agv runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let report: Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("JSON report ({e}): {stderr}"));
    let failed = report["summary"]["failed"].as_u64().expect("failed count");
    let expected = if failed == 0 { 0 } else { 3 };
    assert_eq!(out.status.code(), Some(expected), "{stderr}");
    report
}

/// The report without its wall-clock planning time, the one figure that is not a function of
/// the seed.
fn strip(mut v: Value) -> Value {
    for run in v["runs"].as_array_mut().unwrap() {
        run.as_object_mut().unwrap().remove("replan_us_max");
    }
    v["summary"]
        .as_object_mut()
        .unwrap()
        .remove("replan_us_max");
    v
}

/// The figures of a run and of the summary (sorted, as serde_json writes them).
/// `agv run ARGS --record FILE`: the report and the recorded events, one JSON value per line.
fn agv_run_recorded(args: &[&str]) -> (Value, Vec<Value>) {
    let path = std::env::temp_dir().join(format!(
        "agv-record-{}-{}.jsonl",
        std::process::id(),
        args.join("-").replace('/', "_")
    ));
    let report = agv_run(&[args, &["--record", path.to_str().unwrap()]].concat());
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    let events = text
        .lines()
        .map(|l| serde_json::from_str(l).expect("each line is JSON"))
        .collect();
    (report, events)
}

const KEYS: [&str; 15] = [
    "collisions",
    "deadlocks",
    "exec_time_s",
    "fault_crossings",
    "interventions",
    "interventions_communication",
    "interventions_planning",
    "outcome",
    "recovered_robots",
    "recovery_activations",
    "replan_us_max",
    "safety_stops",
    "seed",
    "stuck_robots",
    "tasks_completed",
];

/// A run's keys beyond the figures: the final fault map, node states and finish times.
const RUN_ONLY_KEYS: [&str; 4] = ["alarms", "faults", "node_states", "robot_done_s"];

#[test]
fn test_a_runs_safely_and_reports_every_key() {
    let report = agv_run(&[
        "--mission",
        "missions/test-a.toml",
        "--runs",
        "2",
        "--seed",
        "1",
        "--format",
        "json",
    ]);
    let runs = report["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    for run in runs {
        let keys: Vec<&str> = run
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .filter(|k| !RUN_ONLY_KEYS.contains(k))
            .collect();
        assert_eq!(keys, KEYS);
        // Test A has no faults: nothing is faulted, the floor it crossed is unfaulted.
        assert_eq!(run["faults"].as_array().map(Vec::len), Some(0), "{run}");
        let states = run["node_states"].as_object().unwrap();
        assert!(
            states.len() >= 10 && states.values().all(|s| s == "unfaulted"),
            "{run}"
        );
        assert_eq!(
            run["collisions"].as_u64(),
            Some(0),
            "counts are integers: {run}"
        );
        assert_eq!(run["deadlocks"].as_u64(), Some(0), "{run}");
        assert_eq!(run["outcome"], "complete", "{run}");
        assert_eq!(run["stuck_robots"].as_array().map(Vec::len), Some(0));
        assert_eq!(run["tasks_completed"].as_f64(), Some(1.0), "{run}");
        let minutes = run["exec_time_s"].as_f64().unwrap() / 60.0;
        // Thesis Table 4.3: Test A took about two minutes on the real floor.
        assert!((1.0..4.0).contains(&minutes), "{run}");
    }
    let summary = &report["summary"];
    assert_eq!(summary["runs"].as_u64(), Some(2));
    assert_eq!(summary["failed"].as_u64(), Some(0));
    assert_eq!(summary["outcomes"]["complete"].as_u64(), Some(2));
    let times: Vec<f64> = runs
        .iter()
        .map(|r| r["exec_time_s"].as_f64().unwrap())
        .collect();
    let spread = &summary["exec_time_s"];
    assert_eq!(
        spread["min"].as_f64(),
        times.iter().copied().reduce(f64::min)
    );
    assert_eq!(
        spread["max"].as_f64(),
        times.iter().copied().reduce(f64::max)
    );
    let mean = (times[0] + times[1]) / 2.0;
    assert!((spread["mean"].as_f64().unwrap() - mean).abs() < 1e-9);
    let sd = (times[0] - times[1]).abs() / 2.0;
    assert!(
        (spread["sd"].as_f64().unwrap() - sd).abs() < 1e-9,
        "{spread}"
    );
}

/// Every run's outcome agrees with what its robots did: `complete` exactly when every robot
/// finished, a failed run lists each unfinished robot, the summary lists the failed seeds, and
/// `agv run` exits 3 (checked in `agv_run`). Test G on seeds 170-179 includes seed 173, where
/// robot 2 stood on node 2 from 101 s on while the table said its tasks were all done.
#[test]
fn outcomes_agree_with_the_robots_and_failures_are_listed_by_seed() {
    let report = agv_run(&[
        "--mission",
        "missions/test-g.toml",
        "--runs",
        "10",
        "--seed",
        "170",
        "--format",
        "json",
    ]);
    let mut failed = Vec::new();
    for run in report["runs"].as_array().unwrap() {
        let unfinished: Vec<u64> = run["robot_done_s"]
            .as_object()
            .unwrap()
            .iter()
            .filter(|(_, t)| t.is_null())
            .map(|(id, _)| id.parse().unwrap())
            .collect();
        let named: Vec<u64> = run["stuck_robots"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["id"].as_u64().unwrap())
            .collect();
        if run["outcome"] == "complete" {
            assert!(unfinished.is_empty() && named.is_empty(), "{run}");
            assert_eq!(run["tasks_completed"].as_f64(), Some(1.0), "{run}");
        } else {
            failed.push(run["seed"].as_u64().unwrap());
            assert!(unfinished.iter().all(|r| named.contains(r)), "{run}");
            assert!(run["tasks_completed"].as_f64().unwrap() < 1.0, "{run}");
        }
    }
    let listed: Vec<u64> = report["summary"]["failed_seeds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_u64().unwrap())
        .collect();
    assert_eq!(listed, failed);
}

/// The table has a seed and an outcome per run and a failures line.
#[test]
fn the_table_names_seeds_outcomes_and_failures() {
    let out = Command::new(env!("CARGO_BIN_EXE_agv"))
        .args([
            "run",
            "--mission",
            "missions/test-a.toml",
            "--runs",
            "2",
            "--seed",
            "41",
        ])
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let table = String::from_utf8_lossy(&out.stdout);
    let rows: Vec<&str> = table.lines().collect();
    assert!(
        rows[1].contains("Seed") && rows[1].contains("Outcome"),
        "{table}"
    );
    assert!(
        rows[2].contains(" 41 ") && rows[2].ends_with("complete"),
        "{table}"
    );
    assert!(rows[3].contains(" 42 "), "{table}");
    assert_eq!(rows.last(), Some(&"failures: none of 2 runs"), "{table}");
}

#[test]
fn the_same_seed_gives_the_same_run() {
    let args = [
        "--mission",
        "missions/test-b.toml",
        "--seed",
        "7",
        "--format",
        "json",
    ];
    assert_eq!(strip(agv_run(&args)), strip(agv_run(&args)));
}

#[test]
fn record_writes_localisations_commands_and_plans_as_json_lines() {
    let (report, events) =
        agv_run_recorded(&["--mission", "missions/test-a.toml", "--format", "json"]);
    let mut counts = std::collections::BTreeMap::new();
    let mut last_t = 0.0;
    for event in &events {
        let t = event["t_s"].as_f64().expect("every event has a time");
        assert!(t >= last_t, "events in time order");
        last_t = t;
        *counts
            .entry(event["event"].as_str().unwrap().to_owned())
            .or_insert(0u32) += 1;
        if event["event"] == "replanned" && event["cause"]["kind"] == "planning" {
            let conditions = event["cause"]["conditions"].as_array().unwrap();
            assert!(!conditions.is_empty(), "{event}");
            for c in conditions {
                // Conditions 1 and 2 of thesis 4.1 name their robots as numbers.
                match c["condition"].as_u64() {
                    Some(1) => assert!(c["robot"].is_u64() && c["distance_m"].is_f64(), "{c}"),
                    Some(2) => assert!(c["ahead"].is_u64() && c["behind"].is_u64(), "{c}"),
                    Some(3) => assert!(c["node"].is_u64() && c["other"].is_u64(), "{c}"),
                    _ => panic!("critical mode fires conditions 1-3 only: {c}"),
                }
            }
        }
    }
    // One localisation per robot every 170 ms, one command list per robot every 80 ms.
    let exec_s = report["runs"][0]["exec_time_s"].as_f64().unwrap();
    assert!(f64::from(counts["localisation"]) >= 3.0 * (exec_s / 0.17).floor());
    assert!(f64::from(counts["command"]) >= 3.0 * (exec_s / 0.08).floor());
    let interventions = report["runs"][0]["interventions_planning"]
        .as_f64()
        .unwrap();
    assert_eq!(
        f64::from(counts["replanned"]),
        interventions + 1.0,
        "the initial plan and each intervention"
    );
    assert_eq!(counts["mission_done"], 3);
}

/// With the thesis's own TEA* (no step of slack between robots), Test H (without its induced
/// fault, i.e. Test H', so that only the planning supervision is at work) collides when nothing
/// supervises it and does not when the Planning Supervision does: the supervisor earns its place.
#[test]
fn the_planning_supervision_prevents_the_collisions_of_plain_tea_star() {
    let runs = |supervisor: &str| {
        let report = agv_run(&[
            "--mission",
            "missions/test-h-prime.toml",
            "--runs",
            "3",
            "--robustness",
            "0",
            "--supervisor",
            supervisor,
            // The plans and the supervisor alone, as on the thesis's robots.
            "--scanner",
            "off",
            "--format",
            "json",
        ]);
        report["runs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["collisions"].as_f64().unwrap())
            .collect::<Vec<_>>()
    };
    assert!(
        runs("off").iter().any(|&c| c > 0.0),
        "unsupervised plain TEA* should collide on Test H"
    );
    assert!(
        runs("critical").iter().all(|&c| c == 0.0),
        "supervised runs must not collide"
    );
}

/// `--speed` paces the run to wall time and changes nothing else: Test A (about 98 s of floor
/// time) at 400 times real time spends at least 0.24 s and reports the same figures.
#[test]
fn speed_paces_to_wall_time_without_changing_the_run() {
    let args = ["--mission", "missions/test-a.toml", "--format", "json"];
    let fast = agv_run(&args);
    let started = std::time::Instant::now();
    let paced = agv_run(&[&args[..], &["--speed", "400"]].concat());
    let wall_s = started.elapsed().as_secs_f64();
    let floor_s = fast["runs"][0]["exec_time_s"].as_f64().unwrap();
    assert!(
        wall_s >= floor_s / 400.0,
        "{wall_s} s for {floor_s} s at 400x"
    );
    assert_eq!(strip(fast), strip(paced));
}

/// Test G names its induced fault (Fig. 5.2): the report counts the crossings and `--record`
/// has one `zone_entered` line per crossing, naming the zone; `--faults` replaces the mission's
/// file, which changes the run.
#[test]
fn fault_zones_are_counted_and_recorded() {
    let (report, events) =
        agv_run_recorded(&["--mission", "missions/test-g.toml", "--format", "json"]);
    let crossings = report["runs"][0]["fault_crossings"].as_f64().unwrap();
    assert!(crossings >= 1.0, "{report}");
    let entered: Vec<&Value> = events
        .iter()
        .filter(|e| e["event"] == "zone_entered")
        .collect();
    assert_eq!(entered.len() as f64, crossings);
    for e in &entered {
        assert_eq!(e["zone"], "induced fault of Fig. 5.2", "{e}");
        assert!(e["robot"].is_u64() && e["zone_index"] == 0, "{e}");
    }
    // The Communication Supervision's steps are in the record too, with their nodes (ids).
    let seen = |name: &str| events.iter().filter(|e| e["event"] == name).count();
    assert!(seen("fault_detected") >= 1 && seen("fault_corrected") >= 1);
    assert!(seen("locks") >= 2, "a lock and an unlock");
    assert_eq!(
        seen("recovery") as f64,
        report["runs"][0]["recovery_activations"].as_f64().unwrap()
    );
    let detected = events
        .iter()
        .find(|e| e["event"] == "fault_detected")
        .unwrap();
    assert!(
        detected["nodes"].as_array().is_some_and(|n| !n.is_empty()),
        "{detected}"
    );
    let elsewhere = agv_run(&[
        "--mission",
        "missions/test-g.toml",
        "--faults",
        "missions/faults/fig-5-6.toml",
        "--format",
        "json",
    ]);
    assert_ne!(strip(elsewhere), strip(report));
}

/// `agv soak`: the same cases give the same report (but for its time), every failure names a
/// replay line, the replay fails the same way under `agv run` (exit 3), and the last line
/// counts what ran; a failed case makes the exit code 3. The first failure is shrunk: its
/// small case is written beside it and fails the same way.
#[test]
fn soak_reports_each_failure_with_a_line_that_replays_it() {
    let out_dir = std::env::temp_dir().join(format!("agv-soak-test-{}", std::process::id()));
    let soak = |shrink: &str| {
        let out = Command::new(env!("CARGO_BIN_EXE_agv"))
            .args(["soak", "--missions", "25", "--seed", "1", "--jobs", "2"])
            .args(["--shrink", shrink])
            .arg("--out")
            .arg(&out_dir)
            .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")))
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout).to_string();
        // The last line ends with the wall time it took.
        let without_time = text
            .rsplit_once(" in ")
            .map_or(text.clone(), |(a, _)| a.to_owned());
        (out.status.code(), text, without_time)
    };
    let (code, text, first) = soak("1");
    let (_, _, second) = soak("0");
    let without_shrunk = |report: &str| -> Vec<String> {
        let lines: Vec<&str> = report.lines().collect();
        lines
            .iter()
            .filter(|l| !l.trim_start().starts_with("shrunk") && !l.contains("replay shrunk:"))
            .map(|l| l.to_string())
            .collect()
    };
    assert_eq!(
        without_shrunk(&first),
        without_shrunk(&second),
        "the same cases, the same report"
    );
    // The first failure, shrunk: its replay names the small case's files, which hold no more
    // robots and zones than the original's and replay a failure too.
    if let Some(shrunk) = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("replay shrunk: agv "))
    {
        let args: Vec<&str> = shrunk.split_whitespace().collect();
        let count = |file: &str, table: &str| {
            std::fs::read_to_string(file)
                .unwrap()
                .matches(&format!("[[{table}]]"))
                .count()
        };
        let (mission, faults) = (args[2], args[4]);
        assert!(mission.ends_with("-min.toml") && faults.ends_with("-min-faults.toml"));
        let original = mission.replace("-min.toml", ".toml");
        let original_faults = faults.replace("-min-faults.toml", "-faults.toml");
        assert!(count(mission, "robots") <= count(&original, "robots"));
        assert!(count(faults, "zones") <= count(&original_faults, "zones"));
        assert_ne!(
            std::fs::read_to_string(mission).unwrap() + &std::fs::read_to_string(faults).unwrap(),
            std::fs::read_to_string(&original).unwrap()
                + &std::fs::read_to_string(&original_faults).unwrap(),
            "something was taken out"
        );
    }
    let last = text.lines().last().unwrap();
    let number_before = |word: &str| -> usize {
        let at = last
            .find(word)
            .unwrap_or_else(|| panic!("{word} in {last}"));
        last[..at]
            .split_whitespace()
            .last()
            .unwrap()
            .parse()
            .unwrap()
    };
    assert_eq!(
        number_before(" cases ran") + number_before(" skipped"),
        25,
        "{last}"
    );
    let replays: Vec<&str> = text
        .lines()
        .filter_map(|l| l.trim().strip_prefix("replay: agv "))
        .collect();
    let failed = text.lines().filter(|l| l.starts_with("case ")).count();
    assert!(last.contains(&format!(", {failed} failed")), "{text}");
    assert_eq!(code, Some(if failed == 0 { 0 } else { 3 }), "{text}");
    assert_eq!(replays.len(), failed, "{text}");
    // Each case line is followed by its replay line. `agv run` judges the outcome, not the
    // recovery paths, so the replay tried is the first of a case that did not complete.
    let lines: Vec<&str> = text.lines().collect();
    let outcome_failure = lines.windows(2).find_map(|pair| {
        let did_not_complete = pair[0].starts_with("case ")
            && ["stranded", "deadlock", "timeout", "collision"]
                .iter()
                .any(|word| pair[0].contains(word));
        did_not_complete
            .then(|| pair[1].trim().strip_prefix("replay: agv "))
            .flatten()
    });
    if let Some(replay) = outcome_failure {
        let args: Vec<&str> = replay.split_whitespace().collect();
        let out = Command::new(env!("CARGO_BIN_EXE_agv"))
            .args(&args)
            .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")))
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(3), "{replay} replays a failure");
    }
    let _ = std::fs::remove_dir_all(&out_dir);
}

/// The alarms a run raised are in its report and its record, in the console's words: Test G
/// maps two faults, each a robot lost.
#[test]
fn alarms_are_reported_and_recorded() {
    // Arguments of its own: the record's file name comes from them.
    let (report, events) = agv_run_recorded(&[
        "--mission",
        "missions/test-g.toml",
        "--seed",
        "1",
        "--format",
        "json",
    ]);
    let alarms = report["runs"][0]["alarms"].as_array().expect("alarms");
    assert!(!alarms.is_empty(), "{report}");
    for alarm in alarms {
        assert_eq!(alarm["kind"], "lost", "{alarm}");
        assert!(
            alarm["text"].as_str().unwrap().contains(" lost at n"),
            "{alarm}"
        );
    }
    let recorded: Vec<&Value> = events
        .iter()
        .filter(|e| e["event"] == "alarm_raised")
        .collect();
    assert_eq!(recorded.len(), alarms.len());
    assert_eq!(recorded[0]["number"], 1);
    // The record opens with its header: format, version, map and its hash.
    let header = &events[0];
    assert_eq!(header["event"], "header");
    assert_eq!(header["format"], "agv-record");
    assert_eq!(header["version"], 2);
    assert_eq!(header["map_name"], "shopfloor");
    assert_eq!(header["map_sha256"].as_str().map(str::len), Some(64));
}
