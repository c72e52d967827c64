//! An independent check of a fleet plan against the request it answers: the rules of
//! `plan/mod.rs` restated without the search's data structures, so that a planner bug (in TEA*
//! or in the complete fallback) is caught before a command list leaves the central.
//!
//! Checked, for every robot: the plan starts where and as the robot stands; layers follow one
//! another; each step is a legal action (a move along the link the heading names, a turn of
//! one step on the spot, a wait; without `rotations`, a move along any link); no move enters a locked node unless the robot ignores faults
//! (Recovery Mode, thesis 5); the goals are visited in order and the path ends on the last.
//! For every pair: never one node at one layer (a robot that has arrived holds its last node
//! to the horizon, thesis 2.2.2.2), no swap along a link, and with `one_step_robust` no node
//! taken one layer after another robot held it.
//!
//! Linear in robots x layers (one array of nodes per layer), so it costs little beside a
//! replan at warehouse scale.

use super::{Action, FleetPlan, PlanRequest};
use crate::map::{Map, NodeId, NodeIdx};
use crate::mission::RobotId;

/// How a plan breaks its request's rules: the first breach found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanBreach {
    #[error("the plan has {planned} robots for a request of {requested}, or not in its order")]
    Robots { planned: usize, requested: usize },
    #[error("robot {robot}: the plan does not start where and as the robot stands")]
    Start { robot: RobotId },
    #[error("robot {robot}: layer {k} follows layer {previous}")]
    Layers {
        robot: RobotId,
        previous: u32,
        k: u32,
    },
    #[error("robot {robot}: {action} at k = {k} is no legal step")]
    Illegal {
        robot: RobotId,
        action: &'static str,
        k: u32,
    },
    #[error("robot {robot}: moves onto locked node {node} at k = {k}")]
    EntersLocked {
        robot: RobotId,
        node: NodeId,
        k: u32,
    },
    #[error("robot {robot}: goal {goal} is missed or out of order")]
    GoalMissed { robot: RobotId, goal: NodeId },
    #[error("robot {robot}: the path does not end at its last goal")]
    End { robot: RobotId },
    #[error("robots {a} and {b} are both on node {node} at k = {k}")]
    SharedNode {
        a: RobotId,
        b: RobotId,
        node: NodeId,
        k: u32,
    },
    #[error("robots {a} and {b} swap places along a link between k = {k} and {}", k + 1)]
    Swap { a: RobotId, b: RobotId, k: u32 },
    #[error("robot {a} takes node {node} at k = {k}, one layer after robot {b} held it")]
    Follows {
        a: RobotId,
        b: RobotId,
        node: NodeId,
        k: u32,
    },
}

/// The first breach of `plan` against `request` on `map`, if any.
pub fn verify(map: &Map, request: &PlanRequest, plan: &FleetPlan) -> Result<(), PlanBreach> {
    let robots_match = plan.robots.len() == request.robots.len()
        && plan
            .robots
            .iter()
            .zip(&request.robots)
            .all(|(p, r)| p.id == r.id);
    if !robots_match {
        return Err(PlanBreach::Robots {
            planned: plan.robots.len(),
            requested: request.robots.len(),
        });
    }
    let mut locked = vec![false; map.node_count()];
    for n in &request.locked {
        if let Some(cell) = locked.get_mut(n.index()) {
            *cell = true;
        }
    }
    for (robot, want) in plan.robots.iter().zip(&request.robots) {
        let id = robot.id;
        let steps = &robot.steps;
        match steps.first() {
            Some(s)
                if s.node == want.node
                    && s.heading == want.heading
                    && s.action == Action::Start =>
            {
                if s.k.0 != 0 {
                    return Err(PlanBreach::Layers {
                        robot: id,
                        previous: 0,
                        k: s.k.0,
                    });
                }
            }
            _ => return Err(PlanBreach::Start { robot: id }),
        }
        for pair in steps.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            if b.k.0 != a.k.0 + 1 {
                return Err(PlanBreach::Layers {
                    robot: id,
                    previous: a.k.0,
                    k: b.k.0,
                });
            }
            let legal = match b.action {
                // Without rotation steps a move sets the heading it leaves along.
                Action::Move => {
                    (a.heading == b.heading || !request.rotations)
                        && map.move_target(a.node, b.heading) == Some(b.node)
                }
                Action::Rotate => a.node == b.node && a.heading.turn_steps(b.heading) == 1,
                Action::Wait => a.node == b.node && a.heading == b.heading,
                Action::Start => false,
            };
            if !legal {
                return Err(PlanBreach::Illegal {
                    robot: id,
                    action: b.action.name(),
                    k: b.k.0,
                });
            }
            if b.action == Action::Move && !want.ignore_faults && locked[b.node.index()] {
                return Err(PlanBreach::EntersLocked {
                    robot: id,
                    node: map.id(b.node),
                    k: b.k.0,
                });
            }
        }
        // Goals in order: each is reached at or after the previous one; the path ends on the last.
        let mut from = 0;
        for &goal in &want.goals {
            match steps[from..].iter().position(|s| s.node == goal) {
                Some(p) => from += p,
                None => {
                    return Err(PlanBreach::GoalMissed {
                        robot: id,
                        goal: map.id(goal),
                    })
                }
            }
        }
        if let (Some(last_goal), Some(last)) = (want.goals.last(), steps.last()) {
            if last.node != *last_goal {
                return Err(PlanBreach::End { robot: id });
            }
        }
    }
    conflicts(map, request, plan)
}

/// The pair rules, layer by layer: `here[n]` is the robot on node n at layer k (index + 1, 0 for
/// none) and `before[n]` the one at k - 1.
fn conflicts(map: &Map, request: &PlanRequest, plan: &FleetPlan) -> Result<(), PlanBreach> {
    let at = |r: usize, k: usize| -> NodeIdx {
        let steps = &plan.robots[r].steps;
        steps.get(k).or(steps.last()).map_or(NodeIdx(0), |s| s.node)
    };
    let id = |r: usize| plan.robots[r].id;
    let longest = plan.robots.iter().map(|r| r.steps.len()).max().unwrap_or(0);
    // One layer past the longest path: every robot then holds its last node.
    let layers = longest + 1;
    let mut here = vec![0u32; map.node_count()];
    let mut before = vec![0u32; map.node_count()];
    for k in 0..layers {
        for r in 0..plan.robots.len() {
            let n = at(r, k).index();
            let other = here[n];
            if other != 0 {
                return Err(PlanBreach::SharedNode {
                    a: id(other as usize - 1),
                    b: id(r),
                    node: map.id(NodeIdx(n as u32)),
                    k: k as u32,
                });
            }
            here[n] = r as u32 + 1;
        }
        if k > 0 {
            for r in 0..plan.robots.len() {
                let n = at(r, k).index();
                let held = before[n];
                if held == 0 || held as usize == r + 1 {
                    continue;
                }
                let b = held as usize - 1;
                if at(b, k).index() == at(r, k - 1).index() {
                    return Err(PlanBreach::Swap {
                        a: id(r),
                        b: id(b),
                        k: k as u32 - 1,
                    });
                }
                if request.one_step_robust {
                    return Err(PlanBreach::Follows {
                        a: id(r),
                        b: id(b),
                        node: map.id(NodeIdx(n as u32)),
                        k: k as u32,
                    });
                }
            }
            for r in 0..plan.robots.len() {
                before[at(r, k - 1).index()] = 0;
            }
        }
        std::mem::swap(&mut here, &mut before);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Heading, Point};
    use crate::map::MapBuilder;
    use crate::plan::{PlanStep, RobotPlan, RobotRequest, Step};

    /// A corridor of node indices 0 - 1 - 2 - 3 (ids 1 to 4) along +x, 0.2 m apart: heading 2
    /// (east) moves on, 6 (west) back.
    fn corridor() -> Map {
        let mut b = MapBuilder::new("corridor", 0.8, 0.2);
        for i in 0..4 {
            b.node(NodeId(i + 1), Point::new(f64::from(i) * 0.2, 0.0))
                .unwrap();
        }
        for i in 0..3 {
            b.link(NodeId(i + 1), NodeId(i + 2)).unwrap();
        }
        b.build().unwrap()
    }

    fn step(k: u32, node: u32, heading: u8, action: Action) -> PlanStep {
        PlanStep {
            k: Step(k),
            node: NodeIdx(node),
            heading: Heading::new(heading).unwrap(),
            action,
        }
    }

    fn request(robots: &[(u32, u32, u8, &[u32])]) -> PlanRequest {
        let robots = robots
            .iter()
            .map(|&(id, node, heading, goals)| RobotRequest {
                id: RobotId(id),
                node: NodeIdx(node),
                heading: Heading::new(heading).unwrap(),
                goals: goals.iter().map(|&g| NodeIdx(g)).collect(),
                priority: id,
                ignore_faults: false,
            })
            .collect();
        PlanRequest::without_faults(robots, 0.0)
    }

    fn plan(robots: Vec<(u32, Vec<PlanStep>)>) -> FleetPlan {
        FleetPlan {
            robots: robots
                .into_iter()
                .map(|(id, steps)| RobotPlan {
                    id: RobotId(id),
                    priority: id,
                    steps,
                })
                .collect(),
            makespan: Step(0),
            priority_raises: 0,
            expansions: 0,
            fallback: false,
        }
    }

    use Action::{Move, Start, Wait};

    #[test]
    fn a_plan_the_planner_made_passes() {
        let map = corridor();
        // Robot 2 has no goals and stays at the end of the corridor: a static obstacle.
        let req = request(&[(1, 0, 2, &[2]), (2, 3, 2, &[])]);
        let fleet = crate::plan::Planner::new(&map).plan(&req).unwrap();
        assert_eq!(verify(&map, &req, &fleet), Ok(()));
    }

    #[test]
    fn following_a_robot_one_layer_behind_is_a_breach_of_a_1_robust_plan_only() {
        let map = corridor();
        let mut req = request(&[(1, 1, 2, &[2]), (2, 0, 2, &[1])]);
        let fleet = plan(vec![
            (1, vec![step(0, 1, 2, Start), step(1, 2, 2, Move)]),
            (2, vec![step(0, 0, 2, Start), step(1, 1, 2, Move)]),
        ]);
        assert_eq!(
            verify(&map, &req, &fleet),
            Err(PlanBreach::Follows {
                a: RobotId(2),
                b: RobotId(1),
                node: NodeId(2),
                k: 1
            })
        );
        req.one_step_robust = false;
        assert_eq!(verify(&map, &req, &fleet), Ok(()));
    }

    #[test]
    fn a_swap_along_a_link_and_a_shared_node_are_breaches() {
        let map = corridor();
        let mut req = request(&[(1, 1, 2, &[2]), (2, 2, 6, &[1])]);
        req.one_step_robust = false;
        let swap = plan(vec![
            (1, vec![step(0, 1, 2, Start), step(1, 2, 2, Move)]),
            (2, vec![step(0, 2, 6, Start), step(1, 1, 6, Move)]),
        ]);
        assert_eq!(
            verify(&map, &req, &swap),
            Err(PlanBreach::Swap {
                a: RobotId(1),
                b: RobotId(2),
                k: 0
            })
        );
        // Robot 2 waits on node 2 while robot 1 arrives there.
        req.robots[1].goals = vec![NodeIdx(2)];
        let shared = plan(vec![
            (1, vec![step(0, 1, 2, Start), step(1, 2, 2, Move)]),
            (2, vec![step(0, 2, 6, Start), step(1, 2, 6, Wait)]),
        ]);
        assert!(matches!(
            verify(&map, &req, &shared),
            Err(PlanBreach::SharedNode { k: 1, .. })
        ));
    }

    #[test]
    fn an_arrived_robot_holds_its_node_to_the_end_of_every_other_path() {
        let map = corridor();
        let req = request(&[(1, 0, 2, &[3]), (2, 2, 2, &[2])]);
        let fleet = plan(vec![
            (
                1,
                vec![
                    step(0, 0, 2, Start),
                    step(1, 0, 2, Wait),
                    step(2, 0, 2, Wait),
                    step(3, 1, 2, Move),
                    step(4, 2, 2, Move),
                    step(5, 3, 2, Move),
                ],
            ),
            (2, vec![step(0, 2, 2, Start)]),
        ]);
        // At k = 4 robot 1 reaches node 3 (index 2), where robot 2 has stood since k = 0.
        assert_eq!(
            verify(&map, &req, &fleet),
            Err(PlanBreach::SharedNode {
                a: RobotId(1),
                b: RobotId(2),
                node: NodeId(3),
                k: 4
            })
        );
    }

    #[test]
    fn illegal_steps_locked_nodes_and_missed_goals_are_named() {
        let map = corridor();
        let mut req = request(&[(1, 0, 2, &[2])]);
        let jump = plan(vec![(1, vec![step(0, 0, 2, Start), step(1, 2, 2, Move)])]);
        assert_eq!(
            verify(&map, &req, &jump),
            Err(PlanBreach::Illegal {
                robot: RobotId(1),
                action: "move",
                k: 1
            })
        );
        let good = plan(vec![(
            1,
            vec![
                step(0, 0, 2, Start),
                step(1, 1, 2, Move),
                step(2, 2, 2, Move),
            ],
        )]);
        assert_eq!(verify(&map, &req, &good), Ok(()));
        req.locked = vec![NodeIdx(1)];
        assert_eq!(
            verify(&map, &req, &good),
            Err(PlanBreach::EntersLocked {
                robot: RobotId(1),
                node: NodeId(2),
                k: 1
            })
        );
        req.robots[0].ignore_faults = true;
        assert_eq!(verify(&map, &req, &good), Ok(()));
        req.robots[0].goals = vec![NodeIdx(3)];
        assert_eq!(
            verify(&map, &req, &good),
            Err(PlanBreach::GoalMissed {
                robot: RobotId(1),
                goal: NodeId(4)
            })
        );
        let elsewhere = request(&[(1, 1, 2, &[2])]);
        assert_eq!(
            verify(&map, &elsewhere, &good),
            Err(PlanBreach::Start { robot: RobotId(1) })
        );
    }
}
