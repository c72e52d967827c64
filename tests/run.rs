//! `agv run` end to end on the simulated fleet: the JSON report's layout, the safety figures of
//! a thesis mission, and byte-for-byte determinism per seed.

use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn agv_run(args: &[&str]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_agv"))
        .arg("run")
        .args(args)
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")))
        .output()
        .expect("agv runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON report")
}

const KEYS: [&str; 11] = [
    "collisions",
    "deadlocks",
    "exec_time_s",
    "fault_crossings",
    "interventions",
    "interventions_communication",
    "interventions_planning",
    "recovery_activations",
    "replan_us_max",
    "seed",
    "tasks_completed",
];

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
            .collect();
        assert_eq!(keys, KEYS);
        assert_eq!(run["collisions"].as_f64(), Some(0.0), "{run}");
        assert_eq!(run["deadlocks"].as_f64(), Some(0.0), "{run}");
        assert_eq!(run["tasks_completed"].as_f64(), Some(1.0), "{run}");
        let minutes = run["exec_time_s"].as_f64().unwrap() / 60.0;
        // Thesis Table 4.3: Test A took about two minutes on the real floor.
        assert!((1.0..4.0).contains(&minutes), "{run}");
    }
    assert_eq!(report["summary"]["runs"].as_u64(), Some(2));
}

#[test]
fn the_same_seed_gives_the_same_run() {
    let strip = |mut v: Value| {
        // Wall-clock planning time is the one figure that is not a function of the seed.
        for run in v["runs"].as_array_mut().unwrap() {
            run.as_object_mut().unwrap().remove("replan_us_max");
        }
        v["summary"]
            .as_object_mut()
            .unwrap()
            .remove("replan_us_max");
        v
    };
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
    let path = std::env::temp_dir().join(format!("agv-record-{}.jsonl", std::process::id()));
    let report = agv_run(&[
        "--mission",
        "missions/test-a.toml",
        "--format",
        "json",
        "--record",
        path.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    let mut counts = std::collections::BTreeMap::new();
    let mut last_t = 0.0;
    for line in text.lines() {
        let event: Value = serde_json::from_str(line).expect("each line is JSON");
        let t = event["t_s"].as_f64().expect("every event has a time");
        assert!(t >= last_t, "events in time order");
        last_t = t;
        *counts
            .entry(event["event"].as_str().unwrap().to_owned())
            .or_insert(0u32) += 1;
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

/// With the thesis's own TEA* (no step of slack between robots), Test H collides when nothing
/// supervises it and does not when the Planning Supervision does: the supervisor earns its place.
#[test]
fn the_planning_supervision_prevents_the_collisions_of_plain_tea_star() {
    let runs = |supervisor: &str| {
        let report = agv_run(&[
            "--mission",
            "missions/test-h.toml",
            "--runs",
            "3",
            "--robustness",
            "0",
            "--supervisor",
            supervisor,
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
