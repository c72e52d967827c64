//! When a zone is active: always, in windows, or in seeded random on/off periods. The random
//! schedule is drawn lazily forward from the zone's own ChaCha8 stream and cached, so it is a
//! function of time alone; the cache is bounded, and a query before the cached span redraws the
//! schedule from the start of the stream.

use super::Activity;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// At most this many period boundaries are kept; beyond it the older half is dropped.
const MAX_CACHED_BOUNDARIES: usize = 4096;

#[derive(Clone, Debug)]
pub(super) enum Schedule {
    Always,
    Windows(Vec<(f64, f64)>),
    Random(Box<RandomSchedule>),
    Periodic { start_s: f64, period_s: f64 },
}

impl Schedule {
    pub(super) fn new(activity: &Activity, seed: u64, stream: u64) -> Self {
        match activity {
            Activity::Always => Self::Always,
            Activity::Windows(w) => Self::Windows(w.clone()),
            &Activity::Random {
                mean_on_s,
                mean_off_s,
            } => Self::Random(Box::new(RandomSchedule::new(
                seed, stream, mean_on_s, mean_off_s,
            ))),
            &Activity::Periodic { start_s, period_s } => Self::Periodic { start_s, period_s },
        }
    }

    pub(super) fn is_active(&mut self, t_s: f64) -> bool {
        match self {
            Self::Always => true,
            Self::Windows(windows) => windows.iter().any(|&(a, b)| a <= t_s && t_s < b),
            Self::Random(r) => r.is_active(t_s),
            Self::Periodic { start_s, period_s } => {
                if !(t_s >= *start_s && *period_s > 0.0) {
                    return false;
                }
                // Even periods since the start are on, odd ones off.
                ((t_s - *start_s) / *period_s).floor() as u64 % 2 == 0
            }
        }
    }
}

/// Alternating off/on periods with exponential lengths, starting off at t = 0.
#[derive(Clone, Debug)]
pub(super) struct RandomSchedule {
    seed: u64,
    stream: u64,
    mean_on_s: f64,
    mean_off_s: f64,
    rng: ChaCha8Rng,
    /// Increasing switch times; the first cached one is switch number `dropped`.
    boundaries: Vec<f64>,
    /// Switches dropped from the front of the cache (their parity keeps on/off straight).
    dropped: u64,
    /// The time of the last switch drawn (0 before any).
    last_s: f64,
}

impl RandomSchedule {
    fn new(seed: u64, stream: u64, mean_on_s: f64, mean_off_s: f64) -> Self {
        let mut s = Self {
            seed,
            stream,
            mean_on_s,
            mean_off_s,
            rng: ChaCha8Rng::seed_from_u64(seed),
            boundaries: Vec::new(),
            dropped: 0,
            last_s: 0.0,
        };
        s.rewind();
        s
    }

    fn rewind(&mut self) {
        self.rng = ChaCha8Rng::seed_from_u64(self.seed);
        self.rng.set_stream(self.stream);
        self.boundaries.clear();
        self.dropped = 0;
        self.last_s = 0.0;
    }

    /// Draws the next switch: the end of an off period (even switches) or an on period (odd).
    fn draw(&mut self) {
        let switches = self.dropped + self.boundaries.len() as u64;
        let mean_s = if switches % 2 == 0 {
            self.mean_off_s
        } else {
            self.mean_on_s
        };
        // Exponential by inversion; 1 - u is in (0, 1], so the logarithm is finite.
        let u: f64 = self.rng.random();
        self.last_s += -mean_s * (1.0 - u).ln();
        if self.boundaries.len() >= MAX_CACHED_BOUNDARIES {
            let half = MAX_CACHED_BOUNDARIES / 2;
            self.boundaries.drain(..half);
            self.dropped += half as u64;
        }
        self.boundaries.push(self.last_s);
    }

    fn is_active(&mut self, t_s: f64) -> bool {
        if !t_s.is_finite() || t_s < 0.0 {
            return false;
        }
        if self.dropped > 0 && self.boundaries.first().is_some_and(|&b| t_s < b) {
            self.rewind();
        }
        // Draw until a switch lies after `t_s`; each draw adds a positive mean, so this ends
        // (a zero-length period only delays it by one draw).
        while self.boundaries.last().is_none_or(|&b| b <= t_s) {
            self.draw();
        }
        let passed = self.dropped + self.boundaries.partition_point(|&b| b <= t_s) as u64;
        passed % 2 == 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_periodic_zone_is_on_for_a_period_then_off_for_one_from_its_start() {
        let mut s = Schedule::new(
            &Activity::Periodic {
                start_s: 10.0,
                period_s: 2.0,
            },
            1,
            1,
        );
        for (t, want) in [
            (9.99, false),
            (10.0, true),
            (11.99, true),
            (12.0, false),
            (13.99, false),
            (14.0, true),
            (f64::NAN, false),
        ] {
            assert_eq!(s.is_active(t), want, "t = {t}");
        }
    }

    #[test]
    fn a_long_schedule_stays_bounded_and_still_answers_the_past() {
        let mut s = RandomSchedule::new(4, 1, 0.01, 0.01);
        let early: Vec<bool> = (0..100)
            .map(|i| s.is_active(f64::from(i) * 0.003))
            .collect();
        // 1000 s at 10 ms per period: about 100 000 switches, far over the cache bound.
        let late = s.is_active(1000.0);
        assert!(s.boundaries.len() <= MAX_CACHED_BOUNDARIES);
        assert!(s.dropped > 0);
        let again: Vec<bool> = (0..100)
            .map(|i| s.is_active(f64::from(i) * 0.003))
            .collect();
        assert_eq!(early, again);
        assert_eq!(s.is_active(1000.0), late);
    }
}
