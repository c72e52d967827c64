//! The robot's own Recovery Mode (thesis 5.1, as the thesis calls ideal): the Robot Control
//! Module holds the map, the mission's stations and the same deterministic planner as the
//! central. When it has run its last command list offline and is still silent once the timer
//! runs out, it plans the shift of rest station by itself with the same function the central
//! uses to predict it (`supervise::recovery`), so the two agree without a packet.

use super::executor::TargetStep;
use crate::geometry::{Heading, Point, Pose};
use crate::map::{Map, NodeIdx};
use crate::plan::Planner;
use crate::supervise::recovery::RecoveryRules;

/// A silent robot waits this much past the end of its last list's time slots before it plans
/// by itself, so the central, whose own timer starts a little later (three missed camera
/// cycles against four missed command cycles), has locked the path first.
pub const RECOVERY_MARGIN_S: f64 = 1.0;

/// One path the robot planned for itself.
#[derive(Clone, Debug, PartialEq)]
pub struct RecoveryRecord {
    pub t_s: f64,
    pub from: NodeIdx,
    pub station: NodeIdx,
    /// The path's nodes and headings, k = 0 first.
    pub steps: Vec<(NodeIdx, Heading)>,
}

/// What the robot carries for Recovery Mode.
pub struct RobotRecovery {
    map: Map,
    planner: Planner,
    rules: RecoveryRules,
    tried: Vec<NodeIdx>,
    /// Every path planned so far, for tests and reports.
    pub log: Vec<RecoveryRecord>,
}

impl std::fmt::Debug for RobotRecovery {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RobotRecovery")
            .field("rules", &self.rules)
            .field("tried", &self.tried)
            .field("log", &self.log)
            .finish_non_exhaustive()
    }
}

impl RobotRecovery {
    pub fn new(map: Map, rules: RecoveryRules) -> Self {
        let planner = Planner::new(&map);
        Self {
            map,
            planner,
            rules,
            tried: Vec::new(),
            log: Vec::new(),
        }
    }

    /// The link is back for good (Online for `RELINK_GRACE_S`, as the central counts a relink
    /// confirmed after as long as a loss takes): the stations sat at silent are forgotten, on
    /// both sides at about the same moment, so a later silence starts from the nearest station
    /// again and the central's prediction still matches.
    pub fn link_back(&mut self) {
        self.tried.clear();
    }

    /// Plans the shift of rest station from where the last list ends, or from where the robot
    /// stands when it has no list (it never heard the central, or its mission was over).
    /// `None` when there is no free station or no path: the robot then holds still.
    pub fn plan(
        &mut self,
        last_list: &[TargetStep],
        pose: Pose,
        now_s: f64,
    ) -> Option<Vec<TargetStep>> {
        let (from, heading) = match last_list.last() {
            Some(last) => (
                self.map.nearest_node(Point {
                    x_m: last.x_m,
                    y_m: last.y_m,
                }),
                last.heading,
            ),
            None => (
                self.map.nearest_node(pose.position()),
                Heading::nearest(pose.theta_rad),
            ),
        };
        let (station, plan) =
            self.rules
                .retreat(&self.map, &mut self.planner, from, heading, &mut self.tried)?;
        self.log.push(RecoveryRecord {
            t_s: now_s,
            from,
            station,
            steps: plan.steps.iter().map(|s| (s.node, s.heading)).collect(),
        });
        Some(
            plan.steps
                .iter()
                .map(|s| {
                    let p = self.map.position(s.node);
                    TargetStep {
                        index: s.k.0,
                        x_m: p.x_m,
                        y_m: p.y_m,
                        heading: s.heading,
                    }
                })
                .collect(),
        )
    }
}
