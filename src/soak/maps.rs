//! Generated floors for the campaign: besides the shop floor, `agv soak` draws a share of its
//! cases on a map made from the case number, so the supervisors meet layouts the thesis's
//! floor does not have. Three kinds, each on a square lattice of 0.2 m (wider than the shop
//! floor's shortest link, 15.6 cm, so bodies on neighbouring nodes keep the floor's clearance):
//!
//! - `grid`: an open grid with some cells taken out as obstacles (many ways round);
//! - `loop`: a one-lane ring with dead-end bays, sometimes one cross link (few ways round, and
//!   every bay a dead end);
//! - `sidings`: two small rooms joined by a one-lane corridor (the bottleneck) with a passing
//!   siding and dead-end bays along it.
//!
//! Pure: the layout comes from the case number alone; the map is valid by construction
//! (connected, one link per direction, stations numbered 1..N) and `MapBuilder` checks it.

use super::rng::Rng;
use crate::geometry::Point;
use crate::map::{parse_map, write_map, Map, MapBuilder, NodeId, StationId};
use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::path::Path;

/// Mixed into the case number for the map's own stream, so whether a case gets a generated map,
/// and which, leaves the rest of its draw alone.
const MAP_STREAM: u64 = 0x3A90_0000_0000_0000;

/// The lattice's spacing, metres.
pub const SPACING_M: f64 = 0.2;

/// The floor's margin around the outermost nodes, metres.
const MARGIN_M: f64 = 0.15;

/// The kinds of generated floor.
pub const KINDS: [&str; 3] = ["grid", "loop", "sidings"];

/// A generated floor and its file text (what a failing case writes beside its mission).
#[derive(Clone, Debug)]
pub struct GeneratedMap {
    pub kind: &'static str,
    pub map: Map,
    pub xml: String,
}

/// The map case `number` runs on: `None` (the campaign's own map) for about `1 - share` of the
/// numbers, else a generated floor of one of the `KINDS`, each about equally often.
pub fn draw_map(number: u64, salt: u64, share: f64) -> Option<GeneratedMap> {
    let mut rng = Rng(number ^ salt ^ MAP_STREAM);
    if !rng.chance(share) {
        return None;
    }
    let kind = KINDS[rng.below(KINDS.len())];
    let layout = match kind {
        "grid" => grid(&mut rng),
        "loop" => ring(&mut rng),
        _ => sidings(&mut rng),
    };
    let xml = write_map(&layout.build(&format!("{kind} {number}")));
    // The case runs on the map its file gives (positions rounded to the file's micrometres),
    // so `agv run` on the written files replays it exactly.
    let map = parse_map(&xml, Path::new("generated.xml")).expect("a written map reads back");
    Some(GeneratedMap { kind, map, xml })
}

type Cell = (i32, i32);

/// Cells of the lattice, links between 4-neighbours, and the cells that are stations.
#[derive(Default)]
struct Layout {
    cells: BTreeSet<Cell>,
    links: BTreeSet<(Cell, Cell)>,
    stations: Vec<Cell>,
}

impl Layout {
    fn link(&mut self, a: Cell, b: Cell) {
        debug_assert_eq!((a.0 - b.0).abs() + (a.1 - b.1).abs(), 1);
        self.cells.insert(a);
        self.cells.insert(b);
        self.links.insert((a.min(b), a.max(b)));
    }

    fn neighbours(&self, c: Cell) -> impl Iterator<Item = Cell> + '_ {
        self.links.iter().filter_map(move |&(a, b)| {
            if a == c {
                Some(b)
            } else if b == c {
                Some(a)
            } else {
                None
            }
        })
    }

    /// Whether every cell reaches every other over the links.
    fn connected(&self) -> bool {
        let Some(&first) = self.cells.iter().next() else {
            return true;
        };
        let mut seen = BTreeSet::from([first]);
        let mut queue = VecDeque::from([first]);
        while let Some(c) = queue.pop_front() {
            for n in self.neighbours(c) {
                if seen.insert(n) {
                    queue.push_back(n);
                }
            }
        }
        seen.len() == self.cells.len()
    }

    /// Takes `cell` out with its links, unless that disconnects the rest or it is a station.
    fn try_remove(&mut self, cell: Cell) -> bool {
        if self.stations.contains(&cell) {
            return false;
        }
        let links = self.links.clone();
        self.cells.remove(&cell);
        self.links.retain(|&(a, b)| a != cell && b != cell);
        if self.connected() && !self.cells.is_empty() {
            return true;
        }
        self.cells.insert(cell);
        self.links = links;
        false
    }

    /// The map: node ids in cell order (row by row), stations numbered in the order drawn.
    fn build(&self, name: &str) -> Map {
        let min_x = self.cells.iter().map(|c| c.0).min().unwrap_or(0);
        let min_y = self.cells.iter().map(|c| c.1).min().unwrap_or(0);
        let max_x = self.cells.iter().map(|c| c.0).max().unwrap_or(0);
        let max_y = self.cells.iter().map(|c| c.1).max().unwrap_or(0);
        let at = |c: Cell| {
            Point::new(
                MARGIN_M + f64::from(c.0 - min_x) * SPACING_M,
                MARGIN_M + f64::from(c.1 - min_y) * SPACING_M,
            )
        };
        let width_m = 2.0 * MARGIN_M + f64::from(max_x - min_x) * SPACING_M;
        let height_m = 2.0 * MARGIN_M + f64::from(max_y - min_y) * SPACING_M;
        let mut builder = MapBuilder::new(name, width_m, height_m);
        let mut row_major: Vec<Cell> = self.cells.iter().copied().collect();
        row_major.sort_by_key(|&(x, y)| (y, x));
        let ids: BTreeMap<Cell, NodeId> = row_major
            .iter()
            .enumerate()
            .map(|(i, &c)| (c, NodeId(i as u32 + 1)))
            .collect();
        // Every call below is valid by construction: distinct cells, 4-neighbour links (one per
        // direction), distinct station cells, a connected layout.
        for &c in &row_major {
            builder
                .node(ids[&c], at(c))
                .expect("distinct cells are distinct nodes");
        }
        for &(a, b) in &self.links {
            builder
                .link(ids[&a], ids[&b])
                .expect("a 4-neighbour link is valid");
        }
        for (i, c) in self.stations.iter().enumerate() {
            builder
                .station(StationId(i as u32 + 1), ids[c])
                .expect("stations are on distinct cells");
        }
        builder.build().expect("a generated layout is a valid map")
    }
}

/// `count` distinct cells of `from`, drawn.
fn draw_cells(rng: &mut Rng, from: &BTreeSet<Cell>, count: usize) -> Vec<Cell> {
    let mut all: Vec<Cell> = from.iter().copied().collect();
    rng.shuffle(&mut all);
    all.truncate(count);
    all
}

/// An open grid of 4-7 x 3-5 cells, 8-12 stations on it, and up to a sixth of the other cells
/// taken out where that leaves the rest connected.
fn grid(rng: &mut Rng) -> Layout {
    let cols = 4 + rng.below(4) as i32;
    let rows = 3 + rng.below(3) as i32;
    let mut layout = Layout::default();
    for y in 0..rows {
        for x in 0..cols {
            if x + 1 < cols {
                layout.link((x, y), (x + 1, y));
            }
            if y + 1 < rows {
                layout.link((x, y), (x, y + 1));
            }
        }
    }
    let stations = (8 + rng.below(5)).min(layout.cells.len());
    layout.stations = draw_cells(rng, &layout.cells, stations);
    let obstacles = rng.below(layout.cells.len() / 6 + 1);
    let candidates = draw_cells(rng, &layout.cells, layout.cells.len());
    let mut removed = 0;
    for cell in candidates {
        if removed == obstacles {
            break;
        }
        if layout.try_remove(cell) {
            removed += 1;
        }
    }
    layout
}

/// A one-lane ring round a 5-8 x 3-5 rectangle, sometimes a cross link along its middle row,
/// and 6-9 dead-end bays outside it; the bays and one or two ring cells are the stations.
fn ring(rng: &mut Rng) -> Layout {
    let cols = 5 + rng.below(4) as i32;
    let rows = 3 + rng.below(3) as i32;
    let mut layout = Layout::default();
    let (right, bottom) = (cols - 1, rows - 1);
    for x in 0..right {
        layout.link((x, 0), (x + 1, 0));
        layout.link((x, bottom), (x + 1, bottom));
    }
    for y in 0..bottom {
        layout.link((0, y), (0, y + 1));
        layout.link((right, y), (right, y + 1));
    }
    if rows >= 3 && rng.chance(0.5) {
        let middle = rows / 2;
        for x in 0..right {
            layout.link((x, middle), (x + 1, middle));
        }
    }
    // Bays stick out of the ring's sides (not its corners), one cell each.
    let mut sides: Vec<(Cell, Cell)> = Vec::new();
    for x in 1..right {
        sides.push(((x, 0), (x, -1)));
        sides.push(((x, bottom), (x, bottom + 1)));
    }
    for y in 1..bottom {
        sides.push(((0, y), (-1, y)));
        sides.push(((right, y), (right + 1, y)));
    }
    rng.shuffle(&mut sides);
    let bays = (6 + rng.below(4)).min(sides.len());
    for &(on, bay) in &sides[..bays] {
        layout.link(on, bay);
        layout.stations.push(bay);
    }
    let ring_cells: BTreeSet<Cell> = layout
        .cells
        .iter()
        .copied()
        .filter(|c| !layout.stations.contains(c))
        .collect();
    let count = 1 + rng.below(2);
    let extra = draw_cells(rng, &ring_cells, count);
    layout.stations.extend(extra);
    layout
}

/// Two rooms of 2 x 3 cells joined by a one-lane corridor of 3-5 cells along their middle row;
/// a passing siding of 2-3 cells below the corridor, joined to it at both ends, and dead-end
/// bays above it. Stations: the bays and three cells of each room.
fn sidings(rng: &mut Rng) -> Layout {
    let corridor = 3 + rng.below(3) as i32;
    let mut layout = Layout::default();
    let room = |layout: &mut Layout, x0: i32| {
        for y in 0..3 {
            layout.link((x0, y), (x0 + 1, y));
            if y < 2 {
                layout.link((x0, y), (x0, y + 1));
                layout.link((x0 + 1, y), (x0 + 1, y + 1));
            }
        }
    };
    let right_room = 2 + corridor;
    room(&mut layout, 0);
    room(&mut layout, right_room);
    // The corridor, on the rooms' middle row (y = 1), from the left room to the right one.
    for x in 1..right_room {
        layout.link((x, 1), (x + 1, 1));
    }
    // The siding below the corridor (y = 2), joined at both of its ends.
    let length = (2 + rng.below(2) as i32).min(corridor);
    let start = 2 + rng.below((corridor - length + 1) as usize) as i32;
    for x in start..start + length - 1 {
        layout.link((x, 2), (x + 1, 2));
    }
    layout.link((start, 1), (start, 2));
    layout.link((start + length - 1, 1), (start + length - 1, 2));
    // Bays above the corridor (y = 0), each a dead end.
    let mut bay_cols: Vec<i32> = (2..right_room).collect();
    rng.shuffle(&mut bay_cols);
    let bays = 1 + rng.below(bay_cols.len());
    for &x in &bay_cols[..bays] {
        layout.link((x, 1), (x, 0));
        layout.stations.push((x, 0));
    }
    for x0 in [0, right_room] {
        let cells: BTreeSet<Cell> = (0..3).flat_map(|y| [(x0, y), (x0 + 1, y)]).collect();
        let drawn = draw_cells(rng, &cells, 3);
        layout.stations.extend(drawn);
    }
    layout
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every kind comes up, each map is valid (the builder checks it) with enough stations for
    /// two robots, the same number gives the same map, and the share is kept.
    #[test]
    fn generated_maps_are_valid_repeatable_and_of_every_kind() {
        let mut kinds = BTreeMap::new();
        let mut generated = 0;
        for number in 1..=400 {
            let Some(drawn) = draw_map(number, 7, 0.5) else {
                continue;
            };
            generated += 1;
            *kinds.entry(drawn.kind).or_insert(0) += 1;
            assert!(drawn.map.stations().len() >= 3, "{}", drawn.xml);
            let again = draw_map(number, 7, 0.5).expect("the same number, the same draw");
            assert_eq!(again.xml, drawn.xml);
            // The case's map is its file's: written again, the same text.
            assert_eq!(write_map(&drawn.map), drawn.xml);
        }
        assert!((160..=240).contains(&generated), "{generated} of 400");
        assert_eq!(kinds.len(), KINDS.len(), "{kinds:?}");
        assert!(draw_map(5, 7, 0.0).is_none());
    }

    /// The sidings floor has its bottleneck: the corridor's cells between the rooms have two
    /// links (or three, at a bay or the siding's ends), and the siding's ends join it.
    #[test]
    fn a_sidings_floor_has_a_one_lane_corridor_between_two_rooms() {
        let layout = sidings(&mut Rng(11));
        let corridor_x = 2..layout.cells.iter().map(|c| c.0).max().unwrap() - 1;
        for x in corridor_x {
            let degree = layout.neighbours((x, 1)).count();
            assert!((2..=4).contains(&degree), "cell ({x}, 1): {degree} links");
        }
        assert!(layout.connected());
        let dead_ends = layout
            .stations
            .iter()
            .filter(|&&c| layout.neighbours(c).count() == 1)
            .count();
        assert!(dead_ends >= 1);
    }

    #[test]
    fn taking_out_a_cell_never_disconnects_a_grid() {
        for seed in 0..50 {
            let layout = grid(&mut Rng(seed));
            assert!(layout.connected(), "seed {seed}");
            for s in &layout.stations {
                assert!(
                    layout.cells.contains(s),
                    "seed {seed}: station {s:?} taken out"
                );
            }
        }
    }
}
