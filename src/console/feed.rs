//! What `agv central` tells the consoles attached to it: the central's own view of the floor
//! (tracks, plans, node states, locks), its events in the console's sentences (`console::events`)
//! and the replan history, kept as the embedded console's engine keeps them (500 events, 500
//! replans; the fleet's paths before and after each replan). Pure: events and the time in, a
//! state line out. Each event and replan is serialised once, when it happens.

use super::snapshot::planned_paths;
use super::wire::{
    hello_line, node_states_text, state_line, Hello, StateHead, WireEvent, WireReplan, WireRobot,
    WireZone, CONSOLE_WIRE_VERSION,
};
use super::{MAX_HISTORY, WIRE_EVENTS};
use crate::central::{Central, CentralEvent, ReplanCause};
use crate::console::events::{cause_text, describe, event_in_words, severity};
use crate::console::snapshot::{EventLine, Module, PlannedPath, ReplanRecord, RobotSnapshot};
use crate::map::write_map;
use crate::mission::Mission;
use std::collections::VecDeque;

pub struct ConsoleFeed {
    /// Each event's JSON, the newest last.
    events: VecDeque<String>,
    /// Each replan's JSON, the newest last.
    history: VecDeque<String>,
    replans: u32,
    /// Each robot's path as of the last control cycle (the "before" of the next replan).
    paths_before: Vec<PlannedPath>,
    /// The zones consoles asked the simulated fleet for, not cleared since.
    zones: Vec<WireZone>,
    /// Added to every time the feed is given: the mission's clock minus the central's
    /// (`Central::mission_time_s`), so a resumed central's consoles see the clock go on.
    clock_offset_s: f64,
}

impl ConsoleFeed {
    pub fn new(central: &Central) -> Self {
        Self {
            events: VecDeque::new(),
            history: VecDeque::new(),
            replans: 0,
            paths_before: planned_paths(central),
            zones: Vec::new(),
            clock_offset_s: central.mission_time_s(0.0),
        }
    }

    pub fn hello(central: &Central, mission: &Mission, time_scale: f64) -> String {
        hello_line(&Hello {
            version: CONSOLE_WIRE_VERSION,
            mission: mission.name.clone(),
            mission_path: mission.source.display().to_string(),
            time_scale,
            map_xml: write_map(central.map()),
        })
    }

    pub fn replans(&self) -> u32 {
        self.replans
    }

    /// A console asked the simulated fleet for this zone: attached consoles draw it.
    pub fn zone_injected(&mut self, zone: WireZone) {
        self.zones.push(zone);
    }

    /// A console asked the simulated fleet to clear its injected zones.
    pub fn zones_cleared(&mut self) {
        self.zones.clear();
    }

    /// A central resumed from its journal: its replans are numbered on from the journaled
    /// interventions (the supervisions' replans before the restart), and the consoles are told.
    pub fn resumed(&mut self, central: &Central, t_s: f64) {
        self.replans = central.planning_interventions() + central.communication_interventions();
        self.log(
            t_s,
            Module::Operator,
            format!(
                "central resumed from its journal ({} supervision replans before the restart): replans numbered on from #{}",
                self.replans,
                self.replans + 1
            ),
        );
    }

    /// Logs an event at `t_s` on the central's clock.
    pub fn log(&mut self, t_s: f64, module: Module, text: String) {
        self.log_line(EventLine::new(t_s, module, text));
    }

    fn log_line(&mut self, mut event: EventLine) {
        event.t_s += self.clock_offset_s;
        if self.events.len() >= WIRE_EVENTS {
            self.events.pop_front();
        }
        self.events.push_back(WireEvent::of(&event).to_json());
    }

    /// Before an operator's request: the paths it may change.
    pub fn before_operator(&mut self, central: &Central) {
        self.paths_before = planned_paths(central);
    }

    /// The events the central emitted since the last call, at `t_s`; then the paths now are
    /// the "before" of the next replan.
    pub fn observe(&mut self, central: &Central, events: &[CentralEvent], t_s: f64) {
        let map = central.map();
        for event in events {
            match event {
                CentralEvent::Replanned { cause, .. } => {
                    let (module, why) = cause_text(map, cause);
                    let text = describe(map, event);
                    if *cause == ReplanCause::Initial {
                        self.log(t_s, module, format!("{why}: {text}"));
                        continue;
                    }
                    let record = self.record(central, t_s, cause);
                    let mut text = format!("replan #{} ({why}): {text}", record.number);
                    if !record.changed.is_empty() {
                        let changed: Vec<String> =
                            record.changed.iter().map(|r| format!("{r}")).collect();
                        text.push_str(&format!("; changed {}", changed.join(", ")));
                    }
                    self.log(t_s, module, text);
                }
                // A step done is in the tracks; the console's log leaves it out too.
                CentralEvent::StepDone { .. } => {}
                _ => {
                    let (module, text) = event_in_words(central, event);
                    self.log_line(EventLine::new(t_s, module, text).with_severity(severity(event)));
                }
            }
        }
        self.paths_before = planned_paths(central);
    }

    fn record(&mut self, central: &Central, t_s: f64, cause: &ReplanCause) -> ReplanRecord {
        self.replans += 1;
        let record = ReplanRecord::of(
            central,
            self.replans,
            t_s + self.clock_offset_s,
            cause,
            self.paths_before.clone(),
            planned_paths(central),
            central.robots().iter().map(|t| (t.id, t.pose)).collect(),
        );
        if self.history.len() >= MAX_HISTORY {
            self.history.pop_front();
        }
        self.history.push_back(WireReplan::of(&record).to_json());
        record
    }

    /// The state line for the consoles at `t_s`.
    pub fn state_line(&self, central: &Central, t_s: f64) -> String {
        let head = StateHead {
            t_s: t_s + self.clock_offset_s,
            over: central.all_done(),
            replans: self.replans,
            robots: robots(central).iter().map(WireRobot::of).collect(),
            node_states: node_states_text(&central.communication().node_states(central.map())),
            locked: central.locked_nodes().iter().map(|n| n.0).collect(),
            zones: self.zones.clone(),
        };
        state_line(
            &head,
            self.events.iter().map(String::as_str),
            self.history.iter().map(String::as_str),
        )
    }
}

/// The robots as the central sees them (no wheel speeds, no robot-side offline mode).
fn robots(central: &Central) -> Vec<RobotSnapshot> {
    (0..central.robots().len())
        .filter_map(|i| RobotSnapshot::as_the_central_sees_it(central, i))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::console::wire::{parse_server_line, ServerMessage};
    use crate::map::{parse_map, NodeIdx};
    use crate::mission::load_mission;
    use std::path::Path;

    fn central() -> (Central, Mission) {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let (mission, map) = load_mission(&root.join("missions/test-a.toml"), None).unwrap();
        let central = Central::new(map, &mission, 0.0).unwrap();
        (central, mission)
    }

    #[test]
    fn a_state_line_reads_back_as_what_the_console_draws() {
        let (mut central, mission) = central();
        let mut feed = ConsoleFeed::new(&central);
        let events = central.drain_events();
        feed.observe(&central, &events, 0.0);
        feed.before_operator(&central);
        central.force_replan(0.5).unwrap();
        let events = central.drain_events();
        feed.observe(&central, &events, 0.5);
        assert_eq!(feed.replans(), 1);

        let ServerMessage::Hello(hello) =
            parse_server_line(&ConsoleFeed::hello(&central, &mission, 4.0)).unwrap()
        else {
            panic!("not a hello");
        };
        assert_eq!(hello.mission, mission.name);
        assert_eq!(hello.time_scale, 4.0);
        let map = parse_map(&hello.map_xml, Path::new("wire")).unwrap();
        assert_eq!(map.node_count(), central.map().node_count());

        feed.zone_injected(WireZone {
            name: "Z1".into(),
            nodes: vec![3, 4],
            period_s: None,
        });
        let line = feed.state_line(&central, 0.5);
        assert!(line.ends_with('\n') && !line[..line.len() - 1].contains('\n'));
        let ServerMessage::State(message) = parse_server_line(&line).unwrap() else {
            panic!("not a state");
        };
        let state = message.to_state(&map).unwrap();
        assert_eq!(state.t_s, 0.5);
        // The zone a console asked for, for every attached console to draw.
        assert_eq!(state.zones.len(), 1);
        assert_eq!(state.zones[0].name, "Z1");
        assert_eq!(state.zones[0].nodes, vec![NodeIdx(3), NodeIdx(4)]);
        assert_eq!(state.replans, 1);
        assert_eq!(state.robots, robots(&central));
        assert_eq!(
            state.node_states,
            central.communication().node_states(central.map())
        );
        assert_eq!(state.locked, central.locked_nodes());
        assert_eq!(state.history.len(), 1);
        let record = &state.history[0];
        assert_eq!(record.module, Module::Operator);
        assert_eq!(record.cause, "asked by the operator");
        assert_eq!(record.after, planned_paths(&central));
        assert!(state.events[0].text.starts_with("the mission's first plan"));
        assert!(state.events.iter().any(|e| e.text.starts_with("replan #1")));
    }

    #[test]
    fn a_state_naming_a_node_off_the_map_is_refused() {
        let (central, _) = central();
        let feed = ConsoleFeed::new(&central);
        let line = feed.state_line(&central, 0.0);
        let bad = line.replacen("\"node\":", "\"node\":99999", 1);
        // "node":<n> becomes "node":99999<n>: still a number, off the map.
        let ServerMessage::State(message) = parse_server_line(&bad).unwrap() else {
            panic!("not a state");
        };
        assert!(message.to_state(central.map()).is_err());
        // A map of other nodes is refused too (node states of the wrong length).
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let other = crate::map::read_map(&root.join("maps/warehouse.xml")).unwrap();
        let ServerMessage::State(message) = parse_server_line(&line).unwrap() else {
            panic!("not a state");
        };
        if other.node_count() != central.map().node_count() {
            assert!(message.to_state(&other).is_err());
        }
    }

    #[test]
    fn the_feed_keeps_at_most_500_events() {
        let (central, _) = central();
        let mut feed = ConsoleFeed::new(&central);
        for i in 0..(WIRE_EVENTS + 20) {
            feed.log(i as f64, Module::Operator, format!("event {i}"));
        }
        assert_eq!(feed.events.len(), WIRE_EVENTS);
        assert!(feed.events[0].contains("event 20"));
    }
}
