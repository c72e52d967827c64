//! `agv run`: headless seeded runs of a mission on the simulated fleet, reported as the thesis's
//! tables or as JSON. The format owner of the run report; the `--record` JSON lines are
//! `console::record`'s.

use super::RunFormat;
use crate::central::CentralEvent;
use crate::console::alarms::{self, Alarms};
use crate::console::record::{sha256_hex, Header, RecordWriter};
use crate::geometry::Pose;
use crate::map::{Map, NodeIdx};
use crate::mission::RobotId;
use crate::mission::{load_mission, SupervisorMode};
use crate::sim::scanner::ScannerParams;
use crate::sim::{load_faults, Outcome, World, WorldConfig};
use crate::supervise::communication::NodeState;
use anyhow::{Context, Result};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::Path;
use std::time::{Duration, Instant};

/// The figures of one run (the JSON layout other tools read); counts are integers.
#[derive(Serialize, Clone, Default)]
struct Figures {
    interventions: u32,
    interventions_planning: u32,
    interventions_communication: u32,
    exec_time_s: f64,
    collisions: u64,
    deadlocks: u32,
    /// Workstations visited and rest arrivals of finished robots, over all of them.
    tasks_completed: f64,
    fault_crossings: u32,
    recovery_activations: u32,
    recovered_robots: u32,
    /// Times a robot's safety scanner cut its drives.
    safety_stops: u32,
    replan_us_max: u64,
}

/// The figures' names and values, in the order the summary lists them.
impl Figures {
    fn values(&self) -> [(&'static str, f64); 12] {
        [
            ("interventions", f64::from(self.interventions)),
            (
                "interventions_planning",
                f64::from(self.interventions_planning),
            ),
            (
                "interventions_communication",
                f64::from(self.interventions_communication),
            ),
            ("exec_time_s", self.exec_time_s),
            ("collisions", self.collisions as f64),
            ("deadlocks", f64::from(self.deadlocks)),
            ("tasks_completed", self.tasks_completed),
            ("fault_crossings", f64::from(self.fault_crossings)),
            ("recovery_activations", f64::from(self.recovery_activations)),
            ("recovered_robots", f64::from(self.recovered_robots)),
            ("safety_stops", f64::from(self.safety_stops)),
            ("replan_us_max", self.replan_us_max as f64),
        ]
    }
}

#[derive(Serialize, Clone)]
struct RunReport {
    seed: u64,
    /// `complete`, or the failure: `collision`, `stranded`, `deadlock`, `timeout`.
    outcome: &'static str,
    /// The robots that had not finished, with where and since when, and why.
    stuck_robots: Vec<StuckReport>,
    #[serde(flatten)]
    figures: Figures,
    /// The final fault map: `[{"id": 1, "nodes": [...], "entry_exit": [...]}]`, node ids.
    faults: Vec<FaultReport>,
    /// Every mapped node's state, by node id; not-mapped nodes are left out.
    node_states: BTreeMap<u32, &'static str>,
    /// When each robot finished its mission, by robot id (null if it did not).
    robot_done_s: BTreeMap<u32, Option<f64>>,
    /// The alarms the run raised (`console::alarms`), as the console shows them.
    alarms: Vec<AlarmReport>,
    /// A lifelong mission's throughput and replan times.
    #[serde(skip_serializing_if = "Option::is_none")]
    lifelong: Option<LifelongReport>,
    #[serde(skip)]
    failed: bool,
}

/// The figures of a lifelong mission's shift. The replan times are wall clock (this machine's,
/// not a function of the seed): each the whole tick that replanned, as `replan_us_max`.
#[derive(Serialize, Clone)]
struct LifelongReport {
    shift_s: f64,
    /// Goals reached by every robot over the shift (the first tasks of the mission file
    /// included).
    tasks_done: u32,
    tasks_per_hour: f64,
    replans: usize,
    replan_ms_p50: f64,
    replan_ms_p95: f64,
    replan_ms_max: f64,
}

impl LifelongReport {
    fn new(shift_s: f64, tasks_done: u32, mut replan_us: Vec<u64>) -> Self {
        replan_us.sort_unstable();
        // The nearest-rank percentile: the smallest time at least `p` of the replans took.
        let percentile = |p: f64| {
            let rank =
                ((p * replan_us.len() as f64).ceil() as usize).clamp(1, replan_us.len().max(1));
            replan_us
                .get(rank - 1)
                .map_or(0.0, |&us| us as f64 / 1000.0)
        };
        Self {
            shift_s,
            tasks_done,
            tasks_per_hour: if shift_s > 0.0 {
                f64::from(tasks_done) * 3600.0 / shift_s
            } else {
                0.0
            },
            replans: replan_us.len(),
            replan_ms_p50: percentile(0.5),
            replan_ms_p95: percentile(0.95),
            replan_ms_max: percentile(1.0),
        }
    }
}

#[derive(Serialize, Clone)]
struct StuckReport {
    id: u32,
    /// Node id.
    node: u32,
    since_s: f64,
    /// `silent` or `no_progress`.
    reason: &'static str,
}

#[derive(Serialize, Clone)]
struct AlarmReport {
    t_s: f64,
    /// `stuck`, `lost`, `no_recovery_station`, `collision`, `stranded`, `deadlock`,
    /// `time_limit`.
    kind: &'static str,
    robot: Option<u32>,
    text: String,
}

#[derive(Serialize, Clone)]
struct FaultReport {
    id: u32,
    nodes: Vec<u32>,
    entry_exit: Vec<u32>,
}

#[derive(Serialize)]
struct Report {
    runs: Vec<RunReport>,
    summary: Summary,
}

/// Over all runs: how many failed and which, how many ended each way, and each figure's
/// spread, so a rare failure shows as itself and not as a fraction of a mean.
#[derive(Serialize)]
struct Summary {
    runs: usize,
    failed: usize,
    failed_seeds: Vec<u64>,
    outcomes: BTreeMap<&'static str, usize>,
    #[serde(flatten)]
    figures: BTreeMap<&'static str, Spread>,
}

#[derive(Serialize, Clone, Copy, Default, PartialEq, Debug)]
struct Spread {
    mean: f64,
    /// The population standard deviation.
    sd: f64,
    min: f64,
    max: f64,
}

impl Spread {
    fn of(values: &[f64]) -> Self {
        if values.is_empty() {
            return Self::default();
        }
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
        Self {
            mean,
            sd: variance.sqrt(),
            min: values.iter().copied().fold(f64::INFINITY, f64::min),
            max: values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }
}

/// Some runs did not complete: `agv run` exits 3 (after its report), so scripts can gate on it.
#[derive(Debug, thiserror::Error)]
#[error("{failed} of {runs} runs did not complete (seeds {seeds})")]
pub struct RunsFailed {
    pub failed: usize,
    pub runs: usize,
    pub seeds: String,
}

pub struct RunArgs<'a> {
    pub mission: &'a Path,
    pub map: Option<&'a Path>,
    /// Replaces the mission's fault file.
    pub faults: Option<&'a Path>,
    pub runs: u32,
    pub seed: u64,
    pub supervisor: Option<SupervisorMode>,
    pub format: RunFormat,
    pub record: Option<&'a Path>,
    /// Plan 1-robust or as the thesis's TEA*; `None`: as the mission's `[planner] robustness`.
    pub one_step_robust: Option<bool>,
    /// Simulated seconds per wall second, or `None` to run as fast as the CPU allows.
    pub speed: Option<f64>,
    /// Whether the robots carry their safety scanner.
    pub scanner: bool,
}

pub fn run(args: RunArgs) -> Result<()> {
    let (mut mission, map) = load_mission(args.mission, args.map)?;
    if let Some(mode) = args.supervisor {
        mission.supervisor.mode = mode;
    }
    if let Some(robust) = args.one_step_robust {
        mission.planner.one_step_robust = robust;
    }
    let faults = match args.faults.or(mission.faults_path.as_deref()) {
        Some(path) => Some(load_faults(path, &map)?),
        None => None,
    };
    let mut record = match args.record {
        Some(path) => Some(RecordWriter::new(std::io::BufWriter::new(
            std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?,
        ))),
        None => None,
    };
    let started = Instant::now();
    let show_progress = std::io::stderr().is_terminal();
    let mut runs = Vec::new();
    for i in 0..args.runs {
        let seed = args.seed.wrapping_add(u64::from(i));
        let config = WorldConfig {
            one_step_robust: mission.planner.one_step_robust,
            faults: faults.clone(),
            scanner: args.scanner.then(ScannerParams::default),
            ..WorldConfig::new(&mission, &map, seed)
        };
        let mut world = World::new(map.clone(), &mission, config)
            .with_context(|| format!("{}: no initial plan", args.mission.display()))?;
        world.set_recording(record.is_some());
        if let Some(out) = record.as_mut() {
            let bytes = std::fs::read(&mission.map_path)
                .with_context(|| format!("reading {}", mission.map_path.display()))?;
            out.header(Header::new(
                &mission,
                &map,
                &mission.map_path,
                sha256_hex(&bytes),
                seed,
                (i + 1, args.runs),
            ))?;
        }
        let mut alarms = Alarms::new();
        let mut replan_us_max = 0u128;
        let mut replan_us = Vec::new();
        let run_started = Instant::now();
        while !world.is_over() {
            let tick_started = Instant::now();
            let outcome = world.tick();
            if let (Some(speed), true) = (args.speed, outcome.central_cycle) {
                // Paced once per 80 ms control cycle: the simulation stays the same, only
                // wall time is spent waiting for it.
                let due = Duration::from_secs_f64(outcome.t_s / speed);
                if let Some(ahead) = due.checked_sub(run_started.elapsed()) {
                    std::thread::sleep(ahead);
                }
            }
            let replanned = outcome
                .events
                .iter()
                .any(|e| matches!(e, CentralEvent::Replanned { .. }));
            if replanned {
                let us = tick_started.elapsed().as_micros();
                replan_us_max = replan_us_max.max(us);
                replan_us.push(u64::try_from(us).unwrap_or(u64::MAX));
            }
            // The alarms the console would raise, for the report and the record.
            let mut raised = Vec::new();
            for event in &outcome.events {
                raised.extend(alarms::of_event(world.central(), event));
            }
            // True body poses, only on a tick with a contact (no allocation on the others).
            let poses: Vec<(RobotId, Pose)> = if outcome.new_contacts.is_empty() {
                Vec::new()
            } else {
                world.poses().collect()
            };
            for &(a, b) in &outcome.new_contacts {
                let id = |i: usize| poses.get(i).map_or(RobotId(0), |(id, _)| *id);
                raised.push(alarms::of_contact(id(a), id(b)));
            }
            if world.is_over() {
                raised.extend(alarms::of_outcome(&map, &world.summary()));
            }
            let first_new = alarms.list().len();
            for alarm in raised {
                alarms.raise(outcome.t_s, alarm);
            }
            if let Some(out) = record.as_mut() {
                let t_s = outcome.t_s;
                for (robot, pose) in &outcome.localisations {
                    out.localisation(seed, t_s, *robot, *pose)?;
                }
                for (robot, list) in &outcome.commands {
                    out.command(seed, t_s, *robot, list)?;
                }
                for event in &outcome.events {
                    out.central_event(seed, world.central(), event)?;
                }
                // True body poses (not the camera's), to see where the two touched.
                for &(a, b) in &outcome.new_contacts {
                    out.contact(seed, t_s, [poses.get(a).copied(), poses.get(b).copied()])?;
                }
                let zone_name = |z: usize| {
                    world
                        .fault_set()
                        .and_then(|f| f.zones.get(z))
                        .map_or("", |zone| zone.name.as_str())
                };
                for (entered, changes) in
                    [(true, &outcome.zone_entries), (false, &outcome.zone_exits)]
                {
                    for &(robot, zone) in changes {
                        out.zone(seed, t_s, entered, robot, zone_name(zone), zone)?;
                    }
                }
                for alarm in &alarms.list()[first_new..] {
                    out.alarm(seed, alarm)?;
                }
            }
        }
        let s = world.summary();
        let comm = world.central().communication();
        let faults = comm
            .faults()
            .iter()
            .map(|f| FaultReport {
                id: f.id,
                nodes: node_ids(&map, &f.nodes),
                entry_exit: node_ids(&map, &f.entry_exit),
            })
            .collect();
        let node_states = comm
            .node_states(&map)
            .iter()
            .enumerate()
            .filter(|(_, state)| **state != NodeState::NotMapped)
            .map(|(i, state)| {
                let id = map.id(NodeIdx(i as u32)).0;
                (id, state.name())
            })
            .collect();
        let robot_done_s = world
            .central()
            .robots()
            .iter()
            .map(|r| (r.id.0, r.done_at_s))
            .collect();
        let stuck_robots = s
            .stuck
            .iter()
            .map(|stuck| StuckReport {
                id: stuck.robot.0,
                node: map.id(stuck.node).0,
                since_s: stuck.since_s,
                reason: stuck.reason.name(),
            })
            .collect();
        let alarm_reports = alarms
            .list()
            .iter()
            .map(|a| AlarmReport {
                t_s: a.t_s,
                kind: a.kind.name(),
                robot: a.robot.map(|r| r.0),
                text: a.text.clone(),
            })
            .collect();
        let lifelong = (mission.lifelong.as_ref()).map(|l| {
            LifelongReport::new(s.exec_time_s.min(l.duration_s), s.goals_reached, replan_us)
        });
        runs.push(RunReport {
            seed,
            alarms: alarm_reports,
            lifelong,
            outcome: s.outcome.name(),
            failed: s.outcome.is_failure(),
            stuck_robots,
            faults,
            node_states,
            robot_done_s,
            figures: Figures {
                interventions: s.interventions_planning + s.interventions_communication,
                interventions_planning: s.interventions_planning,
                interventions_communication: s.interventions_communication,
                exec_time_s: s.exec_time_s,
                collisions: s.collisions,
                deadlocks: s.deadlocks,
                tasks_completed: s.tasks_completed,
                fault_crossings: s.fault_crossings,
                recovery_activations: s.recovery_activations,
                recovered_robots: s.recovered_robots,
                safety_stops: s.safety_stops,
                replan_us_max: replan_us_max as u64,
            },
        });
        if show_progress && started.elapsed().as_secs_f64() > 1.0 {
            eprint!("\rrun {}/{}", i + 1, args.runs);
        }
    }
    if show_progress && started.elapsed().as_secs_f64() > 1.0 {
        eprintln!();
    }
    if let Some(mut out) = record {
        out.flush()?;
    }
    let summary = summarise(&runs);
    let failed = (summary.failed > 0).then(|| RunsFailed {
        failed: summary.failed,
        runs: summary.runs,
        seeds: seed_list(&summary.failed_seeds),
    });
    let text = match args.format {
        RunFormat::Json => format!(
            "{}\n",
            serde_json::to_string_pretty(&Report { summary, runs })?
        ),
        RunFormat::Table => table(&mission.name, &runs, &summary),
    };
    super::emit(&text)?;
    match failed {
        Some(failed) => Err(failed.into()),
        None => Ok(()),
    }
}

/// At most 20 seeds, then how many more.
fn seed_list(seeds: &[u64]) -> String {
    let mut text: Vec<String> = seeds.iter().take(20).map(u64::to_string).collect();
    if seeds.len() > 20 {
        text.push(format!("and {} more", seeds.len() - 20));
    }
    text.join(", ")
}

fn summarise(runs: &[RunReport]) -> Summary {
    let failed_seeds: Vec<u64> = runs.iter().filter(|r| r.failed).map(|r| r.seed).collect();
    let mut outcomes: BTreeMap<&'static str, usize> =
        Outcome::ALL.iter().map(|o| (o.name(), 0)).collect();
    for run in runs {
        *outcomes.entry(run.outcome).or_default() += 1;
    }
    let per_run: Vec<_> = runs.iter().map(|r| r.figures.values()).collect();
    let figures = Figures::default()
        .values()
        .iter()
        .enumerate()
        .map(|(i, (name, _))| {
            let values: Vec<f64> = per_run.iter().map(|v| v[i].1).collect();
            (*name, Spread::of(&values))
        })
        .collect();
    Summary {
        runs: runs.len(),
        failed: failed_seeds.len(),
        failed_seeds,
        outcomes,
        figures,
    }
}

/// Minutes and seconds as the thesis tables write them (1:50).
fn minutes(seconds: f64) -> String {
    let total = seconds.round() as u64;
    format!("{}:{:02}", total / 60, total % 60)
}

/// The thesis's table layout (Tables 4.2-4.11): one row per run with its seed and outcome,
/// an average row, and a line naming the runs that failed.
fn table(name: &str, runs: &[RunReport], summary: &Summary) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let _ = writeln!(out, "{name}");
    let _ = writeln!(
        out,
        "{:>4}  {:>6}  {:>23}  {:>16}  {:>22}  {:>15}  Outcome",
        "#",
        "Seed",
        "Supervisor Intervention",
        "Exec. Time (min.)",
        "Deadlocks & Collisions",
        "Tasks Completed",
    );
    for (i, run) in runs.iter().enumerate() {
        let r = &run.figures;
        let _ = writeln!(
            out,
            "{:>4}  {:>6}  {:>23}  {:>16}  {:>22}  {:>14.0}%  {}",
            i + 1,
            run.seed,
            r.interventions,
            minutes(r.exec_time_s),
            u64::from(r.deadlocks) + r.collisions,
            r.tasks_completed * 100.0,
            run.outcome
        );
    }
    for run in runs {
        if let Some(l) = &run.lifelong {
            let _ = writeln!(
                out,
                "seed {}: lifelong shift of {}: {} tasks, {:.0} tasks/hour; {} replans, p50 {:.1} ms, p95 {:.1} ms, max {:.1} ms",
                run.seed,
                minutes(l.shift_s),
                l.tasks_done,
                l.tasks_per_hour,
                l.replans,
                l.replan_ms_p50,
                l.replan_ms_p95,
                l.replan_ms_max
            );
        }
    }
    let mean = |name: &str| summary.figures.get(name).map_or(0.0, |s| s.mean);
    let _ = writeln!(
        out,
        "{:>4}  {:>6}  {:>23.1}  {:>16}  {:>22.2}  {:>14.0}%",
        "avg",
        "",
        mean("interventions"),
        minutes(mean("exec_time_s")),
        mean("deadlocks") + mean("collisions"),
        mean("tasks_completed") * 100.0
    );
    if summary.failed == 0 {
        let _ = writeln!(out, "failures: none of {} runs", summary.runs);
    } else {
        let counts: Vec<String> = summary
            .outcomes
            .iter()
            .filter(|(name, n)| **name != Outcome::Complete.name() && **n > 0)
            .map(|(name, n)| format!("{n} {name}"))
            .collect();
        let _ = writeln!(
            out,
            "failures: {} of {} runs ({}), seeds {}",
            summary.failed,
            summary.runs,
            counts.join(", "),
            seed_list(&summary.failed_seeds)
        );
    }
    // The alarms an operator would have seen, by kind over all runs.
    let mut kinds: BTreeMap<&str, usize> = BTreeMap::new();
    for alarm in runs.iter().flat_map(|r| &r.alarms) {
        *kinds.entry(alarm.kind).or_default() += 1;
    }
    if !kinds.is_empty() {
        let counts: Vec<String> = kinds.iter().map(|(k, n)| format!("{n} {k}")).collect();
        let _ = writeln!(out, "alarms: {}", counts.join(", "));
    }
    for run in runs.iter().filter(|r| r.failed) {
        for stuck in &run.stuck_robots {
            let _ = writeln!(
                out,
                "  seed {}: R{} on n{} since {:.1} s ({})",
                run.seed, stuck.id, stuck.node, stuck.since_s, stuck.reason
            );
        }
    }
    out
}

/// Node indices as the map's node ids, for reports.
fn node_ids<'a>(map: &Map, nodes: impl IntoIterator<Item = &'a NodeIdx>) -> Vec<u32> {
    nodes.into_iter().map(|n| map.id(*n).0).collect()
}
