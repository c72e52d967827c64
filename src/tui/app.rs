//! The console's state and its pure `update`: an action in, the new state and the effects the
//! shell must carry out (commands for the engine, listing the mission files) out. Nothing here
//! reads a file, the clock or the terminal, so key sequences are tested as plain functions.

use super::action::{Action, Direction};
use super::engine::EngineCommand;
use super::keymap::Context;
use super::view::Palette;
use crate::console::snapshot::{Snapshot, Speed};
use crate::map::{Map, NodeIdx};
use crate::mission::RobotId;
use std::collections::BTreeSet;
use std::path::PathBuf;
use std::sync::Arc;

/// What a prompt is asking for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PromptKind {
    /// The period of a sporadic zone over the fault selection, seconds.
    SporadicPeriod,
    /// A station number for this robot to visit.
    Station(RobotId),
}

#[derive(Clone, Debug, PartialEq)]
pub enum Mode {
    Live,
    Fault,
    Prompt {
        kind: PromptKind,
        input: String,
    },
    /// Showing the replan at this index of the snapshot's history.
    History(usize),
    Picker,
}

/// Something only the shell can do.
#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    Engine(EngineCommand),
    /// List `missions/*.toml` for the picker and answer with `Action::MissionsListed`.
    ListMissions,
}

pub struct App {
    pub snapshot: Arc<Snapshot>,
    pub mode: Mode,
    pub help: bool,
    pub show_ids: bool,
    /// Small screens: the events pane instead of the compact robot list.
    pub show_events: bool,
    pub palette: Palette,
    /// The speed the operator asked for (the engine's is in the snapshot).
    pub speed: Speed,
    pub break_on_replan: bool,
    /// Fault mode's cursor and the nodes chosen for the zone.
    pub cursor: NodeIdx,
    pub selection: BTreeSet<NodeIdx>,
    pub selected_robot: Option<RobotId>,
    /// The picker's entries (or why there are none) and its highlighted row.
    pub missions: Result<Vec<PathBuf>, String>,
    pub picker_index: usize,
    /// A message for the operator: the answer to the last thing that could not be done.
    pub message: Option<String>,
    pub quit: bool,
}

impl App {
    pub fn new(snapshot: Arc<Snapshot>, palette: Palette) -> Self {
        Self {
            speed: snapshot.speed,
            break_on_replan: snapshot.break_on_replan,
            cursor: NodeIdx(0),
            snapshot,
            mode: Mode::Live,
            help: false,
            show_ids: true,
            show_events: false,
            palette,
            selection: BTreeSet::new(),
            selected_robot: None,
            missions: Ok(Vec::new()),
            picker_index: 0,
            message: None,
            quit: false,
        }
    }

    /// The key table's context for the current mode.
    pub fn context(&self) -> Context {
        if self.help {
            return Context::Help;
        }
        match self.mode {
            Mode::Live => Context::Live,
            Mode::Fault => Context::Fault,
            Mode::Prompt { .. } => Context::Prompt,
            Mode::History(_) => Context::History,
            Mode::Picker => Context::Picker,
        }
    }

    fn say(&mut self, text: impl Into<String>) {
        self.message = Some(text.into());
    }
}

/// Takes a snapshot the engine published.
pub fn receive(app: &mut App, snapshot: Arc<Snapshot>) {
    // A new mission, or the same one restarted, has other nodes and robots: nothing chosen on
    // the old run holds.
    if snapshot.mission_path != app.snapshot.mission_path || snapshot.t_s < app.snapshot.t_s {
        app.selection.clear();
        app.selected_robot = None;
        if matches!(app.mode, Mode::History(_) | Mode::Fault) {
            app.mode = Mode::Live;
        }
    }
    if let Mode::History(i) = app.mode {
        if i >= snapshot.history.len() {
            app.mode = Mode::Live;
        }
    }
    if snapshot.message.is_some() && snapshot.message != app.snapshot.message {
        app.message.clone_from(&snapshot.message);
    }
    app.snapshot = snapshot;
}

/// Applies one action; returns what the shell must do.
pub fn update(app: &mut App, action: Action) -> Vec<Effect> {
    let mut effects = Vec::new();
    let engine = |c| vec![Effect::Engine(c)];
    if !matches!(action, Action::MissionsListed(_)) {
        app.message = None;
    }
    match action {
        Action::Quit => app.quit = true,
        Action::ToggleHelp => app.help = !app.help,
        Action::ToggleNodeIds => app.show_ids = !app.show_ids,
        Action::ToggleEvents => app.show_events = !app.show_events,
        Action::TogglePause => return engine(EngineCommand::TogglePause),
        Action::StepCycle => return engine(EngineCommand::StepCycle),
        Action::StepToNextPlanStep => return engine(EngineCommand::StepToNextPlanStep),
        Action::Faster | Action::Slower => {
            app.speed = if action == Action::Faster {
                app.speed.faster()
            } else {
                app.speed.slower()
            };
            return engine(EngineCommand::SetSpeed(app.speed));
        }
        Action::Restart => return engine(EngineCommand::Restart),
        Action::ForceReplan => return engine(EngineCommand::ForceReplan),
        Action::ToggleBreakOnReplan => {
            app.break_on_replan = !app.break_on_replan;
            return engine(EngineCommand::SetBreakOnReplan(app.break_on_replan));
        }
        Action::EnterFaultMode => {
            app.mode = Mode::Fault;
            app.cursor = start_cursor(&app.snapshot);
        }
        Action::MoveCursor(direction) => {
            if let Some(next) = nearest_in_direction(&app.snapshot.map, app.cursor, direction) {
                app.cursor = next;
            }
        }
        Action::ToggleNodeSelection => {
            if !app.selection.remove(&app.cursor) {
                app.selection.insert(app.cursor);
            }
        }
        Action::InjectPersistentZone => {
            if app.selection.is_empty() {
                app.say("no node selected: space adds the node under the cursor");
            } else {
                let nodes = std::mem::take(&mut app.selection).into_iter().collect();
                app.mode = Mode::Live;
                effects.push(Effect::Engine(EngineCommand::InjectZone {
                    nodes,
                    period_s: None,
                }));
            }
        }
        Action::AskSporadicPeriod => {
            if app.selection.is_empty() {
                app.say("no node selected: space adds the node under the cursor");
            } else {
                app.mode = Mode::Prompt {
                    kind: PromptKind::SporadicPeriod,
                    input: String::new(),
                };
            }
        }
        Action::ClearInjectedZones => return engine(EngineCommand::ClearInjectedZones),
        Action::Back => match app.mode {
            Mode::Live => app.selected_robot = None,
            Mode::Prompt {
                kind: PromptKind::SporadicPeriod,
                ..
            } => app.mode = Mode::Fault,
            _ => {
                app.mode = Mode::Live;
                app.selection.clear();
            }
        },
        Action::HistoryBack => {
            let len = app.snapshot.history.len();
            match app.mode {
                _ if len == 0 => app.say("no replan yet"),
                Mode::History(i) => app.mode = Mode::History(i.saturating_sub(1)),
                _ => app.mode = Mode::History(len - 1),
            }
        }
        Action::HistoryForward => {
            if let Mode::History(i) = app.mode {
                let last = app.snapshot.history.len().saturating_sub(1);
                app.mode = Mode::History((i + 1).min(last));
            }
        }
        Action::SelectRobot(n) => {
            let id = RobotId(n);
            if app.snapshot.robot(id).is_some() {
                app.selected_robot = Some(id);
            } else {
                app.say(format!("no robot R{n} in this mission"));
            }
        }
        Action::AskStation => match app.selected_robot {
            Some(robot) => {
                app.mode = Mode::Prompt {
                    kind: PromptKind::Station(robot),
                    input: String::new(),
                }
            }
            None => app.say("select a robot first (1-9)"),
        },
        Action::Type(c) => {
            if let Mode::Prompt { input, .. } = &mut app.mode {
                // Bounded: no number the console asks for is longer.
                if input.len() < 8 {
                    input.push(c);
                }
            }
        }
        Action::Erase => {
            if let Mode::Prompt { input, .. } = &mut app.mode {
                input.pop();
            }
        }
        Action::Submit => {
            if let Mode::Prompt { kind, input } = app.mode.clone() {
                match submit(kind, &input) {
                    Ok(EngineCommand::InjectZone { period_s, .. }) => {
                        let nodes = std::mem::take(&mut app.selection).into_iter().collect();
                        effects.push(Effect::Engine(EngineCommand::InjectZone {
                            nodes,
                            period_s,
                        }));
                        app.mode = Mode::Live;
                    }
                    Ok(command) => {
                        effects.push(Effect::Engine(command));
                        app.mode = Mode::Live;
                    }
                    Err(why) => app.say(why),
                }
            }
        }
        Action::OpenMissionPicker => {
            app.mode = Mode::Picker;
            app.picker_index = 0;
            app.missions = Ok(Vec::new());
            effects.push(Effect::ListMissions);
        }
        Action::MissionsListed(missions) => {
            app.picker_index = match &missions {
                Ok(list) => list
                    .iter()
                    .position(|p| p.file_name() == app.snapshot.mission_path.file_name())
                    .unwrap_or(0),
                Err(_) => 0,
            };
            app.missions = missions;
        }
        Action::PickerUp => app.picker_index = app.picker_index.saturating_sub(1),
        Action::PickerDown => {
            let len = app.missions.as_ref().map_or(0, Vec::len);
            app.picker_index = (app.picker_index + 1).min(len.saturating_sub(1));
        }
        Action::PickerChoose => {
            let chosen = app
                .missions
                .as_ref()
                .ok()
                .and_then(|list| list.get(app.picker_index))
                .cloned();
            match chosen {
                Some(path) => {
                    app.mode = Mode::Live;
                    effects.push(Effect::Engine(EngineCommand::LoadMission(path)));
                }
                None => app.say("no mission to load"),
            }
        }
        Action::ScrubBack | Action::ScrubForward => {
            if app.snapshot.replay {
                let by_s = if action == Action::ScrubBack {
                    -super::replay::SCRUB_S
                } else {
                    super::replay::SCRUB_S
                };
                return engine(EngineCommand::Scrub { by_s });
            }
            app.say("time scrubbing works in a replay (agv replay FILE.jsonl)");
        }
    }
    effects
}

/// The command a prompt's text asks for, or why it cannot be.
fn submit(kind: PromptKind, input: &str) -> Result<EngineCommand, String> {
    match kind {
        PromptKind::SporadicPeriod => match input.parse::<f64>() {
            // The nodes are the fault mode's selection, filled in by the caller.
            Ok(period_s) if period_s.is_finite() && period_s >= 0.1 => {
                Ok(EngineCommand::InjectZone {
                    nodes: Vec::new(),
                    period_s: Some(period_s),
                })
            }
            _ => Err(format!(
                "a period is a number of seconds, 0.1 or more, not {input:?}"
            )),
        },
        PromptKind::Station(robot) => match input.parse::<u32>() {
            Ok(station) => Ok(EngineCommand::SendToStation { robot, station }),
            Err(_) => Err(format!("a station is a whole number, not {input:?}")),
        },
    }
}

/// Fault mode starts on the next node of the first robot's path (where a zone is most
/// telling), or the first node of the map.
fn start_cursor(snapshot: &Snapshot) -> NodeIdx {
    snapshot
        .robots
        .first()
        .and_then(|r| r.path.get(1).or(r.path.first()))
        .copied()
        .unwrap_or(NodeIdx(0))
}

/// The nearest node to `from` within 45 degrees of `direction` on the screen.
pub fn nearest_in_direction(map: &Map, from: NodeIdx, direction: Direction) -> Option<NodeIdx> {
    let origin = map.position(from);
    (0..map.node_count() as u32)
        .map(NodeIdx)
        .filter(|&n| n != from)
        .filter_map(|n| {
            let p = map.position(n);
            let (dx, dy) = (p.x_m - origin.x_m, p.y_m - origin.y_m);
            // Map Y grows downwards on the screen (thesis Fig. 3.5).
            let (along, across) = match direction {
                Direction::Right => (dx, dy),
                Direction::Left => (-dx, dy),
                Direction::Down => (dy, dx),
                Direction::Up => (-dy, dx),
            };
            (along > 1e-9 && across.abs() <= along).then(|| (dx.hypot(dy), n))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
        .map(|(_, n)| n)
}
