//! The complete fallback planner: a search over fleet configurations after LaCAM (Okumura,
//! "LaCAM: Search-Based Algorithm for Quick Multi-Agent Pathfinding", AAAI 2023), for when
//! prioritised TEA* finds no plan in any order it tries (issue: a crowd in a corridor, robots at
//! rest walling another's goals in, a fleet re-planned mid-way through a fault).
//!
//! The search runs over *configurations*: the node of every robot and how many of its goals it
//! has reached. One transition moves any set of robots one link each, each into a node that no
//! robot stands on before the transition and no other robot enters in it. That is exactly what a
//! 1-robust plan allows between two layers (no robot takes a node one layer after another held
//! it, `PlanRequest::one_step_robust`), so the node sequence of every 1-robust plan is a path of
//! this search: a search that runs out of configurations proves that no 1-robust plan exists
//! with the given locks. Headings only add time, not room: a transition becomes plan layers as
//! the rotations its movers need (all robots wait meanwhile), then one layer in which they all
//! move (`layers_of`).
//!
//! LaCAM's two levels: a depth-first search over configurations, and per configuration a lazily
//! grown breadth-first tree of constraints ("robot i goes to v next"), one popped each time the
//! configuration is visited. A greedy generator fills in the robots a constraint leaves free:
//! in priority order (farthest from its goals first), each takes the free neighbour nearest its
//! current goal, or stays. Every successor of a configuration is reached through some
//! constraint, so the search is complete; the greedy generator is what makes it quick.
//!
//! Robots without goals take part, with their node as their goal: a robot at rest steps aside
//! and comes back. Robots that ignore faults (Recovery Mode) cross locked nodes. Pure and
//! deterministic: the same request gives the same plan.

use crate::geometry::Heading;
use rustc_hash::FxHashMap;
use std::collections::VecDeque;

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
/// Bound on constraint pops, so a replan that falls back ends in bounded time (about 0.2 s on
/// a shop floor with 8 robots; the hardest of the planner's random test missions takes 180,000).
pub const MAX_POPS: usize = 250_000;

/// The bound while fault areas are locked: the fleet waits on them, they heal, and the central
/// asks again; a hard proof then is mostly spent on a floor about to change (on soak cases
/// 24001-24300 every budget the full bound ran out of had locks).
pub const MAX_POPS_WHILE_LOCKED: usize = 50_000;

/// A node never reached in a distance table.
const FAR: u32 = u32::MAX;

/// The floor as the fallback sees it.
pub struct Floor<'a> {
    pub nodes: usize,
    /// `move_target[node * 8 + heading]`: the node a move along `heading` leads to.
    pub move_target: &'a [u32],
    pub no_node: u32,
    pub locked: &'a [bool],
}

impl Floor<'_> {
    fn neighbours(&self, n: u32) -> impl Iterator<Item = (u32, Heading)> + '_ {
        (0..Heading::COUNT).filter_map(move |h| {
            let t = self.move_target[n as usize * Heading::COUNT + h];
            (t != self.no_node).then(|| (t, Heading::wrapping(h)))
        })
    }

    /// Links from `goal`, walking only where an agent of the kind may go.
    fn distances_to(&self, goal: u32, ignore_faults: bool) -> Vec<u32> {
        // Links are two-way, so distances from the goal are distances to it.
        let mut dist = vec![FAR; self.nodes];
        let mut queue = VecDeque::from([goal]);
        dist[goal as usize] = 0;
        while let Some(u) = queue.pop_front() {
            for (v, _) in self.neighbours(u) {
                // As `Search::may_enter`: a locked node, the goal too, is no way for an
                // agent that heeds faults (TEA* calls such a goal cut off).
                let passable = ignore_faults || !self.locked[v as usize];
                if passable && dist[v as usize] == FAR {
                    dist[v as usize] = dist[u as usize] + 1;
                    queue.push_back(v);
                }
            }
        }
        dist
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
    /// Agents by priority, most urgent first.
    order: Vec<usize>,
    constraints: VecDeque<Constraint>,
}

struct Search<'a> {
    floor: &'a Floor<'a>,
    agents: &'a [Agent],
    /// Per agent, per goal: links to it from every node.
    dist: Vec<Vec<Vec<u32>>>,
    /// Scratch, per node: `epoch` once a robot stands there in the configuration being expanded
    /// or enters it in the transition being built (`epoch` moves on per transition, so nothing
    /// is cleared).
    marks: Vec<u32>,
    epoch: u32,
}

/// Plans the agents with the complete configuration search, within `max_pops` constraint pops.
pub fn solve(floor: &Floor, agents: &[Agent], max_pops: usize) -> Result<Paths, Failure> {
    // Goals reached are counted in 8 bits of a configuration entry.
    if agents.is_empty()
        || agents
            .iter()
            .any(|a| a.goals.is_empty() || a.goals.len() > 255)
    {
        return Err(Failure::Budget);
    }
    let dist: Vec<Vec<Vec<u32>>> = agents
        .iter()
        .map(|a| {
            a.goals
                .iter()
                .map(|&g| floor.distances_to(g, a.ignore_faults))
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
        agents,
        dist,
        marks: vec![0; floor.nodes],
        epoch: 0,
    };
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
    let order = search.order(&start);
    visits.push(Visit {
        config: start.clone(),
        parent: None,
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
        if pops > max_pops || visits.len() >= MAX_CONFIGURATIONS {
            return Err(Failure::Budget);
        }
        // Grow the constraint tree one agent deeper (LaCAM's low level).
        let depth = constraint.bound.len();
        if depth < agents.len() {
            let agent = visits[top].order[depth];
            let here = node_of(visits[top].config[agent]);
            let mut choices = vec![here];
            choices.extend(search.floor.neighbours(here).map(|(v, _)| v));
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
        let order = search.order(&next);
        visits.push(Visit {
            config: next.clone(),
            parent: Some(top),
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

    /// Priority: agents with the most still to do first (goals left, then links to go), then by
    /// index; agents done last.
    fn order(&self, config: &Config) -> Vec<usize> {
        let mut order: Vec<usize> = (0..self.agents.len()).collect();
        order.sort_by_key(|&i| {
            let left =
                self.agents[i].goals.len() - reached_of(config[i]).min(self.agents[i].goals.len());
            (std::cmp::Reverse((left, self.to_go(i, config[i]))), i)
        });
        order
    }

    fn may_enter(&self, agent: usize, v: u32) -> bool {
        let v = v as usize;
        self.marks[v] < self.epoch && (self.agents[agent].ignore_faults || !self.floor.locked[v])
    }

    fn claim(&mut self, v: u32) {
        self.marks[v as usize] = self.epoch;
    }

    /// The configuration after one transition from `visit` that keeps `constraint`, or none if
    /// the constraint breaks the transition rule.
    fn successor(&mut self, visit: &Visit, constraint: &Constraint) -> Option<Config> {
        let config = &visit.config;
        self.epoch += 1;
        for &e in config {
            self.claim(node_of(e));
        }
        let mut next: Vec<Option<u32>> = vec![None; config.len()];
        for &(agent, v) in &constraint.bound {
            let here = node_of(config[agent]);
            if v != here {
                if !self.may_enter(agent, v) {
                    return None;
                }
                self.claim(v);
            }
            next[agent] = Some(v);
        }
        for &agent in &visit.order {
            if next[agent].is_some() {
                continue;
            }
            let here = node_of(config[agent]);
            let table = self.table(agent, config[agent]);
            // Stay unless a free neighbour is strictly nearer the goal.
            let mut best = (table[here as usize], here);
            for (v, _) in self.floor.neighbours(here) {
                if self.may_enter(agent, v) && table[v as usize] < best.0 {
                    best = (table[v as usize], v);
                }
            }
            if best.1 != here {
                self.claim(best.1);
            }
            next[agent] = Some(best.1);
        }
        Some(
            next.iter()
                .zip(config)
                .zip(self.agents)
                .map(|((v, &e), a)| {
                    let v = v.expect("every agent has a next node");
                    (v << 8) | self.advance(a, reached_of(e), v) as u32
                })
                .collect(),
        )
    }

    /// The plan layers from the start to configuration `last`.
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
        for pair in chain.windows(2) {
            let (from, to) = (&visits[pair[0]].config, &visits[pair[1]].config);
            self.layers_of(from, to, &mut paths);
        }
        // Each path ends at the agent's last arrival: what follows is waiting on its goal.
        for path in &mut paths {
            while path.len() > 1 && path[path.len() - 1] == path[path.len() - 2] {
                path.pop();
            }
        }
        paths
    }

    /// The depth-first search's chain of configurations wanders (its first solution may take
    /// thousands of transitions where tens do). From each configuration on the chain, jump to
    /// the latest one a single transition reaches, keeping the goals each robot has reached.
    fn shortcut(&mut self, visits: &[Visit], chain: &[usize]) -> Vec<usize> {
        let mut kept = vec![chain[0]];
        let mut at = 0;
        while at + 1 < chain.len() {
            let from = &visits[chain[at]].config;
            let mut to = at + 1;
            for later in (at + 2..chain.len()).rev() {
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

    /// Whether one transition leads from `from` to `to`: each agent stays or moves one link
    /// into a node nobody stands on in `from`, no two into one node, no agent into a locked
    /// node it may not cross, and each reaches exactly the goals `to` says it has.
    fn one_transition(&mut self, from: &Config, to: &Config) -> bool {
        self.epoch += 1;
        for &e in from {
            self.claim(node_of(e));
        }
        for (i, (&a, &b)) in from.iter().zip(to).enumerate() {
            let (u, v) = (node_of(a), node_of(b));
            if u != v {
                let linked = self.floor.neighbours(u).any(|(w, _)| w == v);
                if !linked || !self.may_enter(i, v) {
                    return false;
                }
                self.claim(v);
            }
            if self.advance(&self.agents[i], reached_of(a), v) != reached_of(b) {
                return false;
            }
        }
        true
    }

    /// One transition as plan layers: the movers turn to their links (the others wait), then
    /// all move in one layer.
    fn layers_of(&self, from: &Config, to: &Config, paths: &mut [Vec<(u32, Heading)>]) {
        let mut wanted: Vec<Option<Heading>> = vec![None; from.len()];
        for i in 0..from.len() {
            let (a, b) = (node_of(from[i]), node_of(to[i]));
            if a != b {
                wanted[i] = self
                    .floor
                    .neighbours(a)
                    .find(|&(v, _)| v == b)
                    .map(|(_, h)| h);
            }
        }
        let turns = |i: usize, path: &Vec<(u32, Heading)>| {
            wanted[i].map_or(0, |h| path.last().unwrap().1.turn_steps(h))
        };
        let rotations = (0..from.len())
            .map(|i| turns(i, &paths[i]))
            .max()
            .unwrap_or(0);
        for _ in 0..rotations {
            for (i, path) in paths.iter_mut().enumerate() {
                let (node, heading) = *path.last().unwrap();
                let turned = match wanted[i] {
                    Some(h) if heading != h => turn_toward(heading, h),
                    _ => heading,
                };
                path.push((node, turned));
            }
        }
        for (i, path) in paths.iter_mut().enumerate() {
            let (node, heading) = *path.last().unwrap();
            match wanted[i] {
                Some(_) => path.push((node_of(to[i]), heading)),
                None => path.push((node, heading)),
            }
        }
    }
}

/// One rotation step from `from` toward `to`: 90 degrees while more than 45 remain, the
/// shorter way round (thesis 3.4.4: rotations are steps).
fn turn_toward(from: Heading, to: Heading) -> Heading {
    let diff = (to.index() as i8 - from.index() as i8).rem_euclid(8);
    let (dir, eighths) = if diff <= 4 { (1, diff) } else { (-1, 8 - diff) };
    from.turned(dir * eighths.min(2))
}
