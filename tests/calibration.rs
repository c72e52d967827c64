//! Calibration of the simulated robot against the thesis's velocity-control tests: the
//! Velocity Control Function driving the simulated body (wheel ramps, 10 ms ticks, an 80 ms
//! control cycle, no noise) must cross a 0.2 m link in about the 4.97 s of thesis Table 3.1 and
//! turn 90 degrees in about the 4.29 s of Table 3.2, so that a move step and a rotate step take
//! about the same time, as TEA* assumes.

use agv_supervisor::control::wheels::wheel_speeds;
use agv_supervisor::control::{MotionState, VelocityControl, VelocityParams};
use agv_supervisor::geometry::Pose;
use agv_supervisor::sim::{
    Body, BodyParams, Noise, NoiseParams, WheelCommand, WheelDisturbance, CONTROL_PERIOD_MS,
    TICK_MS, TICK_S,
};
use std::f64::consts::FRAC_PI_2;

/// Seconds until the control law reports Stop, and the final pose, on a perfect body.
fn time_to_stop(start: Pose, target: Pose) -> (f64, Pose) {
    time_to_stop_with(start, target, |_| WheelDisturbance::NONE)
}

/// The same with the wheel disturbance of each instant given by `disturbance`.
fn time_to_stop_with(
    start: Pose,
    target: Pose,
    mut disturbance: impl FnMut(f64) -> WheelDisturbance,
) -> (f64, Pose) {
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
        let now_s = tick as f64 * TICK_S;
        body.step(wheels, TICK_S, &body_params, &disturbance(now_s));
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

/// Mean and sample standard deviation.
fn mean_and_sd(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

/// Step times over 60 seeded robots with the default noise, each starting at a different
/// moment of its noise (as a step on the floor does).
fn noisy_times(start: Pose, target: Pose) -> Vec<f64> {
    (0..60u32)
        .map(|i| {
            let mut noise = Noise::new(1000 + u64::from(i), i, NoiseParams::default());
            let offset_s = f64::from(i) * 3.7;
            time_to_stop_with(start, target, |t| noise.wheel_disturbance(offset_s + t)).0
        })
        .collect()
}

/// Thesis Table 3.1: ten 0.2 m links took 4.97 s on average with a standard deviation of
/// 0.59 s (4.39 to 6.09 s). The default noise must spread link times about as much, since the
/// spread is what desynchronises robots on the floor (thesis 3.4.4.3).
#[test]
fn noisy_link_times_spread_like_table_3_1() {
    let times = noisy_times(Pose::new(0.40, 0.28, 0.0), Pose::new(0.60, 0.28, 0.0));
    let (mean, sd) = mean_and_sd(&times);
    println!("noisy 0.2 m link: mean {mean:.2} s, sd {sd:.2} s");
    assert!((4.6..5.6).contains(&mean), "mean {mean}");
    assert!((0.40..0.80).contains(&sd), "sd {sd}");
}

/// Thesis Table 3.2: ten quarter turns took 4.29 s on average, standard deviation 0.37 s.
#[test]
fn noisy_turn_times_spread_like_table_3_2() {
    let times = noisy_times(Pose::new(0.38, 0.28, 0.0), Pose::new(0.38, 0.28, FRAC_PI_2));
    let (mean, sd) = mean_and_sd(&times);
    println!("noisy quarter turn: mean {mean:.2} s, sd {sd:.2} s");
    assert!((3.9..4.9).contains(&mean), "mean {mean}");
    assert!((0.25..0.55).contains(&sd), "sd {sd}");
}
