//! Recovery Mode (thesis 5.1): where a robot that ended its mission silent inside a
//! communication fault goes, and by which path.
//!
//! The thesis calls it ideal that the robot works this out by itself, with the map, the
//! stations and the same graph search as the central; it had to send the path by UDP instead.
//! Here both sides call these two functions with the same inputs, so the central's prediction
//! and the robot's own path are the same path by construction, and tests check it. The inputs
//! are only what the robot can know: the map, the mission's stations and its own last command
//! list. Neither side uses the fault map or the rest of the fleet, as in the thesis ("the robot
//! is not expected to know the location and paths of the rest of the fleet nor the faults").

use crate::geometry::Heading;
use crate::map::{Map, NodeIdx};
use crate::mission::{Mission, RobotId};
use crate::plan::{PlanError, PlanRequest, Planner, RobotPlan, RobotRequest};

/// The stations a robot may retreat to, from the mission alone, in tiers tried in order.
///
/// Tier 1 is the thesis's rule (5.1, 5.2.2): every station that is no workstation of any robot
/// and not another robot's rest station. Beyond the thesis, when tier 1 is used up (every one
/// of its stations was tried and was silent too) or empty (the mission uses every station), the
/// robot goes on to the mission's workstations (tier 2), then to the other robots' rest
/// stations (tier 3): a robot left silent for want of a free station holds its last list's
/// nodes for good (nothing is freed without a fresh pose) and can block the whole fleet, while
/// a robot heard again on a busy station is simply told to move (the central predicts the
/// retreat, moves connected robots out of its way, and sends the robot on once heard).
#[derive(Clone, Debug, PartialEq)]
pub struct RecoveryRules {
    robot: RobotId,
    /// Tier 1, the thesis's candidates.
    candidates: Vec<NodeIdx>,
    /// Tiers 2 and 3, in order.
    fallbacks: [Vec<NodeIdx>; 2],
}

impl RecoveryRules {
    pub fn for_robot(mission: &Mission, map: &Map, robot: RobotId) -> Self {
        let mut workstations: Vec<NodeIdx> = Vec::new();
        let mut other_rests: Vec<NodeIdx> = Vec::new();
        for task in &mission.robots {
            workstations.extend(
                task.workstations
                    .iter()
                    .filter_map(|s| map.station_node(*s)),
            );
            if task.id != robot {
                other_rests.extend(map.station_node(task.rest));
            }
        }
        // Stations are listed by number, so every tier is too (ties go to the lower number).
        let stations: Vec<NodeIdx> = map.stations().values().copied().collect();
        let candidates = stations
            .iter()
            .copied()
            .filter(|n| !workstations.contains(n) && !other_rests.contains(n))
            .collect();
        let tier_2 = stations
            .iter()
            .copied()
            .filter(|n| workstations.contains(n) && !other_rests.contains(n))
            .collect();
        let tier_3 = stations
            .iter()
            .copied()
            .filter(|n| other_rests.contains(n))
            .collect();
        Self {
            robot,
            candidates,
            fallbacks: [tier_2, tier_3],
        }
    }

    /// The nearest station to `from` by path length in the first tier that has one left,
    /// skipping the stations in `tried` (the ones the robot already sat silent at) and `from`
    /// itself; ties go to the lower station number. `None` when no station is left or
    /// reachable in any tier.
    pub fn choose_station(&self, map: &Map, from: NodeIdx, tried: &[NodeIdx]) -> Option<NodeIdx> {
        let distances = map.distances_m(from);
        std::iter::once(&self.candidates)
            .chain(&self.fallbacks)
            .find_map(|tier| {
                tier.iter()
                    .copied()
                    .filter(|n| !tried.contains(n) && *n != from)
                    .filter(|n| distances.get(n.index()).is_some_and(|d| d.is_finite()))
                    // min_by keeps the first of equal distances.
                    .min_by(|a, b| distances[a.index()].total_cmp(&distances[b.index()]))
            })
    }
}

impl RecoveryRules {
    /// One activation of Recovery Mode, as the central predicts it and the robot runs it: the
    /// nearest station not yet tried and the path there from `from` and `heading`. The station
    /// joins `tried`. `None` when no station is left or none can be reached.
    pub fn retreat(
        &self,
        map: &Map,
        planner: &mut Planner,
        from: NodeIdx,
        heading: Heading,
        tried: &mut Vec<NodeIdx>,
    ) -> Option<(NodeIdx, RobotPlan)> {
        let station = self.choose_station(map, from, tried)?;
        let plan = recovery_plan(planner, self.robot, from, heading, station).ok()?;
        tried.push(station);
        Some((station, plan))
    }
}

/// The shift-of-rest-station path (thesis 5.1): planned alone, first and ignoring faults, from
/// the node and heading where the robot's last command list ends.
pub fn recovery_plan(
    planner: &mut Planner,
    robot: RobotId,
    from: NodeIdx,
    heading: Heading,
    station: NodeIdx,
) -> Result<RobotPlan, PlanError> {
    let request = PlanRequest {
        robots: vec![RobotRequest {
            id: robot,
            node: from,
            heading,
            goals: vec![station],
            priority: 1,
            ignore_faults: true,
        }],
        fault_probability: Vec::new(),
        fault_cost: 0.0,
        locked: Vec::new(),
        heuristic_weight: 1.0,
        one_step_robust: true,
        rotations: true,
    };
    let mut plan = planner.plan(&request)?;
    Ok(plan.robots.remove(0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::StationId;
    use crate::mission::load_mission;
    use std::path::Path;

    fn test_h() -> (Mission, Map) {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        load_mission(&root.join("missions/test-h.toml"), None).expect("test-h loads")
    }

    #[test]
    fn test_h_robot_3_retreats_to_the_nearest_station_nobody_else_needs() {
        // Thesis 5.2.2 excludes stations 3 and 5 (workstations) and 4 (robot 1's rest) and
        // sends robot 3 to station 1; but its Table 5.6 makes station 1 robot 2's rest, and two
        // robots cannot rest on one node. By the same rule station 1 is excluded too, and the
        // nearest station left on our floor is 10.
        let (mission, map) = test_h();
        let rules = RecoveryRules::for_robot(&mission, &map, RobotId(3));
        let from = map.station_node(StationId(2)).unwrap();
        let chosen = rules.choose_station(&map, from, &[from]);
        assert_eq!(chosen, map.station_node(StationId(10)));
        for taken in [1, 3, 4, 5, 7, 8] {
            assert!(!rules
                .candidates
                .contains(&map.station_node(StationId(taken)).unwrap()));
        }
        // Once station 1 was tried too, the next nearest free one.
        let next = rules
            .choose_station(&map, from, &[from, chosen.unwrap()])
            .unwrap();
        assert_ne!(Some(next), chosen);
        assert!(rules.candidates.contains(&next));
    }

    #[test]
    fn the_path_ends_at_the_station_and_is_the_same_every_time() {
        let (mission, map) = test_h();
        let from = map.station_node(StationId(2)).unwrap();
        let to = map.station_node(StationId(10)).unwrap();
        let mut central = Planner::new(&map);
        let mut robot = Planner::new(&map);
        let heading = Heading::new(0).unwrap();
        let a = recovery_plan(&mut central, RobotId(3), from, heading, to).unwrap();
        let b = recovery_plan(&mut robot, RobotId(3), from, heading, to).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.steps.last().unwrap().node, to);
        assert_eq!(a.steps.first().unwrap().node, from);
        let rules = RecoveryRules::for_robot(&mission, &map, RobotId(3));
        assert!(rules.candidates.contains(&to));
    }

    #[test]
    fn when_the_thesis_rule_leaves_no_station_workstations_come_next_then_other_rests() {
        let (mut mission, map) = test_h();
        // Every station a workstation of robot 1: the thesis's rule leaves nothing.
        mission.robots[0].workstations = map.stations().keys().copied().collect();
        let rules = RecoveryRules::for_robot(&mission, &map, RobotId(3));
        assert!(rules.candidates.is_empty());
        let from = map.station_node(StationId(2)).unwrap();
        let rests: Vec<NodeIdx> = mission
            .robots
            .iter()
            .filter(|t| t.id != RobotId(3))
            .filter_map(|t| map.station_node(t.rest))
            .collect();
        let first = rules.choose_station(&map, from, &[from]).unwrap();
        assert!(
            !rests.contains(&first),
            "a workstation before a rest station"
        );
        // With every workstation tried, the other robots' rest stations.
        let mut tried = vec![from];
        tried.extend(rules.fallbacks[0].iter().copied());
        let last = rules.choose_station(&map, from, &tried).unwrap();
        assert!(rests.contains(&last));
        tried.extend(rests.iter().copied());
        assert_eq!(rules.choose_station(&map, from, &tried), None);
    }
}
