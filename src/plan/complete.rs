//! The complete planner: a search over fleet configurations after LaCAM (Okumura, "LaCAM:
//! Search-Based Algorithm for Quick Multi-Agent Pathfinding", AAAI 2023) with PIBT as its
//! generator (Okumura et al., "Priority Inheritance with Backtracking for Iterative Multi-agent
//! Path Finding", AIJ 2022). It plans when prioritised TEA* finds no plan in any order it tries
//! (a crowd in a corridor, robots at rest walling another's goals in, a fleet re-planned mid-way
//! through a fault) and, first, for fleets too dense for prioritised planning.
//!
//! The search runs over *configurations*: the node of every robot and how many of its goals it
//! has reached. One transition moves any set of robots one link each, no two into one node, no
//! two swapping along a link, and a robot may enter a node another leaves in the same
//! transition as long as such followers form chains, not cycles. Every transition of a 1-robust
//! plan is such a transition, so a search that runs out of configurations proves that no
//! 1-robust plan exists with the given locks. The chain of configurations found becomes a plan
//! by scheduling (`Search::paths`): it fixes the order in which robots pass each node, and each
//! robot turns and moves as soon as that order and 1-robustness let it.
//!
//! LaCAM's two levels: a depth-first search over configurations, and per configuration a lazily
//! grown breadth-first tree of constraints ("robot i goes to v next"), one popped each time the
//! configuration is visited. PIBT fills in the robots a constraint leaves free: in priority
//! order each takes the neighbour nearest its current goal that is not taken, and a robot on
//! that node inherits the priority and must move first (or the choice is undone). A robot's
//! priority grows with every transition it spends away from its last goal, so none waits for
//! ever, and two robots that must pass each other in a one-wide aisle do so by LaCAM3's swap
//! emulation (`Search::pibt`). Every successor of a configuration is reached through some constraint, so the search is
//! complete; PIBT is what makes it quick.
//!
//! Robots without goals take part, with their node as their goal: a robot at rest steps aside
//! and comes back. Robots that ignore faults (Recovery Mode) cross locked nodes. Pure and
//! deterministic: the same request gives the same plan.

use crate::geometry::Heading;
use rustc_hash::FxHashMap;
use std::collections::VecDeque;
use std::sync::Arc;

/// One robot of the fallback's problem.
pub struct Agent {
    pub node: u32,
    pub heading: Heading,
    /// Nodes to visit in order; the last is where it ends. Never empty.
    pub goals: Vec<u32>,
    pub ignore_faults: bool,
}

/// Per agent, (node, heading) at k = 0, 1, ..., its arrival at its last goal.
pub type Paths = Vec<Vec<(u32, Heading)>>;

/// Why the search found no plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Failure {
    /// Every configuration reachable from the start was tried: no 1-robust plan exists.
    Unsolvable { configurations: usize },
    /// The budget ran out first.
    Budget,
}

/// Bound on the configurations the search keeps (each a few words per robot).
pub const MAX_CONFIGURATIONS: usize = 200_000;
/// Bound on the robot entries of all configurations kept (4 words each): about 400 MB.
const MAX_CONFIGURATION_ENTRIES: usize = 25_000_000;
/// Bound on constraint pops, so a replan that falls back ends in bounded time (about 0.2 s on
/// a shop floor with 8 robots; the hardest of the planner's random test missions takes 180,000).
pub const MAX_POPS: usize = 250_000;

/// The bound while fault areas are locked: the fleet waits on them, they heal, and the central
/// asks again; a hard proof then is mostly spent on a floor about to change (on soak cases
/// 24001-24300 every budget the full bound ran out of had locks).
pub const MAX_POPS_WHILE_LOCKED: usize = 50_000;

/// Robot entries the shortcut of a solution may test (`Search::shortcut`), about 20 ms.
const SHORTCUT_WORK: usize = 20_000_000;

/// A node never reached in a distance table.
const FAR: u32 = u32::MAX;

/// The floor as the fallback sees it.
pub struct Floor<'a> {
    pub nodes: usize,
    /// `move_target[node * 8 + heading]`: the node a move along `heading` leads to.
    pub move_target: &'a [u32],
    pub no_node: u32,
    pub locked: &'a [bool],
    /// Turning takes steps (`PlanRequest::rotations`).
    pub rotations: bool,
}

impl Floor<'_> {
    /// The links of every node, laid out flat.
    fn links(&self) -> Links {
        let mut start = Vec::with_capacity(self.nodes + 1);
        let mut to = Vec::with_capacity(self.nodes * 4);
        for n in 0..self.nodes {
            start.push(to.len() as u32);
            for h in 0..Heading::COUNT {
                let t = self.move_target[n * Heading::COUNT + h];
                if t != self.no_node {
                    to.push((t, Heading::wrapping(h)));
                }
            }
        }
        start.push(to.len() as u32);
        Links { start, to }
    }

    /// Links from `goal`, walking only where an agent of the kind may go.
    fn distances_to(&self, links: &Links, goal: u32, ignore_faults: bool) -> Vec<u32> {
        // Links are two-way, so distances from the goal are distances to it. The queue is a
        // plain array: each node enters it once.
        let mut dist = vec![FAR; self.nodes];
        let mut queue = Vec::with_capacity(self.nodes);
        queue.push(goal);
        dist[goal as usize] = 0;
        let mut head = 0;
        while let Some(&u) = queue.get(head) {
            head += 1;
            let next = dist[u as usize] + 1;
            for &(v, _) in links.of(u) {
                // As `Search::may_enter`: a locked node, the goal too, is no way for an
                // agent that heeds faults (TEA* calls such a goal cut off).
                let passable = ignore_faults || !self.locked[v as usize];
                if passable && dist[v as usize] == FAR {
                    dist[v as usize] = next;
                    queue.push(v);
                }
            }
        }
        dist
    }
}

/// Per node, its links (the node each leads to and the heading along it), in one array: the
/// searches ask for them more than for anything else.
struct Links {
    start: Vec<u32>,
    to: Vec<(u32, Heading)>,
}

impl Links {
    fn of(&self, n: u32) -> &[(u32, Heading)] {
        &self.to[self.start[n as usize] as usize..self.start[n as usize + 1] as usize]
    }

    fn degree(&self, n: u32) -> usize {
        (self.start[n as usize + 1] - self.start[n as usize]) as usize
    }
}

/// A configuration: per agent `node << 8 | goals reached`.
type Config = Vec<u32>;

fn node_of(entry: u32) -> u32 {
    entry >> 8
}

fn reached_of(entry: u32) -> usize {
    (entry & 0xff) as usize
}

/// One constraint of the low level: agents (by index) bound to their next node, in the order
/// of the configuration's priority list.
struct Constraint {
    bound: Vec<(usize, u32)>,
}

/// A visited configuration.
struct Visit {
    config: Config,
    parent: Option<usize>,
    /// Per agent: transitions since it last stood on its last goal (PIBT's priority).
    waited: Vec<u32>,
    /// Agents by priority, most urgent first.
    order: Vec<u32>,
    constraints: VecDeque<Constraint>,
}

/// No agent, no node.
const NONE: u32 = u32::MAX;

struct Search<'a> {
    floor: &'a Floor<'a>,
    links: Links,
    agents: &'a [Agent],
    /// Per agent, per goal: links to it from every node.
    dist: Vec<Vec<Arc<[u32]>>>,
    /// Scratch of one transition (`epoch` marks entries as current, so nothing is cleared):
    /// per node, the agent on it before the transition ...
    occupant: Vec<u32>,
    occupant_epoch: Vec<u32>,
    /// ... and the agent that takes it after;
    claimed_by: Vec<u32>,
    claimed_epoch: Vec<u32>,
    /// per agent, the node it takes (`NONE`: not decided yet), and whether PIBT is deciding
    /// it now (on the recursion's stack).
    next: Vec<u32>,
    deciding: Vec<bool>,
    epoch: u32,
    /// Per agent: its depth in a chain of followers (`Search::paths`), `NONE` when not known.
    depth: Vec<u32>,
    /// Per agent: its place among agents with equal priority (`order`).
    rank: Vec<u32>,
}

/// Distance tables kept from one search to the next, per (goal, whether the agent crosses
/// locked nodes): a central replans a dense fleet toward the same stations again and again.
/// Tables of agents that heed locks hold only for the locks they were made under.
#[derive(Default)]
pub struct Tables {
    by_goal: FxHashMap<(u32, bool), Arc<[u32]>>,
    /// The locked nodes the tables were made under.
    locked: Vec<bool>,
}

/// Tables kept at most (23 kB each on a 5,700-node floor): past it the cache starts again.
const TABLES_KEPT: usize = 4096;

impl Tables {
    /// Drops the tables made under other locks than `floor`'s: once per search.
    fn keep_for(&mut self, floor: &Floor) {
        if self.locked.as_slice() != floor.locked {
            self.by_goal.clear();
            self.locked = floor.locked.to_vec();
        }
    }

    fn get(&mut self, floor: &Floor, links: &Links, goal: u32, ignore_faults: bool) -> Arc<[u32]> {
        if self.by_goal.len() >= TABLES_KEPT {
            self.by_goal.clear();
        }
        self.by_goal
            .entry((goal, ignore_faults))
            .or_insert_with(|| floor.distances_to(links, goal, ignore_faults).into())
            .clone()
    }
}

/// Plans the agents with the complete configuration search, within `max_pops` constraint pops,
/// taking distance tables from `tables` (and leaving the new ones there).
pub fn solve(
    floor: &Floor,
    agents: &[Agent],
    max_pops: usize,
    tables: &mut Tables,
) -> Result<Paths, Failure> {
    // Goals reached are counted in 8 bits of a configuration entry.
    if agents.is_empty()
        || agents
            .iter()
            .any(|a| a.goals.is_empty() || a.goals.len() > 255)
    {
        return Err(Failure::Budget);
    }
    let links = floor.links();
    tables.keep_for(floor);
    // One table per (goal, kind of agent), shared by the agents that have it.
    let dist: Vec<Vec<Arc<[u32]>>> = agents
        .iter()
        .map(|a| {
            a.goals
                .iter()
                .map(|&g| tables.get(floor, &links, g, a.ignore_faults))
                .collect()
        })
        .collect();
    // Two robots ending on one node: no configuration ends the search.
    let mut ends: Vec<u32> = agents
        .iter()
        .filter_map(|a| a.goals.last().copied())
        .collect();
    ends.sort_unstable();
    if ends.windows(2).any(|w| w[0] == w[1]) {
        return Err(Failure::Unsolvable { configurations: 0 });
    }
    let mut search = Search {
        floor,
        links,
        agents,
        dist,
        occupant: vec![NONE; floor.nodes],
        occupant_epoch: vec![0; floor.nodes],
        claimed_by: vec![NONE; floor.nodes],
        claimed_epoch: vec![0; floor.nodes],
        next: vec![NONE; agents.len()],
        deciding: vec![false; agents.len()],
        epoch: 0,
        depth: vec![NONE; agents.len()],
        rank: Vec::new(),
    };
    let max_configurations =
        MAX_CONFIGURATIONS.min(MAX_CONFIGURATION_ENTRIES / agents.len().max(1));
    let start: Config = agents
        .iter()
        .map(|a| (a.node << 8) | search.advance(a, 0, a.node) as u32)
        .collect();
    // A goal no walk reaches: no configuration helps (the TEA* error names it already).
    for (i, a) in agents.iter().enumerate() {
        let r = reached_of(start[i]);
        if r < a.goals.len() && search.dist[i][r][a.node as usize] == FAR {
            return Err(Failure::Unsolvable { configurations: 1 });
        }
    }
    let mut visits: Vec<Visit> = Vec::new();
    let mut known: FxHashMap<Config, usize> = FxHashMap::default();
    // The fixed rank: most goals left, then most links to go, at the start.
    let mut by_work: Vec<usize> = (0..agents.len()).collect();
    by_work.sort_by_key(|&i| {
        let left = agents[i].goals.len() - reached_of(start[i]).min(agents[i].goals.len());
        (std::cmp::Reverse((left, search.to_go(i, start[i]))), i)
    });
    search.rank = vec![0; agents.len()];
    for (place, &i) in by_work.iter().enumerate() {
        search.rank[i] = place as u32;
    }
    let waited = vec![0; agents.len()];
    let order = search.order(&waited);
    visits.push(Visit {
        config: start.clone(),
        parent: None,
        waited,
        order,
        constraints: VecDeque::from([Constraint { bound: Vec::new() }]),
    });
    known.insert(start, 0);
    let mut open = vec![0usize];
    let mut pops = 0usize;
    while let Some(&top) = open.last() {
        if search.is_goal(&visits[top].config) {
            return Ok(search.paths(&visits, top));
        }
        let Some(constraint) = visits[top].constraints.pop_front() else {
            open.pop();
            continue;
        };
        pops += 1;
        if pops > max_pops || visits.len() >= max_configurations {
            return Err(Failure::Budget);
        }
        // Grow the constraint tree one agent deeper (LaCAM's low level).
        let depth = constraint.bound.len();
        if depth < agents.len() {
            let agent = visits[top].order[depth] as usize;
            let here = node_of(visits[top].config[agent]);
            let mut choices = vec![here];
            choices.extend(search.links.of(here).iter().map(|&(v, _)| v));
            for v in choices {
                let mut bound = constraint.bound.clone();
                bound.push((agent, v));
                visits[top].constraints.push_back(Constraint { bound });
            }
        }
        let Some(next) = search.successor(&visits[top], &constraint) else {
            continue;
        };
        if known.contains_key(&next) {
            continue;
        }
        let waited = search.waited_after(&next, &visits[top].waited);
        let order = search.order(&waited);
        visits.push(Visit {
            config: next.clone(),
            parent: Some(top),
            waited,
            order,
            constraints: VecDeque::from([Constraint { bound: Vec::new() }]),
        });
        known.insert(next, visits.len() - 1);
        open.push(visits.len() - 1);
    }
    Err(Failure::Unsolvable {
        configurations: visits.len(),
    })
}

impl Search<'_> {
    /// Goals reached after arriving at `node` with `reached` reached before (a goal repeated
    /// in a row counts at one arrival, as in TEA*'s search).
    fn advance(&self, agent: &Agent, mut reached: usize, node: u32) -> usize {
        while reached < agent.goals.len() && agent.goals[reached] == node {
            reached += 1;
        }
        reached
    }

    /// The agent's distance table toward its current goal (its last once all are reached).
    fn table(&self, agent: usize, entry: u32) -> &[u32] {
        let goals = &self.dist[agent];
        &goals[reached_of(entry).min(goals.len() - 1)]
    }

    /// Links to the agent's current goal (its last once all are reached) from `node`.
    fn to_go(&self, agent: usize, entry: u32) -> u32 {
        let goals = &self.dist[agent];
        let g = reached_of(entry).min(goals.len() - 1);
        goals[g][node_of(entry) as usize]
    }

    fn is_goal(&self, config: &Config) -> bool {
        config
            .iter()
            .zip(self.agents)
            .all(|(&e, a)| reached_of(e) == a.goals.len() && Some(&node_of(e)) == a.goals.last())
    }

    /// Whether the agent stands on its last goal with every goal reached.
    fn at_rest(&self, agent: usize, entry: u32) -> bool {
        let a = &self.agents[agent];
        reached_of(entry) == a.goals.len() && Some(&node_of(entry)) == a.goals.last()
    }

    /// PIBT's priorities after a transition into `config`: one more transition away from its
    /// last goal, or none.
    fn waited_after(&self, config: &Config, before: &[u32]) -> Vec<u32> {
        config
            .iter()
            .zip(before)
            .enumerate()
            .map(|(i, (&e, &w))| if self.at_rest(i, e) { 0 } else { w + 1 })
            .collect()
    }

    /// Priority: the agents longest away from their last goals first, then by a rank fixed for
    /// the whole search (most to do at the start first). A rank that changed with the
    /// configuration would swap two robots' priorities back and forth, and PIBT would let them
    /// dance round each other for ever.
    fn order(&self, waited: &[u32]) -> Vec<u32> {
        let mut order: Vec<u32> = (0..self.agents.len() as u32).collect();
        order.sort_by_key(|&i| (std::cmp::Reverse(waited[i as usize]), self.rank[i as usize]));
        order
    }

    fn passable(&self, agent: usize, v: u32) -> bool {
        self.agents[agent].ignore_faults || !self.floor.locked[v as usize]
    }

    /// The agent on node `v` before the transition being built.
    fn occupant(&self, v: u32) -> Option<usize> {
        let v = v as usize;
        (self.occupant_epoch[v] == self.epoch).then_some(self.occupant[v] as usize)
    }

    fn claimant(&self, v: u32) -> Option<usize> {
        let v = v as usize;
        (self.claimed_epoch[v] == self.epoch).then_some(self.claimed_by[v] as usize)
    }

    fn claim(&mut self, v: u32, agent: usize) {
        self.claimed_by[v as usize] = agent as u32;
        self.claimed_epoch[v as usize] = self.epoch;
        self.next[agent] = v;
    }

    /// Starts a transition from `config`: who stands where, nothing claimed.
    fn begin(&mut self, config: &Config) {
        self.epoch += 1;
        for (i, &e) in config.iter().enumerate() {
            let v = node_of(e) as usize;
            self.occupant[v] = i as u32;
            self.occupant_epoch[v] = self.epoch;
        }
        self.next.fill(NONE);
    }

    /// PIBT for `agent`: take the free neighbour (or its own node) nearest its current goal;
    /// an agent standing there inherits the priority and must move first (or the choice is
    /// undone). `false` if it found no node but its own (where it then stays).
    ///
    /// With LaCAM3's swap emulation (Okumura, "Engineering LaCAM*", AAMAS 2024): two robots
    /// head to head in a one-wide corridor, each needing to get past the other, would push each
    /// other back and forth for ever. When such a swap is needed and can be made further on (at
    /// a node with a way out on the far side), the robot instead backs away from its goal and
    /// pulls the other behind it, until the pair reaches that node and passes there.
    fn pibt(&mut self, config: &Config, agent: usize, pusher: Option<usize>) -> bool {
        let here = node_of(config[agent]);
        self.deciding[agent] = true;
        // (links to go, links the pusher would have to go from there, a tie-break, node).
        let mut candidates = [(FAR, 0u32, 0u64, NONE); Heading::COUNT + 1];
        let mut count = 0;
        {
            let table = self.table(agent, config[agent]);
            let pusher_table = pusher.map(|p| self.table(p, config[p]));
            for v in std::iter::once(here).chain(self.links.of(here).iter().map(|&(v, _)| v)) {
                let off_the_way = pusher_table.map_or(0, |t| FAR - t[v as usize]);
                let tie = tie_break(agent, v) | u64::from(v != here) << 63;
                candidates[count] = (table[v as usize], off_the_way, !tie, v);
                count += 1;
            }
        }
        // Nearest its goal first. On a tie: a pushed robot goes where its pusher is not going
        // (into a side pocket, not along the pusher's corridor ahead of it), then a move before
        // staying (so that a crowd keeps flowing), then a fixed pseudo-random order, which
        // breaks the symmetric stand-offs a fixed node order repeats for ever (PIBT breaks
        // them with random ties).
        candidates[..count].sort_unstable();
        let puller = self.swap_partner(config, agent, candidates[0].3);
        if puller.is_some() {
            candidates[..count].reverse();
        }
        let first_choice = candidates[..count].iter().position(|c| c.0 != FAR);
        for (index, &(d, _, _, v)) in candidates[..count].iter().enumerate() {
            if d == FAR || self.claimant(v).is_some() {
                continue;
            }
            if v == here {
                break;
            }
            if !self.passable(agent, v) {
                continue;
            }
            let occupant = self.occupant(v);
            // A swap with, or a cycle through, a robot deciding now cannot be laid out in layers.
            if occupant.is_some_and(|k| self.deciding[k]) {
                continue;
            }
            self.claim(v, agent);
            let moved = match occupant {
                Some(k) if self.next[k] == NONE => self.pibt(config, k, Some(agent)),
                _ => true,
            };
            if moved {
                // The swap: pull the partner into the node this robot leaves, if it is still
                // undecided and the node free (it then follows this robot in its chain).
                if let Some(p) = puller {
                    if Some(index) == first_choice
                        && self.next[p] == NONE
                        && self.claimant(here).is_none()
                    {
                        self.claim(here, p);
                    }
                }
                self.deciding[agent] = false;
                return true;
            }
            // It stays, so the node is its: try the next.
        }
        self.deciding[agent] = false;
        // Its node is free, or claimed by the robot that pushed it (deciding still): it stays,
        // and the pusher tries its next choice.
        if self.claimant(here).is_none_or(|c| self.deciding[c]) {
            self.claim(here, agent);
        } else {
            // Its node is taken by a constraint: the transition fails its check.
            self.next[agent] = here;
        }
        false
    }

    /// The robot `agent` should swap places with by pulling it (LaCAM3's
    /// `is_swap_required_and_possible`), given `best`, the node it would take: the robot on
    /// `best` if the two must pass each other and can further on; or, clearing the way, a
    /// neighbour that must pass this robot where it is going.
    fn swap_partner(&self, config: &Config, agent: usize, best: u32) -> Option<usize> {
        let here = node_of(config[agent]);
        if best == here {
            return None;
        }
        if let Some(j) = self.occupant(best) {
            if j != agent
                && self.next[j] == NONE
                && self.swap_required(config, agent, j, here, best)
                && self.swap_possible(config, best, here)
            {
                return Some(j);
            }
        }
        self.links.of(here).iter().find_map(|&(u, _)| {
            let k = self.occupant(u)?;
            (u != best
                && self.swap_required(config, k, agent, here, best)
                && self.swap_possible(config, best, here))
            .then_some(k)
        })
    }

    /// The node past `at` (coming from `from`) a pulled pair can go on to, and how many there
    /// are: dead ends holding a robot on its goal do not count.
    fn ways_on(&self, config: &Config, at: u32, from: u32) -> (usize, u32) {
        let mut ways = 0;
        let mut last = NONE;
        for &(u, _) in self.links.of(at) {
            let dead_end_at_goal = self.links.degree(u) == 1
                && self
                    .occupant(u)
                    .is_some_and(|k| self.table(k, config[k])[u as usize] == 0);
            if u != from && !dead_end_at_goal {
                ways += 1;
                last = u;
            }
        }
        (ways, last)
    }

    /// Whether `pusher` (at `pusher_at`) and `puller` (at `puller_at`, the pusher's way ahead)
    /// must pass each other: walking on along the pusher's way finds no node to pass at before
    /// the way stops nearing its goal, and each needs the other's side.
    fn swap_required(
        &self,
        config: &Config,
        pusher: usize,
        puller: usize,
        pusher_at: u32,
        puller_at: u32,
    ) -> bool {
        let to_pusher_goal = self.table(pusher, config[pusher]);
        let to_puller_goal = self.table(puller, config[puller]);
        let (mut behind, mut ahead) = (pusher_at, puller_at);
        while to_pusher_goal[ahead as usize] < to_pusher_goal[behind as usize] {
            let (ways, next) = self.ways_on(config, ahead, behind);
            if ways >= 2 {
                // Room to pass at `ahead`: PIBT gets them by there.
                return false;
            }
            if ways == 0 {
                break;
            }
            (behind, ahead) = (ahead, next);
        }
        to_puller_goal[behind as usize] < to_puller_goal[ahead as usize]
            && (to_pusher_goal[behind as usize] == 0
                || to_pusher_goal[ahead as usize] < to_pusher_goal[behind as usize])
    }

    /// Whether pulling from `puller_at` away from `pusher_at` reaches a node where the pair can
    /// pass (one with two ways on) before a dead end.
    fn swap_possible(&self, config: &Config, pusher_at: u32, puller_at: u32) -> bool {
        let (mut behind, mut ahead) = (pusher_at, puller_at);
        // A corridor that closes on itself ends the walk where it began.
        for _ in 0..self.floor.nodes {
            if ahead == pusher_at {
                return false;
            }
            let (ways, next) = self.ways_on(config, ahead, behind);
            if ways >= 2 {
                return true;
            }
            if ways == 0 {
                return false;
            }
            (behind, ahead) = (ahead, next);
        }
        false
    }

    /// The configuration after one transition from `visit` that keeps `constraint`, or none if
    /// the constraint breaks the transition rule.
    fn successor(&mut self, visit: &Visit, constraint: &Constraint) -> Option<Config> {
        let config = &visit.config;
        self.begin(config);
        for &(agent, v) in &constraint.bound {
            let here = node_of(config[agent]);
            if self.claimant(v).is_some() || (v != here && !self.passable(agent, v)) {
                return None;
            }
            self.claim(v, agent);
        }
        for &agent in &visit.order {
            let agent = agent as usize;
            if self.next[agent] == NONE {
                self.pibt(config, agent, None);
            }
        }
        let next: Config = self
            .next
            .iter()
            .zip(config)
            .zip(self.agents)
            .map(|((&v, &e), a)| (v << 8) | self.advance(a, reached_of(e), v) as u32)
            .collect();
        // Constraints may bind agents into swaps or cycles PIBT would not make.
        self.one_transition(config, &next).then_some(next)
    }

    /// The plan from the start to configuration `last`.
    ///
    /// The chain of configurations fixes, for every node, the order in which robots pass it;
    /// within that order each robot goes as soon as it can (an action dependency graph, after
    /// Hoenig et al., "Persistent and Robust Execution of MAPF Schedules in Warehouses", RA-L
    /// 2019). A robot turns to its next link on its node, then enters the node once the robot
    /// before it there has been gone one layer (1-robust, `PlanRequest::one_step_robust`).
    /// Nobody waits for a transition's slowest turner, so a crowd flows as the single robots
    /// in it can.
    fn paths(&mut self, visits: &[Visit], last: usize) -> Vec<Vec<(u32, Heading)>> {
        let mut chain = vec![last];
        while let Some(p) = visits[*chain.last().unwrap()].parent {
            chain.push(p);
        }
        chain.reverse();
        let chain = self.shortcut(visits, &chain);
        let mut paths: Vec<Vec<(u32, Heading)>> = self
            .agents
            .iter()
            .map(|a| vec![(a.node, a.heading)])
            .collect();
        // Per node: the first layer a robot may arrive there, one after the last robot to
        // leave it first stood on its next node.
        let mut free_from = vec![0u32; self.floor.nodes];
        let mut movers = Vec::new();
        for pair in chain.windows(2) {
            let (from, to) = (&visits[pair[0]].config, &visits[pair[1]].config);
            let valid = self.one_transition(from, to);
            debug_assert!(valid, "a transition of the search's own chain");
            // The robot ahead in a chain leaves before the one behind it enters.
            movers.clear();
            movers.extend((0..from.len()).filter(|&i| node_of(from[i]) != node_of(to[i])));
            movers.sort_by_key(|&i| self.depth[i]);
            for &i in &movers {
                let (u, v) = (node_of(from[i]), node_of(to[i]));
                let Some(&(_, toward)) = self.links.of(u).iter().find(|&&(w, _)| w == v) else {
                    continue;
                };
                let path = &mut paths[i];
                let &(_, mut heading) = path.last().expect("a path starts at the start");
                if self.floor.rotations {
                    while heading != toward {
                        heading = turn_toward(heading, toward);
                        path.push((u, heading));
                    }
                } else {
                    heading = toward;
                }
                let arrival = (path.len() as u32).max(free_from[v as usize]);
                while (path.len() as u32) < arrival {
                    let &(node, facing) = path.last().expect("not empty");
                    path.push((node, facing));
                }
                path.push((v, heading));
                free_from[u as usize] = arrival + 1;
            }
        }
        paths
    }

    /// The depth-first search's chain of configurations wanders (its first solution may take
    /// thousands of transitions where tens do). From each configuration on the chain, jump to
    /// the latest one a single transition reaches, keeping the goals each robot has reached.
    /// How far ahead it looks is bounded by `SHORTCUT_WORK`: a large fleet's chain is long and
    /// each test costs a pass over the fleet, but it comes from PIBT moving every robot on and
    /// seldom wanders.
    fn shortcut(&mut self, visits: &[Visit], chain: &[usize]) -> Vec<usize> {
        let reach = (SHORTCUT_WORK / (chain.len() * self.agents.len()).max(1)).max(8);
        let mut kept = vec![chain[0]];
        let mut at = 0;
        while at + 1 < chain.len() {
            let from = &visits[chain[at]].config;
            let mut to = at + 1;
            for later in (at + 2..chain.len().min(at + 1 + reach)).rev() {
                if self.one_transition(from, &visits[chain[later]].config) {
                    to = later;
                    break;
                }
            }
            kept.push(chain[to]);
            at = to;
        }
        kept
    }

    /// Whether one transition leads from `from` to `to`: each agent stays or moves one link,
    /// no two end on one node, no agent enters a locked node it may not cross, none swaps
    /// places with another, followers form chains (no cycle), and each reaches exactly the
    /// goals `to` says it has. Leaves each mover's depth in its chain in `depth`.
    fn one_transition(&mut self, from: &Config, to: &Config) -> bool {
        self.begin(from);
        for (i, (&a, &b)) in from.iter().zip(to).enumerate() {
            let (u, v) = (node_of(a), node_of(b));
            if self.claimant(v).is_some() {
                return false;
            }
            if u != v {
                let linked = self.links.of(u).iter().any(|&(w, _)| w == v);
                if !linked || !self.passable(i, v) {
                    return false;
                }
            }
            self.claim(v, i);
            if self.advance(&self.agents[i], reached_of(a), v) != reached_of(b) {
                return false;
            }
        }
        self.depth.fill(NONE);
        for i in 0..from.len() {
            if self.chain_depth(from, i, from.len()).is_none() {
                return false;
            }
        }
        true
    }

    /// The depth of agent `i` in its chain of followers: 0 for one that stays or enters a node
    /// nobody stood on, else one more than the agent it follows. `None` for a swap or a cycle
    /// (`budget` bounds the walk, so a cycle ends it). Call after `one_transition`'s claims.
    fn chain_depth(&mut self, from: &Config, i: usize, budget: usize) -> Option<u32> {
        if self.depth[i] != NONE {
            return Some(self.depth[i]);
        }
        let v = self.next[i];
        let d = match self.occupant(v) {
            _ if v == node_of(from[i]) => 0,
            None => 0,
            Some(k) => {
                // The agent ahead must leave, and not onto this agent's node.
                if self.next[k] == node_of(from[i]) || budget == 0 {
                    return None;
                }
                self.chain_depth(from, k, budget - 1)? + 1
            }
        };
        self.depth[i] = d;
        Some(d)
    }
}

/// A pseudo-random number fixed by (agent, node): PIBT's random tie-break, made deterministic
/// and the same from one replan to the next, so that a fleet re-planned mid-way keeps to the
/// choices it was making.
fn tie_break(agent: usize, node: u32) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut hasher = rustc_hash::FxHasher::default();
    (agent, node).hash(&mut hasher);
    hasher.finish() >> 1
}

/// One rotation step from `from` toward `to`: 90 degrees while more than 45 remain, the
/// shorter way round (thesis 3.4.4: rotations are steps).
fn turn_toward(from: Heading, to: Heading) -> Heading {
    let diff = (to.index() as i8 - from.index() as i8).rem_euclid(8);
    let (dir, eighths) = if diff <= 4 { (1, diff) } else { (-1, 8 - diff) };
    from.turned(dir * eighths.min(2))
}
