//! `agv run`: headless seeded runs of a mission on the simulated fleet, reported as the thesis's
//! tables or as JSON. The format owner of the run report and of the `--record` JSON lines.

use super::RunFormat;
use crate::central::{CentralEvent, ReplanCause};
use crate::geometry::Pose;
use crate::map::{Map, NodeIdx};
use crate::mission::RobotId;
use crate::mission::{load_mission, SupervisorMode};
use crate::sim::scanner::ScannerParams;
use crate::sim::{load_faults, World, WorldConfig};
use crate::supervise::communication::{CommEvent, NodeState};
use crate::supervise::planning::Trigger;
use anyhow::{Context, Result};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::{IsTerminal, Write};
use std::path::Path;
use std::time::{Duration, Instant};

/// The figures of a run, or their means over runs (the JSON layout other tools read).
#[derive(Serialize, Clone, Default)]
struct Figures {
    interventions: f64,
    interventions_planning: f64,
    interventions_communication: f64,
    exec_time_s: f64,
    collisions: f64,
    deadlocks: f64,
    tasks_completed: f64,
    fault_crossings: f64,
    recovery_activations: f64,
    recovered_robots: f64,
    /// Times a robot's safety scanner cut its drives.
    safety_stops: f64,
    replan_us_max: f64,
}

#[derive(Serialize, Clone)]
struct RunReport {
    seed: u64,
    #[serde(flatten)]
    figures: Figures,
    /// The final fault map: `[{"id": 1, "nodes": [...], "entry_exit": [...]}]`, node ids.
    faults: Vec<FaultReport>,
    /// Every mapped node's state, by node id; not-mapped nodes are left out.
    node_states: BTreeMap<u32, &'static str>,
    /// When each robot finished its mission, by robot id (null if it did not).
    robot_done_s: BTreeMap<u32, Option<f64>>,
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

#[derive(Serialize)]
struct Summary {
    runs: usize,
    #[serde(flatten)]
    figures: Figures,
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
    /// Plan 1-robust (default) or as the thesis's TEA*.
    pub one_step_robust: bool,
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
    let faults = match args.faults.or(mission.faults_path.as_deref()) {
        Some(path) => Some(load_faults(path, &map)?),
        None => None,
    };
    let mut record = match args.record {
        Some(path) => Some(std::io::BufWriter::new(
            std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?,
        )),
        None => None,
    };
    let started = Instant::now();
    let show_progress = std::io::stderr().is_terminal();
    let mut runs = Vec::new();
    for i in 0..args.runs {
        let seed = args.seed.wrapping_add(u64::from(i));
        let config = WorldConfig {
            one_step_robust: args.one_step_robust,
            faults: faults.clone(),
            scanner: args.scanner.then(ScannerParams::default),
            ..WorldConfig::new(&mission, &map, seed)
        };
        let mut world = World::new(map.clone(), &mission, config)
            .with_context(|| format!("{}: no initial plan", args.mission.display()))?;
        world.set_recording(record.is_some());
        let mut replan_us_max = 0u128;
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
                replan_us_max = replan_us_max.max(tick_started.elapsed().as_micros());
            }
            if let Some(out) = record.as_mut() {
                let t_s = outcome.t_s;
                for (robot, pose) in &outcome.localisations {
                    let line = serde_json::json!({
                        "seed": seed, "t_s": t_s, "event": "localisation", "robot": robot.0,
                        "x_m": pose.x_m, "y_m": pose.y_m, "theta_deg": pose.theta_rad.to_degrees(),
                    });
                    writeln!(out, "{line}")?;
                }
                for (robot, list) in &outcome.commands {
                    let steps: Vec<_> = list
                        .steps
                        .iter()
                        .map(|s| serde_json::json!([s.index, s.x_m, s.y_m, s.heading.compass()]))
                        .collect();
                    let line = serde_json::json!({
                        "seed": seed, "t_s": t_s, "event": "command", "robot": robot.0,
                        "steps": steps, "at_destination": list.at_destination,
                    });
                    writeln!(out, "{line}")?;
                }
                for event in &outcome.events {
                    writeln!(out, "{}", event_json(seed, &map, event))?;
                }
                if !outcome.new_contacts.is_empty() {
                    // True body poses (not the camera's), to see where the two touched.
                    let poses: Vec<(RobotId, Pose)> = world.poses().collect();
                    for &(a, b) in &outcome.new_contacts {
                        let pose = |i: usize| {
                            poses.get(i).map(|(id, p)| {
                                serde_json::json!({"robot": id.0, "x_m": p.x_m, "y_m": p.y_m,
                                    "theta_deg": p.theta_rad.to_degrees()})
                            })
                        };
                        let line = serde_json::json!({
                            "seed": seed, "t_s": t_s, "event": "contact",
                            "robots": [pose(a), pose(b)],
                        });
                        writeln!(out, "{line}")?;
                    }
                }
                let zone_name = |z: usize| {
                    world
                        .fault_set()
                        .and_then(|f| f.zones.get(z))
                        .map_or("", |zone| zone.name.as_str())
                };
                for (kind, changes) in [
                    ("zone_entered", &outcome.zone_entries),
                    ("zone_left", &outcome.zone_exits),
                ] {
                    for &(robot, zone) in changes {
                        let line = serde_json::json!({
                            "seed": seed, "t_s": t_s, "event": kind, "robot": robot.0,
                            "zone": zone_name(zone), "zone_index": zone,
                        });
                        writeln!(out, "{line}")?;
                    }
                }
            }
        }
        let s = world.summary();
        let planning = f64::from(s.interventions_planning);
        let communication = f64::from(s.interventions_communication);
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
        runs.push(RunReport {
            seed,
            faults,
            node_states,
            robot_done_s,
            figures: Figures {
                interventions: planning + communication,
                interventions_planning: planning,
                interventions_communication: communication,
                exec_time_s: s.exec_time_s,
                collisions: s.collisions as f64,
                deadlocks: f64::from(s.deadlocks),
                tasks_completed: s.tasks_completed,
                fault_crossings: f64::from(s.fault_crossings),
                recovery_activations: f64::from(s.recovery_activations),
                recovered_robots: f64::from(s.recovered_robots),
                safety_stops: f64::from(s.safety_stops),
                replan_us_max: replan_us_max as f64,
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
    let text = match args.format {
        RunFormat::Json => format!(
            "{}\n",
            serde_json::to_string_pretty(&Report {
                summary: summarise(&runs),
                runs
            })?
        ),
        RunFormat::Table => table(&mission.name, &runs),
    };
    super::emit(&text)
}

fn summarise(runs: &[RunReport]) -> Summary {
    let n = runs.len().max(1) as f64;
    let mean = |f: fn(&Figures) -> f64| runs.iter().map(|r| f(&r.figures)).sum::<f64>() / n;
    Summary {
        runs: runs.len(),
        figures: Figures {
            interventions: mean(|f| f.interventions),
            interventions_planning: mean(|f| f.interventions_planning),
            interventions_communication: mean(|f| f.interventions_communication),
            exec_time_s: mean(|f| f.exec_time_s),
            collisions: mean(|f| f.collisions),
            deadlocks: mean(|f| f.deadlocks),
            tasks_completed: mean(|f| f.tasks_completed),
            fault_crossings: mean(|f| f.fault_crossings),
            recovery_activations: mean(|f| f.recovery_activations),
            recovered_robots: mean(|f| f.recovered_robots),
            safety_stops: mean(|f| f.safety_stops),
            // The worst replan of all runs, not a mean.
            replan_us_max: runs
                .iter()
                .map(|r| r.figures.replan_us_max)
                .fold(0.0, f64::max),
        },
    }
}

/// Minutes and seconds as the thesis tables write them (1:50).
fn minutes(seconds: f64) -> String {
    let total = seconds.round() as u64;
    format!("{}:{:02}", total / 60, total % 60)
}

/// The thesis's table layout (Tables 4.2-4.11): one row per run and an average row.
fn table(name: &str, runs: &[RunReport]) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let _ = writeln!(out, "{name}");
    let _ = writeln!(
        out,
        "{:>4}  {:>23}  {:>16}  {:>22}  {:>15}",
        "#",
        "Supervisor Intervention",
        "Exec. Time (min.)",
        "Deadlocks & Collisions",
        "Tasks Completed"
    );
    for (i, run) in runs.iter().enumerate() {
        let r = &run.figures;
        let _ = writeln!(
            out,
            "{:>4}  {:>23}  {:>16}  {:>22}  {:>14.0}%",
            i + 1,
            r.interventions,
            minutes(r.exec_time_s),
            r.deadlocks + r.collisions,
            r.tasks_completed * 100.0
        );
    }
    let s = summarise(runs).figures;
    let _ = writeln!(
        out,
        "{:>4}  {:>23.1}  {:>16}  {:>22.1}  {:>14.0}%",
        "avg",
        s.interventions,
        minutes(s.exec_time_s),
        s.deadlocks + s.collisions,
        s.tasks_completed * 100.0
    );
    out
}

/// One supervisor condition as a `--record` object: `condition` is 1, 2, 3 (thesis 4.1) or
/// "strict", with the robots and figures that made it fire.
fn trigger_json(map: &Map, trigger: &Trigger) -> serde_json::Value {
    match *trigger {
        Trigger::AheadOfFleet {
            robot,
            distance_m,
            lowest_step,
        } => serde_json::json!({
            "condition": 1, "robot": robot.0, "distance_m": distance_m, "lowest_step": lowest_step.0,
        }),
        Trigger::StepDifference {
            ahead,
            behind,
            difference,
        } => serde_json::json!({
            "condition": 2, "ahead": ahead.0, "behind": behind.0, "difference": difference,
        }),
        Trigger::NodeOccupied { robot, other, node } => serde_json::json!({
            "condition": 3, "robot": robot.0, "other": other.0, "node": map.id(node).0,
        }),
        Trigger::OutOfSync { ahead, behind } => serde_json::json!({
            "condition": "strict", "ahead": ahead.0, "behind": behind.0,
        }),
    }
}

/// Node indices as the map's node ids, for reports.
fn node_ids<'a>(map: &Map, nodes: impl IntoIterator<Item = &'a NodeIdx>) -> Vec<u32> {
    nodes.into_iter().map(|n| map.id(*n).0).collect()
}

fn robot_ids(robots: &[RobotId]) -> Vec<u32> {
    robots.iter().map(|r| r.0).collect()
}

/// A Communication Supervision event (thesis 4.2) as a `--record` object, nodes by id.
fn comm_event_json(map: &Map, event: &CommEvent) -> serde_json::Value {
    let ids = |nodes: &[NodeIdx]| node_ids(map, nodes);
    match event {
        CommEvent::Detected {
            robot,
            fault,
            nodes,
            entry_exit,
        } => serde_json::json!({
            "event": "fault_detected", "robot": robot.0, "fault": fault,
            "nodes": ids(nodes), "entry_exit": ids(entry_exit),
        }),
        CommEvent::Extended {
            robot,
            fault,
            added,
        } => serde_json::json!({
            "event": "fault_extended", "robot": robot.0, "fault": fault, "added": ids(added),
        }),
        CommEvent::Merged {
            robot,
            into,
            from,
            added,
        } => serde_json::json!({
            "event": "fault_merged", "robot": robot.0, "fault": into, "from": from,
            "added": ids(added),
        }),
        CommEvent::Corrected {
            robot,
            fault,
            exit,
            removed,
        } => serde_json::json!({
            "event": "fault_corrected", "robot": robot.0, "fault": fault,
            "exit": map.id(*exit).0, "removed": ids(removed),
        }),
        CommEvent::Removed { fault, by, node } => serde_json::json!({
            "event": "fault_removed", "robot": by.0, "fault": fault, "node": map.id(*node).0,
        }),
        CommEvent::Cleared { fault, by, node } => serde_json::json!({
            "event": "fault_node_cleared", "robot": by.0, "fault": fault, "node": map.id(*node).0,
        }),
        CommEvent::RecoveryPathAdded {
            robot,
            fault,
            added,
        } => serde_json::json!({
            "event": "fault_recovery_path", "robot": robot.0, "fault": fault, "added": ids(added),
        }),
    }
}

/// One `--record` line per central event.
fn event_json(seed: u64, map: &Map, event: &CentralEvent) -> String {
    let cause = |c: &ReplanCause| match c {
        ReplanCause::Initial => serde_json::json!({"kind": "initial"}),
        ReplanCause::Planning(triggers) => serde_json::json!({
            "kind": "planning",
            "conditions": triggers.iter().map(|t| trigger_json(map, t)).collect::<Vec<_>>(),
        }),
        ReplanCause::RobotsLost(robots) => serde_json::json!({
            "kind": "communication", "what": "robots_lost", "robots": robot_ids(robots),
        }),
        ReplanCause::RobotsFound(robots) => serde_json::json!({
            "kind": "communication", "what": "robots_found", "robots": robot_ids(robots),
        }),
        ReplanCause::Recovery(robot) => serde_json::json!({
            "kind": "communication", "what": "recovery", "robots": [robot.0],
        }),
        ReplanCause::LockWindow => serde_json::json!({
            "kind": "communication", "what": "lock_window",
        }),
        ReplanCause::Operator => serde_json::json!({"kind": "operator"}),
    };
    let ids = |nodes: &[NodeIdx]| node_ids(map, nodes);
    let value = match event {
        CentralEvent::Replanned {
            t_s,
            cause: c,
            makespan,
            priority_raises,
            expansions,
        } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "replanned", "cause": cause(c),
            "makespan": makespan, "priority_raises": priority_raises, "expansions": expansions,
        }),
        CentralEvent::ReplanFailed {
            t_s,
            cause: c,
            error,
        } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "replan_failed", "cause": cause(c), "error": error.to_string(),
        }),
        CentralEvent::StepDone { t_s, robot, done } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "step_done", "robot": robot.0, "k": done.k.0,
        }),
        CentralEvent::GoalReached { t_s, robot, node } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "goal_reached", "robot": robot.0, "node": map.id(*node).0,
        }),
        CentralEvent::MissionDone { t_s, robot } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "mission_done", "robot": robot.0,
        }),
        CentralEvent::Communication { t_s, event } => {
            let mut value = comm_event_json(map, event);
            value["seed"] = serde_json::json!(seed);
            value["t_s"] = serde_json::json!(t_s);
            value
        }
        CentralEvent::RecoveryActivated {
            t_s,
            robot,
            from,
            station,
            steps,
        } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "recovery", "robot": robot.0,
            "from": map.id(*from).0, "station_node": map.id(*station).0,
            "path": ids(&steps.iter().map(|s| s.node).collect::<Vec<_>>()),
        }),
        CentralEvent::Locks { t_s, nodes } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "locks", "nodes": ids(nodes),
        }),
        CentralEvent::RecoveryImpossible { t_s, robot } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "recovery_impossible", "robot": robot.0,
        }),
        CentralEvent::RestReassigned {
            t_s,
            robot,
            from,
            to,
        } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "rest_reassigned", "robot": robot.0,
            "from": map.id(*from).0, "to": map.id(*to).0,
        }),
        CentralEvent::FalseLoss {
            t_s,
            robot,
            silent_s,
        } => serde_json::json!({
            "seed": seed, "t_s": t_s, "event": "false_loss", "robot": robot.0,
            "silent_s": silent_s,
        }),
    };
    value.to_string()
}
