//! Thresholds, gains and speeds of the Velocity Control Function (thesis 3.4.1, 3.4.4).
//!
//! Where the thesis gives a value (3.4.4: TOL_FINDIST, THETA_DA, the nominal linear speed) it is
//! used as is. Where it does not (MAX_ETF, DIST_DA, GAIN_FWD, GAIN_DA, the wheel base b), the
//! value is chosen so that the closed loop reproduces the step times the thesis measured
//! (Tables 3.1 and 3.2); `closed_loop_tests` checks those times.

use crate::mission::Kinematics;

/// LINVELNOM: 800 steps/s of the stepper motors, 4.09 cm/s (thesis 3.4.3, 3.4.4).
pub const LINVELNOM_MPS: f64 = 0.0409;

/// WNOM. The thesis's own figure ("125 rad/sec", 3.4.4) cannot be a body rate for a robot that
/// needs about 4.3 s per quarter turn; 0.4 rad/s is the mission files' default (`Kinematics`).
pub const WNOM_RADPS: f64 = 0.4;

/// TOL_FINDIST: distance under which the robot stops translating (thesis 3.4.4).
pub const TOL_FINDIST_M: f64 = 0.03;

/// THETA_DA: final heading tolerance, 5 degrees (thesis 3.4.4).
pub const THETA_DA_RAD: f64 = 0.087;

/// MAX_ETF (not given): 3 degrees. It must exceed the turn made in one 80 ms control cycle at
/// WNOM (0.032 rad), or Rotate could step over the window and oscillate; and it must be small,
/// because GoForward drives off at full speed and corrects only a small residual.
pub const MAX_ETF_RAD: f64 = 0.052;

/// DIST_DA (not given): 8 cm. Eq. 3.10 slows the robot in proportion to the remaining distance,
/// so the last DIST_DA take DIST_DA / LINVELNOM x ln(DIST_DA / TOL_FINDIST) seconds; 8 cm puts a
/// 0.2 m link at about 4.85 s, against the thesis's measured 4.97 s (Table 3.1).
pub const DIST_DA_M: f64 = 0.08;

/// GAIN_FWD (not given), per second: eq. 3.9 at full speed. The bearing to the target turns at
/// up to LINVELNOM / distance per radian of error, so the gain must beat that down to DIST_DA
/// (0.5 /s); 2 /s corrects a MAX_ETF residual within about half a second.
pub const GAIN_FWD_PER_S: f64 = 2.0;

/// GAIN_DA (not given), per second: eqs. 3.11 and 3.13. In the final rotation the robot turns at
/// WNOM until the error falls to WNOM / GAIN_DA, then slows exponentially to THETA_DA; 1.1 /s puts
/// a quarter turn at about 4.3 s, the thesis's measured 4.29 s (Table 3.2). It also exceeds the
/// 0.5 /s bearing drift of Decelerate (see `GAIN_FWD_PER_S`).
pub const GAIN_DA_PER_S: f64 = 1.1;

/// b of eqs. 3.1-3.2 (not given): the robots measure 11 cm x 9 cm (thesis 3.2.1), so the wheels sit
/// about 8 cm apart.
pub const WHEEL_BASE_M: f64 = 0.08;

/// The tunables of the Velocity Control Function. The state machine assumes
/// `tol_findist_m < dist_da_m` and `max_etf_rad < pi / 2` (the overshoot guard's threshold).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityParams {
    /// LINVELNOM, eq. 3.8.
    pub linear_speed_mps: f64,
    /// WNOM, eq. 3.7; also the bound on the proportional turn rates of eqs. 3.9, 3.11 and 3.13,
    /// which the thesis leaves unbounded, so no state asks the motors for more than Rotate does.
    pub angular_speed_radps: f64,
    /// MAX_ETF: heading error under which Rotate hands over to GoForward.
    pub max_etf_rad: f64,
    /// DIST_DA: distance under which GoForward hands over to Decelerate.
    pub dist_da_m: f64,
    /// TOL_FINDIST: distance under which translation ends and FinalRot starts.
    pub tol_findist_m: f64,
    /// THETA_DA: final heading error under which FinalRot ends in Stop.
    pub theta_da_rad: f64,
    /// GAIN_FWD, eq. 3.9.
    pub gain_fwd_per_s: f64,
    /// GAIN_DA, eqs. 3.11 and 3.13.
    pub gain_da_per_s: f64,
    /// b, eqs. 3.1-3.2.
    pub wheel_base_m: f64,
}

impl Default for VelocityParams {
    fn default() -> Self {
        Self {
            linear_speed_mps: LINVELNOM_MPS,
            angular_speed_radps: WNOM_RADPS,
            max_etf_rad: MAX_ETF_RAD,
            dist_da_m: DIST_DA_M,
            tol_findist_m: TOL_FINDIST_M,
            theta_da_rad: THETA_DA_RAD,
            gain_fwd_per_s: GAIN_FWD_PER_S,
            gain_da_per_s: GAIN_DA_PER_S,
            wheel_base_m: WHEEL_BASE_M,
        }
    }
}

impl VelocityParams {
    /// The defaults with a mission's nominal speeds (Test C raises WNOM by 25 %, thesis 4.1.1.3).
    pub fn from_kinematics(kinematics: &Kinematics) -> Self {
        Self {
            linear_speed_mps: kinematics.linear_speed_mps,
            angular_speed_radps: kinematics.angular_speed_radps,
            ..Self::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_values_and_mission_speeds() {
        let p = VelocityParams::default();
        assert_eq!((p.tol_findist_m, p.theta_da_rad), (0.03, 0.087));
        assert!(p.tol_findist_m < p.dist_da_m && p.max_etf_rad < std::f64::consts::FRAC_PI_2);
        let test_c = Kinematics {
            linear_speed_mps: 0.0409,
            angular_speed_radps: 0.5,
        };
        let q = VelocityParams::from_kinematics(&test_c);
        assert_eq!(q.angular_speed_radps, 0.5);
        assert_eq!(q.gain_da_per_s, p.gain_da_per_s);
    }
}
