use super::*;
use crate::geometry::Point;
use crate::map::{MapBuilder, NodeId};

// Every test runs on the same 5 x 3 grid, 1 m apart, links to the right and downwards:
//
//      0 -  1 -  2 -  3 -  4
//      |    |    |    |    |
//      5 -  6 -  7 -  8 -  9
//      |    |    |    |    |
//     10 - 11 - 12 - 13 - 14
//
// Node ids equal node indices, so `n(7)` is node 7 on the drawing.

const COLS: u32 = 5;
const ROWS: u32 = 3;

const R1: RobotId = RobotId(1);
const R2: RobotId = RobotId(2);
/// A robot that only ever drives around connected: it maps unfaulted nodes.
const SCOUT: RobotId = RobotId(9);

fn grid() -> Map {
    let mut b = MapBuilder::new("grid", COLS as f64, ROWS as f64);
    for r in 0..ROWS {
        for c in 0..COLS {
            let id = r * COLS + c;
            let idx = b
                .node(NodeId(id), Point::new(c as f64, r as f64))
                .expect("node");
            assert_eq!(idx, n(id), "node ids must equal indices");
        }
    }
    for r in 0..ROWS {
        for c in 0..COLS {
            let id = r * COLS + c;
            if c + 1 < COLS {
                b.link(NodeId(id), NodeId(id + 1)).expect("link");
            }
            if r + 1 < ROWS {
                b.link(NodeId(id), NodeId(id + COLS)).expect("link");
            }
        }
    }
    b.build().expect("map")
}

fn n(id: u32) -> NodeIdx {
    NodeIdx(id)
}

fn ns(ids: &[u32]) -> Vec<NodeIdx> {
    ids.iter().copied().map(n).collect()
}

fn set(ids: &[u32]) -> BTreeSet<NodeIdx> {
    ids.iter().copied().map(n).collect()
}

/// A connected robot arrives on each node in turn; none of them is faulted.
fn cross(cs: &mut CommunicationSupervisor, robot: RobotId, ids: &[u32]) {
    for &id in ids {
        assert_eq!(cs.observe_connected(robot, n(id)), vec![]);
    }
}

/// The expected node states: every node not listed is `NotMapped`.
#[derive(Default)]
struct States<'a> {
    faulted: &'a [u32],
    entry_exit: &'a [u32],
    frontier: &'a [u32],
    unfaulted: &'a [u32],
}

impl States<'_> {
    fn build(&self, map: &Map) -> Vec<NodeState> {
        let mut states = vec![NodeState::NotMapped; map.node_count()];
        for (ids, state) in [
            (self.faulted, NodeState::Faulted),
            (self.entry_exit, NodeState::EntryExit),
            (self.frontier, NodeState::Frontier),
            (self.unfaulted, NodeState::Unfaulted),
        ] {
            for &id in ids {
                assert_eq!(
                    states[id as usize],
                    NodeState::NotMapped,
                    "node {id} listed twice in the expectation"
                );
                states[id as usize] = state;
            }
        }
        states
    }
}

fn assert_states(cs: &CommunicationSupervisor, map: &Map, expected: States) {
    assert_eq!(cs.node_states(map), expected.build(map));
}

fn assert_fault(
    cs: &CommunicationSupervisor,
    id: u32,
    nodes: &[u32],
    entry_exit: &[u32],
    inside: &[RobotId],
) {
    let fault = cs.fault(id).unwrap_or_else(|| panic!("fault {id} missing"));
    assert_eq!(fault.nodes, set(nodes), "faulted nodes of fault {id}");
    assert_eq!(
        fault.entry_exit,
        set(entry_exit),
        "entry/exit of fault {id}"
    );
    assert_eq!(
        fault.inside,
        inside.iter().copied().collect::<BTreeSet<_>>(),
        "robots inside fault {id}"
    );
}

fn assert_close(actual: f64, expected: f64, what: &str) {
    assert!(
        (actual - expected).abs() < 1e-12,
        "{what}: {actual} != {expected}"
    );
}

/// Fig. 4.5a-c: R1 crossed 0 and 1 connected, the scout has been seen on 9; R1 goes silent on
/// 1 with 2, 3, 4, 9, 14 still to visit.
fn fig_4_5() -> (Map, CommunicationSupervisor) {
    let map = grid();
    let mut cs = CommunicationSupervisor::new(&map);
    cross(&mut cs, SCOUT, &[9]);
    cross(&mut cs, R1, &[0, 1]);
    let events = cs.robot_lost(R1, n(1), &ns(&[2, 3, 4, 9, 14]));
    assert_eq!(
        events,
        vec![CommEvent::Detected {
            robot: R1,
            fault: 1,
            nodes: ns(&[2, 3, 4]),
            entry_exit: ns(&[1, 9]),
        }]
    );
    (map, cs)
}

#[test]
fn node_state_names_match_the_report_format() {
    let names: Vec<&str> = [
        NodeState::NotMapped,
        NodeState::Unfaulted,
        NodeState::Faulted,
        NodeState::EntryExit,
        NodeState::Frontier,
    ]
    .iter()
    .map(|s| s.name())
    .collect();
    assert_eq!(
        names,
        [
            "not_mapped",
            "unfaulted",
            "faulted",
            "entry_exit",
            "frontier"
        ]
    );
}

#[test]
fn fresh_supervisor_has_nothing_mapped() {
    let map = grid();
    let cs = CommunicationSupervisor::new(&map);
    assert_states(&cs, &map, States::default());
    assert!(cs.faults().is_empty());
    assert!(cs.lost().is_empty());
    assert!(!cs.any_lost());
    assert!(cs.locked_nodes().is_empty());
    assert!(cs.locked_entries().is_empty());
    assert_eq!(cs.fault_probability(), vec![0.0; map.node_count()]);
}

#[test]
fn connected_robots_map_the_nodes_they_cross_as_unfaulted() {
    let map = grid();
    let mut cs = CommunicationSupervisor::new(&map);
    cross(&mut cs, R1, &[0, 1, 6]);
    assert_eq!(cs.observe_connected(R2, n(14)), vec![]);
    assert_states(
        &cs,
        &map,
        States {
            unfaulted: &[0, 1, 6, 14],
            ..States::default()
        },
    );
    assert!(cs.faults().is_empty());
}

#[test]
fn fig_4_5_silent_robot_estimates_fault_up_to_first_unfaulted_node() {
    let (map, cs) = fig_4_5();
    assert_eq!(cs.faults().len(), 1);
    assert_fault(&cs, 1, &[2, 3, 4], &[1, 9], &[R1]);
    assert_eq!(
        cs.lost(),
        &[LostRobot {
            robot: R1,
            fault: 1,
            entry: n(1),
            path: ns(&[2, 3, 4]),
            estimated_exit: Some(n(9)),
        }]
    );
    assert!(cs.is_lost(R1));
    assert!(!cs.is_lost(R2));
    assert!(cs.any_lost());
    // Frontier: the not-mapped neighbours of the faulted nodes (7 below 2, 8 below 3; 9 below 4
    // is an entry/exit node).
    assert_states(
        &cs,
        &map,
        States {
            faulted: &[2, 3, 4],
            entry_exit: &[1, 9],
            frontier: &[7, 8],
            unfaulted: &[0],
        },
    );
}

#[test]
fn fig_4_5d_found_before_estimated_exit_corrects_fault() {
    let (map, mut cs) = fig_4_5();
    // Seen again on 3: 3 was the last faulted node it needed, 4 was estimated wrongly.
    let events = cs.robot_found(R1, n(3));
    assert_eq!(
        events,
        vec![CommEvent::Corrected {
            robot: R1,
            fault: 1,
            exit: n(3),
            removed: ns(&[4]),
        }]
    );
    assert!(cs.lost().is_empty());
    assert!(!cs.is_lost(R1));
    // Thesis 4.2.1: the possible entry/exit nodes are corrected too. The estimate's exit 9 is
    // no neighbour of the corrected fault, so it is no longer one of its entries.
    assert_fault(&cs, 1, &[2], &[1, 3], &[]);
    assert_states(
        &cs,
        &map,
        States {
            faulted: &[2],
            entry_exit: &[1, 3],
            frontier: &[7],
            unfaulted: &[0, 9],
        },
    );
    // The exit node has communication: once the fault is gone it shows as unfaulted, while the
    // removed estimate node 4 is not mapped.
    assert_eq!(
        cs.observe_connected(R2, n(2)),
        vec![CommEvent::Removed {
            fault: 1,
            by: R2,
            node: n(2),
        }]
    );
    assert_states(
        &cs,
        &map,
        States {
            unfaulted: &[0, 1, 2, 3, 9],
            ..States::default()
        },
    );
}

#[test]
fn found_at_estimated_exit_keeps_whole_estimate() {
    let (map, mut cs) = fig_4_5();
    assert_eq!(
        cs.robot_found(R1, n(9)),
        vec![CommEvent::Corrected {
            robot: R1,
            fault: 1,
            exit: n(9),
            removed: vec![],
        }]
    );
    assert_fault(&cs, 1, &[2, 3, 4], &[1, 9], &[]);
    assert_states(
        &cs,
        &map,
        States {
            faulted: &[2, 3, 4],
            entry_exit: &[1, 9],
            frontier: &[7, 8],
            unfaulted: &[0],
        },
    );
}

#[test]
fn estimate_reaches_path_end_when_no_unfaulted_node_ahead() {
    let map = grid();
    let mut cs = CommunicationSupervisor::new(&map);
    cross(&mut cs, R1, &[5, 6]);
    assert_eq!(
        cs.robot_lost(R1, n(6), &ns(&[7, 8])),
        vec![CommEvent::Detected {
            robot: R1,
            fault: 1,
            nodes: ns(&[7, 8]),
            entry_exit: ns(&[6]),
        }]
    );
    assert_fault(&cs, 1, &[7, 8], &[6], &[R1]);
    assert_states(
        &cs,
        &map,
        States {
            faulted: &[7, 8],
            entry_exit: &[6],
            frontier: &[2, 3, 9, 12, 13],
            unfaulted: &[5],
        },
    );
    // Seen off its predicted path (it went on beyond the plan's end): it crossed all of it.
    assert_eq!(
        cs.robot_found(R1, n(13)),
        vec![CommEvent::Corrected {
            robot: R1,
            fault: 1,
            exit: n(13),
            removed: vec![],
        }]
    );
    assert_fault(&cs, 1, &[7, 8], &[6, 13], &[]);
    assert_states(
        &cs,
        &map,
        States {
            faulted: &[7, 8],
            entry_exit: &[6, 13],
            frontier: &[2, 3, 9, 12],
            unfaulted: &[5],
        },
    );
}

#[test]
fn robot_silent_where_it_stands_faults_its_own_node() {
    let map = grid();
    let mut cs = CommunicationSupervisor::new(&map);
    // Never localised: node 12 is not known to have communication.
    assert_eq!(
        cs.robot_lost(R1, n(12), &[]),
        vec![CommEvent::Detected {
            robot: R1,
            fault: 1,
            nodes: ns(&[12]),
            entry_exit: vec![],
        }]
    );
    assert_eq!(cs.locked_nodes(), ns(&[12]));
    assert_states(
        &cs,
        &map,
        States {
            faulted: &[12],
            frontier: &[7, 11, 13],
            ..States::default()
        },
    );
    // Seen again where it stood: the node has communication after all and the empty fault
    // is gone.
    assert_eq!(
        cs.robot_found(R1, n(12)),
        vec![CommEvent::Corrected {
            robot: R1,
            fault: 1,
            exit: n(12),
            removed: vec![],
        }]
    );
    assert!(cs.faults().is_empty());
    assert_states(
        &cs,
        &map,
        States {
            unfaulted: &[12],
            ..States::default()
        },
    );
}

#[test]
fn second_robot_silent_at_entry_exit_node_extends_fault() {
    let (map, mut cs) = fig_4_5();
    cross(&mut cs, SCOUT, &[12]);
    cross(&mut cs, R2, &[14, 9]);
    // R2 goes silent on 9, the fault's estimated exit, heading back through 4 and 3 and on
    // through 8 and 13 to 12, where the scout had communication.
    let events = cs.robot_lost(R2, n(9), &ns(&[4, 3, 8, 13, 12, 11]));
    assert_eq!(
        events,
        vec![CommEvent::Extended {
            robot: R2,
            fault: 1,
            added: ns(&[8, 13]),
        }]
    );
    assert_eq!(cs.faults().len(), 1);
    assert_fault(&cs, 1, &[2, 3, 4, 8, 13], &[1, 9, 12], &[R1, R2]);
    assert_eq!(
        cs.lost()[1],
        LostRobot {
            robot: R2,
            fault: 1,
            entry: n(9),
            path: ns(&[4, 3, 8, 13]),
            estimated_exit: Some(n(12)),
        }
    );
    assert_eq!(cs.locked_nodes(), ns(&[2, 3, 4, 8, 13]));
    assert_eq!(cs.locked_entries(), ns(&[1, 9, 12]));
    assert_states(
        &cs,
        &map,
        States {
            faulted: &[2, 3, 4, 8, 13],
            entry_exit: &[1, 9, 12],
            frontier: &[7],
            unfaulted: &[0, 14],
        },
    );
}

#[test]
fn silent_at_exit_of_mapped_fault_with_nobody_inside_extends_it() {
    // Fig. 4.8e: a robot re-enters an adjusted fault through one of its entry/exit nodes.
    let (_map, mut cs) = fig_4_5();
    cs.robot_found(R1, n(9));
    cross(&mut cs, R2, &[14, 9]);
    assert_eq!(
        cs.robot_lost(R2, n(9), &ns(&[4, 3, 2, 1, 0])),
        vec![CommEvent::Extended {
            robot: R2,
            fault: 1,
            added: vec![],
        }]
    );
    assert_fault(&cs, 1, &[2, 3, 4], &[1, 9], &[R2]);
    assert_eq!(cs.locked_nodes(), ns(&[2, 3, 4]));
}

/// Fault 1: R1 went silent on 0 and was predicted to cross 1, 2, 3 up to 4, where the scout
/// has communication.
fn top_row_fault() -> (Map, CommunicationSupervisor) {
    let map = grid();
    let mut cs = CommunicationSupervisor::new(&map);
    cross(&mut cs, SCOUT, &[4]);
    cross(&mut cs, R1, &[0]);
    assert_eq!(
        cs.robot_lost(R1, n(0), &ns(&[1, 2, 3, 4])),
        vec![CommEvent::Detected {
            robot: R1,
            fault: 1,
            nodes: ns(&[1, 2, 3]),
            entry_exit: ns(&[0, 4]),
        }]
    );
    (map, cs)
}

#[test]
fn sixty_percent_of_estimate_in_mapped_fault_merges_into_it() {
    let (map, mut cs) = top_row_fault();
    cs.robot_found(R1, n(4));
    assert_fault(&cs, 1, &[1, 2, 3], &[0, 4], &[]);
    // R2 goes silent on 10, not an entry of fault 1; 3 of its 5 estimated nodes (1, 2, 3) are
    // in fault 1: exactly 60 %.
    cross(&mut cs, R2, &[10]);
    let events = cs.robot_lost(R2, n(10), &ns(&[5, 6, 1, 2, 3, 4]));
    assert_eq!(
        events,
        vec![CommEvent::Merged {
            robot: R2,
            into: 1,
            from: None,
            added: ns(&[5, 6]),
        }]
    );
    assert_eq!(cs.faults().len(), 1);
    assert_fault(&cs, 1, &[1, 2, 3, 5, 6], &[0, 4, 10], &[R2]);
    assert_eq!(cs.lost()[0].fault, 1);
    assert_eq!(cs.lost()[0].path, ns(&[5, 6, 1, 2, 3]));
    assert_states(
        &cs,
        &map,
        States {
            faulted: &[1, 2, 3, 5, 6],
            entry_exit: &[0, 4, 10],
            frontier: &[7, 8, 11],
            ..States::default()
        },
    );
}

#[test]
fn fig_4_8_less_than_sixty_percent_without_common_nodes_is_a_distinct_fault() {
    let (map, mut cs) = top_row_fault();
    cross(&mut cs, SCOUT, &[10]);
    cross(&mut cs, R2, &[14]);
    // R2 goes silent on 14 on the bottom row: none of 13, 12, 11 is in fault 1.
    let events = cs.robot_lost(R2, n(14), &ns(&[13, 12, 11, 10]));
    assert_eq!(
        events,
        vec![CommEvent::Detected {
            robot: R2,
            fault: 2,
            nodes: ns(&[13, 12, 11]),
            entry_exit: ns(&[10, 14]),
        }]
    );
    assert_eq!(cs.faults().len(), 2);
    assert_fault(&cs, 1, &[1, 2, 3], &[0, 4], &[R1]);
    assert_fault(&cs, 2, &[11, 12, 13], &[10, 14], &[R2]);
    assert_eq!(cs.locked_nodes(), ns(&[1, 2, 3, 11, 12, 13]));
    assert_eq!(cs.locked_entries(), ns(&[0, 4, 10, 14]));
    assert_states(
        &cs,
        &map,
        States {
            faulted: &[1, 2, 3, 11, 12, 13],
            entry_exit: &[0, 4, 10, 14],
            frontier: &[6, 7, 8],
            ..States::default()
        },
    );
    // Fig. 4.8c-d: each fault is adjusted on its own.
    assert_eq!(
        cs.robot_found(R2, n(12)),
        vec![CommEvent::Corrected {
            robot: R2,
            fault: 2,
            exit: n(12),
            removed: ns(&[11]),
        }]
    );
    assert_fault(&cs, 1, &[1, 2, 3], &[0, 4], &[R1]);
    // 10, the exit its estimate expected, is no neighbour of the corrected fault any more.
    assert_fault(&cs, 2, &[13], &[12, 14], &[]);
    assert_eq!(cs.locked_nodes(), ns(&[1, 2, 3]));
}

#[test]
fn fig_4_6_faults_sharing_faulted_nodes_merge_into_one() {
    let (map, mut cs) = top_row_fault();
    cross(&mut cs, SCOUT, &[11]);
    cross(&mut cs, R2, &[9]);
    // R2 goes silent on 9 (not an entry of fault 1) at the same time: only 3 and 2 of its
    // estimate 8, 3, 2, 7, 12 are in fault 1 (40 %), so it maps a new fault, which shares
    // faulted nodes with fault 1 and absorbs it.
    let events = cs.robot_lost(R2, n(9), &ns(&[8, 3, 2, 7, 12, 11]));
    assert_eq!(
        events,
        vec![
            CommEvent::Detected {
                robot: R2,
                fault: 2,
                nodes: ns(&[8, 3, 2, 7, 12]),
                entry_exit: ns(&[9, 11]),
            },
            CommEvent::Merged {
                robot: R2,
                into: 2,
                from: Some(1),
                added: ns(&[1]),
            },
        ]
    );
    assert_eq!(cs.faults().len(), 1);
    assert!(cs.fault(1).is_none());
    assert_fault(&cs, 2, &[1, 2, 3, 7, 8, 12], &[0, 4, 9, 11], &[R1, R2]);
    assert!(cs.lost().iter().all(|l| l.fault == 2));
    assert_eq!(cs.locked_nodes(), ns(&[1, 2, 3, 7, 8, 12]));
    assert_states(
        &cs,
        &map,
        States {
            faulted: &[1, 2, 3, 7, 8, 12],
            entry_exit: &[0, 4, 9, 11],
            frontier: &[6, 13],
            ..States::default()
        },
    );
    // Fig. 4.6d: R1 is seen on 2; 3 is after its exit but R2 still has to cross it, so it stays.
    assert_eq!(
        cs.robot_found(R1, n(2)),
        vec![CommEvent::Corrected {
            robot: R1,
            fault: 2,
            exit: n(2),
            removed: vec![],
        }]
    );
    assert_fault(&cs, 2, &[1, 3, 7, 8, 12], &[0, 2, 4, 9, 11], &[R2]);
    assert_eq!(cs.locked_nodes(), ns(&[1, 3, 7, 8, 12]));
    assert_eq!(
        cs.robot_found(R2, n(12)),
        vec![CommEvent::Corrected {
            robot: R2,
            fault: 2,
            exit: n(12),
            removed: vec![],
        }]
    );
    // 11, the expected exit, is dropped: R2 came out at 12 and 11 borders no faulted node.
    assert_fault(&cs, 2, &[1, 3, 7, 8], &[0, 2, 4, 9, 12], &[]);
    assert!(cs.locked_nodes().is_empty());
}

#[test]
fn recovery_path_into_another_fault_merges_them() {
    let (_map, mut cs) = top_row_fault();
    cross(&mut cs, SCOUT, &[10]);
    cross(&mut cs, R2, &[14]);
    cs.robot_lost(R2, n(14), &ns(&[13, 12, 11, 10]));
    assert_eq!(cs.faults().len(), 2);
    // Recovery Mode sends R2 up through 7 to 2: the path reaches into fault 1.
    let events = cs.add_recovery_path(R2, &ns(&[12, 7, 2]));
    assert_eq!(
        events,
        vec![
            CommEvent::RecoveryPathAdded {
                robot: R2,
                fault: 2,
                added: ns(&[7, 2]),
            },
            CommEvent::Merged {
                robot: R2,
                into: 2,
                from: Some(1),
                added: ns(&[1, 3]),
            },
        ]
    );
    assert_eq!(cs.faults().len(), 1);
    assert_fault(
        &cs,
        2,
        &[1, 2, 3, 7, 11, 12, 13],
        &[0, 4, 10, 14],
        &[R1, R2],
    );
    assert!(cs.lost().iter().all(|l| l.fault == 2));
}

#[test]
fn fig_4_10_connected_robot_on_faulted_node_removes_fault_nobody_is_in() {
    let map = grid();
    let mut cs = CommunicationSupervisor::new(&map);
    cross(&mut cs, SCOUT, &[9]);
    // R1 was never localised on 1 (it started there), so 1 is not unfaulted yet.
    cs.robot_lost(R1, n(1), &ns(&[2, 3, 4, 9]));
    cs.robot_found(R1, n(9));
    assert_fault(&cs, 1, &[2, 3, 4], &[1, 9], &[]);
    assert_states(
        &cs,
        &map,
        States {
            faulted: &[2, 3, 4],
            entry_exit: &[1, 9],
            frontier: &[7, 8],
            ..States::default()
        },
    );
    // Fig. 4.10e: R2 has communication on 3.
    assert_eq!(
        cs.observe_connected(R2, n(3)),
        vec![CommEvent::Removed {
            fault: 1,
            by: R2,
            node: n(3),
        }]
    );
    assert!(cs.faults().is_empty());
    // Faulted nodes not mapped, the node seen unfaulted, the entry/exit nodes unfaulted.
    assert_states(
        &cs,
        &map,
        States {
            unfaulted: &[1, 3, 9],
            ..States::default()
        },
    );
    // A new loss maps a new fault with a new id.
    cross(&mut cs, R2, &[8]);
    assert_eq!(
        cs.robot_lost(R2, n(8), &ns(&[7, 6])),
        vec![CommEvent::Detected {
            robot: R2,
            fault: 2,
            nodes: ns(&[7, 6]),
            entry_exit: ns(&[8]),
        }]
    );
}

#[test]
fn connected_robot_on_faulted_node_with_silent_robot_inside_clears_only_that_node() {
    let (map, mut cs) = fig_4_5();
    assert_eq!(
        cs.observe_connected(R2, n(3)),
        vec![CommEvent::Cleared {
            fault: 1,
            by: R2,
            node: n(3),
        }]
    );
    assert_fault(&cs, 1, &[2, 4], &[1, 9], &[R1]);
    assert_eq!(cs.locked_nodes(), ns(&[2, 4]));
    assert_states(
        &cs,
        &map,
        States {
            faulted: &[2, 4],
            entry_exit: &[1, 9],
            frontier: &[7],
            unfaulted: &[0, 3],
        },
    );
    // Seen on an entry/exit node: no fault has it as faulted, nothing happens to the fault.
    assert_eq!(cs.observe_connected(R2, n(9)), vec![]);
    assert_fault(&cs, 1, &[2, 4], &[1, 9], &[R1]);
}

#[test]
fn locked_nodes_are_faults_with_a_robot_inside_until_everybody_is_found() {
    let (_map, mut cs) = fig_4_5();
    assert_eq!(cs.locked_nodes(), ns(&[2, 3, 4]));
    assert_eq!(cs.locked_entries(), ns(&[1, 9]));
    cross(&mut cs, R2, &[14, 9]);
    cs.robot_lost(R2, n(9), &ns(&[4, 3, 8, 13]));
    assert_eq!(cs.locked_nodes(), ns(&[2, 3, 4, 8, 13]));
    // R1 comes out on 9 (its estimated exit): R2 is still inside, the fault stays locked.
    cs.robot_found(R1, n(9));
    assert_eq!(cs.locked_nodes(), ns(&[2, 3, 4, 8, 13]));
    assert_eq!(cs.locked_entries(), ns(&[1, 9]));
    // R2 comes out on 13: nobody is inside, nothing is locked, the fault stays mapped.
    cs.robot_found(R2, n(13));
    assert!(cs.locked_nodes().is_empty());
    assert!(cs.locked_entries().is_empty());
    assert_fault(&cs, 1, &[2, 3, 4, 8], &[1, 9, 13], &[]);
    assert!(!cs.any_lost());
}

#[test]
fn only_faults_with_a_robot_inside_are_locked() {
    let (_map, mut cs) = top_row_fault();
    cross(&mut cs, SCOUT, &[10]);
    cross(&mut cs, R2, &[14]);
    cs.robot_lost(R2, n(14), &ns(&[13, 12, 11, 10]));
    cs.robot_found(R1, n(4));
    assert_eq!(cs.locked_nodes(), ns(&[11, 12, 13]));
    assert_eq!(cs.locked_entries(), ns(&[10, 14]));
}

#[test]
fn fault_probability_counts_silent_stays_and_half_entry_exit_stays() {
    let (_map, mut cs) = fig_4_5();
    // R1's stay on 0 was heard (it left for 1 with radio); its stay on 1 ended in silence: half
    // lost, half heard. Nothing it crossed silently is counted before it is heard again.
    let p = cs.fault_probability();
    assert_close(p[1], 0.5, "entry node 1 while R1 is silent");
    assert_eq!(p[0], 0.0);
    assert_eq!(p[2], 0.0, "2 is only estimated so far");
    cs.robot_found(R1, n(3));
    // Crossed while silent: 2, a whole lost stay. Exit 3: heard again part way, so half lost
    // and (until it leaves) nothing heard. 4 was only estimated, 0 and 9 were never lost.
    let p = cs.fault_probability();
    assert_close(p[2], 1.0, "node 2");
    assert_close(p[1], 0.5, "entry node 1");
    assert_close(p[3], 1.0, "exit node 3 before R1 leaves it");
    for id in [0, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14] {
        assert_eq!(p[id], 0.0, "node {id} was never lost");
    }
    // R1 leaves 3 with radio: the heard half of that stay is credited.
    cross(&mut cs, R1, &[8]);
    assert_close(
        cs.fault_probability()[3],
        0.5,
        "exit node 3 after R1 left it",
    );
    // A connected robot on 2 removes the fault, but the history stays and is diluted only as
    // its stays end: one heard stay, then a second.
    assert_eq!(
        cs.observe_connected(R2, n(2)),
        vec![CommEvent::Removed {
            fault: 1,
            by: R2,
            node: n(2),
        }]
    );
    assert_close(
        cs.fault_probability()[2],
        1.0,
        "node 2 while R2 is still on it",
    );
    cross(&mut cs, R2, &[7]);
    assert_close(
        cs.fault_probability()[2],
        0.5,
        "node 2 after one heard stay",
    );
    // Seen again and again on the same node is one stay, not many.
    cross(&mut cs, R2, &[2, 2, 2, 7]);
    assert_close(
        cs.fault_probability()[2],
        1.0 / 3.0,
        "node 2 after two heard stays",
    );
    assert_eq!(cs.fault_probability()[0], 0.0);
}

#[test]
fn fault_probability_counts_every_crossed_node_when_found_at_estimated_exit() {
    let (_map, mut cs) = fig_4_5();
    cs.robot_found(R1, n(9));
    let p = cs.fault_probability();
    for id in [2, 3, 4] {
        assert_close(p[id], 1.0, "crossed node");
    }
    // The scout is still on 9, so none of 9's stays has ended heard yet.
    assert_close(p[1], 0.5, "entry node 1");
    assert_close(p[9], 1.0, "exit node 9");
    cross(&mut cs, SCOUT, &[14]);
    assert_close(
        cs.fault_probability()[9],
        0.5 / 1.5,
        "exit node 9 after the scout left",
    );
    assert_eq!(p[0], 0.0);
}

#[test]
fn silent_stay_that_comes_back_where_it_went_silent_is_half_lost() {
    let map = grid();
    let mut cs = CommunicationSupervisor::new(&map);
    cross(&mut cs, R1, &[5, 6]);
    cs.robot_lost(R1, n(6), &ns(&[7, 8]));
    cs.robot_found(R1, n(6));
    cross(&mut cs, R1, &[11]);
    // Half lost going silent, half lost coming back, the two heard halves credited.
    assert_close(cs.fault_probability()[6], 0.5, "node 6");
    assert_eq!(cs.fault_probability()[7], 0.0, "7 was never reached");
}

#[test]
fn recovery_path_nodes_join_the_fault_except_unfaulted_ones() {
    let (map, mut cs) = fig_4_5();
    cross(&mut cs, SCOUT, &[13]);
    // Recovery Mode sends R1 down from 3 through 8 and 13 to 12: 3 is already faulted, 13 has
    // communication.
    let events = cs.add_recovery_path(R1, &ns(&[3, 8, 13, 12]));
    assert_eq!(
        events,
        vec![CommEvent::RecoveryPathAdded {
            robot: R1,
            fault: 1,
            added: ns(&[8, 12]),
        }]
    );
    assert_fault(&cs, 1, &[2, 3, 4, 8, 12], &[1, 9], &[R1]);
    assert_eq!(cs.locked_nodes(), ns(&[2, 3, 4, 8, 12]));
    assert_eq!(cs.lost()[0].path, ns(&[2, 3, 4, 8, 13, 12]));
    assert_states(
        &cs,
        &map,
        States {
            faulted: &[2, 3, 4, 8, 12],
            entry_exit: &[1, 9],
            frontier: &[7, 11],
            unfaulted: &[0, 13],
        },
    );
    // A robot that is not lost has no fault to add a path to.
    let before = cs.clone();
    assert_eq!(cs.add_recovery_path(R2, &ns(&[5, 6])), vec![]);
    assert_eq!(cs, before);
}

#[test]
fn robot_lost_twice_is_reported_once() {
    let (_map, mut cs) = fig_4_5();
    let before = cs.clone();
    assert_eq!(cs.robot_lost(R1, n(3), &ns(&[8, 13])), vec![]);
    assert_eq!(cs, before);
    assert_eq!(cs.lost().len(), 1);
    assert_eq!(cs.faults().len(), 1);
}

#[test]
fn robot_found_when_not_lost_changes_nothing() {
    let (_map, mut cs) = fig_4_5();
    let before = cs.clone();
    assert_eq!(cs.robot_found(R2, n(3)), vec![]);
    assert_eq!(cs, before);
    // Found twice: the second time it is no longer lost.
    cs.robot_found(R1, n(3));
    let after = cs.clone();
    assert_eq!(cs.robot_found(R1, n(2)), vec![]);
    assert_eq!(cs, after);
}

#[test]
fn out_of_range_node_is_ignored_by_observe_connected() {
    let (_map, mut cs) = fig_4_5();
    let before = cs.clone();
    assert_eq!(cs.observe_connected(R2, NodeIdx(15)), vec![]);
    assert_eq!(cs.observe_connected(R2, NodeIdx(u32::MAX)), vec![]);
    assert_eq!(cs, before);
}

/// Two robots silent at once (a late camera frame): each loss is taken back alone, and the
/// fault map ends as if neither had been lost, with what the scout showed meanwhile.
#[test]
fn two_overlapping_losses_are_each_taken_back() {
    let map = grid();
    let mut cs = CommunicationSupervisor::new(&map);
    cross(&mut cs, R1, &[0, 1]);
    cross(&mut cs, R2, &[10, 11]);
    cross(&mut cs, SCOUT, &[4]);
    let mut expected = CommunicationSupervisor::new(&map);
    cross(&mut expected, R1, &[0, 1]);
    cross(&mut expected, R2, &[10, 11]);
    cross(&mut expected, SCOUT, &[4]);

    assert!(!cs.robot_lost(R1, n(1), &ns(&[2, 3])).is_empty());
    cross(&mut cs, SCOUT, &[9]);
    assert!(!cs.robot_lost(R2, n(11), &ns(&[12, 13])).is_empty());
    assert!(cs.is_provisional(R1) && cs.is_provisional(R2));
    assert!(cs.take_back(R1, n(1)).is_some());
    assert!(cs.is_lost(R2) && !cs.is_lost(R1));
    assert_eq!(cs.faulted_nodes(), set(&[12, 13]), "R2's loss still stands");
    assert!(cs.take_back(R2, n(11)).is_some());
    cross(&mut expected, SCOUT, &[9]);
    cross(&mut expected, R1, &[1]);
    cross(&mut expected, R2, &[11]);
    assert_eq!(cs.state(), expected.state());
    assert!(!cs.is_provisional(R1) && !cs.is_provisional(R2));
}

/// A settled loss stands: it cannot be taken back, and taking back another robot's loss made
/// after it keeps it.
#[test]
fn a_settled_loss_stands_when_a_later_one_is_taken_back() {
    let map = grid();
    let mut cs = CommunicationSupervisor::new(&map);
    cross(&mut cs, R1, &[0, 1]);
    cross(&mut cs, R2, &[10, 11]);
    cs.robot_lost(R1, n(1), &ns(&[2, 3]));
    cs.robot_lost(R2, n(11), &ns(&[12, 13]));
    cs.settle(R1);
    assert_eq!(cs.take_back(R1, n(1)), None, "settled");
    assert!(cs.take_back(R2, n(11)).is_some());
    assert!(cs.is_lost(R1) && !cs.is_lost(R2));
    assert_eq!(cs.faulted_nodes(), set(&[2, 3]));
    assert!(!cs.is_provisional(R1));
    // Found later, it corrects its fault as any robot heard again does.
    assert!(!cs.robot_found(R1, n(2)).is_empty());
    assert!(!cs.is_lost(R1));
}

/// A robot heard again too late is found, not taken back; its loss settles with it.
#[test]
fn a_robot_found_is_no_longer_provisional() {
    let map = grid();
    let mut cs = CommunicationSupervisor::new(&map);
    cross(&mut cs, R1, &[0, 1]);
    cs.robot_lost(R1, n(1), &ns(&[2, 3]));
    cs.robot_found(R1, n(3));
    assert!(!cs.is_provisional(R1));
    assert_eq!(cs.take_back(R1, n(3)), None);
}
