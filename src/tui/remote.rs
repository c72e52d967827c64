//! `agv console --attach ADDR`: the console on a central that runs in another process
//! (`agv central`). `RemoteEngine` is the console's engine side for it: a client thread keeps
//! a TCP connection to the central's console address (reconnecting every second when it is
//! lost), turns each state line into a `Snapshot` and writes the operator's commands back.
//! It plugs into the same `shell::Driven` port as the embedded `Engine` and the replay, so the
//! UI, `update`, `view` and the key table are the same code.
//!
//! Fault mode works as in the embedded console: the central passes the zone to the simulated
//! fleet's control port, and learns of it as the thesis's central would, from robots going
//! silent in it. What the attached console cannot do, it says: the central runs in real time
//! (no pause, step or speed), and the mission is the one the central was started with.

use super::engine::EngineCommand;
use super::shell::Driven;
use crate::console::alarms::{self, Alarms};
use crate::console::log::EventLog;
use crate::console::snapshot::{EventLine, Snapshot, Speed};
use crate::console::wire::{
    parse_server_line, signed_line, Access, ConsoleCommand, ConsoleEndpoint, Hello, LineSplitter,
    ServerMessage, CONSOLE_WIRE_VERSION, MAX_STATE_LINE,
};
use crate::map::{parse_map, Map};
use crate::proto::auth::AuthKey;
use anyhow::{bail, Context as _, Result};
use std::io::{ErrorKind, Read, Write};
use std::net::{TcpStream, ToSocketAddrs};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, RecvTimeoutError, SyncSender, TryRecvError};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

/// A lost central is called again this often.
const RETRY: Duration = Duration::from_secs(1);
/// How long a read waits before the client looks at the commands to send.
const POLL: Duration = Duration::from_millis(50);
/// A central that takes no command line for this long is taken for gone.
const WRITE_TIMEOUT: Duration = Duration::from_secs(2);
/// Commands waiting for the client thread; a full queue drops the key (the UI never blocks).
const COMMAND_QUEUE: usize = 64;

const PAUSE_REFUSED: &str =
    "attached: the central runs in real time (pause, step and speed are not the console's)";
const MISSION_REFUSED: &str =
    "attached: the central's mission is fixed when it starts (agv central --mission FILE)";

/// What the client thread shares with the engine side.
#[derive(Default)]
struct Shared {
    /// Bumped on every change.
    version: u64,
    snapshot: Option<Snapshot>,
    connected: bool,
    /// State lines that did not parse or named nodes off the map (counted, not drawn).
    bad_lines: u64,
    /// What the connection may do (`Access::commands`), once told.
    access: Option<String>,
}

pub struct RemoteEngine {
    address: String,
    shared: Arc<Mutex<Shared>>,
    commands: SyncSender<ConsoleCommand>,
    time_scale: f64,
    /// The answer to the operator's last key, from this side.
    message: Option<String>,
    local_version: u64,
    /// The newest state drawn (kept while disconnected).
    last: Snapshot,
    /// This console's own alarms (the link to the central lost), kept until acknowledged.
    alarms: Alarms,
    /// Connected at the last snapshot (a change raises or clears the link alarm).
    was_connected: bool,
}

impl RemoteEngine {
    /// State lines from the central that were dropped (unparsable, or off the map).
    pub fn bad_lines(&self) -> u64 {
        lock(&self.shared).bad_lines
    }

    /// Connects to the central's console address and waits for its first state, for at most
    /// `within` (so a wrong address is reported before the terminal is taken).
    pub fn attach(address: &str, key: Option<AuthKey>, within: Duration) -> Result<Self> {
        let shared = Arc::new(Mutex::new(Shared::default()));
        let (commands, receiver) = mpsc::sync_channel(COMMAND_QUEUE);
        let (hello_tx, hello_rx) = mpsc::channel();
        let client_shared = Arc::clone(&shared);
        let client_address = address.to_string();
        std::thread::Builder::new()
            .name("agv-attach".into())
            .spawn(move || {
                client(
                    &client_address,
                    key.as_ref(),
                    &client_shared,
                    &receiver,
                    &hello_tx,
                )
            })
            .context("starting the console's client thread")?;
        let deadline = Instant::now() + within;
        let time_scale = match hello_rx.recv_timeout(within) {
            Ok(Ok(time_scale)) => time_scale,
            Ok(Err(why)) => bail!("{address}: {why}"),
            Err(_) => bail!(
                "no central answered on {address} within {within:?} (is `agv central` \
                 running? consoles attach to its fleet file's `[central] console`)"
            ),
        };
        // The hello is in; the first state follows it at once.
        let last = loop {
            if let Some(first) = lock(&shared).snapshot.clone() {
                break first;
            }
            if Instant::now() > deadline + Duration::from_secs(2) {
                bail!("{address}: the central sent no state");
            }
            std::thread::sleep(Duration::from_millis(10));
        };
        Ok(Self {
            last,
            address: address.to_string(),
            shared,
            commands,
            time_scale,
            message: None,
            local_version: 0,
            alarms: Alarms::new(),
            was_connected: true,
        })
    }

    fn forward(&mut self, command: ConsoleCommand, what: String) {
        let (connected, access) = {
            let shared = lock(&self.shared);
            (shared.connected, shared.access.clone())
        };
        if !connected {
            self.message = Some(format!("not connected to {}: key dropped", self.address));
            return;
        }
        if access.as_deref() == Some("watch_only") {
            self.message = Some(format!(
                "{} is a TCP console port without a key: it takes no commands (watch only)",
                self.address
            ));
            return;
        }
        self.message = Some(match self.commands.try_send(command) {
            Ok(()) => what,
            Err(_) => "busy: key dropped, try again".into(),
        });
    }
}

fn lock(shared: &Mutex<Shared>) -> std::sync::MutexGuard<'_, Shared> {
    shared.lock().unwrap_or_else(PoisonError::into_inner)
}

impl Driven for RemoteEngine {
    /// Never "running": the central's clock runs, not ours; the shell publishes whenever the
    /// version moves.
    fn running(&self) -> bool {
        false
    }
    fn speed(&self) -> Speed {
        Speed::Factor(self.time_scale)
    }
    fn time_s(&self) -> f64 {
        lock(&self.shared).snapshot.as_ref().map_or(0.0, |s| s.t_s)
    }
    fn advance(&mut self, _ticks: u64) {}
    fn apply(&mut self, command: EngineCommand) {
        self.local_version += 1;
        self.message = None;
        match command {
            EngineCommand::ForceReplan => {
                self.forward(ConsoleCommand::Replan, "asked the central to replan".into());
            }
            EngineCommand::SendToStation { robot, station } => self.forward(
                ConsoleCommand::Send {
                    robot: robot.0,
                    station,
                },
                format!("asked the central to send {robot} to station {station}"),
            ),
            EngineCommand::TogglePause
            | EngineCommand::StepCycle
            | EngineCommand::StepToNextPlanStep
            | EngineCommand::SetSpeed(_)
            | EngineCommand::SetBreakOnReplan(_) => self.message = Some(PAUSE_REFUSED.into()),
            EngineCommand::InjectZone { nodes, period_s } => {
                let ids: Vec<u32> = {
                    let shared = lock(&self.shared);
                    match shared.snapshot.as_ref() {
                        Some(s) => nodes.iter().map(|n| s.map.id(*n).0).collect(),
                        None => Vec::new(),
                    }
                };
                if ids.is_empty() {
                    self.message =
                        Some("select nodes first (space adds the node under the cursor)".into());
                    return;
                }
                let what = format!(
                    "asked for a zone over {} node(s) in the simulated fleet",
                    ids.len()
                );
                self.forward(
                    ConsoleCommand::Inject {
                        nodes: ids,
                        period_s,
                    },
                    what,
                );
            }
            EngineCommand::HoldRobot(robot) => self.forward(
                ConsoleCommand::Hold { robot: robot.0 },
                format!("asked the central to hold {robot}"),
            ),
            EngineCommand::ReleaseRobot(robot) => self.forward(
                ConsoleCommand::Release { robot: robot.0 },
                format!("asked the central to release {robot}"),
            ),
            EngineCommand::WithdrawRobot(robot) => self.forward(
                ConsoleCommand::Withdraw { robot: robot.0 },
                format!("asked the central to withdraw {robot}"),
            ),
            EngineCommand::AcknowledgeAlarms => {
                let t_s = self.last.t_s;
                if self.alarms.acknowledge_all(t_s) == 0 {
                    self.message = Some("no alarm to acknowledge".into());
                }
            }
            EngineCommand::ClearZone(_) => {
                self.message = Some(
                    "an attached console clears every injected zone (x), not one by name".into(),
                )
            }
            EngineCommand::ClearInjectedZones => self.forward(
                ConsoleCommand::ClearZones,
                "asked the simulated fleet to clear the injected zones".into(),
            ),
            EngineCommand::LoadMission(_) | EngineCommand::Restart => {
                self.message = Some(MISSION_REFUSED.into());
            }
            EngineCommand::Scrub { .. } => {
                self.message =
                    Some("time scrubbing works in a replay (agv replay FILE.jsonl)".into());
            }
        }
    }
    fn version(&self) -> u64 {
        lock(&self.shared).version + self.local_version
    }
    fn snapshot(&mut self) -> Snapshot {
        let shared = lock(&self.shared);
        if let Some(newest) = &shared.snapshot {
            self.last.clone_from(newest);
        }
        let connected = shared.connected;
        drop(shared);
        let mut snapshot = self.last.clone();
        snapshot.speed = Speed::Factor(self.time_scale);
        if self.was_connected && !connected {
            let raised = alarms::central_link_lost(&self.address, "no state line, retrying");
            self.alarms.raise(snapshot.t_s, raised);
            self.local_version += 1;
        }
        self.was_connected = connected;
        if connected {
            snapshot.mission_name = format!("{} @ {}", snapshot.mission_name, self.address);
            snapshot.message.clone_from(&self.message);
        } else {
            snapshot.mission_name = format!(
                "{} @ {} (disconnected, retrying)",
                snapshot.mission_name, self.address
            );
            let why = format!(
                "DISCONNECTED from the central at {} since {:.1} s: what is drawn is its last state; retrying",
                self.address, snapshot.t_s
            );
            snapshot.message = Some(why.clone());
            snapshot.stale = Some(why);
        }
        snapshot.alarms = Arc::new(self.alarms.list().to_vec());
        snapshot
    }
}

fn empty_snapshot(map: Arc<Map>, mission_name: String, mission_path: PathBuf) -> Snapshot {
    Snapshot {
        map,
        mission_name,
        mission_path,
        seed: 0,
        t_s: 0.0,
        paused: false,
        speed: Speed::Factor(1.0),
        over: false,
        break_on_replan: false,
        robots: Vec::new(),
        node_states: Vec::new(),
        locked: Vec::new(),
        zones: Vec::new(),
        events: EventLog::new(),
        alarms: Arc::new(Vec::new()),
        history: Arc::new(Vec::new()),
        replans: 0,
        collisions: 0,
        message: None,
        replay: false,
        attached: true,
        robot_side: false,
        stale: None,
    }
}

/// The console's view of one connection: the hello's map, then state lines into snapshots.
pub struct Receiver {
    hello: Option<(Hello, Arc<Map>)>,
    /// What this connection may do, and the nonce its commands are signed over.
    access: Option<Access>,
    /// Every event heard from the central: a state line carries only the newest.
    events: EventLog,
}

impl Receiver {
    pub fn new() -> Self {
        Self {
            hello: None,
            access: None,
            events: EventLog::new(),
        }
    }

    /// Appends the events of a state line not kept yet: those after the newest kept one (all
    /// of them if it is no longer among them, a gap the line cannot fill).
    fn keep_events(&mut self, events: Vec<EventLine>) {
        let start = match self.events.last() {
            None => 0,
            Some(last) => events.iter().rposition(|e| e == last).map_or(0, |i| i + 1),
        };
        for event in events.into_iter().skip(start) {
            self.events.push(event);
        }
    }

    /// One line from the central: `Ok(None)` for the hello, `Ok(Some)` for a state.
    pub fn line(&mut self, line: &str) -> Result<Option<Snapshot>, String> {
        match parse_server_line(line)? {
            ServerMessage::Hello(hello) => {
                if hello.version != CONSOLE_WIRE_VERSION {
                    return Err(format!(
                        "the central speaks console format {}, this console {}",
                        hello.version, CONSOLE_WIRE_VERSION
                    ));
                }
                let map = parse_map(&hello.map_xml, Path::new(&hello.mission_path))
                    .map_err(|e| format!("the central's map: {e}"))?;
                self.hello = Some((hello, Arc::new(map)));
                Ok(None)
            }
            ServerMessage::Access(access) => {
                self.access = Some(access);
                Ok(None)
            }
            ServerMessage::State(message) => {
                let Some((hello, map)) = &self.hello else {
                    return Err("a state before the hello".into());
                };
                let state = message.to_state(map)?;
                let mut snapshot = empty_snapshot(
                    Arc::clone(map),
                    hello.mission.clone(),
                    PathBuf::from(&hello.mission_path),
                );
                snapshot.t_s = state.t_s;
                snapshot.over = state.over;
                snapshot.replans = state.replans;
                snapshot.robots = state.robots;
                snapshot.node_states = state.node_states;
                snapshot.locked = state.locked;
                snapshot.zones = state.zones;
                self.keep_events(state.events);
                snapshot.events = self.events.clone();
                snapshot.history = Arc::new(state.history.into_iter().map(Arc::new).collect());
                Ok(Some(snapshot))
            }
        }
    }

    pub fn time_scale(&self) -> Option<f64> {
        self.hello.as_ref().map(|(h, _)| h.time_scale)
    }

    /// The connection's access, once told.
    pub fn access(&self) -> Option<&Access> {
        self.access.as_ref()
    }
}

impl Default for Receiver {
    fn default() -> Self {
        Self::new()
    }
}

/// The client thread: connect, read, write commands; on any loss, mark it and retry. Ends when
/// the engine side is dropped (its command sender with it).
fn client(
    address: &str,
    key: Option<&AuthKey>,
    shared: &Mutex<Shared>,
    commands: &mpsc::Receiver<ConsoleCommand>,
    hello: &mpsc::Sender<Result<f64, String>>,
) {
    let mut told_hello = false;
    // One receiver for every connection: the events heard before a restart stay.
    let mut receiver = Receiver::new();
    let endpoint = ConsoleEndpoint::parse(address);
    loop {
        if let Some(stream) = connect(&endpoint) {
            let link = Link {
                shared,
                commands,
                hello,
                key,
            };
            let ended = serve(stream, &link, &mut told_hello, &mut receiver);
            let mut s = lock(shared);
            s.connected = false;
            s.version += 1;
            drop(s);
            if ended {
                return;
            }
        }
        // Wait before calling again; commands meanwhile are dropped (the UI says so).
        match commands.recv_timeout(RETRY) {
            Err(RecvTimeoutError::Disconnected) => return,
            Ok(_) | Err(RecvTimeoutError::Timeout) => {}
        }
    }
}

/// A console connection's byte stream: TCP or a Unix socket.
trait Duplex: Read + Write {}
impl<T: Read + Write> Duplex for T {}

/// Connects to the central, with the console's timeouts set.
fn connect(endpoint: &ConsoleEndpoint) -> Option<Box<dyn Duplex>> {
    match endpoint {
        ConsoleEndpoint::Tcp(address) => {
            let stream = address
                .to_socket_addrs()
                .ok()
                .and_then(|mut addrs| addrs.next())
                .and_then(|a| TcpStream::connect_timeout(&a, RETRY).ok())?;
            stream.set_read_timeout(Some(POLL)).ok()?;
            stream.set_write_timeout(Some(WRITE_TIMEOUT)).ok()?;
            let _ = stream.set_nodelay(true);
            Some(Box::new(stream))
        }
        ConsoleEndpoint::Unix(path) => {
            let stream = std::os::unix::net::UnixStream::connect(path).ok()?;
            stream.set_read_timeout(Some(POLL)).ok()?;
            stream.set_write_timeout(Some(WRITE_TIMEOUT)).ok()?;
            Some(Box::new(stream))
        }
    }
}

/// What one connection shares with the rest of the client.
struct Link<'a> {
    shared: &'a Mutex<Shared>,
    commands: &'a mpsc::Receiver<ConsoleCommand>,
    hello: &'a mpsc::Sender<Result<f64, String>>,
    key: Option<&'a AuthKey>,
}

/// One connection until it is lost; `true` when the engine side is gone.
fn serve(
    mut stream: Box<dyn Duplex>,
    link: &Link,
    told_hello: &mut bool,
    receiver: &mut Receiver,
) -> bool {
    let mut lines = LineSplitter::new(MAX_STATE_LINE);
    let mut buffer = vec![0u8; 64 * 1024];
    let mut seq = 0u64;
    loop {
        loop {
            match link.commands.try_recv() {
                Ok(command) => {
                    // Signed over this connection's nonce where the central asks for it.
                    let line = match (receiver.access(), link.key) {
                        (Some(access), Some(key)) if access.commands == "keyed" => {
                            seq += 1;
                            signed_line(key, &access.nonce, seq, &command)
                        }
                        _ => command.to_line(),
                    };
                    if stream.write_all(line.as_bytes()).is_err() {
                        return false;
                    }
                }
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => return true,
            }
        }
        let n = match stream.read(&mut buffer) {
            Ok(0) => return false,
            Ok(n) => n,
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => continue,
            Err(e) if e.kind() == ErrorKind::Interrupted => continue,
            Err(_) => return false,
        };
        // Only the newest state of a batch is worth drawing.
        let mut newest = None;
        for line in lines.push(&buffer[..n]) {
            match line.and_then(|l| receiver.line(&l)) {
                Ok(Some(snapshot)) => newest = Some(snapshot),
                Ok(None) => {
                    if let Some(access) = receiver.access() {
                        lock(link.shared).access = Some(access.commands.clone());
                    }
                    if !*told_hello {
                        *told_hello = true;
                        let _ = link.hello.send(Ok(receiver.time_scale().unwrap_or(1.0)));
                    }
                }
                Err(why) => {
                    if !*told_hello && why.contains("console format") {
                        let _ = link.hello.send(Err(why));
                        return true;
                    }
                    lock(link.shared).bad_lines += 1;
                }
            }
        }
        if let Some(snapshot) = newest {
            let mut s = lock(link.shared);
            s.snapshot = Some(snapshot);
            s.connected = true;
            s.version += 1;
        }
    }
}
