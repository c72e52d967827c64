//! Differential-drive kinematics (thesis eqs. 3.1-3.2) and the stepper-motor speed unit.
//!
//! Frame: theta is counter-clockwise as seen on the map (`geometry`), so a positive angular
//! velocity turns the robot to its left, and turning left needs the RIGHT wheel faster:
//! right = v + w b / 2, left = v - w b / 2. Eqs. 3.1-3.2 print the opposite signs (M0, the left
//! motor, = v + w b / 2). With the thesis's own eq. 3.9 (w = -GAIN_FWD x erro_theta, which only
//! steers toward the target if w is counter-clockwise-positive) those signs would steer away, so
//! they must reflect the robots' motor wiring or channel labels, not the body kinematics. We keep
//! the physical convention here; mapping wheels to motor channels belongs to the robot link.

use super::params::LINVELNOM_MPS;

/// 800 steps/s of the stepper motors move a wheel rim 4.09 cm/s (thesis 3.4.3).
const STEPS_PER_SECOND_AT_LINVELNOM: f64 = 800.0;

/// Rim speeds of the two wheels, positive forward.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelSpeeds {
    pub left_mps: f64,
    pub right_mps: f64,
}

/// The body velocity of a differential-drive robot: forward speed and counter-clockwise turn rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyVelocity {
    pub linear_mps: f64,
    pub angular_radps: f64,
}

/// Wheel rim speeds for a body velocity; `wheel_base_m` is b, the distance between the wheels
/// (thesis eqs. 3.1-3.2, with the signs of the module doc).
pub fn wheel_speeds(linear_mps: f64, angular_radps: f64, wheel_base_m: f64) -> WheelSpeeds {
    let half_difference_mps = angular_radps * wheel_base_m / 2.0;
    WheelSpeeds {
        left_mps: linear_mps - half_difference_mps,
        right_mps: linear_mps + half_difference_mps,
    }
}

/// The inverse of [`wheel_speeds`]: the body velocity that two wheel speeds produce.
/// A zero wheel base yields an infinite or NaN turn rate, as the geometry does.
pub fn body_velocity(left_mps: f64, right_mps: f64, wheel_base_m: f64) -> BodyVelocity {
    BodyVelocity {
        linear_mps: (left_mps + right_mps) / 2.0,
        angular_radps: (right_mps - left_mps) / wheel_base_m,
    }
}

/// A rim speed in stepper steps per second (800 steps/s = 4.09 cm/s, thesis 3.4.3).
pub fn steps_per_second(speed_mps: f64) -> f64 {
    speed_mps * STEPS_PER_SECOND_AT_LINVELNOM / LINVELNOM_MPS
}

/// The inverse of [`steps_per_second`].
pub fn speed_mps_of_steps_per_second(steps_per_second: f64) -> f64 {
    steps_per_second * LINVELNOM_MPS / STEPS_PER_SECOND_AT_LINVELNOM
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turning_left_drives_the_right_wheel_faster() {
        let w = wheel_speeds(0.0, 0.4, 0.08);
        assert!((w.right_mps - 0.016).abs() < 1e-12);
        assert!((w.left_mps + 0.016).abs() < 1e-12);
        let straight = wheel_speeds(0.0409, 0.0, 0.08);
        assert_eq!(straight.left_mps, straight.right_mps);
    }

    #[test]
    fn wheel_speeds_round_trip_through_body_velocity() {
        for (v, w) in [(0.0409, 0.0), (0.0, 0.4), (0.02, -0.3), (-0.01, 0.25)] {
            let wheels = wheel_speeds(v, w, 0.08);
            let body = body_velocity(wheels.left_mps, wheels.right_mps, 0.08);
            assert!((body.linear_mps - v).abs() < 1e-12, "{v} {w}: {body:?}");
            assert!((body.angular_radps - w).abs() < 1e-12, "{v} {w}: {body:?}");
        }
    }

    #[test]
    fn nominal_speed_is_800_steps_per_second() {
        assert!((steps_per_second(0.0409) - 800.0).abs() < 1e-9);
        assert!((speed_mps_of_steps_per_second(800.0) - 0.0409).abs() < 1e-12);
        assert!((speed_mps_of_steps_per_second(steps_per_second(0.013)) - 0.013).abs() < 1e-12);
        assert!((steps_per_second(-0.0409) + 800.0).abs() < 1e-9);
    }
}
