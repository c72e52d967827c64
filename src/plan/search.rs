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
use rustc_hash::FxHashMap;
use std::collections::BinaryHeap;

/// The cost of one plan step, in thousandths.
pub const STEP_COST: u32 = 1000;
/// Marks "no neighbour in this direction" in the move table.
pub const NO_NODE: u32 = u32::MAX;
const NO_PARENT: u32 = u32::MAX;
/// Rotations in push order: +90, -90, +45, -45 degrees (counter-clockwise positive).
pub(super) const TURNS: [usize; 4] = [2, 6, 1, 7];

/// One reached search state. The states a search touches are few (thousands) next to the
/// space-time it could touch (millions), so they live in a compact arena behind a hash index:
/// every lookup stays in cache.
#[derive(Clone, Copy)]
struct Record {
    /// `(k << 32) | (goal index * nodes + node) * 8 + heading`.
    state: u64,
    g: u32,
    /// Index of the parent record, `NO_PARENT` for the start.
    parent: u32,
    closed: bool,
}

/// An open-list entry packed into one integer, so that the heap compares with one instruction:
/// the greatest key pops first, which is the lowest f, then the highest g, then the earliest
/// push (thesis-independent tie-breaking, documented at the top of this file).
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Open(u128);

impl Open {
    fn new(f: u32, g: u32, seq: u32, record: u32) -> Self {
        let key = (u128::from(u32::MAX - f) << 96)
            | (u128::from(g) << 64)
            | (u128::from(u32::MAX - seq) << 32);
        Self(key | u128::from(record))
    }

    fn g(self) -> u32 {
        (self.0 >> 64) as u32
    }

    fn record(self) -> u32 {
        self.0 as u32
    }
}

/// Buffers reused across searches so that a search allocates only when it touches more states
/// than any search before it.
#[derive(Default)]
pub struct Scratch {
    records: Vec<Record>,
    index: FxHashMap<u64, u32>,
    open: BinaryHeap<Open>,
    /// States expanded by the last search, found or not.
    pub expansions: u32,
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
    /// f = g + weight x h, in thousandths; 1000 is plain (optimal) A*.
    pub weight_milli: u32,
    /// Occupancy must be free one layer either side too (see `free` in `search`).
    pub one_step_robust: bool,
    /// Whether any link of the map is diagonal. If none is, a 45-degree turn from an axis
    /// heading only leads to headings that cannot move, and two of them cost what one 90-degree
    /// turn does, so the search skips them: half the rotation branching, the same plans.
    pub diagonal_links: bool,
    /// Turning on the spot takes steps (the thesis's robots, always in the product). Off, a
    /// robot moves along any of its node's links in one step and no rotation is planned: only
    /// for side-by-side figures with planners that have no headings (`agv bench mapf`).
    pub rotations: bool,
}

impl Query<'_> {
    /// The goal index after the goals reached from `gi` by arriving at node `n` (a goal
    /// repeated in a row counts at one arrival).
    pub fn advance(&self, mut gi: usize, n: u32) -> usize {
        while gi + 1 < self.goals.len() && self.goals[gi] == n {
            gi += 1;
        }
        gi
    }

    /// The goal index at the start.
    pub fn first_goal_index(&self) -> usize {
        self.advance(0, self.start_node)
    }

    /// The first layer at which the robot may rest on its last goal for good: the node is held
    /// by no earlier robot from then on (and, 1-robust, not one layer before either).
    pub fn rest_free_from(&self, obs: &Obstacles) -> u32 {
        match obs
            .reservations
            .free_from(self.goals[self.goals.len() - 1] as usize)
        {
            0 => 0,
            t if self.one_step_robust => t + 1,
            t => t,
        }
    }

    /// The time-free steps from (goal index, node, heading) through the remaining goals.
    #[inline]
    pub fn to_go(&self, gi: usize, n: u32, h: usize) -> u32 {
        u32::from(self.tables[gi][n as usize * Heading::COUNT + h]) + self.chain[gi]
    }

    /// A consistent lower bound on the cost to go from (goal index, node, heading) at layer
    /// `k`, in thousandths: the larger of the time-free steps to the remaining goals and the
    /// wait for the rest node. Without the second term a robot that must wait for its rest node
    /// would make A* expand every detour that fits in the wait.
    #[inline]
    pub fn heuristic(
        &self,
        rest_free_from: u32,
        gi: usize,
        n: u32,
        h: usize,
        k: u32,
    ) -> Option<u32> {
        let d = self.tables[gi][n as usize * Heading::COUNT + h];
        (d != UNREACHABLE).then(|| {
            (u32::from(d) + self.chain[gi]).max(rest_free_from.saturating_sub(k)) * STEP_COST
        })
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Failure {
    /// A goal is held for good by a robot planned earlier before this robot can get there.
    GoalHeld,
    /// Robots resting for good (or locks) cut every way to a goal.
    WalledOff,
    /// No sequence of moves reaches the goals at all.
    Unreachable,
    /// Every state up to the horizon was tried.
    Horizon,
    /// The expansion bound was hit first.
    Expansions,
}

/// The checks that fail a robot's search before it starts, whichever search runs: buffers for
/// the walled-off flood, reused across robots.
#[derive(Default)]
pub struct Prechecks {
    /// Per node: the walled breadth-first distance from the start (see `walled_off`).
    distance: Vec<u32>,
    queue: std::collections::VecDeque<u32>,
}

impl Prechecks {
    /// `Err` if the robot's search cannot succeed: a goal is held for good before the robot can
    /// get there, or robots resting for good and locks wall a goal off.
    pub fn check(
        &mut self,
        nodes: usize,
        move_target: &[u32],
        q: &Query,
        obs: &Obstacles,
    ) -> Result<(), Failure> {
        let last = q.goals.len() - 1;
        let gi0 = q.first_goal_index();
        // A goal held for good from layer t can only be visited before t (never, for the rest
        // station): fail at once instead of searching the whole space-time for it.
        let first_steps = u32::from(
            q.tables[gi0][q.start_node as usize * Heading::COUNT + q.start_heading.index()],
        );
        if first_steps == u32::from(UNREACHABLE) {
            return Err(Failure::Unreachable);
        }
        for gi in gi0..q.goals.len() {
            let Some(held) = obs.reservations.held_from(q.goals[gi] as usize) else {
                continue;
            };
            let earliest = first_steps + q.chain[gi0] - q.chain[gi];
            if gi == last || earliest >= held {
                return Err(Failure::GoalHeld);
            }
        }
        if self.walled_off(nodes, move_target, q, obs) {
            return Err(Failure::WalledOff);
        }
        Ok(())
    }

    /// Whether robots resting for good (and locks) wall a goal off from the start. A node is a
    /// wall when it is locked, or held for good from a layer no later than the earliest the
    /// robot could reach it through non-wall nodes. Sound: the first wall a real path met would
    /// have to be entered at or after that earliest layer, when it is already held.
    fn walled_off(
        &mut self,
        nodes: usize,
        move_target: &[u32],
        q: &Query,
        obs: &Obstacles,
    ) -> bool {
        self.distance.clear();
        self.distance.resize(nodes, u32::MAX);
        self.queue.clear();
        self.distance[q.start_node as usize] = 0;
        self.queue.push_back(q.start_node);
        // The flood stops once it has reached every goal: on an open floor that is a small
        // part of it, and a check per robot of a large fleet must not cost a map each.
        let mut unreached = q.goals.len();
        for (i, g) in q.goals.iter().enumerate() {
            if *g == q.start_node || q.goals[..i].contains(g) {
                unreached -= 1;
            }
        }
        while let Some(u) = self.queue.pop_front() {
            if unreached == 0 {
                return false;
            }
            let next = self.distance[u as usize] + 1;
            for &v in &move_target[u as usize * Heading::COUNT..(u as usize + 1) * Heading::COUNT] {
                if v == NO_NODE || self.distance[v as usize] != u32::MAX {
                    continue;
                }
                let locked = !q.ignore_faults && obs.locked[v as usize];
                let held = obs
                    .reservations
                    .held_from(v as usize)
                    .is_some_and(|h| h <= next);
                if !locked && !held {
                    self.distance[v as usize] = next;
                    self.queue.push_back(v);
                    if q.goals.contains(&v) {
                        unreached -= 1;
                    }
                }
            }
        }
        q.goals
            .iter()
            .any(|&g| self.distance[g as usize] == u32::MAX)
    }
}

pub struct Found {
    /// (node, heading) at k = 0, 1, ..., arrival at the rest station.
    pub states: Vec<(u32, Heading)>,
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
        let pack = |k: u32, gi: usize, n: u32, h: usize| {
            (u64::from(k) << 32) | (((gi * nodes + n as usize) * Heading::COUNT + h) as u64)
        };
        let last = goal_count - 1;
        let advance = |gi: usize, n: u32| q.advance(gi, n);
        let rest_free_from = q.rest_free_from(obs);
        let heuristic =
            |gi: usize, n: u32, h: usize, k: u32| q.heuristic(rest_free_from, gi, n, h, k);

        self.records.clear();
        self.index.clear();
        self.open.clear();
        self.expansions = 0;
        let mut seq = 0u32;

        let gi0 = q.first_goal_index();
        let Some(h0) = heuristic(gi0, q.start_node, q.start_heading.index(), 0) else {
            return Err(Failure::Unreachable);
        };
        let s0 = pack(0, gi0, q.start_node, q.start_heading.index());
        self.records.push(Record {
            state: s0,
            g: 0,
            parent: NO_PARENT,
            closed: false,
        });
        self.index.insert(s0, 0);
        self.open.push(Open::new(h0, 0, seq, 0));

        // 1-robust occupancy: a robot may be on node n at layer k only if no other robot is on
        // it at k - 1, k or k + 1. Robots execute their steps at their own pace and the
        // Planning Supervision tolerates a one-step difference (thesis 4.1, condition 2), so a
        // plan must stay collision-free when any robot runs one step early or late; this also
        // rules out swaps and a robot following another into the node it is leaving.
        let horizon = q.horizon;
        let free = |n: u32, k: u32| {
            let r = obs.reservations;
            r.is_free(n as usize, k)
                && (!q.one_step_robust || k == 0 || r.is_free(n as usize, k - 1))
                && (!q.one_step_robust || k >= horizon || r.is_free(n as usize, k + 1))
                && (k >= obs.pending_window || obs.pending_starts[n as usize] == 0)
        };
        let mut expansions = 0u32;
        while let Some(open) = self.open.pop() {
            let (g, record) = (open.g(), open.record());
            let rec = self.records[record as usize];
            if rec.closed || rec.g != g {
                continue;
            }
            self.records[record as usize].closed = true;
            let s = (rec.state & 0xFFFF_FFFF) as usize;
            let k = (rec.state >> 32) as u32;
            let h = s % Heading::COUNT;
            let n = ((s / Heading::COUNT) % nodes) as u32;
            let gi = s / (Heading::COUNT * nodes);
            if gi == last && n == q.goals[last] && k >= rest_free_from {
                self.expansions = expansions;
                return Ok(Found {
                    states: self.reconstruct(record, nodes),
                });
            }
            expansions += 1;
            if expansions > q.max_expansions {
                self.expansions = expansions;
                return Err(Failure::Expansions);
            }
            if k >= q.horizon {
                continue;
            }
            let k1 = k + 1;
            let mut push = |scratch: &mut Scratch, gi: usize, n: u32, h: usize, cost: u32| {
                let Some(hv) = heuristic(gi, n, h, k1) else {
                    return;
                };
                if k1 + hv / STEP_COST > q.horizon {
                    return; // cannot reach the rest station within the horizon from here
                }
                let state = pack(k1, gi, n, h);
                let ng = g.saturating_add(cost);
                let next = scratch.records.len() as u32;
                let target = *scratch.index.entry(state).or_insert(next);
                if target == next {
                    scratch.records.push(Record {
                        state,
                        g: ng,
                        parent: record,
                        closed: false,
                    });
                } else {
                    let r = &mut scratch.records[target as usize];
                    if r.closed || r.g <= ng {
                        return;
                    }
                    r.g = ng;
                    r.parent = record;
                }
                seq += 1;
                let weighted = (u64::from(hv) * u64::from(q.weight_milli) / 1000)
                    .min(u64::from(u32::MAX / 2)) as u32;
                scratch
                    .open
                    .push(Open::new(ng.saturating_add(weighted), ng, seq, target));
            };
            // The move along the heading; without rotation steps, along every link.
            let headings = if q.rotations { 1 } else { Heading::COUNT };
            for turn in 0..headings {
                let mh = (h + turn) % Heading::COUNT;
                let m = move_target[n as usize * Heading::COUNT + mh];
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
                    push(self, advance(gi, m), m, mh, STEP_COST + extra);
                }
            }
            if !q.rotations {
                if free(n, k1) {
                    push(self, gi, n, h, STEP_COST);
                }
            } else if free(n, k1) {
                let turns = if q.diagonal_links || h % 2 == 1 {
                    &TURNS[..]
                } else {
                    &TURNS[..2]
                };
                for &turn in turns {
                    push(self, gi, n, (h + turn) % Heading::COUNT, STEP_COST);
                }
                push(self, gi, n, h, STEP_COST);
            }
        }
        self.expansions = expansions;
        Err(Failure::Horizon)
    }

    fn reconstruct(&self, mut record: u32, nodes: usize) -> Vec<(u32, Heading)> {
        let mut states = Vec::new();
        loop {
            let rec = self.records[record as usize];
            let s = (rec.state & 0xFFFF_FFFF) as usize;
            states.push((
                ((s / Heading::COUNT) % nodes) as u32,
                Heading::wrapping(s % Heading::COUNT),
            ));
            if rec.parent == NO_PARENT {
                break;
            }
            record = rec.parent;
        }
        states.reverse();
        states
    }
}
