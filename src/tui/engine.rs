//! The console's engine: the simulated floor (`sim::World`, with the Central Control Module
//! inside) and everything the console keeps about the run besides it: the operator's commands,
//! the supervisor event log and the replan history. The engine is driven tick by tick; the
//! wall clock only decides how many ticks to run (see `run_engine` in `tui::shell`), so a run
//! with the same seed and the same commands at the same simulated times is the same run.

use crate::central::OperatorError;
use crate::central::{CentralEvent, ReplanCause};
use crate::console::alarms::{self, Alarm, AlarmKind, Alarms};
use crate::console::events::{cause_text, describe, node_name, severity};
use crate::console::log::{EventLog, Severity};
use crate::console::snapshot::{
    planned_paths, EventLine, Module, PlannedPath, ReplanRecord, RobotSnapshot, RobotStatus,
    Snapshot, Speed, ZoneSnapshot,
};
use crate::console::MAX_HISTORY;
use crate::control::LinkMode;
use crate::map::{Map, NodeIdx, StationId};
use crate::mission::{load_mission, Mission, RobotId};
use crate::sim::{load_faults, Activity, FaultSet, FaultZone, World, WorldConfig, ZoneArea};
use crate::sim::{ZoneKind, CONTROL_PERIOD_MS, TICK_MS};
use anyhow::{Context, Result};
use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// `s` (run to the next plan step) gives up after this much simulated time.
const STEP_SEARCH_LIMIT_S: f64 = 120.0;
/// Ticks per control cycle (80 ms / 10 ms).
const TICKS_PER_CYCLE: u64 = CONTROL_PERIOD_MS / TICK_MS;

/// What the console starts with.
#[derive(Clone, Debug)]
pub struct Setup {
    pub mission: PathBuf,
    /// Replaces the mission's fault file.
    pub faults: Option<PathBuf>,
    pub seed: u64,
    pub speed: Speed,
    pub paused: bool,
}

/// What one tick did, as far as stepping and breaking care.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TickReport {
    /// The supervision replanned (not the mission's first plan, not an operator's replan).
    pub replanned: bool,
    pub step_done: bool,
    pub central_cycle: bool,
}

/// What the UI asks of the engine.
#[derive(Clone, Debug, PartialEq)]
pub enum EngineCommand {
    TogglePause,
    /// One control cycle (80 ms), then paused.
    StepCycle,
    /// Run until some robot completes a plan step, then paused.
    StepToNextPlanStep,
    SetSpeed(Speed),
    /// A persistent zone over these nodes, or a sporadic one switching every `period_s`.
    InjectZone {
        nodes: Vec<NodeIdx>,
        period_s: Option<f64>,
    },
    ClearInjectedZones,
    /// Clears one injected zone, by name (`Z1`).
    ClearZone(String),
    ForceReplan,
    SetBreakOnReplan(bool),
    SendToStation {
        robot: RobotId,
        station: u32,
    },
    /// Hold the robot at its node, the others planned around it (`Central::hold`).
    HoldRobot(RobotId),
    ReleaseRobot(RobotId),
    /// Send the robot to its rest station, its remaining work dropped (`Central::withdraw`).
    WithdrawRobot(RobotId),
    /// Acknowledge every alarm raised so far.
    AcknowledgeAlarms,
    /// Load this mission (with its own fault file) and start it over.
    LoadMission(PathBuf),
    Restart,
    /// Move the time shown by this much (replays only).
    Scrub {
        by_s: f64,
    },
}

/// One loaded mission and what it needs to start over.
struct Loaded {
    mission: Mission,
    map: Arc<Map>,
    faults: Option<FaultSet>,
    faults_path: Option<PathBuf>,
}

fn load(mission_path: &Path, faults_override: Option<&Path>) -> Result<Loaded> {
    let (mission, map) = load_mission(mission_path, None)?;
    let faults_path = faults_override
        .map(Path::to_path_buf)
        .or_else(|| mission.faults_path.clone());
    let faults = match &faults_path {
        Some(path) => Some(load_faults(path, &map)?),
        None => None,
    };
    Ok(Loaded {
        mission,
        map: Arc::new(map),
        faults,
        faults_path,
    })
}

pub struct Engine {
    loaded: Loaded,
    world: World,
    seed: u64,
    paused: bool,
    speed: Speed,
    break_on_replan: bool,
    /// Replans are timed on the wall clock (off in tests, so snapshots are reproducible).
    time_replans: bool,
    events: EventLog,
    alarms: Alarms,
    history: VecDeque<Arc<ReplanRecord>>,
    replans: u32,
    /// Each robot's path as of the last control cycle (the "before" of the next replan).
    paths_before: Vec<PlannedPath>,
    /// Numbers of operator replans recorded already, whose events are still to come.
    operator_replans: VecDeque<u32>,
    collisions: u64,
    injected: u32,
    message: Option<String>,
    /// Bumped on every change, so the shell publishes only new snapshots.
    version: u64,
    alarms_cache: Option<Arc<Vec<Alarm>>>,
    history_cache: Option<Arc<Vec<Arc<ReplanRecord>>>>,
}

impl Engine {
    pub fn new(setup: &Setup) -> Result<Self> {
        let loaded = load(&setup.mission, setup.faults.as_deref())?;
        let mut engine = Self::with_loaded(loaded, setup.seed)?;
        engine.speed = setup.speed;
        engine.paused = setup.paused;
        Ok(engine)
    }

    fn with_loaded(loaded: Loaded, seed: u64) -> Result<Self> {
        let world = new_world(&loaded, seed)?;
        let paths_before = planned_paths(world.central());
        Ok(Self {
            loaded,
            world,
            seed,
            paused: false,
            speed: Speed::Factor(1.0),
            break_on_replan: false,
            time_replans: true,
            events: EventLog::new(),
            alarms: Alarms::new(),
            history: VecDeque::new(),
            replans: 0,
            paths_before,
            operator_replans: VecDeque::new(),
            collisions: 0,
            injected: 0,
            message: None,
            version: 0,
            alarms_cache: None,
            history_cache: None,
        })
    }

    /// Leaves the wall clock out of event texts (for reproducible tests).
    pub fn without_wall_clock(mut self) -> Self {
        self.time_replans = false;
        self
    }

    pub fn world(&self) -> &World {
        &self.world
    }

    /// Stops a robot's drives on the simulated floor for good (a fault drill, and the tests'
    /// way to make a robot stuck).
    pub fn break_down(&mut self, robot: RobotId) -> Result<(), crate::sim::UnknownRobot> {
        self.version += 1;
        self.world.floor_mut().break_down(robot)
    }

    pub fn time_s(&self) -> f64 {
        self.world.time_s()
    }

    pub fn speed(&self) -> Speed {
        self.speed
    }

    pub fn version(&self) -> u64 {
        self.version
    }

    /// Ticks run while this holds; the shell paces them.
    pub fn running(&self) -> bool {
        !self.paused && !self.world.is_over()
    }

    /// One 10 ms tick of the floor, with its events logged and its replans recorded.
    pub fn tick(&mut self) -> TickReport {
        let started = self.time_replans.then(Instant::now);
        let outcome = self.world.tick();
        let elapsed_us = started.map(|s| s.elapsed().as_micros());
        self.version += 1;
        self.collisions += outcome.new_contacts.len() as u64;
        let t_s = outcome.t_s;
        for &(a, b) in &outcome.new_contacts {
            let ids: Vec<RobotId> = self.world.poses().map(|(id, _)| id).collect();
            let id = |i: usize| ids.get(i).copied().unwrap_or(RobotId(0));
            self.raise(t_s, alarms::of_contact(id(a), id(b)));
        }
        for &(robot, zone) in &outcome.zone_entries {
            let name = self.zone_name(zone);
            self.log(t_s, Module::Sim, format!("{robot} entered zone {name}"));
        }
        for &(robot, zone) in &outcome.zone_exits {
            let name = self.zone_name(zone);
            self.log(t_s, Module::Sim, format!("{robot} left zone {name}"));
        }
        let (replanned, step_done) =
            self.observe(t_s, &outcome.events, elapsed_us, outcome.central_cycle);
        if replanned && self.break_on_replan {
            self.paused = true;
            self.message = Some(format!(
                "paused on replan #{} (break on replan; [ to inspect)",
                self.replans
            ));
        }
        if self.world.is_over() && !self.paused {
            self.paused = true;
            let why = run_over_in_words(&self.world);
            self.log(t_s, Module::Mission, format!("run over: {why}"));
            let summary = self.world.summary();
            for raised in alarms::of_outcome(self.world.central().map(), &summary) {
                self.raise(t_s, raised);
            }
        }
        TickReport {
            replanned,
            step_done,
            central_cycle: outcome.central_cycle,
        }
    }

    /// Logs the central's events and records its replans; returns whether the supervision
    /// replanned and whether a step was done. After a control cycle, the paths now are the
    /// "before" of the next replan.
    fn observe(
        &mut self,
        t_s: f64,
        events: &[CentralEvent],
        elapsed_us: Option<u128>,
        central_cycle: bool,
    ) -> (bool, bool) {
        let mut replanned = false;
        let mut step_done = false;
        let mut after = None;
        for event in events {
            match event {
                CentralEvent::Replanned { cause, .. } => {
                    let number = if *cause == ReplanCause::Operator {
                        self.operator_replans.pop_front()
                    } else if *cause == ReplanCause::Initial {
                        None
                    } else {
                        replanned = true;
                        let after = after
                            .get_or_insert_with(|| planned_paths(self.world.central()))
                            .clone();
                        Some(self.record_replan(t_s, cause, after))
                    };
                    let (module, why) = cause_text(self.world.central().map(), cause);
                    let mut text = describe(self.world.central().map(), event);
                    if number.is_none() {
                        text = format!("{why}: {text}");
                    }
                    if let Some(n) = number {
                        text = format!("replan #{n} ({why}): {text}");
                        if let (Some(us), false) = (elapsed_us, *cause == ReplanCause::Operator) {
                            text.push_str(&format!(", {us} us"));
                        }
                        if let Some(record) = self.history.iter().rev().find(|r| r.number == n) {
                            if !record.changed.is_empty() {
                                let changed: Vec<String> =
                                    record.changed.iter().map(|r| format!("{r}")).collect();
                                text.push_str(&format!("; changed {}", changed.join(", ")));
                            }
                        }
                    }
                    self.log_line(EventLine::new(t_s, module, text).with_severity(severity(event)));
                }
                CentralEvent::StepDone { .. } => step_done = true,
                _ => {
                    let raised = alarms::of_event(self.world.central(), event);
                    // The watchdog's alarm is told once, as the alarm.
                    if !matches!(event, CentralEvent::Alarm { .. }) {
                        let (module, text) =
                            crate::console::events::event_in_words(self.world.central(), event);
                        self.log_line(
                            EventLine::new(t_s, module, text).with_severity(severity(event)),
                        );
                    }
                    if let Some(raised) = raised {
                        self.raise(t_s, raised);
                    }
                }
            }
        }
        if central_cycle {
            self.paths_before = after.unwrap_or_else(|| planned_paths(self.world.central()));
        }
        (replanned, step_done)
    }

    /// Logs at once what an operator's command made the central do.
    fn observe_now(&mut self) {
        let t_s = self.world.time_s();
        let events = self.world.take_central_events();
        self.observe(t_s, &events, None, false);
    }

    fn raise(&mut self, t_s: f64, raised: alarms::Raised) {
        let module = alarm_module(raised.kind);
        let alarm = self.alarms.raise(t_s, raised);
        let text = format!("ALARM #{} {}", alarm.number, alarm.text);
        self.alarms_cache = None;
        self.log_line(EventLine::new(t_s, module, text).with_severity(Severity::Alarm));
    }

    /// Runs `ticks` ticks, or fewer if the run pauses itself (break on replan, end of run).
    pub fn advance(&mut self, ticks: u64) {
        for _ in 0..ticks {
            if !self.running() {
                break;
            }
            self.tick();
        }
    }

    /// Runs, paused or not, until simulated time `t_s` (for tests and replays of a scenario).
    pub fn run_until(&mut self, t_s: f64) {
        while self.world.time_s() < t_s - 1e-9 && !self.world.is_over() {
            self.tick();
        }
    }

    fn zone_name(&self, zone: usize) -> String {
        self.world
            .fault_set()
            .and_then(|f| f.zones.get(zone))
            .map_or_else(|| format!("#{zone}"), |z| z.name.clone())
    }

    fn log(&mut self, t_s: f64, module: Module, text: String) {
        self.log_line(EventLine::new(t_s, module, text));
    }

    fn log_line(&mut self, event: EventLine) {
        self.events.push(event);
        self.version += 1;
    }

    fn record_replan(&mut self, t_s: f64, cause: &ReplanCause, after: Vec<PlannedPath>) -> u32 {
        self.replans += 1;
        let record = ReplanRecord::of(
            self.world.central(),
            self.replans,
            t_s,
            cause,
            self.paths_before.clone(),
            after,
            self.world.poses().collect(),
        );
        if self.history.len() >= MAX_HISTORY {
            self.history.pop_front();
        }
        self.history.push_back(Arc::new(record));
        self.history_cache = None;
        self.replans
    }

    /// Carries out one command between ticks.
    pub fn apply(&mut self, command: EngineCommand) {
        self.version += 1;
        self.message = None;
        let t_s = self.world.time_s();
        match command {
            EngineCommand::TogglePause => {
                if self.world.is_over() {
                    self.message = Some("the run is over: R restarts it".into());
                } else {
                    self.paused = !self.paused;
                }
            }
            EngineCommand::StepCycle => {
                self.paused = true;
                // Up to and including the next tick on which the central runs its cycle.
                for _ in 0..TICKS_PER_CYCLE {
                    if self.world.is_over() || self.tick().central_cycle {
                        break;
                    }
                }
            }
            EngineCommand::StepToNextPlanStep => {
                self.paused = true;
                let limit_s = t_s + STEP_SEARCH_LIMIT_S;
                loop {
                    if self.world.is_over() || self.world.time_s() >= limit_s {
                        self.message = Some("no robot completed a step".into());
                        break;
                    }
                    if self.tick().step_done {
                        break;
                    }
                }
            }
            EngineCommand::SetSpeed(speed) => self.speed = speed,
            EngineCommand::Scrub { .. } => {
                self.message =
                    Some("time scrubbing works in a replay (agv replay FILE.jsonl)".into());
            }
            EngineCommand::InjectZone { nodes, period_s } => self.inject(nodes, period_s),
            EngineCommand::ClearInjectedZones => {
                let removed = self.world.clear_injected_zones();
                let text = match removed {
                    0 => "no injected zone to clear".to_string(),
                    n => format!("cleared {n} injected zone(s)"),
                };
                self.log(t_s, Module::Operator, text);
            }
            EngineCommand::ClearZone(name) => {
                if self.world.clear_injected_zone(&name) {
                    self.log(
                        t_s,
                        Module::Operator,
                        format!("cleared injected zone {name}"),
                    );
                } else {
                    self.message = Some(format!("no injected zone {name} to clear"));
                }
            }
            EngineCommand::ForceReplan => self.operator_request("replan now".into(), |central| {
                central.force_replan(t_s).map_err(OperatorError::from)
            }),
            EngineCommand::HoldRobot(robot) => {
                let at = self.node_of(robot);
                self.operator_request(format!("{robot} held at {at}"), |central| {
                    central.hold(robot, t_s)
                })
            }
            EngineCommand::ReleaseRobot(robot) => self
                .operator_request(format!("{robot} released"), |central| {
                    central.release(robot, t_s)
                }),
            EngineCommand::WithdrawRobot(robot) => self
                .operator_request(format!("{robot} withdrawn to its rest station"), |c| {
                    c.withdraw(robot, t_s)
                }),
            EngineCommand::AcknowledgeAlarms => match self.alarms.acknowledge_all(t_s) {
                0 => self.message = Some("no alarm to acknowledge".into()),
                n => {
                    self.alarms_cache = None;
                    self.log(t_s, Module::Operator, format!("acknowledged {n} alarm(s)"));
                }
            },
            EngineCommand::SetBreakOnReplan(on) => self.break_on_replan = on,
            EngineCommand::SendToStation { robot, station } => self.send(robot, station),
            EngineCommand::LoadMission(path) => match load(&path, None) {
                Ok(loaded) => self.start_over(loaded),
                Err(e) => {
                    let text = format!("could not load {}: {e:#}", path.display());
                    self.message = Some(text.clone());
                    self.log(t_s, Module::Operator, text);
                }
            },
            EngineCommand::Restart => match load(
                &self.loaded.mission.source.clone(),
                self.loaded.faults_path.clone().as_deref(),
            ) {
                Ok(loaded) => self.start_over(loaded),
                Err(e) => self.message = Some(format!("could not restart: {e:#}")),
            },
        }
    }

    /// An operator's request of the central, told as an event with the operator as its
    /// cause (`what`), then its replan recorded and logged; a refusal is said and logged too.
    fn operator_request(
        &mut self,
        what: String,
        request: impl FnOnce(&mut crate::central::Central) -> Result<(), OperatorError>,
    ) {
        let t_s = self.world.time_s();
        self.paths_before = planned_paths(self.world.central());
        match request(self.world.central_mut()) {
            Ok(()) => {
                self.log(t_s, Module::Operator, format!("operator: {what}"));
                self.after_operator_replan(t_s);
                self.observe_now();
            }
            Err(e) => {
                let text = format!("operator: {what} refused: {e}");
                self.message = Some(text.clone());
                self.log_line(
                    EventLine::new(t_s, Module::Operator, text).with_severity(Severity::Warning),
                );
                // A failed replan's event says why too.
                self.observe_now();
            }
        }
    }

    /// Where the central places `robot`, as the operator reads it.
    fn node_of(&self, robot: RobotId) -> String {
        let central = self.world.central();
        central
            .robots()
            .iter()
            .find(|t| t.id == robot)
            .map_or_else(|| "?".into(), |t| node_name(central.map(), t.node))
    }

    fn after_operator_replan(&mut self, t_s: f64) {
        let after = planned_paths(self.world.central());
        let n = self.record_replan(t_s, &ReplanCause::Operator, after.clone());
        self.operator_replans.push_back(n);
        self.paths_before = after;
    }

    fn inject(&mut self, nodes: Vec<NodeIdx>, period_s: Option<f64>) {
        let t_s = self.world.time_s();
        if nodes.is_empty() {
            self.message = Some("select nodes first (space adds the node under the cursor)".into());
            return;
        }
        if let Some(p) = period_s {
            if !(p.is_finite() && p > 0.0) {
                self.message = Some(format!("a period must be more than 0 s, not {p}"));
                return;
            }
        }
        self.injected += 1;
        let name = format!("Z{}", self.injected);
        let (kind, activity) = match period_s {
            None => (ZoneKind::Persistent, Activity::Always),
            Some(period_s) => (
                ZoneKind::Sporadic,
                Activity::Periodic {
                    start_s: t_s,
                    period_s,
                },
            ),
        };
        let map = self.world.central().map();
        let ids: Vec<String> = nodes.iter().map(|n| format!("n{}", map.id(*n))).collect();
        let what = match period_s {
            None => "persistent".to_string(),
            Some(p) => format!("sporadic, {p} s on / {p} s off"),
        };
        let text = format!("injected zone {name} = {{{}}} ({what})", ids.join(", "));
        self.world.inject_zone(FaultZone {
            name,
            kind,
            area: ZoneArea::Nodes(nodes),
            activity,
        });
        self.log(t_s, Module::Operator, text);
    }

    fn send(&mut self, robot: RobotId, station: u32) {
        let t_s = self.world.time_s();
        let map = self.world.central().map();
        let Some(node) = map.station_node(StationId(station)) else {
            let known: Vec<String> = map.stations().keys().map(|s| format!("S{}", s.0)).collect();
            self.message = Some(format!(
                "no station S{station} on this map (stations: {})",
                known.join(", ")
            ));
            return;
        };
        self.operator_request(format!("{robot} sent to S{station}"), |central| {
            central.send_to_station(robot, node, t_s)
        });
    }

    fn start_over(&mut self, loaded: Loaded) {
        match Self::with_loaded(loaded, self.seed) {
            Ok(mut fresh) => {
                fresh.speed = self.speed;
                fresh.paused = self.paused;
                fresh.break_on_replan = self.break_on_replan;
                fresh.time_replans = self.time_replans;
                fresh.version = self.version + 1;
                let name = fresh.loaded.mission.name.clone();
                fresh.log(0.0, Module::Operator, format!("started {name}"));
                *self = fresh;
            }
            Err(e) => self.message = Some(format!("could not start: {e:#}")),
        }
    }

    /// What the console draws now.
    pub fn snapshot(&mut self) -> Snapshot {
        let central = self.world.central();
        let map = central.map();
        let views: Vec<_> = self.world.robot_views().collect();
        let robots = (0..central.robots().len())
            .filter_map(|i| RobotSnapshot::as_the_central_sees_it(central, i))
            .map(|mut robot| {
                // The simulator knows the robot's side too: its body, wheels and link.
                if let Some(view) = views.iter().find(|v| v.id == robot.id) {
                    robot.motion = view.motion;
                    robot.wheel_left_mps = view.wheels.left_mps;
                    robot.wheel_right_mps = view.wheels.right_mps;
                    robot.pose = view.pose;
                    if let LinkMode::Offline { since_s } = view.link {
                        robot.offline_since_s = Some(since_s);
                        if robot.status == RobotStatus::Online {
                            robot.status = RobotStatus::Offline;
                        }
                    }
                }
                robot
            })
            .collect();
        let node_states = central.communication().node_states(map);
        let locked = central.locked_nodes().to_vec();
        let file_zones = self.world.file_zone_count();
        let zone_list: Vec<FaultZone> = self
            .world
            .fault_set()
            .map(|f| f.zones.clone())
            .unwrap_or_default();
        let map = Arc::clone(&self.loaded.map);
        let zones = zone_list
            .into_iter()
            .enumerate()
            .map(|(z, zone)| ZoneSnapshot {
                nodes: match &zone.area {
                    ZoneArea::Nodes(nodes) => nodes.clone(),
                    // A polygon zone is drawn by the nodes inside it.
                    ZoneArea::Polygon(_) => Vec::new(),
                },
                name: zone.name,
                kind: zone.kind,
                active: self.world.zone_active(z),
                injected: z >= file_zones,
            })
            .collect();
        let events = self.events.clone();
        let alarms = self
            .alarms_cache
            .get_or_insert_with(|| Arc::new(self.alarms.list().to_vec()))
            .clone();
        let history = self
            .history_cache
            .get_or_insert_with(|| Arc::new(self.history.iter().cloned().collect()))
            .clone();
        Snapshot {
            map,
            mission_name: self.loaded.mission.name.clone(),
            mission_path: self.loaded.mission.source.clone(),
            seed: self.seed,
            t_s: self.world.time_s(),
            paused: self.paused,
            speed: self.speed,
            over: self.world.is_over(),
            break_on_replan: self.break_on_replan,
            robots,
            node_states,
            locked,
            zones,
            events,
            alarms,
            history,
            replans: self.replans,
            collisions: self.collisions,
            message: self.message.clone(),
            replay: false,
            attached: false,
            robot_side: true,
            stale: None,
        }
    }
}

/// The sub-module an alarm's event line is logged under.
fn alarm_module(kind: AlarmKind) -> Module {
    match kind {
        AlarmKind::Stuck => Module::Planning,
        AlarmKind::Lost => Module::Communication,
        AlarmKind::NoRecoveryStation => Module::Recovery,
        AlarmKind::Collision => Module::Sim,
        AlarmKind::Stranded | AlarmKind::Deadlock | AlarmKind::TimeLimit => Module::Mission,
        AlarmKind::CentralLinkLost => Module::Operator,
    }
}

fn new_world(loaded: &Loaded, seed: u64) -> Result<World> {
    let config = WorldConfig {
        faults: loaded.faults.clone(),
        ..WorldConfig::new(&loaded.mission, &loaded.map, seed)
    };
    World::new((*loaded.map).clone(), &loaded.mission, config)
        .with_context(|| format!("{}: no initial plan", loaded.mission.source.display()))
}

/// How the run ended, for the event log: every robot finished, or the failure with each robot
/// that kept it from completing, its node and why (`sim::outcome`).
fn run_over_in_words(world: &World) -> String {
    let summary = world.summary();
    if !summary.outcome.is_failure() {
        return "every robot finished its mission".into();
    }
    let map = world.central().map();
    let robots: Vec<String> = summary
        .stuck
        .iter()
        .map(|stuck| stuck.describe(map.id(stuck.node).0))
        .collect();
    let why = match summary.outcome {
        crate::sim::Outcome::Collision => "a collision",
        crate::sim::Outcome::Stranded => "a robot left silent",
        crate::sim::Outcome::Deadlock => "deadlock, no step completed for the deadlock time",
        crate::sim::Outcome::Timeout | crate::sim::Outcome::Complete => "the time limit",
    };
    if robots.is_empty() {
        why.to_string()
    } else {
        format!("{why}: {}", robots.join("; "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The run-over line names the robot that kept the run from completing, its node and why.
    #[test]
    fn a_failed_run_names_its_stuck_robot_node_and_reason() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let (mission, map) = load_mission(&root.join("missions/test-a.toml"), None).unwrap();
        let mut world =
            World::new(map.clone(), &mission, WorldConfig::new(&mission, &map, 1)).unwrap();
        assert_eq!(
            run_over_in_words(&world).split(':').next(),
            Some("the time limit")
        );
        while world.time_s() < 20.0 {
            world.tick();
        }
        world.floor_mut().break_down(RobotId(2)).unwrap();
        world.run();
        let words = run_over_in_words(&world);
        let r2 = world.central().robots()[1].node;
        let expected = format!("R2 on n{} since", map.id(r2).0);
        assert!(words.starts_with("deadlock"), "{words}");
        assert!(words.contains(&expected), "{words}");
        assert!(words.contains("(no step completed)"), "{words}");
    }
}
