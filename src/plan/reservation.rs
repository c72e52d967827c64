//! The reservation table of prioritised TEA*: which robot holds each node at each time layer.
//! Earlier-planned paths become moving obstacles for the robots after them (thesis 2.2.2.2). It
//! is a dense `layers x nodes` array, so a query is one load and a reset one `fill`.

/// No robot holds the node.
const FREE: u16 = 0;

pub struct Reservations {
    nodes: usize,
    layers: usize,
    /// `owner[k * nodes + n]`: 1 + the planning slot of the robot at node n at layer k.
    owner: Vec<u16>,
    /// Per node: the first layer from which no robot ever holds it again (0: never held).
    free_from: Vec<u32>,
}

impl Reservations {
    pub fn new(nodes: usize) -> Self {
        Self {
            nodes,
            layers: 0,
            owner: Vec::new(),
            free_from: vec![0; nodes],
        }
    }

    /// Clears the table for layers `0..=horizon`.
    pub fn reset(&mut self, horizon: u32) {
        self.layers = horizon as usize + 1;
        self.owner.clear();
        self.owner.resize(self.layers * self.nodes, FREE);
        self.free_from.fill(0);
    }

    /// The planning slot (0-based) holding node `n` at layer `k`, if any.
    #[cfg(test)]
    pub fn owner(&self, n: usize, k: u32) -> Option<u16> {
        let o = self.owner[k as usize * self.nodes + n];
        (o != FREE).then(|| o - 1)
    }

    #[inline]
    pub fn is_free(&self, n: usize, k: u32) -> bool {
        self.owner[k as usize * self.nodes + n] == FREE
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

    /// Reserves node `n` at layer `k` for `slot`.
    pub fn reserve(&mut self, n: usize, k: u32, slot: u16) {
        self.owner[k as usize * self.nodes + n] = slot + 1;
        self.free_from[n] = self.free_from[n].max(k + 1);
    }

    /// Reserves node `n` for `slot` from layer `from` to the horizon: a robot holds its final node.
    pub fn hold(&mut self, n: usize, from: u32, slot: u16) {
        for k in from..self.layers as u32 {
            self.owner[k as usize * self.nodes + n] = slot + 1;
        }
        self.free_from[n] = self.layers as u32;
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
        r.hold(2, 3, 1);
        assert_eq!(r.owner(2, 5), Some(1));
        assert_eq!(r.free_from(2), 6);
        r.reset(5);
        assert!(r.is_free(0, 0));
        assert_eq!(r.free_from(2), 0);
    }
}
