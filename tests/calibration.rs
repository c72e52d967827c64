//! Calibration of the simulated robot against the thesis's velocity-control tests: the
//! Velocity Control Function driving the simulated body (wheel ramps, 10 ms ticks, an 80 ms
//! control cycle, no noise) must cross a 0.2 m link in about the 4.97 s of thesis Table 3.1 and
//! turn 90 degrees in about the 4.29 s of Table 3.2, so that a move step and a rotate step take
//! about the same time, as TEA* assumes.

use agv_supervisor::control::wheels::wheel_speeds;
use agv_supervisor::control::{MotionState, VelocityControl, VelocityParams};
use agv_supervisor::geometry::Pose;
use agv_supervisor::sim::{
    Body, BodyParams, WheelCommand, WheelDisturbance, CONTROL_PERIOD_MS, TICK_MS, TICK_S,
};
use std::f64::consts::FRAC_PI_2;

/// Seconds until the control law reports Stop, and the final pose.
fn time_to_stop(start: Pose, target: Pose) -> (f64, Pose) {
    let params = VelocityParams::default();
    let body_params = BodyParams::default();
    let mut body = Body::at_rest(start);
    let mut control = VelocityControl::new();
    control.set_target(target);
    let mut wheels = WheelCommand::STOP;
    for tick in 0..3000u64 {
        if (tick * TICK_MS) % CONTROL_PERIOD_MS == 0 {
            let command = control.update(body.pose, &params);
            if command.state == MotionState::Stop {
                return (tick as f64 * TICK_S, body.pose);
            }
            let w = wheel_speeds(
                command.linear_mps,
                command.angular_radps,
                body_params.wheel_base_m,
            );
            wheels = WheelCommand {
                left_mps: w.left_mps,
                right_mps: w.right_mps,
            };
        }
        body.step(wheels, TICK_S, &body_params, &WheelDisturbance::NONE);
    }
    panic!("no Stop within 30 s");
}

#[test]
fn a_link_takes_about_five_seconds() {
    let (t, end) = time_to_stop(Pose::new(0.40, 0.28, 0.0), Pose::new(0.60, 0.28, 0.0));
    println!("0.2 m link: {t:.2} s, ending {:.3} m short", 0.60 - end.x_m);
    assert!((4.4..5.6).contains(&t), "{t} s");
    assert!(
        (0.60 - end.x_m).abs() <= 0.03,
        "within TOL_FINDIST: {end:?}"
    );
}

#[test]
fn a_quarter_turn_takes_about_four_point_three_seconds() {
    let (t, end) = time_to_stop(Pose::new(0.38, 0.28, 0.0), Pose::new(0.38, 0.28, FRAC_PI_2));
    println!(
        "quarter turn: {t:.2} s, ending {:.1} degrees short",
        (FRAC_PI_2 - end.theta_rad).to_degrees()
    );
    assert!((3.8..4.8).contains(&t), "{t} s");
    assert!(
        (FRAC_PI_2 - end.theta_rad).abs() <= 0.087,
        "within THETA_DA: {end:?}"
    );
}
