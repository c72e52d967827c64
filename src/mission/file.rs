//! The TOML mission file (the layout other tools read; documented in the README). This module
//! owns that schema: it parses the file, then resolves stations against the map, and every error
//! names the file, the field and, where it can, the line.

use super::{
    Kinematics, Lifelong, LockMode, Mission, MoveRests, PlannerConfig, PlanningWhileLost, RobotId,
    RobotTask, SupervisorConfig, SupervisorMode,
};
use crate::geometry::Heading;
use crate::map::{read_map, Map, MapError, MapErrorKind, NodeId, NodeIdx, StationId};
use crate::toml_position::{line_at, locate};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// A mission file that could not be used.
#[derive(Debug, thiserror::Error)]
#[error("{}{}: {field}: {message}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct MissionError {
    pub path: PathBuf,
    pub line: Option<u32>,
    /// The field at fault, e.g. `robots[2].rest`.
    pub field: String,
    pub message: String,
}

/// Either file of a mission could not be used.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error(transparent)]
    Mission(#[from] MissionError),
    #[error(transparent)]
    Map(#[from] MapError),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMission {
    name: String,
    map: Spanned<String>,
    faults: Option<String>,
    #[serde(default)]
    supervisor: RawSupervisor,
    #[serde(default)]
    planner: RawPlanner,
    #[serde(default)]
    kinematics: RawKinematics,
    #[serde(default)]
    robots: Vec<Spanned<RawRobot>>,
    lifelong: Option<Spanned<RawLifelong>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLifelong {
    duration_s: Spanned<f64>,
    #[serde(default)]
    seed: Option<Spanned<i64>>,
    stations: Option<Vec<Spanned<u32>>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawSupervisor {
    mode: Option<RawMode>,
    distance_threshold_m: Option<Spanned<f64>>,
    max_step_difference: Option<u32>,
    lock: Option<RawLock>,
    move_rests: Option<RawMoveRests>,
    planning_while_lost: Option<RawPlanningWhileLost>,
    stuck_alarm_s: Option<Spanned<f64>>,
}

/// The file's spelling of `PlanningWhileLost`.
#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum RawPlanningWhileLost {
    Connected,
    Overruled,
}

/// The file's spelling of `MoveRests`.
#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum RawMoveRests {
    Exiting,
    All,
}

/// The file's spelling of `LockMode`.
#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum RawLock {
    Area,
    Window,
}

/// The file's spelling of `SupervisorMode`.
#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum RawMode {
    Critical,
    Strict,
    Off,
}

impl From<RawMode> for SupervisorMode {
    fn from(mode: RawMode) -> Self {
        match mode {
            RawMode::Critical => SupervisorMode::Critical,
            RawMode::Strict => SupervisorMode::Strict,
            RawMode::Off => SupervisorMode::Off,
        }
    }
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawPlanner {
    fault_cost: Option<Spanned<f64>>,
    heuristic_weight: Option<Spanned<f64>>,
    robustness: Option<Spanned<i64>>,
    search_expansions: Option<Spanned<i64>>,
    plan_expansions: Option<Spanned<i64>>,
    dense_fleet_robots: Option<Spanned<i64>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawKinematics {
    linear_speed_mps: Option<Spanned<f64>>,
    angular_speed_radps: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    id: Spanned<u32>,
    start: Option<Spanned<u32>>,
    start_node: Option<Spanned<u32>>,
    heading_deg: Spanned<toml::Value>,
    #[serde(default)]
    workstations: Vec<Spanned<u32>>,
    rest: Spanned<toml::Value>,
}

/// A parsed mission file, not yet resolved against a map.
pub struct MissionFile {
    path: PathBuf,
    text: String,
    raw: RawMission,
    /// The map path, relative paths taken from the mission file's folder.
    pub map_path: PathBuf,
    pub faults_path: Option<PathBuf>,
}

/// Parses mission TOML; `path` labels errors and anchors relative paths.
pub fn parse_mission(text: &str, path: &Path) -> Result<MissionFile, MissionError> {
    let raw: RawMission = toml::from_str(text).map_err(|e| {
        let at = locate(text, &e);
        MissionError {
            path: path.to_owned(),
            line: at.line,
            field: at.field,
            message: at.message,
        }
    })?;
    let base = path.parent().unwrap_or(Path::new(""));
    let map_path = base.join(raw.map.get_ref());
    let faults_path = raw.faults.as_ref().map(|f| base.join(f));
    Ok(MissionFile {
        path: path.to_owned(),
        text: text.to_owned(),
        raw,
        map_path,
        faults_path,
    })
}

/// Reads a mission and its map (`map_override` replaces the mission's `map`).
pub fn load_mission(path: &Path, map_override: Option<&Path>) -> Result<(Mission, Map), LoadError> {
    let text = std::fs::read_to_string(path).map_err(|e| MissionError {
        path: path.to_owned(),
        line: None,
        field: "file".into(),
        message: format!("cannot read the file: {e}"),
    })?;
    let mut file = parse_mission(&text, path)?;
    if let Some(map) = map_override {
        file.map_path = map.to_owned();
    }
    let map = match read_map(&file.map_path) {
        Ok(map) => map,
        // A map that cannot be read at all is the mission's fault: say which field named it.
        Err(MapError {
            kind: MapErrorKind::Io(io),
            ..
        }) if map_override.is_none() => {
            let span = Some(file.raw.map.span());
            return Err(file
                .error_at(
                    span,
                    "map",
                    format!("cannot read {}: {io}", file.map_path.display()),
                )
                .into());
        }
        Err(e) => return Err(e.into()),
    };
    let mission = file.resolve(&map)?;
    Ok((mission, map))
}

impl MissionFile {
    fn error_at(
        &self,
        span: Option<std::ops::Range<usize>>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> MissionError {
        MissionError {
            path: self.path.clone(),
            line: span.map(|s| line_at(&self.text, s.start)),
            field: field.into(),
            message: message.into(),
        }
    }

    fn error<T>(
        &self,
        span: Option<std::ops::Range<usize>>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Result<T, MissionError> {
        Err(self.error_at(span, field, message))
    }

    /// A whole number within `range`, or `default` when the key is absent.
    fn whole_in_range(
        &self,
        value: &Option<Spanned<i64>>,
        field: &str,
        default: i64,
        range: std::ops::RangeInclusive<i64>,
    ) -> Result<i64, MissionError> {
        match value {
            None => Ok(default),
            Some(v) if range.contains(v.get_ref()) => Ok(*v.get_ref()),
            Some(v) => self.error(
                Some(v.span()),
                field,
                format!(
                    "expected a whole number from {} to {}, found {}",
                    range.start(),
                    range.end(),
                    v.get_ref()
                ),
            ),
        }
    }

    fn number_in_range(
        &self,
        value: &Option<Spanned<f64>>,
        field: &str,
        default: f64,
        allow_zero: bool,
    ) -> Result<f64, MissionError> {
        match value {
            None => Ok(default),
            Some(v)
                if v.get_ref().is_finite()
                    && (*v.get_ref() > 0.0 || (allow_zero && *v.get_ref() == 0.0)) =>
            {
                Ok(*v.get_ref())
            }
            Some(v) => {
                let expected = if allow_zero {
                    "a number >= 0"
                } else {
                    "a number > 0"
                };
                self.error(
                    Some(v.span()),
                    field,
                    format!("expected {expected}, found {}", v.get_ref()),
                )
            }
        }
    }

    fn station(
        &self,
        map: &Map,
        value: &Spanned<u32>,
        field: &str,
    ) -> Result<(StationId, NodeIdx), MissionError> {
        let id = StationId(*value.get_ref());
        match map.station_node(id) {
            Some(node) => Ok((id, node)),
            None => {
                let known = map
                    .stations()
                    .keys()
                    .map(|s| s.to_string())
                    .collect::<Vec<_>>()
                    .join(", ");
                self.error(
                    Some(value.span()),
                    field,
                    format!(
                        "unknown station {id} (map `{}` has stations {known})",
                        map.name
                    ),
                )
            }
        }
    }

    /// Resolves stations and nodes against `map` and checks the fleet-level rules.
    pub fn resolve(&self, map: &Map) -> Result<Mission, MissionError> {
        let raw = &self.raw;
        let supervisor = SupervisorConfig {
            mode: raw
                .supervisor
                .mode
                .map(SupervisorMode::from)
                .unwrap_or_default(),
            distance_threshold_m: self.number_in_range(
                &raw.supervisor.distance_threshold_m,
                "supervisor.distance_threshold_m",
                0.10,
                false,
            )?,
            max_step_difference: raw.supervisor.max_step_difference.unwrap_or(1),
            lock_mode: match raw.supervisor.lock {
                None | Some(RawLock::Area) => LockMode::Area,
                Some(RawLock::Window) => LockMode::Window,
            },
            move_rests: match raw.supervisor.move_rests {
                None | Some(RawMoveRests::Exiting) => MoveRests::Exiting,
                Some(RawMoveRests::All) => MoveRests::All,
            },
            planning_while_lost: match raw.supervisor.planning_while_lost {
                None | Some(RawPlanningWhileLost::Connected) => PlanningWhileLost::Connected,
                Some(RawPlanningWhileLost::Overruled) => PlanningWhileLost::Overruled,
            },
            stuck_alarm_s: match &raw.supervisor.stuck_alarm_s {
                None => None,
                some => Some(self.number_in_range(some, "supervisor.stuck_alarm_s", 1.0, false)?),
            },
        };
        let planner_defaults = PlannerConfig::default();
        let heuristic_weight = match &raw.planner.heuristic_weight {
            None => None,
            Some(v) if v.get_ref().is_finite() && (1.0..=10.0).contains(v.get_ref()) => {
                Some(*v.get_ref())
            }
            Some(v) => {
                return self.error(
                    Some(v.span()),
                    "planner.heuristic_weight",
                    format!("expected a number from 1 to 10, found {}", v.get_ref()),
                )
            }
        };
        let optional_whole = |value: &Option<Spanned<i64>>, field: &str, max: i64| match value {
            None => Ok(None),
            some => self.whole_in_range(some, field, 1, 1..=max).map(Some),
        };
        let planner = PlannerConfig {
            fault_cost: self.number_in_range(
                &raw.planner.fault_cost,
                "planner.fault_cost",
                planner_defaults.fault_cost,
                true,
            )?,
            heuristic_weight,
            one_step_robust: self.whole_in_range(
                &raw.planner.robustness,
                "planner.robustness",
                1,
                0..=1,
            )? == 1,
            search_expansions: optional_whole(
                &raw.planner.search_expansions,
                "planner.search_expansions",
                i64::from(u32::MAX),
            )?
            .map(|n| n as u32),
            plan_expansions: optional_whole(
                &raw.planner.plan_expansions,
                "planner.plan_expansions",
                1_000_000_000_000,
            )?
            .map(|n| n as u64),
            dense_fleet_robots: optional_whole(
                &raw.planner.dense_fleet_robots,
                "planner.dense_fleet_robots",
                65_534,
            )?
            .map(|n| n as u32),
        };
        let defaults = Kinematics::default();
        let kinematics = Kinematics {
            linear_speed_mps: self.number_in_range(
                &raw.kinematics.linear_speed_mps,
                "kinematics.linear_speed_mps",
                defaults.linear_speed_mps,
                false,
            )?,
            angular_speed_radps: self.number_in_range(
                &raw.kinematics.angular_speed_radps,
                "kinematics.angular_speed_radps",
                defaults.angular_speed_radps,
                false,
            )?,
        };
        if raw.robots.is_empty() {
            return self.error(
                None,
                "robots",
                "a mission needs at least one [[robots]] entry",
            );
        }

        struct Partial {
            id: RobotId,
            start: NodeIdx,
            start_station: Option<StationId>,
            heading: Heading,
            workstations: Vec<StationId>,
            rest: Option<StationId>,
        }
        let mut partials = Vec::new();
        let mut ids = BTreeMap::new();
        let mut starts: BTreeMap<NodeIdx, RobotId> = BTreeMap::new();
        let mut rest_spans = Vec::new();
        for (i, spanned) in raw.robots.iter().enumerate() {
            let robot = spanned.get_ref();
            let field = |name: &str| format!("robots[{i}].{name}");
            let id = RobotId(*robot.id.get_ref());
            if let Some(first) = ids.insert(id, i) {
                return self.error(
                    Some(robot.id.span()),
                    field("id"),
                    format!("duplicate robot id {} (also robots[{first}])", id.0),
                );
            }
            let (start, start_station) = match (&robot.start, &robot.start_node) {
                (Some(s), None) => {
                    let (sid, node) = self.station(map, s, &field("start"))?;
                    (node, Some(sid))
                }
                (None, Some(n)) => match map.index_of(NodeId(*n.get_ref())) {
                    Some(node) => (node, map.station_at(node)),
                    None => {
                        return self.error(
                            Some(n.span()),
                            field("start_node"),
                            format!("unknown node {}", n.get_ref()),
                        )
                    }
                },
                (Some(s), Some(_)) => {
                    return self.error(
                        Some(s.span()),
                        field("start"),
                        "give either `start` (a station) or `start_node`, not both",
                    )
                }
                (None, None) => {
                    return self.error(
                        Some(spanned.span()),
                        field("start"),
                        "missing: give `start` (a station) or `start_node`",
                    )
                }
            };
            if let Some(other) = starts.insert(start, id) {
                let start_span = robot
                    .start
                    .as_ref()
                    .or(robot.start_node.as_ref())
                    .map(|s| s.span());
                return self.error(
                    start_span,
                    field("start"),
                    format!(
                        "robots {} and {} both start on node {}",
                        other.0,
                        id.0,
                        map.id(start)
                    ),
                );
            }
            let heading = match robot.heading_deg.get_ref() {
                toml::Value::Integer(d) => Heading::from_degrees(*d as f64),
                toml::Value::Float(d) => Heading::from_degrees(*d),
                _ => None,
            };
            let Some(heading) = heading else {
                return self.error(
                    Some(robot.heading_deg.span()),
                    field("heading_deg"),
                    format!(
                        "expected degrees that are a multiple of 45 (0 = +X, 90 = up), found {}",
                        robot.heading_deg.get_ref()
                    ),
                );
            };
            let mut workstations = Vec::new();
            for (w, ws) in robot.workstations.iter().enumerate() {
                workstations.push(
                    self.station(map, ws, &field(&format!("workstations[{w}]")))?
                        .0,
                );
            }
            let rest = match robot.rest.get_ref() {
                toml::Value::Integer(s) if *s >= 0 && *s <= i64::from(u32::MAX) => {
                    let s = Spanned::new(robot.rest.span(), *s as u32);
                    Some(self.station(map, &s, &field("rest"))?.0)
                }
                toml::Value::String(s) if s == "nearest" => None,
                other => {
                    return self.error(
                        Some(robot.rest.span()),
                        field("rest"),
                        format!("expected a station number or \"nearest\", found {other}"),
                    )
                }
            };
            rest_spans.push(robot.rest.span());
            partials.push(Partial {
                id,
                start,
                start_station,
                heading,
                workstations,
                rest,
            });
        }

        let workstation_owner: BTreeMap<StationId, RobotId> = partials
            .iter()
            .flat_map(|p| p.workstations.iter().map(move |w| (*w, p.id)))
            .collect();
        let mut rest_owner: BTreeMap<StationId, RobotId> = BTreeMap::new();
        for (i, p) in partials.iter().enumerate() {
            let Some(rest) = p.rest else { continue };
            if let Some(owner) = partials
                .iter()
                .find(|o| o.id != p.id && o.workstations.contains(&rest))
            {
                return self.error(
                    Some(rest_spans[i].clone()),
                    format!("robots[{i}].rest"),
                    format!("station {rest} is a workstation of robot {}", owner.id.0),
                );
            }
            if let Some(other) = rest_owner.insert(rest, p.id) {
                return self.error(
                    Some(rest_spans[i].clone()),
                    format!("robots[{i}].rest"),
                    format!(
                        "station {rest} is already the rest station of robot {}",
                        other.0
                    ),
                );
            }
        }

        let mut robots = Vec::new();
        for (i, p) in partials.iter().enumerate() {
            let (rest, rest_is_nearest) = match p.rest {
                Some(r) => (r, false),
                None => {
                    // Thesis 4.1: the nearest station that is no workstation of the mission and is
                    // not assigned to another robot; measured along links from the last goal.
                    let from = p
                        .workstations
                        .last()
                        .and_then(|w| map.station_node(*w))
                        .unwrap_or(p.start);
                    let dist = map.distances_m(from);
                    let choice = map
                        .stations()
                        .iter()
                        .filter(|(s, _)| {
                            !workstation_owner.contains_key(s) && !rest_owner.contains_key(s)
                        })
                        .min_by(|a, b| {
                            dist[a.1.index()]
                                .total_cmp(&dist[b.1.index()])
                                .then(a.0.cmp(b.0))
                        });
                    let Some((&station, _)) = choice else {
                        return self.error(
                            Some(rest_spans[i].clone()),
                            format!("robots[{i}].rest"),
                            "no free station left for \"nearest\"",
                        );
                    };
                    rest_owner.insert(station, p.id);
                    (station, true)
                }
            };
            robots.push(RobotTask {
                id: p.id,
                start: p.start,
                start_station: p.start_station,
                heading: p.heading,
                workstations: p.workstations.clone(),
                rest,
                rest_is_nearest,
            });
        }
        let lifelong = match &raw.lifelong {
            None => None,
            Some(table) => Some(self.lifelong(map, table, robots.len())?),
        };
        Ok(Mission {
            name: raw.name.clone(),
            source: self.path.clone(),
            map_path: self.map_path.clone(),
            faults_path: self.faults_path.clone(),
            supervisor,
            planner,
            kinematics,
            robots,
            lifelong,
        })
    }

    /// The `[lifelong]` table: a shift longer than zero and a pool of known stations, more of
    /// them than robots.
    fn lifelong(
        &self,
        map: &Map,
        table: &Spanned<RawLifelong>,
        robots: usize,
    ) -> Result<Lifelong, MissionError> {
        let raw = table.get_ref();
        let duration_s = self.number_in_range(
            &Some(raw.duration_s.clone()),
            "lifelong.duration_s",
            0.0,
            false,
        )?;
        let seed = self.whole_in_range(&raw.seed, "lifelong.seed", 1, 0..=i64::MAX)? as u64;
        let mut stations = Vec::new();
        match &raw.stations {
            None => stations.extend(map.stations().keys().copied()),
            Some(list) => {
                for (i, s) in list.iter().enumerate() {
                    stations.push(self.station(map, s, &format!("lifelong.stations[{i}]"))?.0);
                }
            }
        }
        stations.sort();
        stations.dedup();
        if stations.len() <= robots {
            return self.error(
                Some(table.span()),
                "lifelong.stations",
                format!(
                    "expected more task stations than the mission's {robots} robots (a robot \
                     must always find one no other is bound for or stands on), found {}",
                    stations.len()
                ),
            );
        }
        Ok(Lifelong {
            duration_s,
            seed,
            stations,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::parse_map;

    fn map() -> Map {
        // A 3 x 2 grid with stations on every node.
        let mut xml = String::from(r#"<map name="grid" width_m="1" height_m="1">"#);
        for i in 0..6u32 {
            xml += &format!(
                r#"<node id="{}" x="{}" y="{}"/>"#,
                i + 1,
                f64::from(i % 3) * 0.2,
                f64::from(i / 3) * 0.2
            );
            xml += &format!(r#"<station id="{}" node="{}"/>"#, i + 1, i + 1);
        }
        for (a, b) in [(1, 2), (2, 3), (4, 5), (5, 6), (1, 4), (2, 5), (3, 6)] {
            xml += &format!(r#"<link from="{a}" to="{b}"/>"#);
        }
        xml += "</map>";
        parse_map(&xml, Path::new("grid.xml")).unwrap()
    }

    const GOOD: &str = r#"name = "T"
map = "grid.xml"

[[robots]]
id = 1
start = 1
heading_deg = 0
workstations = [3]
rest = 4

[[robots]]
id = 2
start_node = 6
heading_deg = 180
workstations = [2]
rest = "nearest"
"#;

    fn resolve(text: &str) -> Result<Mission, MissionError> {
        parse_mission(text, Path::new("m/t.toml"))?.resolve(&map())
    }

    #[test]
    fn resolves_stations_headings_and_nearest_rest() {
        let m = resolve(GOOD).unwrap();
        assert_eq!(m.map_path, Path::new("m/grid.xml"));
        assert_eq!(m.robots[0].heading, Heading::new(2).unwrap());
        assert_eq!(m.robots[1].heading, Heading::new(6).unwrap());
        assert_eq!(m.robots[1].start_station, Some(StationId(6)));
        // From workstation 2 (node 2): stations 1 and 5 are one link away; 1 wins the tie.
        assert_eq!(m.robots[1].rest, StationId(1));
        assert!(m.robots[1].rest_is_nearest);
        assert_eq!(m.supervisor, SupervisorConfig::default());
    }

    fn error_of(text: &str) -> String {
        resolve(text).unwrap_err().to_string()
    }

    #[test]
    fn a_lifelong_table_takes_a_shift_a_seed_and_a_pool_larger_than_the_fleet() {
        assert_eq!(resolve(GOOD).unwrap().lifelong, None);
        let every = resolve(&format!("{GOOD}\n[lifelong]\nduration_s = 600.0\n")).unwrap();
        let shift = every.lifelong.unwrap();
        assert_eq!((shift.duration_s, shift.seed), (600.0, 1));
        assert_eq!(shift.stations, (1..=6).map(StationId).collect::<Vec<_>>());
        let some =
            format!("{GOOD}\n[lifelong]\nduration_s = 60.0\nseed = 9\nstations = [5, 2, 5, 6]\n");
        let shift = resolve(&some).unwrap().lifelong.unwrap();
        assert_eq!(shift.seed, 9);
        assert_eq!(
            shift.stations,
            vec![StationId(2), StationId(5), StationId(6)]
        );
        let few = error_of(&format!(
            "{GOOD}\n[lifelong]\nduration_s = 60.0\nstations = [5, 6]\n"
        ));
        assert!(
            few.contains("lifelong.stations")
                && few.contains("more task stations than the mission's 2 robots")
                && few.ends_with("found 2"),
            "{few}"
        );
        let unknown = error_of(&format!(
            "{GOOD}\n[lifelong]\nduration_s = 60.0\nstations = [5, 9]\n"
        ));
        assert!(unknown.contains("lifelong.stations[1]"), "{unknown}");
        let zero = error_of(&format!("{GOOD}\n[lifelong]\nduration_s = 0.0\n"));
        assert!(
            zero.contains("lifelong.duration_s") && zero.contains("expected a number > 0"),
            "{zero}"
        );
        let missing = error_of(&format!("{GOOD}\n[lifelong]\nseed = 2\n"));
        assert!(missing.contains("duration_s"), "{missing}");
    }

    #[test]
    fn lock_mode_defaults_to_the_thesis_area_lock() {
        assert_eq!(resolve(GOOD).unwrap().supervisor.lock_mode, LockMode::Area);
        let window = resolve(&format!("{GOOD}\n[supervisor]\nlock = \"window\"\n")).unwrap();
        assert_eq!(window.supervisor.lock_mode, LockMode::Window);
        assert_eq!(
            resolve(GOOD).unwrap().supervisor.move_rests,
            MoveRests::Exiting
        );
        let all = resolve(&format!("{GOOD}\n[supervisor]\nmove_rests = \"all\"\n")).unwrap();
        assert_eq!(all.supervisor.move_rests, MoveRests::All);
        assert_eq!(
            resolve(GOOD).unwrap().supervisor.planning_while_lost,
            PlanningWhileLost::Connected
        );
        let thesis = resolve(&format!(
            "{GOOD}\n[supervisor]\nplanning_while_lost = \"overruled\"\n"
        ))
        .unwrap();
        assert_eq!(
            thesis.supervisor.planning_while_lost,
            PlanningWhileLost::Overruled
        );
        assert_eq!(resolve(GOOD).unwrap().supervisor.stuck_alarm_s, None);
        let stuck = resolve(&format!("{GOOD}\n[supervisor]\nstuck_alarm_s = 45.0\n")).unwrap();
        assert_eq!(stuck.supervisor.stuck_alarm_s, Some(45.0));
        let zero = resolve(&format!("{GOOD}\n[supervisor]\nstuck_alarm_s = 0.0\n"));
        let error = zero.unwrap_err().to_string();
        assert!(
            error.contains("supervisor.stuck_alarm_s") && error.contains("a number > 0"),
            "{error}"
        );
    }

    #[test]
    fn errors_name_file_line_and_field() {
        assert_eq!(
            error_of(&GOOD.replace("workstations = [3]", "workstations = [9]")),
            "m/t.toml:8: robots[0].workstations[0]: unknown station 9 (map `grid` has stations 1, 2, 3, 4, 5, 6)"
        );
        assert_eq!(
            error_of(&GOOD.replace("id = 2", "id = 1")),
            "m/t.toml:12: robots[1].id: duplicate robot id 1 (also robots[0])"
        );
        assert_eq!(
            error_of(&GOOD.replace("start_node = 6", "start_node = 1")),
            "m/t.toml:13: robots[1].start: robots 1 and 2 both start on node 1"
        );
        assert_eq!(
            error_of(&GOOD.replace("rest = 4", "rest = 2")),
            "m/t.toml:9: robots[0].rest: station 2 is a workstation of robot 2"
        );
        assert_eq!(
            error_of(&GOOD.replace("heading_deg = 180", "heading_deg = \"west\"")),
            "m/t.toml:14: robots[1].heading_deg: expected degrees that are a multiple of 45 (0 = +X, 90 = up), found \"west\""
        );
        assert_eq!(
            error_of(&GOOD.replace("heading_deg = 180", "heading_deg = 100")),
            "m/t.toml:14: robots[1].heading_deg: expected degrees that are a multiple of 45 (0 = +X, 90 = up), found 100"
        );
        assert_eq!(
            error_of(&GOOD.replace("rest = 4", "rest = true")),
            "m/t.toml:9: robots[0].rest: expected a station number or \"nearest\", found true"
        );
        assert!(
            error_of(&GOOD.replace("name = \"T\"", "name = \"T\"\ncolour = 1"))
                .starts_with("m/t.toml:2: colour: unknown field `colour`")
        );
        assert!(error_of(&format!("{GOOD}\n[supervisor]\nmode = \"lax\"\n"))
            .starts_with("m/t.toml:19: supervisor.mode: unknown variant `lax`"));
        assert!(
            error_of(&format!("{GOOD}\n[supervisor]\nlock = \"zone\"\n"))
                .starts_with("m/t.toml:19: supervisor.lock: unknown variant `zone`")
        );
        assert!(
            error_of(&format!("{GOOD}\n[supervisor]\nmove_rests = \"some\"\n"))
                .starts_with("m/t.toml:19: supervisor.move_rests: unknown variant `some`")
        );
        assert_eq!(
            error_of(&format!(
                "{GOOD}\n[supervisor]\ndistance_threshold_m = -1.0\n"
            )),
            "m/t.toml:19: supervisor.distance_threshold_m: expected a number > 0, found -1"
        );
    }
}
