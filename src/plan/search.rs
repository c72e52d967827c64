//! One robot's TEA* search over (node, heading, goal index, time layer k) (thesis 2.2.2.2,
//! 4.2.3). Every action takes exactly one layer: wait, rotate by 45 or 90 degrees, or move along
//! the link the heading points at. A mission with several workstations is one time-continuous
//! search: the goal index advances when the robot reaches the next workstation, so the plan is
//! optimal over the whole goal sequence, not per leg.
//!
//! Costs are integers in thousandths of a step so that ties, and so plans, are exact and
//! reproducible: each action costs `STEP_COST`, and moving into node n adds
//! `COST x p(n)` (thesis eq. 4.2) unless the robot ignores faults (Recovery Mode).
//!
//! Tie-breaking, which makes plans deterministic: the open list pops the lowest f; among equal
//! f the highest g (the state closest to its goal); among those the state pushed first. States
//! are pushed in the fixed action order move, rotate +90, rotate -90, rotate +45, rotate -45,
//! wait.

use super::heuristic::UNREACHABLE;
use super::reservation::Reservations;
use crate::geometry::Heading;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The cost of one plan step, in thousandths.
pub const STEP_COST: u32 = 1000;
/// Marks "no neighbour in this direction" in the move table.
pub const NO_NODE: u32 = u32::MAX;
const NO_PARENT: u32 = u32::MAX;
/// Rotations in push order: +90, -90, +45, -45 degrees (counter-clockwise positive).
const TURNS: [usize; 4] = [2, 6, 1, 7];

#[derive(Clone, Copy, Default)]
struct Slot {
    stamp: u32,
    closed: bool,
    g: u32,
    parent: u32,
}

#[derive(PartialEq, Eq)]
struct Open {
    f: u32,
    g: u32,
    seq: u32,
    state: u32,
}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // BinaryHeap pops the greatest: lowest f, then highest g, then earliest push.
        other
            .f
            .cmp(&self.f)
            .then(self.g.cmp(&other.g))
            .then(other.seq.cmp(&self.seq))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Buffers reused across searches so that a search allocates only when it reaches deeper time
/// layers than any search before it.
#[derive(Default)]
pub struct Scratch {
    slots: Vec<Slot>,
    stamp: u32,
    open: BinaryHeap<Open>,
}

/// What the other robots and the fault map make of the floor for this search.
pub struct Obstacles<'a> {
    pub reservations: &'a Reservations,
    /// Per node: robots not yet planned that stand there now; obstacles for the first layers
    /// only, the thesis's deadlock rule (2.2.2.2).
    pub pending_starts: &'a [u16],
    /// Layers `k < pending_window` at which `pending_starts` block (2 in the thesis).
    pub pending_window: u32,
    /// Fault areas locked by the Communication Supervision: immovable obstacles.
    pub locked: &'a [bool],
    /// Per node: COST x p(n) in thousandths of a step (thesis eq. 4.2).
    pub fault_extra: &'a [u32],
}

/// One robot's search problem.
pub struct Query<'a> {
    pub start_node: u32,
    pub start_heading: Heading,
    /// Workstations in order, then the rest station (never empty).
    pub goals: &'a [u32],
    /// Per goal: the heuristic table (`node * 8 + heading`).
    pub tables: &'a [&'a [u16]],
    /// Per goal index: the lower bound of the steps between the remaining goals after it.
    pub chain: &'a [u32],
    pub ignore_faults: bool,
    pub horizon: u32,
    pub max_expansions: u32,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Failure {
    /// No sequence of moves reaches the goals at all.
    Unreachable,
    /// Every state up to the horizon was tried.
    Horizon,
    /// The expansion bound was hit first.
    Expansions,
}

pub struct Found {
    /// (node, heading) at k = 0, 1, ..., arrival at the rest station.
    pub states: Vec<(u32, Heading)>,
    pub expansions: u32,
}

impl Scratch {
    pub fn search(
        &mut self,
        nodes: usize,
        move_target: &[u32],
        q: &Query,
        obs: &Obstacles,
    ) -> Result<Found, Failure> {
        let goal_count = q.goals.len();
        let layer = goal_count * nodes * Heading::COUNT;
        let index = |k: u32, gi: usize, n: u32, h: usize| {
            ((k as usize * goal_count + gi) * nodes + n as usize) * Heading::COUNT + h
        };
        let last = goal_count - 1;
        let advance = |mut gi: usize, n: u32| {
            while gi < last && q.goals[gi] == n {
                gi += 1;
            }
            gi
        };
        let heuristic = |gi: usize, n: u32, h: usize| {
            let d = q.tables[gi][n as usize * Heading::COUNT + h];
            (d != UNREACHABLE).then(|| (u32::from(d) + q.chain[gi]) * STEP_COST)
        };

        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.slots.fill(Slot::default());
            self.stamp = 1;
        }
        self.open.clear();
        let mut seq = 0u32;

        let gi0 = advance(0, q.start_node);
        let Some(h0) = heuristic(gi0, q.start_node, q.start_heading.index()) else {
            return Err(Failure::Unreachable);
        };
        let s0 = index(0, gi0, q.start_node, q.start_heading.index());
        self.ensure(s0, layer);
        self.slots[s0] = Slot {
            stamp: self.stamp,
            closed: false,
            g: 0,
            parent: NO_PARENT,
        };
        self.open.push(Open {
            f: h0,
            g: 0,
            seq,
            state: s0 as u32,
        });

        let free = |n: u32, k: u32| {
            obs.reservations.is_free(n as usize, k)
                && (k >= obs.pending_window || obs.pending_starts[n as usize] == 0)
        };
        let mut expansions = 0u32;
        while let Some(Open { g, state, .. }) = self.open.pop() {
            let s = state as usize;
            let slot = self.slots[s];
            if slot.closed || slot.g != g {
                continue;
            }
            self.slots[s].closed = true;
            let h = s % Heading::COUNT;
            let n = ((s / Heading::COUNT) % nodes) as u32;
            let gi = (s / (Heading::COUNT * nodes)) % goal_count;
            let k = (s / layer) as u32;
            if gi == last && n == q.goals[last] && k >= obs.reservations.free_from(n as usize) {
                return Ok(Found {
                    states: self.reconstruct(s, nodes),
                    expansions,
                });
            }
            expansions += 1;
            if expansions > q.max_expansions {
                return Err(Failure::Expansions);
            }
            if k >= q.horizon {
                continue;
            }
            let k1 = k + 1;
            let mut push = |scratch: &mut Scratch, gi: usize, n: u32, h: usize, cost: u32| {
                let Some(hv) = heuristic(gi, n, h) else {
                    return;
                };
                let t = index(k1, gi, n, h);
                scratch.ensure(t, layer);
                let ng = g + cost;
                let slot = &mut scratch.slots[t];
                if slot.stamp == scratch.stamp && (slot.closed || slot.g <= ng) {
                    return;
                }
                *slot = Slot {
                    stamp: scratch.stamp,
                    closed: false,
                    g: ng,
                    parent: state,
                };
                seq += 1;
                scratch.open.push(Open {
                    f: ng + hv,
                    g: ng,
                    seq,
                    state: t as u32,
                });
            };
            let m = move_target[n as usize * Heading::COUNT + h];
            if m != NO_NODE
                && (q.ignore_faults || !obs.locked[m as usize])
                && free(m, k1)
                && !obs.reservations.is_swap(n as usize, m as usize, k)
            {
                let extra = if q.ignore_faults {
                    0
                } else {
                    obs.fault_extra[m as usize]
                };
                push(self, advance(gi, m), m, h, STEP_COST + extra);
            }
            if free(n, k1) {
                for turn in TURNS {
                    push(self, gi, n, (h + turn) % Heading::COUNT, STEP_COST);
                }
                push(self, gi, n, h, STEP_COST);
            }
        }
        Err(Failure::Horizon)
    }

    fn ensure(&mut self, state: usize, layer: usize) {
        if state >= self.slots.len() {
            // Grow by whole layers, at least doubling, so deep searches resize rarely.
            let layers = (state / layer + 1).max(self.slots.len() / layer.max(1) * 2);
            self.slots.resize(layers * layer, Slot::default());
        }
    }

    fn reconstruct(&self, mut s: usize, nodes: usize) -> Vec<(u32, Heading)> {
        let mut states = Vec::new();
        loop {
            let h = s % Heading::COUNT;
            let n = ((s / Heading::COUNT) % nodes) as u32;
            states.push((n, Heading::wrapping(h)));
            let parent = self.slots[s].parent;
            if parent == NO_PARENT {
                break;
            }
            s = parent as usize;
        }
        states.reverse();
        states
    }
}
