//! `agv bench mapf`: the planner on the standard Moving AI instances, so that its figures can be
//! set beside published multi-agent path finding planners. Per scenario and fleet size k it
//! plans the scenario's first k agents (heading 0, resting at their goals), checks the plan with
//! `plan::verify` (the rules every plan the central sends must keep), and prints the planning
//! time (heuristic tables and search apart), the sum of costs and the makespan against their
//! lower bounds (each agent alone on the floor).

use crate::geometry::Heading;
use crate::map::movingai::{parse_grid, parse_scenario, GridMap, ScenarioAgent};
use crate::mission::RobotId;
use crate::plan::{verify, Budget, PlanRequest, Planner, RobotRequest};
use anyhow::{bail, Context, Result};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What `agv bench mapf` was asked.
pub struct MapfArgs<'a> {
    pub map: &'a Path,
    pub scenarios: &'a [PathBuf],
    pub robots: &'a [usize],
    pub rotations: bool,
    pub heuristic_weight: f64,
    pub one_step_robust: bool,
    pub budget: Budget,
}

/// One planned instance.
struct Outcome {
    solved: bool,
    heuristic_ms: f64,
    search_ms: f64,
    sum_of_costs: u64,
    sum_bound: u64,
    makespan: u32,
    makespan_bound: u32,
    fallback: bool,
    note: String,
}

pub fn mapf(args: &MapfArgs) -> Result<()> {
    let text = std::fs::read_to_string(args.map)
        .with_context(|| format!("reading {}", args.map.display()))?;
    let grid = parse_grid(&text, args.map, 1.0)?;
    if args.scenarios.is_empty() {
        bail!("--scen: give at least one scenario file");
    }
    let mut out = format!(
        "{}: {} nodes ({} free cells outside the largest part left out); headings {}, weight {}, {}-robust\n",
        args.map.display(),
        grid.map.node_count(),
        grid.dropped_cells,
        if args.rotations { "on" } else { "off" },
        args.heuristic_weight,
        u8::from(args.one_step_robust),
    );
    let _ = writeln!(
        out,
        "{:<36} {:>6} {:>7} {:>12} {:>10} {:>10} {:>7} {:>9}  note",
        "scenario", "robots", "solved", "heuristic_ms", "search_ms", "soc/lb", "mk/lb", "planner"
    );
    super::emit(&out)?;
    let mut per_k: Vec<(usize, Vec<Outcome>)> =
        args.robots.iter().map(|&k| (k, Vec::new())).collect();
    for scen in args.scenarios {
        let text =
            std::fs::read_to_string(scen).with_context(|| format!("reading {}", scen.display()))?;
        let agents = parse_scenario(&text, scen)?;
        let name = scen.file_name().map_or_else(
            || scen.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        for (k, outcomes) in &mut per_k {
            if *k > agents.len() {
                bail!(
                    "{}: {} agents, fewer than the {k} asked for",
                    scen.display(),
                    agents.len()
                );
            }
            let request = request_of(&grid, &agents[..*k], args, scen)?;
            let o = plan_instance(&grid, &request, args);
            super::emit(&format!(
                "{:<36} {:>6} {:>7} {:>12.2} {:>10.2} {:>10} {:>7} {:>9}  {}\n",
                name,
                k,
                if o.solved { "yes" } else { "no" },
                o.heuristic_ms,
                o.search_ms,
                ratio(o.sum_of_costs, o.sum_bound, o.solved),
                ratio(u64::from(o.makespan), u64::from(o.makespan_bound), o.solved),
                if o.fallback { "complete" } else { "tea*" },
                o.note
            ))?;
            outcomes.push(o);
        }
    }
    let mut summary =
        String::from("\nmedians per fleet size (solved instances for soc/lb and mk/lb)\n");
    let _ = writeln!(
        summary,
        "{:>6} {:>7} {:>12} {:>10} {:>10} {:>10} {:>7}",
        "robots", "solved", "heuristic_ms", "search_ms", "total_ms", "soc/lb", "mk/lb"
    );
    for (k, outcomes) in &per_k {
        let solved: Vec<&Outcome> = outcomes.iter().filter(|o| o.solved).collect();
        let ms = |f: &dyn Fn(&Outcome) -> f64| median(outcomes.iter().map(f).collect());
        let soc = median(
            solved
                .iter()
                .map(|o| o.sum_of_costs as f64 / o.sum_bound.max(1) as f64)
                .collect(),
        );
        let mk = median(
            solved
                .iter()
                .map(|o| f64::from(o.makespan) / f64::from(o.makespan_bound.max(1)))
                .collect(),
        );
        let _ = writeln!(
            summary,
            "{:>6} {:>7} {:>12.2} {:>10.2} {:>10.2} {:>10.3} {:>7.3}",
            k,
            format!("{}/{}", solved.len(), outcomes.len()),
            ms(&|o| o.heuristic_ms),
            ms(&|o| o.search_ms),
            ms(&|o| o.heuristic_ms + o.search_ms),
            soc,
            mk
        );
    }
    super::emit(&summary)?;
    Ok(())
}

/// The planner's request for a scenario's agents: heading 0, each resting at its goal, priority
/// in file order.
fn request_of(
    grid: &GridMap,
    agents: &[ScenarioAgent],
    args: &MapfArgs,
    scen: &Path,
) -> Result<PlanRequest> {
    let node = |cell: (u32, u32), line: u32, what: &str| {
        grid.node_at(cell.0, cell.1).with_context(|| {
            format!(
                "{}:{line}: the {what} cell ({}, {}) is not a free cell of the map's largest part",
                scen.display(),
                cell.0,
                cell.1
            )
        })
    };
    let mut robots = Vec::with_capacity(agents.len());
    for (i, a) in agents.iter().enumerate() {
        robots.push(RobotRequest {
            id: RobotId(i as u32 + 1),
            node: node(a.start, a.line, "start")?,
            heading: Heading::wrapping(0),
            goals: vec![node(a.goal, a.line, "goal")?],
            priority: i as u32 + 1,
            ignore_faults: false,
        });
    }
    let mut request = PlanRequest::without_faults(robots, 0.0);
    request.rotations = args.rotations;
    request.heuristic_weight = args.heuristic_weight;
    request.one_step_robust = args.one_step_robust;
    Ok(request)
}

/// Plans one instance on a fresh planner, so that no table is cached from the one before.
fn plan_instance(grid: &GridMap, request: &PlanRequest, args: &MapfArgs) -> Outcome {
    // The lower bounds come from a planner of their own, untimed: a dense fleet's plan does
    // not use TEA*'s tables, and timing them would charge it for work it does not do.
    let mut bounds_planner = Planner::new(&grid.map);
    let bounds: Vec<Option<u32>> = request
        .robots
        .iter()
        .map(|r| bounds_planner.lower_bound(r, args.rotations))
        .collect();
    let sum_bound = bounds.iter().map(|b| u64::from(b.unwrap_or(0))).sum();
    let makespan_bound = bounds.iter().map(|b| b.unwrap_or(0)).max().unwrap_or(0);
    drop(bounds_planner);
    let started = Instant::now();
    let mut planner = Planner::new(&grid.map);
    planner.set_budget(args.budget);
    planner.prepare(request);
    let heuristic_ms = started.elapsed().as_secs_f64() * 1e3;
    let started = Instant::now();
    let result = planner.plan(request);
    let search_ms = started.elapsed().as_secs_f64() * 1e3;
    let mut outcome = Outcome {
        solved: false,
        heuristic_ms,
        search_ms,
        sum_of_costs: 0,
        sum_bound,
        makespan: 0,
        makespan_bound,
        fallback: false,
        note: String::new(),
    };
    match result {
        Err(e) => outcome.note = e.to_string(),
        Ok(plan) => {
            outcome.fallback = plan.fallback;
            outcome.makespan = plan.makespan.0;
            outcome.sum_of_costs = plan
                .robots
                .iter()
                .map(|r| r.steps.len().saturating_sub(1) as u64)
                .sum();
            match verify(&grid.map, request, &plan) {
                Ok(()) => outcome.solved = true,
                Err(breach) => outcome.note = format!("refused: {breach}"),
            }
        }
    }
    outcome
}

fn ratio(value: u64, bound: u64, solved: bool) -> String {
    if solved && bound > 0 {
        format!("{:.3}", value as f64 / bound as f64)
    } else {
        "-".into()
    }
}

fn median(mut values: Vec<f64>) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let mid = values.len() / 2;
    if values.len() % 2 == 1 {
        values[mid]
    } else {
        (values[mid - 1] + values[mid]) / 2.0
    }
}
