//! Seeded noise for the simulated fleet: wheel disturbances for the body and jitter for the
//! simulated camera. Every number comes from a ChaCha8 stream derived from the run's seed and
//! the robot's index, so a run replays exactly and one robot's draws never shift another's.
//!
//! Wheel model: each wheel's ground speed is its stepper speed times
//! `1 + slip(t) + ripple(t)`. The slip is a relative speed error (rubber slipping on the floor,
//! a wheel radius a little off) drawn from a normal distribution at knots every
//! `slip_segment_s` and linearly interpolated between them, so it drifts slowly rather than
//! jumping; a wheel difference of a few percent is what turns the thesis robots a few degrees
//! off over a link (Table 3.1). The ripple is a sinusoid of fixed period with a random phase per
//! wheel, standing in for wheel eccentricity. Localisation jitter is white Gaussian noise on x,
//! y and theta, one draw per simulated camera packet (thesis 3.3).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::sim::kinematics::WheelDisturbance;

/// Magnitudes of the noise; `Default` is a plausible small robot, [`NoiseParams::none`] is a
/// perfect one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseParams {
    /// Standard deviation of each wheel's relative slip at a knot (0.02 = 2 %).
    pub wheel_slip_sigma: f64,
    /// Time between slip knots.
    pub slip_segment_s: f64,
    /// Peak relative amplitude of the speed ripple (0.03 = 3 %).
    pub speed_ripple_amplitude: f64,
    pub ripple_period_s: f64,
    /// Standard deviation of the camera's position error on each axis.
    pub localisation_jitter_m: f64,
    /// Standard deviation of the camera's heading error.
    pub localisation_jitter_rad: f64,
}

impl Default for NoiseParams {
    fn default() -> Self {
        Self {
            // Table 3.1 shows headings a few degrees off after 0.2 m; 2 % per wheel on an 8 cm
            // base gives that order of drift.
            wheel_slip_sigma: 0.02,
            // Slow against a 170 ms localisation cycle, fast against a ~5 s link (3.4.4).
            slip_segment_s: 0.5,
            speed_ripple_amplitude: 0.03,
            // The thesis gives no wheel size: 4 s is one turn of a ~5 cm wheel at 4.09 cm/s.
            ripple_period_s: 4.0,
            // A few millimetres and about half a degree: ArUco on a 10 cm tag seen from above
            // (3.3); the thesis reports no figure.
            localisation_jitter_m: 0.003,
            localisation_jitter_rad: 0.01,
        }
    }
}

impl NoiseParams {
    /// No noise at all: wheel gains exactly 1.0 and zero jitter.
    pub fn none() -> Self {
        Self {
            wheel_slip_sigma: 0.0,
            speed_ripple_amplitude: 0.0,
            localisation_jitter_m: 0.0,
            localisation_jitter_rad: 0.0,
            ..Self::default()
        }
    }
}

/// Slip knots are read at fixed positions of their stream, this many 32-bit words apart (one
/// ChaCha block; a knot uses 4), so a knot's value depends only on its index.
const WORDS_PER_KNOT: u128 = 16;

/// The slip stream of robot `i` is `SLIP_STREAM | i`, disjoint from the jitter stream `i`.
const SLIP_STREAM: u64 = 1 << 32;

/// A slip draw beyond three standard deviations is clamped, so a tail value cannot stop a wheel.
const SLIP_CLAMP_SIGMAS: f64 = 3.0;

/// The noise source of one robot.
#[derive(Clone, Debug)]
pub struct Noise {
    params: NoiseParams,
    /// Jitter draws, in call order.
    rng: ChaCha8Rng,
    /// Slip knots, read by position so that the slip is a function of time alone.
    slip_rng: ChaCha8Rng,
    ripple_phase_rad: [f64; 2],
    /// The last two knots read: (index k, slip at k, slip at k + 1), per wheel [left, right].
    knots: Option<(u64, [f64; 2], [f64; 2])>,
}

impl Noise {
    /// The noise of robot `robot_index` in the run seeded with `seed`.
    pub fn new(seed: u64, robot_index: u32, params: NoiseParams) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(u64::from(robot_index));
        let mut slip_rng = ChaCha8Rng::seed_from_u64(seed);
        slip_rng.set_stream(SLIP_STREAM | u64::from(robot_index));
        let ripple_phase_rad = [
            rng.random::<f64>() * std::f64::consts::TAU,
            rng.random::<f64>() * std::f64::consts::TAU,
        ];
        Self {
            params,
            rng,
            slip_rng,
            ripple_phase_rad,
            knots: None,
        }
    }

    /// The wheel gains at time `t_s` (see the module doc). The result depends on `t_s` only,
    /// not on how often or in which order this is called; negative or non-finite times count
    /// as 0.
    pub fn wheel_disturbance(&mut self, t_s: f64) -> WheelDisturbance {
        let t_s = if t_s.is_finite() { t_s.max(0.0) } else { 0.0 };
        let segment_s = self.params.slip_segment_s;
        let position = if segment_s > 0.0 {
            t_s / segment_s
        } else {
            0.0
        };
        // `as` saturates; a time past u64::MAX segments is not a simulation anyone runs.
        let index = position.floor() as u64;
        let fraction = position - position.floor();
        let (now, next) = self.knots_at(index);
        let slip = |wheel: usize| now[wheel] + (next[wheel] - now[wheel]) * fraction;
        let period_s = self.params.ripple_period_s;
        let cycle_rad = if period_s > 0.0 {
            std::f64::consts::TAU * t_s / period_s
        } else {
            0.0
        };
        let amplitude = self.params.speed_ripple_amplitude;
        let ripple = |wheel: usize| amplitude * (cycle_rad + self.ripple_phase_rad[wheel]).sin();
        WheelDisturbance {
            left_gain: (1.0 + slip(0) + ripple(0)).max(0.0),
            right_gain: (1.0 + slip(1) + ripple(1)).max(0.0),
        }
    }

    /// One localisation error `(dx_m, dy_m, dtheta_rad)`, Gaussian and independent per axis.
    /// Each call consumes the next draws of this robot's jitter stream.
    pub fn jitter(&mut self) -> (f64, f64, f64) {
        let (dx, dy) = normal_pair(&mut self.rng);
        let (dtheta, _) = normal_pair(&mut self.rng);
        (
            dx * self.params.localisation_jitter_m,
            dy * self.params.localisation_jitter_m,
            dtheta * self.params.localisation_jitter_rad,
        )
    }

    fn knots_at(&mut self, index: u64) -> ([f64; 2], [f64; 2]) {
        let pair = match self.knots {
            Some((k, now, next)) if k == index => (now, next),
            Some((k, _, next)) if k.checked_add(1) == Some(index) => {
                (next, self.knot(index.saturating_add(1)))
            }
            _ => (self.knot(index), self.knot(index.saturating_add(1))),
        };
        self.knots = Some((index, pair.0, pair.1));
        pair
    }

    /// The slip of both wheels at knot `index`, read at a fixed place of the slip stream.
    fn knot(&mut self, index: u64) -> [f64; 2] {
        self.slip_rng
            .set_word_pos(u128::from(index) * WORDS_PER_KNOT);
        let (left, right) = normal_pair(&mut self.slip_rng);
        let sigma = self.params.wheel_slip_sigma;
        [
            left.clamp(-SLIP_CLAMP_SIGMAS, SLIP_CLAMP_SIGMAS) * sigma,
            right.clamp(-SLIP_CLAMP_SIGMAS, SLIP_CLAMP_SIGMAS) * sigma,
        ]
    }
}

/// Two independent standard normal values by the Box-Muller transform (`rand` without default
/// features has no normal distribution, and `rand_distr` is not a dependency).
fn normal_pair(rng: &mut ChaCha8Rng) -> (f64, f64) {
    // random::<f64>() is in [0, 1); 1 - u is in (0, 1], so the logarithm is finite.
    let u1 = 1.0 - rng.random::<f64>();
    let u2 = rng.random::<f64>();
    let radius = (-2.0 * u1.ln()).sqrt();
    let angle_rad = std::f64::consts::TAU * u2;
    (radius * angle_rad.cos(), radius * angle_rad.sin())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::clock::Tick;

    fn record(noise: &mut Noise, ticks: u64) -> Vec<(f64, f64, (f64, f64, f64))> {
        (0..ticks)
            .map(|t| {
                let d = noise.wheel_disturbance(Tick(t).seconds());
                (d.left_gain, d.right_gain, noise.jitter())
            })
            .collect()
    }

    #[test]
    fn same_seed_and_robot_replay_exactly() {
        let params = NoiseParams::default();
        let a = record(&mut Noise::new(42, 1, params), 500);
        let b = record(&mut Noise::new(42, 1, params), 500);
        assert_eq!(a, b);
    }

    #[test]
    fn robots_and_seeds_get_different_streams() {
        let params = NoiseParams::default();
        let base = record(&mut Noise::new(42, 0, params), 100);
        let other_robot = record(&mut Noise::new(42, 1, params), 100);
        let other_seed = record(&mut Noise::new(43, 0, params), 100);
        assert_ne!(base, other_robot);
        assert_ne!(base, other_seed);
        // Not merely shifted: no value of robot 0 appears in robot 1's jitter.
        assert!(base.iter().all(|b| other_robot.iter().all(|o| o.2 != b.2)));
    }

    #[test]
    fn no_noise_is_exactly_no_noise() {
        let mut noise = Noise::new(7, 2, NoiseParams::none());
        for t in [0.0, 0.01, 0.49, 0.5, 3.17, 1e6, -1.0, f64::NAN] {
            assert_eq!(
                noise.wheel_disturbance(t),
                WheelDisturbance::NONE,
                "t = {t}"
            );
        }
        for _ in 0..100 {
            assert_eq!(noise.jitter(), (0.0, 0.0, 0.0));
        }
    }

    #[test]
    fn slip_depends_on_time_not_on_the_call_pattern() {
        let params = NoiseParams::default();
        let mut every_tick = Noise::new(5, 0, params);
        let mut values = Vec::new();
        for t in 0..400 {
            values.push(every_tick.wheel_disturbance(Tick(t).seconds()));
        }
        let mut sparse = Noise::new(5, 0, params);
        sparse.jitter(); // jitter draws do not disturb the slip stream
        for t in [327_u64, 12, 399, 0, 200, 201] {
            assert_eq!(
                sparse.wheel_disturbance(Tick(t).seconds()),
                values[t as usize]
            );
        }
    }

    #[test]
    fn gains_stay_near_one_and_drift_smoothly() {
        let params = NoiseParams::default();
        let mut noise = Noise::new(11, 0, params);
        let bound = SLIP_CLAMP_SIGMAS * params.wheel_slip_sigma + params.speed_ripple_amplitude;
        let mut previous = noise.wheel_disturbance(0.0);
        let mut sum = 0.0;
        let ticks = 20_000;
        for t in 1..ticks {
            let d = noise.wheel_disturbance(Tick(t).seconds());
            for gain in [d.left_gain, d.right_gain] {
                assert!((gain - 1.0).abs() <= bound + 1e-12, "{gain}");
            }
            // One 10 ms tick moves the slip by at most 1/50 of a knot-to-knot step.
            assert!((d.left_gain - previous.left_gain).abs() < 0.01);
            sum += d.left_gain;
            previous = d;
        }
        let mean = sum / (ticks - 1) as f64;
        assert!((mean - 1.0).abs() < 0.01, "mean gain {mean}");
        assert_ne!(previous, WheelDisturbance::NONE);
    }

    #[test]
    fn jitter_has_the_configured_spread() {
        let params = NoiseParams::default();
        let mut noise = Noise::new(3, 0, params);
        let samples: Vec<_> = (0..4000).map(|_| noise.jitter()).collect();
        let rms = |f: fn(&(f64, f64, f64)) -> f64| {
            (samples.iter().map(|s| f(s).powi(2)).sum::<f64>() / samples.len() as f64).sqrt()
        };
        let rx = rms(|s| s.0);
        let ry = rms(|s| s.1);
        let rt = rms(|s| s.2);
        assert!(
            (rx / params.localisation_jitter_m - 1.0).abs() < 0.06,
            "{rx}"
        );
        assert!(
            (ry / params.localisation_jitter_m - 1.0).abs() < 0.06,
            "{ry}"
        );
        assert!(
            (rt / params.localisation_jitter_rad - 1.0).abs() < 0.06,
            "{rt}"
        );
    }
}
