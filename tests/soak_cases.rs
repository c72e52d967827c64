//! Cases `agv soak` found, kept as regression tests: each is drawn again from its number (on
//! the shop floor, with `SOAK_SALT`, up to 8 robots, as `agv soak --seed N --missions 1`) and
//! must pass every check of the campaign: no contact at any tick, every robot done and heard,
//! every recovery path as the central predicted.

use agv_supervisor::map::read_map;
use agv_supervisor::soak::{draw_case, run_case, SOAK_SALT};
use std::path::Path;

fn case_passes(number: u64) {
    let map_file = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/shopfloor.xml");
    let map = read_map(&map_file).unwrap();
    let case = draw_case(&map, &map_file, number, 8, SOAK_SALT).expect("the case has a plan");
    let verdict = run_case(&case, &map).unwrap();
    assert!(
        verdict.passed(),
        "soak case {number}: {:?} (replay: agv soak --seed {number} --missions 1)",
        verdict.problems
    );
}

/// A robot never heard goes into Recovery Mode; a connected robot cut off on a locked node kept
/// the plan made with the silent robot's first list, and met the recovery path on node 29.
#[test]
fn case_91_a_kept_plan_gives_way_to_a_recovery_path() {
    case_passes(91);
}

/// A silent robot ran its list late; a connected robot's kept plan, made with that list, took
/// it onto a node of the list as the silent robot got there.
#[test]
fn case_474_a_kept_plan_waits_for_a_silent_robot_running_late() {
    case_passes(474);
}

/// A connected robot stood on a node of a silent robot's list: held there, the silent robot
/// would drive into it, so its kept plan takes it out of the way.
#[test]
fn case_31_a_robot_in_a_silent_robots_way_takes_its_way_out() {
    case_passes(31);
}
