//! The Planning Supervision Sub-Module (thesis 4.1): the three critical conditions that make
//! the Central Control Module replan when robots drift out of sync with their plans, the strict
//! mode of Test B (replan on any desynchronisation) and `off`.
//!
//! Every robot's plan shares one time index k (plans restart at k = 0 on each replan), and each
//! robot executes its own steps at its own pace, so "the current step" of each robot is where it
//! really is in its plan. Pure: the central cycle passes the fleet's progress in.

use crate::geometry::Point;
use crate::map::{Map, NodeIdx};
use crate::mission::{RobotId, SupervisorConfig, SupervisorMode};
use crate::plan::{Action, PlanStep, Step};
use std::collections::BTreeMap;

/// A robot this close to its step's node has arrived (the thesis's TOL_FINDIST, 3.4.4); farther,
/// on a move step, it is crossing a link.
pub const ARRIVED_WITHIN_M: f64 = 0.03;

/// Where one robot stands against its plan.
#[derive(Clone, Copy, Debug)]
pub struct RobotProgress<'a> {
    pub id: RobotId,
    pub steps: &'a [PlanStep],
    /// The step the robot is executing: it is turning, waiting or driving toward
    /// `steps[current]`. The last index once it has arrived.
    pub current: usize,
    pub position: Point,
    /// The node the robot belongs to now (`supervise::association`).
    pub node: NodeIdx,
    /// Its mission is over: it rests on its final node.
    pub done: bool,
    /// Every step of its plan is done but its mission is not (it was planned without its
    /// goals, or its plan was cut short): it waits on its last node for any step k.
    pub plan_over: bool,
}

impl RobotProgress<'_> {
    fn current_step(&self) -> Option<&PlanStep> {
        self.steps.get(self.current).or(self.steps.last())
    }
}

/// Why the supervisor asks for a replan.
#[derive(Clone, Debug, PartialEq)]
pub enum Trigger {
    /// Condition 1: a robot crossing a link is farther than the threshold beyond where it would
    /// be at the fleet's lowest current step.
    AheadOfFleet {
        robot: RobotId,
        distance_m: f64,
        lowest_step: Step,
    },
    /// Condition 2: the steps of two robots differ by more than the allowed maximum.
    StepDifference {
        ahead: RobotId,
        behind: RobotId,
        difference: u32,
    },
    /// Condition 3: the node of a robot's current step is the node another robot is on now.
    NodeOccupied {
        robot: RobotId,
        other: RobotId,
        node: NodeIdx,
    },
    /// Strict mode (Test B): any two robots at different steps.
    OutOfSync { ahead: RobotId, behind: RobotId },
}

impl Trigger {
    /// A short name for event logs: "condition 1", "condition 2", "condition 3", "strict".
    pub fn condition(&self) -> &'static str {
        match self {
            Trigger::AheadOfFleet { .. } => "condition 1",
            Trigger::StepDifference { .. } => "condition 2",
            Trigger::NodeOccupied { .. } => "condition 3",
            Trigger::OutOfSync { .. } => "strict",
        }
    }
}

/// Every condition that holds for the fleet now, in the thesis's order; empty means no replan.
pub fn check(map: &Map, config: &SupervisorConfig, fleet: &[RobotProgress]) -> Vec<Trigger> {
    let active: Vec<&RobotProgress> = fleet.iter().filter(|r| !r.done).collect();
    let mut triggers = Vec::new();
    if config.mode == SupervisorMode::Off || active.is_empty() {
        return triggers;
    }
    // Beyond the thesis: a robot whose plan is over waits on its last node, in step with any k,
    // so it is behind nobody (conditions 1 and 2). Counted at its last step, every robot that
    // moves on looked ahead of it and the fleet was replanned at every cycle.
    let in_plan: Vec<&RobotProgress> = active.iter().copied().filter(|r| !r.plan_over).collect();
    if config.mode == SupervisorMode::Strict {
        // Test B as the thesis ran it: every robot not done, at its step.
        let behind = active.iter().min_by_key(|r| r.current).copied();
        let ahead = active.iter().rev().max_by_key(|r| r.current).copied();
        if let (Some(behind), Some(ahead)) = (behind, ahead) {
            if ahead.current != behind.current {
                triggers.push(Trigger::OutOfSync {
                    ahead: ahead.id,
                    behind: behind.id,
                });
            }
        }
        return triggers;
    }

    // The slowest and the most advanced robots in their plans (ties: the first in fleet order).
    let behind = in_plan.iter().min_by_key(|r| r.current).copied();
    let ahead = in_plan.iter().rev().max_by_key(|r| r.current).copied();
    let (Some(behind), Some(ahead)) = (behind, ahead) else {
        return node_occupied(&active, fleet);
    };

    // Condition 1 (thesis 4.1, Fig. 4.1): only robots crossing a link and ahead of the lowest
    // step; their distance past the node they would stand on at that step.
    let lowest = behind.current;
    for r in &in_plan {
        let Some(step) = r.current_step() else {
            continue;
        };
        let crossing = step.action == Action::Move
            && map.position(step.node).distance_m(r.position) > ARRIVED_WITHIN_M;
        if !crossing || r.current <= lowest {
            continue;
        }
        let Some(expected) = r.steps.get(lowest) else {
            continue;
        };
        let distance_m = map.position(expected.node).distance_m(r.position);
        if distance_m > config.distance_threshold_m {
            triggers.push(Trigger::AheadOfFleet {
                robot: r.id,
                distance_m,
                lowest_step: Step(lowest as u32),
            });
        }
    }

    // Condition 2: rotations and waits, and links shorter than the threshold, escape condition
    // 1; the step difference catches them.
    let difference = (ahead.current - behind.current) as u32;
    if difference > config.max_step_difference {
        triggers.push(Trigger::StepDifference {
            ahead: ahead.id,
            behind: behind.id,
            difference,
        });
    }

    triggers.extend(node_occupied(&active, fleet));
    triggers
}

/// Condition 3 (Fig. 4.2): a small delay that puts a robot's next node under another robot.
/// Plans are 1-robust, so no plan hands a node over from one step to the next: any robot still
/// on the node a robot is heading for is out of its plan.
fn node_occupied(active: &[&RobotProgress], fleet: &[RobotProgress]) -> Vec<Trigger> {
    // The first two robots on each node, in fleet order: one of them is not the robot asking
    // (a lookup per robot rather than a pass over the fleet for each).
    let mut on_node: BTreeMap<NodeIdx, [Option<&RobotProgress>; 2]> = BTreeMap::new();
    for o in fleet {
        let first_two = on_node.entry(o.node).or_default();
        if let Some(free) = first_two.iter_mut().find(|s| s.is_none()) {
            *free = Some(o);
        }
    }
    let mut triggers = Vec::new();
    for r in active {
        let Some(step) = r.current_step() else {
            continue;
        };
        let other = on_node
            .get(&step.node)
            .and_then(|first_two| first_two.iter().flatten().find(|o| o.id != r.id));
        if let Some(other) = other {
            triggers.push(Trigger::NodeOccupied {
                robot: r.id,
                other: other.id,
                node: step.node,
            });
        }
    }
    triggers
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Heading;
    use crate::map::{MapBuilder, NodeId};

    /// A row of nodes 1..=6, 0.2 m apart along +X.
    fn row() -> Map {
        let mut b = MapBuilder::new("row", 1.2, 0.2);
        for i in 1..=6u32 {
            b.node(NodeId(i), Point::new(f64::from(i - 1) * 0.2, 0.0))
                .unwrap();
        }
        for i in 1..6u32 {
            b.link(NodeId(i), NodeId(i + 1)).unwrap();
        }
        b.build().unwrap()
    }

    fn n(map: &Map, id: u32) -> NodeIdx {
        map.index_of(NodeId(id)).unwrap()
    }

    /// A plan along the row: `nodes[k]` at step k, moving east whenever the node changes.
    fn plan(map: &Map, nodes: &[u32]) -> Vec<PlanStep> {
        let east = Heading::new(2).unwrap();
        nodes
            .iter()
            .enumerate()
            .map(|(k, &id)| {
                let action = match k {
                    0 => Action::Start,
                    _ if nodes[k - 1] != id => Action::Move,
                    _ => Action::Wait,
                };
                PlanStep {
                    k: Step(k as u32),
                    node: n(map, id),
                    heading: east,
                    action,
                }
            })
            .collect()
    }

    fn progress<'a>(
        map: &Map,
        id: u32,
        steps: &'a [PlanStep],
        current: usize,
        x_m: f64,
    ) -> RobotProgress<'a> {
        let position = Point::new(x_m, 0.0);
        RobotProgress {
            id: RobotId(id),
            steps,
            current,
            position,
            node: map.nearest_node(position),
            done: false,
            plan_over: false,
        }
    }

    fn critical() -> SupervisorConfig {
        SupervisorConfig::default()
    }

    #[test]
    fn condition_1_fires_only_past_the_threshold_beyond_the_lowest_step() {
        let map = row();
        // Robot 1 drives 1 -> 2 -> 3 -> 4; robot 2 waits at 6 for three steps.
        let one = plan(&map, &[1, 2, 3, 4]);
        let two = plan(&map, &[6, 6, 6, 6]);
        // Robot 2 is still at step 1; robot 1 executes step 2 (driving from node 2 to node 3).
        // 0.09 m past node 2 (its node at step 1): within the 10 cm threshold.
        let fleet = [
            progress(&map, 1, &one, 2, 0.29),
            progress(&map, 2, &two, 1, 1.0),
        ];
        assert!(!check(&map, &critical(), &fleet)
            .iter()
            .any(|t| t.condition() == "condition 1"));
        // 0.11 m past node 2 (and in node 3's area, but still crossing): beyond the threshold.
        let fleet = [
            progress(&map, 1, &one, 2, 0.31),
            progress(&map, 2, &two, 1, 1.0),
        ];
        let triggers = check(&map, &critical(), &fleet);
        assert!(
            matches!(
                triggers[0],
                Trigger::AheadOfFleet {
                    robot: RobotId(1),
                    lowest_step: Step(1),
                    ..
                }
            ),
            "{triggers:?}"
        );
    }

    #[test]
    fn condition_1_ignores_the_slowest_robot_and_robots_not_crossing() {
        let map = row();
        let one = plan(&map, &[1, 2, 3]);
        let two = plan(&map, &[6, 6, 6]);
        // Both at step 1: robot 1 is 0.15 m short of node 2 but that is behind, not ahead.
        let fleet = [
            progress(&map, 1, &one, 1, 0.05),
            progress(&map, 2, &two, 1, 1.0),
        ];
        assert!(check(&map, &critical(), &fleet).is_empty());
    }

    /// A robot whose plan is over (planned without its goals, or cut short) waits on its last
    /// node in step with any k: the robots moving on are neither ahead of it nor too many steps
    /// on (conditions 1 and 2), which replanned the fleet at every cycle. It still counts for
    /// condition 3.
    #[test]
    fn a_robot_whose_plan_is_over_is_behind_nobody() {
        let map = row();
        let one = plan(&map, &[1, 2, 3, 4]);
        let two = plan(&map, &[6]);
        let fleet = |plan_over| {
            let mut waiting = progress(&map, 2, &two, 0, 1.0);
            waiting.plan_over = plan_over;
            [progress(&map, 1, &one, 3, 0.45), waiting]
        };
        let counted = check(&map, &critical(), &fleet(false));
        assert!(counted.iter().any(|t| t.condition() == "condition 1"));
        assert!(counted.iter().any(|t| t.condition() == "condition 2"));
        assert!(check(&map, &critical(), &fleet(true)).is_empty());
        // On the node another robot's next step is: condition 3 all the same.
        let mut on_its_way = progress(&map, 2, &two, 0, 0.6);
        on_its_way.plan_over = true;
        let triggers = check(
            &map,
            &critical(),
            &[progress(&map, 1, &one, 3, 0.45), on_its_way],
        );
        assert!(
            triggers.iter().all(|t| t.condition() == "condition 3"),
            "{triggers:?}"
        );
        assert!(!triggers.is_empty());
    }

    #[test]
    fn condition_2_fires_on_a_step_difference_above_the_maximum() {
        let map = row();
        let one = plan(&map, &[1, 1, 1, 1]);
        let two = plan(&map, &[6, 6, 6, 6]);
        let at = |c1, c2| {
            [
                progress(&map, 1, &one, c1, 0.0),
                progress(&map, 2, &two, c2, 1.0),
            ]
        };
        assert!(check(&map, &critical(), &at(2, 1)).is_empty());
        let triggers = check(&map, &critical(), &at(3, 1));
        assert_eq!(
            triggers,
            [Trigger::StepDifference {
                ahead: RobotId(1),
                behind: RobotId(2),
                difference: 2
            }]
        );
    }

    #[test]
    fn condition_3_fires_when_the_next_node_is_taken() {
        let map = row();
        // Robot 1 heads for node 3 at step 2; robot 2, late, is still on node 3.
        let one = plan(&map, &[1, 2, 3]);
        let two = plan(&map, &[3, 4, 5]);
        let fleet = [
            progress(&map, 1, &one, 2, 0.25),
            progress(&map, 2, &two, 1, 0.41),
        ];
        let triggers = check(&map, &critical(), &fleet);
        assert!(
            triggers.contains(&Trigger::NodeOccupied {
                robot: RobotId(1),
                other: RobotId(2),
                node: n(&map, 3)
            }),
            "{triggers:?}"
        );
        // Once robot 2 has moved on to node 4's area, nothing fires.
        let fleet = [
            progress(&map, 1, &one, 2, 0.25),
            progress(&map, 2, &two, 1, 0.55),
        ];
        assert!(check(&map, &critical(), &fleet).is_empty());
    }

    #[test]
    fn strict_mode_fires_on_any_difference_and_off_never() {
        let map = row();
        let one = plan(&map, &[1, 2, 3]);
        let two = plan(&map, &[6, 6, 6]);
        let fleet = [
            progress(&map, 1, &one, 2, 0.25),
            progress(&map, 2, &two, 1, 1.0),
        ];
        let strict = SupervisorConfig {
            mode: SupervisorMode::Strict,
            ..critical()
        };
        assert_eq!(
            check(&map, &strict, &fleet),
            [Trigger::OutOfSync {
                ahead: RobotId(1),
                behind: RobotId(2)
            }]
        );
        let off = SupervisorConfig {
            mode: SupervisorMode::Off,
            ..critical()
        };
        assert!(check(&map, &off, &fleet).is_empty());
        let in_sync = [
            progress(&map, 1, &one, 1, 0.1),
            progress(&map, 2, &two, 1, 1.0),
        ];
        assert!(check(&map, &strict, &in_sync).is_empty());
    }

    #[test]
    fn finished_robots_do_not_hold_the_fleet_back() {
        let map = row();
        let one = plan(&map, &[1, 2, 3, 4, 5]);
        let two = plan(&map, &[6]);
        let mut rested = progress(&map, 2, &two, 0, 1.0);
        rested.done = true;
        let fleet = [progress(&map, 1, &one, 4, 0.75), rested];
        assert!(check(&map, &critical(), &fleet).is_empty());
    }
}
