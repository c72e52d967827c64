//! The imperative shell of the console: the terminal, the tokio tasks and the wall clock.
//!
//! Two tasks, on two threads, joined by channels:
//! - the engine task (its own thread and current-thread runtime) owns the `Engine`: it runs
//!   ticks at the chosen speed, paced by a 10 ms interval, applies the UI's commands between
//!   ticks (an mpsc channel) and publishes snapshots (a watch channel, latest only, at most
//!   about 30 per second while running);
//! - the UI task reads key presses (crossterm's async `EventStream`) and snapshots, runs
//!   `update`, and draws when something changed.
//!
//! The wall clock only decides how many ticks are due; it never enters the simulation. A
//! slow terminal delays only the UI thread: the engine keeps its pace and the UI simply draws
//! the newest snapshot when it gets to it.

use super::action::Action;
use super::app::{receive, update, App, Effect};
use super::engine::{Engine, EngineCommand};
use super::keymap::{action_for, Key};
use super::view::{view, Palette};
use crate::console::snapshot::{Snapshot, Speed};
use crate::sim::TICK_S;
use anyhow::{Context as _, Result};
use crossterm::event::{Event, EventStream};
use futures_util::StreamExt;
use ratatui::DefaultTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};
use tokio::sync::{mpsc, watch};

/// The engine wakes this often to run the ticks that are due.
const PACE_PERIOD: Duration = Duration::from_millis(10);
/// Snapshots while running, at most this often (the UI draws no faster).
const PUBLISH_PERIOD: Duration = Duration::from_millis(33);
/// At "max" speed the engine runs ticks for this long per wake-up, then reads commands.
const MAX_SPEED_SLICE: Duration = Duration::from_millis(8);
/// Never more ticks than this at once: a stalled machine skips time rather than bursting.
const MAX_TICKS_PER_WAKE: u64 = 1_000;
/// Commands waiting for the engine; a full queue drops the key (the UI never blocks).
const COMMAND_QUEUE: usize = 64;

/// Something that advances and publishes: the live engine, or a replay.
pub trait Driven: Send + 'static {
    fn running(&self) -> bool;
    fn speed(&self) -> Speed;
    fn time_s(&self) -> f64;
    /// Runs up to `ticks` ticks of 10 ms.
    fn advance(&mut self, ticks: u64);
    fn apply(&mut self, command: EngineCommand);
    fn version(&self) -> u64;
    fn snapshot(&mut self) -> Snapshot;
}

impl Driven for Engine {
    fn running(&self) -> bool {
        Engine::running(self)
    }
    fn speed(&self) -> Speed {
        Engine::speed(self)
    }
    fn time_s(&self) -> f64 {
        Engine::time_s(self)
    }
    fn advance(&mut self, ticks: u64) {
        Engine::advance(self, ticks);
    }
    fn apply(&mut self, command: EngineCommand) {
        Engine::apply(self, command);
    }
    fn version(&self) -> u64 {
        Engine::version(self)
    }
    fn snapshot(&mut self) -> Snapshot {
        Engine::snapshot(self)
    }
}

/// The engine task: ticks at the chosen speed, commands between ticks, snapshots out.
pub async fn run_engine<D: Driven>(
    mut engine: D,
    mut commands: mpsc::Receiver<EngineCommand>,
    snapshots: watch::Sender<Arc<Snapshot>>,
) {
    let mut pace = tokio::time::interval(PACE_PERIOD);
    pace.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    // Wall time and simulated time when the current speed took effect.
    let mut anchor: Option<(Instant, f64)> = None;
    let mut published = (engine.version(), Instant::now());
    loop {
        tokio::select! {
            command = commands.recv() => {
                let Some(command) = command else { return };
                engine.apply(command);
                anchor = None;
                published = (engine.version(), Instant::now());
                if snapshots.send(Arc::new(engine.snapshot())).is_err() {
                    return;
                }
            }
            _ = pace.tick() => {
                if !engine.running() {
                    anchor = None;
                } else {
                    let now = Instant::now();
                    match engine.speed() {
                        Speed::Max => {
                            while engine.running() && now.elapsed() < MAX_SPEED_SLICE {
                                engine.advance(8);
                            }
                        }
                        Speed::Factor(factor) => {
                            let (wall0, sim0) = *anchor.get_or_insert((now, engine.time_s()));
                            let due_s = sim0 + now.duration_since(wall0).as_secs_f64() * factor;
                            let ticks = ((due_s - engine.time_s()) / TICK_S).floor().max(0.0) as u64;
                            if ticks > MAX_TICKS_PER_WAKE {
                                anchor = None;
                            }
                            engine.advance(ticks.min(MAX_TICKS_PER_WAKE));
                        }
                    }
                }
                let changed = engine.version() != published.0;
                if changed && (published.1.elapsed() >= PUBLISH_PERIOD || !engine.running()) {
                    published = (engine.version(), Instant::now());
                    if snapshots.send(Arc::new(engine.snapshot())).is_err() {
                        return;
                    }
                }
            }
        }
    }
}

/// Lists `missions/*.toml` beside the current mission's folder, sorted.
fn list_missions(current: &Path) -> Result<Vec<PathBuf>, String> {
    let dir = current
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("missions"));
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut missions: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    missions.sort();
    if missions.is_empty() {
        return Err(format!("no mission files in {}", dir.display()));
    }
    Ok(missions)
}

/// Runs the console on `engine` until the operator quits. The terminal is restored on quit,
/// on error and on panic (ratatui's panic hook).
pub fn run_console<D: Driven>(engine: D) -> Result<()> {
    let palette = Palette::from_colorterm(std::env::var("COLORTERM").ok().as_deref());
    let mut engine = engine;
    let first = Arc::new(engine.snapshot());
    let (command_tx, command_rx) = mpsc::channel(COMMAND_QUEUE);
    let (snapshot_tx, snapshot_rx) = watch::channel(Arc::clone(&first));
    let engine_thread = std::thread::Builder::new()
        .name("agv-engine".into())
        .spawn(move || {
            let runtime = tokio::runtime::Builder::new_current_thread()
                .enable_time()
                .build();
            match runtime {
                Ok(rt) => rt.block_on(run_engine(engine, command_rx, snapshot_tx)),
                Err(e) => eprintln!("engine: {e}"),
            }
        })
        .context("starting the engine thread")?;
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_time()
        .build()
        .context("starting the UI runtime")?;
    let mut terminal = ratatui::try_init().context("setting up the terminal")?;
    let app = App::new(first, palette);
    let result = runtime.block_on(ui_loop(&mut terminal, app, command_tx, snapshot_rx));
    ratatui::restore();
    // The command channel closed with the UI loop, so the engine task ends.
    let _ = engine_thread.join();
    result
}

async fn ui_loop(
    terminal: &mut DefaultTerminal,
    mut app: App,
    commands: mpsc::Sender<EngineCommand>,
    mut snapshots: watch::Receiver<Arc<Snapshot>>,
) -> Result<()> {
    let mut keys = EventStream::new();
    let mut dirty = true;
    loop {
        if dirty {
            terminal.draw(|frame| view(&app, frame))?;
            dirty = false;
        }
        let action = tokio::select! {
            event = keys.next() => match event {
                None => return Ok(()),
                Some(Err(e)) => return Err(e.into()),
                Some(Ok(Event::Key(key))) => Key::from_event(key)
                    .and_then(|key| action_for(app.context(), app.snapshot.replay, key)),
                Some(Ok(Event::Resize(_, _))) => {
                    dirty = true;
                    None
                }
                Some(Ok(_)) => None,
            },
            changed = snapshots.changed() => {
                if changed.is_err() {
                    // The engine stopped.
                    return Ok(());
                }
                receive(&mut app, snapshots.borrow_and_update().clone());
                dirty = true;
                None
            }
        };
        let Some(action) = action else { continue };
        let mut pending = vec![action];
        while let Some(action) = pending.pop() {
            for effect in update(&mut app, action) {
                match effect {
                    Effect::Engine(command) => {
                        if commands.try_send(command).is_err() {
                            app.message = Some("busy: key dropped, try again".into());
                        }
                    }
                    Effect::ListMissions => pending.push(Action::MissionsListed(list_missions(
                        &app.snapshot.mission_path,
                    ))),
                }
            }
        }
        dirty = true;
        if app.quit {
            return Ok(());
        }
    }
}
