//! Plan time and plan steps. One step is one time layer of TEA*: a move along one link, a
//! rotation by 45 or 90 degrees, or a wait (thesis 3.4.4: a link crossing and a quarter turn
//! take about the same time).

use crate::geometry::Heading;
use crate::map::NodeIdx;
use std::fmt;

/// A time layer k of the plan, counted from the replan that made it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Step(pub u32);

impl fmt::Display for Step {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// What a robot does to reach a plan step from the one before it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// The robot's state when the plan was made (k = 0).
    Start,
    Wait,
    Rotate,
    Move,
}

impl Action {
    pub fn name(self) -> &'static str {
        match self {
            Action::Start => "start",
            Action::Wait => "wait",
            Action::Rotate => "rotate",
            Action::Move => "move",
        }
    }
}

/// Where a robot is, facing which way, at time layer `k`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlanStep {
    pub k: Step,
    pub node: NodeIdx,
    pub heading: Heading,
    pub action: Action,
}
