//! Full TEA* replans: every thesis mission on the shop floor, and 10, 50 and 100 robots with
//! random tasks on the warehouse map. The planner is warm (heuristic tables cached), as it is
//! during a run, where every replan reuses the planner of the map.

use agv_supervisor::geometry::Heading;
use agv_supervisor::map::{read_map, Map, NodeIdx};
use agv_supervisor::mission::{load_mission, RobotId};
use agv_supervisor::plan::{PlanRequest, Planner, RobotRequest};
use std::path::Path;

fn main() {
    divan::main();
}

const THESIS_MISSIONS: &[&str] = &[
    "test-a",
    "test-b",
    "test-c",
    "test-d",
    "test-d-prime",
    "fault-mission",
    "test-e",
    "test-f",
    "test-g",
    "test-g-prime",
    "test-h",
    "test-h-prime",
];

#[divan::bench(args = THESIS_MISSIONS)]
fn shopfloor_replan(bencher: divan::Bencher, mission: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("missions")
        .join(format!("{mission}.toml"));
    let (mission, map) = load_mission(&path, None).expect("thesis mission loads");
    let request = PlanRequest::from_mission(&mission, &map);
    let mut planner = Planner::new(&map);
    planner.plan(&request).expect("thesis mission plans");
    bencher.bench_local(|| planner.plan(divan::black_box(&request)).map(|p| p.makespan));
}

/// `robots` robots on distinct random nodes, each with one random workstation and a distinct
/// random rest node; a fixed seed, so every run plans the same fleet.
fn random_fleet(map: &Map, robots: usize, seed: u64) -> PlanRequest {
    let mut state = seed;
    let mut next = move |bound: usize| {
        // SplitMix64: the bench's own seeded generator.
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) % bound as u64) as usize
    };
    let n = map.node_count();
    let stations: Vec<NodeIdx> = map.stations().values().copied().collect();
    let mut starts = Vec::new();
    let mut rests = Vec::new();
    let mut fleet = Vec::new();
    for i in 0..robots {
        let start = loop {
            let c = next(n);
            if !starts.contains(&c) {
                break c;
            }
        };
        let rest = loop {
            let c = next(n);
            if !rests.contains(&c) {
                break c;
            }
        };
        starts.push(start);
        rests.push(rest);
        fleet.push(RobotRequest {
            id: RobotId(i as u32 + 1),
            node: NodeIdx(start as u32),
            heading: Heading::wrapping(next(8)),
            goals: vec![stations[next(stations.len())], NodeIdx(rest as u32)],
            priority: i as u32 + 1,
            ignore_faults: false,
        });
    }
    PlanRequest {
        robots: fleet,
        fault_probability: Vec::new(),
        fault_cost: 10.0,
        locked: Vec::new(),
    }
}

#[divan::bench(args = [10, 50, 100])]
fn warehouse_replan(bencher: divan::Bencher, robots: usize) {
    let map = read_map(&Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/warehouse.xml"))
        .expect("warehouse map loads");
    let request = random_fleet(&map, robots, 7);
    let mut planner = Planner::new(&map);
    planner
        .plan(&request)
        .expect("the seeded warehouse fleet plans");
    bencher.bench_local(|| planner.plan(divan::black_box(&request)).map(|p| p.makespan));
}
