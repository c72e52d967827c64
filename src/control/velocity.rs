//! The Velocity Control Function of thesis 3.4.1 (Fig. 3.9) as a pure state machine.
//!
//! Each control cycle the caller passes the measured pose; [`VelocityControl::update`] compares
//! it with the current target through the three errors of eqs. 3.3-3.5, takes the transitions
//! those errors call for, and returns the body velocities of the resulting state (eqs. 3.6-3.13).
//! Rotate turns in place toward the target, GoForward drives at nominal speed while steering,
//! Decelerate slows in proportion to the remaining distance, FinalRot turns in place to the
//! target heading, and Stop holds until a different target arrives. Settle (ours) drives a turn
//! that the safety scanner holds along the robot's axis to abeam of its near target first (see
//! [`MotionState::Settle`]).

use std::f64::consts::FRAC_PI_2;
use std::fmt;

use super::params::VelocityParams;
use super::wheels::{wheel_speeds, WheelSpeeds};
use crate::geometry::{wrap_angle_rad, Pose};

/// Targets closer than this (metres, and radians of heading) are the same target: the central
/// resends the whole command list every 80 ms (thesis 3.4), and a resend must not restart the
/// state machine.
const SAME_TARGET_TOLERANCE: f64 = 1e-9;

/// A heading error above this (20 degrees) while driving to a target farther than DIST_DA sends
/// the robot back to Rotate. Far above what GoForward leaves (MAX_ETF and the bearing drift of a
/// straight drive), so only a jump of the pose or the target meets it.
pub const REALIGN_ABOVE_RAD: f64 = 0.35;

/// Settle ends once the target is this close along the robot's axis (metres).
pub const SETTLE_WITHIN_M: f64 = 0.005;

/// A held turn toward a target this close (a link's length on the shop floor, less the
/// smallest gap) first settles along the robot's axis to abeam of it, at any bearing. Such a
/// robot stands off its node, often mid-link facing the way it drove, and a body near the
/// next node (in its circle) can neither turn nor pass it: behind, it backs toward its target
/// (soak case 22936: two robots held each other for 3400 s); ahead or aside, it drives the
/// few centimetres that take its circle clear (soak cases 4 and 1396: held mid-link between
/// two nodes, a robot sent to the farther one held a robot beside the nearer for good).
pub const HELD_TURN_SETTLES_WITHIN_M: f64 = 0.2;

/// A stopped robot farther than this from its target approaches it again: past TOL_FINDIST
/// (where Decelerate counts a stop as arrival), with room for pose noise, and within the
/// central's arrival radius (`central::CentralConfig::arrived_within_m`, 4 cm), so a robot
/// never stands still where the central still waits for it to arrive. DIST_DA (8 cm) was
/// the bound before: heard again 6.8 cm from the rest station it had stopped at offline, a
/// robot held still while the central waited for its arrival (soak case 6805).
pub const REAPPROACH_ABOVE_M: f64 = 0.035;

/// Settle's speed along the robot's axis: a quarter of LINVELNOM, about 1 cm/s, so a cycle of
/// 80 ms moves it 0.8 mm and it stops within [`SETTLE_WITHIN_M`] without overshoot.
pub const SETTLE_SPEED_MPS: f64 = 0.01;

/// The states of Fig. 3.9.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum MotionState {
    Rotate,
    GoForward,
    Decelerate,
    FinalRot,
    /// Ours, not in Fig. 3.9: a turn on the spot that the safety scanner holds (another body
    /// inside the circle the footprint sweeps) while the robot stands off its target drives,
    /// forward or back along its own axis, onto the target first, then turns. Decelerate stops
    /// a robot up to TOL_FINDIST (3 cm) short, and a body 3 cm off a node sweeps 3 cm into the
    /// next one; two robots turning on neighbouring nodes 15.6 cm apart, each short toward the
    /// other, held each other for good (soak cases 12051, 12542).
    Settle,
    #[default]
    Stop,
}

impl MotionState {
    /// Every state; a chain of transitions in one cycle visits each at most once.
    pub const ALL: [MotionState; 6] = [
        MotionState::Rotate,
        MotionState::GoForward,
        MotionState::Decelerate,
        MotionState::FinalRot,
        MotionState::Settle,
        MotionState::Stop,
    ];

    /// The state's name as the thesis spells it (Fig. 3.9).
    pub fn name(self) -> &'static str {
        match self {
            MotionState::Rotate => "Rotate",
            MotionState::GoForward => "Go_Forward",
            MotionState::Decelerate => "Decelerate",
            MotionState::FinalRot => "Final_Rot",
            MotionState::Settle => "Settle",
            MotionState::Stop => "Stop",
        }
    }
}

impl MotionState {
    /// The state in an operator's words (the console's robot list).
    pub fn words(self) -> &'static str {
        match self {
            MotionState::Rotate => "turning",
            MotionState::GoForward => "driving",
            MotionState::Decelerate => "slowing",
            MotionState::FinalRot => "final turn",
            MotionState::Settle => "settling",
            MotionState::Stop => "stopped",
        }
    }
}

impl fmt::Display for MotionState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The three errors of thesis eqs. 3.3-3.5, angles wrapped into (-pi, pi].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetErrors {
    /// erro_theta, eq. 3.3: robot heading minus the bearing to the target (positive: the robot
    /// points counter-clockwise of the target, so it must turn clockwise).
    pub heading_rad: f64,
    /// erro_dist, eq. 3.4.
    pub distance_m: f64,
    /// erro_theta_f, eq. 3.5: target heading minus robot heading (note the opposite order to
    /// eq. 3.3; positive: the robot must turn counter-clockwise).
    pub final_heading_rad: f64,
}

impl TargetErrors {
    pub fn between(robot: Pose, target: Pose) -> Self {
        let dx_m = target.x_m - robot.x_m;
        let dy_m = target.y_m - robot.y_m;
        // Eq. 3.3 writes Atan2(ytarget - yrobot, ...), which holds in a Y-up frame. The map's Y
        // points down (Fig. 3.5) while theta is counter-clockwise as seen on the map, so "up" is
        // +pi/2 and the Y difference enters negated, as in `Heading::of_displacement`.
        let bearing_rad = (-dy_m).atan2(dx_m);
        Self {
            heading_rad: wrap_angle_rad(robot.theta_rad - bearing_rad),
            distance_m: dx_m.hypot(dy_m),
            final_heading_rad: wrap_angle_rad(target.theta_rad - robot.theta_rad),
        }
    }
}

/// One cycle's output: body velocities and the state that produced them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityCommand {
    pub linear_mps: f64,
    /// Counter-clockwise as seen on the map.
    pub angular_radps: f64,
    pub state: MotionState,
}

impl VelocityCommand {
    /// The wheel speeds for this command (thesis eqs. 3.1-3.2).
    pub fn wheel_speeds(self, params: &VelocityParams) -> WheelSpeeds {
        wheel_speeds(self.linear_mps, self.angular_radps, params.wheel_base_m)
    }
}

/// The Velocity Control Function for one robot: its target and its state in Fig. 3.9.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VelocityControl {
    state: MotionState,
    target: Option<Pose>,
    /// Whether the last command turned on the spot and the scanner held it (see
    /// [`VelocityControl::scanner_held`]).
    turn_held: bool,
    /// Whether the last command turned on the spot.
    turning: bool,
}

impl VelocityControl {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn state(&self) -> MotionState {
        self.state
    }

    pub fn target(&self) -> Option<Pose> {
        self.target
    }

    /// Aims at `target`. A different target starts over in Rotate, as Fig. 3.9 does on a new
    /// target; the first `update` then moves on at once to the state the errors call for. The
    /// same target again (the 80 ms resend) leaves the state machine where it is.
    pub fn set_target(&mut self, target: Pose) {
        if self
            .target
            .is_some_and(|current| same_target(current, target))
        {
            return;
        }
        self.target = Some(target);
        self.state = MotionState::Rotate;
    }

    /// The safety scanner's report for the cycle just driven: `held` when it cut the drives
    /// (an industrial scanner's "protective field interrupted" output). Only a held turn on the
    /// spot matters here: it may send the robot to Settle.
    pub fn scanner_held(&mut self, held: bool) {
        self.turn_held = held && self.turning;
    }

    /// Drops the target; the robot stops.
    pub fn clear(&mut self) {
        self.target = None;
        self.state = MotionState::Stop;
    }

    /// One control cycle at the measured `pose`.
    pub fn update(&mut self, pose: Pose, params: &VelocityParams) -> VelocityCommand {
        let turn_held = std::mem::take(&mut self.turn_held);
        let Some(target) = self.target else {
            self.state = MotionState::Stop;
            self.turning = false;
            return command(MotionState::Stop, 0.0, 0.0);
        };
        let errors = TargetErrors::between(pose, target);
        // A held turn is settled only once per report: Settle drives, so the next report says
        // nothing about turning, and the chain below cannot go back to Settle on the same one.
        if turn_held && should_settle(self.state, &errors) {
            self.state = MotionState::Settle;
        }
        // Several transitions may hold at once (a new target already within DIST_DA goes
        // Rotate -> GoForward -> Decelerate); follow them, at most one per state, so a bad
        // parameter set cannot loop.
        for _ in MotionState::ALL {
            match next_state(self.state, &errors, params) {
                Some(next) => self.state = next,
                None => break,
            }
        }
        let (linear_mps, angular_radps) = velocities(self.state, &errors, params);
        self.turning = linear_mps == 0.0 && angular_radps != 0.0;
        command(self.state, linear_mps, angular_radps)
    }
}

fn command(state: MotionState, linear_mps: f64, angular_radps: f64) -> VelocityCommand {
    VelocityCommand {
        linear_mps,
        angular_radps,
        state,
    }
}

fn same_target(a: Pose, b: Pose) -> bool {
    (a.x_m - b.x_m).abs() <= SAME_TARGET_TOLERANCE
        && (a.y_m - b.y_m).abs() <= SAME_TARGET_TOLERANCE
        && wrap_angle_rad(a.theta_rad - b.theta_rad).abs() <= SAME_TARGET_TOLERANCE
}

/// Whether a turn in `state` that the scanner held should first settle onto the target: only
/// the turns at a target no farther than `HELD_TURN_SETTLES_WITHIN_M` (FinalRot's always is),
/// so Settle drives at most that far along a heading that may not be the link's, and only when
/// the target is off along the axis.
fn should_settle(state: MotionState, errors: &TargetErrors) -> bool {
    let near = match state {
        MotionState::FinalRot => true,
        MotionState::Rotate => errors.distance_m < HELD_TURN_SETTLES_WITHIN_M,
        _ => false,
    };
    near && along_axis_m(errors).abs() > SETTLE_WITHIN_M
}

/// How far ahead of the robot (negative: behind) the target lies along its axis.
fn along_axis_m(errors: &TargetErrors) -> f64 {
    errors.distance_m * errors.heading_rad.cos()
}

/// The transition out of `state` that the errors call for, if any (Fig. 3.9).
fn next_state(
    state: MotionState,
    errors: &TargetErrors,
    params: &VelocityParams,
) -> Option<MotionState> {
    let arrived = errors.distance_m < params.tol_findist_m;
    let within_da = errors.distance_m < params.dist_da_m;
    // Overshoot guard (ours, not in Fig. 3.9): a target behind a translating robot means it drove
    // past; the forward laws would carry it further away while they turn, so rotate in place.
    let target_behind = errors.heading_rad.abs() > FRAC_PI_2;
    // Ours too: a target well off the bow and farther than DIST_DA (a fresh camera pose after an
    // estimate drifted offline) is turned to on the spot first. Arcing to it at WNOM swings the
    // tail a body's width off the link (soak case 437: back from a silence 5 cm off its line,
    // a robot arced into a neighbour resting on the next node).
    let off_the_bow =
        errors.heading_rad.abs() > REALIGN_ABOVE_RAD && errors.distance_m > params.dist_da_m;
    match state {
        // Checked first: at the target the bearing is meaningless, so a rotate-only plan step
        // (target at the robot's own position) goes straight to the final rotation.
        MotionState::Rotate if arrived => Some(MotionState::FinalRot),
        // Facing the target within MAX_ETF: drive, slowing at once if already within DIST_DA.
        MotionState::Rotate if errors.heading_rad.abs() < params.max_etf_rad => {
            Some(if within_da {
                MotionState::Decelerate
            } else {
                MotionState::GoForward
            })
        }
        MotionState::GoForward | MotionState::Decelerate
            if !arrived && (target_behind || off_the_bow) =>
        {
            Some(MotionState::Rotate)
        }
        MotionState::GoForward if within_da => Some(MotionState::Decelerate),
        MotionState::Decelerate if arrived => Some(MotionState::FinalRot),
        MotionState::FinalRot if errors.final_heading_rad.abs() < params.theta_da_rad => {
            Some(MotionState::Stop)
        }
        // Settled (or the target moved away along the axis): turn again, from Rotate, which
        // goes on to FinalRot at once if the target is reached.
        MotionState::Settle if along_axis_m(errors).abs() <= SETTLE_WITHIN_M => {
            Some(MotionState::Rotate)
        }
        // Ours, not in Fig. 3.9: stopped farther than `REAPPROACH_ABOVE_M` from its target, the
        // robot is not where it thought it stopped (a fresh camera pose corrected an estimate
        // that drifted offline, or it was pushed): it approaches again. Closer, Stop holds
        // whatever the pose noise says. Without this the same target, resent every cycle, left
        // it stopped short for good, and the central waited for its arrival (fault-mission
        // seed 1346: 10.6 cm short of node 21).
        MotionState::Stop if errors.distance_m > REAPPROACH_ABOVE_M => Some(MotionState::Rotate),
        _ => None,
    }
}

/// Linear and angular velocity of `state` (thesis eqs. 3.6-3.13).
fn velocities(state: MotionState, errors: &TargetErrors, params: &VelocityParams) -> (f64, f64) {
    let wnom = params.angular_speed_radps;
    let bounded = |w: f64| w.clamp(-wnom, wnom);
    match state {
        // Eqs. 3.6-3.7: the sign that turns the short way; erro_theta > 0 means clockwise.
        MotionState::Rotate => {
            let sign = if errors.heading_rad > 0.0 { -1.0 } else { 1.0 };
            (0.0, sign * wnom)
        }
        // Eqs. 3.8-3.9: erro_theta is robot minus bearing, so the minus steers toward the target.
        MotionState::GoForward => (
            params.linear_speed_mps,
            bounded(-params.gain_fwd_per_s * errors.heading_rad),
        ),
        // Eqs. 3.10-3.11. The ratio is capped at 1 so a pose jump back past DIST_DA cannot ask
        // for more than the nominal speed.
        MotionState::Decelerate => (
            params.linear_speed_mps * (errors.distance_m / params.dist_da_m).min(1.0),
            bounded(-params.gain_da_per_s * errors.heading_rad),
        ),
        // Eqs. 3.12-3.13: erro_theta_f is target minus robot, so no minus here.
        MotionState::FinalRot => (
            0.0,
            bounded(params.gain_da_per_s * errors.final_heading_rad),
        ),
        // Straight along the axis toward the target, forward or back.
        MotionState::Settle => (SETTLE_SPEED_MPS.copysign(along_axis_m(errors)), 0.0),
        MotionState::Stop => (0.0, 0.0),
    }
}

#[cfg(test)]
#[path = "velocity_tests.rs"]
mod tests;
