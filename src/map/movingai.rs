//! The Moving AI benchmark formats (Sturtevant, "Benchmarks for Grid-Based Pathfinding", 2012),
//! the standard instances of multi-agent path finding: a `.map` grid and a `.scen` list of
//! start and goal cells. This module owns both formats. A grid becomes a shop-floor graph with
//! one node per free cell and links to the four neighbours (`cell_m` apart), keeping the largest
//! connected part (a scenario's cells always lie in one part); a scenario's agents become node
//! pairs of that graph.
//!
//! Node ids are `row * width + column + 1`, so the cell of a node is read back from its id.

use super::graph::{Map, MapBuilder, NodeId, NodeIdx, StationId};
use crate::geometry::Point;
use std::path::{Path, PathBuf};

/// A Moving AI file that could not be used: where, and why.
#[derive(Debug, thiserror::Error)]
#[error("{}{}: {message}", path.display(), if *line > 0 { format!(":{line}") } else { String::new() })]
pub struct MovingAiError {
    pub path: PathBuf,
    /// 1-based; 0 for the file as a whole.
    pub line: u32,
    pub message: String,
}

/// A grid read from a `.map` file, as a graph.
#[derive(Debug)]
pub struct GridMap {
    pub map: Map,
    pub width: u32,
    pub height: u32,
    /// Free cells outside the largest connected part, left out of `map`.
    pub dropped_cells: usize,
}

impl GridMap {
    /// The node on cell (column x, row y), if it is free and in the graph.
    pub fn node_at(&self, x: u32, y: u32) -> Option<NodeIdx> {
        if x >= self.width || y >= self.height {
            return None;
        }
        self.map.index_of(NodeId(y * self.width + x + 1))
    }
}

/// One agent of a scenario: its start and goal cells (column, row) and the optimal length of
/// its path on the octile grid, as the file gives it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScenarioAgent {
    pub start: (u32, u32),
    pub goal: (u32, u32),
    /// 1-based line of the file.
    pub line: u32,
}

/// Whether a Moving AI cell can be driven on: `.` and `G` are ground, `S` swamp (passable);
/// `@`, `O`, `T` and `W` are out of bounds, trees and water.
fn passable(c: u8) -> bool {
    matches!(c, b'.' | b'G' | b'S')
}

/// Parses a `.map` file's text into a 4-connected graph, `cell_m` metres per cell; `path`
/// only labels errors.
pub fn parse_grid(text: &str, path: &Path, cell_m: f64) -> Result<GridMap, MovingAiError> {
    parse_grid_with_stations(text, path, cell_m, &[])
}

/// As `parse_grid`, with station `i + 1` on cell `stations[i]` (column, row): the grids have no
/// stations of their own, and a mission names its robots' goals by station. Each cell must be
/// a free cell of the largest part, and no two the same.
pub fn parse_grid_with_stations(
    text: &str,
    path: &Path,
    cell_m: f64,
    stations: &[(u32, u32)],
) -> Result<GridMap, MovingAiError> {
    let err = |line: usize, message: String| MovingAiError {
        path: path.to_owned(),
        line: u32::try_from(line).unwrap_or(u32::MAX),
        message,
    };
    if !(cell_m.is_finite() && cell_m > 0.0) {
        return Err(err(
            0,
            format!("cell size: expected metres > 0, found {cell_m}"),
        ));
    }
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end()));
    let mut header = |key: &str| -> Result<Option<u32>, MovingAiError> {
        let numeric = key == "height" || key == "width";
        let (n, l) = lines
            .next()
            .ok_or_else(|| err(0, format!("ends before the header line `{key}`")))?;
        let mut words = l.split_whitespace();
        if words.next() != Some(key) {
            return Err(err(
                n,
                format!("expected the header line `{key} ...`, found {l:?}"),
            ));
        }
        match words.next() {
            None => Ok(None),
            Some(_) if !numeric => Ok(None),
            Some(w) => w
                .parse()
                .map(Some)
                .map_err(|_| err(n, format!("`{key}`: expected a whole number, found {w:?}"))),
        }
    };
    header("type")?;
    let height = header("height")?.ok_or_else(|| err(2, "`height` needs a number".into()))?;
    let width = header("width")?.ok_or_else(|| err(3, "`width` needs a number".into()))?;
    header("map")?;
    if width == 0 || height == 0 || u64::from(width) * u64::from(height) > 16_000_000 {
        return Err(err(
            0,
            format!("a {width} x {height} grid: expected 1 to 16 million cells"),
        ));
    }
    let mut free = vec![false; (width * height) as usize];
    let mut rows = 0u32;
    for (n, l) in lines {
        if l.is_empty() && rows == height {
            continue;
        }
        if rows == height {
            return Err(err(
                n,
                format!("more than the {height} rows `height` gives"),
            ));
        }
        if l.len() != width as usize {
            return Err(err(
                n,
                format!("row {rows}: expected {width} cells, found {}", l.len()),
            ));
        }
        for (x, c) in l.bytes().enumerate() {
            free[(rows * width) as usize + x] = passable(c);
        }
        rows += 1;
    }
    if rows != height {
        return Err(err(0, format!("expected {height} rows, found {rows}")));
    }
    let keep = largest_part(&free, width, height);
    let dropped_cells = free.iter().filter(|&&f| f).count() - keep.iter().filter(|&&k| k).count();
    let name = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("movingai");
    let mut builder = MapBuilder::new(name, f64::from(width) * cell_m, f64::from(height) * cell_m);
    let id = |x: u32, y: u32| NodeId(y * width + x + 1);
    let graph_err = |e: super::GraphError| err(0, e.to_string());
    for y in 0..height {
        for x in 0..width {
            if keep[(y * width + x) as usize] {
                let p = Point::new(f64::from(x) * cell_m, f64::from(y) * cell_m);
                builder.node(id(x, y), p).map_err(graph_err)?;
            }
        }
    }
    for y in 0..height {
        for x in 0..width {
            if !keep[(y * width + x) as usize] {
                continue;
            }
            if x + 1 < width && keep[(y * width + x + 1) as usize] {
                builder.link(id(x, y), id(x + 1, y)).map_err(graph_err)?;
            }
            if y + 1 < height && keep[((y + 1) * width + x) as usize] {
                builder.link(id(x, y), id(x, y + 1)).map_err(graph_err)?;
            }
        }
    }
    for (i, &(x, y)) in stations.iter().enumerate() {
        let station = StationId(u32::try_from(i + 1).unwrap_or(u32::MAX));
        if x >= width || y >= height || !keep[(y * width + x) as usize] {
            return Err(err(
                0,
                format!(
                    "station {}: cell ({x}, {y}) is not a free cell of the grid's largest part",
                    station.0
                ),
            ));
        }
        builder.station(station, id(x, y)).map_err(graph_err)?;
    }
    let map = builder.build().map_err(graph_err)?;
    Ok(GridMap {
        map,
        width,
        height,
        dropped_cells,
    })
}

/// The cells of the largest 4-connected part of the free cells (the first found, on a tie).
fn largest_part(free: &[bool], width: u32, height: u32) -> Vec<bool> {
    let mut part = vec![u32::MAX; free.len()];
    let mut best = (0usize, u32::MAX);
    let mut stack = Vec::new();
    let mut label = 0u32;
    for seed in 0..free.len() {
        if !free[seed] || part[seed] != u32::MAX {
            continue;
        }
        let mut size = 0usize;
        part[seed] = label;
        stack.push(seed);
        while let Some(c) = stack.pop() {
            size += 1;
            let (x, y) = (c as u32 % width, c as u32 / width);
            let mut visit = |n: usize| {
                if free[n] && part[n] == u32::MAX {
                    part[n] = label;
                    stack.push(n);
                }
            };
            if x > 0 {
                visit(c - 1);
            }
            if x + 1 < width {
                visit(c + 1);
            }
            if y > 0 {
                visit(c - width as usize);
            }
            if y + 1 < height {
                visit(c + width as usize);
            }
        }
        if size > best.0 {
            best = (size, label);
        }
        label += 1;
    }
    part.iter().map(|&p| p == best.1).collect()
}

/// Parses a `.scen` file's text: `version 1`, then per agent `bucket map width height
/// start_x start_y goal_x goal_y optimal_length`, tab or space separated.
pub fn parse_scenario(text: &str, path: &Path) -> Result<Vec<ScenarioAgent>, MovingAiError> {
    let err = |line: usize, message: String| MovingAiError {
        path: path.to_owned(),
        line: u32::try_from(line).unwrap_or(u32::MAX),
        message,
    };
    let mut agents = Vec::new();
    for (i, l) in text.lines().enumerate() {
        let n = i + 1;
        let l = l.trim();
        if l.is_empty() || (n == 1 && l.starts_with("version")) {
            continue;
        }
        let words: Vec<&str> = l.split_whitespace().collect();
        if words.len() != 9 {
            return Err(err(
                n,
                format!("expected 9 fields (bucket map width height start_x start_y goal_x goal_y length), found {}", words.len()),
            ));
        }
        let field = |j: usize, name: &str| -> Result<u32, MovingAiError> {
            words[j].parse().map_err(|_| {
                err(
                    n,
                    format!("`{name}`: expected a whole number, found {:?}", words[j]),
                )
            })
        };
        agents.push(ScenarioAgent {
            start: (field(4, "start_x")?, field(5, "start_y")?),
            goal: (field(6, "goal_x")?, field(7, "goal_y")?),
            line: u32::try_from(n).unwrap_or(u32::MAX),
        });
    }
    Ok(agents)
}

#[cfg(test)]
mod tests {
    use super::*;

    const GRID: &str = "type octile\nheight 3\nwidth 4\nmap\n..@.\n.T..\n@@@.\n";

    #[test]
    fn a_grid_becomes_its_largest_four_connected_part() {
        let grid = parse_grid(GRID, Path::new("g.map"), 1.0).unwrap();
        // (0,0) (1,0) (0,1) form a part of 3; (3,0) (2,1) (3,1) (3,2) one of 4: kept.
        assert_eq!(grid.map.node_count(), 4);
        assert_eq!(grid.dropped_cells, 3);
        assert!(grid.node_at(0, 0).is_none() && grid.node_at(3, 2).is_some());
        assert_eq!(grid.map.links().len(), 3);
        let n = grid.node_at(2, 1).unwrap();
        assert_eq!(grid.map.position(n), Point::new(2.0, 1.0));
    }

    #[test]
    fn bad_grids_and_scenarios_name_the_line() {
        let short_row = "type octile\nheight 2\nwidth 3\nmap\n...\n..\n";
        let e = parse_grid(short_row, Path::new("g.map"), 1.0).unwrap_err();
        assert_eq!(e.to_string(), "g.map:6: row 1: expected 3 cells, found 2");
        let e = parse_grid("type octile\nwidth 3\n", Path::new("g.map"), 1.0).unwrap_err();
        assert!(e
            .to_string()
            .starts_with("g.map:2: expected the header line `height"));
        let scen = "version 1\n0\tg.map\t4\t3\t3\t0\t3\t2\t2\n0\tg.map\t4\t3\tx\t0\t3\t2\t2\n";
        let e = parse_scenario(scen, Path::new("g.scen")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "g.scen:3: `start_x`: expected a whole number, found \"x\""
        );
        let ok = parse_scenario(&scen[..scen.rfind("0\tg").unwrap()], Path::new("g.scen"));
        let agents = ok.unwrap();
        assert_eq!(agents.len(), 1);
        assert_eq!((agents[0].start, agents[0].goal), ((3, 0), (3, 2)));
    }
}
