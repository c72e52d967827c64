//! `agv map ...`: decomposition and validation of map files.

use crate::map::{decompose as split_links, movingai, read_map, write_map};
use anyhow::{bail, Context, Result};
use std::path::Path;

pub fn decompose(input: &Path, output: &Path, link_m: f64) -> Result<()> {
    if !(link_m.is_finite() && link_m > 0.0) {
        bail!("--link: expected a length in metres > 0, found {link_m}");
    }
    let map = read_map(input)?;
    let out =
        split_links(&map, link_m).with_context(|| format!("decomposing {}", input.display()))?;
    std::fs::write(output, write_map(&out))
        .with_context(|| format!("writing {}", output.display()))?;
    super::emit(&format!(
        "{}: {} nodes, {} links -> {}: {} nodes, {} links\n",
        input.display(),
        map.node_count(),
        map.links().len(),
        output.display(),
        out.node_count(),
        out.links().len()
    ))?;
    Ok(())
}

pub fn check(input: &Path) -> Result<()> {
    let map = read_map(input)?;
    let shortest = map.links().iter().map(|l| l.length_m).reduce(f64::min);
    let longest = map.links().iter().map(|l| l.length_m).reduce(f64::max);
    let lengths = match (shortest, longest) {
        (Some(s), Some(l)) => format!("{s:.3}-{l:.3} m"),
        _ => "none".to_owned(),
    };
    let dead_ends = (0..map.node_count())
        .filter(|&i| map.degree(crate::map::NodeIdx(i as u32)) == 1)
        .count();
    super::emit(&format!(
        "{}: map `{}`, {} x {} m, {} nodes, {} links ({}), {} stations, {} dead ends\n",
        input.display(),
        map.name,
        map.width_m,
        map.height_m,
        map.node_count(),
        map.links().len(),
        lengths,
        map.stations().len(),
        dead_ends
    ))?;
    Ok(())
}

/// What `agv map import --scen` adds: stations on a scenario's goal cells, and a mission.
pub struct ScenarioOut<'a> {
    pub scen: &'a Path,
    /// The first this many agents get a robot (all of them by default).
    pub robots: Option<usize>,
    /// The first this many agents get a station (`robots` by default, no fewer).
    pub stations: Option<usize>,
    pub mission: Option<&'a Path>,
    /// A lifelong mission's shift, simulated seconds.
    pub lifelong_s: Option<f64>,
}

pub fn import(
    input: &Path,
    output: &Path,
    cell_m: f64,
    scenario: Option<ScenarioOut<'_>>,
) -> Result<()> {
    let text =
        std::fs::read_to_string(input).with_context(|| format!("reading {}", input.display()))?;
    let (agents, goals) = match &scenario {
        Some(s) => {
            let text = std::fs::read_to_string(s.scen)
                .with_context(|| format!("reading {}", s.scen.display()))?;
            let agents = movingai::parse_scenario(&text, s.scen)?;
            let k = s.robots.unwrap_or(agents.len());
            if k == 0 || k > agents.len() {
                bail!(
                    "--robots: expected 1 to the scenario's {} agents, found {k}",
                    agents.len()
                );
            }
            let stations = s.stations.unwrap_or(k);
            if stations < k || stations > agents.len() {
                bail!(
                    "--stations: expected --robots ({k}) to the scenario's {} agents, found {stations}",
                    agents.len()
                );
            }
            if let Some(shift_s) = s.lifelong_s {
                if !(shift_s.is_finite() && shift_s > 0.0) {
                    bail!("--lifelong-s: expected simulated seconds > 0, found {shift_s}");
                }
                if stations <= k {
                    bail!("--stations: a lifelong mission needs more stations than its {k} robots, found {stations}");
                }
            }
            let goals = agents[..stations].iter().map(|a| a.goal).collect();
            (agents[..k].to_vec(), goals)
        }
        None => (Vec::new(), Vec::new()),
    };
    let grid = movingai::parse_grid_with_stations(&text, input, cell_m, &goals)?;
    std::fs::write(output, write_map(&grid.map))
        .with_context(|| format!("writing {}", output.display()))?;
    super::emit(&format!(
        "{}: {} x {} cells -> {}: {} nodes, {} links, {} stations ({} free cells outside the largest part left out)\n",
        input.display(),
        grid.width,
        grid.height,
        output.display(),
        grid.map.node_count(),
        grid.map.links().len(),
        grid.map.stations().len(),
        grid.dropped_cells
    ))?;
    if let Some(ScenarioOut {
        scen,
        mission: Some(mission),
        lifelong_s,
        ..
    }) = scenario
    {
        let mut text = scenario_mission(&grid, &agents, scen, output, mission, cell_m)?;
        if let Some(shift_s) = lifelong_s {
            text.push_str(&format!(
                "\n# Lifelong: once at its station, each robot is given the next task of its seeded\n\
                 # stream, a station of the {} on the scenario's first goal cells.\n\
                 [lifelong]\nduration_s = {shift_s:?}\nseed = 1\n",
                grid.map.stations().len()
            ));
        }
        std::fs::write(mission, text).with_context(|| format!("writing {}", mission.display()))?;
        super::emit(&format!(
            "{}: {} robots from {}\n",
            mission.display(),
            agents.len(),
            scen.display()
        ))?;
    }
    Ok(())
}

/// The mission of a scenario's agents: robot i from agent i's start cell, heading 0, resting
/// at station i on its goal cell (the benchmark's one-shot instance, run on the fleet).
fn scenario_mission(
    grid: &movingai::GridMap,
    agents: &[movingai::ScenarioAgent],
    scen: &Path,
    map_path: &Path,
    mission_path: &Path,
    cell_m: f64,
) -> Result<String> {
    // The map as the mission file names it: beside it by file name, else by full path.
    let folder = |p: &Path| p.parent().map(Path::to_path_buf).unwrap_or_default();
    let map_name = if folder(map_path) == folder(mission_path) {
        map_path.file_name().map(std::path::PathBuf::from)
    } else {
        std::fs::canonicalize(map_path).ok()
    }
    .with_context(|| format!("naming {} in the mission", map_path.display()))?;
    let mut text = format!(
        "# {} robots of the Moving AI scenario {}, written by `agv map import --scen`.\n\
         # Robot i starts on agent i's start cell at heading 0 and rests at station i, its goal.\n\
         name = \"{}, {} robots\"\n\
         map = {}\n\n\
         [supervisor]\n\
         mode = \"critical\"\n\
         # One link: robots on long aisles drift apart by more than a few centimetres all the\n\
         # time, and each drift would replan the whole fleet.\n\
         distance_threshold_m = {cell_m}\n\
         max_step_difference = 8\n",
        agents.len(),
        scen.file_name().map_or_else(
            || scen.display().to_string(),
            |n| n.to_string_lossy().into_owned()
        ),
        scen.file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("scenario"),
        agents.len(),
        toml_string(&map_name.to_string_lossy()),
    );
    for (i, agent) in agents.iter().enumerate() {
        let start = grid
            .node_at(agent.start.0, agent.start.1)
            .with_context(|| {
                format!(
                    "{}:{}: the start cell ({}, {}) is not a free cell of the map's largest part",
                    scen.display(),
                    agent.line,
                    agent.start.0,
                    agent.start.1
                )
            })?;
        text.push_str(&format!(
            "\n[[robots]]\nid = {}\nstart_node = {}\nheading_deg = 0\nrest = {}\n",
            i + 1,
            grid.map.id(start).0,
            i + 1
        ));
    }
    Ok(text)
}

/// A TOML basic string.
fn toml_string(s: &str) -> String {
    toml::Value::String(s.to_owned()).to_string()
}
