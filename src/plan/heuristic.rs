//! The TEA* heuristic: the exact time-free number of steps (moves plus rotations) from every
//! (node, heading) to a goal node, by a reverse breadth-first search over (node, heading).
//! It ignores other robots, locks and fault costs, all of which only add cost, so it is
//! admissible, and each action changes it by at most one step, so it is consistent. It is
//! tighter than the thesis's straight-line distance (2.2.2.2) because it counts turns and follows
//! links. Tables are computed once per goal node and cached for the life of the `Planner`.

use crate::geometry::Heading;
use crate::map::NodeIdx;
use std::collections::VecDeque;

/// Distance value of a (node, heading) that cannot reach the goal.
pub const UNREACHABLE: u16 = u16::MAX;

/// Per-goal distance tables over the map's (node, heading) states.
pub struct Heuristics {
    nodes: usize,
    /// Per (node, heading): the nodes from which one move with that heading arrives here.
    move_sources: Vec<Vec<u32>>,
    tables: Vec<Option<Box<[u16]>>>,
    queue: VecDeque<u32>,
}

impl Heuristics {
    pub fn new(nodes: usize, move_target: &[u32]) -> Self {
        let mut move_sources = vec![Vec::new(); nodes * Heading::COUNT];
        for (state, &target) in move_target.iter().enumerate() {
            if target != u32::MAX {
                let heading = state % Heading::COUNT;
                move_sources[target as usize * Heading::COUNT + heading]
                    .push((state / Heading::COUNT) as u32);
            }
        }
        Self {
            nodes,
            move_sources,
            tables: vec![None; nodes],
            queue: VecDeque::new(),
        }
    }

    /// The steps-to-goal table for `goal`, indexed by `node * 8 + heading`.
    pub fn table(&mut self, goal: NodeIdx) -> &[u16] {
        if self.tables[goal.index()].is_none() {
            let table = self.compute(goal);
            self.tables[goal.index()] = Some(table);
        }
        self.tables[goal.index()].as_deref().unwrap_or(&[])
    }

    /// The table for `goal` if `table` has computed it (else empty).
    pub fn cached(&self, goal: NodeIdx) -> &[u16] {
        self.tables[goal.index()].as_deref().unwrap_or(&[])
    }

    /// A lower bound on the steps between two nodes, whatever the heading at `from`.
    pub fn node_distance(&mut self, from: NodeIdx, to: NodeIdx) -> u16 {
        let table = self.table(to);
        let base = from.index() * Heading::COUNT;
        table[base..base + Heading::COUNT]
            .iter()
            .copied()
            .min()
            .unwrap_or(UNREACHABLE)
    }

    fn compute(&mut self, goal: NodeIdx) -> Box<[u16]> {
        let mut dist = vec![UNREACHABLE; self.nodes * Heading::COUNT].into_boxed_slice();
        self.queue.clear();
        for h in 0..Heading::COUNT {
            let s = goal.index() * Heading::COUNT + h;
            dist[s] = 0;
            self.queue.push_back(s as u32);
        }
        while let Some(state) = self.queue.pop_front() {
            let state = state as usize;
            let (node, heading) = (state / Heading::COUNT, state % Heading::COUNT);
            let next = dist[state] + 1;
            // Predecessors by rotation: one step turns by 45 or 90 degrees either way.
            for turn in [1usize, 2, 6, 7] {
                let pred = node * Heading::COUNT + (heading + turn) % Heading::COUNT;
                if dist[pred] == UNREACHABLE {
                    dist[pred] = next;
                    self.queue.push_back(pred as u32);
                }
            }
            // Predecessors by a move that arrives here with this heading.
            for &source in &self.move_sources[state] {
                let pred = source as usize * Heading::COUNT + heading;
                if dist[pred] == UNREACHABLE {
                    dist[pred] = next;
                    self.queue.push_back(pred as u32);
                }
            }
        }
        dist
    }
}
