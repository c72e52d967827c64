//! The seeded campaign (`agv soak`): random missions with random communication faults on a
//! map, each run in the embedded simulator and judged, so that a failure of safety or of
//! liveness shows with the one command that replays it.
//!
//! Pure core: a case is drawn from its number alone (`case`), run on a `World` and checked here;
//! the command line writes the files and runs cases on threads.
//!
//! Checks: at every tick, no new contact between two bodies; at every replan, a plan that
//! keeps the planner's rules (`plan::verify`: no two robots' reservations overlap, no locked
//! node entered; the central refuses any other); at every delivery, no command list applied
//! after a newer one (safety); at the end, the run's
//! outcome (`sim::Outcome`: every robot done and heard, else the failure with its stuck robots),
//! judged on liveness once every case's zones have healed (`case::HEAL_AT_S`)
//! and every recovery path a robot planned for itself equal to the central's prediction; in a
//! case with central restarts, every resume from the journal succeeded.

pub mod case;
pub mod maps;
pub mod rng;
pub mod shrink;

pub use case::{
    add_central_restarts, draw_case, draw_soak_case, generated_map_file, random_mission, Case,
};
pub use maps::GeneratedMap;
pub use rng::Rng;
pub use shrink::{shrink, CaseSize, FailureKind, Shrunk};

use crate::map::Map;
use crate::mission::parse_mission;
use crate::sim::{parse_faults, Outcome, RunSummary, World, WorldConfig};
use std::path::Path;

/// Mixed into the case number to seed the generator, so `agv soak`'s cases differ from those
/// of `tests/fault_safety.rs`.
pub const SOAK_SALT: u64 = 0x50A4_0000_0000;

/// The share of `agv soak`'s cases whose central is killed and resumed (`add_central_restarts`).
pub const DEFAULT_RESTART_SHARE: f64 = 0.2;

/// The share of `agv soak`'s cases drawn on a generated floor (`maps`) instead of its map.
pub const DEFAULT_GENERATED_SHARE: f64 = 0.25;

/// What a case did.
#[derive(Clone, Debug)]
pub struct Verdict {
    pub summary: RunSummary,
    /// The first tick at which two bodies touched, if any.
    pub first_contact_s: Option<f64>,
    /// Central restarts that could not resume from the journal (each a fault of ours).
    pub resume_failures: Vec<String>,
    /// Why the case failed; empty when it passed.
    pub problems: Vec<String>,
}

impl Verdict {
    pub fn passed(&self) -> bool {
        self.problems.is_empty()
    }
}

/// Runs `case` on `map` to the end and judges it; an error if its files do not load (a case
/// the generator made always loads).
pub fn run_case(case: &Case, map: &Map) -> Result<Verdict, String> {
    let file =
        parse_mission(&case.mission_toml, Path::new("case.toml")).map_err(|e| e.to_string())?;
    let mission = file.resolve(map).map_err(|e| e.to_string())?;
    let faults = parse_faults(&case.faults_toml, Path::new("faults.toml"), map)
        .map_err(|e| e.to_string())?;
    let config = WorldConfig {
        faults: Some(faults),
        ..WorldConfig::new(&mission, map, case.seed)
    };
    let mut world = World::new(map.clone(), &mission, config).map_err(|e| e.to_string())?;
    let mut first_contact_s = None;
    while !world.is_over() {
        let tick = world.tick();
        if first_contact_s.is_none() && !tick.new_contacts.is_empty() {
            first_contact_s = Some(tick.t_s);
        }
    }
    let summary = world.summary();
    let mut problems = Vec::new();
    if let Some(t_s) = first_contact_s {
        problems.push(format!("collision at {t_s:.2} s"));
    }
    if summary.plans_refused > 0 {
        problems.push(format!(
            "{} plans broke the planner's rules and were refused",
            summary.plans_refused
        ));
    }
    if summary.lists_out_of_order > 0 {
        problems.push(format!(
            "{} command lists applied after a newer one",
            summary.lists_out_of_order
        ));
    }
    if summary.outcome != Outcome::Complete && summary.outcome != Outcome::Collision {
        let stuck: Vec<String> = summary
            .stuck
            .iter()
            .map(|s| s.describe(map.id(s.node).0))
            .collect();
        problems.push(format!("{}: {}", summary.outcome.name(), stuck.join("; ")));
    }
    let resume_failures = world.central_restarts().1.to_vec();
    problems.extend(resume_failures.iter().cloned());
    if summary.recovery_paths_unguarded > 0 {
        problems.push(format!(
            "{} recovery paths neither predicted by the central nor held for the robot",
            summary.recovery_paths_unguarded
        ));
    }
    Ok(Verdict {
        summary,
        first_contact_s,
        resume_failures,
        problems,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::read_map;

    pub(super) fn shop_floor() -> (Map, std::path::PathBuf) {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/shopfloor.xml");
        (read_map(&path).unwrap(), path)
    }

    #[test]
    fn a_case_is_drawn_from_its_number_alone_and_loads() {
        let (map, path) = shop_floor();
        let a = draw_case(&map, &path, 17, 8, SOAK_SALT).expect("case 17 plans");
        let b = draw_case(&map, &path, 17, 8, SOAK_SALT).unwrap();
        assert_eq!(a, b);
        assert_ne!(draw_case(&map, &path, 18, 8, SOAK_SALT), Some(a.clone()));
        assert!(a.faults_toml.contains("[[zones]]"), "{}", a.faults_toml);
        let verdict = run_case(&a, &map).unwrap();
        assert_eq!(verdict.summary.collisions, 0);
        assert_eq!(
            verdict.passed(),
            verdict.summary.outcome == Outcome::Complete
        );
    }

    /// Restarts come from their own stream: the case keeps its mission and zones, the same
    /// number gets the same restarts, and about the share asked for gets any.
    #[test]
    fn central_restarts_are_drawn_apart_from_the_case() {
        let (map, path) = shop_floor();
        let plain = draw_case(&map, &path, 17, 8, SOAK_SALT).unwrap();
        let mut none = plain.clone();
        add_central_restarts(&mut none, SOAK_SALT, 0.0);
        assert_eq!(none, plain);
        let mut all = plain.clone();
        add_central_restarts(&mut all, SOAK_SALT, 1.0);
        assert!(all.faults_toml.starts_with(&plain.faults_toml));
        let set = parse_faults(&all.faults_toml, Path::new("faults.toml"), &map).unwrap();
        assert!((1..=2).contains(&set.central_restarts.len()), "{set:?}");
        let mut again = plain.clone();
        add_central_restarts(&mut again, SOAK_SALT, 1.0);
        assert_eq!(again, all);
        let with_restarts = (1..=500)
            .filter(|&number| {
                let mut case = Case {
                    number,
                    ..plain.clone()
                };
                add_central_restarts(&mut case, SOAK_SALT, DEFAULT_RESTART_SHARE);
                case.faults_toml.contains("[[central_restarts]]")
            })
            .count();
        assert!(
            (70..=130).contains(&with_restarts),
            "{with_restarts} of 500"
        );
        let verdict = run_case(&all, &map).unwrap();
        assert!(verdict.resume_failures.is_empty(), "{verdict:?}");
    }

    #[test]
    fn a_case_that_does_not_load_is_an_error_not_a_panic() {
        let (map, _) = shop_floor();
        let case = Case {
            number: 0,
            seed: 0,
            mission_toml:
                "name = \"x\"\nmap = \"m.xml\"\n[[robots]]\nid = 1\nstart = 999\nrest = 1\n".into(),
            faults_toml: String::new(),
            map_xml: None,
        };
        assert!(run_case(&case, &map).is_err());
    }

    /// A case on a generated floor names its map file beside it, carries the map's text, and
    /// runs on that map with no contact; the same number on the shop floor (share 0) is the
    /// case `draw_case` draws there.
    #[test]
    fn a_case_on_a_generated_floor_names_its_map_and_runs_on_it() {
        let (map, path) = shop_floor();
        let (case, generated) = (1..100)
            .find_map(|n| {
                let (case, generated) = draw_soak_case(&map, &path, n, 4, SOAK_SALT, 1.0)?;
                Some((case, generated?))
            })
            .expect("some case on a generated floor has a plan");
        let file = generated_map_file(case.number);
        assert!(
            case.mission_toml
                .contains(&format!("map = \"{}\"", file.display())),
            "{}",
            case.mission_toml
        );
        assert_eq!(case.map_xml.as_deref(), Some(generated.xml.as_str()));
        let verdict = run_case(&case, &generated.map).unwrap();
        assert_eq!(verdict.first_contact_s, None, "{:?}", verdict.problems);
        let (plain, none) = draw_soak_case(&map, &path, 17, 8, SOAK_SALT, 0.0).unwrap();
        assert!(none.is_none());
        assert_eq!(Some(plain), draw_case(&map, &path, 17, 8, SOAK_SALT));
    }

    #[test]
    fn a_map_with_few_stations_gets_few_robots() {
        let (map, _) = shop_floor();
        let stations = map.stations().len();
        let mission = random_mission(&map, &mut Rng(3), stations + 10);
        assert!(mission.robots.len() <= stations);
    }
}
