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
        "[timing]\ntime_scale = {time_scale}\n\n[central]\nbind = \"127.0.0.1:{}\"\nconsole = \"127.0.0.1:{}\"\njournal = \"central.journal\"\n\n[robot_control]\nbind = \"127.0.0.1:{}\"\n\n[sim_fleet]\nbus = \"127.0.0.1:{}\"\n\n",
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
    // The embedded runs of Test A (20 seeds) intervene 4.8 +- 1.6 times.
    let interventions = u(&central, "planning_interventions");
    assert!(interventions <= 12, "{central}");
}
