//! TEA* on safe intervals (after Phillips and Likhachev, "SIPP: Safe Interval Path Planning for
//! Dynamic Environments", ICRA 2011): the same search as `search.rs`, over the same time layers,
//! actions and rules, with the waits folded into intervals. A node's safe intervals are the
//! maximal runs of layers at which the robot may stand on it: no earlier-planned robot on it one
//! layer before, at or after (1-robust, `search.rs`), nobody resting on it for good, no robot
//! not yet planned standing on it within the deadlock window. A search state is (goal index,
//! node, heading, safe interval), reached at its earliest layer; a move is tried into every
//! interval of the next node that the robot can enter by waiting where it is first.
//!
//! Every action takes one layer and costs one step, so within one interval the earliest
//! arrival is the best (anything later is reached by waiting), and the search is exactly as
//! optimal as the time-layer one while touching one state per interval instead of one per
//! layer. That equivalence needs every action to cost its duration: the planner uses this
//! search for 1-robust requests whose robot pays no fault cost (thesis eq. 4.2 makes a node
//! dearer than its time), and `search.rs` otherwise.
//!
//! Deterministic: the open list's order is total (`Open`), and labels are made in a fixed order:
//! moves first (interval by interval, earliest first), then the rotations +90, -90, +45, -45.

use super::search::{Failure, Found, Obstacles, Query, NO_NODE, STEP_COST, TURNS};
use crate::geometry::Heading;
use std::collections::BinaryHeap;

/// The end of an interval no robot closes: the node stays free to the end of time.
const NEVER: u32 = u32::MAX;
const NO_LABEL: u32 = u32::MAX;

/// One reached state: a (goal index, node, heading) in one of the node's safe intervals.
#[derive(Clone, Copy)]
struct Label {
    node: u32,
    heading: u8,
    goal_index: u32,
    /// The earliest layer found at which the robot is here.
    arrival: u32,
    /// The interval's last layer (`NEVER`: it has none); with the state it names the interval.
    end: u32,
    parent: u32,
    /// The next label of the same (goal index, node, heading): another interval.
    next: u32,
    closed: bool,
}

/// An open-list entry packed into one integer (the greatest pops first): the lowest f, then
/// the lowest time-free distance to go (the state nearest its goals), then the earliest
/// arrival, then the earliest label. Time-free distance before arrival: the heuristic's wait
/// for the rest node gives many states one f, and among them the one nearest its goals leads
/// (as the highest g does in `search.rs`); for one state, its earliest arrival is expanded
/// first, so a later one seldom has to be reopened.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Open(u128);

impl Open {
    fn new(f: u32, to_go: u32, arrival: u32, label: u32) -> Self {
        Self(
            (u128::from(u32::MAX - f) << 96)
                | (u128::from(u32::MAX - to_go) << 64)
                | (u128::from(u32::MAX - arrival) << 32)
                | u128::from(u32::MAX - label),
        )
    }

    fn arrival(self) -> u32 {
        u32::MAX - (self.0 >> 32) as u32
    }

    fn label(self) -> u32 {
        u32::MAX - self.0 as u32
    }
}

/// Buffers reused across searches; a search allocates only when it reaches more states than
/// any before it.
#[derive(Default)]
pub struct IntervalSearch {
    labels: Vec<Label>,
    /// Per (goal index, node, heading): its first label, valid while `stamp` holds `search`.
    first: Vec<u32>,
    stamp: Vec<u32>,
    search: u32,
    open: BinaryHeap<Open>,
    /// Labels expanded by the last search, found or not.
    pub expansions: u32,
}

/// The floor as one robot's intervals see it.
struct Intervals<'a> {
    obs: &'a Obstacles<'a>,
}

impl Intervals<'_> {
    /// The first layer at or after `t` at which the robot may stand on `n` (`NEVER`: none).
    fn next_free(&self, n: u32, mut t: u32) -> u32 {
        let n = n as usize;
        let passes = self.obs.reservations.passes(n);
        let held = self.obs.reservations.held_from(n);
        let mut i = 0;
        loop {
            if self.obs.pending_starts[n] != 0 && t < self.obs.pending_window {
                t = self.obs.pending_window;
                if t == u32::MAX {
                    return NEVER;
                }
            }
            // A robot resting from layer h: the node is taken at h and, 1-robust, at h - 1.
            if held.is_some_and(|h| t.saturating_add(1) >= h) {
                return NEVER;
            }
            // A robot passing at layer r takes r - 1, r and r + 1.
            i += passes[i..].partition_point(|&r| r.saturating_add(1) < t);
            match passes.get(i) {
                Some(&r) if r.saturating_sub(1) <= t => t = r + 2,
                _ => return t,
            }
        }
    }

    /// The last layer of the safe interval of `n` that holds the free layer `t`.
    fn end(&self, n: u32, t: u32) -> u32 {
        let n = n as usize;
        let passes = self.obs.reservations.passes(n);
        let mut end = NEVER;
        if let Some(h) = self.obs.reservations.held_from(n) {
            end = h.saturating_sub(2);
        }
        let i = passes.partition_point(|&r| r.saturating_add(1) < t);
        if let Some(&r) = passes.get(i) {
            // `t` is free, so this pass is at t + 2 or later.
            end = end.min(r.saturating_sub(2));
        }
        end
    }
}

impl IntervalSearch {
    pub fn search(
        &mut self,
        nodes: usize,
        move_target: &[u32],
        q: &Query,
        obs: &Obstacles,
    ) -> Result<Found, Failure> {
        let intervals = Intervals { obs };
        let last = q.goals.len() - 1;
        let rest_free_from = q.rest_free_from(obs);
        let states = q.goals.len() * nodes * Heading::COUNT;
        if self.first.len() < states {
            self.first.resize(states, NO_LABEL);
            self.stamp.resize(states, 0);
        }
        self.search = self.search.wrapping_add(1);
        if self.search == 0 {
            self.stamp.fill(0);
            self.search = 1;
        }
        self.labels.clear();
        self.open.clear();
        self.expansions = 0;

        let gi0 = q.first_goal_index();
        // The start's interval runs from k = 0, where the robot stands, to the layer before
        // the node is next taken; if it is taken at k = 1, the robot must leave at once.
        let end0 = match intervals.next_free(q.start_node, 1) {
            1 => intervals.end(q.start_node, 1),
            _ => 0,
        };
        let start = Label {
            node: q.start_node,
            heading: q.start_heading.index() as u8,
            goal_index: gi0 as u32,
            arrival: 0,
            end: end0,
            parent: NO_LABEL,
            next: NO_LABEL,
            closed: false,
        };
        if !self.offer(q, rest_free_from, nodes, start) {
            return Err(Failure::Unreachable);
        }
        let mut expansions = 0u32;
        while let Some(open) = self.open.pop() {
            let id = open.label();
            let label = self.labels[id as usize];
            if label.closed || label.arrival != open.arrival() {
                continue;
            }
            self.labels[id as usize].closed = true;
            let (n, h, gi, t) = (
                label.node,
                usize::from(label.heading),
                label.goal_index as usize,
                label.arrival,
            );
            if gi == last && n == q.goals[last] {
                let rest_at = t.max(rest_free_from);
                if rest_at <= label.end {
                    self.expansions = expansions;
                    return Ok(Found {
                        states: self.reconstruct(id, rest_at),
                    });
                }
            }
            expansions += 1;
            if expansions > q.max_expansions {
                self.expansions = expansions;
                return Err(Failure::Expansions);
            }
            if t >= q.horizon {
                continue;
            }
            // Moves: wait here (within this interval) and enter each interval of the next node.
            let headings = if q.rotations { 1 } else { Heading::COUNT };
            let latest = label.end.saturating_add(1).min(q.horizon);
            for turn in 0..headings {
                let mh = (h + turn) % Heading::COUNT;
                let m = move_target[n as usize * Heading::COUNT + mh];
                if m == NO_NODE || (!q.ignore_faults && obs.locked[m as usize]) {
                    continue;
                }
                let goal_index = q.advance(gi, m) as u32;
                let mut arrival = intervals.next_free(m, t + 1);
                while arrival <= latest {
                    let end = intervals.end(m, arrival);
                    let next = Label {
                        node: m,
                        heading: mh as u8,
                        goal_index,
                        arrival,
                        end,
                        parent: id,
                        next: NO_LABEL,
                        closed: false,
                    };
                    self.offer(q, rest_free_from, nodes, next);
                    if end == NEVER {
                        break;
                    }
                    arrival = intervals.next_free(m, end + 1);
                }
            }
            // Rotations on the spot, one layer each, within this interval.
            if q.rotations && t < label.end {
                let turns = if q.diagonal_links || h % 2 == 1 {
                    &TURNS[..]
                } else {
                    &TURNS[..2]
                };
                for &turn in turns {
                    let next = Label {
                        heading: ((h + turn) % Heading::COUNT) as u8,
                        arrival: t + 1,
                        parent: id,
                        next: NO_LABEL,
                        ..label
                    };
                    self.offer(q, rest_free_from, nodes, next);
                }
            }
        }
        self.expansions = expansions;
        Err(Failure::Horizon)
    }

    /// Records `label` unless its interval was reached as early already, and queues it;
    /// `false` if the goals cannot be reached from it within the horizon.
    fn offer(&mut self, q: &Query, rest_free_from: u32, nodes: usize, label: Label) -> bool {
        let (gi, n, h) = (
            label.goal_index as usize,
            label.node,
            usize::from(label.heading),
        );
        let Some(hv) = q.heuristic(rest_free_from, gi, n, h, label.arrival) else {
            return false;
        };
        if label.arrival + hv / STEP_COST > q.horizon {
            return false;
        }
        let key = (gi * nodes + n as usize) * Heading::COUNT + h;
        let head = if self.stamp[key] == self.search {
            self.first[key]
        } else {
            NO_LABEL
        };
        let mut at = head;
        while at != NO_LABEL {
            let known = &mut self.labels[at as usize];
            if known.end == label.end {
                if known.arrival <= label.arrival {
                    return true;
                }
                // An earlier arrival reopens even an expanded label: the heuristic's wait for
                // the rest node depends on the arrival, so among equal f a later arrival (the
                // higher g) may have been expanded first.
                known.arrival = label.arrival;
                known.parent = label.parent;
                known.closed = false;
                break;
            }
            at = known.next;
        }
        if at == NO_LABEL {
            at = self.labels.len() as u32;
            self.labels.push(Label {
                next: head,
                ..label
            });
            self.first[key] = at;
            self.stamp[key] = self.search;
        }
        let g = label.arrival * STEP_COST;
        let weighted =
            (u64::from(hv) * u64::from(q.weight_milli) / 1000).min(u64::from(u32::MAX / 2)) as u32;
        let to_go = q.to_go(gi, n, h);
        self.open.push(Open::new(
            g.saturating_add(weighted),
            to_go,
            label.arrival,
            at,
        ));
        true
    }

    /// The plan layers to label `id`, waits written out, then waiting on the rest node until
    /// `rest_at`.
    fn reconstruct(&self, id: u32, rest_at: u32) -> Vec<(u32, Heading)> {
        let mut chain = vec![id];
        while let Some(&at) = chain.last() {
            match self.labels[at as usize].parent {
                NO_LABEL => break,
                parent => chain.push(parent),
            }
        }
        let mut states: Vec<(u32, Heading)> = Vec::with_capacity(rest_at as usize + 1);
        for &at in chain.iter().rev() {
            let label = self.labels[at as usize];
            if let Some(&wait) = states.last() {
                states.resize(label.arrival as usize, wait);
            }
            states.push((label.node, Heading::wrapping(usize::from(label.heading))));
        }
        if let Some(&rest) = states.last() {
            states.resize(rest_at as usize + 1, rest);
        }
        states
    }
}
