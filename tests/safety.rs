//! Seeded randomised safety runs on the simulated fleet: random missions of 2-6 robots with
//! random stations, on the shop floor and the warehouse. Every run must end with no collision,
//! no deadlock and every task done, unless the planner says up front that there is no plan.

mod common;

use agv_supervisor::sim::{World, WorldConfig};
use common::{map, random_mission, Rng};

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
