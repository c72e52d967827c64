//! The simulator's virtual clock: time advances in fixed ticks of [`TICK_MS`], never from the
//! wall clock, so a run with the same seed replays tick for tick. The thesis cycles fit the tick
//! exactly: localisation packets every 170 ms (3.3) and command lists every 80 ms (3.4).

/// The length of one simulator tick. 10 ms divides both thesis cycles (170 ms, 80 ms) and is
/// short against the robot's motion: at 4.09 cm/s (3.2.1, 3.4.3) a tick moves it 0.4 mm.
pub const TICK_MS: u64 = 10;

/// [`TICK_MS`] in seconds, the `dt_s` of one physics step.
pub const TICK_S: f64 = TICK_MS as f64 / 1000.0;

/// Period of the Robot Localisation Module's packets (thesis 3.3).
pub const LOCALISATION_PERIOD_MS: u64 = 170;

/// Period of the command lists the Central Control Module sends (thesis 3.4).
pub const CONTROL_PERIOD_MS: u64 = 80;

/// A count of ticks since the start of a run; tick `n` is at time `n x TICK_MS`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Tick(pub u64);

impl Tick {
    pub const ZERO: Tick = Tick(0);

    /// The last tick at or before `ms` (times between ticks round down).
    pub fn from_ms(ms: u64) -> Self {
        Self(ms / TICK_MS)
    }

    /// The time of this tick in milliseconds (saturating; u64 ms is ~585 million years).
    pub fn ms(self) -> u64 {
        self.0.saturating_mul(TICK_MS)
    }

    /// The time of this tick in seconds.
    pub fn seconds(self) -> f64 {
        self.ms() as f64 / 1000.0
    }

    /// The tick after this one.
    pub fn next(self) -> Self {
        Self(self.0.saturating_add(1))
    }

    /// True on ticks whose time is a whole multiple of `period_ms`, tick 0 included. A period
    /// that is not a multiple of [`TICK_MS`] fires only where the two coincide (25 ms: at 50 ms,
    /// 100 ms, ...); a zero period never fires.
    pub fn is_every(self, period_ms: u64) -> bool {
        period_ms != 0 && self.ms() % period_ms == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_convert_to_time() {
        assert_eq!(Tick(17).ms(), 170);
        assert!((Tick(17).seconds() - 0.17).abs() < 1e-12);
        assert_eq!(Tick::from_ms(170), Tick(17));
        assert_eq!(Tick::from_ms(179), Tick(17));
        assert_eq!(Tick(3).next(), Tick(4));
        assert_eq!(Tick(u64::MAX).next(), Tick(u64::MAX));
        assert!((TICK_S - 0.01).abs() < 1e-15);
    }

    #[test]
    fn thesis_cycles_fire_on_their_multiples() {
        let localisation: Vec<u64> = (0..60)
            .map(Tick)
            .filter(|t| t.is_every(LOCALISATION_PERIOD_MS))
            .map(|t| t.0)
            .collect();
        assert_eq!(localisation, vec![0, 17, 34, 51]);
        let control: Vec<u64> = (0..25)
            .map(Tick)
            .filter(|t| t.is_every(CONTROL_PERIOD_MS))
            .map(|t| t.0)
            .collect();
        assert_eq!(control, vec![0, 8, 16, 24]);
        assert!(!Tick(3).is_every(25) && Tick(5).is_every(25));
        assert!(!Tick(0).is_every(0));
    }
}
