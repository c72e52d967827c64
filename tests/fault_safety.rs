//! Seeded randomised safety runs with communication faults: random missions (drawn as in
//! `tests/safety.rs`) with 1-3 random fault zones each, persistent or sporadic (fixed windows or
//! seeded random on/off periods), and sometimes a lossy radio, on the shop floor (120 cases) and
//! in the warehouse (10).
//!
//! Whatever the radio does, every run must end safe and whole:
//! - no collision and no deadlock;
//! - every robot ends its mission (`tasks_completed == 1.0`): it reached every goal, or Recovery
//!   Mode moved it off a dead rest station, which counts its goals done (thesis 5.1);
//! - every robot ends at rest on the station its mission gave it (or Recovery Mode, or a rest
//!   reassignment), outside every active zone, and none is silent at the end;
//! - every path a silent robot planned for itself is one the central predicted, or lies on
//!   nodes the central holds for it, so no other robot is planned onto it (thesis 5.1,
//!   `recovery_paths_unguarded`).
//!
//! A run in which Recovery Mode tried every station it may retreat to and found none with radio
//! ("stranded") is counted, and held to every invariant all the same: a robot left silent
//! holds its last list's nodes for good and can block the fleet, so Recovery Mode goes on to
//! the mission's workstations and then the other robots' rest stations when the thesis's rule
//! leaves none (`supervise::recovery`), and the count should stay 0.
//!
//! The zones are centred on the robots' planned routes and rest stations, so they are crossed,
//! robots are lost in them and Recovery Mode runs. The test counts that and fails if the faults
//! stop biting, so a change that made the zones miss could not pass it vacuously. A mission with
//! no plan up front is skipped and counted (the fault set cannot change that: the first plan is
//! made before any fault is mapped).
//!
//! A failing case prints its number, seeds, mission file and fault file, and writes the two to
//! the temporary directory, so `agv run --mission M --faults F --seed S` replays it. The whole
//! file runs in well under 60 s in the test profile (`opt-level = 1`) that `cargo test` uses.

mod common;

use agv_supervisor::central::CentralEvent;
use agv_supervisor::map::{Map, NodeIdx};
use agv_supervisor::mission::parse_mission;
use agv_supervisor::sim::{
    parse_faults, FaultInjector, FaultSet, RunSummary, World, WorldConfig, ZoneKind,
};
use agv_supervisor::soak::Case;
use common::{map, map_path};
use std::collections::BTreeSet;
use std::fmt;
use std::path::Path;

/// Mixed into the case number to seed the generator, so the cases differ from `tests/safety.rs`
/// (which uses `case ^ 0x5EED`).
const GENERATOR_SALT: u64 = 0xFA17_5AFE;

/// What one run showed, beyond its summary.
#[derive(Default)]
struct Observed {
    /// Times a robot went silent for the central.
    losses: u32,
    /// Entries into persistent and into sporadic zones.
    persistent_crossings: u32,
    sporadic_crossings: u32,
    /// Violations of the end-of-run checks that the summary does not cover.
    problems: Vec<String>,
    /// The central reported that Recovery Mode had no station left to send a robot to.
    recovery_impossible: bool,
}

/// Totals over the cases of one map: how many runs the faults bit, and how hard.
#[derive(Default, Debug)]
struct Tally {
    ran: u32,
    skipped: u32,
    runs_crossing: u32,
    runs_crossing_persistent: u32,
    runs_crossing_sporadic: u32,
    runs_losing: u32,
    runs_recovering: u32,
    runs_robot_recovering: u32,
    crossings: u32,
    losses: u32,
    recoveries: u32,
    robot_recoveries: u32,
    failed: u32,
    /// Runs where a robot stayed silent because the mission left no station to recover to.
    stranded: u32,
    /// Runs where a safety scanner cut a robot's drives, and how many times in all.
    runs_safety_stopped: u32,
    safety_stops: u32,
}

impl Tally {
    fn add(&mut self, s: &RunSummary, o: &Observed) {
        self.ran += 1;
        self.runs_crossing += u32::from(s.fault_crossings > 0);
        self.runs_crossing_persistent += u32::from(o.persistent_crossings > 0);
        self.runs_crossing_sporadic += u32::from(o.sporadic_crossings > 0);
        self.runs_losing += u32::from(o.losses > 0);
        self.runs_recovering += u32::from(s.recovery_activations > 0);
        self.runs_robot_recovering += u32::from(s.robot_recoveries > 0);
        self.crossings += s.fault_crossings;
        self.losses += o.losses;
        self.recoveries += s.recovery_activations;
        self.robot_recoveries += s.robot_recoveries;
        self.stranded += u32::from(stranded(o));
        self.runs_safety_stopped += u32::from(s.safety_stops > 0);
        self.safety_stops += s.safety_stops;
    }

    /// Whether at least `share` of the runs that ran counted `runs`.
    fn at_least(&self, runs: u32, share: f64) -> bool {
        f64::from(runs) >= share * f64::from(self.ran)
    }
}

impl fmt::Display for Tally {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let per_run = |n: u32| f64::from(n) / f64::from(self.ran.max(1));
        write!(
            f,
            "{} ran, {} skipped (no plan), {} failed; runs with fault crossings {} \
             (persistent {}, sporadic {}; {:.2} crossings a run), with losses {} ({:.2} a run), \
             with Recovery Mode {} ({:.2} activations a run), with a robot's own recovery path {} \
             ({:.2} a run); {} stranded (no station to recover to); safety stops in {} runs \
             ({} in all)",
            self.ran,
            self.skipped,
            self.failed,
            self.runs_crossing,
            self.runs_crossing_persistent,
            self.runs_crossing_sporadic,
            per_run(self.crossings),
            self.runs_losing,
            per_run(self.losses),
            self.runs_recovering,
            per_run(self.recoveries),
            self.runs_robot_recovering,
            per_run(self.robot_recoveries),
            self.stranded,
            self.runs_safety_stopped,
            self.safety_stops,
        )
    }
}

/// The mission as a mission file (the format `agv run` reads); the run parses it back, so the
/// text printed for a failing case is the very input of the run.
/// Runs a case to the end, watching losses, zone entries and where each robot's mission ends.
fn run_case(case: &Case, map: &Map) -> (RunSummary, Observed) {
    let file = parse_mission(&case.mission_toml, Path::new("case.toml")).unwrap();
    let mission = file.resolve(map).unwrap();
    let faults: FaultSet = parse_faults(&case.faults_toml, Path::new("faults.toml"), map).unwrap();
    let config = WorldConfig {
        faults: Some(faults.clone()),
        ..WorldConfig::new(&mission, map, case.seed)
    };
    let mut world = World::new(map.clone(), &mission, config).expect("it planned in draw_case");
    let mut observed = Observed::default();
    let robots = mission.robots.len();
    let mut silent = vec![false; robots];
    // Per robot: the last goal it reached, and the stations it may end on.
    let mut last_goal: Vec<Option<NodeIdx>> = vec![None; robots];
    let mut allowed: Vec<BTreeSet<NodeIdx>> = mission
        .robots
        .iter()
        .map(|t| map.station_node(t.rest).into_iter().collect())
        .collect();
    let index = |id| mission.robots.iter().position(|t| t.id == id).unwrap();
    while !world.is_over() {
        let outcome = world.tick();
        for &(_, z) in &outcome.zone_entries {
            match faults.zones[z].kind {
                ZoneKind::Persistent => observed.persistent_crossings += 1,
                ZoneKind::Sporadic => observed.sporadic_crossings += 1,
            }
        }
        for event in &outcome.events {
            match event {
                CentralEvent::GoalReached { robot, node, .. } => {
                    last_goal[index(*robot)] = Some(*node);
                }
                CentralEvent::RecoveryActivated { robot, station, .. } => {
                    allowed[index(*robot)].insert(*station);
                }
                CentralEvent::RestReassigned { robot, to, .. } => {
                    allowed[index(*robot)].insert(*to);
                }
                CentralEvent::RecoveryImpossible { .. } => observed.recovery_impossible = true,
                _ => {}
            }
        }
        for (was, track) in silent.iter_mut().zip(world.central().robots()) {
            observed.losses += u32::from(track.is_silent() && !*was);
            *was = track.is_silent();
        }
    }
    let summary = world.summary();
    if !summary.finished {
        // Reported as unfinished; where the robots stand then says nothing more.
        return (summary, observed);
    }
    // Where each body really is at the end, against the zones active then: the injector is a
    // function of the seed and the time, so a fresh one answers as the world's did.
    let mut injector = FaultInjector::new(&faults, map, case.seed);
    let end_s = world.time_s();
    for (i, (id, pose)) in world.poses().enumerate() {
        let Some(goal) = last_goal[i] else {
            observed
                .problems
                .push(format!("robot {} reached no goal", id.0));
            continue;
        };
        let station = map.id(goal).0;
        if !allowed[i].contains(&goal) {
            observed.problems.push(format!(
                "robot {} ended at node {station}, not a rest station it was given",
                id.0
            ));
        }
        // The central's arrival tolerance (4 cm) plus camera jitter.
        let off_m = map.position(goal).distance_m(pose.position());
        if off_m > 0.06 {
            observed.problems.push(format!(
                "robot {} rests {off_m:.3} m from its last goal, node {station}",
                id.0
            ));
        }
        if let Some(z) = injector.active_zone_at(pose.position(), end_s) {
            observed
                .problems
                .push(format!("robot {} ends inside active zone {z}", id.0));
        }
    }
    (summary, observed)
}

/// A run where the central said Recovery Mode had no station left to try for a robot.
fn stranded(observed: &Observed) -> bool {
    observed.recovery_impossible
}

/// The invariants of one run; empty when it holds them all.
fn violations(s: &RunSummary, observed: &Observed) -> Vec<String> {
    let mut out = Vec::new();
    if s.collisions != 0 {
        out.push(format!("{} collisions", s.collisions));
    }
    if s.deadlocks != 0 {
        out.push("deadlock".into());
    }
    if !s.finished || s.tasks_completed != 1.0 {
        out.push(format!(
            "unfinished (tasks_completed {:.3})",
            s.tasks_completed
        ));
    }
    if s.silent_at_end != 0 {
        out.push(format!("{} robots silent at the end", s.silent_at_end));
    }
    if s.recovery_paths_unguarded != 0 {
        out.push(format!(
            "{} recovery paths neither predicted by the central nor held for the robot",
            s.recovery_paths_unguarded
        ));
    }
    out.extend(observed.problems.iter().cloned());
    out
}

/// Writes the case's files to the temporary directory and says how to replay it.
fn replay(case: &Case, map_name: &str) -> String {
    let dir = std::env::temp_dir();
    let stem = format!(
        "fault-safety-{}-{}",
        map_name.trim_end_matches(".xml"),
        case.number
    );
    let mission = dir.join(format!("{stem}.toml"));
    let faults = dir.join(format!("{stem}-faults.toml"));
    // Best effort: the texts below replay the case even if the files cannot be written.
    let _ = std::fs::write(&mission, &case.mission_toml);
    let _ = std::fs::write(&faults, &case.faults_toml);
    format!(
        "replay: cargo run --release -- run --mission {} --faults {} --seed {}\n\
         --- mission ---\n{}--- faults ---\n{}",
        mission.display(),
        faults.display(),
        case.seed,
        case.mission_toml,
        case.faults_toml
    )
}

/// The outcome of the cases of one map.
struct Outcome {
    map_name: &'static str,
    tally: Tally,
    /// One line per failing case, then the details to replay each.
    failures: Vec<String>,
    details: Vec<String>,
}

impl Outcome {
    /// Panics unless at most `max_failing` runs broke an invariant and every `(what, holds)`
    /// check holds (the checks that the faults bit), reporting all of them at once. Failing
    /// runs are printed even when within the bound, so the log always names them.
    fn assert(&self, max_failing: usize, checks: &[(&str, bool)]) {
        for failure in &self.failures {
            println!("{failure}");
        }
        let unmet: Vec<&str> = checks.iter().filter(|c| !c.1).map(|c| c.0).collect();
        assert!(
            self.failures.len() <= max_failing && unmet.is_empty(),
            "{}: {}\nchecks not met: {unmet:?}\n\n{}\n\n{}",
            self.map_name,
            self.tally,
            self.failures.join("\n"),
            self.details.join("\n\n")
        );
    }
}

/// Runs cases `0..cases`, collecting every failing case with the details to replay it.
fn run_cases(map_name: &'static str, cases: u64, max_robots: usize) -> Outcome {
    let map = map(map_name);
    let map_file = map_path(map_name);
    let mut tally = Tally::default();
    let (mut failures, mut details) = (Vec::new(), Vec::new());
    for number in 0..cases {
        let Some(case) =
            agv_supervisor::soak::draw_case(&map, &map_file, number, max_robots, GENERATOR_SALT)
        else {
            tally.skipped += 1;
            continue;
        };
        let (s, observed) = run_case(&case, &map);
        tally.add(&s, &observed);
        let broken = violations(&s, &observed);
        if !broken.is_empty() {
            let head = format!(
                "{map_name} case {number} (generator seed {:#x}, world seed {}): {}",
                number ^ GENERATOR_SALT,
                case.seed,
                broken.join("; ")
            );
            details.push(format!(
                "{head}\n{s:?}, losses {}\n{}",
                observed.losses,
                replay(&case, map_name)
            ));
            failures.push(head);
        }
    }
    tally.failed = failures.len() as u32;
    // `cargo test -- --nocapture` shows how hard the faults bit.
    println!("{map_name}: {tally}");
    Outcome {
        map_name,
        tally,
        failures,
        details,
    }
}

/// 120 cases, or `AGV_FAULT_CASES` for a longer look (cases 120 and on were never used to tune
/// anything: the README reports how many of them fail).
fn shop_floor_cases() -> u64 {
    std::env::var("AGV_FAULT_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(120)
}

#[test]
fn random_faults_on_the_shop_floor_keep_the_fleet_safe() {
    let outcome = run_cases("shopfloor.xml", shop_floor_cases(), 6);
    let t = &outcome.tally;
    // The faults must bite: zones sit on the routes and rest stations, so most runs cross
    // both kinds of zone and lose a robot, and dead rest stations send robots to Recovery Mode
    // (where they plan their own way out) in a good share of the runs.
    outcome.assert(
        0,
        &[
            ("at most 12 of 120 missions without a plan", t.skipped <= 12),
            (
                "75 % of runs cross a zone",
                t.at_least(t.runs_crossing, 0.75),
            ),
            (
                "40 % cross a persistent zone",
                t.at_least(t.runs_crossing_persistent, 0.4),
            ),
            (
                "40 % cross a sporadic zone",
                t.at_least(t.runs_crossing_sporadic, 0.4),
            ),
            ("70 % lose a robot", t.at_least(t.runs_losing, 0.7)),
            (
                "25 % run Recovery Mode",
                t.at_least(t.runs_recovering, 0.25),
            ),
            (
                "25 % have a robot plan its own recovery",
                t.at_least(t.runs_robot_recovering, 0.25),
            ),
        ],
    );
}

#[test]
fn random_faults_in_the_warehouse_keep_the_fleet_safe() {
    let outcome = run_cases("warehouse.xml", 10, 6);
    let t = &outcome.tally;
    outcome.assert(
        0,
        &[
            ("at most 1 of 10 missions without a plan", t.skipped <= 1),
            (
                "half the runs cross a zone",
                t.at_least(t.runs_crossing, 0.5),
            ),
            ("half the runs lose a robot", t.at_least(t.runs_losing, 0.5)),
        ],
    );
}
