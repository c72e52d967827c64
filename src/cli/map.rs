//! `agv map ...`: decomposition and validation of map files.

use crate::map::{decompose as split_links, read_map, write_map};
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

pub fn import(input: &Path, output: &Path, cell_m: f64) -> Result<()> {
    let text =
        std::fs::read_to_string(input).with_context(|| format!("reading {}", input.display()))?;
    let grid = crate::map::movingai::parse_grid(&text, input, cell_m)?;
    std::fs::write(output, write_map(&grid.map))
        .with_context(|| format!("writing {}", output.display()))?;
    super::emit(&format!(
        "{}: {} x {} cells -> {}: {} nodes, {} links ({} free cells outside the largest part left out)\n",
        input.display(),
        grid.width,
        grid.height,
        output.display(),
        grid.map.node_count(),
        grid.map.links().len(),
        grid.dropped_cells
    ))?;
    Ok(())
}
