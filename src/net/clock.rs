//! The fleet's clock on the wire: simulated seconds since the process started, at the fleet's
//! `time_scale` (simulated seconds per wall second). The core never reads it: the processes
//! read it and pass `now_s` in, as the simulator passes its virtual time.

use std::time::{Duration, Instant};

#[derive(Clone, Copy, Debug)]
pub struct FleetClock {
    start: Instant,
    scale: f64,
}

impl FleetClock {
    pub fn start(scale: f64) -> Self {
        Self {
            start: Instant::now(),
            scale,
        }
    }

    /// Simulated seconds since the start.
    pub fn now_s(&self) -> f64 {
        self.start.elapsed().as_secs_f64() * self.scale
    }

    /// The wall-clock period of a simulated one.
    pub fn wall(&self, simulated: Duration) -> Duration {
        simulated.div_f64(self.scale)
    }

    pub fn scale(&self) -> f64 {
        self.scale
    }
}
