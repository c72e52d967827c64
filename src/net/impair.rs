//! A seeded impairment of outgoing datagrams: loss, extra delay, jitter (which reorders) and
//! duplication, for tests on loopback (the kernel here has no netem). Pure: time is passed in,
//! randomness comes from the seed, so the same seed and sends give the same deliveries.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::net::SocketAddr;

/// What happens to each datagram; all zero is a perfect link.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Impairment {
    /// Probability that a datagram is dropped.
    pub loss: f64,
    /// Extra delay of every datagram, seconds.
    pub delay_s: f64,
    /// Uniform extra delay in `0..jitter_s` per datagram: datagrams sent closer together than
    /// that arrive out of order.
    pub jitter_s: f64,
    /// Probability that a datagram is sent twice (the copy with its own jitter).
    pub duplicate: f64,
}

impl Impairment {
    pub fn is_perfect(&self) -> bool {
        self.loss <= 0.0 && self.delay_s <= 0.0 && self.jitter_s <= 0.0 && self.duplicate <= 0.0
    }
}

/// Datagrams waiting for their delivery time.
pub struct ImpairedLink {
    params: Impairment,
    rng: ChaCha8Rng,
    queue: BinaryHeap<Reverse<Pending>>,
    next_order: u64,
    pub dropped: u64,
    pub duplicated: u64,
}

#[derive(PartialEq, Eq, PartialOrd, Ord)]
struct Pending {
    /// Delivery time in microseconds (ordered), then send order (ties keep it).
    due_us: u64,
    order: u64,
    to: SocketAddr,
    bytes: Vec<u8>,
}

impl ImpairedLink {
    pub fn new(params: Impairment, seed: u64) -> Self {
        Self {
            params,
            rng: ChaCha8Rng::seed_from_u64(seed),
            queue: BinaryHeap::new(),
            next_order: 0,
            dropped: 0,
            duplicated: 0,
        }
    }

    /// Hands a datagram to the link at `now_s`; false if the link dropped it.
    pub fn send(&mut self, now_s: f64, to: SocketAddr, bytes: Vec<u8>) -> bool {
        if self.rng.random::<f64>() < self.params.loss {
            self.dropped += 1;
            return false;
        }
        let copies = if self.rng.random::<f64>() < self.params.duplicate {
            self.duplicated += 1;
            2
        } else {
            1
        };
        for _ in 0..copies {
            let jitter = if self.params.jitter_s > 0.0 {
                self.rng.random::<f64>() * self.params.jitter_s
            } else {
                0.0
            };
            let due_s = now_s + self.params.delay_s.max(0.0) + jitter;
            self.queue.push(Reverse(Pending {
                due_us: (due_s.max(0.0) * 1e6) as u64,
                order: self.next_order,
                to,
                bytes: bytes.clone(),
            }));
            self.next_order += 1;
        }
        true
    }

    /// The datagrams due by `now_s`, in delivery order.
    pub fn due(&mut self, now_s: f64) -> Vec<(SocketAddr, Vec<u8>)> {
        let now_us = (now_s.max(0.0) * 1e6) as u64;
        let mut out = Vec::new();
        while self.queue.peek().is_some_and(|p| p.0.due_us <= now_us) {
            let Some(Reverse(p)) = self.queue.pop() else {
                break;
            };
            out.push((p.to, p.bytes));
        }
        out
    }

    /// When the next datagram is due, if any.
    pub fn next_due_s(&self) -> Option<f64> {
        self.queue.peek().map(|p| p.0.due_us as f64 / 1e6)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn addr() -> SocketAddr {
        "127.0.0.1:9".parse().unwrap()
    }

    #[test]
    fn a_perfect_link_delivers_everything_at_once_in_order() {
        let mut link = ImpairedLink::new(Impairment::default(), 1);
        for i in 0..10u8 {
            link.send(1.0, addr(), vec![i]);
        }
        let got: Vec<u8> = link.due(1.0).into_iter().map(|(_, b)| b[0]).collect();
        assert_eq!(got, (0..10).collect::<Vec<u8>>());
    }

    #[test]
    fn loss_duplication_delay_and_reordering_are_seeded() {
        let params = Impairment {
            loss: 0.1,
            delay_s: 0.2,
            jitter_s: 0.05,
            duplicate: 0.05,
        };
        let run = |seed| {
            let mut link = ImpairedLink::new(params, seed);
            for i in 0..10_000u32 {
                link.send(f64::from(i) * 0.01, addr(), i.to_le_bytes().to_vec());
            }
            assert!(link.due(0.199).is_empty(), "nothing before the delay");
            let got: Vec<u32> = link
                .due(1e6)
                .into_iter()
                .map(|(_, b)| u32::from_le_bytes(b.try_into().unwrap()))
                .collect();
            (got, link.dropped, link.duplicated)
        };
        let (got, dropped, duplicated) = run(7);
        assert_eq!(run(7).0, got, "same seed, same deliveries");
        assert!((800..1200).contains(&dropped), "about 10 % lost: {dropped}");
        assert!(
            (300..700).contains(&duplicated),
            "about 5 % doubled: {duplicated}"
        );
        assert_eq!(got.len() as u64, 10_000 - dropped + duplicated);
        assert!(
            got.windows(2).any(|w| w[1] < w[0]),
            "some arrive out of order"
        );
    }
}
