//! The console's state and its pure `update`: an action in, the new state and the effects the
//! shell must carry out (commands for the engine, listing the mission files) out. Nothing here
//! reads a file, the clock or the terminal, so key sequences are tested as plain functions.

use super::action::{Action, Direction};
use super::engine::EngineCommand;
use super::keymap::Context;
use super::log_view::LogView;
use super::view::Palette;
use crate::console::events::node_name;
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
    /// Fault mode: the id of the node to put the cursor on.
    GotoNode,
}

/// What the console asks before doing: each cannot be undone.
#[derive(Clone, Debug, PartialEq)]
pub enum Question {
    /// Restart the mission (the injected zones and the run so far are lost).
    Restart,
    /// Quit, ending the embedded fleet.
    Quit,
    /// Load this mission, ending the run.
    Load(PathBuf),
    /// Withdraw this robot to its rest station, dropping its remaining work.
    Withdraw(RobotId),
}

impl Question {
    pub fn text(&self, snapshot: &Snapshot) -> String {
        match self {
            Question::Restart => format!(
                "restart {}? the run so far and the injected zones are lost (y/n)",
                snapshot.mission_name
            ),
            Question::Quit => "quit? the embedded fleet stops with the console (y/n)".into(),
            Question::Load(path) => format!(
                "load {}? the current run ends (y/n)",
                path.file_name().map_or_else(
                    || path.display().to_string(),
                    |n| n.to_string_lossy().into()
                )
            ),
            Question::Withdraw(robot) => {
                format!("withdraw {robot} to its rest station, dropping its remaining work? (y/n)")
            }
        }
    }
}

/// The map pane's view: the whole map, or zoomed in on a centre or on a followed robot.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MapViewState {
    /// 0 shows the whole map; each level halves the span shown.
    pub zoom: u8,
    /// The centre shown when zoomed in and not following (map metres).
    pub centre: Option<crate::geometry::Point>,
    pub follow: Option<RobotId>,
}

/// The deepest zoom: 1/64 of the map's span.
pub const MAX_ZOOM: u8 = 6;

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
    /// The event log's filter being typed.
    Filter {
        input: String,
    },
    /// The map pane has the keys (zoom, pan, follow).
    MapView,
    /// The alarm list.
    Alarms,
    /// Asked before doing; `back` is the mode to return to.
    Confirm {
        question: Question,
        back: Box<Mode>,
    },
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
    /// The event log pane: scroll, filter, focus.
    pub log: LogView,
    pub map_view: MapViewState,
    /// Lines the help screen is scrolled down.
    pub help_scroll: u16,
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
            log: LogView::default(),
            map_view: MapViewState::default(),
            help_scroll: 0,
        }
        .with_log()
    }

    fn with_log(mut self) -> Self {
        self.log.refresh(&self.snapshot.events);
        // What the engine said before the first frame (a replay's header) is shown too.
        self.message.clone_from(&self.snapshot.message);
        self
    }

    /// The key table's context for the current mode.
    pub fn context(&self) -> Context {
        if self.help {
            return Context::Help;
        }
        match self.mode {
            Mode::Confirm { .. } => Context::Confirm,
            Mode::Prompt { .. } => Context::Prompt,
            Mode::Filter { .. } => Context::Filter,
            _ if self.log.focused => Context::Log,
            Mode::Live => Context::Live,
            Mode::Fault => Context::Fault,
            Mode::History(_) => Context::History,
            Mode::Picker => Context::Picker,
            Mode::MapView => Context::MapView,
            Mode::Alarms => Context::Alarms,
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
    app.log.refresh(&snapshot.events);
    app.snapshot = snapshot;
}

/// Applies one action; returns what the shell must do.
pub fn update(app: &mut App, action: Action) -> Vec<Effect> {
    let mut effects = Vec::new();
    let engine = |c| vec![Effect::Engine(c)];
    if !matches!(action, Action::MissionsListed(_)) {
        app.message = None;
    }
    if app.snapshot.replay {
        if let Some(what) = live_only(&action) {
            app.say(format!(
                "a replay shows a recorded run: {what} needs a live one (agv console)"
            ));
            return effects;
        }
        if action == Action::Restart {
            // Back to the recording's start: nothing is lost, so nothing is asked.
            return engine(EngineCommand::Restart);
        }
    }
    match action {
        Action::Quit => {
            let embedded_running =
                !app.snapshot.replay && !app.snapshot.attached && !app.snapshot.over;
            if embedded_running {
                ask(app, Question::Quit);
            } else {
                app.quit = true;
            }
        }
        Action::ToggleHelp => {
            app.help = !app.help;
            app.help_scroll = 0;
        }
        Action::HelpScroll(by) => {
            app.help_scroll = app.help_scroll.saturating_add_signed(by);
        }
        Action::Confirm => {
            if let Mode::Confirm { question, back } = std::mem::replace(&mut app.mode, Mode::Live) {
                app.mode = *back;
                match question {
                    Question::Quit => app.quit = true,
                    Question::Restart => effects.push(Effect::Engine(EngineCommand::Restart)),
                    Question::Load(path) => {
                        app.mode = Mode::Live;
                        effects.push(Effect::Engine(EngineCommand::LoadMission(path)));
                    }
                    Question::Withdraw(robot) => {
                        effects.push(Effect::Engine(EngineCommand::WithdrawRobot(robot)))
                    }
                }
            }
        }
        Action::ToggleLogFocus => {
            app.log.focused = !app.log.focused;
            app.log.open = false;
        }
        Action::LogScroll(by) => app.log.scroll(by),
        Action::LogPage(older) => app.log.scroll(if older { LOG_PAGE } else { -LOG_PAGE }),
        Action::LogOldest => app.log.oldest(),
        Action::LogNewest => app.log.newest(),
        Action::LogJump(older) => {
            if !app.log.jump_to_warning(&app.snapshot.events, older) {
                app.say(if older {
                    "no older warning or alarm"
                } else {
                    "no newer warning or alarm"
                });
            }
        }
        Action::LogOpen => {
            app.log.open = !app.log.open && app.log.selected(&app.snapshot.events).is_some();
        }
        Action::AskLogFilter => {
            app.mode = Mode::Filter {
                input: app.log.filter.clone(),
            }
        }
        Action::AcknowledgeAlarms => return engine(EngineCommand::AcknowledgeAlarms),
        Action::OpenAlarms => app.mode = Mode::Alarms,
        Action::ToggleHoldRobot => match app.selected_robot.and_then(|id| app.snapshot.robot(id)) {
            Some(robot) if robot.held => return engine(EngineCommand::ReleaseRobot(robot.id)),
            Some(robot) => return engine(EngineCommand::HoldRobot(robot.id)),
            None => app.say("select a robot first (1-9), then p holds or releases it"),
        },
        Action::AskWithdraw => match app.selected_robot {
            Some(robot) => ask(app, Question::Withdraw(robot)),
            None => app.say("select a robot first (1-9), then w withdraws it"),
        },
        Action::EnterMapView => {
            app.mode = Mode::MapView;
            zoom(app, true);
        }
        Action::Zoom(inward) => zoom(app, inward),
        Action::Pan(direction) => pan(app, direction),
        Action::ResetView => app.map_view = MapViewState::default(),
        Action::ToggleFollow => match (app.map_view.follow, app.selected_robot) {
            (Some(_), _) => app.map_view.follow = None,
            (None, Some(robot)) => {
                app.map_view.follow = Some(robot);
                if app.map_view.zoom == 0 {
                    app.map_view.zoom = 2;
                }
            }
            (None, None) => app.say("select a robot first (1-9), then F follows it"),
        },
        Action::AskGotoNode => {
            app.mode = Mode::Prompt {
                kind: PromptKind::GotoNode,
                input: String::new(),
            }
        }
        Action::ClearZoneAtCursor => {
            let zone = app
                .snapshot
                .zones
                .iter()
                .rev()
                .find(|z| z.injected && z.nodes.contains(&app.cursor));
            match zone {
                Some(zone) => return engine(EngineCommand::ClearZone(zone.name.clone())),
                None => app.say(format!(
                    "no injected zone covers {} (x clears every injected zone)",
                    node_name(&app.snapshot.map, app.cursor)
                )),
            }
        }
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
        Action::Restart => ask(app, Question::Restart),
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
        Action::Back => match &app.mode {
            Mode::Confirm { back, .. } => app.mode = (**back).clone(),
            Mode::Filter { .. } => app.mode = Mode::Live,
            Mode::Prompt {
                kind: PromptKind::SporadicPeriod | PromptKind::GotoNode,
                ..
            } => app.mode = Mode::Fault,
            _ if app.log.focused => {
                if app.log.open {
                    app.log.open = false;
                } else {
                    app.log.focused = false;
                }
            }
            Mode::Live => app.selected_robot = None,
            Mode::MapView => app.mode = Mode::Live,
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
        Action::Type(c) => match &mut app.mode {
            // Bounded: no number the console asks for is longer.
            Mode::Prompt { input, .. } if input.len() < 8 => input.push(c),
            Mode::Filter { input } if input.chars().count() < 60 && !c.is_control() => {
                input.push(c)
            }
            _ => {}
        },
        Action::Erase => {
            if let Mode::Prompt { input, .. } | Mode::Filter { input } = &mut app.mode {
                input.pop();
            }
        }
        Action::Submit => {
            if let Mode::Filter { input } = &app.mode {
                let filter = input.clone();
                app.log.set_filter(&filter, &app.snapshot.events);
                app.log.focused = true;
                app.mode = Mode::Live;
                if app.log.is_empty() {
                    app.say(format!("no event matches {filter:?}"));
                }
                return effects;
            }
            if let Mode::Prompt {
                kind: PromptKind::GotoNode,
                input,
            } = &app.mode
            {
                let map = &app.snapshot.map;
                let found = input
                    .trim_start_matches(['n', 'N'])
                    .parse::<u32>()
                    .ok()
                    .and_then(|id| map.index_of(crate::map::NodeId(id)));
                match found {
                    Some(node) => {
                        app.cursor = node;
                        app.mode = Mode::Fault;
                    }
                    None => app.say(format!(
                        "no node {input:?} on this map: a node id, a whole number as the map labels it"
                    )),
                }
                return effects;
            }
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
                Some(path) => ask(app, Question::Load(path)),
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

/// What a live-only action is called, for the replay's refusal.
fn live_only(action: &Action) -> Option<&'static str> {
    Some(match action {
        Action::EnterFaultMode => "fault injection (f)",
        Action::ForceReplan => "a replan (r)",
        Action::ToggleBreakOnReplan => "break on replan (b)",
        Action::AskStation => "sending a robot to a station (t)",
        Action::ToggleHoldRobot => "holding a robot (p)",
        Action::AskWithdraw => "withdrawing a robot (w)",
        Action::OpenMissionPicker => "loading a mission (m)",
        Action::AcknowledgeAlarms => "acknowledging alarms (a)",
        _ => return None,
    })
}

/// Events a page of the log moves.
const LOG_PAGE: isize = 10;

fn ask(app: &mut App, question: Question) {
    let back = Box::new(std::mem::replace(&mut app.mode, Mode::Live));
    app.mode = Mode::Confirm { question, back };
}

/// Zooms the map in or out one level, about the centre shown.
fn zoom(app: &mut App, inward: bool) {
    if inward {
        if app.map_view.zoom >= MAX_ZOOM {
            app.message = Some("zoomed in as far as it goes".into());
            return;
        }
        if app.map_view.zoom == 0 && app.map_view.centre.is_none() {
            app.map_view.centre = Some(view_centre(app));
        }
        app.map_view.zoom += 1;
    } else {
        app.map_view.zoom = app.map_view.zoom.saturating_sub(1);
    }
}

/// Where the view is centred: the followed robot, the centre chosen, or the map's middle.
pub fn view_centre(app: &App) -> crate::geometry::Point {
    if let Some(robot) = app.map_view.follow.and_then(|id| app.snapshot.robot(id)) {
        return robot.pose.position();
    }
    app.map_view.centre.unwrap_or_else(|| {
        let (lo, hi) = app.snapshot.map.bounds();
        crate::geometry::Point::new((lo.x_m + hi.x_m) / 2.0, (lo.y_m + hi.y_m) / 2.0)
    })
}

/// Pans a quarter of the span shown; panning stops following.
fn pan(app: &mut App, direction: Direction) {
    let centre = view_centre(app);
    let (lo, hi) = app.snapshot.map.bounds();
    let scale = f64::from(1u32 << app.map_view.zoom);
    let (dx, dy) = (
        (hi.x_m - lo.x_m) / scale / 4.0,
        (hi.y_m - lo.y_m) / scale / 4.0,
    );
    // Map Y grows downwards on the screen (thesis Fig. 3.5).
    let (x, y) = match direction {
        Direction::Left => (centre.x_m - dx, centre.y_m),
        Direction::Right => (centre.x_m + dx, centre.y_m),
        Direction::Up => (centre.x_m, centre.y_m - dy),
        Direction::Down => (centre.x_m, centre.y_m + dy),
    };
    app.map_view.follow = None;
    app.map_view.centre = Some(crate::geometry::Point::new(
        x.clamp(lo.x_m, hi.x_m),
        y.clamp(lo.y_m, hi.y_m),
    ));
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
                "{input:?} is not a period: a period above 0 s (0.1 or more), in seconds"
            )),
        },
        PromptKind::Station(robot) => match input.parse::<u32>() {
            Ok(station) => Ok(EngineCommand::SendToStation { robot, station }),
            Err(_) => Err(format!(
                "{input:?} is not a station number: a whole number such as 4 (for S4)"
            )),
        },
        PromptKind::GotoNode => Err("a node id".into()),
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
