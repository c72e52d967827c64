//! `agv central` serving consoles (`[central] console`, JSON lines over TCP): the three
//! processes on loopback at 4x real time, as in `tests/net_loopback.rs`, and a plain TCP client
//! in place of a console, which reads the central's hello and state lines, sees the robots
//! move, asks for a replan and sees it in the history, and sends garbage that the central
//! counts and ignores.

use serde_json::Value;
use std::io::{BufRead as _, BufReader, Write};
use std::net::TcpStream;
use std::path::Path;
use std::time::{Duration, Instant};

mod common;

use common::fleet::*;

/// The fleet file's console address.
fn console_address(fleet: &Path) -> String {
    let text = std::fs::read_to_string(fleet).unwrap();
    let line = text.lines().find(|l| l.starts_with("console = ")).unwrap();
    line.trim_start_matches("console = ")
        .trim_matches('"')
        .to_string()
}

/// A console without a terminal: reads lines, writes commands (over the Unix socket of
/// `unix:PATH`, or TCP).
struct Client {
    reader: BufReader<Box<dyn std::io::Read + Send>>,
    writer: Box<dyn Write + Send>,
    /// The connection's access line (`open`, `keyed` with a nonce, `watch_only`).
    access: Value,
}

impl Client {
    fn connect(address: &str, within: Duration) -> Self {
        let start = Instant::now();
        loop {
            let connected: std::io::Result<(Box<dyn std::io::Read + Send>, Box<dyn Write + Send>)> =
                match address.strip_prefix("unix:") {
                    Some(path) => std::os::unix::net::UnixStream::connect(path).and_then(|s| {
                        s.set_read_timeout(Some(Duration::from_secs(10)))?;
                        Ok((Box::new(s.try_clone()?) as _, Box::new(s) as _))
                    }),
                    None => TcpStream::connect(address).and_then(|s| {
                        s.set_read_timeout(Some(Duration::from_secs(10)))?;
                        Ok((Box::new(s.try_clone()?) as _, Box::new(s) as _))
                    }),
                };
            match connected {
                Ok((reader, writer)) => {
                    return Self {
                        reader: BufReader::new(reader),
                        writer,
                        access: Value::Null,
                    };
                }
                Err(e) if start.elapsed() > within => panic!("no console server on {address}: {e}"),
                Err(_) => std::thread::sleep(Duration::from_millis(100)),
            }
        }
    }

    /// The next line but the access line, which is kept (`access`).
    fn line(&mut self) -> Value {
        loop {
            let mut line = String::new();
            let n = self
                .reader
                .read_line(&mut line)
                .expect("a line within 10 s");
            assert!(n > 0, "the central closed the connection");
            let value: Value =
                serde_json::from_str(&line).unwrap_or_else(|e| panic!("not JSON ({e}): {line}"));
            if value["type"] == "access" {
                self.access = value;
                continue;
            }
            return value;
        }
    }

    /// The next state line for which `accept` holds, within `within`.
    fn state_until(&mut self, within: Duration, accept: impl Fn(&Value) -> bool) -> Value {
        let start = Instant::now();
        loop {
            let line = self.line();
            assert_eq!(line["type"], "state", "{line}");
            if accept(&line) {
                return line;
            }
            assert!(
                start.elapsed() < within,
                "no such state within {within:?}: {line}"
            );
        }
    }

    fn send(&mut self, text: &str) {
        self.writer.write_all(text.as_bytes()).unwrap();
    }
}

fn poses(state: &Value) -> Vec<(f64, f64)> {
    state["robots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["pose"][0].as_f64().unwrap(),
                r["pose"][1].as_f64().unwrap(),
            )
        })
        .collect()
}

#[test]
fn a_console_attached_to_the_central_sees_the_fleet_and_asks_for_a_replan() {
    let _one = one_at_a_time();
    let (dir, fleet) = fleet_file(3, 4.0, "");
    let address = console_address(&fleet);
    let f = start_fleet(&fleet, "missions/test-a.toml", &[], &[]);
    let mut client = Client::connect(&address, Duration::from_secs(10));

    let hello = client.line();
    assert_eq!(hello["type"], "hello", "{hello}");
    assert_eq!(hello["version"], 2);
    assert_eq!(hello["time_scale"], 4.0);
    assert!(hello["map_xml"].as_str().unwrap().contains("<node "));
    assert!(!hello["mission"].as_str().unwrap().is_empty());
    // The default console port is a Unix socket only its owner can open; its commands are
    // taken as they come.
    let _ = client.line();
    assert_eq!(client.access["commands"], "open", "{}", client.access);
    {
        use std::os::unix::fs::PermissionsExt;
        let path = address.trim_start_matches("unix:");
        let mode = std::fs::metadata(path).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o600, "{path}: {mode:o}");
    }

    let first = client.state_until(Duration::from_secs(5), |_| true);
    assert_eq!(first["robots"].as_array().unwrap().len(), 3, "{first}");
    assert!(first["node_states"].as_str().unwrap().len() > 10);
    // The robots move: some pose changes within a few simulated seconds.
    let start = poses(&first);
    let moved = client.state_until(Duration::from_secs(20), |s| {
        poses(s)
            .iter()
            .zip(&start)
            .any(|(a, b)| (a.0 - b.0).hypot(a.1 - b.1) > 0.05)
    });
    assert!(moved["t_s"].as_f64().unwrap() > first["t_s"].as_f64().unwrap());
    // The mission's first plan is in the event log, in the console's words.
    let events = moved["events"].as_array().unwrap();
    assert!(
        events.iter().any(|e| e["text"]
            .as_str()
            .unwrap()
            .contains("the mission's first plan")),
        "{events:?}"
    );

    // Garbage first: counted and ignored, the connection stays.
    client.send("not json\n{\"command\":\"fly\"}\n");
    let replans = u(&moved, "replans");
    client.send("{\"command\":\"replan\"}\n");
    let after = client.state_until(Duration::from_secs(10), |s| u(s, "replans") > replans);
    let history = after["history"].as_array().unwrap();
    let last = history.last().unwrap();
    assert_eq!(last["module"], "Operator", "{last}");
    assert_eq!(last["cause"], "asked by the operator");
    assert_eq!(last["after"].as_array().unwrap().len(), 3);
    assert!(after["events"].as_array().unwrap().iter().any(|e| e["text"]
        .as_str()
        .unwrap()
        .contains("asked by the operator")));

    // A station that is not on the map is refused in the event log, and nothing else changes.
    client.send("{\"command\":\"send\",\"robot\":1,\"station\":999}\n");
    client.state_until(Duration::from_secs(10), |s| {
        s["events"]
            .as_array()
            .unwrap()
            .iter()
            .any(|e| e["text"].as_str().unwrap().contains("no station S999"))
    });

    // A second console attaches while the first one stops reading: neither blocks the central.
    let mut second = Client::connect(&address, Duration::from_secs(5));
    assert_eq!(second.line()["type"], "hello");
    let t0 = second.state_until(Duration::from_secs(5), |_| true)["t_s"]
        .as_f64()
        .unwrap();
    second.state_until(Duration::from_secs(10), |s| {
        s["t_s"].as_f64().unwrap() > t0 + 2.0
    });
    drop(second);

    let central = stop(f.central);
    let _ = stop(f.control);
    let _ = stop(f.sim);
    println!("central: {central}");
    assert!(u(&central, "consoles_attached") >= 2, "{central}");
    assert!(u(&central, "console_commands") >= 2, "{central}");
    assert_eq!(u(&central, "console_bad_lines"), 2, "{central}");
    drop(dir);
}

/// The console's own engine side (`tui::remote::RemoteEngine`, what `agv console --attach`
/// runs), without a terminal: it draws the central's robots, forwards a replan, refuses what
/// is not the central's to do, and comes back after the central is restarted.
#[test]
fn the_remote_engine_follows_the_central_and_comes_back_after_a_restart() {
    use agv_supervisor::tui::remote::RemoteEngine;
    use agv_supervisor::tui::shell::Driven;
    use agv_supervisor::tui::EngineCommand;

    let _one = one_at_a_time();
    let (dir, fleet) = fleet_file(3, 4.0, "");
    let address = console_address(&fleet);
    let mut f = start_fleet(&fleet, "missions/test-a.toml", &[], &[]);
    let mut remote =
        RemoteEngine::attach(&address, None, Duration::from_secs(10)).expect("attached");
    let wait_for =
        |remote: &mut RemoteEngine,
         what: &str,
         ok: &dyn Fn(&agv_supervisor::console::snapshot::Snapshot) -> bool| {
            let start = Instant::now();
            loop {
                let snapshot = remote.snapshot();
                if ok(&snapshot) {
                    return snapshot;
                }
                assert!(
                    start.elapsed() < Duration::from_secs(15),
                    "{what}: {:?} {:?}",
                    snapshot.mission_name,
                    snapshot.message
                );
                std::thread::sleep(Duration::from_millis(50));
            }
        };
    let first = wait_for(&mut remote, "robots", &|s| {
        s.robots.len() == 3 && s.t_s > 1.0
    });
    assert!(
        first.mission_name.contains(&address),
        "{}",
        first.mission_name
    );
    assert_eq!(first.node_states.len(), first.map.node_count());
    assert!(first.events.iter().any(|e| e.text.contains("first plan")));

    remote.apply(EngineCommand::TogglePause);
    assert!(remote.snapshot().message.unwrap().contains("real time"));
    remote.apply(EngineCommand::InjectZone {
        nodes: vec![],
        period_s: None,
    });
    assert!(remote
        .snapshot()
        .message
        .unwrap()
        .contains("select nodes first"));
    remote.apply(EngineCommand::Restart);
    assert!(remote
        .snapshot()
        .message
        .unwrap()
        .contains("mission is fixed"));

    let replans = first.replans;
    remote.apply(EngineCommand::ForceReplan);
    let replanned = wait_for(&mut remote, "replan", &|s| s.replans > replans);
    assert!(replanned.history.last().unwrap().cause.contains("operator"));

    // The central goes away: the console says so, keeps the last picture, and retries.
    let _ = stop(f.central);
    let gone = wait_for(&mut remote, "disconnected", &|s| {
        s.mission_name.contains("disconnected")
    });
    assert!(gone.message.unwrap().contains("retrying"));
    assert_eq!(gone.robots.len(), 3);
    // Greyed and said, and the lost link is an alarm of this console's until acknowledged.
    assert!(gone
        .stale
        .as_deref()
        .is_some_and(|s| s.contains("DISCONNECTED")));
    assert!(
        gone.alarms
            .iter()
            .any(|a| a.kind.name() == "central_link_lost" && a.acknowledged_s.is_none()),
        "{:?}",
        gone.alarms
    );
    // A new central (resumed from the journal) and the console is back.
    let fleet_path = fleet.to_str().unwrap();
    f.central = spawn(&[
        "central",
        "--config",
        fleet_path,
        "--mission",
        "missions/test-a.toml",
    ]);
    let back = wait_for(&mut remote, "reconnected", &|s| {
        !s.mission_name.contains("disconnected")
    });
    assert_eq!(back.robots.len(), 3);
    assert!(back.stale.is_none());
    // The resumed central says so, and the events heard before the restart stay.
    let resumed = wait_for(&mut remote, "the resume announced", &|s| {
        s.events
            .iter()
            .any(|e| e.text.starts_with("central resumed from its journal"))
    });
    assert!(resumed.events.iter().any(|e| e.text.contains("first plan")));
    // And the mission's clock goes on from where it was, not from zero.
    assert!(
        resumed.t_s > gone.t_s,
        "{} s after a restart at {} s",
        resumed.t_s,
        gone.t_s
    );
    assert!(resumed
        .events
        .iter()
        .any(|e| e.text.starts_with("replan #") && e.text.contains("asked by the operator")));
    remote.apply(EngineCommand::AcknowledgeAlarms);
    assert!(remote
        .snapshot()
        .alarms
        .iter()
        .all(|a| a.acknowledged_s.is_some()));
    assert_eq!(remote.bad_lines(), 0);

    let _ = stop(f.central);
    let _ = stop(f.control);
    let _ = stop(f.sim);
    drop(dir);
}

/// The real console binary under tmux (skipped without tmux unless `AGV_REQUIRE_TMUX=1`),
/// attached to a running central: the map with its robots, the attached mission's name, a
/// refused pause and a replan asked with `r`.
#[test]
fn the_console_binary_attaches_under_tmux() {
    use common::tmux::{tmux_present, Session};
    if !tmux_present() {
        return;
    }
    let _one = one_at_a_time();
    let (dir, fleet) = fleet_file(3, 4.0, "");
    let address = console_address(&fleet);
    let f = start_fleet(&fleet, "missions/test-a.toml", &[], &[]);
    // The central is serving once a plain client hears its hello.
    let mut probe = Client::connect(&address, Duration::from_secs(10));
    assert_eq!(probe.line()["type"], "hello");
    drop(probe);
    let console = Session::start("attach", 200, 60, &format!("console --attach {address}"));
    let screen = console.capture_until("attached console", |s| {
        s.contains("Robots (1-9 selects)") && s.contains(&address)
    });
    assert!(
        screen.contains("R1 online") || screen.contains("R1 "),
        "{screen}"
    );
    console.keys(&["Space"]);
    let screen = console.capture_until("refused pause", |s| s.contains("real time"));
    assert!(screen.contains("attached"), "{screen}");
    console.keys(&["r"]);
    console.capture_until("operator replan", |s| s.contains("asked by the operator"));
    console.keys(&["q"]);
    console.capture_until("exit", |s| s.contains("console-exited-0"));
    drop(console);
    let _ = stop(f.central);
    let _ = stop(f.control);
    let _ = stop(f.sim);
    drop(dir);
}

/// tmux helpers, as in `tests/console_tmux.rs`.
/// Fault mode from an attached console: the central passes the zone to the simulated fleet,
/// which cuts the radio of the robot that drives into it; the central finds that out as the
/// thesis's does, by the robot going silent, and maps the fault.
#[test]
fn a_zone_injected_from_an_attached_console_silences_a_robot() {
    let _one = one_at_a_time();
    let (dir, fleet) = fleet_file(3, 4.0, "");
    let address = console_address(&fleet);
    let f = start_fleet(&fleet, "missions/test-a.toml", &[], &[]);
    let mut client = Client::connect(&address, Duration::from_secs(10));
    assert_eq!(client.line()["type"], "hello");
    client.state_until(Duration::from_secs(5), |_| true);
    // Bad zones are refused in the event log: an unknown node, an empty selection.
    client.send("{\"command\":\"inject\",\"nodes\":[999],\"period_s\":null}\n");
    client.send("{\"command\":\"inject\",\"nodes\":[],\"period_s\":null}\n");
    // Robot 1 of Test A drives from node 34 down the right column through 35 and 36.
    client.send("{\"command\":\"inject\",\"nodes\":[35,36],\"period_s\":null}\n");
    let said = |s: &Value, what: &str| {
        s["events"]
            .as_array()
            .unwrap()
            .iter()
            .any(|e| e["text"].as_str().unwrap().contains(what))
    };
    let state = client.state_until(Duration::from_secs(10), |s| {
        said(s, "no node n999")
            && said(s, "select nodes first")
            && said(s, "injected zone Z1 = {n35, n36}")
    });
    // The zone is in the state, for attached consoles to draw.
    assert_eq!(state["zones"][0]["name"], "Z1", "{}", state["zones"]);
    assert_eq!(state["zones"][0]["nodes"].as_array().map(Vec::len), Some(2));
    // Lost in the zone. A stall of a loaded machine can also silence a robot for a moment, even
    // at the zone's door; such a loss is taken back once the robot is heard within a second of
    // simulated time, so a loss counts only when it is still standing 1.5 s of wall time later.
    let count = |s: &Value, what: &dyn Fn(&str) -> bool| {
        s["events"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|e| what(e["text"].as_str().unwrap()))
            .count()
    };
    let standing_losses = |s: &Value| {
        let lost = count(s, &|t| {
            ["34", "35", "36"]
                .iter()
                .any(|n| t.contains(&format!("R1 lost at n{n}")))
        });
        let taken_back = count(s, &|t| t.contains("R1 heard again after"));
        lost > taken_back
    };
    let deadline = Instant::now() + Duration::from_secs(60);
    loop {
        client.state_until(Duration::from_secs(60), standing_losses);
        let settle = Instant::now() + Duration::from_millis(1500);
        let mut last = client.state_until(Duration::from_secs(5), |_| true);
        while Instant::now() < settle {
            last = client.state_until(Duration::from_secs(5), |_| true);
        }
        if standing_losses(&last) {
            break;
        }
        assert!(
            Instant::now() < deadline,
            "R1 never stayed lost in the zone: {}",
            last["events"]
        );
    }
    client.send("{\"command\":\"clear_zones\"}\n");
    client.state_until(Duration::from_secs(60), |s| {
        s["robots"]
            .as_array()
            .unwrap()
            .iter()
            .all(|r| r["status"] != "lost")
    });
    let central = stop(f.central);
    let _ = stop(f.control);
    let sim = stop(f.sim);
    println!("central: {central}\nsim-fleet: {sim}");
    assert_eq!(u(&sim, "zones_injected"), 1, "{sim}");
    assert!(u(&sim, "radio_cut") > 0, "{sim}");
    assert!(u(&central, "losses") >= 1, "{central}");
    drop(dir);
}

/// A console port on TCP takes only commands signed with `[security] console_key` over the
/// connection's nonce, each with a new sequence number: an unsigned command, one signed with
/// another key and a replayed one are refused and counted; the signed one is carried out.
#[test]
fn a_tcp_console_port_takes_only_signed_commands() {
    use agv_supervisor::console::wire::{signed_line, ConsoleCommand};
    use agv_supervisor::proto::auth::AuthKey;
    use agv_supervisor::tui::remote::RemoteEngine;
    use agv_supervisor::tui::shell::Driven;
    use agv_supervisor::tui::EngineCommand;
    let _one = one_at_a_time();
    let key_hex = "00112233445566778899aabbccddeeff";
    let (dir, fleet) = fleet_file(
        3,
        4.0,
        &format!("[security]\nconsole_key = \"{key_hex}\"\n"),
    );
    let address = format!("127.0.0.1:{}", free_port());
    let text = std::fs::read_to_string(&fleet).unwrap();
    let unix_line = text.lines().find(|l| l.starts_with("console = ")).unwrap();
    std::fs::write(
        &fleet,
        text.replace(unix_line, &format!("console = \"{address}\"")),
    )
    .unwrap();
    let f = start_fleet(&fleet, "missions/test-a.toml", &[], &[]);
    let mut client = Client::connect(&address, Duration::from_secs(10));
    assert_eq!(client.line()["type"], "hello");
    let _ = client.state_until(Duration::from_secs(5), |_| true);
    assert_eq!(client.access["commands"], "keyed", "{}", client.access);
    let nonce = client.access["nonce"].as_str().unwrap().to_string();
    assert!(!nonce.is_empty());

    let key = AuthKey::from_hex(key_hex).unwrap();
    let other = AuthKey::from_hex("ffeeddccbbaa99887766554433221100").unwrap();
    client.send(&ConsoleCommand::Replan.to_line());
    client.send(&signed_line(&other, &nonce, 1, &ConsoleCommand::Replan));
    client.send(&signed_line(&key, &nonce, 1, &ConsoleCommand::Replan));
    client.send(&signed_line(&key, &nonce, 1, &ConsoleCommand::Replan));
    let said = |s: &Value, what: &str| {
        s["events"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|e| e["text"].as_str().unwrap().contains(what))
            .count()
    };
    let replanned = client.state_until(Duration::from_secs(10), |s| {
        said(s, "(asked by the operator)") >= 1
    });
    assert_eq!(said(&replanned, "(asked by the operator)"), 1, "one replan");

    // The console's own client signs with the key it is given (`agv console --attach ADDR
    // --key-file FILE`).
    let mut remote = RemoteEngine::attach(&address, Some(key.clone()), Duration::from_secs(10))
        .expect("attached");
    remote.apply(EngineCommand::ForceReplan);
    let start = Instant::now();
    while !remote
        .snapshot()
        .events
        .iter()
        .any(|e| e.text.starts_with("replan #2 (asked by the operator)"))
    {
        assert!(
            start.elapsed() < Duration::from_secs(15),
            "no signed replan from the console"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    drop(remote);

    let central = stop(f.central);
    let _ = stop(f.control);
    let _ = stop(f.sim);
    assert_eq!(u(&central, "console_commands"), 2, "{central}");
    assert_eq!(
        u(&central, "console_refused_commands"),
        3,
        "unsigned, another key's, replayed: {central}"
    );
    drop(dir);
}
