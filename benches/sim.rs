//! A whole simulated run of the thesis's longest mission, Test H (about three minutes of floor
//! time, 10 ms ticks): planner, supervisor, robot control and bodies together.

use agv_supervisor::mission::load_mission;
use agv_supervisor::sim::{World, WorldConfig};
use std::path::Path;

fn main() {
    divan::main();
}

#[divan::bench(sample_count = 20)]
fn simulate_test_h(bencher: divan::Bencher) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/test-h.toml");
    let (mission, map) = load_mission(&path, None).expect("Test H loads");
    bencher.bench_local(|| {
        let mut world = World::new(map.clone(), &mission, WorldConfig::new(&mission, &map, 1))
            .expect("Test H plans");
        world.run().exec_time_s
    });
}
