//! Seeded randomised safety runs on the simulated fleet: random missions of 2-6 robots with
//! random stations, on the shop floor and the warehouse. Every run must end with no collision,
//! no deadlock and every task done, unless the planner says up front that there is no plan.

use agv_supervisor::geometry::Heading;
use agv_supervisor::map::{read_map, Map, StationId};
use agv_supervisor::mission::{
    Kinematics, Mission, PlannerConfig, RobotId, RobotTask, SupervisorConfig,
};
use agv_supervisor::sim::{World, WorldConfig};
use std::path::{Path, PathBuf};

/// SplitMix64: the test's own seeded generator, so a failing case replays from its number.
struct Rng(u64);

impl Rng {
    fn below(&mut self, bound: usize) -> usize {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) % bound as u64) as usize
    }

    fn shuffle<T>(&mut self, items: &mut [T]) {
        for i in (1..items.len()).rev() {
            items.swap(i, self.below(i + 1));
        }
    }
}

fn map(name: &str) -> Map {
    read_map(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("maps")
            .join(name),
    )
    .unwrap()
}

/// Robots start on distinct stations and rest on distinct stations; workstations are drawn from
/// the stations nobody rests on, so no workstation is another robot's rest station.
fn random_mission(map: &Map, rng: &mut Rng, max_robots: usize) -> Mission {
    let mut stations: Vec<StationId> = map.stations().keys().copied().collect();
    let robots = 2 + rng.below(max_robots - 1);
    rng.shuffle(&mut stations);
    let rests: Vec<StationId> = stations[..robots].to_vec();
    let pool: Vec<StationId> = stations[robots..].to_vec();
    rng.shuffle(&mut stations);
    let starts: Vec<StationId> = stations[..robots].to_vec();
    let tasks = (0..robots)
        .map(|i| {
            let workstations = (0..rng.below(3))
                .map(|_| pool[rng.below(pool.len())])
                .collect();
            RobotTask {
                id: RobotId(i as u32 + 1),
                start: map.station_node(starts[i]).unwrap(),
                start_station: Some(starts[i]),
                heading: Heading::new(2 * rng.below(4) as u8).unwrap(),
                workstations,
                rest: rests[i],
                rest_is_nearest: false,
            }
        })
        .collect();
    Mission {
        name: "random".into(),
        source: PathBuf::new(),
        map_path: PathBuf::new(),
        faults_path: None,
        supervisor: SupervisorConfig::default(),
        planner: PlannerConfig::default(),
        kinematics: Kinematics::default(),
        robots: tasks,
    }
}

fn run_cases(map_name: &str, cases: u64, max_robots: usize) -> (u64, u64) {
    let map = map(map_name);
    let (mut ran, mut infeasible) = (0, 0);
    for case in 0..cases {
        let mut rng = Rng(case ^ 0x5EED);
        let mission = random_mission(&map, &mut rng, max_robots);
        let Ok(mut world) = World::new(
            map.clone(),
            &mission,
            WorldConfig::new(&mission, &map, case),
        ) else {
            infeasible += 1;
            continue;
        };
        let s = world.run();
        assert_eq!(s.collisions, 0, "{map_name} case {case}: {s:?}");
        assert_eq!(s.deadlocks, 0, "{map_name} case {case}: {s:?}");
        assert!(
            s.finished && s.tasks_completed == 1.0,
            "{map_name} case {case}: {s:?}"
        );
        ran += 1;
    }
    (ran, infeasible)
}

#[test]
fn random_missions_on_the_shop_floor_are_safe() {
    let (ran, infeasible) = run_cases("shopfloor.xml", 80, 6);
    assert!(
        ran >= 70,
        "only {ran} of 80 random missions had a plan ({infeasible} infeasible)"
    );
}

#[test]
fn random_missions_in_the_warehouse_are_safe() {
    let (ran, infeasible) = run_cases("warehouse.xml", 20, 6);
    assert!(
        ran >= 18,
        "only {ran} of 20 random missions had a plan ({infeasible} infeasible)"
    );
}
