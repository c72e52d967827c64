//! The central's console server (shell): a TCP listener on `[central] console`, one task per
//! attached console. The control loop never waits on a console: it replaces the latest state
//! line in a `watch` channel (a queue of one, so a slow console skips old states rather than
//! falling behind), and commands come back through a bounded channel it polls. A console that
//! takes longer than `WRITE_TIMEOUT` to take a line is disconnected.

use crate::console::wire::{parse_command, ConsoleCommand, LineSplitter, MAX_COMMAND_LINE};
use std::io;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;
use tokio::net::{TcpListener, TcpStream};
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

impl ConsoleServer {
    /// Serves `listener`: each console gets `hello`, then the state lines as they come.
    pub fn spawn(listener: TcpListener, hello: String, first_state: String) -> Self {
        let (state, state_rx) = watch::channel(Arc::new(first_state));
        let (command_tx, commands) = mpsc::channel(COMMAND_QUEUE);
        let counters = Arc::new(ConsoleCounters::default());
        let hello = Arc::new(hello);
        let shared = Arc::clone(&counters);
        tokio::spawn(async move {
            loop {
                let Ok((stream, _)) = listener.accept().await else {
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
                tokio::spawn(serve(
                    stream,
                    Arc::clone(&hello),
                    state_rx.clone(),
                    command_tx.clone(),
                    Arc::clone(&shared),
                ));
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

async fn serve(
    stream: TcpStream,
    hello: Arc<String>,
    mut state: watch::Receiver<Arc<String>>,
    commands: mpsc::Sender<ConsoleCommand>,
    counters: Arc<ConsoleCounters>,
) {
    let _live = Live(Arc::clone(&counters));
    let _ = stream.set_nodelay(true);
    if write_all(&stream, hello.as_bytes()).await.is_err() {
        return;
    }
    // The newest state at once, then each new one.
    state.mark_changed();
    let mut lines = LineSplitter::new(MAX_COMMAND_LINE);
    let mut buffer = [0u8; 1024];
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
                            match line.and_then(|l| parse_command(&l)) {
                                Ok(command) => {
                                    if commands.try_send(command).is_err() {
                                        counters.dropped_commands.fetch_add(1, Ordering::Relaxed);
                                    }
                                }
                                Err(_) => {
                                    counters.bad_commands.fetch_add(1, Ordering::Relaxed);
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
async fn write_all(stream: &TcpStream, bytes: &[u8]) -> io::Result<()> {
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
