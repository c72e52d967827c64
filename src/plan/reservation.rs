//! The reservation table of prioritised TEA*: which robot holds each node at each time layer.
//! Earlier-planned paths become moving obstacles for the robots after them (thesis 2.2.2.2). It
//! is a dense `layers x nodes` array, so a query is one or two loads; a robot holding its final
//! node is one number per node, not a run of cells; and a reset clears only the cells written.

/// No robot holds the node.
const FREE: u16 = 0;

pub struct Reservations {
    nodes: usize,
    layers: usize,
    /// `owner[k * nodes + n]`: 1 + the planning slot of the robot at node n at layer k.
    owner: Vec<u16>,
    /// Indices of `owner` written since the last reset.
    written: Vec<u32>,
    /// Per node: the first layer from which no robot ever holds it again (0: never held).
    free_from: Vec<u32>,
    /// Per node: the layer from which a robot holds it to the horizon (`u32::MAX`: nobody).
    held_from: Vec<u32>,
    /// Per node: the layers at which robots pass through it, ascending: the safe intervals of
    /// the interval search are the gaps between them (`sipp.rs`).
    passes: Vec<Vec<u32>>,
    /// Nodes whose `passes` are not empty.
    passed: Vec<u32>,
}

impl Reservations {
    pub fn new(nodes: usize) -> Self {
        Self {
            nodes,
            layers: 0,
            owner: Vec::new(),
            written: Vec::new(),
            free_from: vec![0; nodes],
            held_from: vec![u32::MAX; nodes],
            passes: vec![Vec::new(); nodes],
            passed: Vec::new(),
        }
    }

    /// Clears the table for layers `0..=horizon`.
    pub fn reset(&mut self, horizon: u32) {
        for &i in &self.written {
            self.owner[i as usize] = FREE;
        }
        self.written.clear();
        for &n in &self.passed {
            self.passes[n as usize].clear();
        }
        self.passed.clear();
        self.layers = horizon as usize + 1;
        if self.owner.len() < self.layers * self.nodes {
            self.owner.resize(self.layers * self.nodes, FREE);
        }
        self.free_from.fill(0);
        self.held_from.fill(u32::MAX);
    }

    /// The planning slot (0-based) moving through node `n` at layer `k`, if any (holds aside).
    #[cfg(test)]
    pub fn owner(&self, n: usize, k: u32) -> Option<u16> {
        let o = self.owner[k as usize * self.nodes + n];
        (o != FREE).then(|| o - 1)
    }

    #[inline]
    pub fn is_free(&self, n: usize, k: u32) -> bool {
        self.owner[k as usize * self.nodes + n] == FREE && k < self.held_from[n]
    }

    /// Whether moving from `from` to `to` between layers k and k+1 swaps places with a robot
    /// going the other way along the same link.
    #[inline]
    pub fn is_swap(&self, from: usize, to: usize, k: u32) -> bool {
        let o = self.owner[k as usize * self.nodes + to];
        o != FREE && self.owner[(k as usize + 1) * self.nodes + from] == o
    }

    /// The first layer from which node `n` is never held again.
    #[inline]
    pub fn free_from(&self, n: usize) -> u32 {
        self.free_from[n]
    }

    /// The layer from which some robot holds node `n` for good, if one does.
    #[inline]
    pub fn held_from(&self, n: usize) -> Option<u32> {
        let h = self.held_from[n];
        (h != u32::MAX).then_some(h)
    }

    /// Reserves node `n` at layer `k` for `slot`.
    pub fn reserve(&mut self, n: usize, k: u32, slot: u16) {
        let i = k as usize * self.nodes + n;
        self.owner[i] = slot + 1;
        self.written.push(i as u32);
        self.free_from[n] = self.free_from[n].max(k + 1);
        let passes = &mut self.passes[n];
        if passes.is_empty() {
            self.passed.push(n as u32);
        }
        // A path reserves its layers in order, so this is mostly a push.
        match passes.last() {
            Some(&last) if last > k => {
                let at = passes.partition_point(|&p| p < k);
                passes.insert(at, k);
            }
            _ => passes.push(k),
        }
    }

    /// The layers at which robots pass through node `n`, ascending (holds aside).
    #[inline]
    pub fn passes(&self, n: usize) -> &[u32] {
        &self.passes[n]
    }

    /// Holds node `n` from layer `from` to the horizon: a robot rests on its final node.
    pub fn hold(&mut self, n: usize, from: u32) {
        self.free_from[n] = self.layers as u32;
        self.held_from[n] = self.held_from[n].min(from);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reserve_hold_and_swap() {
        let mut r = Reservations::new(3);
        r.reset(5);
        r.reserve(0, 0, 0);
        r.reserve(1, 1, 0);
        assert_eq!(r.owner(0, 0), Some(0));
        assert!(r.is_free(0, 1));
        // Robot 0 goes 0 -> 1; another going 1 -> 0 at the same time would swap.
        assert!(r.is_swap(1, 0, 0));
        assert!(!r.is_swap(2, 0, 0));
        assert_eq!(r.free_from(1), 2);
        r.hold(2, 3);
        assert!(!r.is_free(2, 5) && !r.is_free(2, 3) && r.is_free(2, 2));
        assert_eq!(r.free_from(2), 6);
        assert_eq!(r.held_from(2), Some(3));
        assert_eq!(r.held_from(1), None);
        r.reset(7);
        assert!(r.is_free(0, 0) && r.is_free(1, 1) && r.is_free(2, 7));
        assert_eq!(r.free_from(2), 0);
    }
}
