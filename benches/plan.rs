//! Full TEA* replans: every thesis mission on the shop floor, and 10, 50 and 100 robots with
//! random tasks on the warehouse map; and the complete fallback on crowded shop floors that
//! prioritised TEA* finds no plan for. The planner is warm (heuristic tables cached), as it is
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

/// The bench's own seeded generator (SplitMix64): each call gives a number below `bound`.
fn seeded_below(seed: u64) -> impl FnMut(usize) -> usize {
    let mut state = seed;
    move |bound: usize| {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) % bound as u64) as usize
    }
}

/// `robots` robots parked on distinct random aisle nodes (not stations, nor the node in front of
/// one, where a parked robot would wall the station off); each fetches from a random station and
/// returns to its parking node. A fixed seed, so every run plans the same fleet.
fn random_fleet(map: &Map, robots: usize, seed: u64) -> PlanRequest {
    let mut next = seeded_below(seed);
    let stations: Vec<NodeIdx> = map.stations().values().copied().collect();
    let in_front = |n: &NodeIdx| map.neighbours(*n).any(|(m, _)| stations.contains(&m));
    let mut parking: Vec<NodeIdx> = (0..map.node_count() as u32)
        .map(NodeIdx)
        .filter(|n| !stations.contains(n) && !in_front(n))
        .collect();
    let mut fleet = Vec::new();
    for i in 0..robots {
        let home = parking.swap_remove(next(parking.len()));
        fleet.push(RobotRequest {
            id: RobotId(i as u32 + 1),
            node: home,
            heading: Heading::wrapping(next(8)),
            goals: vec![stations[next(stations.len())], home],
            priority: i as u32 + 1,
            ignore_faults: false,
        });
    }
    // Fleet scale: the greedier search, each path within 1.5 x its optimum (see PlanRequest).
    PlanRequest {
        heuristic_weight: 1.5,
        ..PlanRequest::without_faults(fleet, 10.0)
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

/// Eight robots on the shop floor's ten stations, each sent to another station of the ten: the
/// first `count` seeds whose request prioritised TEA* cannot plan, so the complete fallback
/// (`plan::complete`) does. Each replan runs TEA*'s rounds first, as in a run.
fn crowds_for_the_fallback(map: &Map, count: usize) -> Vec<PlanRequest> {
    let stations: Vec<NodeIdx> = map.stations().values().copied().collect();
    let mut planner = Planner::new(map);
    let mut found = Vec::new();
    for seed in 1..2000u64 {
        let mut next = seeded_below(seed);
        let mut starts = stations.clone();
        let mut rests = stations.clone();
        let robots = (0..8)
            .map(|i| RobotRequest {
                id: RobotId(i + 1),
                node: starts.swap_remove(next(starts.len())),
                heading: Heading::wrapping(2 * next(4)),
                goals: vec![rests.swap_remove(next(rests.len()))],
                priority: i + 1,
                ignore_faults: false,
            })
            .collect();
        let request = PlanRequest::without_faults(robots, 10.0);
        if planner.plan(&request).is_ok_and(|p| p.fallback) {
            found.push(request);
            if found.len() == count {
                break;
            }
        }
    }
    found
}

#[divan::bench(sample_count = 20)]
fn shopfloor_fallback_8_robots(bencher: divan::Bencher) {
    let map = read_map(&Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/shopfloor.xml"))
        .expect("shop floor loads");
    let crowds = crowds_for_the_fallback(&map, 5);
    assert_eq!(crowds.len(), 5, "five crowds that need the fallback");
    let mut planner = Planner::new(&map);
    bencher.bench_local(|| {
        crowds
            .iter()
            .map(|request| planner.plan(divan::black_box(request)).map(|p| p.makespan))
            .count()
    });
}

/// The Moving AI benchmark `warehouse-10-20-10-2-1` (in the shared benchmark folder beside the
/// repository, converted as `agv bench mapf` does): the first k agents of its first random
/// scenario, heading 0, each resting at its goal. Cold: a fresh planner per plan, so the
/// heuristic tables are computed each time, as `agv bench mapf` times them.
fn movingai_instance(robots: usize) -> Option<(Map, PlanRequest)> {
    use agv_supervisor::map::movingai::{parse_grid, parse_scenario};
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/benchmarks/movingai");
    let map_path = folder.join("warehouse-10-20-10-2-1.map");
    let scen_path = folder.join("warehouse-10-20-10-2-1-random-1.scen");
    let grid = parse_grid(&std::fs::read_to_string(&map_path).ok()?, &map_path, 1.0).ok()?;
    let agents = parse_scenario(&std::fs::read_to_string(&scen_path).ok()?, &scen_path).ok()?;
    let fleet = agents[..robots]
        .iter()
        .enumerate()
        .map(|(i, a)| {
            Some(RobotRequest {
                id: RobotId(i as u32 + 1),
                node: grid.node_at(a.start.0, a.start.1)?,
                heading: Heading::wrapping(0),
                goals: vec![grid.node_at(a.goal.0, a.goal.1)?],
                priority: i as u32 + 1,
                ignore_faults: false,
            })
        })
        .collect::<Option<Vec<_>>>()?;
    Some((grid.map, PlanRequest::without_faults(fleet, 0.0)))
}

#[divan::bench(args = [10, 100, 500, 1000], sample_count = 20)]
fn movingai_warehouse_cold(bencher: divan::Bencher, robots: usize) {
    let Some((map, request)) = movingai_instance(robots) else {
        eprintln!("movingai_warehouse_cold: the Moving AI files are not beside the repository");
        return;
    };
    bencher.bench_local(|| {
        Planner::new(&map)
            .plan(divan::black_box(&request))
            .map(|p| p.makespan)
    });
}

/// A dense fleet replanned on a warm planner, as a running central replans it: the complete
/// planner's distance tables are kept from the first plan.
#[divan::bench(args = [500, 1000], sample_count = 20)]
fn movingai_warehouse_warm(bencher: divan::Bencher, robots: usize) {
    let Some((map, request)) = movingai_instance(robots) else {
        eprintln!("movingai_warehouse_warm: the Moving AI files are not beside the repository");
        return;
    };
    let mut planner = Planner::new(&map);
    let _ = planner.plan(&request);
    bencher.bench_local(|| planner.plan(divan::black_box(&request)).map(|p| p.makespan));
}

/// Reading a 5,699-node map file: `warehouse-10-20-10-2-1` imported and written as map XML
/// (439 kB), then parsed and validated as `read_map` does.
#[divan::bench(sample_count = 20)]
fn map_load_5699_nodes(bencher: divan::Bencher) {
    use agv_supervisor::map::{movingai::parse_grid, parse_map, write_map};
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/benchmarks/movingai/warehouse-10-20-10-2-1.map");
    let Some(grid) = std::fs::read_to_string(&path)
        .ok()
        .and_then(|text| parse_grid(&text, &path, 1.0).ok())
    else {
        eprintln!("map_load_5699_nodes: the Moving AI files are not beside the repository");
        return;
    };
    let xml = write_map(&grid.map);
    bencher.bench_local(|| {
        parse_map(divan::black_box(&xml), Path::new("warehouse.xml")).map(|m| m.node_count())
    });
}
