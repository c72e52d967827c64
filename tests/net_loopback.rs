//! The thesis's modules as separate processes on loopback (thesis Fig. 3.1): `agv sim-fleet`,
//! `agv robot-control` and `agv central`, started as real processes of the built binary,
//! talking real UDP. Each test writes a fleet file with free ports, runs a thesis mission at 4x
//! real time (the same `time_scale` in every process), waits for the central to finish the
//! mission, stops the others with SIGTERM and reads the JSON each prints when it stops.

use serde_json::Value;
use std::io::Read as _;
use std::net::UdpSocket;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const AGV: &str = env!("CARGO_BIN_EXE_agv");

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A free UDP port on loopback (bound and released; the processes bind it next).
fn free_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0")
        .and_then(|s| s.local_addr())
        .map(|a| a.port())
        .expect("a free port")
}

/// A fleet file for `robots` robots (markers 23, 33, 43, ...) in a fresh folder.
fn fleet_file(robots: u32, time_scale: f64, extra: &str) -> (tempdir::Dir, PathBuf) {
    let dir = tempdir::Dir::new();
    let mut text = format!(
        "[timing]\ntime_scale = {time_scale}\n\n[central]\nbind = \"127.0.0.1:{}\"\nconsole = \"127.0.0.1:{}\"\njournal = \"central.journal\"\n\n[robot_control]\nbind = \"127.0.0.1:{}\"\n\n[sim_fleet]\nbus = \"127.0.0.1:{}\"\ncontrol = \"127.0.0.1:{}\"\n\n",
        free_port(),
        free_port(),
        free_port(),
        free_port(),
        free_port()
    );
    for id in 1..=robots {
        text += &format!(
            "[[robots]]\nid = {id}\naruco = {}\naddress = \"127.0.0.1:{}\"\n\n",
            13 + 10 * id,
            free_port()
        );
    }
    text += extra;
    let path = dir.path().join("fleet.toml");
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

/// Minimal temporary folders (removed on drop), so the test needs no extra crate.
mod tempdir {
    use std::path::{Path, PathBuf};
    use std::sync::atomic::{AtomicU32, Ordering};

    pub struct Dir(PathBuf);

    impl Dir {
        pub fn new() -> Self {
            static NEXT: AtomicU32 = AtomicU32::new(0);
            let n = NEXT.fetch_add(1, Ordering::Relaxed);
            let path = std::env::temp_dir().join(format!("agv-net-{}-{n}", std::process::id()));
            let _ = std::fs::remove_dir_all(&path);
            std::fs::create_dir_all(&path).unwrap();
            Self(path)
        }

        pub fn path(&self) -> &Path {
            &self.0
        }
    }

    impl Drop for Dir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

fn spawn(args: &[&str]) -> Child {
    Command::new(AGV)
        .args(args)
        .current_dir(root())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the agv binary starts")
}

/// SIGTERM, then the JSON line the process printed as it stopped.
fn stop(mut child: Child) -> Value {
    let _ = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status();
    finish(&mut child, Duration::from_secs(20))
}

fn finish(child: &mut Child, within: Duration) -> Value {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut out = String::new();
            let mut err = String::new();
            child
                .stdout
                .take()
                .unwrap()
                .read_to_string(&mut out)
                .unwrap();
            child
                .stderr
                .take()
                .unwrap()
                .read_to_string(&mut err)
                .unwrap();
            assert!(
                status.success(),
                "exit {status}\nstdout: {out}\nstderr: {err}"
            );
            let line = out.lines().last().unwrap_or_default();
            return serde_json::from_str(line)
                .unwrap_or_else(|e| panic!("not JSON ({e}): {out}\nstderr: {err}"));
        }
        if start.elapsed() > within {
            let _ = child.kill();
            let _ = child.wait();
            let mut err = String::new();
            child
                .stderr
                .take()
                .unwrap()
                .read_to_string(&mut err)
                .unwrap();
            panic!("did not finish within {within:?}; stderr: {err}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// One fleet at a time: the processes keep real time at 4x, and fleets running side by side on
/// two cores would make each other late.
static ONE_FLEET_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn one_at_a_time() -> std::sync::MutexGuard<'static, ()> {
    ONE_FLEET_AT_A_TIME
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

struct Fleet {
    sim: Child,
    control: Child,
    central: Child,
}

fn start_fleet(fleet: &Path, mission: &str, sim_args: &[&str]) -> Fleet {
    let fleet = fleet.to_str().unwrap();
    let mut sim = vec!["sim-fleet", "--config", fleet, "--mission", mission];
    sim.extend_from_slice(sim_args);
    let sim = spawn(&sim);
    let control = spawn(&["robot-control", "--config", fleet, "--mission", mission]);
    // The robots and their control first, then the central that commands them.
    std::thread::sleep(Duration::from_millis(300));
    let central = spawn(&[
        "central",
        "--config",
        fleet,
        "--mission",
        mission,
        "--exit-when-done",
        "--fresh",
    ]);
    Fleet {
        sim,
        control,
        central,
    }
}

/// Runs the fleet until the central has finished the mission.
fn run_to_the_end(
    fleet: &Path,
    mission: &str,
    sim_args: &[&str],
    within: Duration,
) -> (Value, Value, Value) {
    let mut f = start_fleet(fleet, mission, sim_args);
    let central = finish(&mut f.central, within);
    let control = stop(f.control);
    let sim = stop(f.sim);
    // `cargo test --test net_loopback -- --nocapture` shows what each process counted.
    println!("{mission} {sim_args:?}\n  central: {central}\n  robot-control: {control}\n  sim-fleet: {sim}");
    (central, control, sim)
}

fn u(v: &Value, key: &str) -> u64 {
    v[key].as_u64().unwrap_or_else(|| panic!("{key} in {v}"))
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
    let mut f = start_fleet(&fleet, "missions/test-a.toml", &radio);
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
    // Lost frames make losses that are taken back: no fault may remain from them.
    assert_eq!(
        u(&central, "losses"),
        u(&central, "false_detections"),
        "{central}"
    );
}

/// SIGKILL the central in the middle of Test G, start it again: it resumes from its journal
/// and the mission completes with nothing lost.
#[test]
fn a_central_killed_mid_mission_resumes_from_its_journal() {
    let _one = one_at_a_time();
    let (dir, fleet) = fleet_file(3, 4.0, "");
    let mission = "missions/test-g.toml";
    let mut f = start_fleet(&fleet, mission, &[]);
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
