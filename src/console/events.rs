//! The supervisor event log's sentences: each central event said in words, with the
//! sub-module that produced it (thesis 4.1 Planning Supervision, 4.2 Communication Supervision,
//! 5.1 Recovery Mode, the TEA* planner) and node and station numbers as the map names them.

use super::log::Severity;
use super::snapshot::Module;
use crate::central::{Central, CentralEvent, ReplanCause};
use crate::map::{Map, NodeIdx};
use crate::mission::RobotId;
use crate::supervise::communication::CommEvent;
use crate::supervise::planning::Trigger;

/// Node indices as the map's ids in the console's words: `{n14, n15, n42}`.
pub fn node_set(map: &Map, nodes: &[NodeIdx]) -> String {
    let ids: Vec<String> = nodes.iter().map(|n| format!("n{}", map.id(*n))).collect();
    format!("{{{}}}", ids.join(", "))
}

fn robots(ids: &[RobotId]) -> String {
    let names: Vec<String> = ids.iter().map(|r| format!("{r}")).collect();
    names.join(", ")
}

/// A node as the operator reads it, the same everywhere: `n34` (its id on the map), with
/// its station as `S8` if it has one: `n34 (S8)`.
pub fn node_name(map: &Map, node: NodeIdx) -> String {
    match map.station_at(node) {
        Some(station) => format!("n{} (S{station})", map.id(node)),
        None => format!("n{}", map.id(node)),
    }
}

fn trigger_text(map: &Map, trigger: &Trigger) -> String {
    match *trigger {
        Trigger::AheadOfFleet {
            robot,
            distance_m,
            lowest_step,
        } => format!(
            "condition 1: {robot} {:.1} cm ahead of where step k{} puts it",
            distance_m * 100.0,
            lowest_step.0
        ),
        Trigger::StepDifference {
            ahead,
            behind,
            difference,
        } => format!("condition 2: {ahead} {difference} steps ahead of {behind}"),
        Trigger::NodeOccupied { robot, other, node } => format!(
            "condition 3: {robot}'s next node n{} is taken by {other}",
            map.id(node)
        ),
        Trigger::OutOfSync { ahead, behind } => {
            format!("strict: {ahead} and {behind} at different steps")
        }
    }
}

/// Why a plan was made, and which sub-module asked for it.
pub fn cause_text(map: &Map, cause: &ReplanCause) -> (Module, String) {
    match cause {
        ReplanCause::Initial => (Module::Planner, "the mission's first plan".into()),
        ReplanCause::Planning(triggers) => {
            let texts: Vec<String> = triggers.iter().map(|t| trigger_text(map, t)).collect();
            (Module::Planning, texts.join("; "))
        }
        ReplanCause::RobotsLost(ids) => (Module::Communication, format!("{} lost", robots(ids))),
        ReplanCause::RobotsFound(ids) => (
            Module::Communication,
            format!("{} heard again", robots(ids)),
        ),
        ReplanCause::Recovery(robot) => (Module::Recovery, format!("{robot}'s Recovery Mode")),
        ReplanCause::LockWindow => (
            Module::Communication,
            "the window lock freed or took entry nodes".into(),
        ),
        ReplanCause::Operator => (Module::Operator, "asked by the operator".into()),
        ReplanCause::Stalled { robot, since_s } => (
            Module::Planning,
            format!("{robot} has had no plan to its goals since {since_s:.1} s"),
        ),
        ReplanCause::Watchdog {
            robot,
            since_s,
            aside,
        } => {
            let moves: Vec<String> = aside
                .iter()
                .map(|(r, n)| format!("{r} to n{}", map.id(*n)))
                .collect();
            (
                Module::Planning,
                format!(
                    "watchdog: {robot} has made no step since {since_s:.1} s; aside: {}",
                    moves.join(", ")
                ),
            )
        }
        ReplanCause::AsideOver => (
            Module::Planning,
            "watchdog: the robots sent aside go back".into(),
        ),
        ReplanCause::NewTasks(tasks) => {
            let given: Vec<String> = tasks
                .iter()
                .map(|(r, n)| format!("{r} to {}", node_name(map, *n)))
                .collect();
            (Module::Mission, format!("new tasks: {}", given.join(", ")))
        }
    }
}

/// The figures of a plan event (its cause is told separately).
pub fn describe(map: &Map, event: &CentralEvent) -> String {
    match event {
        CentralEvent::Replanned {
            makespan,
            priority_raises,
            expansions,
            fallback,
            ..
        } => {
            let raises = match priority_raises {
                0 => String::new(),
                n => format!(", {n} priority raises"),
            };
            let by = if *fallback {
                ", by the complete fallback (TEA* found no plan)"
            } else {
                ""
            };
            format!("makespan {makespan} steps, {expansions} expansions{raises}{by}")
        }
        other => module_and_text(map, other, &|_| None).1,
    }
}

/// How much a central event asks of the operator (`console::log::Severity`); the alarms it
/// raises are told apart (`console::alarms`).
pub fn severity(event: &CentralEvent) -> Severity {
    match event {
        CentralEvent::Alarm { .. } => Severity::Alarm,
        CentralEvent::ReplanFailed { .. }
        | CentralEvent::RecoveryActivated { .. }
        | CentralEvent::RecoveryImpossible { .. }
        | CentralEvent::Communication {
            event:
                CommEvent::Detected { .. } | CommEvent::Extended { .. } | CommEvent::Merged { .. },
            ..
        } => Severity::Warning,
        CentralEvent::Replanned {
            cause: ReplanCause::Initial,
            ..
        }
        | CentralEvent::StepDone { .. }
        | CentralEvent::GoalReached { .. }
        | CentralEvent::MissionDone { .. } => Severity::Info,
        _ => Severity::Notice,
    }
}

/// Where the central last placed each robot (where a lost robot went silent).
pub fn last_seen(central: &Central) -> impl Fn(RobotId) -> Option<NodeIdx> + '_ {
    move |robot| {
        central
            .robots()
            .iter()
            .find(|t| t.id == robot)
            .map(|t| t.node)
    }
}

/// [`module_and_text`] with the central's own tracks for where each robot was last placed.
pub fn event_in_words(central: &Central, event: &CentralEvent) -> (Module, String) {
    module_and_text(central.map(), event, &last_seen(central))
}

/// Any central event in words, with the sub-module it came from. `last_seen` is the node the
/// central last placed a robot on (where a lost robot went silent).
pub fn module_and_text(
    map: &Map,
    event: &CentralEvent,
    last_seen: &dyn Fn(RobotId) -> Option<NodeIdx>,
) -> (Module, String) {
    match event {
        CentralEvent::Replanned { cause, .. } => {
            let (module, why) = cause_text(map, cause);
            (
                module,
                format!("replanned ({why}): {}", describe(map, event)),
            )
        }
        CentralEvent::ReplanFailed { cause, error, .. } => {
            let (_, why) = cause_text(map, cause);
            (Module::Planner, format!("no plan ({why}): {error}"))
        }
        CentralEvent::StepDone { robot, done, .. } => {
            (Module::Mission, format!("{robot} did step k{}", done.k.0))
        }
        CentralEvent::GoalReached { robot, node, .. } => (
            Module::Mission,
            format!("{robot} reached {}", node_name(map, *node)),
        ),
        CentralEvent::MissionDone { robot, .. } => {
            (Module::Mission, format!("{robot} finished its mission"))
        }
        CentralEvent::Communication { event, .. } => {
            (Module::Communication, comm_text(map, event, last_seen))
        }
        CentralEvent::RecoveryActivated {
            robot,
            from,
            station,
            steps,
            ..
        }
        | CentralEvent::RecoveryForeseen {
            robot,
            from,
            station,
            steps,
            ..
        } => {
            let (says, held) = if matches!(event, CentralEvent::RecoveryForeseen { .. }) {
                (
                    " may hold its list before the last: its Recovery Mode",
                    ", is held too",
                )
            } else {
                ("'s timer ran out: Recovery Mode", "")
            };
            (
                Module::Recovery,
                format!(
                    "{robot}{says} from n{} to {}, {} steps{held}",
                    map.id(*from),
                    node_name(map, *station),
                    steps.len()
                ),
            )
        }
        CentralEvent::Locks { nodes, .. } => (
            Module::Communication,
            if nodes.is_empty() {
                "every node unlocked".into()
            } else {
                format!("locked {}", node_set(map, nodes))
            },
        ),
        CentralEvent::RecoveryImpossible { robot, .. } => (
            Module::Recovery,
            format!("no station to send {robot} to: it waits"),
        ),
        CentralEvent::Alarm {
            robot,
            node,
            since_s,
            t_s,
        } => (
            Module::Planning,
            format!(
                "ALARM {robot} on n{} has completed no step for {:.0} s (since {since_s:.1} s)",
                map.id(*node),
                t_s - since_s
            ),
        ),
        CentralEvent::RestReassigned {
            robot, from, to, ..
        } => (
            Module::Recovery,
            format!(
                "{robot}'s rest moved from {} to {} (out of the fault)",
                node_name(map, *from),
                node_name(map, *to)
            ),
        ),
        CentralEvent::FalseLoss {
            robot, silent_s, ..
        } => (
            Module::Communication,
            format!("{robot} heard again after {silent_s:.2} s: lost datagrams, not a fault (taken back)"),
        ),
    }
}

/// A Communication Supervision event (thesis 4.2) in words.
pub fn comm_text(
    map: &Map,
    event: &CommEvent,
    last_seen: &dyn Fn(RobotId) -> Option<NodeIdx>,
) -> String {
    match event {
        CommEvent::Detected {
            robot,
            fault,
            nodes,
            entry_exit,
        } => {
            let at = last_seen(*robot).map_or_else(String::new, |n| format!(" at n{}", map.id(n)));
            format!(
                "{robot} lost{at}: fault F{fault} = {}, entry {}",
                node_set(map, nodes),
                node_set(map, entry_exit)
            )
        }
        CommEvent::Extended {
            robot,
            fault,
            added,
        } => format!(
            "{robot} lost at an entry of F{fault}: fault grows by {}",
            node_set(map, added)
        ),
        CommEvent::Merged {
            robot,
            into,
            from,
            added,
        } => {
            let from = from.map_or_else(String::new, |f| format!(" F{f} merged into it,"));
            format!(
                "{robot} lost mostly inside F{into}:{from} adds {}",
                node_set(map, added)
            )
        }
        CommEvent::Corrected {
            robot,
            fault,
            exit,
            removed,
        } => format!(
            "{robot} heard again at n{}: F{fault} corrected, {} back to not mapped",
            map.id(*exit),
            node_set(map, removed)
        ),
        CommEvent::Removed { fault, by, node } => format!(
            "{by} heard on n{} of F{fault}: fault removed",
            map.id(*node)
        ),
        CommEvent::Cleared { fault, by, node } => {
            format!("{by} heard on n{}: it leaves F{fault}", map.id(*node))
        }
        CommEvent::RecoveryPathAdded {
            robot,
            fault,
            added,
        } => format!(
            "{robot}'s recovery path joins F{fault}: {}",
            node_set(map, added)
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::load_mission;
    use std::path::Path;

    /// The watchdog's alarm, as the operator reads it in the event log: the robot, its node
    /// (by id), how long and since when.
    #[test]
    fn an_alarm_names_the_robot_its_node_and_how_long_it_has_stood() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let (_, map) = load_mission(&root.join("missions/test-a.toml"), None).unwrap();
        let node = map.index_of(crate::map::NodeId(2)).unwrap();
        let event = CentralEvent::Alarm {
            t_s: 131.6,
            robot: RobotId(2),
            node,
            since_s: 101.4,
        };
        assert_eq!(
            describe(&map, &event),
            "ALARM R2 on n2 has completed no step for 30 s (since 101.4 s)"
        );
    }

    /// A recovery the central activated and one it foresees for a list the robot may still
    /// hold read apart: the second says the robot may hold the older list and that its path is
    /// held too.
    #[test]
    fn a_foreseen_recovery_reads_apart_from_an_activated_one() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let (_, map) = load_mission(&root.join("missions/test-a.toml"), None).unwrap();
        let node = |id| map.index_of(crate::map::NodeId(id)).unwrap();
        let steps = vec![crate::plan::PlanStep {
            k: crate::plan::Step(0),
            node: node(12),
            heading: crate::geometry::Heading::new(2).unwrap(),
            action: crate::plan::Action::Start,
        }];
        let (robot, from, station) = (RobotId(4), node(12), node(3));
        let activated = CentralEvent::RecoveryActivated {
            t_s: 1.0,
            robot,
            from,
            station,
            steps: steps.clone(),
        };
        let foreseen = CentralEvent::RecoveryForeseen {
            t_s: 1.0,
            robot,
            from,
            station,
            steps,
        };
        let (a, f) = (describe(&map, &activated), describe(&map, &foreseen));
        assert!(
            a.starts_with("R4's timer ran out: Recovery Mode from n12 to "),
            "{a}"
        );
        assert!(a.ends_with(", 1 steps"), "{a}");
        assert!(
            f.starts_with("R4 may hold its list before the last: its Recovery Mode from n12 to "),
            "{f}"
        );
        assert!(f.ends_with(", 1 steps, is held too"), "{f}");
    }
}
