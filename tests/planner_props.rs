//! Property tests of the TEA* planner over random connected floors and random missions
//! (1-8 robots): conflict-free with a step to spare (1-robust), legal, goals in order (all
//! checked by `plan::verify`, which the central runs on every plan before it sends one), and
//! optimal for a single robot.

use agv_supervisor::geometry::{Heading, Point};
use agv_supervisor::map::{Map, MapBuilder, NodeId, NodeIdx};
use agv_supervisor::mission::RobotId;
use agv_supervisor::plan::{verify, PlanError, PlanRequest, Planner, RobotRequest};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, TestRunner};
use std::collections::VecDeque;

/// A random connected floor: a `w x h` grid, a random spanning tree of its links plus each
/// other link with probability `extra`.
#[derive(Clone, Debug)]
struct Floor {
    w: u32,
    h: u32,
    links: Vec<(u32, u32)>,
}

fn floor() -> impl Strategy<Value = Floor> {
    (3u32..7, 2u32..6, any::<u64>(), 0.0f64..0.6).prop_map(|(w, h, seed, extra)| {
        let mut rng = seed | 1;
        let mut next = move || {
            // xorshift64: the test's own seeded generator, so a failing case replays exactly.
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            rng
        };
        let id = |x: u32, y: u32| 1 + x + y * w;
        let mut all = Vec::new();
        for y in 0..h {
            for x in 0..w {
                if x + 1 < w {
                    all.push((id(x, y), id(x + 1, y)));
                }
                if y + 1 < h {
                    all.push((id(x, y), id(x, y + 1)));
                }
            }
        }
        // Randomised Kruskal: shuffle, then keep links that join two components.
        for i in (1..all.len()).rev() {
            all.swap(i, (next() % (i as u64 + 1)) as usize);
        }
        let mut parent: Vec<u32> = (0..=w * h).collect();
        fn find(p: &mut [u32], mut x: u32) -> u32 {
            while p[x as usize] != x {
                p[x as usize] = p[p[x as usize] as usize];
                x = p[x as usize];
            }
            x
        }
        let mut links = Vec::new();
        for (a, b) in all {
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            if ra != rb {
                parent[ra as usize] = rb;
                links.push((a, b));
            } else if (next() % 1000) as f64 / 1000.0 < extra {
                links.push((a, b));
            }
        }
        Floor { w, h, links }
    })
}

fn build(floor: &Floor) -> Map {
    let mut b = MapBuilder::new("random", f64::from(floor.w) * 0.2, f64::from(floor.h) * 0.2);
    for y in 0..floor.h {
        for x in 0..floor.w {
            b.node(
                NodeId(1 + x + y * floor.w),
                Point::new(f64::from(x) * 0.2, f64::from(y) * 0.2),
            )
            .unwrap();
        }
    }
    for &(a, c) in &floor.links {
        b.link(NodeId(a), NodeId(c)).unwrap();
    }
    b.build().unwrap()
}

/// Robots: distinct start nodes, distinct rest nodes, up to two workstations each.
#[derive(Clone, Debug)]
struct Task {
    start: usize,
    heading: u8,
    workstations: Vec<usize>,
    rest: usize,
}

fn scenario(max_robots: usize) -> impl Strategy<Value = (Floor, Vec<Task>)> {
    floor().prop_flat_map(move |f| {
        let n = (f.w * f.h) as usize;
        let robots = 1..=max_robots.min(n / 2);
        let task = (0..n, 0u8..8, prop::collection::vec(0..n, 0..3), 0..n);
        let tasks = prop::collection::vec(task, robots).prop_map(move |raw| {
            let mut starts = Vec::new();
            let mut rests = Vec::new();
            let mut out = Vec::new();
            for (start, heading, workstations, rest) in raw {
                // Move clashing starts and rests to the next free node, keeping them distinct.
                let start = (0..n)
                    .map(|d| (start + d) % n)
                    .find(|s| !starts.contains(s))
                    .unwrap();
                let rest = (0..n)
                    .map(|d| (rest + d) % n)
                    .find(|r| !rests.contains(r))
                    .unwrap();
                starts.push(start);
                rests.push(rest);
                out.push(Task {
                    start,
                    heading,
                    workstations,
                    rest,
                });
            }
            out
        });
        (Just(f), tasks)
    })
}

fn request(tasks: &[Task]) -> PlanRequest {
    let robots = tasks
        .iter()
        .enumerate()
        .map(|(i, t)| RobotRequest {
            id: RobotId(i as u32 + 1),
            node: NodeIdx(t.start as u32),
            heading: Heading::new(t.heading).unwrap(),
            goals: t
                .workstations
                .iter()
                .chain(std::iter::once(&t.rest))
                .map(|&g| NodeIdx(g as u32))
                .collect(),
            priority: i as u32 + 1,
            ignore_faults: false,
        })
        .collect();
    PlanRequest {
        robots,
        fault_probability: Vec::new(),
        fault_cost: 0.0,
        locked: vec![],
        heuristic_weight: 1.0,
        one_step_robust: true,
        rotations: true,
    }
}

/// Plain breadth-first search over (node, heading, goals reached): the optimum plan length of a
/// robot alone on the floor, written independently of the planner.
fn optimum_steps(map: &Map, start: NodeIdx, heading: Heading, goals: &[NodeIdx]) -> Option<usize> {
    let g = goals.len();
    let idx =
        |n: NodeIdx, h: Heading, gi: usize| (gi * map.node_count() + n.index()) * 8 + h.index();
    let mut dist = vec![usize::MAX; g * map.node_count() * 8 + 8];
    let advance = |mut gi: usize, n: NodeIdx| {
        while gi < g && goals[gi] == n {
            gi += 1;
        }
        gi
    };
    let gi0 = advance(0, start);
    if gi0 == g {
        return Some(0);
    }
    let mut queue = VecDeque::from([(start, heading, gi0)]);
    dist[idx(start, heading, gi0)] = 0;
    while let Some((n, h, gi)) = queue.pop_front() {
        let d = dist[idx(n, h, gi)];
        let mut next = vec![
            (n, h.turned(1), gi),
            (n, h.turned(-1), gi),
            (n, h.turned(2), gi),
            (n, h.turned(-2), gi),
        ];
        if let Some(m) = map.move_target(n, h) {
            next.push((m, h, advance(gi, m)));
        }
        for (m, hh, gj) in next {
            if gj == g {
                return Some(d + 1);
            }
            if dist[idx(m, hh, gj)] == usize::MAX {
                dist[idx(m, hh, gj)] = d + 1;
                queue.push_back((m, hh, gj));
            }
        }
    }
    None
}

proptest! {
    #![proptest_config(Config { cases: 300, ..Config::default() })]

    #[test]
    fn fleet_plans_are_conflict_free_and_legal((floor, tasks) in scenario(8)) {
        let map = build(&floor);
        let req = request(&tasks);
        let mut planner = Planner::new(&map);
        // Crowded floors: a fallback bound that keeps 300 cases quick in a debug build.
        planner.limit_fallback(20_000);
        match planner.plan(&req) {
            Ok(plan) => prop_assert_eq!(verify(&map, &req, &plan), Ok(())),
            // A crowded random floor may have no plan (the complete fallback proves it), or
            // none within the search budgets. That must be reported, never a broken plan.
            Err(e) => prop_assert!(
                matches!(
                    e,
                    PlanError::NoPlanExists { .. }
                        | PlanError::NoConflictFreePath { .. }
                        | PlanError::GoalHeld { .. }
                        | PlanError::WalledOff { .. }
                        | PlanError::SearchBudget { .. }
                ),
                "{e}"
            ),
        }
    }

    #[test]
    fn a_lone_robot_gets_the_optimal_plan((floor, tasks) in scenario(1)) {
        let map = build(&floor);
        let req = request(&tasks);
        let plan = Planner::new(&map).plan(&req).expect("a lone robot on a connected floor always has a plan");
        prop_assert_eq!(verify(&map, &req, &plan), Ok(()));
        let r = &req.robots[0];
        let best = optimum_steps(&map, r.node, r.heading, &r.goals).unwrap();
        prop_assert_eq!(plan.robots[0].steps.len() - 1, best);
    }
}

/// Random missions of up to four robots: each gets a plan, or a proof from the complete
/// fallback (`plan::complete`) that no 1-robust plan exists; at most 1 in 100 is left to the
/// search budget (1 of these 400: case 322, whose proof takes more than the budget).
/// Prioritised TEA* alone plans about 85% of them on these corridor-heavy floors; the rest
/// used to be called "mostly truly infeasible" without proof. Every plan meets every invariant.
#[test]
fn every_random_mission_gets_a_plan_or_a_proof_that_none_exists() {
    let mut runner = TestRunner::deterministic();
    let strategy = scenario(4);
    let (mut by_tea, mut by_fallback, mut proven, total) = (0, 0, 0, 400);
    let mut open = Vec::new();
    for case in 0..total {
        let (floor, tasks) = strategy.new_tree(&mut runner).unwrap().current();
        let map = build(&floor);
        let req = request(&tasks);
        match Planner::new(&map).plan(&req) {
            Ok(plan) => {
                assert_eq!(verify(&map, &req, &plan), Ok(()), "case {case}");
                if plan.fallback {
                    by_fallback += 1;
                } else {
                    by_tea += 1;
                }
            }
            Err(PlanError::NoPlanExists { .. }) => proven += 1,
            // A goal cut off from its robot: a proof too, from a flood fill.
            Err(PlanError::Unreachable { .. }) => proven += 1,
            Err(other) => open.push(format!("case {case}: {other}")),
        }
    }
    println!(
        "{by_tea} planned by TEA*, {by_fallback} by the fallback, {proven} proven unsolvable, \
         {} left to the budget, of {total}",
        open.len()
    );
    // The search budget may still run out on a rare hard proof: at most 1 in 100.
    assert!(open.len() * 100 <= total, "left open: {open:?}");
    assert!(
        by_tea * 100 >= total * 80,
        "TEA* planned only {by_tea} of {total}"
    );
}
