//! `agv plan`: one TEA* plan of a mission (or the complete fallback's), as a step table or as
//! JSON.

use super::Format;
use crate::central::command_list;
use crate::map::Map;
use crate::mission::load_mission;
use crate::plan::{FleetPlan, PlanRequest, Planner, RobotPlan};
use crate::proto::command::CommandPacket;
use anyhow::{Context, Result};
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// The JSON layout other tools read: `{"makespan", "planning_us", "planner", "robots": [...]}`.
#[derive(Serialize)]
struct PlanReport {
    makespan: u32,
    planning_us: u64,
    /// `"tea*"`, or `"complete"` when the complete fallback planned it.
    planner: &'static str,
    robots: Vec<RobotReport>,
}

#[derive(Serialize)]
struct RobotReport {
    id: u32,
    priority: u32,
    steps: Vec<StepReport>,
}

#[derive(Serialize)]
struct StepReport {
    k: u32,
    node: u32,
    x: f64,
    y: f64,
    heading: u8,
    action: &'static str,
}

pub fn run(
    mission_path: &Path,
    map_override: Option<&Path>,
    format: Format,
    overrides: &super::PlannerArgs,
) -> Result<()> {
    let (mut mission, map) = load_mission(mission_path, map_override)?;
    let config = &mut mission.planner;
    if let Some(weight) = overrides.weight {
        if !(1.0..=10.0).contains(&weight) {
            anyhow::bail!("--weight: expected a number from 1 to 10, found {weight}");
        }
        config.heuristic_weight = Some(weight);
    }
    if let Some(robustness) = overrides.robustness {
        config.one_step_robust = robustness == 1;
    }
    if let Some(expansions) = overrides.search_budget {
        config.search_expansions = Some(expansions);
    }
    if let Some(expansions) = overrides.plan_budget {
        config.plan_expansions = Some(expansions);
    }
    if let Some(robots) = overrides.dense_fleet {
        config.dense_fleet_robots = Some(robots);
    }
    let request = PlanRequest::from_mission(&mission, &map);
    let mut planner = Planner::new(&map);
    planner.set_budget(crate::plan::Budget::of_mission(&mission.planner));
    let started = Instant::now();
    let plan = planner
        .plan(&request)
        .with_context(|| format!("{}: no plan", mission_path.display()))?;
    let planning_us = started.elapsed().as_micros() as u64;
    match format {
        Format::Json => {
            let report = PlanReport {
                makespan: plan.makespan.0,
                planning_us,
                planner: if plan.fallback { "complete" } else { "tea*" },
                robots: plan.robots.iter().map(|r| robot_report(&map, r)).collect(),
            };
            super::emit(&format!("{}\n", serde_json::to_string_pretty(&report)?))?;
        }
        Format::Text => super::emit(&text_report(&mission.name, &map, &plan, planning_us))?,
    }
    Ok(())
}

fn robot_report(map: &Map, robot: &RobotPlan) -> RobotReport {
    let steps = robot
        .steps
        .iter()
        .map(|s| {
            let p = map.position(s.node);
            StepReport {
                k: s.k.0,
                node: map.id(s.node).0,
                x: p.x_m,
                y: p.y_m,
                heading: s.heading.compass(),
                action: s.action.name(),
            }
        })
        .collect();
    RobotReport {
        id: robot.id.0,
        priority: robot.priority,
        steps,
    }
}

/// The command list of a fresh plan: every step after k = 0 (thesis Fig. 3.10).
pub fn command_packet(map: &Map, robot: &RobotPlan) -> CommandPacket {
    let after_start = robot.steps.get(1..).unwrap_or(&[]);
    let list = command_list(map, after_start, after_start.is_empty());
    CommandPacket::from_list(robot.id.0, robot.priority, &list)
}

fn text_report(name: &str, map: &Map, plan: &FleetPlan, planning_us: u64) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{name} on map `{}` ({} nodes): {} robots, makespan {} steps, planned in {} us{}",
        map.name,
        map.node_count(),
        plan.robots.len(),
        plan.makespan,
        planning_us,
        if plan.fallback {
            ", by the complete fallback (TEA* found no plan)".to_string()
        } else if plan.priority_raises > 0 {
            format!(", {} priority raises", plan.priority_raises)
        } else {
            String::new()
        }
    );
    for robot in &plan.robots {
        let _ = writeln!(
            out,
            "\nRobot {} (priority {}), {} steps",
            robot.id.0,
            robot.priority,
            robot.steps.len() - 1
        );
        let _ = writeln!(
            out,
            "{:>4} {:>5} {:>6} {:>6} {:>9}  action",
            "k", "node", "x", "y", "heading"
        );
        for s in &robot.steps {
            let p = map.position(s.node);
            let station = map
                .station_at(s.node)
                .map(|st| format!("  (S{st})"))
                .unwrap_or_default();
            let _ = writeln!(
                out,
                "{:>4} {:>5} {:>6.3} {:>6.3} {:>9}  {}{}",
                s.k.0,
                format!("n{}", map.id(s.node).0),
                p.x_m,
                p.y_m,
                // In degrees, as missions give headings; the packet's compass D after it.
                format!(
                    "{:.0}° D{}",
                    s.heading.to_degrees().rem_euclid(360.0),
                    s.heading.compass()
                ),
                s.action.name(),
                station
            );
        }
        let _ = writeln!(out, "packet: {}", command_packet(map, robot));
    }
    out
}
