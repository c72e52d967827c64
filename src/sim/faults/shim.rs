//! A seeded one-way packet link: each packet is lost with probability `loss`, otherwise
//! delivered `delay_s` later, and then a second time with probability `duplicate`. Each packet
//! takes exactly two draws of the link's ChaCha8 stream, so packet n's fate depends on the seed,
//! the stream and n only, not on the packet's content or on when `deliver` is called.

use super::PacketFaults;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::VecDeque;

/// Packets in flight beyond this are lost, like a full socket buffer (at the thesis's 80 ms
/// cycle a 5 s delay holds about 130, duplicates included).
pub const MAX_IN_FLIGHT: usize = 1024;

/// Delivery is due at `sent + delay` give or take this, so float sums of tick times and delays
/// do not slip a packet by a tick.
const DUE_TOLERANCE_S: f64 = 1e-9;

#[derive(Clone, Debug)]
pub struct PacketShim<T> {
    faults: PacketFaults,
    rng: ChaCha8Rng,
    /// (due time, packet) in send order; the delay is fixed, so due times never decrease.
    in_flight: VecDeque<(f64, T)>,
}

impl<T: Clone> PacketShim<T> {
    /// A link on ChaCha8 stream `stream` of `seed`; give each link of a run its own stream.
    pub fn new(faults: PacketFaults, seed: u64, stream: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        Self {
            faults,
            rng,
            in_flight: VecDeque::new(),
        }
    }

    /// Sends `msg` at `now_s`.
    pub fn send(&mut self, now_s: f64, msg: T) {
        let lost = self.rng.random::<f64>() < self.faults.loss;
        let duplicated = self.rng.random::<f64>() < self.faults.duplicate;
        if lost {
            return;
        }
        let due_s = now_s + self.faults.delay_s;
        if duplicated && self.in_flight.len() + 1 < MAX_IN_FLIGHT {
            self.in_flight.push_back((due_s, msg.clone()));
        }
        if self.in_flight.len() < MAX_IN_FLIGHT {
            self.in_flight.push_back((due_s, msg));
        }
    }

    /// The packets due by `now_s`, in send order.
    pub fn deliver(&mut self, now_s: f64) -> Vec<T> {
        let mut out = Vec::new();
        while self
            .in_flight
            .front()
            .is_some_and(|&(due_s, _)| due_s <= now_s + DUE_TOLERANCE_S)
        {
            if let Some((_, msg)) = self.in_flight.pop_front() {
                out.push(msg);
            }
        }
        out
    }

    pub fn in_flight(&self) -> usize {
        self.in_flight.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn faults(loss: f64, delay_s: f64, duplicate: f64) -> PacketFaults {
        PacketFaults {
            loss,
            delay_s,
            duplicate,
        }
    }

    #[test]
    fn no_faults_deliver_everything_at_once_in_order() {
        let mut shim = PacketShim::new(PacketFaults::default(), 1, 0);
        for i in 0..100 {
            shim.send(0.5, i);
        }
        assert_eq!(shim.deliver(0.5), (0..100).collect::<Vec<_>>());
        assert!(shim.deliver(10.0).is_empty());
    }

    #[test]
    fn the_delay_is_exact() {
        let mut shim = PacketShim::new(faults(0.0, 0.1, 0.0), 1, 0);
        shim.send(0.17, "a");
        shim.send(0.25, "b");
        assert!(shim.deliver(0.26).is_empty());
        // 0.17 + 0.1 is not exactly 0.27 in binary; the tick at 0.27 still gets it.
        assert_eq!(shim.deliver(0.27), ["a"]);
        assert!(shim.deliver(0.34).is_empty());
        assert_eq!(shim.deliver(0.35), ["b"]);
    }

    #[test]
    fn loss_and_duplicates_come_at_the_configured_rates() {
        let n = 20_000;
        let mut lossy = PacketShim::new(faults(0.1, 0.0, 0.0), 5, 0);
        let mut delivered = 0;
        for i in 0..n {
            lossy.send(0.0, i);
            delivered += lossy.deliver(0.0).len();
        }
        let loss = 1.0 - delivered as f64 / f64::from(n);
        assert!((loss - 0.1).abs() < 0.01, "loss {loss}");

        let mut doubling = PacketShim::new(faults(0.0, 0.0, 0.05), 5, 0);
        let mut copies = Vec::new();
        for i in 0..n {
            doubling.send(0.0, i);
            copies.extend(doubling.deliver(0.0));
        }
        let extra = (copies.len() - n as usize) as f64 / f64::from(n);
        assert!((extra - 0.05).abs() < 0.008, "duplicates {extra}");
        // A duplicate follows its original directly: send order is kept.
        assert!(copies.windows(2).all(|w| w[0] <= w[1]));
    }

    #[test]
    fn the_same_seed_and_stream_give_the_same_fates() {
        let run = |seed, stream| {
            let mut shim = PacketShim::new(faults(0.3, 0.0, 0.3), seed, stream);
            (0..500)
                .flat_map(|i| {
                    shim.send(0.0, i);
                    shim.deliver(0.0)
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(run(1, 0), run(1, 0));
        assert_ne!(run(1, 0), run(1, 1));
        assert_ne!(run(1, 0), run(2, 0));
    }

    #[test]
    fn in_flight_packets_are_bounded() {
        let mut shim = PacketShim::new(faults(0.0, 5.0, 1.0), 1, 0);
        for i in 0..5000 {
            shim.send(0.0, i);
        }
        assert_eq!(shim.in_flight(), MAX_IN_FLIGHT);
        assert_eq!(shim.deliver(5.0).len(), MAX_IN_FLIGHT);
    }
}
