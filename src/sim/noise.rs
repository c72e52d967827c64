//! Seeded noise for the simulated fleet: wheel disturbances for the body and jitter for the
//! simulated camera. Every number comes from a ChaCha8 stream derived from the run's seed and
//! the robot's index, so a run replays exactly and one robot's draws never shift another's.
//!
//! Wheel model: each wheel's ground speed is its stepper speed times
//! `(1 + pace(t)) (1 + slip(t) + ripple(t))`.
//! - The slip is a relative speed error of one wheel (rubber slipping on the floor, a wheel
//!   radius a little off) drawn from a normal distribution at knots every `slip_segment_s` and
//!   linearly interpolated between them, so it drifts slowly rather than jumping; a wheel
//!   difference of a few percent is what turns the thesis robots a few degrees off over a link
//!   (Table 3.1).
//! - The pace is a relative speed error common to both wheels (floor grip, battery level, steps
//!   lost under load) that changes about once per plan step. It is what spreads the time of one
//!   step: the thesis measured a 0.2 m link at 4.97 s with a standard deviation of 0.59 s
//!   (Table 3.1) and a quarter turn at 4.29 s with 0.37 s (Table 3.2), and
//!   `tests/calibration.rs` holds the simulated spread to those figures.
//! - The ripple is a sinusoid of fixed period with a random phase per wheel, standing in for
//!   wheel eccentricity.
//!
//! Localisation jitter is white Gaussian noise on x, y and theta, one draw per simulated camera
//! packet (thesis 3.3).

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
    /// Standard deviation of the common (both-wheel) relative speed error at a knot.
    pub pace_sigma: f64,
    /// Time between pace knots.
    pub pace_segment_s: f64,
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
            // Calibrated to the spread of step times in thesis Tables 3.1 and 3.2 (standard
            // deviations 0.59 s on 4.97 s and 0.37 s on 4.29 s); see `tests/calibration.rs`.
            pace_sigma: 0.12,
            // About one plan step, so one step's pace is mostly one draw.
            pace_segment_s: 5.0,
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
            pace_sigma: 0.0,
            speed_ripple_amplitude: 0.0,
            localisation_jitter_m: 0.0,
            localisation_jitter_rad: 0.0,
            ..Self::default()
        }
    }
}

/// Knots are read at fixed positions of their stream, this many 32-bit words apart (one
/// ChaCha block; a knot uses 4), so a knot's value depends only on its index.
const WORDS_PER_KNOT: u128 = 16;

/// The slip stream of robot `i` is `SLIP_STREAM | i`, the pace stream `PACE_STREAM | i`, both
/// disjoint from the jitter stream `i`.
const SLIP_STREAM: u64 = 1 << 32;
const PACE_STREAM: u64 = 2 << 32;

/// A knot draw beyond three standard deviations is clamped, so a tail value cannot stop a wheel.
const KNOT_CLAMP_SIGMAS: f64 = 3.0;

/// A pair of slowly drifting random values: normal draws at knots `segment_s` apart, linearly
/// interpolated. Knots are read by position, so a value is a function of time alone.
#[derive(Clone, Debug)]
struct KnotSeries {
    rng: ChaCha8Rng,
    segment_s: f64,
    sigma: f64,
    /// The last two knots read: (index k, values at k, values at k + 1).
    cache: Option<(u64, [f64; 2], [f64; 2])>,
}

impl KnotSeries {
    fn new(seed: u64, stream: u64, segment_s: f64, sigma: f64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        Self {
            rng,
            segment_s,
            sigma,
            cache: None,
        }
    }

    /// Both values at `t_s` (already sanitised to a finite, non-negative time).
    fn at(&mut self, t_s: f64) -> [f64; 2] {
        if self.sigma == 0.0 {
            return [0.0, 0.0];
        }
        let position = if self.segment_s > 0.0 {
            t_s / self.segment_s
        } else {
            0.0
        };
        // `as` saturates; a time past u64::MAX segments is not a simulation anyone runs.
        let index = position.floor() as u64;
        let fraction = position - position.floor();
        let (now, next) = self.knots_at(index);
        [
            now[0] + (next[0] - now[0]) * fraction,
            now[1] + (next[1] - now[1]) * fraction,
        ]
    }

    fn knots_at(&mut self, index: u64) -> ([f64; 2], [f64; 2]) {
        let pair = match self.cache {
            Some((k, now, next)) if k == index => (now, next),
            Some((k, _, next)) if k.checked_add(1) == Some(index) => {
                (next, self.knot(index.saturating_add(1)))
            }
            _ => (self.knot(index), self.knot(index.saturating_add(1))),
        };
        self.cache = Some((index, pair.0, pair.1));
        pair
    }

    /// The values at knot `index`, read at a fixed place of the stream.
    fn knot(&mut self, index: u64) -> [f64; 2] {
        self.rng.set_word_pos(u128::from(index) * WORDS_PER_KNOT);
        let (a, b) = normal_pair(&mut self.rng);
        [
            a.clamp(-KNOT_CLAMP_SIGMAS, KNOT_CLAMP_SIGMAS) * self.sigma,
            b.clamp(-KNOT_CLAMP_SIGMAS, KNOT_CLAMP_SIGMAS) * self.sigma,
        ]
    }
}

/// The noise source of one robot.
#[derive(Clone, Debug)]
pub struct Noise {
    params: NoiseParams,
    /// Jitter draws, in call order.
    rng: ChaCha8Rng,
    /// Per-wheel slip [left, right].
    slip: KnotSeries,
    /// Common pace error (the first value of the pair).
    pace: KnotSeries,
    ripple_phase_rad: [f64; 2],
}

impl Noise {
    /// The noise of robot `robot_index` in the run seeded with `seed`.
    pub fn new(seed: u64, robot_index: u32, params: NoiseParams) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(u64::from(robot_index));
        let ripple_phase_rad = [
            rng.random::<f64>() * std::f64::consts::TAU,
            rng.random::<f64>() * std::f64::consts::TAU,
        ];
        let robot = u64::from(robot_index);
        Self {
            params,
            rng,
            slip: KnotSeries::new(
                seed,
                SLIP_STREAM | robot,
                params.slip_segment_s,
                params.wheel_slip_sigma,
            ),
            pace: KnotSeries::new(
                seed,
                PACE_STREAM | robot,
                params.pace_segment_s,
                params.pace_sigma,
            ),
            ripple_phase_rad,
        }
    }

    /// The wheel gains at time `t_s` (see the module doc). The result depends on `t_s` only,
    /// not on how often or in which order this is called; negative or non-finite times count
    /// as 0.
    pub fn wheel_disturbance(&mut self, t_s: f64) -> WheelDisturbance {
        let t_s = if t_s.is_finite() { t_s.max(0.0) } else { 0.0 };
        let slip = self.slip.at(t_s);
        let pace = 1.0 + self.pace.at(t_s)[0];
        let period_s = self.params.ripple_period_s;
        let cycle_rad = if period_s > 0.0 {
            std::f64::consts::TAU * t_s / period_s
        } else {
            0.0
        };
        let amplitude = self.params.speed_ripple_amplitude;
        let ripple = |wheel: usize| amplitude * (cycle_rad + self.ripple_phase_rad[wheel]).sin();
        WheelDisturbance {
            left_gain: (pace * (1.0 + slip[0] + ripple(0))).max(0.0),
            right_gain: (pace * (1.0 + slip[1] + ripple(1))).max(0.0),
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
        let bound = (1.0 + KNOT_CLAMP_SIGMAS * params.pace_sigma)
            * (1.0 + KNOT_CLAMP_SIGMAS * params.wheel_slip_sigma + params.speed_ripple_amplitude)
            - 1.0;
        let mut previous = noise.wheel_disturbance(0.0);
        let mut sum = 0.0;
        // 2000 s: 400 pace knots, so the mean is within 0.02 of 1 with a wide margin.
        let ticks = 200_000;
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
        assert!((mean - 1.0).abs() < 0.02, "mean gain {mean}");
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
