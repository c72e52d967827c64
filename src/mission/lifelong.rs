//! Lifelong missions (beyond the thesis, whose missions end once every robot rests): the shift
//! of a warehouse, where each robot that reaches its last goal is given a new task, a station
//! drawn from a seeded stream, until the shift's simulated time is over. Pure: the stream is a
//! function of the seed, the robot and the number of its task, so a run and its replay, or a
//! central resumed from its journal, draw the same tasks.

use super::RobotId;
use crate::map::StationId;

/// The `[lifelong]` table of a mission.
#[derive(Clone, Debug, PartialEq)]
pub struct Lifelong {
    /// Simulated seconds the shift lasts; no task is given after it.
    pub duration_s: f64,
    /// The task stream's seed.
    pub seed: u64,
    /// The stations tasks are drawn from, ascending; more than there are robots, so a robot
    /// always finds one that no other robot is bound for or stands on.
    pub stations: Vec<StationId>,
}

impl Lifelong {
    /// Whether the shift is still on at `now_s` (simulated seconds since the mission began).
    pub fn on_shift(&self, now_s: f64) -> bool {
        now_s < self.duration_s
    }

    /// The station of `robot`'s task number `task` (counted from 0 for the first task drawn):
    /// the stream's draw, or the first station after it in `stations` (wrapping round) that
    /// `taken` does not refuse; `None` if it refuses them all.
    pub fn task(
        &self,
        robot: RobotId,
        task: u32,
        taken: impl Fn(StationId) -> bool,
    ) -> Option<StationId> {
        if self.stations.is_empty() {
            return None;
        }
        let draw =
            mix(mix(self.seed ^ 0x6c69_6665_6c6f_6e67)
                ^ (u64::from(robot.0) << 32 | u64::from(task)));
        let first = (draw % self.stations.len() as u64) as usize;
        (0..self.stations.len())
            .map(|i| self.stations[(first + i) % self.stations.len()])
            .find(|&s| !taken(s))
    }
}

/// The SplitMix64 finaliser: a well-spread 64-bit hash of `x`.
fn mix(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shift(stations: u32) -> Lifelong {
        Lifelong {
            duration_s: 60.0,
            seed: 7,
            stations: (1..=stations).map(StationId).collect(),
        }
    }

    #[test]
    fn the_stream_is_a_function_of_seed_robot_and_task() {
        let a = shift(50);
        let draws: Vec<_> = (0..20).map(|k| a.task(RobotId(3), k, |_| false)).collect();
        let again: Vec<_> = (0..20).map(|k| a.task(RobotId(3), k, |_| false)).collect();
        assert_eq!(draws, again);
        let other_robot: Vec<_> = (0..20).map(|k| a.task(RobotId(4), k, |_| false)).collect();
        assert_ne!(draws, other_robot);
        let other_seed = Lifelong {
            seed: 8,
            ..a.clone()
        };
        let reseeded: Vec<_> = (0..20)
            .map(|k| other_seed.task(RobotId(3), k, |_| false))
            .collect();
        assert_ne!(draws, reseeded);
        // Spread over the pool, not stuck on a few stations.
        let distinct: std::collections::BTreeSet<_> = draws.iter().flatten().collect();
        assert!(distinct.len() >= 12, "{distinct:?}");
    }

    #[test]
    fn a_taken_station_passes_the_draw_to_the_next_free_one() {
        let a = shift(5);
        let drawn = a.task(RobotId(1), 0, |_| false).unwrap();
        let next = a.task(RobotId(1), 0, |s| s == drawn).unwrap();
        assert_eq!(next.0, drawn.0 % 5 + 1);
        assert_eq!(a.task(RobotId(1), 0, |_| true), None);
        assert_eq!(shift(0).task(RobotId(1), 0, |_| false), None);
    }
}
