//! Unit tests of the command-list executor: the online target, the missed-cycle watch, the
//! offline timer (thesis 3.4.2-3.4.3), driving an ideal unicycle one 80 ms cycle at a time.

use super::*;
use crate::geometry::wrap_angle_rad;

/// Facing +X (D = 2, 0 rad).
fn east() -> Heading {
    Heading::new(2).unwrap()
}

fn step(index: u32, x_m: f64, y_m: f64) -> TargetStep {
    TargetStep {
        index,
        x_m,
        y_m,
        heading: east(),
    }
}

fn list(steps: &[TargetStep]) -> CommandList {
    CommandList {
        steps: steps.to_vec(),
        at_destination: false,
    }
}

/// A robot on the floor: its executor, its true pose, and the cycle count that gives the time.
struct Robot {
    controller: RobotController,
    pose: Pose,
    cycle: u32,
    params: ExecutorParams,
}

impl Robot {
    fn at(pose: Pose) -> Self {
        Self {
            controller: RobotController::new(),
            pose,
            cycle: 0,
            params: ExecutorParams::default(),
        }
    }

    /// The time of the next cycle, from the integer count so that slots compare exactly.
    fn now_s(&self) -> f64 {
        f64::from(self.cycle) * self.params.cycle_s
    }

    /// One cycle: optionally a list first, then the executor, then the unicycle moves for one
    /// cycle (x += v cos th dt, y -= v sin th dt with Y down, th += w dt).
    fn cycle(&mut self, received: Option<&CommandList>) -> ControlOutput {
        let now_s = self.now_s();
        if let Some(l) = received {
            self.controller.receive(l.clone(), now_s);
        }
        let out = self
            .controller
            .cycle(self.pose, now_s, &VelocityParams::default(), &self.params);
        let dt_s = self.params.cycle_s;
        self.pose.x_m += out.linear_mps * self.pose.theta_rad.cos() * dt_s;
        self.pose.y_m -= out.linear_mps * self.pose.theta_rad.sin() * dt_s;
        self.pose.theta_rad = wrap_angle_rad(self.pose.theta_rad + out.angular_radps * dt_s);
        self.cycle += 1;
        out
    }

    /// Hears `l` once at cycle 0, then nothing: Offline from cycle 4 on.
    fn silent_after(l: &CommandList, params: ExecutorParams) -> (Self, f64) {
        let mut robot = Self::at(Pose::new(0.0, 0.0, 0.0));
        robot.params = params;
        robot.cycle(Some(l));
        for _ in 0..params.offline_after_cycles {
            robot.cycle(None);
        }
        let LinkMode::Offline { since_s } = robot.controller.mode() else {
            panic!("still online: {:?}", robot.controller.mode());
        };
        (robot, since_s)
    }
}

fn zero_speeds(out: &ControlOutput) -> bool {
    out.linear_mps == 0.0 && out.angular_radps == 0.0
}

#[test]
fn online_follows_the_first_step_and_never_advances_alone() {
    let l = list(&[step(7, 0.2, 0.0), step(8, 0.4, 0.0)]);
    let mut robot = Robot::at(Pose::new(0.0, 0.0, 0.0));
    let mut stopped_at = None;
    // 20 s: four slots' worth, far past the time step 7 takes.
    for k in 0..250 {
        let out = robot.cycle(Some(&l));
        assert_eq!(out.mode, LinkMode::Online);
        assert_eq!(out.target_index, Some(7), "cycle {k}");
        if out.state == MotionState::Stop && stopped_at.is_none() {
            stopped_at = Some(k);
        }
    }
    assert!(stopped_at.is_some_and(|k| k < 100), "{stopped_at:?}");
    assert!((robot.pose.x_m - 0.2).abs() < 0.03, "{:?}", robot.pose);
}

#[test]
fn repeated_identical_lists_do_not_reset_the_motion_state() {
    let l = list(&[step(1, 0.4, 0.0)]);
    let mut robot = Robot::at(Pose::new(0.0, 0.0, 0.0));
    let out = robot.cycle(Some(&l));
    assert_eq!(out.state, MotionState::GoForward);
    // Knocked 0.2 rad off course: GoForward keeps driving and steers back, where a restart in
    // Rotate would stop to turn in place (MAX_ETF is 3 degrees).
    robot.pose.theta_rad = 0.2;
    let out = robot.cycle(Some(&l));
    assert_eq!(out.state, MotionState::GoForward);
    assert!(out.linear_mps > 0.0 && out.angular_radps < 0.0, "{out:?}");
    // Once stopped, a resend leaves it stopped even if the pose estimate moves (Fig. 3.9: Stop
    // changes only on a new target).
    let mut out = out;
    for _ in 0..200 {
        out = robot.cycle(Some(&l));
    }
    assert_eq!(out.state, MotionState::Stop);
    robot.pose.x_m -= 0.002;
    robot.pose.theta_rad += 0.3;
    let out = robot.cycle(Some(&l));
    assert_eq!(out.state, MotionState::Stop);
    assert!(zero_speeds(&out), "{out:?}");
}

#[test]
fn the_fourth_missed_cycle_goes_offline_at_its_own_time() {
    let l = list(&[step(1, 0.4, 0.0)]);
    let mut robot = Robot::at(Pose::new(0.0, 0.0, 0.0));
    assert_eq!(robot.cycle(Some(&l)).mode, LinkMode::Online);
    for missed in 1..=3 {
        let out = robot.cycle(None);
        assert_eq!(out.mode, LinkMode::Online, "missed {missed}");
        assert_eq!(robot.controller.missed_cycles(), missed);
    }
    let fourth_s = robot.now_s();
    let out = robot.cycle(None);
    assert_eq!(out.mode, LinkMode::Offline { since_s: fourth_s });
    assert_eq!(out.target_index, Some(1));
    // The handover keeps driving the same step: no restart in Rotate.
    assert_eq!(out.state, MotionState::GoForward);
    assert!((ExecutorParams::default().offline_after_s() - 0.32).abs() < 1e-12);
}

#[test]
fn a_list_between_missed_cycles_restarts_the_count() {
    let l = list(&[step(1, 0.4, 0.0)]);
    let mut robot = Robot::at(Pose::new(0.0, 0.0, 0.0));
    robot.cycle(Some(&l));
    for _ in 0..3 {
        robot.cycle(None);
    }
    robot.cycle(Some(&l));
    for _ in 0..3 {
        assert_eq!(robot.cycle(None).mode, LinkMode::Online);
    }
    assert!(matches!(robot.cycle(None).mode, LinkMode::Offline { .. }));
}

#[test]
fn offline_holds_a_finished_step_until_the_next_slot() {
    // Step 0 is 0.1 m ahead, about 2.5 s of driving; the slot of step 1 opens 5 s after
    // since_s.
    let l = list(&[step(3, 0.1, 0.0), step(4, 0.3, 0.0)]);
    let (mut robot, since_s) = Robot::silent_after(&l, ExecutorParams::default());
    let mut done_s = None;
    let mut held = None;
    while robot.now_s() < since_s + 5.0 {
        let now_s = robot.now_s();
        let out = robot.cycle(None);
        assert_eq!(out.target_index, Some(3), "at {now_s}");
        if out.state == MotionState::Stop {
            done_s.get_or_insert(now_s);
            assert!(zero_speeds(&out));
            assert_eq!(*held.get_or_insert(robot.pose), robot.pose);
        }
    }
    assert!(done_s.is_some_and(|t| t < since_s + 3.0), "{done_s:?}");
    let out = robot.cycle(None);
    assert_eq!(out.target_index, Some(4));
    assert_ne!(out.state, MotionState::Stop);
    assert!(out.linear_mps > 0.0, "{out:?}");
}

#[test]
fn offline_a_late_step_delays_the_next() {
    // 1 s slots, but step 0 takes about 2.5 s: step 1 starts when step 0 is done, not at its
    // slot.
    let params = ExecutorParams {
        step_time_s: 1.0,
        ..ExecutorParams::default()
    };
    let l = list(&[step(3, 0.1, 0.0), step(4, 0.3, 0.0)]);
    let (mut robot, since_s) = Robot::silent_after(&l, params);
    let mut stopped_on_3 = false;
    loop {
        let now_s = robot.now_s();
        let out = robot.cycle(None);
        if out.target_index == Some(4) {
            assert!(stopped_on_3 && now_s > since_s + 2.0, "at {now_s}");
            break;
        }
        assert!(now_s < since_s + 10.0, "step 1 never started");
        stopped_on_3 |= out.state == MotionState::Stop;
    }
}

#[test]
fn offline_a_wait_step_takes_its_whole_slot_and_the_last_step_holds() {
    // Plan: drive, wait in place (same pose), drive on.
    let l = list(&[step(1, 0.1, 0.0), step(2, 0.1, 0.0), step(3, 0.3, 0.0)]);
    let (mut robot, since_s) = Robot::silent_after(&l, ExecutorParams::default());
    while robot.now_s() < since_s + 5.0 {
        assert_eq!(robot.cycle(None).target_index, Some(1));
    }
    let waiting_at = robot.pose;
    while robot.now_s() < since_s + 10.0 {
        let out = robot.cycle(None);
        assert_eq!(out.target_index, Some(2));
        assert_eq!(out.state, MotionState::Stop);
        assert_eq!(robot.pose, waiting_at);
    }
    let out = robot.cycle(None);
    assert_eq!(out.target_index, Some(3));
    assert!(out.linear_mps > 0.0, "{out:?}");
    // After the last step: hold it.
    let mut out = out;
    for _ in 0..250 {
        out = robot.cycle(None);
    }
    assert_eq!((out.target_index, out.state), (Some(3), MotionState::Stop));
    assert!((robot.pose.x_m - 0.3).abs() < 0.03, "{:?}", robot.pose);
}

#[test]
fn a_fresh_list_returns_online_and_replaces_the_schedule() {
    let l = list(&[step(1, 0.1, 0.0), step(2, 0.3, 0.0)]);
    let (mut robot, since_s) = Robot::silent_after(&l, ExecutorParams::default());
    while robot.now_s() < since_s + 5.5 {
        robot.cycle(None);
    }
    assert_eq!(robot.controller.list().map(|l| l.steps.len()), Some(2));
    let fresh = list(&[step(9, 0.1, 0.2)]);
    let out = robot.cycle(Some(&fresh));
    assert_eq!(out.mode, LinkMode::Online);
    assert_eq!(out.target_index, Some(9));
    assert_eq!(robot.controller.missed_cycles(), 0);
}

#[test]
fn an_empty_list_or_none_holds_still() {
    let mut robot = Robot::at(Pose::new(0.0, 0.0, 0.0));
    let out = robot.cycle(None);
    assert!(zero_speeds(&out) && out.target_index.is_none());
    assert_eq!(out.state, MotionState::Stop);
    // Moving, then the mission ends (S0).
    let l = list(&[step(1, 0.4, 0.0)]);
    for _ in 0..10 {
        robot.cycle(Some(&l));
    }
    let out = robot.cycle(Some(&list(&[])));
    assert!(zero_speeds(&out), "{out:?}");
    assert_eq!((out.state, out.target_index), (MotionState::Stop, None));
    // Offline with an empty last list, and with no list at all, the robot still holds.
    for _ in 0..8 {
        let out = robot.cycle(None);
        assert!(zero_speeds(&out) && out.state == MotionState::Stop);
    }
    assert!(matches!(robot.controller.mode(), LinkMode::Offline { .. }));
    let mut never_heard = Robot::at(Pose::new(0.0, 0.0, 0.0));
    for _ in 0..8 {
        assert!(zero_speeds(&never_heard.cycle(None)));
    }
}

#[test]
fn the_step_pose_turns_d_into_radians() {
    let up = TargetStep {
        index: 0,
        x_m: 0.2,
        y_m: 0.5,
        heading: Heading::new(4).unwrap(),
    };
    let p = up.pose();
    assert_eq!((p.x_m, p.y_m), (0.2, 0.5));
    assert!((p.theta_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
}

/// Cycles (each hearing `received`, if any) until the time of the next cycle is `t_s` or
/// later; the output of the last one.
fn cycles_until(robot: &mut Robot, t_s: f64, received: Option<&CommandList>) -> ControlOutput {
    let mut out = robot.cycle(received);
    while robot.now_s() < t_s {
        out = robot.cycle(received);
    }
    out
}

#[test]
fn the_centrals_frozen_copy_does_not_pull_an_offline_robot_back() {
    // Seeded fault-safety case 88: a robot silent in a fault ran its schedule three steps on
    // when the zone blinked off for 30 ms and one list got through: the central's list as it was
    // when it lost the robot (the central advances a list only on a localisation). Obeyed, it
    // sent the robot back to where it went silent, restarted its offline timer there, and kept
    // it in the fault while the central predicted it at its recovery station.
    let l = list(&[step(1, 0.1, 0.0), step(2, 0.3, 0.0), step(3, 0.5, 0.0)]);
    let (mut robot, since_s) = Robot::silent_after(&l, ExecutorParams::default());
    let out = cycles_until(&mut robot, since_s + 12.0, None);
    assert_eq!(out.target_index, Some(3));
    // The copy, less the first step the central saw done before it noticed the loss.
    let copy = list(&l.steps[1..]);
    let out = robot.cycle(Some(&copy));
    assert_eq!(out.mode, LinkMode::Offline { since_s });
    assert_eq!(out.target_index, Some(3), "pulled back: {out:?}");
    assert_eq!(
        robot.controller.missed_cycles(),
        0,
        "it still counts as heard"
    );
    // Silent again: the same schedule, to its end.
    let out = cycles_until(&mut robot, since_s + 20.0, None);
    assert_eq!(
        (out.target_index, out.mode),
        (Some(3), LinkMode::Offline { since_s })
    );
    let tol = VelocityParams::default().tol_findist_m;
    assert!((robot.pose.x_m - 0.5).abs() <= tol, "{:?}", robot.pose);
}

#[test]
fn the_same_list_heard_for_long_is_the_centrals_view_again() {
    // Past the grace period the central has localised the robot if the radio lets it, so the
    // list says where it saw the robot (a replan that failed keeps the old plan, caught up to
    // the node the robot was seen on): the robot follows it Online.
    let l = list(&[step(1, 0.1, 0.0), step(2, 0.3, 0.0), step(3, 0.5, 0.0)]);
    let (mut robot, since_s) = Robot::silent_after(&l, ExecutorParams::default());
    cycles_until(&mut robot, since_s + 12.0, None);
    let copy = list(&l.steps[1..]);
    let first_s = robot.now_s();
    let out = cycles_until(&mut robot, first_s + RELINK_GRACE_S - 0.01, Some(&copy));
    assert_eq!(out.mode, LinkMode::Offline { since_s });
    let out = cycles_until(&mut robot, first_s + RELINK_GRACE_S + 0.01, Some(&copy));
    assert_eq!((out.mode, out.target_index), (LinkMode::Online, Some(2)));
}

/// A robot of thesis Test H (mission `test-h.toml`) that plans its own Recovery Mode path.
fn test_h_robot() -> Robot {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/test-h.toml");
    let (mission, map) = crate::mission::load_mission(&path, None).expect("test-h loads");
    let rules = crate::supervise::recovery::RecoveryRules::for_robot(
        &mission,
        &map,
        crate::mission::RobotId(3),
    );
    let mut robot = Robot::at(Pose::new(0.0, 0.0, 0.0));
    robot.controller = RobotController::with_recovery(RobotRecovery::new(map, rules));
    robot
}

/// When the robot planned its own path, if it did.
fn planned_at_s(robot: &Robot) -> Option<f64> {
    robot.controller.recovery()?.log.first().map(|r| r.t_s)
}

#[test]
fn a_recovery_timer_runs_out_no_earlier_than_the_centrals_could() {
    // Seeded fault-safety case 43: silent since 164.6 s with three steps, the robot was due to
    // plan its path at 180.6 s. At 177.1 s the central localised it for one frame (found), lost
    // it again and started a new timer of its remaining steps, due at 182.7 s; the robot, which
    // heard nothing but that frame's pose, planned its path 2 s before the central locked it.
    let l = list(&[step(1, 0.0, 0.0), step(2, 0.0, 0.0), step(3, 0.2, 0.0)]);
    let mut robot = test_h_robot();
    robot.cycle(Some(&l));
    let out = cycles_until(&mut robot, 0.4, None);
    let LinkMode::Offline { since_s } = out.mode else {
        panic!("{out:?}");
    };
    let step_s = robot.params.step_time_s;
    // On its own the timer runs out after the list's three slots and the margin.
    let mut alone = test_h_robot();
    alone.cycle(Some(&l));
    cycles_until(
        &mut alone,
        since_s + 3.0 * step_s + RECOVERY_MARGIN_S + 0.1,
        None,
    );
    let due_s = since_s + 3.0 * step_s + RECOVERY_MARGIN_S;
    assert!(planned_at_s(&alone).is_some_and(|t| (t - due_s).abs() < 0.09));
    // Driving step 3, off the node of steps 1 and 2 but maybe not yet past the middle of the
    // link, when the camera's pose gets through: the central, if it saw the robot on that
    // node, still counts all three steps.
    cycles_until(&mut robot, since_s + 11.0, None);
    let heard_s = robot.now_s();
    robot.controller.receive_pose(heard_s);
    let latest_s = heard_s + RELINK_GRACE_S + 3.0 * step_s + RECOVERY_MARGIN_S;
    cycles_until(&mut robot, latest_s - 0.1, None);
    assert_eq!(
        planned_at_s(&robot),
        None,
        "planned before the central could"
    );
    cycles_until(&mut robot, latest_s + 0.1, None);
    assert!(
        planned_at_s(&robot).is_some_and(|t| (t - latest_s).abs() < 0.09),
        "{:?}",
        robot.controller.recovery()
    );
}

/// Soak case 18613: the central replanned a robot onto the node it had just left (its last
/// list one step there), then sent an empty list (that step done) while the robot, braking,
/// stood past the middle of the link, nearer the next node. Lost there, the robot plans from
/// where the central's plan for it ends, as the central predicts, not from the nearest node.
#[test]
fn a_recovery_path_starts_where_the_last_list_with_steps_ended() {
    let mut robot = test_h_robot();
    // Shop floor nodes 22 (0.58, 0.77) and 15 (0.76, 0.77); the body stands nearer node 15.
    robot.pose = Pose::new(0.68, 0.77, 0.0);
    let node_22 = TargetStep {
        index: 0,
        x_m: 0.58,
        y_m: 0.77,
        heading: east(),
    };
    robot.cycle(Some(&list(&[node_22])));
    robot.cycle(Some(&list(&[])));
    let out = cycles_until(&mut robot, 3.0, None);
    assert!(matches!(out.mode, LinkMode::Offline { .. }), "{out:?}");
    let recovery = robot.controller.recovery().expect("it carries the map");
    let first = recovery.log.first().expect("it planned its path");
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/shopfloor.xml");
    let map = crate::map::read_map(&path).unwrap();
    assert_eq!(map.id(first.from), crate::map::NodeId(22), "{first:?}");
    assert_eq!(first.steps[0].1, east());
}

#[test]
fn the_centrals_frozen_copy_neither_stops_nor_restarts_the_recovery_timer() {
    // Heard for a moment, the copy of its last list only pushes the timer back as a pose does.
    let l = list(&[step(1, 0.0, 0.0), step(2, 0.2, 0.0)]);
    let mut robot = test_h_robot();
    robot.cycle(Some(&l));
    let out = cycles_until(&mut robot, 0.4, None);
    let LinkMode::Offline { since_s } = out.mode else {
        panic!("{out:?}");
    };
    cycles_until(&mut robot, since_s + 5.5, None);
    let heard_s = robot.now_s();
    let out = robot.cycle(Some(&list(&l.steps[1..])));
    assert_eq!(out.mode, LinkMode::Offline { since_s });
    let latest_s = heard_s + RELINK_GRACE_S + 2.0 * robot.params.step_time_s + RECOVERY_MARGIN_S;
    cycles_until(&mut robot, latest_s - 0.1, None);
    assert_eq!(planned_at_s(&robot), None);
    cycles_until(&mut robot, latest_s + 0.1, None);
    assert!(planned_at_s(&robot).is_some_and(|t| (t - latest_s).abs() < 0.09));
}

#[test]
fn the_end_of_the_mission_finishes_the_final_approach() {
    // The central takes the last step for done within 4 cm of its node and sends S0 T1; the
    // robot finishes Decelerate and Final_Rot (Fig. 3.9 leaves them only for Stop or a new
    // target) instead of resting where the packet found it.
    let done = CommandList {
        steps: Vec::new(),
        at_destination: true,
    };
    let l = list(&[step(1, 0.2, 0.0)]);
    let mut robot = Robot::at(Pose::new(0.0, 0.0, 0.0));
    // 4 cm short: the central takes the step for done.
    while robot.pose.x_m < 0.16 {
        robot.cycle(Some(&l));
    }
    let mut out = robot.cycle(Some(&done));
    assert!(
        out.linear_mps > 0.0 && out.target_index.is_none(),
        "{out:?}"
    );
    for _ in 0..100 {
        out = robot.cycle(Some(&done));
    }
    assert!(
        zero_speeds(&out) && out.state == MotionState::Stop,
        "{out:?}"
    );
    assert!((0.2 - robot.pose.x_m).abs() <= VelocityParams::default().tol_findist_m);
    // Farther from its target than the central's tolerance, S0 stops the robot at once.
    let mut robot = Robot::at(Pose::new(0.0, 0.0, 0.0));
    for _ in 0..5 {
        robot.cycle(Some(&l));
    }
    assert!(zero_speeds(&robot.cycle(Some(&done))));
}
