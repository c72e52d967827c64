//! Planner tests on small built floors. Grid nodes are numbered row by row from 1, 0.2 m apart.

use super::*;
use crate::geometry::Point;
use crate::map::{MapBuilder, NodeId};

/// The nodes of a `w x h` grid that the given links touch, 0.2 m spacing, id = 1 + x + y * w.
fn grid(w: u32, h: u32, links: &[(u32, u32)]) -> Map {
    let mut b = MapBuilder::new("grid", f64::from(w) * 0.2, f64::from(h) * 0.2);
    for y in 0..h {
        for x in 0..w {
            let id = 1 + x + y * w;
            if links.iter().any(|&(a, c)| a == id || c == id) {
                b.node(
                    NodeId(id),
                    Point::new(f64::from(x) * 0.2, f64::from(y) * 0.2),
                )
                .unwrap();
            }
        }
    }
    for &(a, c) in links {
        b.link(NodeId(a), NodeId(c)).unwrap();
    }
    b.build().unwrap()
}

/// Every link of a full `w x h` grid.
fn full_grid_links(w: u32, h: u32) -> Vec<(u32, u32)> {
    let mut links = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let id = 1 + x + y * w;
            if x + 1 < w {
                links.push((id, id + 1));
            }
            if y + 1 < h {
                links.push((id, id + w));
            }
        }
    }
    links
}

const SOUTH: u8 = 0;
const EAST: u8 = 2;
const NORTH: u8 = 4;
const WEST: u8 = 6;

fn robot(map: &Map, id: u32, node: u32, heading: u8, goals: &[u32]) -> RobotRequest {
    RobotRequest {
        id: RobotId(id),
        node: map.index_of(NodeId(node)).unwrap(),
        heading: Heading::new(heading).unwrap(),
        goals: goals
            .iter()
            .map(|g| map.index_of(NodeId(*g)).unwrap())
            .collect(),
        priority: id,
        ignore_faults: false,
    }
}

fn request(robots: Vec<RobotRequest>) -> PlanRequest {
    PlanRequest::without_faults(robots, 10.0)
}

fn nodes_of(map: &Map, plan: &RobotPlan) -> Vec<u32> {
    plan.steps.iter().map(|s| map.id(s.node).0).collect()
}

fn actions_of(plan: &RobotPlan) -> String {
    plan.steps.iter().map(|s| &s.action.name()[..1]).collect()
}

#[test]
fn straight_run_is_one_move_per_link() {
    let map = grid(4, 1, &[(1, 2), (2, 3), (3, 4)]);
    let plan = Planner::new(&map)
        .plan(&request(vec![robot(&map, 1, 1, EAST, &[4])]))
        .unwrap();
    assert_eq!(nodes_of(&map, &plan.robots[0]), [1, 2, 3, 4]);
    assert_eq!(actions_of(&plan.robots[0]), "smmm");
    assert_eq!(plan.makespan, Step(3));
}

#[test]
fn quarter_turn_is_one_step_and_half_turn_two() {
    let map = grid(4, 1, &[(1, 2), (2, 3), (3, 4)]);
    let mut planner = Planner::new(&map);
    let north = planner
        .plan(&request(vec![robot(&map, 1, 1, NORTH, &[4])]))
        .unwrap();
    assert_eq!(actions_of(&north.robots[0]), "srmmm");
    let west = planner
        .plan(&request(vec![robot(&map, 1, 1, WEST, &[4])]))
        .unwrap();
    assert_eq!(actions_of(&west.robots[0]), "srrmmm");
    assert_eq!(west.robots[0].steps[3].heading.compass(), EAST);
}

#[test]
fn workstations_are_visited_in_order_in_one_continuous_path() {
    let map = grid(3, 3, &full_grid_links(3, 3));
    let plan = Planner::new(&map)
        .plan(&request(vec![robot(&map, 1, 5, EAST, &[3, 7, 9])]))
        .unwrap();
    let nodes = nodes_of(&map, &plan.robots[0]);
    let at = |n| nodes.iter().position(|&x| x == n).unwrap();
    assert!(at(3) < at(7) && at(7) < nodes.len() - 1);
    assert_eq!(*nodes.last().unwrap(), 9);
    for (k, s) in plan.robots[0].steps.iter().enumerate() {
        assert_eq!(s.k, Step(k as u32));
    }
}

#[test]
fn a_robot_in_a_siding_gives_way_with_a_step_to_spare() {
    // A corridor 1-2-3-4-5; robot 2 waits in the siding 8 under node 3 until robot 1 has passed,
    // then heads for node 1. 1-robust plans keep a clear step between them at node 3.
    let map = grid(5, 2, &[(1, 2), (2, 3), (3, 4), (4, 5), (3, 8)]);
    let req = request(vec![
        robot(&map, 1, 1, EAST, &[5]),
        robot(&map, 2, 8, NORTH, &[1]),
    ]);
    let plan = Planner::new(&map).plan(&req).unwrap();
    assert_conflict_free(&plan);
    assert_eq!(nodes_of(&map, &plan.robots[0]), [1, 2, 3, 4, 5]);
    let at_3 = |r: &RobotPlan| {
        r.steps
            .iter()
            .filter(|s| map.id(s.node) == NodeId(3))
            .map(|s| s.k.0)
            .collect::<Vec<_>>()
    };
    let (one, two) = (at_3(&plan.robots[0]), at_3(&plan.robots[1]));
    assert!(
        two.iter()
            .all(|k2| one.iter().all(|k1| k2.abs_diff(*k1) >= 2)),
        "{one:?} {two:?}"
    );
    assert_eq!(*nodes_of(&map, &plan.robots[1]).last().unwrap(), 1);
}

#[test]
fn locked_nodes_are_avoided_unless_the_robot_ignores_faults() {
    let map = grid(3, 2, &full_grid_links(3, 2));
    let mut req = request(vec![robot(&map, 1, 1, EAST, &[3])]);
    req.locked = vec![map.index_of(NodeId(2)).unwrap()];
    let mut planner = Planner::new(&map);
    let around = planner.plan(&req).unwrap();
    assert!(!nodes_of(&map, &around.robots[0]).contains(&2));
    req.robots[0].ignore_faults = true;
    let through = planner.plan(&req).unwrap();
    assert_eq!(nodes_of(&map, &through.robots[0]), [1, 2, 3]);
}

#[test]
fn fault_cost_detours_only_when_it_outweighs_the_detour() {
    // 1-2-3 straight, or round 4-5-6 (counted below).
    let map = grid(3, 2, &full_grid_links(3, 2));
    let mut req = request(vec![robot(&map, 1, 1, EAST, &[3])]);
    let mut p = vec![0.0; map.node_count()];
    p[map.index_of(NodeId(2)).unwrap().index()] = 0.5;
    req.fault_probability = p;
    let mut planner = Planner::new(&map);
    req.fault_cost = 0.0;
    assert_eq!(
        nodes_of(&map, &planner.plan(&req).unwrap().robots[0]),
        [1, 2, 3]
    );
    // Straight: 2 steps. Round: turn, move, turn, move, move, turn, move = 7 steps.
    req.fault_cost = 9.0; // 4.5 extra steps < 5: stay straight
    assert_eq!(
        nodes_of(&map, &planner.plan(&req).unwrap().robots[0]),
        [1, 2, 3]
    );
    req.fault_cost = 11.0; // 5.5 extra steps > 5: go round
    assert!(!nodes_of(&map, &planner.plan(&req).unwrap().robots[0]).contains(&2));
    // A greedier search (weight 1.5) may accept up to 50% more cost and stays straight.
    req.heuristic_weight = 1.5;
    assert_eq!(
        nodes_of(&map, &planner.plan(&req).unwrap().robots[0]),
        [1, 2, 3]
    );
}

#[test]
fn a_robot_may_not_end_where_an_earlier_path_passes_later() {
    // Robot 1 drives 1 -> 4 through 2 and 3; robot 2 wants to rest at 3, next to its start 7.
    let map = grid(4, 2, &[(1, 2), (2, 3), (3, 4), (3, 7)]);
    let req = request(vec![
        robot(&map, 1, 1, EAST, &[4]),
        robot(&map, 2, 7, NORTH, &[3]),
    ]);
    let plan = Planner::new(&map).plan(&req).unwrap();
    assert_conflict_free(&plan);
    let one = &plan.robots[0];
    let passes_3 = one
        .steps
        .iter()
        .filter(|s| map.id(s.node) == NodeId(3))
        .map(|s| s.k)
        .max()
        .unwrap();
    let two = &plan.robots[1];
    assert!(two.steps.last().unwrap().k > passes_3);
}

#[test]
fn unplanned_robots_block_their_node_only_at_k0_and_k1() {
    // Robot 1 (planned first) must pass node 2, where robot 2 stands facing its way out to 6.
    let map = grid(4, 2, &[(1, 2), (2, 3), (3, 4), (2, 6)]);
    let req = request(vec![
        robot(&map, 1, 1, EAST, &[4]),
        robot(&map, 2, 2, SOUTH, &[6]),
    ]);
    let plan = Planner::new(&map).plan(&req).unwrap();
    assert_conflict_free(&plan);
    let one = &plan.robots[0];
    let at_2 = one
        .steps
        .iter()
        .find(|s| map.id(s.node) == NodeId(2))
        .unwrap()
        .k;
    // Robot 2 steps aside at k = 1 (it may not stay), robot 1 follows straight in at k = 2: the
    // thesis rule blocks the node at k = 0 and 1 only, with no reordering needed.
    assert_eq!(at_2, Step(2), "robot 1 enters node 2 at k = 2 exactly");
    assert_eq!(plan.priority_raises, 0);
}

#[test]
fn diagonal_links_take_a_45_degree_turn() {
    // 1 -> 2 runs down-right at -45 degrees (D = 1); a robot facing +X turns 45 degrees once.
    let mut b = MapBuilder::new("diagonal", 1.0, 1.0);
    b.node(NodeId(1), Point::new(0.0, 0.0)).unwrap();
    b.node(NodeId(2), Point::new(0.2, 0.2)).unwrap();
    b.node(NodeId(3), Point::new(0.4, 0.2)).unwrap();
    b.link(NodeId(1), NodeId(2)).unwrap();
    b.link(NodeId(2), NodeId(3)).unwrap();
    let map = b.build().unwrap();
    let plan = Planner::new(&map)
        .plan(&request(vec![robot(&map, 1, 1, EAST, &[3])]))
        .unwrap();
    assert_eq!(actions_of(&plan.robots[0]), "srmrm");
    let headings: Vec<u8> = plan.robots[0]
        .steps
        .iter()
        .map(|s| s.heading.compass())
        .collect();
    assert_eq!(headings, [2, 1, 1, 2, 2]);
}

#[test]
fn blocked_robot_is_raised_to_the_front() {
    // Robot 2 starts in the dead end 5 behind node 1; robot 1 (first) wants to rest on node 1.
    // Planned in file order robot 2 is walled in for ever, so it must be raised and leave first,
    // for the siding 7 under node 3, before robot 1 passes.
    let map = grid(4, 2, &[(1, 2), (2, 3), (3, 4), (1, 5), (3, 7)]);
    let req = request(vec![
        robot(&map, 1, 4, WEST, &[1]),
        robot(&map, 2, 5, NORTH, &[7]),
    ]);
    let plan = Planner::new(&map).plan(&req).unwrap();
    assert_eq!(plan.priority_raises, 1);
    assert_eq!(plan.robots[1].priority, 1);
    assert_eq!(plan.robots[0].priority, 2);
    assert_conflict_free(&plan);
}

#[test]
fn finished_robots_are_static_obstacles() {
    let map = grid(3, 2, &full_grid_links(3, 2));
    let req = request(vec![
        robot(&map, 1, 1, EAST, &[3]),
        robot(&map, 2, 2, EAST, &[]),
    ]);
    let plan = Planner::new(&map).plan(&req).unwrap();
    assert!(!nodes_of(&map, &plan.robots[0]).contains(&2));
    assert_eq!(plan.robots[1].steps.len(), 1);
}

#[test]
fn errors_name_the_robot_and_the_cause() {
    let map = grid(3, 2, &full_grid_links(3, 2));
    let mut planner = Planner::new(&map);
    let mut req = request(vec![robot(&map, 1, 1, EAST, &[3])]);
    req.locked = [2, 5]
        .iter()
        .map(|n| map.index_of(NodeId(*n)).unwrap())
        .collect();
    assert_eq!(
        planner.plan(&req).unwrap_err().to_string(),
        "robot R1: node 3 is cut off from node 1 by locked fault areas"
    );
    let shared = request(vec![
        robot(&map, 1, 1, EAST, &[3]),
        robot(&map, 2, 1, EAST, &[6]),
    ]);
    assert_eq!(
        planner.plan(&shared).unwrap_err(),
        PlanError::SharedNode(RobotId(1), RobotId(2), NodeId(1))
    );
    // Two robots that both want to rest on the same node cannot both hold it.
    let same_rest = request(vec![
        robot(&map, 1, 1, EAST, &[3]),
        robot(&map, 2, 4, EAST, &[3]),
    ]);
    assert_eq!(
        planner.plan(&same_rest).unwrap_err().to_string(),
        "robot R2: a goal is held for good by a robot that rests there first, in every order \
         tried; and no plan exists at all: two robots end on one node"
    );
}

/// A corridor 1-2-3 with a siding 4 off node 2: robot 2 rests on node 2, in robot 1's way.
/// Prioritised TEA* plans a robot at rest as a static obstacle and finds nothing; the
/// complete fallback sends robot 2 out of the way (into the siding, or ahead while robot 1
/// waits in the siding) and back.
#[test]
fn the_fallback_sends_a_robot_at_rest_aside_and_back() {
    let map = grid(3, 2, &[(1, 2), (2, 3), (2, 5)]);
    let req = request(vec![
        robot(&map, 1, 1, EAST, &[3]),
        robot(&map, 2, 2, EAST, &[]),
    ]);
    let plan = Planner::new(&map).plan(&req).unwrap();
    assert!(plan.fallback);
    assert_eq!(nodes_of(&map, &plan.robots[0]).last(), Some(&3));
    let aside = nodes_of(&map, &plan.robots[1]);
    assert!(aside.iter().any(|&n| n != 2), "{aside:?}");
    assert_eq!((aside[0], aside.last()), (2, Some(&2)));
    assert_conflict_free(&plan);
}

/// Two robots swapping the ends of a corridor with no siding: no 1-robust plan exists, and the
/// fallback proves it by trying every configuration.
#[test]
fn the_fallback_proves_a_swap_in_a_bare_corridor_unsolvable() {
    let map = grid(4, 1, &[(1, 2), (2, 3), (3, 4)]);
    let req = request(vec![
        robot(&map, 1, 1, EAST, &[4]),
        robot(&map, 2, 4, WEST, &[1]),
    ]);
    match Planner::new(&map).plan(&req) {
        Err(PlanError::NoPlanExists {
            robot,
            configurations,
            ..
        }) => {
            assert!(robot.is_some());
            // Two robots on four nodes in a row, in their order: at most 6 configurations.
            assert!((1..=6).contains(&configurations), "{configurations}");
        }
        other => panic!("expected a proof of no plan, got {other:?}"),
    }
}

/// Eight robots on a 4 x 3 grid, every one to the mirror node: a crowd prioritised planning
/// leaves to the fallback or solves; whichever plans it, the plan is 1-robust and ends every
/// robot at its goal, and the same request gives the same plan (the legality of every step is
/// checked on random floors, `tests/planner_props.rs`).
#[test]
fn a_crowd_gets_a_legal_plan_every_time() {
    let map = grid(4, 3, &full_grid_links(4, 3));
    let starts = [1, 2, 3, 4, 9, 10, 11, 12];
    let robots = starts
        .iter()
        .enumerate()
        .map(|(i, &s)| robot(&map, i as u32 + 1, s, EAST, &[13 - s]))
        .collect();
    let req = request(robots);
    let plan = Planner::new(&map).plan(&req).unwrap();
    assert_conflict_free(&plan);
    for (robot, want) in plan.robots.iter().zip(&req.robots) {
        assert_eq!(
            robot.steps.last().map(|s| s.node),
            want.goals.last().copied()
        );
    }
    assert_eq!(Planner::new(&map).plan(&req).unwrap(), plan);
}

#[test]
fn same_request_same_plan() {
    let map = grid(5, 5, &full_grid_links(5, 5));
    let req = request(vec![
        robot(&map, 1, 1, EAST, &[25, 5]),
        robot(&map, 2, 25, WEST, &[1]),
        robot(&map, 3, 13, NORTH, &[21, 3]),
    ]);
    let first = Planner::new(&map).plan(&req).unwrap();
    let mut warm = Planner::new(&map);
    warm.plan(&req).unwrap();
    assert_eq!(warm.plan(&req).unwrap(), first);
    assert_conflict_free(&first);
}

/// 1-robust: no robot on a node at layer k that another robot holds at k - 1, k or k + 1
/// (which also rules out swaps), and robots hold their final nodes.
pub(super) fn assert_conflict_free(plan: &FleetPlan) {
    let at = |r: &RobotPlan, k: u32| {
        r.steps
            .get(k as usize)
            .unwrap_or_else(|| r.steps.last().unwrap())
            .node
    };
    for k in 0..=plan.makespan.0 + 2 {
        for (i, a) in plan.robots.iter().enumerate() {
            for b in &plan.robots[i + 1..] {
                for (ka, kb) in [(k, k), (k, k + 1), (k + 1, k)] {
                    assert_ne!(
                        at(a, ka),
                        at(b, kb),
                        "robots {} (k = {ka}) and {} (k = {kb}) on one node",
                        a.id,
                        b.id
                    );
                }
            }
        }
    }
}

/// The interval search (`sipp.rs`) against the time-layer search (`search.rs`) on one robot's
/// query among random moving obstacles, resting robots, robots not yet planned and locks: both
/// are optimal, so they find paths of one length, or both fail.
mod interval_search_matches_time_layers {
    use super::super::heuristic::Heuristics;
    use super::super::reservation::Reservations;
    use super::super::search::{Obstacles, Prechecks, Query, Scratch};
    use super::super::sipp::IntervalSearch;
    use super::*;
    use proptest::prelude::*;

    const W: u32 = 6;
    const H: u32 = 5;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 600, max_global_rejects: 10_000, ..ProptestConfig::default() })]
        #[test]
        fn same_length(
            walks in proptest::collection::vec((0..W * H, proptest::collection::vec(0u8..5, 1..25)), 0..6),
            rests in proptest::collection::vec((0..W * H, 0u32..12), 0..3),
            pending in proptest::collection::vec(0..W * H, 0..3),
            locked in proptest::collection::vec(0..W * H, 0..3),
            start in 0..W * H, heading in 0u8..4, goals in proptest::collection::vec(0..W * H, 1..3),
            window in prop_oneof![Just(2u32), Just(8), Just(u32::MAX)],
            rotations in any::<bool>(),
        ) {
            let map = grid(W, H, &full_grid_links(W, H));
            let nodes = map.node_count();
            let planner = Planner::new(&map);
            let move_target = &planner.move_target;
            let mut heuristics = Heuristics::new(nodes, move_target);
            heuristics.count_rotations(rotations);
            let horizon = 60;
            let mut reservations = Reservations::new(nodes);
            reservations.reset(horizon);
            // Earlier robots: random walks from random nodes (a step 4 is a wait).
            for (slot, (from, steps)) in walks.iter().enumerate() {
                let mut n = *from;
                reservations.reserve(n as usize, 0, slot as u16);
                for (k, &s) in steps.iter().enumerate() {
                    if s < 4 {
                        let t = move_target[n as usize * 8 + usize::from(s) * 2];
                        if t != u32::MAX {
                            n = t;
                        }
                    }
                    reservations.reserve(n as usize, k as u32 + 1, slot as u16);
                }
            }
            for &(n, from) in &rests {
                reservations.hold(n as usize, from);
            }
            let mut pending_starts = vec![0u16; nodes];
            for &n in &pending {
                if n != start {
                    pending_starts[n as usize] = 1;
                }
            }
            let mut locked_nodes = vec![false; nodes];
            for &n in &locked {
                locked_nodes[n as usize] = true;
            }
            let fault_extra = vec![0u32; nodes];
            let goal_nodes: Vec<NodeIdx> = goals.iter().map(|&g| NodeIdx(g)).collect();
            for &g in &goal_nodes {
                heuristics.table(g);
            }
            let tables: Vec<&[u16]> = goal_nodes.iter().map(|&g| heuristics.cached(g)).collect();
            let mut chain = vec![0u32; goals.len()];
            for j in (1..goals.len()).rev() {
                let d = tables[j][goals[j - 1] as usize * 8..goals[j - 1] as usize * 8 + 8]
                    .iter().min().copied().unwrap();
                prop_assume!(d != u16::MAX);
                chain[j - 1] = chain[j] + u32::from(d);
            }
            let query = Query {
                start_node: start,
                start_heading: Heading::wrapping(usize::from(heading) * 2),
                goals: &goals,
                tables: &tables,
                chain: &chain,
                ignore_faults: false,
                horizon,
                weight_milli: 1000,
                one_step_robust: true,
                diagonal_links: false,
                rotations,
                max_expansions: 1_000_000,
            };
            let obstacles = Obstacles {
                reservations: &reservations,
                pending_starts: &pending_starts,
                pending_window: window,
                locked: &locked_nodes,
                fault_extra: &fault_extra,
            };
            prop_assume!(Prechecks::default().check(nodes, move_target, &query, &obstacles).is_ok());
            let layers = Scratch::default().search(nodes, move_target, &query, &obstacles);
            let intervals = IntervalSearch::default().search(nodes, move_target, &query, &obstacles);
            for found in [&layers, &intervals].into_iter().flatten() {
                // The interval search's path keeps the rules the time-layer one checks per layer.
                for (k, &(n, _)) in found.states.iter().enumerate().skip(1) {
                    let k = k as u32;
                    prop_assert!(reservations.is_free(n as usize, k));
                    prop_assert!(reservations.is_free(n as usize, k - 1));
                    prop_assert!(k >= horizon || reservations.is_free(n as usize, k + 1));
                    prop_assert!(k >= window || pending_starts[n as usize] == 0);
                    let moved = found.states[k as usize - 1].0 != n;
                    prop_assert!(!moved || !locked_nodes[n as usize]);
                }
            }
            match (&layers, &intervals) {
                (Ok(a), Ok(b)) => prop_assert_eq!(a.states.len(), b.states.len(), "{:?}\n{:?}", a.states, b.states),
                (Err(_), Err(_)) => {}
                _ => prop_assert!(false, "time layers {:?}, intervals {:?}",
                    layers.as_ref().map(|f| f.states.len()).map_err(|e| *e),
                    intervals.as_ref().map(|f| f.states.len()).map_err(|e| *e)),
            }
        }
    }
}

/// An aisle 1-2-...-8 with a siding near each end (10 below 2, 15 below 7): robots 1 and 2
/// stand on each other's goals in its middle. PIBT alone pushes them back and forth for ever (each
/// reaching its goal loses its priority to the other); with the swap emulation one backs off
/// ahead of the other to a siding's junction, where one takes the siding and they pass, in a few tens of
/// transitions: no search needed.
#[test]
fn the_complete_planner_passes_two_robots_in_an_aisle_without_searching() {
    let mut links: Vec<(u32, u32)> = (1..8).map(|n| (n, n + 1)).collect();
    links.extend([(2, 10), (7, 15)]);
    let map = grid(8, 2, &links);
    let req = request(vec![
        robot(&map, 1, 4, EAST, &[5]),
        robot(&map, 2, 5, WEST, &[4]),
    ]);
    let mut planner = Planner::new(&map);
    // PIBT with swaps takes 10 pops here; without them the search needs more than 20.
    planner.limit_fallback(20);
    let paths = planner
        .search_configurations(&req)
        .expect("PIBT with swaps plans it");
    let ends: Vec<u32> = paths
        .iter()
        .map(|p| map.id(NodeIdx(p.last().unwrap().0)).0)
        .collect();
    assert_eq!(ends, [5, 4]);
    let plan = Planner::complete_plan(&req, paths, 0, 0);
    assert_conflict_free(&plan);
}

/// The complete planner's plan is scheduled, not laid out in lockstep: robot 1 must turn
/// round before it moves (two rotation steps), robot 2, far from it, faces its way and goes
/// at once instead of waiting for robot 1's turn.
#[test]
fn the_complete_planner_does_not_hold_a_robot_for_another_s_turn() {
    let map = grid(5, 2, &full_grid_links(5, 2));
    let req = request(vec![
        robot(&map, 1, 2, WEST, &[3]),
        robot(&map, 2, 9, EAST, &[10]),
    ]);
    let paths = Planner::new(&map).search_configurations(&req).unwrap();
    let plan = Planner::complete_plan(&req, paths, 0, 0);
    assert_conflict_free(&plan);
    assert_eq!(actions_of(&plan.robots[0]), "srrm");
    assert_eq!(actions_of(&plan.robots[1]), "sm");
}
