//! The campaign's cases: a random mission on a map (2 to `max_robots` robots on distinct start
//! and rest stations, 0-2 workstations each from the other stations) and a random fault set
//! centred where it bites (rest stations, the first plan's routes, any node): 1-3 zones of 1-3
//! adjacent nodes or a small polygon, persistent, sporadic in windows or sporadic at seeded
//! random, and sometimes a lossy radio; in a share of cases (`add_central_restarts`) the central
//! is also killed and resumed from its journal once or twice. A case is text (a mission file and a fault file) and a
//! world seed, so `agv run --mission M --faults F --seed S` replays it. Pure: the numbers come
//! from the case number alone.

use super::maps::{draw_map, GeneratedMap};
use super::rng::Rng;
use crate::geometry::Heading;
use crate::map::{Map, NodeIdx, StationId};
use crate::mission::{Kinematics, Mission, PlannerConfig, RobotId, RobotTask, SupervisorConfig};
use crate::sim::{World, WorldConfig};
use std::collections::BTreeSet;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// One random scenario, as the files that replay it.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    pub number: u64,
    /// The world's seed (noise, random zone periods, packet faults): `agv run --seed`.
    pub seed: u64,
    pub mission_toml: String,
    pub faults_toml: String,
    /// The file of the generated floor the case runs on (`soak::maps`), which its mission
    /// names as `soak-N-map.xml` beside it; `None` on the campaign's own map.
    pub map_xml: Option<String>,
}

/// Robots start on distinct stations and rest on distinct stations; workstations are drawn from
/// the stations nobody rests on, so no workstation is another robot's rest station.
pub fn random_mission(map: &Map, rng: &mut Rng, max_robots: usize) -> Mission {
    let mut stations: Vec<StationId> = map.stations().keys().copied().collect();
    // At most one robot per station (a map with fewer stations gets fewer robots).
    let robots = (2 + rng.below(max_robots.max(2) - 1)).min(stations.len());
    rng.shuffle(&mut stations);
    let rests: Vec<StationId> = stations[..robots].to_vec();
    let pool: Vec<StationId> = stations[robots..].to_vec();
    rng.shuffle(&mut stations);
    let starts: Vec<StationId> = stations[..robots].to_vec();
    let tasks = (0..robots)
        .map(|i| {
            let workstations = (0..rng.below(3))
                .filter(|_| !pool.is_empty())
                .map(|_| pool[rng.below(pool.len())])
                .collect();
            RobotTask {
                id: RobotId(i as u32 + 1),
                start: map.station_node(starts[i]).unwrap(),
                start_station: Some(starts[i]),
                heading: Heading::new(2 * rng.below(4) as u8).unwrap(),
                workstations,
                rest: rests[i],
                rest_is_nearest: false,
            }
        })
        .collect();
    Mission {
        name: "random".into(),
        source: PathBuf::new(),
        map_path: PathBuf::new(),
        faults_path: None,
        supervisor: SupervisorConfig::default(),
        planner: PlannerConfig::default(),
        kinematics: Kinematics::default(),
        robots: tasks,
        lifelong: None,
    }
}

/// The mission as a file `agv run` reads, its map named by `map_file`.
pub fn mission_toml(mission: &Mission, map: &Map, map_file: &Path, number: u64) -> String {
    let mut s = format!(
        "name = \"soak case {number}\"\nmap = \"{}\"\n",
        map_file.display()
    );
    for task in &mission.robots {
        // The generator starts every robot on a station.
        let Some(start) = task.start_station.or_else(|| map.station_at(task.start)) else {
            continue;
        };
        let workstations: Vec<String> = task.workstations.iter().map(|w| w.0.to_string()).collect();
        let _ = write!(
            s,
            "\n[[robots]]\nid = {}\nstart = {}\nheading_deg = {}\nworkstations = [{}]\nrest = {}\n",
            task.id.0,
            start.0,
            task.heading.to_degrees(),
            workstations.join(", "),
            task.rest.0,
        );
    }
    s
}

/// Every case's zones heal here (`heal_at_s`), persistent ones too: the campaign checks
/// liveness once the faults are over. Past the last window a case draws (about 7 minutes in),
/// and long past the 1-4 minutes a case takes without faults, so the zones bite throughout the
/// work and Recovery Mode has had its go; the run's time limit then leaves 50 minutes to finish.
pub const HEAL_AT_S: f64 = 600.0;

/// Nodes a zone may be centred on, by how likely a zone there is to matter.
struct Anchors {
    /// Rest station nodes: a dead rest station is what sends a robot to Recovery Mode.
    rests: Vec<NodeIdx>,
    /// Nodes of the first plan's routes but no robot's start: a zone on a start silences a
    /// robot from t = 0, a case worth having but rarer (it comes from the any-node draw, or a
    /// zone grown into it).
    routes: Vec<NodeIdx>,
}

impl Anchors {
    fn pick(&self, map: &Map, rng: &mut Rng) -> NodeIdx {
        let r = rng.uniform(0.0, 1.0);
        if r < 0.35 {
            self.rests[rng.below(self.rests.len())]
        } else if r < 0.8 && !self.routes.is_empty() {
            self.routes[rng.below(self.routes.len())]
        } else {
            NodeIdx(rng.below(map.node_count()) as u32)
        }
    }
}

/// 1-3 zones, each 1-3 adjacent nodes (sometimes a small polygon around a node), each
/// persistent, sporadic in windows or sporadic at seeded random; sometimes a lossy radio too.
fn random_faults(map: &Map, anchors: &Anchors, rng: &mut Rng) -> String {
    // A top-level key, so before the first table.
    let mut s = format!("heal_at_s = {HEAL_AT_S:.1}\n\n");
    for z in 0..1 + rng.below(3) {
        let anchor = anchors.pick(map, rng);
        let area = if rng.chance(0.15) {
            // One corner per quadrant around the node: a simple (not self-intersecting)
            // quadrilateral with the node inside.
            let c = map.position(anchor);
            let corners: Vec<String> = (0..4)
                .map(|q| {
                    let angle = (f64::from(q) * 90.0 + rng.uniform(15.0, 75.0)).to_radians();
                    let radius = rng.uniform(0.05, 0.15);
                    format!(
                        "[{:.3}, {:.3}]",
                        c.x_m + radius * angle.cos(),
                        c.y_m + radius * angle.sin()
                    )
                })
                .collect();
            format!("polygon = [{}]", corners.join(", "))
        } else {
            // Grown from the anchor one linked node at a time, so the nodes are adjacent.
            let mut nodes = vec![anchor];
            for _ in 0..rng.below(3) {
                let from = nodes[rng.below(nodes.len())];
                let fresh: Vec<NodeIdx> = map
                    .neighbours(from)
                    .map(|(n, _)| n)
                    .filter(|n| !nodes.contains(n))
                    .collect();
                if !fresh.is_empty() {
                    nodes.push(fresh[rng.below(fresh.len())]);
                }
            }
            let ids: Vec<String> = nodes.iter().map(|&n| map.id(n).0.to_string()).collect();
            format!("nodes = [{}]", ids.join(", "))
        };
        let (kind, activity) = match rng.below(3) {
            0 => ("persistent", String::new()),
            1 => {
                // Windows one after another over the first minutes, while most runs are busy.
                let mut t = rng.uniform(0.0, 60.0);
                let windows: Vec<String> = (0..1 + rng.below(3))
                    .map(|_| {
                        let start = t;
                        let end = start + rng.uniform(10.0, 60.0);
                        t = end + rng.uniform(10.0, 60.0);
                        format!("[{start:.1}, {end:.1}]")
                    })
                    .collect();
                ("sporadic", format!("windows = [{}]\n", windows.join(", ")))
            }
            _ => (
                "sporadic",
                format!(
                    "mean_on_s = {:.1}\nmean_off_s = {:.1}\n",
                    rng.uniform(10.0, 40.0),
                    rng.uniform(15.0, 60.0)
                ),
            ),
        };
        let _ = writeln!(
            s,
            "[[zones]]\nname = \"zone {z}\"\nkind = \"{kind}\"\n{area}\n{activity}"
        );
    }
    if rng.chance(0.2) {
        let _ = writeln!(
            s,
            "[packets]\nloss = {:.3}\ndelay_s = {:.2}\nduplicate = {:.3}",
            rng.uniform(0.0, 0.05),
            rng.uniform(0.0, 0.1),
            rng.uniform(0.0, 0.02)
        );
    }
    s
}

/// Draws case `number`, or `None` when its mission has no plan up front.
pub fn draw_case(
    map: &Map,
    map_file: &Path,
    number: u64,
    max_robots: usize,
    salt: u64,
) -> Option<Case> {
    let mut rng = Rng(number ^ salt);
    let mission = random_mission(map, &mut rng, max_robots);
    // The first plan, made without faults (they cannot change it), shows where robots go.
    let plain = World::new(
        map.clone(),
        &mission,
        WorldConfig::new(&mission, map, number),
    )
    .ok()?;
    let starts: BTreeSet<NodeIdx> = mission.robots.iter().map(|t| t.start).collect();
    let routes: BTreeSet<NodeIdx> = plain
        .central()
        .robots()
        .iter()
        .flat_map(|r| r.steps.iter().map(|s| s.node))
        .filter(|n| !starts.contains(n))
        .collect();
    let anchors = Anchors {
        rests: mission
            .robots
            .iter()
            .filter_map(|t| map.station_node(t.rest))
            .collect(),
        routes: routes.into_iter().collect(),
    };
    Some(Case {
        number,
        seed: number,
        mission_toml: mission_toml(&mission, map, map_file, number),
        faults_toml: random_faults(map, &anchors, &mut rng),
        map_xml: None,
    })
}

/// The file name a case on a generated floor gives its map, beside its mission file.
pub fn generated_map_file(number: u64) -> PathBuf {
    PathBuf::from(format!("soak-{number}-map.xml"))
}

/// Draws case `number` as `agv soak` does: on a generated floor for about `generated_share` of
/// the numbers (`maps::draw_map`), else on `map` (read from `map_file`). The generated map
/// comes back beside the case, which runs on it. `None` when the mission has no plan up front.
pub fn draw_soak_case(
    map: &Map,
    map_file: &Path,
    number: u64,
    max_robots: usize,
    salt: u64,
    generated_share: f64,
) -> Option<(Case, Option<GeneratedMap>)> {
    match draw_map(number, salt, generated_share) {
        None => draw_case(map, map_file, number, max_robots, salt).map(|case| (case, None)),
        Some(generated) => {
            let file = generated_map_file(number);
            let mut case = draw_case(&generated.map, &file, number, max_robots, salt)?;
            case.map_xml = Some(generated.xml.clone());
            Some((case, Some(generated)))
        }
    }
}

/// Mixed into the case number for the restarts' own stream: drawing them leaves the case's
/// mission and zones as they were, so a case number means the same case with or without them.
const RESTART_STREAM: u64 = 0x4A0E_0000_0000_0000;

/// In about `share` of the cases (0 to 1), one or two central restarts (`[[central_restarts]]`
/// in the fault file) in the first minutes, while most runs are busy, each down for 0.5-5 s.
pub fn add_central_restarts(case: &mut Case, salt: u64, share: f64) {
    let mut rng = Rng(case.number ^ salt ^ RESTART_STREAM);
    if !rng.chance(share) {
        return;
    }
    let mut at_s = rng.uniform(5.0, 90.0);
    for _ in 0..1 + rng.below(2) {
        let down_s = rng.uniform(0.5, 5.0);
        let _ = writeln!(
            case.faults_toml,
            "[[central_restarts]]\nat_s = {at_s:.2}\ndown_s = {down_s:.2}\n"
        );
        at_s += down_s + rng.uniform(10.0, 90.0);
    }
}
