//! The TEA* heuristic: the exact time-free number of steps (moves plus rotations) from every
//! (node, heading) to a goal node, by a reverse breadth-first search over (node, heading).
//! It ignores other robots, locks and fault costs, all of which only add cost, so it is
//! admissible, and each action changes it by at most one step, so it is consistent. It is
//! tighter than the thesis's straight-line distance (2.2.2.2) because it counts turns and follows
//! links. Tables are computed once per goal node and cached for the life of the `Planner`.
//!
//! Without rotation steps (`PlanRequest::rotations` off, for side-by-side figures with planners
//! that have none) a turn is free, so the tables are plain link counts, kept in a second cache.

use crate::geometry::Heading;
use crate::map::NodeIdx;

/// Distance value of a (node, heading) that cannot reach the goal.
pub const UNREACHABLE: u16 = u16::MAX;
/// No node moves into this (node, heading).
const NO_SOURCE: u32 = u32::MAX;

/// Per-goal distance tables over the map's (node, heading) states.
pub struct Heuristics {
    nodes: usize,
    /// Per (node, heading): the node from which one move with that heading arrives here, or
    /// `NO_SOURCE` (one at most: a node has at most one link per 45-degree direction).
    move_source: Vec<u32>,
    /// Whether any link is diagonal; if none is, only the four axis headings are searched and
    /// the diagonal ones are one 45-degree turn from the nearer of them.
    diagonal_links: bool,
    /// Per goal: the table with rotation steps, and the one without.
    tables: [Vec<Option<Box<[u16]>>>; 2],
    /// Which of `tables` the planner asks for now.
    rotations: bool,
    queue: Vec<u32>,
}

impl Heuristics {
    pub fn new(nodes: usize, move_target: &[u32]) -> Self {
        let mut move_source = vec![NO_SOURCE; nodes * Heading::COUNT];
        let mut diagonal_links = false;
        for (state, &target) in move_target.iter().enumerate() {
            if target != u32::MAX {
                let heading = state % Heading::COUNT;
                move_source[target as usize * Heading::COUNT + heading] =
                    (state / Heading::COUNT) as u32;
                diagonal_links |= heading % 2 == 1;
            }
        }
        Self {
            nodes,
            move_source,
            diagonal_links,
            tables: [vec![None; nodes], vec![None; nodes]],
            rotations: true,
            queue: Vec::new(),
        }
    }

    /// Whether the tables asked for from now on count rotation steps.
    pub fn count_rotations(&mut self, rotations: bool) {
        self.rotations = rotations;
    }

    /// The steps-to-goal table for `goal`, indexed by `node * 8 + heading`.
    pub fn table(&mut self, goal: NodeIdx) -> &[u16] {
        let mode = usize::from(self.rotations);
        if self.tables[mode][goal.index()].is_none() {
            let table = self.compute(goal);
            self.tables[mode][goal.index()] = Some(table);
        }
        self.tables[mode][goal.index()].as_deref().unwrap_or(&[])
    }

    /// The table for `goal` if `table` has computed it (else empty).
    pub fn cached(&self, goal: NodeIdx) -> &[u16] {
        self.tables[usize::from(self.rotations)][goal.index()]
            .as_deref()
            .unwrap_or(&[])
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
        if !self.rotations {
            return self.compute_without_rotations(goal);
        }
        let mut dist = vec![UNREACHABLE; self.nodes * Heading::COUNT].into_boxed_slice();
        // A breadth-first search with the queue as a plain array (each state enters it once).
        self.queue.clear();
        let step = if self.diagonal_links { 1 } else { 2 };
        for h in (0..Heading::COUNT).step_by(step) {
            let s = goal.index() * Heading::COUNT + h;
            dist[s] = 0;
            self.queue.push(s as u32);
        }
        // Without diagonal links a 45-degree turn leads nowhere a 90-degree one does not, so the
        // axis headings are searched alone: turns of 90 degrees either way.
        let turns: &[usize] = if self.diagonal_links {
            &[1, 2, 6, 7]
        } else {
            &[2, 6]
        };
        let mut head = 0;
        while let Some(&state) = self.queue.get(head) {
            head += 1;
            let state = state as usize;
            let (node, heading) = (state / Heading::COUNT, state % Heading::COUNT);
            let next = dist[state] + 1;
            // Predecessors by rotation: one step turns by 45 or 90 degrees either way.
            for &turn in turns {
                let pred = node * Heading::COUNT + (heading + turn) % Heading::COUNT;
                if dist[pred] == UNREACHABLE {
                    dist[pred] = next;
                    self.queue.push(pred as u32);
                }
            }
            // The predecessor by a move that arrives here with this heading.
            let source = self.move_source[state];
            if source != NO_SOURCE {
                let pred = source as usize * Heading::COUNT + heading;
                if dist[pred] == UNREACHABLE {
                    dist[pred] = next;
                    self.queue.push(pred as u32);
                }
            }
        }
        if !self.diagonal_links {
            // A diagonal heading: one 45-degree turn onto the nearer axis heading, then as it.
            let goal_base = goal.index() * Heading::COUNT;
            for base in (0..dist.len()).step_by(Heading::COUNT) {
                if base == goal_base {
                    dist[base..base + Heading::COUNT].fill(0);
                    continue;
                }
                for h in (1..Heading::COUNT).step_by(2) {
                    let (a, b) = (dist[base + h - 1], dist[base + (h + 1) % Heading::COUNT]);
                    dist[base + h] = a.min(b).saturating_add(1);
                }
            }
        }
        dist
    }

    /// Links to `goal`, the same for every heading of a node: a turn is free.
    fn compute_without_rotations(&mut self, goal: NodeIdx) -> Box<[u16]> {
        let mut dist = vec![UNREACHABLE; self.nodes * Heading::COUNT].into_boxed_slice();
        self.queue.clear();
        dist[goal.index() * Heading::COUNT..(goal.index() + 1) * Heading::COUNT].fill(0);
        self.queue.push(goal.0);
        let mut head = 0;
        while let Some(&node) = self.queue.get(head) {
            head += 1;
            let node = node as usize;
            let next = dist[node * Heading::COUNT] + 1;
            for heading in 0..Heading::COUNT {
                let source = self.move_source[node * Heading::COUNT + heading];
                if source == NO_SOURCE {
                    continue;
                }
                let base = source as usize * Heading::COUNT;
                if dist[base] == UNREACHABLE {
                    dist[base..base + Heading::COUNT].fill(next);
                    self.queue.push(source);
                }
            }
        }
        dist
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::movingai::parse_grid;
    use std::path::Path;

    /// A floor with pillars and a dead end, so that tables hold turns, detours and walls.
    const FLOOR: &str =
        "type octile\nheight 5\nwidth 7\nmap\n.......\n.@.@.@.\n.......\n@@.@@..\n..@....\n";

    fn heuristics() -> (Heuristics, usize) {
        let grid = parse_grid(FLOOR, Path::new("t.map"), 1.0).unwrap();
        let map = grid.map;
        let mut move_target = vec![u32::MAX; map.node_count() * Heading::COUNT];
        for i in 0..map.node_count() {
            for h in 0..Heading::COUNT {
                if let Some(t) = map.move_target(NodeIdx(i as u32), Heading::wrapping(h)) {
                    move_target[i * Heading::COUNT + h] = t.0;
                }
            }
        }
        (
            Heuristics::new(map.node_count(), &move_target),
            map.node_count(),
        )
    }

    #[test]
    fn axis_headings_alone_give_the_full_search_s_table() {
        let (mut fast, nodes) = heuristics();
        let (mut full, _) = heuristics();
        assert!(!fast.diagonal_links);
        // The full search over all eight headings, as a map with diagonal links is searched.
        full.diagonal_links = true;
        for goal in 0..nodes {
            let goal = NodeIdx(goal as u32);
            assert_eq!(fast.table(goal), full.table(goal), "goal {goal:?}");
        }
    }

    #[test]
    fn without_rotations_a_table_counts_links_only() {
        let (mut h, nodes) = heuristics();
        let with_turns: Vec<u16> = h.table(NodeIdx(0)).to_vec();
        h.count_rotations(false);
        let links = h.table(NodeIdx(0)).to_vec();
        for n in 0..nodes {
            let row = &links[n * Heading::COUNT..(n + 1) * Heading::COUNT];
            // One value per node, never above the count with turns, equal where no turn is due.
            assert!(row.iter().all(|&d| d == row[0]));
            let best_with_turns = with_turns[n * Heading::COUNT..(n + 1) * Heading::COUNT]
                .iter()
                .min()
                .copied()
                .unwrap();
            assert!(row[0] <= best_with_turns);
        }
        assert_eq!(links[0], 0);
        // Node 1 is one link east of the goal on the top row.
        assert_eq!(links[Heading::COUNT], 1);
        h.count_rotations(true);
        assert_eq!(h.table(NodeIdx(0)), &with_turns[..]);
    }
}
