//! The thesis's modules as separate processes on loopback (thesis Fig. 3.1): `agv sim-fleet`,
//! `agv robot-control` and `agv central`, started as real processes of the built binary,
//! talking real UDP. Each test writes a fleet file with free ports, runs a thesis mission at 4x
//! real time (the same `time_scale` in every process), waits for the central to finish the
//! mission, stops the others with SIGTERM and reads the JSON each prints when it stops.

use serde_json::Value;
use std::net::UdpSocket;
use std::path::Path;
use std::time::Duration;

mod common;

use common::fleet::*;

/// Runs the fleet until the central has finished the mission.
fn run_to_the_end(
    fleet: &Path,
    mission: &str,
    sim_args: &[&str],
    within: Duration,
) -> (Value, Value, Value) {
    let mut f = start_fleet(fleet, mission, sim_args, &["--exit-when-done"]);
    let central = finish(&mut f.central, within);
    let control = stop(f.control);
    let sim = stop(f.sim);
    // `cargo test --test net_loopback -- --nocapture` shows what each process counted.
    println!("{mission} {sim_args:?}\n  central: {central}\n  robot-control: {control}\n  sim-fleet: {sim}");
    (central, control, sim)
}

#[test]
fn test_a_runs_over_udp_to_the_end() {
    let _one = one_at_a_time();
    let (_dir, fleet) = fleet_file(3, 4.0, "");
    let (central, control, sim) = run_to_the_end(
        &fleet,
        "missions/test-a.toml",
        &[],
        Duration::from_secs(120),
    );
    assert_eq!(central["all_done"], true, "{central}");
    assert_eq!(u(&central, "goals_reached"), u(&central, "goals_total"));
    assert_eq!(u(&sim, "collisions"), 0, "{sim}");
    assert_eq!(u(&central, "malformed"), 0, "{central}");
    assert_eq!(u(&control, "malformed"), 0, "{control}");
    assert!(u(&control, "lists") > 100, "{control}");
    // The embedded runs of Test A (`agv run --runs 20`) take 94.6 to 102.0 s and intervene 2
    // to 8 times; on real sockets the frames and cycles drift by milliseconds, so a little more
    // spread is allowed (one loopback run of this machine intervened 11 times).
    let interventions = u(&central, "planning_interventions");
    assert!(interventions <= 12, "{central}");
    let took = sim["simulated_s"].as_f64().unwrap();
    assert!((90.0..110.0).contains(&took), "{sim}");
}

#[test]
fn test_g_recovers_the_silent_robot_over_udp() {
    let _one = one_at_a_time();
    let (_dir, fleet) = fleet_file(3, 4.0, "");
    let (central, control, sim) = run_to_the_end(
        &fleet,
        "missions/test-g.toml",
        &[],
        Duration::from_secs(240),
    );
    assert_eq!(central["all_done"], true, "{central}");
    // Recovery Mode counts the silent robot's goals done (thesis 5.1), its new rest too.
    assert!(
        u(&central, "goals_reached") >= u(&central, "goals_total"),
        "{central}"
    );
    assert_eq!(u(&sim, "collisions"), 0, "{sim}");
    assert!(u(&central, "recovery_activations") >= 1, "{central}");
    assert!(
        u(&control, "own_recoveries") >= 1,
        "the robot planned its own way out: {control}"
    );
    assert!(u(&sim, "radio_cut") > 0, "the fault cut the radio: {sim}");
    // Embedded (`agv run --runs 20`): 148.8 to 230.3 s, 6 to 12 interventions.
    let took = sim["simulated_s"].as_f64().unwrap();
    assert!((140.0..245.0).contains(&took), "{sim}");
    let interventions =
        u(&central, "planning_interventions") + u(&central, "communication_interventions");
    assert!((4..=16).contains(&interventions), "{central}");
}

/// 10 % of radio datagrams lost, 200 ms extra delay, up to 100 ms of jitter (which reorders
/// them) and 5 % duplicated, with garbage sent to every process 100 times a second.
#[test]
fn test_a_survives_a_bad_radio_and_garbage() {
    let _one = one_at_a_time();
    let (_dir, fleet) = fleet_file(3, 4.0, "");
    let config = agv_supervisor::net::config::load_fleet_config(&fleet).unwrap();
    let targets = vec![
        config.central.bind,
        config.robot_control.bind,
        config.sim_fleet_bus,
        config.robots[0].address,
    ];
    let radio = [
        "--loss",
        "0.1",
        "--delay-ms",
        "200",
        "--jitter-ms",
        "100",
        "--duplicate",
        "0.05",
        "--seed",
        "3",
    ];
    let mut f = start_fleet(
        &fleet,
        "missions/test-a.toml",
        &radio,
        &["--exit-when-done"],
    );
    // Garbage from the moment every process listens, 100 rounds a second (wall time).
    let stop_garbage = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let garbage = {
        let stop = stop_garbage.clone();
        std::thread::spawn(move || {
            let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
            let junk: [&[u8]; 6] = [
                b"i23x0y117z194t-76",
                b"N1P1S3I1X0.2Y0.5D9T0F",
                b"\xff\xfe\x00garbage",
                b"E1Q1|W1L10R10",
                b"O1L-R2T3F",
                b"",
            ];
            let mut rounds = 0u64;
            while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                for to in &targets {
                    let _ = socket.send_to(junk[(rounds % 6) as usize], to);
                }
                rounds += 1;
                std::thread::sleep(Duration::from_millis(10));
            }
            rounds
        })
    };
    let central = finish(&mut f.central, Duration::from_secs(240));
    stop_garbage.store(true, std::sync::atomic::Ordering::Relaxed);
    let rounds = garbage.join().unwrap();
    let control = stop(f.control);
    let sim = stop(f.sim);
    println!("bad radio, {rounds} rounds of garbage\n  central: {central}\n  robot-control: {control}\n  sim-fleet: {sim}");
    assert_eq!(central["all_done"], true, "{central}");
    assert_eq!(u(&central, "goals_reached"), u(&central, "goals_total"));
    assert_eq!(u(&sim, "collisions"), 0, "{sim}");
    assert!(
        u(&sim, "radio_lost") > 100 && u(&sim, "radio_duplicated") > 50,
        "{sim}"
    );
    // The garbage was counted and dropped, and nobody crashed: every process stopped cleanly
    // with its report. (Some garbage goes out before a process listens.)
    let some = rounds / 2;
    assert!(
        u(&central, "malformed") >= some,
        "{central} after {rounds} rounds"
    );
    assert!(u(&control, "malformed") >= some, "{control}");
    assert!(u(&sim, "malformed") >= some, "{sim}");
    assert!(
        u(&control, "stale") > 0,
        "late or doubled lists refused: {control}"
    );
    // Lost frames make losses that are taken back: no fault may remain from them. Only a
    // longer run of lost frames than a loss takes (the simulated fleet counts them) may come
    // near the take-back window once jitter and a busy machine stretch it, and stand.
    let standing = u(&central, "losses") - u(&central, "false_detections");
    assert!(
        standing <= u(&sim, "radio_long_gaps"),
        "{standing} losses stood, more than long radio gaps: {central} {sim}"
    );
    // Whether the lost frames come close enough together to make a loss at all depends on
    // how the processes' wake-ups fall (a fresh machine made none in one CI run of many): the
    // radio's bite is the lost and doubled datagrams above, and the take-back itself is
    // tested without the wall clock (`central::tests::a_loss_heard_again_within_a_second_is_taken_back`,
    // `supervise::communication_tests::two_overlapping_losses_are_each_taken_back`).
}

/// SIGKILL the central in the middle of Test G, start it again: it resumes from its journal
/// and the mission completes with nothing lost.
#[test]
fn a_central_killed_mid_mission_resumes_from_its_journal() {
    let _one = one_at_a_time();
    let (dir, fleet) = fleet_file(3, 4.0, "");
    let mission = "missions/test-g.toml";
    let mut f = start_fleet(&fleet, mission, &[], &["--exit-when-done"]);
    // About 60 simulated seconds in: robot 2 has gone silent in its fault by then.
    std::thread::sleep(Duration::from_secs(15));
    f.central.kill().unwrap();
    f.central.wait().unwrap();
    let journal = dir.path().join("central.journal");
    assert!(journal.exists(), "the central journals as it goes");
    let fleet_arg = fleet.to_str().unwrap();
    let mut central = spawn(&[
        "central",
        "--config",
        fleet_arg,
        "--mission",
        mission,
        "--exit-when-done",
    ]);
    let central = finish(&mut central, Duration::from_secs(240));
    let control = stop(f.control);
    let sim = stop(f.sim);
    println!("restarted\n  central: {central}\n  robot-control: {control}\n  sim-fleet: {sim}");
    assert_eq!(central["resumed"], true, "{central}");
    assert_eq!(central["all_done"], true, "{central}");
    assert!(
        u(&central, "goals_reached") >= u(&central, "goals_total"),
        "{central}"
    );
    assert_eq!(u(&sim, "collisions"), 0, "{sim}");
    assert!(u(&central, "recovery_activations") >= 1, "{central}");
}

#[test]
fn the_loopback_fleet_file_of_the_readme_is_valid() {
    let config = agv_supervisor::net::config::load_fleet_config(
        &root().join("missions/fleet/loopback.toml"),
    )
    .unwrap();
    assert_eq!(config.robots.len(), 3);
    assert_eq!(config.robot_of_marker(43), Some(3));
    assert!(config.resolve(config.mission.as_ref().unwrap()).exists());
}
