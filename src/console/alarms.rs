//! The alarms an operator must see: raised from the central's events, the floor's contacts,
//! the end of a run and (attached) the link to the central; each stays until acknowledged. The
//! console shows them, `agv run` reports them and writes them to its `--record` file, all
//! through the functions here, so every shell raises the same alarms for the same run.

use super::events::node_name;
use crate::central::CentralEvent;
use crate::map::{Map, NodeIdx};
use crate::mission::RobotId;
use crate::sim::{Outcome, RunSummary, StuckReason};
use crate::supervise::communication::CommEvent;

/// What an alarm is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum AlarmKind {
    /// A connected robot with goals completed no step for the stuck time (the central's
    /// watchdog, `[supervisor] stuck_alarm_s`).
    Stuck,
    /// The central stopped hearing a robot: a communication fault mapped (thesis 4.2).
    Lost,
    /// A silent robot's Recovery Mode found no station to go to (thesis 5.1).
    NoRecoveryStation,
    /// Two robot bodies touched.
    Collision,
    /// The run ended with a robot still silent.
    Stranded,
    /// The run ended with no step completed for the deadlock time.
    Deadlock,
    /// The run hit its time limit with robots at work.
    TimeLimit,
    /// An attached console lost its link to the central.
    CentralLinkLost,
}

impl AlarmKind {
    pub const ALL: [AlarmKind; 8] = [
        AlarmKind::Stuck,
        AlarmKind::Lost,
        AlarmKind::NoRecoveryStation,
        AlarmKind::Collision,
        AlarmKind::Stranded,
        AlarmKind::Deadlock,
        AlarmKind::TimeLimit,
        AlarmKind::CentralLinkLost,
    ];

    /// The name in reports and records.
    pub fn name(self) -> &'static str {
        match self {
            AlarmKind::Stuck => "stuck",
            AlarmKind::Lost => "lost",
            AlarmKind::NoRecoveryStation => "no_recovery_station",
            AlarmKind::Collision => "collision",
            AlarmKind::Stranded => "stranded",
            AlarmKind::Deadlock => "deadlock",
            AlarmKind::TimeLimit => "time_limit",
            AlarmKind::CentralLinkLost => "central_link_lost",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// An alarm as raised, before it has a number.
#[derive(Clone, Debug, PartialEq)]
pub struct Raised {
    pub kind: AlarmKind,
    pub robot: Option<RobotId>,
    pub text: String,
}

impl Raised {
    fn new(kind: AlarmKind, robot: Option<RobotId>, text: String) -> Self {
        Self { kind, robot, text }
    }
}

/// One alarm of the run.
#[derive(Clone, Debug, PartialEq)]
pub struct Alarm {
    /// 1 for the run's first alarm.
    pub number: u32,
    pub t_s: f64,
    pub kind: AlarmKind,
    pub robot: Option<RobotId>,
    pub text: String,
    /// When the operator acknowledged it.
    pub acknowledged_s: Option<f64>,
}

/// The run's alarms, oldest first.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Alarms {
    list: Vec<Alarm>,
}

impl Alarms {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn raise(&mut self, t_s: f64, raised: Raised) -> &Alarm {
        let number = self.list.len() as u32 + 1;
        self.list.push(Alarm {
            number,
            t_s,
            kind: raised.kind,
            robot: raised.robot,
            text: raised.text,
            acknowledged_s: None,
        });
        &self.list[self.list.len() - 1]
    }

    /// Acknowledges every alarm not acknowledged yet; returns how many.
    pub fn acknowledge_all(&mut self, t_s: f64) -> usize {
        let mut count = 0;
        for alarm in self.list.iter_mut().filter(|a| a.acknowledged_s.is_none()) {
            alarm.acknowledged_s = Some(t_s);
            count += 1;
        }
        count
    }

    pub fn list(&self) -> &[Alarm] {
        &self.list
    }

    pub fn unacknowledged(&self) -> usize {
        self.list
            .iter()
            .filter(|a| a.acknowledged_s.is_none())
            .count()
    }

    /// How many of each kind, in `AlarmKind::ALL` order, kinds with none left out.
    pub fn counts(&self) -> Vec<(AlarmKind, usize)> {
        AlarmKind::ALL
            .into_iter()
            .map(|k| (k, self.list.iter().filter(|a| a.kind == k).count()))
            .filter(|&(_, n)| n > 0)
            .collect()
    }
}

/// The alarm an event of `central` raises, if any, with the robots where it last placed them.
pub fn of_event(central: &crate::central::Central, event: &CentralEvent) -> Option<Raised> {
    of_central_event(central.map(), event, &super::events::last_seen(central))
}

/// The alarm a central event raises, if any. `last_seen` is the node the central last placed
/// a robot on.
pub fn of_central_event(
    map: &Map,
    event: &CentralEvent,
    last_seen: &dyn Fn(RobotId) -> Option<NodeIdx>,
) -> Option<Raised> {
    let at = |robot: RobotId| {
        last_seen(robot).map_or_else(String::new, |n| format!(" at {}", node_name(map, n)))
    };
    match event {
        CentralEvent::Alarm {
            robot,
            node,
            since_s,
            t_s,
        } => Some(Raised::new(
            AlarmKind::Stuck,
            Some(*robot),
            format!(
                "{robot} stuck on {}: no step for {:.0} s (since {since_s:.1} s)",
                node_name(map, *node),
                t_s - since_s
            ),
        )),
        CentralEvent::Communication {
            event: CommEvent::Detected { robot, fault, .. },
            ..
        }
        | CentralEvent::Communication {
            event: CommEvent::Extended { robot, fault, .. },
            ..
        } => Some(Raised::new(
            AlarmKind::Lost,
            Some(*robot),
            format!("{robot} lost{}: fault F{fault}", at(*robot)),
        )),
        CentralEvent::Communication {
            event: CommEvent::Merged { robot, into, .. },
            ..
        } => Some(Raised::new(
            AlarmKind::Lost,
            Some(*robot),
            format!("{robot} lost{}: fault F{into}", at(*robot)),
        )),
        CentralEvent::RecoveryImpossible { robot, .. } => Some(Raised::new(
            AlarmKind::NoRecoveryStation,
            Some(*robot),
            format!("{robot} silent with no station to recover to: it waits"),
        )),
        _ => None,
    }
}

/// The alarm two robots touching raises.
pub fn of_contact(a: RobotId, b: RobotId) -> Raised {
    Raised::new(
        AlarmKind::Collision,
        Some(a),
        format!("collision: {a} and {b} touched"),
    )
}

/// The alarms the end of a failed run raises: one per robot that kept it from completing
/// (a collision has raised its own already).
pub fn of_outcome(map: &Map, summary: &RunSummary) -> Vec<Raised> {
    let kind = match summary.outcome {
        Outcome::Complete | Outcome::Collision => return Vec::new(),
        Outcome::Stranded => AlarmKind::Stranded,
        Outcome::Deadlock => AlarmKind::Deadlock,
        Outcome::Timeout => AlarmKind::TimeLimit,
    };
    summary
        .stuck
        .iter()
        // A stranded run names its silent robots; the others were waiting on them.
        .filter(|s| kind != AlarmKind::Stranded || s.reason == StuckReason::Silent)
        .map(|s| {
            Raised::new(
                kind,
                Some(s.robot),
                format!(
                    "run over ({}): {}",
                    summary.outcome.name(),
                    s.describe(map.id(s.node).0)
                ),
            )
        })
        .collect()
}

/// The alarm an attached console raises when its central goes quiet.
pub fn central_link_lost(address: &str, why: &str) -> Raised {
    Raised::new(
        AlarmKind::CentralLinkLost,
        None,
        format!("link to the central at {address} lost: {why}"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::load_mission;
    use std::path::Path;

    fn shop_floor() -> Map {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        load_mission(&root.join("missions/test-a.toml"), None)
            .unwrap()
            .1
    }

    /// The watchdog's alarm and a loss raise alarms naming the robot and where; a step done
    /// raises none.
    #[test]
    fn a_stuck_robot_and_a_loss_raise_alarms_and_progress_does_not() {
        let map = shop_floor();
        let node = map.index_of(crate::map::NodeId(34)).unwrap();
        let stuck = CentralEvent::Alarm {
            t_s: 131.6,
            robot: RobotId(2),
            node,
            since_s: 101.4,
        };
        let raised = of_central_event(&map, &stuck, &|_| None).unwrap();
        assert_eq!(raised.kind, AlarmKind::Stuck);
        assert_eq!(raised.robot, Some(RobotId(2)));
        assert!(raised.text.contains("no step for 30 s"), "{}", raised.text);
        let lost = CentralEvent::Communication {
            t_s: 7.4,
            event: CommEvent::Detected {
                robot: RobotId(1),
                fault: 1,
                nodes: vec![node],
                entry_exit: vec![],
            },
        };
        let raised = of_central_event(&map, &lost, &|_| Some(node)).unwrap();
        assert_eq!(raised.kind, AlarmKind::Lost);
        assert!(raised.text.starts_with("R1 lost at n34"), "{}", raised.text);
        let done = CentralEvent::MissionDone {
            t_s: 9.0,
            robot: RobotId(1),
        };
        assert_eq!(of_central_event(&map, &done, &|_| None), None);
    }

    /// An alarm stays until acknowledged; acknowledging counts only the new ones.
    #[test]
    fn alarms_stay_until_acknowledged() {
        let mut alarms = Alarms::new();
        alarms.raise(1.0, of_contact(RobotId(1), RobotId(2)));
        alarms.raise(2.0, central_link_lost("127.0.0.1:7000", "no state for 3 s"));
        assert_eq!(alarms.unacknowledged(), 2);
        assert_eq!(alarms.acknowledge_all(3.0), 2);
        assert_eq!(alarms.unacknowledged(), 0);
        alarms.raise(4.0, of_contact(RobotId(2), RobotId(3)));
        assert_eq!(alarms.acknowledge_all(5.0), 1);
        assert_eq!(alarms.list()[0].acknowledged_s, Some(3.0));
        assert_eq!(alarms.list()[2].number, 3);
        assert_eq!(
            alarms.counts(),
            vec![(AlarmKind::Collision, 2), (AlarmKind::CentralLinkLost, 1)]
        );
    }
}
