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

/// The per-tick contact test of a large fleet: `n` robot bodies at random poses on a
/// warehouse-sized floor (161 m x 63 m, as `warehouse-10-20-10-2-1`), sort and sweep
/// (`overlapping_pairs`) beside testing every pair, the way it was done before.
fn scattered_bodies(n: usize) -> Vec<[agv_supervisor::geometry::Point; 4]> {
    use agv_supervisor::geometry::Pose;
    let mut state = 7u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let pose = Pose::new(next() * 161.0, next() * 63.0, next() * 6.3);
            agv_supervisor::sim::footprint(pose, 0.5, 0.4)
        })
        .collect()
}

#[divan::bench(args = [50, 500, 1000])]
fn contacts_sort_and_sweep(bencher: divan::Bencher, n: usize) {
    let bodies = scattered_bodies(n);
    bencher.bench_local(|| agv_supervisor::sim::overlapping_pairs(divan::black_box(&bodies)).len());
}

#[divan::bench(args = [50, 500, 1000])]
fn contacts_every_pair(bencher: divan::Bencher, n: usize) {
    let bodies = scattered_bodies(n);
    bencher.bench_local(|| {
        let bodies = divan::black_box(&bodies);
        let mut count = 0;
        for i in 0..bodies.len() {
            for j in i + 1..bodies.len() {
                count += usize::from(agv_supervisor::sim::footprints_intersect(
                    &bodies[i], &bodies[j],
                ));
            }
        }
        count
    });
}
