//! What an operator at the console may ask of the Central Control Module besides its own cycle:
//! a replan now, one more station for a robot, and read access to what the console draws (the
//! map, the locked nodes, each robot's Recovery Mode timer). Pure like the rest of the central:
//! the caller passes the time in.

use super::{Central, ReplanCause};
use crate::map::{Map, NodeIdx};
use crate::mission::RobotId;
use crate::plan::PlanError;

/// Why an operator's request was refused; the console shows it and nothing changes.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OperatorError {
    #[error("there is no robot R{0} in this mission")]
    UnknownRobot(RobotId),
    /// A silent robot hears no new list, so a new goal could not reach it (thesis 4.2).
    #[error("R{0} is silent: a new goal could not reach it")]
    RobotSilent(RobotId),
    #[error("no plan: {0}")]
    Plan(#[from] PlanError),
}

/// A robot's Recovery Mode (thesis 5.1) as the central keeps it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecoveryTimer {
    /// When the timer runs out (set while the robot is silent or on its recovery path).
    pub deadline_s: Option<f64>,
    /// The robot is on a recovery path or rests at its end.
    pub active: bool,
}

impl Central {
    /// The map the central plans on.
    pub fn map(&self) -> &Map {
        &self.map
    }

    /// The nodes locked in the last plan (faults, silent robots' reservations).
    pub fn locked_nodes(&self) -> &[NodeIdx] {
        &self.locked
    }

    /// Robot `robot`'s Recovery Mode timer, if the robot is in the mission.
    pub fn recovery_timer(&self, robot: RobotId) -> Option<RecoveryTimer> {
        let i = self.robots.iter().position(|r| r.id == robot)?;
        let recovery = &self.recovery[i];
        Some(RecoveryTimer {
            deadline_s: recovery.deadline_s,
            active: self.robots[i].link.recovering(),
        })
    }

    /// Replans the fleet now, from where every robot stands, as the supervision would (an
    /// operator stepping through replans). A failure keeps the old plans.
    pub fn force_replan(&mut self, now_s: f64) -> Result<(), PlanError> {
        self.replan(ReplanCause::Operator, now_s)
    }

    /// Adds the station at `station` to `robot`'s mission, before its rest station (so it
    /// returns to rest afterwards), and replans at once. A finished robot goes there and comes
    /// back to where it rests. Refused for a silent robot; a failed plan leaves its goals as
    /// they were.
    pub fn send_to_station(
        &mut self,
        robot: RobotId,
        station: NodeIdx,
        now_s: f64,
    ) -> Result<(), OperatorError> {
        let i = self
            .robots
            .iter()
            .position(|r| r.id == robot)
            .ok_or(OperatorError::UnknownRobot(robot))?;
        let track = &mut self.robots[i];
        if track.is_silent() {
            return Err(OperatorError::RobotSilent(robot));
        }
        let before = (track.goals.clone(), track.done, track.done_at_s);
        if track.done {
            let rest = track.node;
            track.reopen(vec![station, rest]);
        } else {
            let at = track.goals.len().saturating_sub(1);
            track.goals.insert(at, station);
        }
        if let Err(error) = self.replan(ReplanCause::Operator, now_s) {
            let track = &mut self.robots[i];
            (track.goals, track.done, track.done_at_s) = before;
            return Err(error.into());
        }
        Ok(())
    }
}
