//! The processes' imperative shells: sockets, timers, signals and files around the nodes
//! (`CentralNode`, `RobotControlNode`, `SimFleetNode`), each on a single-threaded tokio runtime.
//! A node never sees a socket or the clock; a shell never decides anything.

use super::central_node::{CentralNode, CentralOptions, CentralStats};
use super::clock::FleetClock;
use super::config::FleetConfig;
use super::console_server::{ConsoleListener, ConsoleServer};
use super::robot_control_node::{RobotControlNode, RobotControlStats};
use crate::central::journal::JOURNAL_EVERY_S;
use crate::central::Central;
use crate::central::Journal;
use crate::console::feed::ConsoleFeed;
use crate::console::wire::ConsoleEndpoint;
use crate::mission::load_mission;
use crate::proto::auth::AuthKey;
use anyhow::{Context, Result};
use std::future::Future;
use std::path::Path;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};
use tokio::net::{TcpListener, UdpSocket};
use tokio::time::{interval, MissedTickBehavior};

/// Largest datagram read (the wire formats cap theirs well below).
const DATAGRAM_MAX: usize = 2048;

/// The attached consoles get a state line at most this often (wall time).
const CONSOLE_STATE_PERIOD: Duration = Duration::from_millis(200);

/// The sim-fleet's control port among its sockets' sources (robot ids are from 1 up).
const CONTROL_SOURCE: u32 = u32::MAX;

pub fn block_on<F: Future>(future: F) -> Result<F::Output> {
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .context("cannot start the async runtime")?;
    Ok(runtime.block_on(future))
}

/// The sequence-number epoch of this process start: the wall clock in ms (`proto::sequence`).
fn epoch_ms() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_millis() as u64)
}

/// Resolves on Ctrl-C or SIGTERM.
async fn shutdown_signal() {
    #[cfg(unix)]
    {
        use tokio::signal::unix::{signal, SignalKind};
        match signal(SignalKind::terminate()) {
            Ok(mut term) => {
                tokio::select! {
                    _ = tokio::signal::ctrl_c() => {}
                    _ = term.recv() => {}
                }
            }
            Err(_) => {
                let _ = tokio::signal::ctrl_c().await;
            }
        }
    }
    #[cfg(not(unix))]
    {
        let _ = tokio::signal::ctrl_c().await;
    }
}

/// A control period at the fleet's time scale, as a ticking interval.
fn period(clock: &FleetClock, ms: u32) -> tokio::time::Interval {
    let mut tick = interval(clock.wall(Duration::from_millis(u64::from(ms))));
    // After a stall the loop goes on from now; it never bursts to catch up.
    tick.set_missed_tick_behavior(MissedTickBehavior::Delay);
    tick
}

/// Writes the journal beside its final name, syncs it, then renames it over the old one, so
/// a crash at any moment leaves either the old journal or the new one, whole.
fn write_journal(path: &Path, central: &Central, now_s: f64) -> Result<()> {
    use std::io::Write as _;
    let bytes = central.journal(now_s).to_bytes();
    let temporary = path.with_extension("journal.tmp");
    let mut file = std::fs::File::create(&temporary)
        .with_context(|| format!("cannot write the journal {}", temporary.display()))?;
    file.write_all(&bytes)?;
    file.sync_all()?;
    drop(file);
    std::fs::rename(&temporary, path)
        .with_context(|| format!("cannot replace the journal {}", path.display()))?;
    Ok(())
}

/// Hands the datagrams already waiting in `socket` to `receive`, without waiting for more; at
/// most `DRAIN_MAX`, so a flood cannot hold the cycle back.
fn drain(socket: &UdpSocket, buffer: &mut [u8], mut receive: impl FnMut(&[u8])) {
    for _ in 0..DRAIN_MAX {
        let Ok((n, _)) = socket.try_recv_from(buffer) else {
            return;
        };
        receive(&buffer[..n]);
    }
}

/// Datagrams one late cycle reads before it runs.
const DRAIN_MAX: usize = 1024;

/// The console port of `[central] console`: a Unix socket beside the fleet file (owner-only),
/// or a TCP port, keyed with `[security] console_key` or else watch-only (said on stderr).
async fn console_listener(config: &FleetConfig) -> Result<ConsoleListener> {
    match &config.central.console {
        ConsoleEndpoint::Unix(path) => {
            let path = config.resolve(path);
            ConsoleListener::unix(&path)
                .with_context(|| format!("cannot serve consoles on unix:{}", path.display()))
        }
        ConsoleEndpoint::Tcp(address) => {
            let listener = TcpListener::bind(address.as_str())
                .await
                .with_context(|| format!("cannot serve consoles on {address}"))?;
            let key = match &config.console_key {
                Some(bytes) => Some(
                    AuthKey::new(bytes)
                        .map_err(|e| anyhow::anyhow!("security.console_key: {e}"))?,
                ),
                None => {
                    eprintln!(
                        "agv central: consoles on TCP {address} without [security] console_key \
                         may watch but not command (every command is refused and counted)"
                    );
                    None
                }
            };
            Ok(ConsoleListener::Tcp(listener, key))
        }
    }
}

/// `agv central`: until the mission is done (with `exit_when_done`) or a signal.
pub async fn run_central(config: FleetConfig, options: CentralOptions) -> Result<CentralStats> {
    let (mission, map) = load_mission(&options.mission, None)?;
    let journal_path = config.resolve(&config.central.journal);
    let socket = UdpSocket::bind(config.central.bind)
        .await
        .with_context(|| format!("cannot listen on {}", config.central.bind))?;
    let consoles = console_listener(&config).await?;
    // The mission's clock starts with the first datagram from the camera: a central started
    // before its camera would otherwise take every robot for lost (a loss is 3 frames unheard).
    let mut buffer = vec![0u8; DATAGRAM_MAX];
    let first = tokio::select! {
        received = socket.recv_from(&mut buffer) => received.ok().map(|(n, _)| buffer[..n].to_vec()),
        _ = shutdown_signal() => return Err(anyhow::anyhow!("stopped before the camera was heard")),
    };
    let clock = FleetClock::start(config.timing.time_scale);
    // The epoch of this process start: a restarted central's sequence numbers outrank those of
    // the one before it, so the robots never drop its lists as stale.
    let epoch = epoch_ms();
    let mut node = match (options.fresh, std::fs::read(&journal_path)) {
        (false, Ok(bytes)) => {
            let journal = Journal::from_bytes(&bytes)
                .with_context(|| format!("the journal {} is unreadable", journal_path.display()))?;
            let central_config = CentralNode::central_config(&config, &mission, &map);
            // How long the central was down is the journal file's age: the robots' offline
            // schedules and their own Recovery Mode timers ran meanwhile, so the journal's
            // moment is that much before now on the new clock (`central::journal`, Time).
            let down_s = std::fs::metadata(&journal_path)
                .and_then(|m| m.modified())
                .ok()
                .and_then(|written| written.elapsed().ok())
                .map_or(0.0, |age| age.as_secs_f64() * config.timing.time_scale);
            let now_s = clock.now_s();
            let central = Central::resume_after_downtime(
                map,
                &mission,
                central_config,
                journal,
                now_s - down_s,
                now_s,
            )
            .with_context(|| format!("cannot resume from {}", journal_path.display()))?;
            CentralNode::resumed(central, config.clone(), &mission, epoch)
        }
        _ => CentralNode::new(config.clone(), map, &mission, epoch)?,
    };
    if let Some(bytes) = first {
        node.receive(&bytes, clock.now_s());
    }
    let hello = ConsoleFeed::hello(&node.central, &mission, config.timing.time_scale);
    let mut server = ConsoleServer::spawn(
        consoles,
        hello,
        node.feed.state_line(&node.central, clock.now_s()),
        epoch,
    );
    let mut told = Instant::now();
    let mut tick = period(&clock, config.timing.control_period_ms);
    let mut journaled_s = f64::NEG_INFINITY;
    let shutdown = shutdown_signal();
    tokio::pin!(shutdown);
    loop {
        tokio::select! {
            received = socket.recv_from(&mut buffer) => {
                if let Ok((n, _)) = received {
                    node.receive(&buffer[..n], clock.now_s());
                }
            }
            _ = tick.tick() => {
                // Woken late, the cycle judges silence on what has arrived, not on what still
                // waits in the socket: a stalled central must not take every robot for lost.
                drain(&socket, &mut buffer, |bytes| node.receive(bytes, clock.now_s()));
                let now_s = clock.now_s();
                for (to, bytes) in node.cycle(now_s) {
                    // A full socket buffer or an unreachable robot loses this list; the next
                    // cycle sends a fresh one.
                    let _ = socket.send_to(&bytes, to).await;
                }
                // Wall time: a console draws no faster, whatever the fleet's time scale.
                if told.elapsed() >= CONSOLE_STATE_PERIOD && server.attached() {
                    server.publish(node.feed.state_line(&node.central, now_s));
                    told = Instant::now();
                }
                if now_s - journaled_s >= JOURNAL_EVERY_S {
                    write_journal(&journal_path, &node.central, now_s)?;
                    journaled_s = now_s;
                }
                if options.exit_when_done && node.central.all_done() {
                    break;
                }
            }
            Some(command) = server.commands.recv() => {
                node.console_command(command, clock.now_s());
                for (to, bytes) in std::mem::take(&mut node.outbox) {
                    let _ = socket.send_to(&bytes, to).await;
                }
                // The consoles see the outcome now, not up to a period later.
                if server.attached() {
                    server.publish(node.feed.state_line(&node.central, clock.now_s()));
                    told = Instant::now();
                }
            }
            _ = &mut shutdown => break,
        }
    }
    write_journal(&journal_path, &node.central, clock.now_s())?;
    node.refresh_stats();
    let counters = &server.counters;
    node.stats.consoles_attached = counters.attached.load(Ordering::Relaxed);
    node.stats.console_bad_lines = counters.bad_commands.load(Ordering::Relaxed);
    node.stats.console_refused_commands = counters.refused_commands.load(Ordering::Relaxed);
    Ok(node.stats)
}

/// `agv robot-control`: until a signal.
pub async fn run_robot_control(
    config: FleetConfig,
    mission_path: &Path,
) -> Result<RobotControlStats> {
    let (mission, map) = load_mission(mission_path, None)?;
    let clock = FleetClock::start(config.timing.time_scale);
    let mut node = RobotControlNode::new(config.clone(), &map, &mission, epoch_ms());
    let socket = UdpSocket::bind(config.robot_control.bind)
        .await
        .with_context(|| format!("cannot listen on {}", config.robot_control.bind))?;
    let mut tick = period(&clock, config.timing.control_period_ms);
    let mut buffer = vec![0u8; DATAGRAM_MAX];
    let shutdown = shutdown_signal();
    tokio::pin!(shutdown);
    loop {
        tokio::select! {
            received = socket.recv_from(&mut buffer) => {
                if let Ok((n, _)) = received {
                    node.receive(&buffer[..n], clock.now_s());
                }
            }
            _ = tick.tick() => {
                // As the central: a late cycle first reads what has arrived.
                drain(&socket, &mut buffer, |bytes| node.receive(bytes, clock.now_s()));
                for (to, bytes) in node.cycle(clock.now_s()) {
                    let _ = socket.send_to(&bytes, to).await;
                }
            }
            _ = &mut shutdown => break,
        }
    }
    Ok(node.stats())
}

/// `agv sim-fleet`: until a signal.
pub async fn run_sim_fleet(
    config: FleetConfig,
    options: super::sim_fleet_node::SimFleetOptions,
) -> Result<super::sim_fleet_node::SimFleetStats> {
    use super::sim_fleet_node::SimFleetNode;
    use std::sync::Arc;
    let (mission, map) = load_mission(&options.mission, None)?;
    let faults = match options.faults.as_deref().or(mission.faults_path.as_deref()) {
        Some(path) => Some(crate::sim::faults::load_faults(path, &map)?),
        None => None,
    };
    let floor_config = crate::sim::floor::FloorConfig {
        seed: options.seed,
        noise: crate::sim::NoiseParams::default(),
        body: crate::sim::BodyParams::default(),
        faults,
        scanner: Some(crate::sim::scanner::ScannerParams::default()),
    };
    let clock = FleetClock::start(config.timing.time_scale);
    let mut node = SimFleetNode::new(
        config.clone(),
        &map,
        &mission,
        floor_config,
        &options,
        epoch_ms(),
    );
    // One task per socket feeds one queue: the loop below is the only writer of the node.
    let (tx, mut rx) = tokio::sync::mpsc::unbounded_channel::<(Option<u32>, Vec<u8>)>();
    let bus = Arc::new(
        UdpSocket::bind(config.sim_fleet_bus)
            .await
            .with_context(|| format!("cannot listen on {}", config.sim_fleet_bus))?,
    );
    let control = Arc::new(
        UdpSocket::bind(config.sim_fleet_control)
            .await
            .with_context(|| format!("cannot listen on {}", config.sim_fleet_control))?,
    );
    let mut sockets = vec![(None, bus.clone()), (Some(CONTROL_SOURCE), control)];
    for robot in &config.robots {
        let socket = UdpSocket::bind(robot.address).await.with_context(|| {
            format!(
                "cannot listen on robot {}'s radio {}",
                robot.id, robot.address
            )
        })?;
        sockets.push((Some(robot.id), Arc::new(socket)));
    }
    for (source, socket) in sockets {
        let tx = tx.clone();
        tokio::spawn(async move {
            let mut buffer = vec![0u8; DATAGRAM_MAX];
            loop {
                if let Ok((n, _)) = socket.recv_from(&mut buffer).await {
                    if tx.send((source, buffer[..n].to_vec())).is_err() {
                        break;
                    }
                }
            }
        });
    }
    let mut tick = interval(
        clock
            .wall(Duration::from_millis(10))
            .max(Duration::from_millis(1)),
    );
    tick.set_missed_tick_behavior(MissedTickBehavior::Delay);
    let shutdown = shutdown_signal();
    tokio::pin!(shutdown);
    loop {
        tokio::select! {
            Some((source, bytes)) = rx.recv() => match source {
                None => node.receive_bus(&bytes),
                Some(CONTROL_SOURCE) => node.receive_control(&bytes),
                Some(robot) => node.receive_radio(robot, &bytes, clock.now_s()),
            },
            _ = tick.tick() => {
                let now_s = clock.now_s();
                let mut out = node.advance(now_s);
                out.extend(node.radio_due(now_s));
                for (to, bytes) in out {
                    let _ = bus.send_to(&bytes, to).await;
                }
            }
            _ = &mut shutdown => break,
        }
    }
    node.refresh_stats();
    Ok(node.stats)
}
