//! Cases `agv soak` found, kept as regression tests: each is drawn again from its number (on
//! the shop floor, with `SOAK_SALT`, up to 8 robots, as `agv soak --seed N --missions 1`) and
//! must pass every check of the campaign: no contact at any tick, every robot done and heard,
//! every recovery path one the central predicted or held for the robot.

use agv_supervisor::map::read_map;
use agv_supervisor::sim::Outcome;
use agv_supervisor::soak::{
    add_central_restarts, draw_case, draw_soak_case, run_case, FailureKind, Verdict,
    DEFAULT_GENERATED_SHARE, DEFAULT_RESTART_SHARE, SOAK_SALT,
};
use std::path::Path;

fn verdict(number: u64) -> Verdict {
    verdict_with_restarts(number, 0.0)
}

/// The case as `agv soak` runs it with `--restarts share` (0: none).
fn verdict_with_restarts(number: u64, share: f64) -> Verdict {
    let map_file = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/shopfloor.xml");
    let map = read_map(&map_file).unwrap();
    let mut case = draw_case(&map, &map_file, number, 8, SOAK_SALT).expect("the case has a plan");
    add_central_restarts(&mut case, SOAK_SALT, share);
    run_case(&case, &map).unwrap()
}

fn case_passes(number: u64) {
    let verdict = verdict(number);
    assert!(
        verdict.passed(),
        "soak case {number}: {:?} (replay: agv soak --seed {number} --missions 1)",
        verdict.problems
    );
}

/// As `case_passes`, for the case as `agv soak` draws it by default, with its central restarts.
fn case_passes_with_its_restarts(number: u64) {
    let verdict = verdict_with_restarts(number, DEFAULT_RESTART_SHARE);
    assert!(
        verdict.passed(),
        "soak case {number}: {:?} (replay: agv soak --seed {number} --missions 1 --restarts {DEFAULT_RESTART_SHARE})",
        verdict.problems
    );
}

/// For a case whose liveness is still an open failure: no two bodies ever touch, and the run is
/// not judged a collision.
fn case_never_collides(number: u64) {
    let verdict = verdict(number);
    assert_eq!(
        verdict.first_contact_s, None,
        "soak case {number}: {:?} (replay: agv soak --seed {number} --missions 1)",
        verdict.problems
    );
    assert_ne!(verdict.summary.outcome, Outcome::Collision);
}

/// A robot never heard goes into Recovery Mode; a connected robot cut off on a locked node kept
/// the plan made with the silent robot's first list, and met the recovery path on node 29.
/// Its liveness is open again (a robot is stranded in a persistent zone at the end) since the
/// way out from a locked node is chosen nearest the robot's body (case 5746).
#[test]
fn case_91_a_kept_plan_gives_way_to_a_recovery_path() {
    case_never_collides(91);
}

/// A robot heard again drove on across the node a second silent robot was arriving at: a move
/// begun toward a silent robot's way is turned back while the robot still belongs to the node
/// it left.
#[test]
fn case_5111_a_move_begun_into_a_silent_robots_way_turns_back() {
    case_passes(5111);
}

/// A robot stopped between two nodes was sent off its locked node across that node, toward a
/// silent robot's next node, rather than on to the free node it was driving to.
#[test]
fn case_5746_a_robot_between_nodes_leaves_by_the_nearer_free_end() {
    case_passes(5746);
}

/// A robot sent off its rest station (locked by a recovery path) while already driving away
/// was turned back to arrive at the station first, onto the recovery path.
#[test]
fn case_8018_a_robot_sent_off_its_goal_is_not_turned_back_to_it() {
    case_passes(8018);
}

/// A robot held before a move past a body standing diagonally 12 cm off the link crept on at
/// every release (its pose drifted past the arrival tolerance) and clipped it.
#[test]
fn case_9335_a_held_move_stays_held_past_a_body_beside_the_link() {
    case_never_collides(9335);
}

/// A robot in Recovery Mode was heard again for half a second and lost again: it drove on along
/// its recovery path, whose nodes the central held but did not keep a connected robot short of
/// (only the new list's were), and that robot drove its kept plan onto node 16 as it got there.
#[test]
fn case_20530_a_robot_lost_again_in_recovery_keeps_its_path_held() {
    case_passes(20530);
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

/// A robot unheard for a moment (one lost frame) had only its node locked: the replan sent
/// another robot onto the next node of the list it was still driving.
#[test]
fn case_480_a_robot_unheard_for_a_moment_keeps_its_path_locked() {
    case_passes(480);
}

/// Back from a silence 5 cm off its line, a robot arced to its node and swung its tail into a
/// neighbour resting 3 cm off the next node; it now turns on the spot first. (Its recovery
/// paths still differ from the central's prediction: that failure is open.)
#[test]
fn case_437_a_robot_back_off_its_line_turns_before_it_drives() {
    case_never_collides(437);
}

/// A robot left 10 cm off its node, 12.5 cm from a link, was clipped by a robot driving that
/// link; the move now waits for a body beside the link ahead. (The two then hold each other:
/// that deadlock is open.)
#[test]
fn case_747_a_move_waits_for_a_body_beside_the_link() {
    case_never_collides(747);
}

/// A robot silent in a persistent zone could never be heard again, and the run ended stranded
/// at 1690 s. The campaign's zones now heal at 600 s (`heal_at_s`): the robot is heard, and the
/// fleet, which waited the fault out without a deadlock being called, completes.
#[test]
fn case_780_a_fleet_completes_once_its_faults_heal() {
    case_passes(780);
}

/// A replan parked a robot on its node while it was halfway through a turn; its empty list
/// stopped it at 23 degrees, and when it went silent its own Recovery Mode started from that
/// pose's nearest heading (45 degrees) while the central predicted the planned one (0). A plan
/// run out now sends its last step, so the robot is held on the planned heading.
#[test]
fn case_976_a_robot_parked_mid_turn_is_held_on_its_planned_heading() {
    case_passes(976);
}

/// A robot at rest, still finishing its approach after a replan had planned it from the
/// heading nearest its pose, went silent: its Recovery Mode started from where the approach
/// was taking it, the central's prediction from the replan's heading. At rest the robot is
/// now held on the last step of its plan too.
#[test]
fn case_341_a_robot_at_rest_is_held_on_its_plans_last_step() {
    case_passes(341);
}

/// A robot silent from the start in a persistent zone was sent to one station after another,
/// each put in front of its mission, so once heard it had nine stations to visit, one the
/// rest of a robot done there for good, and every replan failed. A new station now replaces
/// the one before, and the robot drops it once heard.
#[test]
fn case_5343_a_robot_never_heard_keeps_one_retreat_station() {
    case_passes(5343);
}

/// A plan cut short behind a robot already past the middle of its link held it on the plan's
/// last step, the node it had left: it drove back into a silent robot arriving there. A robot
/// that has left the node now stops where it is.
#[test]
fn case_8111_a_robot_past_the_middle_of_its_link_is_not_sent_back() {
    case_passes(8111);
}

/// Robot 2, on the link from node 12 to 18, made no step from 31 s on while robot 4, 20 cm
/// away by node 42, was planned across its way; the Planning Supervision replanned every few
/// seconds to the same plan until the time limit. The progress watchdog now keeps robot 4 on a
/// node clear of robot 2 for 3 step times once robot 2 has been stuck for 30 s, and the fleet
/// completes.
#[test]
fn case_5127_the_watchdog_sends_a_waiting_robot_aside() {
    case_passes(5127);
}

/// With its central restarts, the one collision of `agv soak --missions 10000 --seed 1` until
/// this release: a robot stopped 11 cm past a node was sent off it back across the node as a
/// robot in Recovery Mode drove onto it. Since plans that run out hold robots on their last
/// step the run takes another course and completes; the way off a locked node is unchanged,
/// so this stands guard rather than proof of a fix.
#[test]
fn case_1123_completes_with_its_central_restarts() {
    case_passes_with_its_restarts(1123);
}

/// The central was down from 49.7 s to 53.5 s while robot 7 sat silent at the end of its
/// list; the robot planned its retreat at 50.2 s, and the central resumed from its journal
/// predicted the same path at once. A path planned while the central is down is compared with
/// what the central predicts on its return, not counted as never predicted.
#[test]
fn case_12139_a_retreat_planned_while_the_central_is_down_is_predicted_on_its_return() {
    case_passes_with_its_restarts(12139);
}

/// Robot 1 went silent while the central was down (132.9 s to 136.5 s). Held since the
/// restart, it counted as lost at 137.0 s, and that loss restarted its Recovery Mode timer
/// (142.6 s), though the robot's own had run since the central went down (140.0 s): the
/// central now keeps the earlier deadline the journal's moment gave.
#[test]
fn case_12408_a_robot_held_since_a_restart_keeps_its_recovery_deadline() {
    case_passes_with_its_restarts(12408);
}

/// The central heard robot 2 long enough to forget the stations it had tried, the robot did
/// not hear the central long enough to forget them, and went on to the next station when lost
/// again: the central foresees a retreat from either list (`Recovery::tried_alt`).
#[test]
fn case_12168_a_retreat_is_foreseen_from_the_stations_the_robot_may_still_count() {
    case_passes(12168);
}

/// As case 12168, for a robot lost again 26 s into the run.
#[test]
fn case_12624_a_retreat_is_foreseen_from_the_stations_the_robot_may_still_count() {
    case_passes(12624);
}

/// The journal was up to a second older than the outage at 58.2 s, and robot 2 finished a
/// step in between: its own Recovery Mode timer counted one step fewer than the journal's and
/// ran out 3 s before the resumed central's. The central's now counts one step less.
#[test]
fn case_14120_a_resumed_central_times_a_held_robot_one_step_short() {
    case_passes_with_its_restarts(14120);
}

/// Robot 3 was heard at once and entered a zone 0.2 s into the run, before any list reached
/// it; lost, it planned its retreat from where it stood, which the central, taking its first
/// list for received, never foresaw (`RobotTrack::driven`).
#[test]
fn case_14472_a_robot_lost_before_any_list_reached_it_is_foreseen() {
    case_passes(14472);
}

/// Robots 3 and 4 stopped 3 cm short of nodes 26 and 27 (15.6 cm apart), each on the side of
/// the other, and turned there: each body sat inside the circle the other sweeps, and the
/// scanners held both turns for good. A held turn now settles onto its node first
/// (`MotionState::Settle`).
#[test]
fn case_12051_robots_held_turning_on_neighbouring_nodes_settle_onto_them() {
    case_passes_with_its_restarts(12051);
}

/// As case 12051 from the start of the run: robots 2 and 8, silent in a zone from 0 s, each
/// retreated toward the other's node and were held 12 cm apart, then turned there.
#[test]
fn case_12542_robots_held_turning_off_their_nodes_settle_onto_them() {
    case_passes_with_its_restarts(12542);
}

/// Robot 6, braking after its scanner held it, brought a corner into the lane of robot 1,
/// which was driving past it, and they touched: the field of a driving robot now reaches past
/// its sides by `ScannerParams::side_margin_m`.
#[test]
fn case_17873_a_corner_braking_into_the_lane_is_seen_from_the_side() {
    let verdict = verdict_with_restarts(17873, DEFAULT_RESTART_SHARE);
    assert_eq!(verdict.first_contact_s, None, "{:?}", verdict.problems);
    assert!(verdict.passed(), "{:?}", verdict.problems);
}

/// Robot 3, silent, was sent its Recovery Mode path at 66.4 s and a replan while heard for
/// 30 ms at 67.5 s; neither reached it, and lost again it planned its retreat from the end of
/// the list it held since 60.3 s, which the central, taking the 30 ms for a link, never
/// foresaw. Every plan replaced since the link was last trusted is now foreseen
/// (`RobotTrack::trusted_s`, `lists_maybe_held`).
#[test]
fn case_17099_a_robot_heard_for_a_moment_may_still_hold_an_older_list() {
    case_passes_with_its_restarts(17099);
}

/// Robot 4 was heard again 2.4 s after the central sent it off to station 23, before its own
/// timer ran out: it never planned that retreat, and lost again it went to 23 from its new
/// rest, while the central, counting 23 as tried, foresaw other stations. Retreats are now
/// also foreseen without the last activation's station (`Recovery::maybe_untried`).
#[test]
fn case_18265_a_robot_heard_before_its_own_timer_ran_out_never_tried_that_station() {
    case_passes_with_its_restarts(18265);
}

/// Eight robots; once the zones healed at 21 s, prioritised TEA* found no plan in any order it
/// tried, every cycle, for the rest of the run (seven robots never completed a step). The
/// complete fallback (`plan::complete`) plans it.
#[test]
fn case_23636_a_fleet_tea_cannot_replan_gets_a_plan_from_the_complete_fallback() {
    case_passes_with_its_restarts(23636);
}

/// Robot 3's goals were walled off by robots resting on the way, in every order TEA* tried:
/// robots at rest are static obstacles to it. The complete fallback sends them aside and back.
#[test]
fn case_22168_robots_at_rest_in_the_way_step_aside_and_back() {
    case_passes_with_its_restarts(22168);
}

/// Two robots stopped short of node 19 on two of its links were both placed on it, and every
/// replan failed ("both on node 19") until the time limit. The farther one now belongs to the
/// other end of its link while they share the node (`Central::separate_shared_nodes`).
#[test]
fn case_22514_two_robots_short_of_one_node_are_planned_apart() {
    case_passes_with_its_restarts(22514);
}

/// Replanned onto the node it had just left, robot 1 braked past the middle of the link, and
/// the central's next list was empty (the step done). Lost there, the robot planned its
/// recovery path from the node nearest its body, the central from where its plan ended: the
/// robot now plans from the last step of the last list that had steps.
#[test]
fn case_18613_a_recovery_path_starts_where_the_centrals_plan_ended() {
    case_passes_with_its_restarts(18613);
}

/// Robot 1 fell silent as the central released it from a hold (held where it stood until the
/// node ahead was clear): it held the one-step hold list, and planned its recovery path from
/// that node 5 s after its loss, where the central timed and predicted it from the end of the
/// plan it had just sent. A hold list the robot may hold is now foreseen too.
#[test]
fn case_24_a_robot_lost_as_its_hold_ends_has_its_path_foreseen() {
    case_passes_with_its_restarts(24);
}

/// Heard for a moment after its loss, robot 1 took the central's Recovery Mode path as a list
/// and fell silent again at once: its timer counted the list's 7 steps, the central's the
/// path's 8 (the start step too), and the robot planned its next shift 2.3 s before the
/// central predicted it. The central now foresees the next shift one step time before its
/// deadline.
#[test]
fn case_473_the_centrals_recovery_timer_runs_out_first() {
    case_passes_with_its_restarts(473);
}

/// A retreat the central did not predict, on nodes it held for the robot all the same: the case
/// passes, and the path still counts as one the central did not predict. (Case 4894 showed it
/// first: robot 8, held still by an empty list, planned its Recovery Mode from the end of its
/// last list with steps, the central from the node it held it on. Since the complete planner
/// schedules its plans, that case's plans differ and the central predicts the retreat; case
/// 2995 is the first of cases 1-4000 that shows it now.)
#[test]
fn case_2995_a_retreat_the_central_did_not_predict_but_holds_passes_and_is_counted() {
    let verdict = verdict_with_restarts(2995, DEFAULT_RESTART_SHARE);
    assert!(verdict.passed(), "soak case 2995: {:?}", verdict.problems);
    assert_eq!(verdict.summary.recovery_mismatches, 1);
    assert_eq!(verdict.summary.recovery_paths_unguarded, 0);
}

/// An open failure, kept so the check is seen to bite: a robot's retreat leaves the nodes the
/// central holds for it, so the campaign fails the case on that path, not on its outcome. (Case
/// 7233 showed it first; since the planner searches safe intervals its plans there differ and
/// the retreat no longer happens, while case 7169 fails this way with either planner.)
#[test]
fn case_7169_a_retreat_onto_nodes_the_central_does_not_hold_fails_the_campaign() {
    let verdict = verdict_with_restarts(7169, DEFAULT_RESTART_SHARE);
    assert_eq!(verdict.summary.outcome, Outcome::Complete);
    assert_eq!(verdict.summary.recovery_paths_unguarded, 1);
    assert_eq!(
        FailureKind::of(&verdict),
        Some(FailureKind::RecoveryUnguarded)
    );
}

/// Robot 6 sat silent at rest in a zone when the central went down (76.4 s to 81.4 s); its
/// own Recovery Mode timer ran out at 77.8 s and it planned its retreat, and the resumed
/// central heard it 30 ms before its first cycle, so it never predicted the path. A timer run
/// out before a pose is now acted on before the pose is taken.
#[test]
fn case_1599_a_retreat_due_before_a_pose_is_predicted_before_the_pose_is_taken() {
    case_passes_with_its_restarts(1599);
}

/// Robot 6 stood mid-link facing robot 1, resting on the next node and facing it: neither
/// could turn on the spot (each body in the other's circle) nor drive forward, for 3400 s. A
/// held turn toward a target not far behind the tail now backs toward it first.
#[test]
fn case_22936_a_held_turn_backs_off_a_robot_it_faces() {
    case_passes_with_its_restarts(22936);
}

/// Robot 6, heard again halfway between nodes 18 and 42, was sent back to node 18 and turned
/// round toward it mid-link, until its circle met robot 5 on node 42, which could then
/// neither turn nor settle onto its node: both stood still from 83 s to the end. A held turn
/// toward a target within a link's length now settles along its axis first, at any bearing.
#[test]
fn case_4_a_held_turn_mid_link_drives_its_circle_clear_first() {
    case_passes_with_its_restarts(4);
}

/// Robot 6 stood 9 cm from node 10 on the link to node 9, sent to node 9 and turning toward
/// it, its body in the way of robot 1 settling onto node 10 and robot 1 in its circle: a
/// livelock of replans from 600 s to the time limit, four robots unfinished. Held, it now
/// backs toward node 9 along its axis first.
#[test]
fn case_1396_a_held_turn_toward_the_farther_node_backs_toward_it_first() {
    case_passes_with_its_restarts(1396);
}

/// Eight robots, five of them to visit the same two workstations (nodes 16 and 23): from
/// 350 s every replan failed (TEA* found the goals walled off, the complete fallback ran out
/// of budget) and six robots stood to the end. A fleet with no plan through all its goals is
/// now planned to each robot's next goal, the first in priority taking a goal several share.
#[test]
fn case_479_a_crowd_with_no_plan_to_all_its_goals_goes_goal_by_goal() {
    case_passes_with_its_restarts(479);
}

/// Robot 6 stopped offline 6.8 cm from node 17, its new rest station: heard again, it held
/// still (a stopped robot approached again only beyond DIST_DA, 8 cm) while the central,
/// whose arrival radius is 4 cm, waited for it to arrive, from 121 s to the end. A stopped
/// robot now approaches again beyond `REAPPROACH_ABOVE_M` (3.5 cm).
#[test]
fn case_6805_a_robot_stopped_short_of_its_rest_approaches_it_again() {
    case_passes_with_its_restarts(6805);
}

/// After a central restart, two robots stood on node 41 (one out of Recovery Mode) and the
/// replans failed; one turned on the spot as the other drove up diagonally, and the turning
/// corner met it inside the circle it sweeps: a driving robot's scanner now also keeps out of
/// the circle of a robot turning on the spot (`sim::scanner::drive_into_turn`). Its liveness
/// is still open (a deadlock).
#[test]
fn case_30906_a_robot_does_not_drive_into_a_turning_robots_circle() {
    let verdict = verdict_with_restarts(30906, DEFAULT_RESTART_SHARE);
    assert_eq!(verdict.first_contact_s, None, "{:?}", verdict.problems);
    assert_ne!(verdict.summary.outcome, Outcome::Collision);
}

/// Two robots' scanners held each other by node 20 for good: one turning, the other driving
/// into its circle. The driving one now waits outside the circle, the turn ends, and Test G
/// seed 1787 completes (`tests/faults.rs` runs Test G's seeds 1-100; this is the campaign's).
#[test]
fn test_g_seed_1787_completes() {
    let mission_file = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/test-g.toml");
    let (mission, map) = agv_supervisor::mission::load_mission(&mission_file, None).unwrap();
    let faults =
        agv_supervisor::sim::load_faults(mission.faults_path.as_deref().unwrap(), &map).unwrap();
    let config = agv_supervisor::sim::WorldConfig {
        faults: Some(faults),
        ..agv_supervisor::sim::WorldConfig::new(&mission, &map, 1787)
    };
    let summary = agv_supervisor::sim::World::new(map, &mission, config)
        .unwrap()
        .run();
    assert_eq!(summary.outcome, Outcome::Complete, "{summary:?}");
}

/// The campaign as CI runs it: cases 1 to `AGV_SOAK_CASES` (300 unless set), on two threads,
/// as `agv soak` draws them (a fifth with central restarts, a quarter on generated floors).
/// Safety is the gate in any campaign: no two bodies touch in any case, and every restarted
/// central resumed from its journal. Liveness (no deadlock, timeout, robot stranded silent or
/// recovery path that differs) is a gate for the default 300 cases, which all pass since
/// 2026-12-18; a larger campaign still has open liveness failures (README, Known limits), so
/// there they are counted and printed only.
#[test]
fn the_campaign_is_safe_and_its_first_300_cases_finish() {
    let cases: u64 = std::env::var("AGV_SOAK_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300);
    let map_file = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/shopfloor.xml");
    let map = read_map(&map_file).unwrap();
    let numbers: Vec<u64> = (1..=cases).collect();
    let results: Vec<(u64, Option<Verdict>)> = std::thread::scope(|scope| {
        let halves: Vec<_> = numbers
            .chunks(numbers.len().div_ceil(2).max(1))
            .map(|chunk| {
                let (map, map_file) = (&map, &map_file);
                scope.spawn(move || {
                    chunk
                        .iter()
                        .map(|&n| {
                            let drawn = draw_soak_case(
                                map,
                                map_file,
                                n,
                                8,
                                SOAK_SALT,
                                DEFAULT_GENERATED_SHARE,
                            );
                            let verdict = drawn.map(|(mut case, generated)| {
                                add_central_restarts(&mut case, SOAK_SALT, DEFAULT_RESTART_SHARE);
                                let floor = generated.as_ref().map_or(map, |g| &g.map);
                                run_case(&case, floor).unwrap()
                            });
                            (n, verdict)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        halves.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    let ran: Vec<&(u64, Option<Verdict>)> = results.iter().filter(|(_, v)| v.is_some()).collect();
    let collided: Vec<u64> = ran
        .iter()
        .filter(|(_, v)| v.as_ref().is_some_and(|v| v.first_contact_s.is_some()))
        .map(|(n, _)| *n)
        .collect();
    let failed: Vec<u64> = ran
        .iter()
        .filter(|(_, v)| v.as_ref().is_some_and(|v| !v.passed()))
        .map(|(n, _)| *n)
        .collect();
    eprintln!(
        "soak cases 1-{cases}: {} ran, {} failed (cases {failed:?}), {} collided",
        ran.len(),
        failed.len(),
        collided.len()
    );
    let unresumed: Vec<&String> = ran
        .iter()
        .flat_map(|(_, v)| v.iter().flat_map(|v| &v.resume_failures))
        .collect();
    assert!(ran.len() as u64 * 10 >= cases * 9, "most cases have a plan");
    assert!(unresumed.is_empty(), "{unresumed:?}");
    assert!(
        collided.is_empty(),
        "soak cases {collided:?} collided (replay: agv soak --seed N --missions 1)"
    );
    if cases <= 300 {
        assert!(
            failed.is_empty(),
            "soak cases {failed:?} did not finish or recover as predicted (replay: agv soak --seed N --missions 1)"
        );
    }
}
