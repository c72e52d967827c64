//! The simulated robot body: a differential-drive base (thesis 3.2.1) whose two stepper wheels
//! ramp toward the commanded speeds under an acceleration limit, and whose pose follows the
//! differential-drive arc of the wheel travel in each step.
//!
//! Wheel convention, shared with the control law: `left_mps` and `right_mps` are the linear
//! speeds of the wheel rims, positive forward. The body's linear speed is
//! `v = (left + right) / 2` and its angular rate `w = (right - left) / wheel_base`, positive
//! counter-clockwise as seen on the map (the sense of `Pose::theta_rad`). Moving forward at
//! heading theta changes the position by `(v cos(theta), -v sin(theta)) dt`, because the map's
//! Y axis points down (thesis Fig. 3.5). Thesis eqs. 3.1-3.2 give the left motor
//! `v + w b / 2`, i.e. their `w` is positive clockwise; [`WheelCommand::from_twist`] uses the
//! counter-clockwise sign so that `w` and `theta` agree.

use crate::geometry::{wrap_angle_rad, Pose};

/// The nominal wheel speed of the thesis robots: 800 steps/s = 4.09 cm/s (3.4.3, 3.4.4).
pub const NOMINAL_WHEEL_SPEED_MPS: f64 = 0.0409;

/// Physical constants of one robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyParams {
    pub length_m: f64,
    pub width_m: f64,
    /// Distance between the two wheel contact points (the `b` of thesis eqs. 3.1-3.2).
    pub wheel_base_m: f64,
    pub max_wheel_speed_mps: f64,
    pub max_wheel_accel_mps2: f64,
}

impl Default for BodyParams {
    fn default() -> Self {
        Self {
            // Thesis 3.2.1: the robots are 11 cm long...
            length_m: 0.11,
            // ...and 9 cm wide.
            width_m: 0.09,
            // The thesis gives no value for b; the wheels sit just inside the 9 cm width.
            wheel_base_m: 0.08,
            // About 10 % above the 4.09 cm/s nominal speed (3.4.3), so a control law can speed
            // up one wheel to correct the heading while the other runs at nominal.
            max_wheel_speed_mps: 0.045,
            // Not in the thesis. Stepper firmware ramps speed because a motor asked to jump past
            // its pull-in rate stalls and loses steps; 0.1 m/s^2 reaches nominal in ~0.4 s.
            max_wheel_accel_mps2: 0.1,
        }
    }
}

/// The wheel speeds a controller asks for, in metres per second of rim travel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelCommand {
    pub left_mps: f64,
    pub right_mps: f64,
}

impl WheelCommand {
    pub const STOP: WheelCommand = WheelCommand {
        left_mps: 0.0,
        right_mps: 0.0,
    };

    /// The wheel speeds for a linear speed and a counter-clockwise angular rate.
    pub fn from_twist(linear_mps: f64, angular_radps: f64, wheel_base_m: f64) -> Self {
        let rim_mps = angular_radps * wheel_base_m / 2.0;
        Self {
            left_mps: linear_mps - rim_mps,
            right_mps: linear_mps + rim_mps,
        }
    }

    /// The forward speed and counter-clockwise turn rate these wheel speeds give (thesis eqs.
    /// 3.1-3.2 inverted), as [`Body::linear_mps`] and [`Body::angular_radps`] compute them.
    pub fn twist(self, wheel_base_m: f64) -> (f64, f64) {
        (
            (self.left_mps + self.right_mps) / 2.0,
            (self.right_mps - self.left_mps) / wheel_base_m,
        )
    }
}

/// How far each wheel really travels relative to its stepper's count: 1.0 is no disturbance,
/// 0.98 is a wheel that slips 2 %. Produced per tick by [`crate::sim::Noise`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelDisturbance {
    pub left_gain: f64,
    pub right_gain: f64,
}

impl WheelDisturbance {
    pub const NONE: WheelDisturbance = WheelDisturbance {
        left_gain: 1.0,
        right_gain: 1.0,
    };
}

impl Default for WheelDisturbance {
    fn default() -> Self {
        Self::NONE
    }
}

/// One robot's physical state. `left_mps` and `right_mps` are the steppers' speeds (what
/// odometry would count); the disturbance changes only how far the body moves over the floor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    pub pose: Pose,
    pub left_mps: f64,
    pub right_mps: f64,
}

impl Body {
    pub fn at_rest(pose: Pose) -> Self {
        Self {
            pose,
            left_mps: 0.0,
            right_mps: 0.0,
        }
    }

    /// The body's forward speed from the stepper speeds.
    pub fn linear_mps(&self) -> f64 {
        (self.left_mps + self.right_mps) / 2.0
    }

    /// The body's counter-clockwise turn rate from the stepper speeds.
    pub fn angular_radps(&self, params: &BodyParams) -> f64 {
        (self.right_mps - self.left_mps) / params.wheel_base_m
    }

    /// Advances the body by `dt_s`: each wheel ramps toward its (clamped) command at the
    /// acceleration limit, and the pose moves by the wheels' travel scaled by the disturbance.
    /// The travel of each wheel, and so the heading change, is exact; the pose follows the arc
    /// those travels define, which is the exact path at constant wheel speeds and, on a step
    /// where a wheel is still ramping, an approximation well under a micrometre per 10 ms tick.
    /// A non-finite command counts as a stop; a non-positive or non-finite `dt_s` does nothing.
    pub fn step(
        &mut self,
        command: WheelCommand,
        dt_s: f64,
        params: &BodyParams,
        disturbance: &WheelDisturbance,
    ) {
        if !dt_s.is_finite() || dt_s <= 0.0 {
            return;
        }
        let (left_mps, left_m) = ramp_wheel(self.left_mps, command.left_mps, dt_s, params);
        let (right_mps, right_m) = ramp_wheel(self.right_mps, command.right_mps, dt_s, params);
        self.left_mps = left_mps;
        self.right_mps = right_mps;
        let left_m = left_m * sane_gain(disturbance.left_gain);
        let right_m = right_m * sane_gain(disturbance.right_gain);
        let distance_m = (left_m + right_m) / 2.0;
        // A zero or invalid wheel base cannot turn the body; refusing to divide by it keeps a
        // bad parameter from filling the pose with NaN.
        let turn_rad = if params.wheel_base_m > 0.0 {
            (right_m - left_m) / params.wheel_base_m
        } else {
            0.0
        };
        self.pose = integrate_arc(self.pose, distance_m, turn_rad);
    }
}

/// Moves `pose` along a circular arc of length `distance_m` that turns it by `turn_rad`
/// (counter-clockwise positive). One formula covers every case: the chord of the arc has length
/// `distance x sin(h) / h` with `h = turn / 2` and points along the mean heading, so a zero turn
/// is an exact straight line and a zero distance an exact spin in place.
pub fn integrate_arc(pose: Pose, distance_m: f64, turn_rad: f64) -> Pose {
    let half_rad = turn_rad / 2.0;
    // sin(h)/h loses precision near 0; its Taylor series is exact to f64 there.
    let sinc = if half_rad.abs() < 1e-6 {
        1.0 - half_rad * half_rad / 6.0
    } else {
        half_rad.sin() / half_rad
    };
    let chord_m = distance_m * sinc;
    let heading_rad = pose.theta_rad + half_rad;
    Pose {
        x_m: pose.x_m + chord_m * heading_rad.cos(),
        // Y points down on the map, so a heading "up" (+pi/2) decreases y.
        y_m: pose.y_m - chord_m * heading_rad.sin(),
        theta_rad: wrap_angle_rad(pose.theta_rad + turn_rad),
    }
}

/// One wheel over one step: its end speed and its rim travel. The speed moves toward the
/// target at the acceleration limit and holds once it arrives, so the travel is the exact area
/// under that piecewise-linear speed profile.
fn ramp_wheel(start_mps: f64, target_mps: f64, dt_s: f64, params: &BodyParams) -> (f64, f64) {
    let max_mps = non_negative(params.max_wheel_speed_mps);
    let accel_mps2 = non_negative(params.max_wheel_accel_mps2);
    let target_mps = if target_mps.is_finite() {
        target_mps.clamp(-max_mps, max_mps)
    } else {
        0.0
    };
    let start_mps = if start_mps.is_finite() {
        start_mps.clamp(-max_mps, max_mps)
    } else {
        0.0
    };
    let change_mps = target_mps - start_mps;
    // Guarded so that a zero acceleration limit with nothing to change is not 0 / 0.
    let ramp_s = if change_mps == 0.0 {
        0.0
    } else {
        change_mps.abs() / accel_mps2
    };
    if ramp_s >= dt_s {
        // The clamp only catches a rounding overshoot on the tick that reaches the limit.
        let end_mps =
            (start_mps + change_mps.signum() * accel_mps2 * dt_s).clamp(-max_mps, max_mps);
        (end_mps, (start_mps + end_mps) / 2.0 * dt_s)
    } else {
        let ramp_m = (start_mps + target_mps) / 2.0 * ramp_s;
        (target_mps, ramp_m + target_mps * (dt_s - ramp_s))
    }
}

/// A limit from a parameter: its magnitude, or zero if it is NaN (`clamp` panics on NaN).
fn non_negative(limit: f64) -> f64 {
    if limit.is_nan() {
        0.0
    } else {
        limit.abs()
    }
}

/// A wheel cannot travel backwards because it slips, and a NaN gain means "no information".
fn sane_gain(gain: f64) -> f64 {
    if gain.is_finite() {
        gain.max(0.0)
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::clock::TICK_S;
    use std::f64::consts::FRAC_PI_2;

    fn cruising(pose: Pose, left_mps: f64, right_mps: f64) -> Body {
        Body {
            pose,
            left_mps,
            right_mps,
        }
    }

    #[test]
    fn straight_link_takes_nominal_time_plus_the_ramp() {
        // Thesis Test I (3.4.4.1): a 0.2 m link at 4.09 cm/s, ~4.9 s of cruising.
        let params = BodyParams::default();
        let start = Pose::new(0.40, 0.28, 0.0);
        let mut body = Body::at_rest(start);
        let command = WheelCommand::from_twist(NOMINAL_WHEEL_SPEED_MPS, 0.0, params.wheel_base_m);
        let mut ticks = 0u32;
        while body.pose.x_m - start.x_m < 0.2 && ticks < 10_000 {
            body.step(command, TICK_S, &params, &WheelDisturbance::NONE);
            ticks += 1;
        }
        let elapsed_s = f64::from(ticks) * TICK_S;
        // From rest, the ramp costs half its duration: v / (2 a) = 0.2045 s.
        let expected_s = 0.2 / NOMINAL_WHEEL_SPEED_MPS
            + NOMINAL_WHEEL_SPEED_MPS / (2.0 * params.max_wheel_accel_mps2);
        assert!(
            (elapsed_s - expected_s).abs() <= TICK_S,
            "{elapsed_s} s vs {expected_s} s"
        );
        assert_eq!(body.pose.y_m, start.y_m);
        assert_eq!(body.pose.theta_rad, 0.0);
    }

    #[test]
    fn forward_follows_the_y_down_map_frame() {
        let params = BodyParams::default();
        let mut up = cruising(Pose::new(1.0, 1.0, FRAC_PI_2), 0.04, 0.04);
        up.step(
            WheelCommand::from_twist(0.04, 0.0, 0.08),
            1.0,
            &params,
            &WheelDisturbance::NONE,
        );
        assert!((up.pose.x_m - 1.0).abs() < 1e-12);
        assert!((up.pose.y_m - 0.96).abs() < 1e-12, "{:?}", up.pose);
        let mut left = cruising(Pose::new(1.0, 1.0, std::f64::consts::PI), 0.04, 0.04);
        left.step(
            WheelCommand::from_twist(0.04, 0.0, 0.08),
            1.0,
            &params,
            &WheelDisturbance::NONE,
        );
        assert!((left.pose.x_m - 0.96).abs() < 1e-12 && (left.pose.y_m - 1.0).abs() < 1e-12);
    }

    #[test]
    fn opposite_wheels_spin_in_place_counter_clockwise_when_right_leads() {
        let params = BodyParams::default();
        let start = Pose::new(0.38, 0.28, 0.0);
        let spin = WheelCommand {
            left_mps: -0.02,
            right_mps: 0.02,
        };
        let mut body = Body::at_rest(start);
        for _ in 0..200 {
            body.step(spin, TICK_S, &params, &WheelDisturbance::NONE);
        }
        assert_eq!(body.pose.position(), start.position());
        // Each wheel: 2 s at 0.02 m/s minus the 0.2 s ramp's half, 0.038 m; turn = 2 x 0.038 / b.
        let expected_rad = 2.0 * 0.038 / params.wheel_base_m;
        assert!(
            (body.pose.theta_rad - expected_rad).abs() < 1e-9,
            "{:?}",
            body.pose
        );
        assert!((body.angular_radps(&params) - 0.5).abs() < 1e-12);

        let mut clockwise = Body::at_rest(start);
        let reverse = WheelCommand {
            left_mps: 0.02,
            right_mps: -0.02,
        };
        clockwise.step(reverse, 0.5, &params, &WheelDisturbance::NONE);
        assert!(clockwise.pose.theta_rad < 0.0);
    }

    /// Forward Euler with tiny steps, as an independent reference for the arc formula.
    fn euler(body: Body, command: WheelCommand, duration_s: f64, params: &BodyParams) -> Pose {
        let steps = 200_000;
        let h_s = duration_s / f64::from(steps);
        let (mut left, mut right) = (body.left_mps, body.right_mps);
        let mut pose = body.pose;
        let dv = params.max_wheel_accel_mps2 * h_s;
        for _ in 0..steps {
            left += (command.left_mps - left).clamp(-dv, dv);
            right += (command.right_mps - right).clamp(-dv, dv);
            let v = (left + right) / 2.0;
            let w = (right - left) / params.wheel_base_m;
            pose.x_m += v * pose.theta_rad.cos() * h_s;
            pose.y_m -= v * pose.theta_rad.sin() * h_s;
            pose.theta_rad += w * h_s;
        }
        pose
    }

    #[test]
    fn arc_integration_matches_fine_euler() {
        let params = BodyParams::default();
        let command = WheelCommand {
            left_mps: 0.03,
            right_mps: 0.04,
        };
        let start = Pose::new(0.5, 0.5, 0.3);

        // Constant wheel speeds: one 2 s step is exact.
        let mut one_step = cruising(start, 0.03, 0.04);
        let reference = euler(one_step, command, 2.0, &params);
        one_step.step(command, 2.0, &params, &WheelDisturbance::NONE);
        assert!(one_step.pose.position().distance_m(reference.position()) < 1e-6);
        assert!((one_step.pose.theta_rad - reference.theta_rad).abs() < 1e-6);

        // From rest, through the ramp, in 10 ms ticks.
        let mut ticked = Body::at_rest(start);
        let reference = euler(ticked, command, 2.0, &params);
        for _ in 0..200 {
            ticked.step(command, TICK_S, &params, &WheelDisturbance::NONE);
        }
        let error_m = ticked.pose.position().distance_m(reference.position());
        assert!(error_m < 1e-6, "{error_m} m");
        assert!((ticked.pose.theta_rad - reference.theta_rad).abs() < 1e-6);
    }

    #[test]
    fn wheels_respect_the_acceleration_and_speed_limits() {
        let params = BodyParams::default();
        let max_dv = params.max_wheel_accel_mps2 * TICK_S;
        let mut body = Body::at_rest(Pose::new(0.0, 0.0, 0.0));
        let flat_out = WheelCommand {
            left_mps: 1.0,
            right_mps: -1.0,
        };
        let mut previous = body;
        for tick in 1..=100 {
            body.step(flat_out, TICK_S, &params, &WheelDisturbance::NONE);
            assert!((body.left_mps - previous.left_mps).abs() <= max_dv + 1e-15);
            assert!((body.right_mps - previous.right_mps).abs() <= max_dv + 1e-15);
            assert!(body.left_mps.abs() <= params.max_wheel_speed_mps);
            if tick == 1 {
                assert!((body.left_mps - max_dv).abs() < 1e-15);
            }
            previous = body;
        }
        assert_eq!(body.left_mps, params.max_wheel_speed_mps);
        assert_eq!(body.right_mps, -params.max_wheel_speed_mps);

        // A NaN command is a stop, reached at the same limit.
        let nan = WheelCommand {
            left_mps: f64::NAN,
            right_mps: f64::NAN,
        };
        body.step(nan, TICK_S, &params, &WheelDisturbance::NONE);
        assert!((body.left_mps - (params.max_wheel_speed_mps - max_dv)).abs() < 1e-15);
        for _ in 0..100 {
            body.step(nan, TICK_S, &params, &WheelDisturbance::NONE);
        }
        assert_eq!((body.left_mps, body.right_mps), (0.0, 0.0));
        assert!(body.pose.x_m.is_finite() && body.pose.theta_rad.is_finite());
    }

    #[test]
    fn slipping_left_wheel_veers_left_without_changing_the_steppers() {
        let params = BodyParams::default();
        let mut body = cruising(Pose::new(0.0, 0.0, 0.0), 0.04, 0.04);
        let slip = WheelDisturbance {
            left_gain: 0.9,
            right_gain: 1.0,
        };
        let command = WheelCommand::from_twist(0.04, 0.0, params.wheel_base_m);
        body.step(command, 1.0, &params, &slip);
        assert_eq!((body.left_mps, body.right_mps), (0.04, 0.04));
        assert!((body.pose.theta_rad - 0.004 / 0.08).abs() < 1e-12);
        assert!(body.pose.y_m < 0.0, "veering left on the map is toward -Y");
    }

    #[test]
    fn twist_and_wheels_agree() {
        let params = BodyParams::default();
        let command = WheelCommand::from_twist(0.04, 0.5, params.wheel_base_m);
        assert!((command.left_mps - 0.02).abs() < 1e-15);
        assert!((command.right_mps - 0.06).abs() < 1e-15);
        let body = cruising(
            Pose::new(0.0, 0.0, 0.0),
            command.left_mps,
            command.right_mps,
        );
        assert!((body.linear_mps() - 0.04).abs() < 1e-15);
        assert!((body.angular_radps(&params) - 0.5).abs() < 1e-12);
    }
}
