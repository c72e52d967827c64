//! Unit tests of the Velocity Control Function: errors, each state's law, each transition.

use std::f64::consts::{FRAC_PI_2, PI};

use super::*;

const EPS: f64 = 1e-12;

fn params() -> VelocityParams {
    VelocityParams::default()
}

fn errors(heading_rad: f64, distance_m: f64, final_heading_rad: f64) -> TargetErrors {
    TargetErrors {
        heading_rad,
        distance_m,
        final_heading_rad,
    }
}

fn next(state: MotionState, robot: Pose, target: Pose) -> Option<MotionState> {
    next_state(state, &TargetErrors::between(robot, target), &params())
}

#[test]
fn bearing_follows_the_map_frame_with_y_down() {
    let robot = Pose::new(0.4, 0.4, 0.0);
    // Up the map is -Y and +pi/2: a robot facing +X is pi/2 clockwise of it.
    let up = TargetErrors::between(robot, Pose::new(0.4, 0.2, 0.0));
    assert!((up.heading_rad + FRAC_PI_2).abs() < EPS);
    assert!((up.distance_m - 0.2).abs() < EPS);
    let down = TargetErrors::between(robot, Pose::new(0.4, 0.6, 0.0));
    assert!((down.heading_rad - FRAC_PI_2).abs() < EPS);
    let ahead = TargetErrors::between(robot, Pose::new(0.6, 0.4, 0.0));
    assert!(ahead.heading_rad.abs() < EPS);
    // The same sense as the planner's compass: up is D = 4, +pi/2.
    let d4 = crate::geometry::Heading::of_displacement(0.0, -0.2).to_radians();
    assert!((d4 - FRAC_PI_2).abs() < EPS);
}

#[test]
fn errors_are_wrapped() {
    // Facing 170 degrees, target at a bearing of -170 degrees: 20 degrees apart, not 340, and the
    // robot is clockwise of the bearing (negative error).
    let robot = Pose::new(0.0, 0.0, 170f64.to_radians());
    let bearing = -170f64.to_radians();
    let target = Pose::new(bearing.cos(), -bearing.sin(), -170f64.to_radians());
    let e = TargetErrors::between(robot, target);
    assert!((e.heading_rad + 20f64.to_radians()).abs() < 1e-9);
    // Eq. 3.5 is target minus robot: the robot must turn counter-clockwise by 20 degrees.
    assert!((e.final_heading_rad - 20f64.to_radians()).abs() < 1e-9);
}

#[test]
fn rotate_turns_at_wnom_the_short_way() {
    let p = params();
    // Eqs. 3.6-3.7.
    assert_eq!(
        velocities(MotionState::Rotate, &errors(0.5, 0.2, 0.0), &p),
        (0.0, -p.angular_speed_radps)
    );
    assert_eq!(
        velocities(MotionState::Rotate, &errors(-2.5, 0.2, 0.0), &p),
        (0.0, p.angular_speed_radps)
    );
}

#[test]
fn go_forward_steers_toward_the_target() {
    let p = params();
    // Eqs. 3.8-3.9.
    let (v, w) = velocities(MotionState::GoForward, &errors(0.04, 0.2, 0.0), &p);
    assert_eq!(v, p.linear_speed_mps);
    assert!((w + p.gain_fwd_per_s * 0.04).abs() < EPS);
    // Large errors are bounded by WNOM.
    let (_, w) = velocities(MotionState::GoForward, &errors(-1.0, 0.2, 0.0), &p);
    assert_eq!(w, p.angular_speed_radps);
}

#[test]
fn decelerate_slows_with_the_distance() {
    let p = params();
    // Eqs. 3.10-3.11.
    let (v, w) = velocities(MotionState::Decelerate, &errors(-0.1, 0.04, 0.0), &p);
    assert!((v - p.linear_speed_mps * 0.04 / p.dist_da_m).abs() < EPS);
    assert!((w - p.gain_da_per_s * 0.1).abs() < EPS);
    let (v, _) = velocities(MotionState::Decelerate, &errors(0.0, 0.5, 0.0), &p);
    assert_eq!(v, p.linear_speed_mps);
}

#[test]
fn final_rotation_turns_to_the_target_heading() {
    let p = params();
    // Eqs. 3.12-3.13.
    let (v, w) = velocities(MotionState::FinalRot, &errors(2.0, 0.01, 0.2), &p);
    assert_eq!(v, 0.0);
    assert!((w - p.gain_da_per_s * 0.2).abs() < EPS);
    let (_, w) = velocities(MotionState::FinalRot, &errors(0.0, 0.01, -FRAC_PI_2), &p);
    assert_eq!(w, -p.angular_speed_radps);
    assert_eq!(
        velocities(MotionState::Stop, &errors(1.0, 1.0, 1.0), &p),
        (0.0, 0.0)
    );
}

#[test]
fn rotate_hands_over_once_facing_the_target() {
    let target = Pose::new(0.6, 0.4, 0.0);
    let facing = Pose::new(0.4, 0.4, 0.03);
    let off = Pose::new(0.4, 0.4, 0.06);
    assert_eq!(
        next(MotionState::Rotate, facing, target),
        Some(MotionState::GoForward)
    );
    assert_eq!(next(MotionState::Rotate, off, target), None);
    // Already within DIST_DA: straight to Decelerate.
    let near = Pose::new(0.55, 0.4, 0.0);
    assert_eq!(
        next(MotionState::Rotate, near, target),
        Some(MotionState::Decelerate)
    );
}

#[test]
fn rotate_at_the_target_goes_to_final_rotation() {
    let here = Pose::new(0.38, 0.28, PI);
    let target = Pose::new(0.38, 0.28, -FRAC_PI_2);
    assert_eq!(
        next(MotionState::Rotate, here, target),
        Some(MotionState::FinalRot)
    );
    let close = Pose::new(0.38, 0.305, PI);
    assert_eq!(
        next(MotionState::Rotate, close, target),
        Some(MotionState::FinalRot)
    );
    let not_close = Pose::new(0.38, 0.315, PI);
    assert_eq!(next(MotionState::Rotate, not_close, target), None);
}

#[test]
fn go_forward_decelerates_within_dist_da() {
    let target = Pose::new(0.6, 0.4, 0.0);
    let inside = Pose::new(0.6 - 0.079, 0.4, 0.0);
    let outside = Pose::new(0.6 - 0.081, 0.4, 0.0);
    assert_eq!(
        next(MotionState::GoForward, inside, target),
        Some(MotionState::Decelerate)
    );
    assert_eq!(next(MotionState::GoForward, outside, target), None);
}

#[test]
fn decelerate_ends_within_tol_findist() {
    let target = Pose::new(0.6, 0.4, 0.0);
    let inside = Pose::new(0.6 - 0.029, 0.4, 0.0);
    let outside = Pose::new(0.6 - 0.031, 0.4, 0.0);
    assert_eq!(
        next(MotionState::Decelerate, inside, target),
        Some(MotionState::FinalRot)
    );
    assert_eq!(next(MotionState::Decelerate, outside, target), None);
}

#[test]
fn final_rotation_stops_within_theta_da() {
    let target = Pose::new(0.6, 0.4, FRAC_PI_2);
    let aligned = Pose::new(0.6, 0.4, FRAC_PI_2 - 0.08);
    let not_yet = Pose::new(0.6, 0.4, FRAC_PI_2 - 0.09);
    assert_eq!(
        next(MotionState::FinalRot, aligned, target),
        Some(MotionState::Stop)
    );
    assert_eq!(next(MotionState::FinalRot, not_yet, target), None);
    // Stop holds near the target whatever the heading says; farther than REAPPROACH_ABOVE_M it
    // is not where it stopped, and approaches again: 5 cm off, beyond the central's arrival
    // radius of 4 cm, it would otherwise stand where the central waits for it to arrive.
    let near = Pose::new(0.6 + REAPPROACH_ABOVE_M - 0.005, 0.4, 0.0);
    assert_eq!(next(MotionState::Stop, near, target), None);
    let off = Pose::new(0.65, 0.4, 0.0);
    assert_eq!(
        next(MotionState::Stop, off, target),
        Some(MotionState::Rotate)
    );
    let far = Pose::new(0.0, 0.0, 0.0);
    assert_eq!(
        next(MotionState::Stop, far, target),
        Some(MotionState::Rotate)
    );
}

#[test]
fn overshoot_turns_back() {
    let target = Pose::new(0.6, 0.4, 0.0);
    let past = Pose::new(0.65, 0.4, 0.0);
    let beside = Pose::new(0.6, 0.45, 0.0); // the target is 90 degrees to the left: not behind
    assert_eq!(
        next(MotionState::GoForward, past, target),
        Some(MotionState::Rotate)
    );
    assert_eq!(
        next(MotionState::Decelerate, past, target),
        Some(MotionState::Rotate)
    );
    assert_eq!(next(MotionState::Decelerate, beside, target), None);
    // Past but within TOL_FINDIST: that is arrival, not overshoot.
    let just_past = Pose::new(0.62, 0.4, 0.0);
    assert_eq!(
        next(MotionState::Decelerate, just_past, target),
        Some(MotionState::FinalRot)
    );
}

#[test]
fn a_new_target_enters_the_state_its_errors_call_for() {
    let p = params();
    let robot = Pose::new(0.4, 0.28, 0.0);
    let cases = [
        (Pose::new(0.6, 0.28, 0.0), MotionState::GoForward),
        (Pose::new(0.45, 0.28, 0.0), MotionState::Decelerate),
        (Pose::new(0.4, 0.48, 0.0), MotionState::Rotate),
        (Pose::new(0.4, 0.28, FRAC_PI_2), MotionState::FinalRot),
        (Pose::new(0.4, 0.28, 0.01), MotionState::Stop),
    ];
    for (target, expected) in cases {
        let mut control = VelocityControl::new();
        control.set_target(target);
        assert_eq!(control.state(), MotionState::Rotate);
        let cmd = control.update(robot, &p);
        assert_eq!(cmd.state, expected, "{target:?}");
        assert_eq!(control.state(), expected);
    }
}

#[test]
fn resending_the_same_target_keeps_the_state() {
    let p = params();
    let mut control = VelocityControl::new();
    let target = Pose::new(0.6, 0.28, 0.0);
    control.set_target(target);
    control.update(Pose::new(0.55, 0.28, 0.0), &p);
    assert_eq!(control.state(), MotionState::Decelerate);
    control.set_target(target);
    // 0 and 2 pi are one heading.
    control.set_target(Pose::new(0.6, 0.28, 2.0 * PI));
    assert_eq!(control.state(), MotionState::Decelerate);
    control.set_target(Pose::new(0.6, 0.30, 0.0));
    assert_eq!(control.state(), MotionState::Rotate);
}

#[test]
fn stop_holds_near_its_target_and_far_from_it_approaches_again() {
    let p = params();
    let mut control = VelocityControl::new();
    let target = Pose::new(0.4, 0.28, 0.0);
    control.set_target(target);
    assert_eq!(
        control.update(Pose::new(0.4, 0.28, 0.0), &p).state,
        MotionState::Stop
    );
    // Nudged within REAPPROACH_ABOVE_M (pose noise, a push): still Stop, still still.
    let cmd = control.update(Pose::new(0.42, 0.27, 1.0), &p);
    assert_eq!(
        (cmd.state, cmd.linear_mps, cmd.angular_radps),
        (MotionState::Stop, 0.0, 0.0)
    );
    control.set_target(target);
    assert_eq!(control.state(), MotionState::Stop);
    // Found 10 cm off (its estimate drifted while it was offline): it turns to approach again.
    let cmd = control.update(Pose::new(0.4, 0.38, 0.0), &p);
    assert_eq!(cmd.state, MotionState::Rotate);
    assert!(cmd.angular_radps != 0.0);
    control.set_target(Pose::new(0.4, 0.38, 0.0));
    control.update(Pose::new(0.4, 0.38, 0.0), &p);
    assert_eq!(control.state(), MotionState::Stop);
    control.clear();
    assert_eq!(control.target(), None);
    let cmd = control.update(Pose::new(0.5, 0.2, 1.0), &p);
    assert_eq!(cmd.state, MotionState::Stop);
}

#[test]
fn thesis_state_names() {
    let names: Vec<_> = MotionState::ALL.iter().map(|s| s.name()).collect();
    assert_eq!(
        names,
        [
            "Rotate",
            "Go_Forward",
            "Decelerate",
            "Final_Rot",
            "Settle",
            "Stop"
        ]
    );
    assert_eq!(MotionState::GoForward.to_string(), "Go_Forward");
}

/// A target well off the bow and beyond DIST_DA (a pose jump after an offline drift) sends a
/// driving robot back to Rotate, so it turns on the spot instead of arcing its tail off the
/// link; the small errors of a straight drive and the last DIST_DA do not.
#[test]
fn a_target_well_off_the_bow_is_turned_to_on_the_spot() {
    let p = params();
    let off = REALIGN_ABOVE_RAD + 0.05;
    for state in [MotionState::GoForward, MotionState::Decelerate] {
        let far = errors(off, p.dist_da_m + 0.03, 0.0);
        assert_eq!(next_state(state, &far, &p), Some(MotionState::Rotate));
        let near = errors(off, p.dist_da_m - 0.01, 0.0);
        assert_ne!(next_state(state, &near, &p), Some(MotionState::Rotate));
        let small = errors(REALIGN_ABOVE_RAD - 0.05, p.dist_da_m + 0.03, 0.0);
        assert_ne!(next_state(state, &small, &p), Some(MotionState::Rotate));
    }
    const {
        assert!(
            REALIGN_ABOVE_RAD > crate::control::params::MAX_ETF_RAD
                && REALIGN_ABOVE_RAD < FRAC_PI_2
        )
    };
}

/// Drives `control` at `target` from `pose` for one cycle, with the scanner's report `held`
/// on the cycle before.
fn cycle_held(control: &mut VelocityControl, pose: Pose, held: bool) -> VelocityCommand {
    control.scanner_held(held);
    control.update(pose, &params())
}

/// A turn at the target that the scanner holds while the robot stands short of the target
/// (Decelerate stops it up to TOL_FINDIST short) drives straight onto the target first, then
/// turns; without the hold the robot turns where it stopped, as Fig. 3.9 does.
#[test]
fn a_held_turn_short_of_its_target_settles_onto_it_first() {
    let target = Pose::new(0.5, 0.4, FRAC_PI_2);
    let short = Pose::new(0.475, 0.4, 0.0);
    let mut free = VelocityControl::new();
    free.set_target(target);
    let turn = cycle_held(&mut free, short, false);
    assert_eq!(turn.state, MotionState::FinalRot);
    // Not held: the next cycle turns on.
    assert_eq!(
        cycle_held(&mut free, short, false).state,
        MotionState::FinalRot
    );

    let mut held = VelocityControl::new();
    held.set_target(target);
    assert_eq!(
        cycle_held(&mut held, short, false).state,
        MotionState::FinalRot
    );
    let settle = cycle_held(&mut held, short, true);
    assert_eq!(settle.state, MotionState::Settle);
    assert_eq!(
        (settle.linear_mps, settle.angular_radps),
        (SETTLE_SPEED_MPS, 0.0)
    );
    // It keeps settling while the report (now on a drive) says nothing of turning...
    let nearer = Pose::new(0.49, 0.4, 0.0);
    assert_eq!(
        cycle_held(&mut held, nearer, true).state,
        MotionState::Settle
    );
    // ...and turns again once within SETTLE_WITHIN_M along its axis.
    let on = Pose::new(0.5 - SETTLE_WITHIN_M / 2.0, 0.4, 0.0);
    let turn = cycle_held(&mut held, on, false);
    assert_eq!(turn.state, MotionState::FinalRot);
    assert!(turn.linear_mps == 0.0 && turn.angular_radps > 0.0);
    // Held again there, it has nothing left to settle: it waits, turning, for the scanner.
    assert_eq!(cycle_held(&mut held, on, true).state, MotionState::FinalRot);
}

/// Past the target (an overshoot within DIST_DA), a held turn backs onto it.
#[test]
fn a_held_turn_past_its_target_backs_onto_it() {
    let target = Pose::new(0.5, 0.4, FRAC_PI_2);
    let past = Pose::new(0.52, 0.4, 0.0);
    let mut control = VelocityControl::new();
    control.set_target(target);
    assert_eq!(
        cycle_held(&mut control, past, false).state,
        MotionState::FinalRot
    );
    let settle = cycle_held(&mut control, past, true);
    assert_eq!(settle.state, MotionState::Settle);
    assert_eq!(settle.linear_mps, -SETTLE_SPEED_MPS);
}

/// Only a turn at a near target settles: a held drive, a held turn toward a target farther
/// than `HELD_TURN_SETTLES_WITHIN_M`, and a hold abeam of or already on the target do not. At
/// any bearing within reach it does: behind, the robot backs; ahead or aside, it drives on.
#[test]
fn only_a_held_turn_at_a_near_target_settles() {
    let off_axis = errors(0.3, 0.02, 1.0);
    assert!(should_settle(MotionState::FinalRot, &off_axis));
    let within = HELD_TURN_SETTLES_WITHIN_M - 0.01;
    for bearing in [PI, -PI + 0.7, FRAC_PI_2 + 0.7, 1.0, 0.0] {
        assert!(
            should_settle(MotionState::Rotate, &errors(bearing, within, 0.0)),
            "{bearing}"
        );
        assert!(!should_settle(
            MotionState::Rotate,
            &errors(bearing, HELD_TURN_SETTLES_WITHIN_M + 0.01, 0.0)
        ));
    }
    assert!(!should_settle(
        MotionState::Rotate,
        &errors(FRAC_PI_2, within, 0.0)
    ));
    assert!(!should_settle(MotionState::GoForward, &off_axis));
    assert!(!should_settle(MotionState::Decelerate, &off_axis));
    assert!(!should_settle(MotionState::Stop, &off_axis));
    // Abeam of the target: nothing to gain along the axis.
    assert!(!should_settle(
        MotionState::FinalRot,
        &errors(FRAC_PI_2, 0.02, 1.0)
    ));
    // A held drive is not a held turn.
    let mut control = VelocityControl::new();
    let target = Pose::new(0.7, 0.4, 0.0);
    control.set_target(target);
    let drive = cycle_held(&mut control, Pose::new(0.5, 0.4, 0.0), false);
    assert_eq!(drive.state, MotionState::GoForward);
    let still = cycle_held(&mut control, Pose::new(0.5, 0.4, 0.0), true);
    assert_eq!(still.state, MotionState::GoForward);
}
