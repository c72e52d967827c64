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

/// The stations a robot may retreat to, from the mission alone: every station that is no
/// workstation of any robot and not another robot's rest station (thesis 5.1, 5.2.2).
#[derive(Clone, Debug, PartialEq)]
pub struct RecoveryRules {
    robot: RobotId,
    candidates: Vec<NodeIdx>,
}

impl RecoveryRules {
    pub fn for_robot(mission: &Mission, map: &Map, robot: RobotId) -> Self {
        let mut excluded: Vec<NodeIdx> = Vec::new();
        for task in &mission.robots {
            excluded.extend(
                task.workstations
                    .iter()
                    .filter_map(|s| map.station_node(*s)),
            );
            if task.id != robot {
                excluded.extend(map.station_node(task.rest));
            }
        }
        let candidates = map
            .stations()
            .values()
            .copied()
            .filter(|n| !excluded.contains(n))
            .collect();
        Self { robot, candidates }
    }

    /// The nearest candidate station to `from` by path length, skipping the stations in `tried`
    /// (the ones the robot already sat silent at); ties go to the lower station number. `None`
    /// when no candidate is left or reachable.
    pub fn choose_station(&self, map: &Map, from: NodeIdx, tried: &[NodeIdx]) -> Option<NodeIdx> {
        let distances = map.distances_m(from);
        self.candidates
            .iter()
            .copied()
            .filter(|n| !tried.contains(n) && *n != from)
            .filter(|n| distances.get(n.index()).is_some_and(|d| d.is_finite()))
            // Stations are listed by number, and min_by keeps the first of equal distances.
            .min_by(|a, b| distances[a.index()].total_cmp(&distances[b.index()]))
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
    fn no_candidate_means_none() {
        let (mut mission, map) = test_h();
        // Every station a workstation of robot 1: nothing is left to retreat to.
        mission.robots[0].workstations = map.stations().keys().copied().collect();
        let rules = RecoveryRules::for_robot(&mission, &map, RobotId(3));
        let from = map.station_node(StationId(2)).unwrap();
        assert_eq!(rules.choose_station(&map, from, &[]), None);
    }
}
