//! Closed-loop tests: the Velocity Control Function driving an ideal unicycle against the step
//! times the thesis measured on its robots (Tables 3.1 and 3.2).

use std::f64::consts::{FRAC_PI_2, PI};

use super::{MotionState, TargetErrors, VelocityControl, VelocityParams};
use crate::geometry::{wrap_angle_rad, Pose};

const DT_S: f64 = 0.01;

struct Run {
    pose: Pose,
    time_s: f64,
    state: MotionState,
    /// Total turn, signed (counter-clockwise positive), to check the direction of rotations.
    turned_rad: f64,
}

/// Integrates x += v cos(theta) dt, y -= v sin(theta) dt (Y points down), theta += w dt until
/// the controller stops or `limit_s` passes.
fn drive(start: Pose, target: Pose, params: &VelocityParams, limit_s: f64) -> Run {
    let mut control = VelocityControl::new();
    let mut pose = start;
    let mut turned_rad = 0.0;
    let steps = (limit_s / DT_S).round() as u32;
    for k in 0..steps {
        control.set_target(target);
        let cmd = control.update(pose, params);
        if cmd.state == MotionState::Stop {
            return Run {
                pose,
                time_s: f64::from(k) * DT_S,
                state: cmd.state,
                turned_rad,
            };
        }
        pose.x_m += cmd.linear_mps * pose.theta_rad.cos() * DT_S;
        pose.y_m -= cmd.linear_mps * pose.theta_rad.sin() * DT_S;
        pose.theta_rad = wrap_angle_rad(pose.theta_rad + cmd.angular_radps * DT_S);
        turned_rad += cmd.angular_radps * DT_S;
    }
    Run {
        pose,
        time_s: limit_s,
        state: control.state(),
        turned_rad,
    }
}

fn assert_arrived(run: &Run, target: Pose, params: &VelocityParams) {
    let e = TargetErrors::between(run.pose, target);
    assert_eq!(run.state, MotionState::Stop, "did not stop: {:?}", run.pose);
    assert!(e.distance_m < params.tol_findist_m, "{e:?}");
    assert!(e.final_heading_rad.abs() < params.theta_da_rad, "{e:?}");
}

#[test]
fn one_link_forward_takes_about_five_seconds() {
    // Thesis Test I (Table 3.1, row 1): 0.2 m along +X, average 4.97 s.
    let params = VelocityParams::default();
    let start = Pose::new(0.40, 0.28, 0.0);
    let target = Pose::new(0.60, 0.28, 0.0);
    let run = drive(start, target, &params, 20.0);
    assert_arrived(&run, target, &params);
    assert!((4.5..=5.5).contains(&run.time_s), "took {} s", run.time_s);
    // Short of the target, never past it, as the thesis's X errors are.
    assert!(
        run.pose.x_m < target.x_m && run.pose.x_m > 0.57,
        "{:?}",
        run.pose
    );
}

#[test]
fn a_quarter_turn_in_place_takes_about_four_seconds() {
    // Thesis Test II (Table 3.2, row 1): -180 to -90 degrees in place, average 4.29 s.
    let params = VelocityParams::default();
    let start = Pose::new(0.38, 0.28, -PI);
    let target = Pose::new(0.38, 0.28, -FRAC_PI_2);
    let run = drive(start, target, &params, 20.0);
    assert_arrived(&run, target, &params);
    assert!((3.8..=4.8).contains(&run.time_s), "took {} s", run.time_s);
    assert!(run.turned_rad > 0.0, "-180 to -90 is counter-clockwise");
    assert_eq!((run.pose.x_m, run.pose.y_m), (start.x_m, start.y_m));
}

#[test]
fn a_target_behind_turns_the_short_way() {
    let params = VelocityParams::default();
    let start = Pose::new(0.60, 0.40, 0.0);
    // Behind and slightly up the map (left of a robot facing +X): counter-clockwise.
    let left = Pose::new(0.40, 0.39, PI);
    let run = drive(start, left, &params, 30.0);
    assert_arrived(&run, left, &params);
    assert!(
        run.turned_rad > 0.0 && run.turned_rad < PI + 0.2,
        "{}",
        run.turned_rad
    );
    // Behind and slightly down the map: clockwise.
    let right = Pose::new(0.40, 0.41, PI);
    let run = drive(start, right, &params, 30.0);
    assert_arrived(&run, right, &params);
    assert!(
        run.turned_rad < 0.0 && run.turned_rad > -PI - 0.2,
        "{}",
        run.turned_rad
    );
}

#[test]
fn reaches_a_link_in_every_compass_direction() {
    // Checks the frame end to end: a sign slip in the bearing or in a steering law would drive
    // away or circle, and never stop.
    let params = VelocityParams::default();
    let start = Pose::new(0.80, 0.60, 0.0);
    for d in 0..8u8 {
        let heading = crate::geometry::Heading::new(d).map_or(0.0, |h| h.to_radians());
        let target = Pose::new(
            start.x_m + 0.2 * heading.cos(),
            start.y_m - 0.2 * heading.sin(),
            heading,
        );
        let run = drive(start, target, &params, 30.0);
        assert_arrived(&run, target, &params);
        // Turning to face the link at WNOM, then one link as in Test I.
        let turn_s = heading.abs() / params.angular_speed_radps;
        assert!(run.time_s < turn_s + 5.5, "D = {d} took {} s", run.time_s);
    }
}
