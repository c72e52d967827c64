//! The processes of a fleet on loopback, for the tests that run them (`tests/net_loopback.rs`,
//! `tests/console_attach.rs`): free ports, a fleet file, the built binary started and stopped
//! with SIGTERM, and the JSON line each process prints when it stops.

use serde_json::Value;
use std::io::Read;
use std::net::UdpSocket;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

pub const AGV: &str = env!("CARGO_BIN_EXE_agv");

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A free UDP port on loopback (bound and released; the processes bind it next).
pub fn free_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0")
        .and_then(|s| s.local_addr())
        .map(|a| a.port())
        .expect("a free port")
}

/// A fleet file for `robots` robots (markers 23, 33, 43, ...) in a fresh folder; consoles
/// attach on the default, a Unix socket in that folder (`console.sock`, absolute here so a
/// test can open it).
pub fn fleet_file(robots: u32, time_scale: f64, extra: &str) -> (tempdir::Dir, PathBuf) {
    let dir = tempdir::Dir::new();
    let socket = dir.path().join("console.sock");
    let mut text = format!(
        "[timing]\ntime_scale = {time_scale}\n\n[central]\nbind = \"127.0.0.1:{}\"\nconsole = \"unix:{}\"\njournal = \"central.journal\"\n\n[robot_control]\nbind = \"127.0.0.1:{}\"\n\n[sim_fleet]\nbus = \"127.0.0.1:{}\"\ncontrol = \"127.0.0.1:{}\"\n\n",
        free_port(),
        socket.display(),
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
pub mod tempdir {
    use std::path::{Path, PathBuf};
    use std::sync::atomic::{AtomicU32, Ordering};

    pub struct Dir(PathBuf);

    impl Dir {
        pub fn new() -> Self {
            static NEXT: AtomicU32 = AtomicU32::new(0);
            let n = NEXT.fetch_add(1, Ordering::Relaxed);
            let path = std::env::temp_dir().join(format!("agv-fleet-{}-{n}", std::process::id()));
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

pub fn spawn(args: &[&str]) -> Child {
    Command::new(AGV)
        .args(args)
        .current_dir(root())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the agv binary starts")
}

/// SIGTERM, then the JSON line the process printed as it stopped.
pub fn stop(mut child: Child) -> Value {
    let _ = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status();
    finish(&mut child, Duration::from_secs(20))
}

/// Everything a finished child wrote to one of its pipes.
fn read_all(pipe: Option<impl Read>) -> String {
    let mut text = String::new();
    pipe.expect("the pipe was set up")
        .read_to_string(&mut text)
        .unwrap();
    text
}

pub fn finish(child: &mut Child, within: Duration) -> Value {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let out = read_all(child.stdout.take());
            let err = read_all(child.stderr.take());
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
            let err = read_all(child.stderr.take());
            panic!("did not finish within {within:?}; stderr: {err}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// One fleet at a time: the processes keep real time at 4x, and fleets running side by side on
/// two cores would make each other late.
pub static ONE_FLEET_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

pub fn one_at_a_time() -> std::sync::MutexGuard<'static, ()> {
    ONE_FLEET_AT_A_TIME
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

pub struct Fleet {
    pub sim: Child,
    pub control: Child,
    pub central: Child,
}

pub fn start_fleet(fleet: &Path, mission: &str, sim_args: &[&str], central_args: &[&str]) -> Fleet {
    let fleet = fleet.to_str().unwrap();
    let mut sim = vec!["sim-fleet", "--config", fleet, "--mission", mission];
    sim.extend_from_slice(sim_args);
    let sim = spawn(&sim);
    let control = spawn(&["robot-control", "--config", fleet, "--mission", mission]);
    // The robots and their control first, then the central that commands them.
    std::thread::sleep(Duration::from_millis(300));
    let mut central = vec![
        "central",
        "--config",
        fleet,
        "--mission",
        mission,
        "--fresh",
    ];
    central.extend_from_slice(central_args);
    let central = spawn(&central);
    Fleet {
        sim,
        control,
        central,
    }
}

/// A counter of a process's report.
pub fn u(v: &Value, key: &str) -> u64 {
    v[key].as_u64().unwrap_or_else(|| panic!("{key} in {v}"))
}
