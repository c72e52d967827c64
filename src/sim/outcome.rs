//! How a run ended, in one word and with the robots that kept it from completing. Every run
//! ends in exactly one `Outcome`, so a failure is never hidden in an average: a run whose
//! tasks are all but one robot's rest arrival is not `complete`.

use crate::map::NodeIdx;
use crate::mission::RobotId;

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Outcome {
    /// Every robot visited its workstations and stands at its rest station.
    Complete,
    /// Two robot bodies touched (safety, first whatever else happened).
    Collision,
    /// A robot was still silent at the end: the central cannot know where it is or bring it
    /// back.
    Stranded,
    /// No robot completed a step for the deadlock time while some robot still had goals.
    Deadlock,
    /// The run hit its time limit with robots still at work.
    Timeout,
}

impl Outcome {
    /// Every outcome, in the order reports list them.
    pub const ALL: [Outcome; 5] = [
        Outcome::Complete,
        Outcome::Collision,
        Outcome::Stranded,
        Outcome::Deadlock,
        Outcome::Timeout,
    ];

    /// The name in reports (`"outcome"` in `agv run --format json`).
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Complete => "complete",
            Outcome::Collision => "collision",
            Outcome::Stranded => "stranded",
            Outcome::Deadlock => "deadlock",
            Outcome::Timeout => "timeout",
        }
    }

    pub fn is_failure(self) -> bool {
        self != Outcome::Complete
    }

    /// The outcome of a run that ended with these facts. A collision comes first, then a
    /// completed mission, then a robot left silent, then the deadlock rule, then the clock.
    pub fn judge(collisions: u64, all_done: bool, any_silent: bool, deadlocked: bool) -> Self {
        if collisions > 0 {
            Outcome::Collision
        } else if all_done {
            Outcome::Complete
        } else if any_silent {
            Outcome::Stranded
        } else if deadlocked {
            Outcome::Deadlock
        } else {
            Outcome::Timeout
        }
    }
}

/// Why a robot had not finished when the run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StuckReason {
    /// Silent: the central has not heard it since `since_s`.
    Silent,
    /// Heard, with goals left, and no step completed since `since_s`.
    NoProgress,
    /// Still at work when the run's time ran out (its last step at `since_s`).
    Unfinished,
}

impl StuckReason {
    pub fn name(self) -> &'static str {
        match self {
            StuckReason::Silent => "silent",
            StuckReason::NoProgress => "no_progress",
            StuckReason::Unfinished => "unfinished",
        }
    }
}

/// A robot that had not finished its mission when the run ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StuckRobot {
    pub robot: RobotId,
    /// Where the central had it last.
    pub node: NodeIdx,
    /// Since when: its last pose if silent, else its last completed step (0 if none).
    pub since_s: f64,
    pub reason: StuckReason,
}

impl StuckRobot {
    /// "R2 on n2 since 101.3 s (no step completed)", for the console and the table.
    pub fn describe(&self, node_id: u32) -> String {
        let what = match self.reason {
            StuckReason::Silent => "silent",
            StuckReason::NoProgress => "no step completed",
            StuckReason::Unfinished => "unfinished at the time limit",
        };
        format!(
            "R{} on n{node_id} since {:.1} s ({what})",
            self.robot.0, self.since_s
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_collision_outranks_everything_and_a_silent_robot_outranks_the_deadlock_rule() {
        assert_eq!(Outcome::judge(1, true, false, false), Outcome::Collision);
        assert_eq!(Outcome::judge(0, true, false, false), Outcome::Complete);
        assert_eq!(Outcome::judge(0, false, true, true), Outcome::Stranded);
        assert_eq!(Outcome::judge(0, false, false, true), Outcome::Deadlock);
        assert_eq!(Outcome::judge(0, false, false, false), Outcome::Timeout);
        assert!(!Outcome::Complete.is_failure());
        assert!(Outcome::ALL[1..].iter().all(|o| o.is_failure()));
    }

    #[test]
    fn a_stuck_robot_is_told_with_its_node_time_and_reason() {
        let stuck = StuckRobot {
            robot: RobotId(2),
            node: NodeIdx(7),
            since_s: 101.26,
            reason: StuckReason::NoProgress,
        };
        assert_eq!(
            stuck.describe(2),
            "R2 on n2 since 101.3 s (no step completed)"
        );
    }
}
