//! `agv central`: the Central Control Module as its own process (thesis Fig. 3.1). It hears the
//! camera's localisation packets, runs `Central::cycle` every control period and sends each
//! robot's command list to its radio address, signed when the fleet has a command key. Its
//! state goes to a journal after every second and on shutdown, and it resumes from it.
//!
//! `CentralNode` is the process without its sockets and timers: datagrams in, datagrams out,
//! time passed in. `run` is the shell.

use super::config::FleetConfig;
use crate::central::{Central, CentralConfig, CentralEvent};
use crate::console::feed::ConsoleFeed;
use crate::console::snapshot::Module;
use crate::console::wire::ConsoleCommand;
use crate::console::wire::WireZone;
use crate::map::{Map, StationId};
use crate::mission::{Mission, RobotId};
use crate::proto::auth::AuthKey;
use crate::proto::sequence::SeqCounter;
use crate::proto::wire::{self, Inbound};
use crate::supervise::communication::CommEvent;
use serde::Serialize;
use std::net::SocketAddr;
use std::path::PathBuf;

/// What the central process counted, printed as JSON when it stops.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct CentralStats {
    pub localisations: u64,
    /// Datagrams that did not parse, or named a marker no robot carries: counted and dropped.
    pub malformed: u64,
    pub lists_sent: u64,
    pub cycles: u64,
    pub resumed: bool,
    pub goals_reached: u32,
    pub goals_total: u32,
    pub all_done: bool,
    pub planning_interventions: u32,
    pub communication_interventions: u32,
    pub recovery_activations: u32,
    pub recovered_robots: usize,
    /// Losses detected, and those taken back because the robot was heard again too soon to
    /// have been in a fault (`central::FALSE_LOSS_WITHIN_S`).
    pub losses: u32,
    pub false_detections: u32,
    /// Consoles that attached (`[central] console`), their commands carried out, and lines
    /// from them that were not a command (counted and ignored).
    pub consoles_attached: u64,
    pub console_commands: u64,
    pub console_bad_lines: u64,
    /// Well-formed console commands the port's gate refused (unsigned or badly signed on a
    /// keyed TCP port, any on a watch-only one).
    pub console_refused_commands: u64,
}

pub struct CentralNode {
    pub central: Central,
    config: FleetConfig,
    goals_total: u32,
    tasks_per_robot: Vec<u32>,
    seq: SeqCounter,
    key: Option<AuthKey>,
    /// What the attached consoles are told.
    pub feed: ConsoleFeed,
    /// Datagrams a console command asked for (operator fault zones for the simulated fleet),
    /// for the shell to send.
    pub outbox: Vec<(SocketAddr, Vec<u8>)>,
    /// Operator zones injected so far (they are named Z1, Z2, ...).
    zones_injected: u32,
    pub stats: CentralStats,
}

impl CentralNode {
    pub fn new(
        config: FleetConfig,
        map: Map,
        mission: &Mission,
        epoch: u64,
    ) -> anyhow::Result<Self> {
        let central_config = Self::central_config(&config, mission, &map);
        let central = Central::with_config(map, mission, central_config, 0.0)
            .map_err(|e| anyhow::anyhow!("the mission has no plan: {e}"))?;
        Ok(Self::around(central, config, mission, epoch, false))
    }

    /// The node around a central resumed from its journal.
    pub fn resumed(central: Central, config: FleetConfig, mission: &Mission, epoch: u64) -> Self {
        let mut node = Self::around(central, config, mission, epoch, true);
        node.feed.resumed(&node.central, 0.0);
        node
    }

    fn around(
        central: Central,
        config: FleetConfig,
        mission: &Mission,
        epoch: u64,
        resumed: bool,
    ) -> Self {
        // Per robot in mission order (the central's order), its workstations and its rest.
        let tasks_per_robot: Vec<u32> = mission
            .robots
            .iter()
            .map(|t| t.workstations.len() as u32 + 1)
            .collect();
        let goals_total = tasks_per_robot.iter().sum();
        let key = config
            .command_key
            .as_deref()
            .and_then(|k| AuthKey::new(k).ok());
        Self {
            feed: ConsoleFeed::new(&central),
            outbox: Vec::new(),
            zones_injected: 0,
            central,
            config,
            goals_total,
            tasks_per_robot,
            seq: SeqCounter::new(epoch),
            key,
            stats: CentralStats {
                resumed,
                ..CentralStats::default()
            },
        }
    }

    /// The central's parameters from the mission, with the fleet file's loss timeout.
    pub fn central_config(config: &FleetConfig, mission: &Mission, map: &Map) -> CentralConfig {
        let mut c = CentralConfig::from_mission(mission, map);
        c.lost_after_s = f64::from(config.timing.lost_after_frames)
            * f64::from(config.timing.localisation_period_ms)
            / 1000.0;
        c
    }

    /// A datagram from the camera.
    pub fn receive(&mut self, bytes: &[u8], now_s: f64) {
        match wire::decode(bytes, None) {
            Ok(Inbound::Localisation(markers)) => {
                for (marker, pose) in markers {
                    match self.config.robot_of_marker(marker) {
                        Some(robot) => {
                            self.central.localise(RobotId(robot), pose, now_s);
                            self.stats.localisations += 1;
                        }
                        None => self.stats.malformed += 1,
                    }
                }
            }
            // Only the camera talks to the central.
            Ok(_) | Err(_) => self.stats.malformed += 1,
        }
    }

    /// One control cycle: the datagrams to send, to each robot's radio address.
    pub fn cycle(&mut self, now_s: f64) -> Vec<(SocketAddr, Vec<u8>)> {
        self.stats.cycles += 1;
        let mut out = Vec::new();
        for (robot, list) in self.central.cycle(now_s) {
            let Some(net) = self.config.robot(robot.0) else {
                continue;
            };
            let seq = self.seq.next_seq();
            out.push((
                net.address,
                wire::encode_command(robot.0, seq, &list, self.key.as_ref()),
            ));
            self.stats.lists_sent += 1;
        }
        self.take_events(now_s);
        out
    }

    /// The central's events: counted, and told to the consoles (bounded there), so they
    /// never pile up over a long mission.
    fn take_events(&mut self, now_s: f64) {
        let events = self.central.drain_events();
        self.feed.observe(&self.central, &events, now_s);
        for event in events {
            match event {
                CentralEvent::Communication {
                    event: CommEvent::Detected { .. },
                    ..
                } => self.stats.losses += 1,
                CentralEvent::FalseLoss { .. } => self.stats.false_detections += 1,
                _ => {}
            }
        }
    }

    /// An attached console's command (`central::operator`); its outcome goes to the event log
    /// every console shows.
    pub fn console_command(&mut self, command: ConsoleCommand, now_s: f64) {
        self.stats.console_commands += 1;
        self.feed.before_operator(&self.central);
        let refused = match command {
            ConsoleCommand::Replan => self
                .central
                .force_replan(now_s)
                .err()
                .map(|e| format!("replan failed: {e}")),
            ConsoleCommand::Inject { nodes, period_s } => self.inject(nodes, period_s, now_s),
            ConsoleCommand::ClearZones => {
                self.feed.zones_cleared();
                self.outbox.push((
                    self.config.sim_fleet_control,
                    wire::OperatorZone::Clear.to_datagram(),
                ));
                self.feed.log(
                    now_s,
                    Module::Operator,
                    "asked the simulated fleet to clear the injected zones".into(),
                );
                None
            }
            ConsoleCommand::Hold { robot } => {
                let outcome = self.central.hold(RobotId(robot), now_s);
                self.operator(format!("R{robot} held"), outcome, now_s)
            }
            ConsoleCommand::Release { robot } => {
                let outcome = self.central.release(RobotId(robot), now_s);
                self.operator(format!("R{robot} released"), outcome, now_s)
            }
            ConsoleCommand::Withdraw { robot } => {
                let outcome = self.central.withdraw(RobotId(robot), now_s);
                let what = format!("R{robot} withdrawn to its rest station");
                self.operator(what, outcome, now_s)
            }
            ConsoleCommand::Send { robot, station } => {
                let map = self.central.map();
                match map.station_node(StationId(station)) {
                    None => {
                        let known: Vec<String> =
                            map.stations().keys().map(|s| format!("S{}", s.0)).collect();
                        Some(format!(
                            "no station S{station} on this map (stations: {})",
                            known.join(", ")
                        ))
                    }
                    Some(node) => match self.central.send_to_station(RobotId(robot), node, now_s) {
                        Ok(()) => {
                            self.feed.log(
                                now_s,
                                Module::Operator,
                                format!("R{robot} sent to S{station}"),
                            );
                            None
                        }
                        Err(e) => Some(e.to_string()),
                    },
                }
            }
        };
        if let Some(text) = refused {
            self.feed.log(now_s, Module::Operator, text);
        }
        self.take_events(now_s);
    }

    /// An operator's request's outcome: logged as the operator's if done, the refusal if not.
    fn operator(
        &mut self,
        what: String,
        outcome: Result<(), crate::central::OperatorError>,
        now_s: f64,
    ) -> Option<String> {
        match outcome {
            Ok(()) => {
                self.feed
                    .log(now_s, Module::Operator, format!("operator: {what}"));
                None
            }
            Err(e) => Some(format!("operator: {what} refused: {e}")),
        }
    }

    /// An operator's fault zone, for the simulated fleet to apply (its control port): the
    /// central learns of it only as the thesis's would, by robots going silent in it.
    fn inject(&mut self, nodes: Vec<u32>, period_s: Option<f64>, now_s: f64) -> Option<String> {
        let map = self.central.map();
        if nodes.is_empty() {
            return Some("select nodes first (space adds the node under the cursor)".into());
        }
        if let Some(bad) = nodes
            .iter()
            .find(|n| map.index_of(crate::map::NodeId(**n)).is_none())
        {
            return Some(format!("no node n{bad} on this map"));
        }
        if period_s.is_some_and(|p| !(p.is_finite() && p > 0.0)) {
            return Some("a period must be a number of seconds above 0".into());
        }
        self.zones_injected += 1;
        let name = format!("Z{}", self.zones_injected);
        let ids: Vec<String> = nodes.iter().map(|id| format!("n{id}")).collect();
        let what = match period_s {
            None => "persistent".to_string(),
            Some(p) => format!("sporadic, {p} s on / {p} s off"),
        };
        let text = format!(
            "injected zone {name} = {{{}}} ({what}) in the simulated fleet",
            ids.join(", ")
        );
        // Checked above: every id is on the map.
        let indices = nodes
            .iter()
            .filter_map(|id| map.index_of(crate::map::NodeId(*id)))
            .map(|n| n.0)
            .collect();
        self.feed.zone_injected(WireZone {
            name: name.clone(),
            nodes: indices,
            period_s,
        });
        let zone = wire::OperatorZone::Inject {
            name,
            nodes,
            period_s,
        };
        self.outbox
            .push((self.config.sim_fleet_control, zone.to_datagram()));
        self.feed.log(now_s, Module::Operator, text);
        None
    }

    pub fn refresh_stats(&mut self) {
        let c = &self.central;
        // Arrivals counted as tasks, as `agv run` counts them: a robot sent off its rest
        // station by a lock and back reaches it twice (`RobotTrack::tasks_done`).
        self.stats.goals_reached = c
            .robots()
            .iter()
            .zip(&self.tasks_per_robot)
            .map(|(t, &tasks)| t.tasks_done(tasks))
            .sum();
        self.stats.goals_total = self.goals_total;
        self.stats.all_done = c.all_done();
        self.stats.planning_interventions = c.planning_interventions();
        self.stats.communication_interventions = c.communication_interventions();
        self.stats.recovery_activations = c.recovery_activations();
        self.stats.recovered_robots = c.recovered_robots();
    }
}

/// How `agv central` was asked to run.
#[derive(Clone, Debug)]
pub struct CentralOptions {
    pub mission: PathBuf,
    /// Stop once every robot has finished its mission (for tests and batch runs).
    pub exit_when_done: bool,
    /// Ignore an existing journal and start the mission afresh.
    pub fresh: bool,
}
