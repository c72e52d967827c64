//! Whole simulated runs of the thesis's longest mission, Test H (about three minutes of floor
//! time, 10 ms ticks): planner, supervisors, robot control and bodies together; once as H'
//! (no fault) and once with its induced fault (Communication Supervision and Recovery Mode).

use agv_supervisor::mission::load_mission;
use agv_supervisor::sim::{load_faults, World, WorldConfig};
use std::path::Path;

fn main() {
    divan::main();
}

fn simulate(mission_file: &str, bencher: divan::Bencher) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(mission_file);
    let (mission, map) = load_mission(&path, None).expect("the mission loads");
    let faults = mission
        .faults_path
        .as_ref()
        .map(|f| load_faults(f, &map).expect("its faults load"));
    bencher.bench_local(|| {
        let config = WorldConfig {
            faults: faults.clone(),
            ..WorldConfig::new(&mission, &map, 1)
        };
        let mut world = World::new(map.clone(), &mission, config).expect("the mission plans");
        world.run().exec_time_s
    });
}

#[divan::bench(sample_count = 20)]
fn simulate_test_h_prime(bencher: divan::Bencher) {
    simulate("missions/test-h-prime.toml", bencher);
}

#[divan::bench(sample_count = 20)]
fn simulate_test_h_with_its_fault(bencher: divan::Bencher) {
    simulate("missions/test-h.toml", bencher);
}
