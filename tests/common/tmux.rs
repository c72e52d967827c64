//! The real `agv` binary in a detached tmux session, driven by keys and read back with
//! `capture-pane`, for the end-to-end tests (`tests/console_tmux.rs`, `tests/console_attach.rs`).
//! Without tmux they skip with a notice, unless `AGV_REQUIRE_TMUX=1` (CI sets it).

use std::process::Command;
use std::process::Output;
use std::thread::sleep;
use std::time::{Duration, Instant};

/// What an operator would wait before looking again; the UI draws within one frame (33 ms).
const SETTLE: Duration = Duration::from_millis(500);

pub fn tmux(args: &[&str]) -> Output {
    Command::new("tmux").args(args).output().expect("tmux runs")
}

pub fn tmux_present() -> bool {
    let found = Command::new("tmux")
        .arg("-V")
        .output()
        .is_ok_and(|o| o.status.success());
    if !found {
        assert!(
            std::env::var("AGV_REQUIRE_TMUX").as_deref() != Ok("1"),
            "AGV_REQUIRE_TMUX=1 but tmux is not installed"
        );
        eprintln!("notice: tmux is not installed; the console's end-to-end test is skipped");
    }
    found
}

/// A detached tmux session running the console; killed when dropped.
pub struct Session {
    name: String,
}

impl Session {
    pub fn start(tag: &str, width: u16, height: u16, args: &str) -> Self {
        let name = format!("agv-e2e-{tag}-{}", std::process::id());
        let command = format!(
            "env -u COLORTERM {} {args}; echo console-exited-$?; sleep 30",
            env!("CARGO_BIN_EXE_agv")
        );
        let (w, h) = (width.to_string(), height.to_string());
        let out = tmux(&[
            "new-session",
            "-d",
            "-s",
            &name,
            "-x",
            &w,
            "-y",
            &h,
            "-c",
            env!("CARGO_MANIFEST_DIR"),
            &command,
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        Self { name }
    }

    pub fn keys(&self, keys: &[&str]) {
        for key in keys {
            let out = tmux(&["send-keys", "-t", &self.name, key]);
            assert!(out.status.success());
        }
    }

    pub fn capture_with(&self, flags: &[&str]) -> String {
        sleep(SETTLE);
        let mut args = vec!["capture-pane", "-p", "-t", &self.name];
        args.extend_from_slice(flags);
        String::from_utf8_lossy(&tmux(&args).stdout).into_owned()
    }

    pub fn capture(&self) -> String {
        self.capture_with(&[])
    }

    /// Captures until `done` holds (bounded: 20 tries of half a second).
    pub fn capture_until(&self, what: &str, done: impl Fn(&str) -> bool) -> String {
        let started = Instant::now();
        let mut screen = String::new();
        for _ in 0..20 {
            screen = self.capture();
            if done(&screen) {
                return screen;
            }
        }
        panic!("no {what} after {:?}:\n{screen}", started.elapsed());
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        let _ = tmux(&["kill-session", "-t", &self.name]);
    }
}
