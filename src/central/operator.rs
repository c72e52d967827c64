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
    #[error("R{0} is held already: release it first")]
    AlreadyHeld(RobotId),
    #[error("R{0} is not held")]
    NotHeld(RobotId),
    #[error("R{0} has finished its mission: it is at rest already")]
    AtRest(RobotId),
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

    /// The mission's time at `now_s` on this central's clock: the same as `now_s` until a
    /// resume from a journal, then counting on from the mission's start across restarts (the
    /// time consoles show).
    pub fn mission_time_s(&self, now_s: f64) -> f64 {
        now_s + self.mission_clock_offset_s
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

    /// Holds `robot` at the node it is on: it is planned with no goals (a wait in place), so
    /// the others are planned around it, and the watchdog and the stall retry leave it alone
    /// until [`Central::release`]. Its goals stay. Refused for a silent robot (no list could
    /// reach it); a failed plan leaves it unheld.
    pub fn hold(&mut self, robot: RobotId, now_s: f64) -> Result<(), OperatorError> {
        self.set_hold(robot, true, now_s)
    }

    /// Lets a held robot go on with its goals, and replans at once. A failed plan keeps it
    /// held.
    pub fn release(&mut self, robot: RobotId, now_s: f64) -> Result<(), OperatorError> {
        self.set_hold(robot, false, now_s)
    }

    fn set_hold(&mut self, robot: RobotId, held: bool, now_s: f64) -> Result<(), OperatorError> {
        // Holding needs a list to reach the robot; releasing a silent one only lets it go.
        let i = if held {
            self.operable(robot)?
        } else {
            self.index(robot)?
        };
        if self.robots[i].held_by_operator == held {
            return Err(if held {
                OperatorError::AlreadyHeld(robot)
            } else {
                OperatorError::NotHeld(robot)
            });
        }
        self.robots[i].held_by_operator = held;
        if let Err(error) = self.replan(ReplanCause::Operator, now_s) {
            self.robots[i].held_by_operator = !held;
            return Err(error.into());
        }
        Ok(())
    }

    /// Withdraws `robot` from its work: the workstations it has still to visit are dropped
    /// and it goes to its rest station (its last goal), at once. A held robot stays held
    /// until released. Refused for a silent or finished robot; a failed plan keeps its goals.
    pub fn withdraw(&mut self, robot: RobotId, now_s: f64) -> Result<(), OperatorError> {
        let i = self.operable(robot)?;
        let track = &mut self.robots[i];
        if track.done {
            return Err(OperatorError::AtRest(robot));
        }
        let before = track.goals.clone();
        track.goals = track.goals.last().copied().into_iter().collect();
        if let Err(error) = self.replan(ReplanCause::Operator, now_s) {
            self.robots[i].goals = before;
            return Err(error.into());
        }
        Ok(())
    }

    fn index(&self, robot: RobotId) -> Result<usize, OperatorError> {
        self.robots
            .iter()
            .position(|r| r.id == robot)
            .ok_or(OperatorError::UnknownRobot(robot))
    }

    /// A robot an operator's new plan can reach: in the mission and heard.
    fn operable(&self, robot: RobotId) -> Result<usize, OperatorError> {
        let i = self.index(robot)?;
        if self.robots[i].is_silent() {
            return Err(OperatorError::RobotSilent(robot));
        }
        Ok(i)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::load_mission;
    use std::path::Path;

    fn test_a() -> Central {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/test-a.toml");
        let (mission, map) = load_mission(&path, None).expect("mission loads");
        let mut central = Central::new(map, &mission, 0.0).expect("plans");
        // Heard at their start poses: a robot never heard is planned around, not for.
        let poses: Vec<_> = central.robots().iter().map(|t| (t.id, t.pose)).collect();
        for (id, pose) in poses {
            central.localise(id, pose, 0.4);
        }
        central
    }

    fn nodes_of(central: &Central, robot: RobotId) -> Vec<NodeIdx> {
        let track = central.robots().iter().find(|t| t.id == robot).unwrap();
        track.steps.iter().map(|s| s.node).collect()
    }

    /// A held robot waits on its node and no other robot's plan passes through it; released,
    /// it is planned to its goals again, which it kept meanwhile.
    #[test]
    fn a_held_robot_waits_on_its_node_and_the_others_are_planned_around_it() {
        let mut central = test_a();
        let r2 = RobotId(2);
        let node = central.robots()[1].node;
        let goals = central.robots()[1].goals.clone();
        assert!(
            nodes_of(&central, r2).iter().any(|&n| n != node),
            "R2 moves"
        );
        central.hold(r2, 0.45).expect("held");
        assert!(nodes_of(&central, r2).iter().all(|&n| n == node));
        assert_eq!(central.robots()[1].goals, goals, "its goals stay");
        for other in [RobotId(1), RobotId(3)] {
            assert!(
                !nodes_of(&central, other).contains(&node),
                "{other} avoids it"
            );
        }
        assert_eq!(central.hold(r2, 0.46), Err(OperatorError::AlreadyHeld(r2)));
        central.release(r2, 0.47).expect("released");
        assert!(
            nodes_of(&central, r2).iter().any(|&n| n != node),
            "R2 moves again"
        );
        assert_eq!(central.release(r2, 0.48), Err(OperatorError::NotHeld(r2)));
        assert_eq!(
            central.hold(RobotId(9), 0.49),
            Err(OperatorError::UnknownRobot(RobotId(9)))
        );
    }

    /// A withdrawn robot keeps only its rest station as a goal and is planned straight there.
    #[test]
    fn a_withdrawn_robot_goes_to_its_rest_station() {
        let mut central = test_a();
        let r1 = RobotId(1);
        let rest = *central.robots()[0].goals.last().unwrap();
        assert!(central.robots()[0].goals.len() > 1);
        central.withdraw(r1, 0.45).expect("withdrawn");
        assert_eq!(central.robots()[0].goals, vec![rest]);
        assert_eq!(nodes_of(&central, r1).last(), Some(&rest));
    }
}
