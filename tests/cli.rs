//! The `agv` binary end to end: every thesis mission plans conflict-free as JSON, and every
//! broken map, mission and fault file in `maps/invalid/`, `missions/invalid/` and
//! `missions/faults/invalid/` exits 2 with the error its first line expects (file, line, field,
//! problem).

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn agv(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_agv"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("agv runs")
}

/// The keys of a JSON object (serde_json's `Value` sorts them; the set is what tools rely on).
fn keys_of(value: &Value) -> Vec<&str> {
    value
        .as_object()
        .expect("a JSON object")
        .keys()
        .map(String::as_str)
        .collect()
}

fn files(dir: &str, ext: &str) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    out.sort();
    out
}

#[test]
fn every_thesis_mission_plans_conflict_free() {
    let missions = files("missions", "toml");
    assert_eq!(missions.len(), 12, "one mission file per thesis test");
    for path in missions {
        let mission = path
            .strip_prefix(root())
            .unwrap()
            .to_str()
            .unwrap()
            .to_owned();
        let (resolved, map) = agv_supervisor::mission::load_mission(&path, None).unwrap();
        let out = agv(&["plan", "--mission", &mission, "--format", "json"]);
        assert!(
            out.status.success(),
            "{mission}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let plan: Value = serde_json::from_slice(&out.stdout)
            .unwrap_or_else(|e| panic!("{mission}: bad JSON: {e}"));
        assert_eq!(
            keys_of(&plan),
            ["makespan", "planner", "planning_us", "robots"],
            "{mission}"
        );
        assert_eq!(
            plan["planner"], "tea*",
            "{mission}: TEA* plans every thesis mission"
        );
        let robots = plan["robots"].as_array().unwrap();
        assert!(!robots.is_empty());
        let mut paths = Vec::new();
        assert_eq!(robots.len(), resolved.robots.len(), "{mission}");
        for (robot, task) in robots.iter().zip(&resolved.robots) {
            assert_eq!(keys_of(robot), ["id", "priority", "steps"], "{mission}");
            assert_eq!(robot["id"].as_u64(), Some(u64::from(task.id.0)));
            let steps = robot["steps"].as_array().unwrap();
            // The last step is at the robot's rest station.
            let rest = map.id(map.station_node(task.rest).unwrap()).0;
            assert_eq!(
                steps.last().unwrap()["node"].as_u64(),
                Some(u64::from(rest)),
                "{mission}: robot {}",
                task.id.0
            );
            for (k, step) in steps.iter().enumerate() {
                // serde_json's Value sorts keys; the set is what other tools rely on.
                assert_eq!(keys_of(step), ["action", "heading", "k", "node", "x", "y"]);
                assert_eq!(step["k"].as_u64(), Some(k as u64));
                assert!(step["heading"].as_u64().unwrap() < 8);
                let action = step["action"].as_str().unwrap();
                assert_eq!(
                    action == "start",
                    k == 0,
                    "{mission}: action {action} at k = {k}"
                );
                assert!(["start", "wait", "rotate", "move"].contains(&action));
            }
            paths.push(
                steps
                    .iter()
                    .map(|s| s["node"].as_u64().unwrap())
                    .collect::<Vec<_>>(),
            );
        }
        let makespan = plan["makespan"].as_u64().unwrap() as usize;
        assert_eq!(
            makespan + 1,
            paths.iter().map(Vec::len).max().unwrap(),
            "{mission}"
        );
        let at = |p: &Vec<u64>, k: usize| p[k.min(p.len() - 1)];
        for k in 0..=makespan + 1 {
            for (i, a) in paths.iter().enumerate() {
                for b in &paths[i + 1..] {
                    assert_ne!(
                        at(a, k),
                        at(b, k),
                        "{mission}: two robots on one node at k = {k}"
                    );
                    if k > 0 {
                        // 1-robust: no node taken one layer after another robot held it.
                        assert!(
                            at(a, k) != at(b, k - 1) && at(b, k) != at(a, k - 1),
                            "{mission}: two robots one step apart on one node at k = {k}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn text_plan_shows_steps_and_the_command_packet() {
    let out = agv(&["plan", "--mission", "missions/test-a.toml"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("   k  node      x      y   heading  action"),
        "{text}"
    );
    // Rows are aligned under the header: k, node, x, y, heading in degrees and as the
    // packet's compass D, action (station), in the console's words (n34, S8).
    assert!(
        text.contains("\n   0   n34  1.580  0.040   180° D6  start  (S8)\n"),
        "{text}"
    );
    let packets: Vec<&str> = text
        .lines()
        .filter(|l| l.starts_with("packet: N"))
        .collect();
    assert_eq!(packets.len(), 3, "{text}");
    for p in packets {
        assert!(p.ends_with("T0F") && p.contains("I1X"), "{p}");
    }
}

/// The expectation on a data file's first line: `<!-- expect: TEXT -->` or `# expect: TEXT`.
fn expectation(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let first = text.lines().next().unwrap();
    first
        .split("expect: ")
        .nth(1)
        .unwrap()
        .trim_end_matches("-->")
        .trim()
        .to_owned()
}

/// Runs `agv` on every fixture of `dir` (as `args(path)`) and checks exit code 2 and the error
/// the fixture's first line expects, after the fixture's own path.
fn assert_fixtures_fail(dir: &str, ext: &str, at_least: usize, args: impl Fn(&str) -> Vec<String>) {
    let fixtures = files(dir, ext);
    assert!(
        fixtures.len() >= at_least,
        "{dir}: {} fixtures",
        fixtures.len()
    );
    for fixture in fixtures {
        let rel = fixture
            .strip_prefix(root())
            .unwrap()
            .to_str()
            .unwrap()
            .to_owned();
        let argv = args(&rel);
        let out = agv(&argv.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(out.status.code(), Some(2), "{rel}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        let want = format!("{rel}{}", expectation(&fixture));
        assert!(
            stderr.contains(&want),
            "{rel}: expected {want:?} in {stderr:?}"
        );
    }
}

#[test]
fn broken_maps_exit_2_naming_file_and_line() {
    assert_fixtures_fail("maps/invalid", "xml", 17, |map| {
        ["plan", "--mission", "missions/test-a.toml", "--map", map]
            .map(String::from)
            .to_vec()
    });
}

#[test]
fn broken_missions_exit_2_naming_file_and_field() {
    assert_fixtures_fail("missions/invalid", "toml", 16, |mission| {
        ["plan", "--mission", mission].map(String::from).to_vec()
    });
}

#[test]
fn broken_fault_files_exit_2_naming_file_and_field() {
    assert_fixtures_fail("missions/faults/invalid", "toml", 23, |faults| {
        [
            "run",
            "--mission",
            "missions/test-g.toml",
            "--faults",
            faults,
        ]
        .map(String::from)
        .to_vec()
    });
}

#[test]
fn decompose_splits_long_links_and_writes_a_valid_map() {
    let dir = std::env::temp_dir().join(format!("agv-decompose-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let input = dir.join("long.xml");
    std::fs::write(
        &input,
        r#"<map name="long" width_m="1" height_m="1">
  <node id="1" x="0" y="0"/><node id="2" x="0.6" y="0"/><node id="3" x="0.6" y="0.25"/>
  <link from="1" to="2"/><link from="2" to="3"/><station id="1" node="3"/>
</map>"#,
    )
    .unwrap();
    let output = dir.join("out.xml");
    let out = agv(&[
        "map",
        "decompose",
        input.to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
        "--link",
        "0.15",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let check = agv(&["map", "check", output.to_str().unwrap()]);
    let summary = String::from_utf8(check.stdout).unwrap();
    // 0.6 m -> 4 links of 0.15 m; 0.25 m stays whole.
    assert!(
        summary.contains("6 nodes, 5 links (0.150-0.250 m), 1 stations"),
        "{summary}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Without the `vision` feature the localisation commands exist and say how to get them.
#[cfg(not(feature = "vision"))]
#[test]
fn vision_commands_name_the_feature_and_the_install_line_when_built_without_it() {
    for args in [
        &["calibrate", "--images", "."][..],
        &[
            "register-floor",
            "--calibration",
            "c.yaml",
            "--points",
            "p.toml",
        ][..],
        &["localise", "--images", ".", "--calibration", "c.yaml"][..],
    ] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_agv"))
            .args(args)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains("--features vision"), "{stderr}");
        assert!(stderr.contains("libopencv-contrib-dev"), "{stderr}");
    }
}

/// `agv map import --scen --mission`: a Moving AI grid and scenario become a map with stations
/// on the agents' goal cells and a mission of its first agents, lifelong with `--lifelong-s`,
/// which the simulated fleet runs through its shift, the same for the same seed.
#[test]
fn a_moving_ai_scenario_becomes_a_lifelong_mission_the_fleet_runs() {
    let dir = std::env::temp_dir().join(format!("agv-scen-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (map, mission) = (dir.join("aisles.xml"), dir.join("aisles.toml"));
    let import = |extra: &[&str]| {
        let mut args = vec![
            "map",
            "import",
            "tests/fixtures/aisles.map",
            "--cell-m",
            "0.2",
            "-o",
            map.to_str().unwrap(),
            "--scen",
            "tests/fixtures/aisles.scen",
        ];
        args.extend_from_slice(extra);
        agv(&args)
    };
    let mission_arg = mission.to_str().unwrap();
    let out = import(&[
        "--robots",
        "4",
        "--stations",
        "6",
        "--mission",
        mission_arg,
        "--lifelong-s",
        "900",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(said.contains("59 nodes, 66 links, 6 stations"), "{said}");
    let text = std::fs::read_to_string(&mission).unwrap();
    assert!(
        text.contains("map = \"aisles.xml\"") && text.contains("duration_s = 900.0"),
        "{text}"
    );
    // Agent 3 starts on cell (0, 6): node 6 x 13 + 0 + 1.
    assert!(
        text.contains("id = 3\nstart_node = 79\nheading_deg = 0\nrest = 3\n"),
        "{text}"
    );

    let run = || {
        let out = agv(&[
            "run",
            "--mission",
            mission_arg,
            "--seed",
            "4",
            "--format",
            "json",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let mut report: Value = serde_json::from_slice(&out.stdout).unwrap();
        report["runs"][0].take()
    };
    let first = run();
    assert_eq!(first["outcome"], "complete");
    assert_eq!(first["collisions"], 0);
    assert_eq!(first["exec_time_s"], 900.0);
    let shift = &first["lifelong"];
    let tasks = shift["tasks_done"].as_u64().unwrap();
    // Four first tasks, then new ones all shift long: a task is a few links on this floor.
    assert!(tasks >= 20, "{shift}");
    assert_eq!(
        shift["tasks_per_hour"].as_f64().unwrap(),
        tasks as f64 * 4.0
    );
    assert!(shift["replans"].as_u64().unwrap() >= tasks - 4, "{shift}");
    // The same seed, the same shift (but for the wall-clock replan times).
    let strip = |mut run: Value| {
        run.as_object_mut().unwrap().remove("replan_us_max");
        for key in ["replan_ms_p50", "replan_ms_p95", "replan_ms_max"] {
            run["lifelong"].as_object_mut().unwrap().remove(key);
        }
        run
    };
    assert_eq!(strip(first), strip(run()));

    // Fewer stations than robots, and a goal cell on a wall, are refused with the reason.
    let few = import(&["--robots", "4", "--stations", "3"]);
    assert_eq!(few.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&few.stderr).contains("--stations: expected --robots (4)"));
    let walled = import(&[]);
    assert_eq!(walled.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&walled.stderr)
            .contains("station 7: cell (1, 1) is not a free cell of the grid's largest part"),
        "{}",
        String::from_utf8_lossy(&walled.stderr)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
