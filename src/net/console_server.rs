//! The central's console server (shell): a Unix socket (owner-only, the default) or a TCP
//! listener on `[central] console`, one task per attached console. Each connection is told
//! what it may do (`console::wire::Access`): a Unix socket's commands are taken as they come
//! (its file permissions are the gate); a TCP port's only when signed with `[security]
//! console_key` over the connection's nonce, and without a key none; every refused command is
//! counted. The control loop never waits on a console: it replaces the latest state
//! line in a `watch` channel (a queue of one, so a slow console skips old states rather than
//! falling behind), and commands come back through a bounded channel it polls. A console that
//! takes longer than `WRITE_TIMEOUT` to take a line is disconnected.

use crate::console::wire::{
    CommandGate, CommandRefused, ConsoleCommand, LineSplitter, MAX_COMMAND_LINE,
};
use crate::proto::auth::AuthKey;
use std::future::Future;
use std::io;
use std::path::Path;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;
use tokio::net::{TcpListener, TcpStream, UnixListener, UnixStream};
use tokio::sync::{mpsc, watch};

/// A console that takes no line for this long is taken for dead.
const WRITE_TIMEOUT: Duration = Duration::from_secs(2);
/// Commands waiting for the control loop; more are dropped (and counted).
const COMMAND_QUEUE: usize = 64;
/// Consoles at once; more are refused (closed at once).
const MAX_CONSOLES: usize = 16;

/// What the server counted.
#[derive(Debug, Default)]
pub struct ConsoleCounters {
    pub attached: AtomicU64,
    pub bad_commands: AtomicU64,
    /// Well-formed commands the port's gate did not let through (unsigned, badly signed,
    /// replayed, or on a TCP port without a key).
    pub refused_commands: AtomicU64,
    pub dropped_commands: AtomicU64,
    pub refused: AtomicU64,
    /// Consoles being served now.
    pub live: AtomicUsize,
}

/// Counts a console as live while its task runs.
struct Live(Arc<ConsoleCounters>);

impl Drop for Live {
    fn drop(&mut self) {
        self.0.live.fetch_sub(1, Ordering::Relaxed);
    }
}

pub struct ConsoleServer {
    state: watch::Sender<Arc<String>>,
    pub commands: mpsc::Receiver<ConsoleCommand>,
    pub counters: Arc<ConsoleCounters>,
}

/// Where consoles are taken in.
pub enum ConsoleListener {
    /// Commands taken as they come: only the socket file's owner can connect.
    Unix(UnixListener),
    /// Commands taken only signed with the key; with none, the port is watch-only.
    Tcp(TcpListener, Option<AuthKey>),
}

impl ConsoleListener {
    /// A Unix socket at `path`, readable and writable by its owner only. A socket file left by
    /// a central that died is replaced; any other file there is an error.
    pub fn unix(path: &Path) -> io::Result<Self> {
        use std::os::unix::fs::{FileTypeExt, PermissionsExt};
        if let Ok(meta) = std::fs::symlink_metadata(path) {
            if !meta.file_type().is_socket() {
                return Err(io::Error::new(
                    io::ErrorKind::AlreadyExists,
                    format!("{} exists and is not a socket", path.display()),
                ));
            }
            if std::os::unix::net::UnixStream::connect(path).is_ok() {
                return Err(io::Error::new(
                    io::ErrorKind::AddrInUse,
                    format!("a central already serves consoles on {}", path.display()),
                ));
            }
            std::fs::remove_file(path)?;
        }
        let listener = UnixListener::bind(path)?;
        std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o600))?;
        Ok(ConsoleListener::Unix(listener))
    }
}

/// One console's byte stream (TCP or a Unix socket), as the serving task uses it.
trait Duplex: Send + Sync + 'static {
    fn readable(&self) -> impl Future<Output = io::Result<()>> + Send;
    fn try_read(&self, buf: &mut [u8]) -> io::Result<usize>;
    fn writable(&self) -> impl Future<Output = io::Result<()>> + Send;
    fn try_write(&self, buf: &[u8]) -> io::Result<usize>;
}

macro_rules! duplex {
    ($stream:ty) => {
        impl Duplex for $stream {
            fn readable(&self) -> impl Future<Output = io::Result<()>> + Send {
                <$stream>::readable(self)
            }
            fn try_read(&self, buf: &mut [u8]) -> io::Result<usize> {
                <$stream>::try_read(self, buf)
            }
            fn writable(&self) -> impl Future<Output = io::Result<()>> + Send {
                <$stream>::writable(self)
            }
            fn try_write(&self, buf: &[u8]) -> io::Result<usize> {
                <$stream>::try_write(self, buf)
            }
        }
    };
}
duplex!(TcpStream);
duplex!(UnixStream);

/// What every connection's task shares.
struct Serving {
    hello: Arc<String>,
    state: watch::Receiver<Arc<String>>,
    commands: mpsc::Sender<ConsoleCommand>,
    counters: Arc<ConsoleCounters>,
}

impl ConsoleServer {
    /// Serves `listener`: each console gets `hello`, what it may do, then the state lines as
    /// they come. `nonce_seed` makes each connection's nonce unique to this central's run.
    pub fn spawn(
        listener: ConsoleListener,
        hello: String,
        first_state: String,
        nonce_seed: u64,
    ) -> Self {
        let (state, state_rx) = watch::channel(Arc::new(first_state));
        let (command_tx, commands) = mpsc::channel(COMMAND_QUEUE);
        let counters = Arc::new(ConsoleCounters::default());
        let hello = Arc::new(hello);
        let shared = Arc::clone(&counters);
        tokio::spawn(async move {
            let mut connection = 0u64;
            loop {
                let serving = Serving {
                    hello: Arc::clone(&hello),
                    state: state_rx.clone(),
                    commands: command_tx.clone(),
                    counters: Arc::clone(&shared),
                };
                connection += 1;
                let accepted = match &listener {
                    ConsoleListener::Unix(l) => l
                        .accept()
                        .await
                        .map(|(stream, _)| (Accepted::Unix(stream), CommandGate::Open)),
                    ConsoleListener::Tcp(l, key) => l.accept().await.map(|(stream, _)| {
                        let gate = match key {
                            Some(key) => CommandGate::Keyed {
                                key: key.clone(),
                                nonce: format!("{nonce_seed:016x}-{connection}"),
                            },
                            None => CommandGate::WatchOnly,
                        };
                        let _ = stream.set_nodelay(true);
                        (Accepted::Tcp(stream), gate)
                    }),
                };
                let Ok((stream, gate)) = accepted else {
                    // Out of file descriptors, say: try again later, without spinning.
                    tokio::time::sleep(Duration::from_millis(100)).await;
                    continue;
                };
                if shared.live.load(Ordering::Relaxed) >= MAX_CONSOLES {
                    shared.refused.fetch_add(1, Ordering::Relaxed);
                    continue;
                }
                shared.attached.fetch_add(1, Ordering::Relaxed);
                shared.live.fetch_add(1, Ordering::Relaxed);
                match stream {
                    Accepted::Tcp(stream) => tokio::spawn(serve(stream, gate, serving)),
                    Accepted::Unix(stream) => tokio::spawn(serve(stream, gate, serving)),
                };
            }
        });
        Self {
            state,
            commands,
            counters,
        }
    }

    /// Any console attached now (the state line is only worth building then).
    pub fn attached(&self) -> bool {
        self.state.receiver_count() > 1
    }

    pub fn publish(&self, line: String) {
        self.state.send_replace(Arc::new(line));
    }
}

enum Accepted {
    Tcp(TcpStream),
    Unix(UnixStream),
}

async fn serve<S: Duplex>(stream: S, gate: CommandGate, serving: Serving) {
    let Serving {
        hello,
        mut state,
        commands,
        counters,
    } = serving;
    let _live = Live(Arc::clone(&counters));
    if write_all(&stream, hello.as_bytes()).await.is_err() {
        return;
    }
    if write_all(&stream, gate.access().to_line().as_bytes())
        .await
        .is_err()
    {
        return;
    }
    // The newest state at once, then each new one.
    state.mark_changed();
    let mut lines = LineSplitter::new(MAX_COMMAND_LINE);
    let mut buffer = [0u8; 1024];
    let mut last_seq = 0u64;
    loop {
        tokio::select! {
            changed = state.changed() => {
                if changed.is_err() {
                    return;
                }
                let line = state.borrow_and_update().clone();
                if write_all(&stream, line.as_bytes()).await.is_err() {
                    return;
                }
            }
            ready = stream.readable() => {
                if ready.is_err() {
                    return;
                }
                match stream.try_read(&mut buffer) {
                    Ok(0) => return,
                    Ok(n) => {
                        for line in lines.push(&buffer[..n]) {
                            let checked = line
                                .map_err(CommandRefused::Malformed)
                                .and_then(|l| gate.check(&l, &mut last_seq));
                            match checked {
                                Ok(command) => {
                                    if commands.try_send(command).is_err() {
                                        counters.dropped_commands.fetch_add(1, Ordering::Relaxed);
                                    }
                                }
                                Err(CommandRefused::Malformed(_)) => {
                                    counters.bad_commands.fetch_add(1, Ordering::Relaxed);
                                }
                                Err(CommandRefused::Refused(_)) => {
                                    counters.refused_commands.fetch_add(1, Ordering::Relaxed);
                                }
                            }
                        }
                    }
                    Err(e) if e.kind() == io::ErrorKind::WouldBlock => {}
                    Err(_) => return,
                }
            }
        }
    }
}

/// Writes every byte within `WRITE_TIMEOUT`, or fails.
async fn write_all<S: Duplex>(stream: &S, bytes: &[u8]) -> io::Result<()> {
    let written = tokio::time::timeout(WRITE_TIMEOUT, async {
        let mut at = 0;
        while at < bytes.len() {
            stream.writable().await?;
            match stream.try_write(&bytes[at..]) {
                Ok(n) => at += n,
                Err(e) if e.kind() == io::ErrorKind::WouldBlock => {}
                Err(e) => return Err(e),
            }
        }
        Ok(())
    })
    .await;
    written.unwrap_or_else(|_| Err(io::Error::new(io::ErrorKind::TimedOut, "console too slow")))
}
