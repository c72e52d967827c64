//! The Communication Supervision Sub-Module (thesis 4.2): it learns, while the fleet works,
//! where on the floor the central loses robots, and maps those fault areas on the graph's
//! nodes.
//!
//! Pure: the Central Control Module tells it when a robot went silent (with the robot's last
//! known node and the nodes its plan still had to visit), when a silent robot is seen again and
//! where connected robots are; it answers with events and with the node states, the locked
//! nodes and the per-node fault probabilities the planner needs.
//!
//! Node states (thesis Figs. 4.5-4.10):
//! - `Unfaulted`: a connected robot was seen on it, so the central can talk to robots there.
//! - `Faulted`: part of a mapped fault: a silent robot was (predicted to be) on it.
//! - `EntryExit`: where a robot was last seen before a fault, or first seen after one.
//! - `Frontier`: a node that is not mapped yet and is a neighbour of a faulted node: the fault
//!   may reach into it, nobody has checked.
//! - `NotMapped`: everything else.
//!
//! A node in several roles shows the first of Faulted, EntryExit, Unfaulted, Frontier.

use crate::map::{Map, NodeIdx};
use crate::mission::RobotId;
use std::collections::BTreeSet;

/// The share of a silent robot's path that must lie in one mapped fault for the two to be
/// merged (thesis 4.2.1: 60 %).
pub const MERGE_SHARE: f64 = 0.6;

/// A robot is on a node from the middle of one link to the middle of the next (thesis Fig.
/// 4.11), so where it went silent, or was heard again, only part of its stay had no radio: the
/// stay counts as half lost, half heard.
const ENTRY_EXIT_LOSS_WEIGHT: f64 = 0.5;

/// A connected robot's current stay on a node, for the fault probability: the share of the
/// stay that counts as heard when it leaves the node (1 from a connected arrival, half when it
/// was heard again on this node after a silence).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stay {
    pub robot: RobotId,
    pub node: NodeIdx,
    pub heard_share: f64,
}

/// Everything the sub-module has learned, as plain data, so the central's journal
/// (`central::journal`) can carry it across a restart: the fault map with its ids, the node
/// states and the counts of eq. 4.2's estimator. The adjacency is the map's and is not in it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CommState {
    /// Per node, whether a connected robot was seen there.
    pub unfaulted: Vec<bool>,
    pub faults: Vec<Fault>,
    /// The id the next new fault gets.
    pub next_id: u32,
    pub lost: Vec<LostRobot>,
    /// Per node, the stays of robots that had no radio.
    pub losses: Vec<f64>,
    /// Per node, the stays of robots that had radio.
    pub visits: Vec<f64>,
    /// Each connected robot's current stay.
    pub stays: Vec<Stay>,
}

/// Why a `CommState` does not fit the map it is restored on.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CommStateError {
    #[error("`{field}` has {len} entries, the map has {nodes} nodes")]
    Length {
        field: &'static str,
        len: usize,
        nodes: usize,
    },
    #[error("`{field}` names node index {index}, the map has {nodes} nodes")]
    Node {
        field: &'static str,
        index: u32,
        nodes: usize,
    },
    #[error("`{field}` holds {value}, not a finite count of at least 0")]
    Count { field: &'static str, value: f64 },
    #[error("fault {id} appears twice, or is not below `next_id` {next_id}")]
    FaultId { id: u32, next_id: u32 },
    #[error("robot R{robot} is lost in fault {fault}, which is not mapped")]
    UnknownFault { robot: RobotId, fault: u32 },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum NodeState {
    NotMapped,
    Unfaulted,
    Faulted,
    EntryExit,
    Frontier,
}

impl NodeState {
    /// The name used in reports (`"node_states"` in `agv run --format json`).
    pub fn name(self) -> &'static str {
        match self {
            NodeState::NotMapped => "not_mapped",
            NodeState::Unfaulted => "unfaulted",
            NodeState::Faulted => "faulted",
            NodeState::EntryExit => "entry_exit",
            NodeState::Frontier => "frontier",
        }
    }
}

/// One mapped communication fault.
#[derive(Clone, Debug, PartialEq)]
pub struct Fault {
    pub id: u32,
    /// Faulted nodes.
    pub nodes: BTreeSet<NodeIdx>,
    pub entry_exit: BTreeSet<NodeIdx>,
    /// Silent robots inside it now.
    pub inside: BTreeSet<RobotId>,
}

/// A robot the central cannot hear.
#[derive(Clone, Debug, PartialEq)]
pub struct LostRobot {
    pub robot: RobotId,
    pub fault: u32,
    /// The node it was last seen on.
    pub entry: NodeIdx,
    /// The nodes it was predicted to cross while silent, in order (its estimate).
    pub path: Vec<NodeIdx>,
    /// The first unfaulted node of its path, where it was expected to come out.
    pub estimated_exit: Option<NodeIdx>,
}

/// What the sub-module did, for the central's replans, reports and the console.
#[derive(Clone, Debug, PartialEq)]
pub enum CommEvent {
    /// A robot went silent: a new fault estimated from its path (thesis Fig. 4.5b-c).
    Detected {
        robot: RobotId,
        fault: u32,
        nodes: Vec<NodeIdx>,
        entry_exit: Vec<NodeIdx>,
    },
    /// A robot went silent at an entry of a mapped fault: the fault grows by its path.
    Extended {
        robot: RobotId,
        fault: u32,
        added: Vec<NodeIdx>,
    },
    /// A robot went silent with most of its path in a mapped fault, or a fault grew into
    /// another (thesis Fig. 4.6): `from` (if any) is gone, its nodes are in `into`.
    Merged {
        robot: RobotId,
        into: u32,
        from: Option<u32>,
        added: Vec<NodeIdx>,
    },
    /// A silent robot was seen again at `exit`; the nodes of its estimate after the exit go
    /// back to not mapped (thesis Fig. 4.5d).
    Corrected {
        robot: RobotId,
        fault: u32,
        exit: NodeIdx,
        removed: Vec<NodeIdx>,
    },
    /// A connected robot was seen on a faulted node: the fault is gone (thesis 4.2.2).
    Removed {
        fault: u32,
        by: RobotId,
        node: NodeIdx,
    },
    /// A connected robot was seen on a faulted node of a fault a silent robot is still in: only
    /// that node leaves the fault.
    Cleared {
        fault: u32,
        by: RobotId,
        node: NodeIdx,
    },
    /// Recovery Mode's path of a silent robot became part of its fault (thesis 5.1).
    RecoveryPathAdded {
        robot: RobotId,
        fault: u32,
        added: Vec<NodeIdx>,
    },
}

/// The fault map and the robots that are silent in it.
#[derive(Clone, Debug, PartialEq)]
pub struct CommunicationSupervisor {
    unfaulted: Vec<bool>,
    faults: Vec<Fault>,
    next_id: u32,
    lost: Vec<LostRobot>,
    /// Per node, the stays of robots that had no radio (entry/exit stays count half).
    losses: Vec<f64>,
    /// Per node, the stays of robots that had radio, credited when the stay ends.
    visits: Vec<f64>,
    /// Each connected robot's current stay.
    stays: Vec<Stay>,
    /// Each node's neighbours, by index.
    adjacency: Vec<Vec<NodeIdx>>,
    /// The losses that may still prove false, and what it takes to undo one of them.
    provisional: Option<Box<Provisional>>,
}

/// A change the central made to the fault map, kept while a loss may still prove false.
#[derive(Clone, Debug, PartialEq)]
enum Change {
    Connected {
        robot: RobotId,
        node: NodeIdx,
    },
    Lost {
        robot: RobotId,
        entry: NodeIdx,
        path: Vec<NodeIdx>,
    },
    RecoveryPath {
        robot: RobotId,
        path: Vec<NodeIdx>,
    },
    Found {
        robot: RobotId,
        exit: NodeIdx,
    },
}

/// Losses that may still be taken back (`take_back`): the state before the first of them and
/// every change since, so that one robot's loss can be undone exactly while the others'
/// losses, and everything the connected robots showed meanwhile, stand. Two robots that go
/// silent together (a late camera frame, a stalled central) are each taken back alone.
#[derive(Clone, Debug, PartialEq)]
struct Provisional {
    before: CommState,
    changes: Vec<Change>,
    /// Each robot whose loss may still prove false, with the index of its `Lost` change.
    pending: std::collections::BTreeMap<RobotId, usize>,
}

fn map_adjacent(adjacency: &[Vec<NodeIdx>], a: NodeIdx, b: NodeIdx) -> bool {
    adjacency.get(a.index()).is_some_and(|ns| ns.contains(&b))
}

impl CommunicationSupervisor {
    pub fn new(map: &Map) -> Self {
        let n = map.node_count();
        Self {
            unfaulted: vec![false; n],
            faults: Vec::new(),
            next_id: 1,
            lost: Vec::new(),
            losses: vec![0.0; n],
            visits: vec![0.0; n],
            stays: Vec::new(),
            adjacency: (0..n)
                .map(|i| map.neighbours(NodeIdx(i as u32)).map(|(m, _)| m).collect())
                .collect(),
            provisional: None,
        }
    }

    /// What the sub-module has learned (see `CommState`). Losses that may still prove false
    /// are in it as losses: a central restored from it can no longer take them back.
    pub fn state(&self) -> CommState {
        CommState {
            unfaulted: self.unfaulted.clone(),
            faults: self.faults.clone(),
            next_id: self.next_id,
            lost: self.lost.clone(),
            losses: self.losses.clone(),
            visits: self.visits.clone(),
            stays: self.stays.clone(),
        }
    }

    /// The sub-module on `map` with what it had learned, checked against the map: every node
    /// index on it, one entry per node, counts finite and not negative, fault ids unique.
    pub fn from_state(map: &Map, state: CommState) -> Result<Self, CommStateError> {
        let supervisor = Self::new(map);
        let nodes = map.node_count();
        for (field, len) in [
            ("unfaulted", state.unfaulted.len()),
            ("losses", state.losses.len()),
            ("visits", state.visits.len()),
        ] {
            if len != nodes {
                return Err(CommStateError::Length { field, len, nodes });
            }
        }
        let check = |field: &'static str, n: &NodeIdx| {
            if n.index() < nodes {
                Ok(())
            } else {
                Err(CommStateError::Node {
                    field,
                    index: n.0,
                    nodes,
                })
            }
        };
        let mut ids = BTreeSet::new();
        for fault in &state.faults {
            fault
                .nodes
                .iter()
                .try_for_each(|n| check("faults.nodes", n))?;
            fault
                .entry_exit
                .iter()
                .try_for_each(|n| check("faults.entry_exit", n))?;
            if fault.id >= state.next_id || !ids.insert(fault.id) {
                return Err(CommStateError::FaultId {
                    id: fault.id,
                    next_id: state.next_id,
                });
            }
        }
        for lost in &state.lost {
            check("lost.entry", &lost.entry)?;
            lost.path.iter().try_for_each(|n| check("lost.path", n))?;
            lost.estimated_exit
                .iter()
                .try_for_each(|n| check("lost.estimated_exit", n))?;
            if !ids.contains(&lost.fault) {
                return Err(CommStateError::UnknownFault {
                    robot: lost.robot,
                    fault: lost.fault,
                });
            }
        }
        for stay in &state.stays {
            check("stays.node", &stay.node)?;
        }
        let counts = state
            .losses
            .iter()
            .map(|v| ("losses", *v))
            .chain(state.visits.iter().map(|v| ("visits", *v)))
            .chain(
                state
                    .stays
                    .iter()
                    .map(|s| ("stays.heard_share", s.heard_share)),
            );
        for (field, value) in counts {
            if !(value.is_finite() && value >= 0.0) {
                return Err(CommStateError::Count { field, value });
            }
        }
        Ok(Self::with_state(supervisor.adjacency, state))
    }

    /// The sub-module with `state` on a map of this `adjacency`, unchecked: for states it made
    /// itself (`from_state` checks the others first).
    fn with_state(adjacency: Vec<Vec<NodeIdx>>, state: CommState) -> Self {
        Self {
            unfaulted: state.unfaulted,
            faults: state.faults,
            next_id: state.next_id,
            lost: state.lost,
            losses: state.losses,
            visits: state.visits,
            stays: state.stays,
            adjacency,
            provisional: None,
        }
    }

    pub fn faults(&self) -> &[Fault] {
        &self.faults
    }

    pub fn lost(&self) -> &[LostRobot] {
        &self.lost
    }

    pub fn is_lost(&self, robot: RobotId) -> bool {
        self.lost.iter().any(|l| l.robot == robot)
    }

    pub fn any_lost(&self) -> bool {
        !self.lost.is_empty()
    }

    pub fn fault(&self, id: u32) -> Option<&Fault> {
        self.faults.iter().find(|f| f.id == id)
    }

    /// The state of every node (see the module doc for the order of precedence).
    pub fn node_states(&self, map: &Map) -> Vec<NodeState> {
        let mut states: Vec<NodeState> = self
            .unfaulted
            .iter()
            .map(|&u| {
                if u {
                    NodeState::Unfaulted
                } else {
                    NodeState::NotMapped
                }
            })
            .collect();
        for fault in &self.faults {
            for n in &fault.nodes {
                for (m, _) in map.neighbours(*n) {
                    if states[m.index()] == NodeState::NotMapped {
                        states[m.index()] = NodeState::Frontier;
                    }
                }
            }
        }
        for fault in &self.faults {
            for n in &fault.entry_exit {
                states[n.index()] = NodeState::EntryExit;
            }
        }
        for fault in &self.faults {
            for n in &fault.nodes {
                states[n.index()] = NodeState::Faulted;
            }
        }
        states
    }

    /// Every faulted node of every mapped fault.
    pub fn faulted_nodes(&self) -> BTreeSet<NodeIdx> {
        self.faults
            .iter()
            .flat_map(|f| f.nodes.iter().copied())
            .collect()
    }

    /// Nodes other robots may not enter: every faulted node of a fault a silent robot is in
    /// (thesis 4.2.1: "the estimated location of the fault is locked"), sorted.
    pub fn locked_nodes(&self) -> Vec<NodeIdx> {
        let mut locked = BTreeSet::new();
        for fault in self.faults.iter().filter(|f| !f.inside.is_empty()) {
            locked.extend(fault.nodes.iter().copied());
        }
        locked.into_iter().collect()
    }

    /// The entry/exit nodes of the faults a silent robot is in, sorted.
    pub fn locked_entries(&self) -> Vec<NodeIdx> {
        let mut entries = BTreeSet::new();
        for fault in self.faults.iter().filter(|f| !f.inside.is_empty()) {
            entries.extend(fault.entry_exit.iter().copied());
        }
        entries.into_iter().collect()
    }

    /// Per node, the estimated probability of losing a robot there (eq. 4.2's `prob`): the
    /// stays on it without radio over all its finished stays. A stay is one robot's time on the
    /// node's area (Fig. 4.11); one that ended or began in silence counts half each way, so a
    /// passage that went silent is never also counted as a connected one. It keeps a node's
    /// history after its fault is removed (thesis 4.2.3).
    pub fn fault_probability(&self) -> Vec<f64> {
        self.losses
            .iter()
            .zip(&self.visits)
            .map(|(&l, &v)| if l > 0.0 { l / (l + v) } else { 0.0 })
            .collect()
    }

    /// A connected robot is on `node` (a fresh localisation). The node has communication:
    /// it is unfaulted, and a fault that had it as faulted is wrong or gone (thesis 4.2.2).
    pub fn observe_connected(&mut self, robot: RobotId, node: NodeIdx) -> Vec<CommEvent> {
        if self.on_map(&[node]) {
            self.record(Change::Connected { robot, node });
        }
        self.apply_connected(robot, node)
    }

    /// `robot` went silent; it was last seen on `entry` and its plan still had to visit `path`
    /// (in order, the entry itself excluded). Estimates the fault and associates it with the
    /// mapped ones (thesis 4.2.1). The loss may still prove false (`take_back`) until the
    /// central `settle`s it.
    pub fn robot_lost(
        &mut self,
        robot: RobotId,
        entry: NodeIdx,
        path: &[NodeIdx],
    ) -> Vec<CommEvent> {
        if self.is_lost(robot) || !self.on_map(&[entry]) || !self.on_map(path) {
            return Vec::new();
        }
        let state = self.provisional.is_none().then(|| self.state());
        let provisional = self.provisional.get_or_insert_with(|| {
            Box::new(Provisional {
                before: state.unwrap_or_default(),
                changes: Vec::new(),
                pending: Default::default(),
            })
        });
        provisional.pending.insert(robot, provisional.changes.len());
        provisional.changes.push(Change::Lost {
            robot,
            entry,
            path: path.to_vec(),
        });
        let events = self.apply_lost(robot, entry, path);
        if !self.is_lost(robot) {
            // Not a loss after all (a node off the map): nothing to take back.
            self.settle(robot);
        }
        events
    }

    /// Recovery Mode gave the silent `robot` a new path (thesis 5.1): its nodes that are not
    /// known to have communication join the robot's fault.
    pub fn add_recovery_path(&mut self, robot: RobotId, path: &[NodeIdx]) -> Vec<CommEvent> {
        if self.is_lost(robot) && self.on_map(path) {
            self.record(Change::RecoveryPath {
                robot,
                path: path.to_vec(),
            });
        }
        self.apply_recovery_path(robot, path)
    }

    /// The silent `robot` is seen again, on `exit`. Corrects its fault (thesis 4.2.1, Fig.
    /// 4.5d): the nodes of its estimate after the exit go back to not mapped, the exit becomes
    /// an entry/exit node; the nodes it crossed while silent count as lost stays. Its loss is
    /// settled first: it was a fault, not lost datagrams.
    pub fn robot_found(&mut self, robot: RobotId, exit: NodeIdx) -> Vec<CommEvent> {
        self.settle(robot);
        if self.is_lost(robot) && self.on_map(&[exit]) {
            self.record(Change::Found { robot, exit });
        }
        self.apply_found(robot, exit)
    }

    /// `robot`'s loss can no longer prove false (it stayed silent too long, or Recovery Mode
    /// moved it): it stands, and is never taken back.
    pub fn settle(&mut self, robot: RobotId) {
        if let Some(provisional) = &mut self.provisional {
            provisional.pending.remove(&robot);
            if provisional.pending.is_empty() {
                self.provisional = None;
            }
        }
    }

    /// Whether `robot`'s loss may still be taken back.
    pub fn is_provisional(&self, robot: RobotId) -> bool {
        self.provisional
            .as_ref()
            .is_some_and(|p| p.pending.contains_key(&robot))
    }

    /// `robot`, silent, is heard again on `node` so soon that it never left radio: its loss
    /// was lost datagrams, not a fault. The fault map becomes what it would be had the robot
    /// never been lost (every other change since stands, other robots' losses too), and the
    /// robot is seen connected on `node`. `None` if its loss is not provisional.
    pub fn take_back(&mut self, robot: RobotId, node: NodeIdx) -> Option<Vec<CommEvent>> {
        let provisional = self.provisional.take()?;
        let Some(&lost_at) = provisional.pending.get(&robot) else {
            self.provisional = Some(provisional);
            return None;
        };
        let Provisional {
            before,
            changes,
            pending,
        } = *provisional;
        let mut rebuilt = Self::with_state(std::mem::take(&mut self.adjacency), before.clone());
        // Replayed without the loss and what followed from it; indices of the other pending
        // losses shift past the dropped changes.
        let mut kept = Vec::with_capacity(changes.len());
        let mut new_index = vec![0; changes.len()];
        for (i, change) in changes.into_iter().enumerate() {
            let from_this_loss = i == lost_at
                || (i > lost_at
                    && matches!(&change, Change::RecoveryPath { robot: r, .. } if *r == robot));
            new_index[i] = kept.len();
            if from_this_loss {
                continue;
            }
            rebuilt.apply(&change);
            kept.push(change);
        }
        let pending: std::collections::BTreeMap<RobotId, usize> = pending
            .into_iter()
            .filter(|(r, _)| *r != robot)
            .map(|(r, at)| (r, new_index[at]))
            .collect();
        if !pending.is_empty() {
            rebuilt.provisional = Some(Box::new(Provisional {
                before,
                changes: kept,
                pending,
            }));
        }
        *self = rebuilt;
        Some(self.observe_connected(robot, node))
    }

    fn on_map(&self, nodes: &[NodeIdx]) -> bool {
        nodes.iter().all(|n| n.index() < self.unfaulted.len())
    }

    /// Keeps `change` while some loss may still be taken back.
    fn record(&mut self, change: Change) {
        if let Some(provisional) = &mut self.provisional {
            provisional.changes.push(change);
        }
    }

    fn apply(&mut self, change: &Change) {
        // The events were told when the change was first made.
        let _ = match change {
            Change::Connected { robot, node } => self.apply_connected(*robot, *node),
            Change::Lost { robot, entry, path } => self.apply_lost(*robot, *entry, path),
            Change::RecoveryPath { robot, path } => self.apply_recovery_path(*robot, path),
            Change::Found { robot, exit } => self.apply_found(*robot, *exit),
        };
    }

    fn apply_connected(&mut self, robot: RobotId, node: NodeIdx) -> Vec<CommEvent> {
        if node.index() >= self.unfaulted.len() {
            return Vec::new();
        }
        self.unfaulted[node.index()] = true;
        match self.stays.iter_mut().find(|s| s.robot == robot) {
            Some(stay) if stay.node == node => {}
            Some(stay) => {
                // It left its last node with radio: that stay was heard.
                self.visits[stay.node.index()] += stay.heard_share;
                *stay = Stay {
                    robot,
                    node,
                    heard_share: 1.0,
                };
            }
            None => self.stays.push(Stay {
                robot,
                node,
                heard_share: 1.0,
            }),
        }
        let mut events = Vec::new();
        let Some(i) = self.faults.iter().position(|f| f.nodes.contains(&node)) else {
            return events;
        };
        let fault = &mut self.faults[i];
        if fault.inside.is_empty() {
            // Thesis 4.2.2: the whole fault goes; its faulted nodes are not mapped again, this
            // node is unfaulted and the entry/exit nodes stay unfaulted.
            for n in &fault.entry_exit {
                self.unfaulted[n.index()] = true;
            }
            events.push(CommEvent::Removed {
                fault: fault.id,
                by: robot,
                node,
            });
            self.faults.remove(i);
        } else {
            // A silent robot is still inside: keep the rest of the fault locked around it.
            fault.nodes.remove(&node);
            events.push(CommEvent::Cleared {
                fault: fault.id,
                by: robot,
                node,
            });
        }
        events
    }

    fn apply_lost(&mut self, robot: RobotId, entry: NodeIdx, path: &[NodeIdx]) -> Vec<CommEvent> {
        let n = self.unfaulted.len();
        if self.is_lost(robot) || entry.index() >= n || path.iter().any(|p| p.index() >= n) {
            return Vec::new();
        }
        // Its stay on the node it was last heard on ends in silence: half lost, and the heard
        // part of it, if any is left, counts as heard.
        if let Some(i) = self.stays.iter().position(|s| s.robot == robot) {
            let stay = self.stays.swap_remove(i);
            self.losses[stay.node.index()] += ENTRY_EXIT_LOSS_WEIGHT;
            self.visits[stay.node.index()] += (stay.heard_share - ENTRY_EXIT_LOSS_WEIGHT).max(0.0);
        }
        // The estimate: the path up to the first node known to have communication.
        let mut estimate = Vec::new();
        let mut exit = None;
        for &n in path {
            if n == entry || estimate.contains(&n) {
                continue;
            }
            if self.unfaulted[n.index()] {
                exit = Some(n);
                break;
            }
            estimate.push(n);
        }
        if estimate.is_empty() {
            match path.iter().find(|n| **n != entry) {
                // The robot is silent on its way to the next node, so that node cannot be
                // trusted, whatever an earlier robot saw there (a node's area is not all in
                // or out of a fault, Fig. 4.11).
                Some(&next) => {
                    self.unfaulted[next.index()] = false;
                    exit = path
                        .iter()
                        .copied()
                        .find(|n| *n != entry && *n != next && self.unfaulted[n.index()]);
                    estimate.push(next);
                }
                // Silent where it stands (it never moved, or it rests here): its own node.
                None => {
                    self.unfaulted[entry.index()] = false;
                    estimate.push(entry);
                }
            }
        }
        let in_fault = |f: &Fault| estimate.iter().filter(|n| f.nodes.contains(n)).count();
        let mut events = Vec::new();
        let fault_id = if let Some(f) = self
            .faults
            .iter_mut()
            .find(|f| f.entry_exit.contains(&entry) || f.nodes.contains(&entry))
        {
            // Thesis 4.2.1: entered through an entry of a mapped fault: extend it.
            let added: Vec<NodeIdx> = estimate
                .iter()
                .copied()
                .filter(|n| f.nodes.insert(*n))
                .collect();
            f.entry_exit.extend(exit);
            if !f.nodes.contains(&entry) {
                f.entry_exit.insert(entry);
            }
            f.inside.insert(robot);
            events.push(CommEvent::Extended {
                robot,
                fault: f.id,
                added,
            });
            f.id
        } else if let Some(f) = self.faults.iter_mut().find(|f| {
            !estimate.is_empty() && in_fault(f) as f64 >= MERGE_SHARE * estimate.len() as f64
        }) {
            // Thesis 4.2.1: most of the path lies in a mapped fault: merge the path into it.
            let added: Vec<NodeIdx> = estimate
                .iter()
                .copied()
                .filter(|n| f.nodes.insert(*n))
                .collect();
            f.entry_exit.insert(entry);
            f.entry_exit.extend(exit);
            f.inside.insert(robot);
            events.push(CommEvent::Merged {
                robot,
                into: f.id,
                from: None,
                added,
            });
            f.id
        } else {
            let id = self.next_id;
            self.next_id += 1;
            let mut entry_exit: BTreeSet<NodeIdx> = exit.into_iter().collect();
            if !estimate.contains(&entry) {
                entry_exit.insert(entry);
            }
            events.push(CommEvent::Detected {
                robot,
                fault: id,
                nodes: estimate.clone(),
                entry_exit: entry_exit.iter().copied().collect(),
            });
            self.faults.push(Fault {
                id,
                nodes: estimate.iter().copied().collect(),
                entry_exit,
                inside: BTreeSet::from([robot]),
            });
            id
        };
        self.lost.push(LostRobot {
            robot,
            fault: fault_id,
            entry,
            path: estimate,
            estimated_exit: exit,
        });
        events.extend(self.merge_overlapping(robot, fault_id));
        events
    }

    fn apply_recovery_path(&mut self, robot: RobotId, path: &[NodeIdx]) -> Vec<CommEvent> {
        if path.iter().any(|p| p.index() >= self.unfaulted.len()) {
            return Vec::new();
        }
        let Some(lost) = self.lost.iter_mut().find(|l| l.robot == robot) else {
            return Vec::new();
        };
        let Some(f) = self.faults.iter_mut().find(|f| f.id == lost.fault) else {
            return Vec::new();
        };
        let mut added = Vec::new();
        for &n in path {
            if !self.unfaulted[n.index()] && f.nodes.insert(n) {
                added.push(n);
            }
            if !lost.path.contains(&n) {
                lost.path.push(n);
            }
        }
        let fault = f.id;
        let mut events = vec![CommEvent::RecoveryPathAdded {
            robot,
            fault,
            added,
        }];
        events.extend(self.merge_overlapping(robot, fault));
        events
    }

    fn apply_found(&mut self, robot: RobotId, exit: NodeIdx) -> Vec<CommEvent> {
        if exit.index() >= self.unfaulted.len() {
            return Vec::new();
        }
        let Some(i) = self.lost.iter().position(|l| l.robot == robot) else {
            return Vec::new();
        };
        let lost = self.lost.remove(i);
        let Some(fi) = self.faults.iter().position(|f| f.id == lost.fault) else {
            return Vec::new();
        };
        let exit_at = lost.path.iter().position(|n| *n == exit);
        let (crossed, beyond): (&[NodeIdx], &[NodeIdx]) = match exit_at {
            Some(at) => (&lost.path[..at], &lost.path[at + 1..]),
            // Out where it was expected: it crossed the whole estimate.
            None if lost.estimated_exit == Some(exit) => (&lost.path[..], &[]),
            None if lost.path.is_empty() => (&[], &[]),
            // Heard again where it went silent: it never got into the next node's area.
            None if exit == lost.entry => (&[], &lost.path[..]),
            // Off its predicted path: it came out next to the last estimate node that borders
            // the exit; if none borders it, it got no farther than the first.
            None => {
                let last = lost
                    .path
                    .iter()
                    .rposition(|n| map_adjacent(&self.adjacency, *n, exit))
                    .unwrap_or(0);
                (&lost.path[..=last], &lost.path[last + 1..])
            }
        };
        let fault = &mut self.faults[fi];
        let mut removed = Vec::new();
        for n in beyond.iter().chain(std::iter::once(&exit)) {
            // Nodes another silent robot of this fault still has to cross stay faulted.
            let still_needed = self
                .lost
                .iter()
                .any(|l| l.fault == fault.id && l.path.contains(n));
            if fault.nodes.contains(n) && (!still_needed || *n == exit) && fault.nodes.remove(n) {
                removed.push(*n);
            }
        }
        fault.entry_exit.insert(exit);
        fault.entry_exit.insert(lost.entry);
        for n in &fault.entry_exit {
            fault.nodes.remove(n);
        }
        fault.inside.remove(&robot);
        // The exit it was expected at is no entry/exit of the corrected fault unless the fault
        // still reaches it or another silent robot expects to leave there.
        if let Some(expected) = lost.estimated_exit.filter(|e| *e != exit) {
            let still_expected = self
                .lost
                .iter()
                .any(|l| l.estimated_exit == Some(expected) || l.entry == expected);
            if !still_expected
                && !fault
                    .nodes
                    .iter()
                    .any(|n| map_adjacent(&self.adjacency, *n, expected))
            {
                fault.entry_exit.remove(&expected);
            }
        }
        let fault_id = fault.id;
        self.unfaulted[exit.index()] = true;
        for n in crossed {
            if fault.nodes.contains(n) {
                self.losses[n.index()] += 1.0;
            }
        }
        // Heard again part way through its stay on the exit: half of that stay was silent.
        self.losses[exit.index()] += ENTRY_EXIT_LOSS_WEIGHT;
        self.stays.retain(|s| s.robot != robot);
        self.stays.push(Stay {
            robot,
            node: exit,
            heard_share: 1.0 - ENTRY_EXIT_LOSS_WEIGHT,
        });
        // The exit node itself was estimated faulted but has communication: not a removal of
        // a mapped node, so it is not reported among `removed`.
        removed.retain(|n| *n != exit);
        let events = vec![CommEvent::Corrected {
            robot,
            fault: fault_id,
            exit,
            removed,
        }];
        if self.faults[fi].nodes.is_empty() && self.faults[fi].inside.is_empty() {
            self.faults.remove(fi);
        }
        events
    }

    /// Faults that came to share a faulted node are one fault (thesis Fig. 4.6).
    fn merge_overlapping(&mut self, robot: RobotId, into: u32) -> Vec<CommEvent> {
        let mut events = Vec::new();
        loop {
            let Some(target) = self.faults.iter().position(|f| f.id == into) else {
                return events;
            };
            let other = self.faults.iter().position(|f| {
                f.id != into
                    && f.nodes
                        .intersection(&self.faults[target].nodes)
                        .next()
                        .is_some()
            });
            let Some(other) = other else {
                return events;
            };
            let absorbed = self.faults.remove(other);
            let target = self
                .faults
                .iter_mut()
                .find(|f| f.id == into)
                .expect("present");
            let added: Vec<NodeIdx> = absorbed
                .nodes
                .iter()
                .copied()
                .filter(|n| target.nodes.insert(*n))
                .collect();
            target
                .entry_exit
                .extend(absorbed.entry_exit.iter().copied());
            let faulted = target.nodes.clone();
            target.entry_exit.retain(|n| !faulted.contains(n));
            target.inside.extend(absorbed.inside.iter().copied());
            for l in self.lost.iter_mut().filter(|l| l.fault == absorbed.id) {
                l.fault = into;
            }
            events.push(CommEvent::Merged {
                robot,
                into,
                from: Some(absorbed.id),
                added,
            });
        }
    }
}

#[cfg(test)]
#[path = "communication_tests.rs"]
mod tests;
