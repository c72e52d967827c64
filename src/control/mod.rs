//! The Robot Control Module (thesis 3.4): the control laws that lead one robot to the next step
//! of its command list. This module is pure: it reads no clock and does no I/O; the caller passes
//! the measured pose each cycle (every 80 ms on the thesis's robots, 3.4.2) and turns the
//! returned body velocities into wheel or stepper speeds with [`wheel_speeds`] and
//! [`steps_per_second`].
//!
//! - [`params`]: the thresholds and gains of the Velocity Control Function, with thesis defaults.
//! - [`velocity`]: the Velocity Control Function of thesis 3.4.1 / Fig. 3.9 as a state machine.
//! - [`wheels`]: differential-drive kinematics (thesis eqs. 3.1-3.2) and stepper units.
//! - [`executor`]: the per-robot command-list executor, online (3.4.2) and offline (3.4.3).

pub mod executor;
pub mod params;
pub mod recovery;
pub mod velocity;
pub mod wheels;

#[cfg(test)]
mod closed_loop_tests;

pub use executor::{
    CommandList, ControlOutput, ExecutorParams, LinkMode, RobotController, TargetStep,
};
pub use params::VelocityParams;
pub use velocity::{MotionState, TargetErrors, VelocityCommand, VelocityControl};
pub use wheels::{
    body_velocity, speed_mps_of_steps_per_second, steps_per_second, BodyVelocity, WheelSpeeds,
};
