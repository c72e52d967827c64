//! The shop floor drawn into a terminal buffer: links as lines, every node coloured by its
//! Communication Supervision state (thesis Figs. 4.5-4.10), locked nodes as squares, the
//! simulated fault zones outlined, each robot's plan ahead in its colour, each robot as its
//! number and a heading arrow. Cells are written directly (no canvas), so a node is always one
//! cell with one style and tests can look it up.

use super::Palette;
use crate::geometry::{Point, Pose};
use crate::map::{Map, NodeIdx};
use crate::mission::RobotId;
use crate::supervise::communication::NodeState;
use ratatui::buffer::Buffer;
use ratatui::layout::{Position, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::widgets::Widget;
use std::collections::BTreeSet;

pub const LOCKED_GLYPH: &str = "■";

/// Each node state's glyph: the colour says it (thesis Figs. 4.5-4.10), and the shape says it
/// again on a monochrome terminal and in text captures.
pub fn node_glyph(state: NodeState) -> &'static str {
    match state {
        NodeState::Unfaulted => "●",
        NodeState::Faulted => "✕",
        NodeState::EntryExit => "◆",
        NodeState::Frontier => "◇",
        NodeState::NotMapped => "○",
    }
}
pub const ZONE_GLYPH: &str = "░";

/// A robot's plan to draw, and how: bright (now, or after a replan) or dim (before it).
pub struct PathLayer<'a> {
    pub colour: Color,
    pub nodes: &'a [NodeIdx],
    pub dim: bool,
}

pub struct ZoneLayer<'a> {
    pub nodes: &'a [NodeIdx],
    pub active: bool,
}

pub struct RobotMark {
    pub id: RobotId,
    /// Where it is drawn: for a lost robot, where the central last saw it.
    pub pose: Pose,
    pub colour: Color,
    /// Lost: drawn with `?` for its heading, at its last known pose.
    pub lost: bool,
    /// A lost robot's true pose, the simulator's ground truth the central does not have.
    pub ghost: Option<Pose>,
}

/// A lost robot's true pose (simulator ground truth).
pub const GHOST_GLYPH: &str = "◌";

/// Old plans in the replan history: dotted, so they read apart from the new without colour.
pub const OLD_PLAN_GLYPH: &str = "┄";

/// Everything the map pane shows.
pub struct MapView<'a> {
    pub map: &'a Map,
    pub palette: Palette,
    pub node_states: &'a [NodeState],
    pub locked: &'a [NodeIdx],
    pub zones: Vec<ZoneLayer<'a>>,
    pub paths: Vec<PathLayer<'a>>,
    pub robots: Vec<RobotMark>,
    pub show_ids: bool,
    pub cursor: Option<NodeIdx>,
    pub selection: Option<&'a BTreeSet<NodeIdx>>,
    /// Zoom level (0: the whole map) and the centre shown.
    pub zoom: u8,
    pub centre: Point,
}

/// Map metres to cells of a pane, keeping room on the right for labels; the whole map, or
/// zoomed in about a centre (each zoom level halves the span shown).
#[derive(Clone, Copy, Debug)]
pub struct Projection {
    area: Rect,
    min: Point,
    span_x_m: f64,
    span_y_m: f64,
    cols: u16,
    rows: u16,
}

impl Projection {
    /// The whole map.
    pub fn new(map: &Map, area: Rect, label_room: u16) -> Self {
        let (min, max) = map.bounds();
        Self {
            area,
            min,
            span_x_m: (max.x_m - min.x_m).max(1e-9),
            span_y_m: (max.y_m - min.y_m).max(1e-9),
            cols: area.width.saturating_sub(label_room).max(1),
            rows: area.height.max(1),
        }
    }

    /// Zoomed in `zoom` levels about `centre` (0: the whole map, whatever the centre).
    pub fn zoomed(map: &Map, area: Rect, label_room: u16, zoom: u8, centre: Point) -> Self {
        let whole = Self::new(map, area, label_room);
        if zoom == 0 {
            return whole;
        }
        let scale = f64::from(1u32 << zoom.min(16));
        let (span_x_m, span_y_m) = (whole.span_x_m / scale, whole.span_y_m / scale);
        Self {
            min: Point::new(centre.x_m - span_x_m / 2.0, centre.y_m - span_y_m / 2.0),
            span_x_m,
            span_y_m,
            ..whole
        }
    }

    /// The cell of a map point, unclamped (it may lie outside the pane).
    fn cell_f(&self, p: Point) -> (f64, f64) {
        let fx = (p.x_m - self.min.x_m) / self.span_x_m;
        let fy = (p.y_m - self.min.y_m) / self.span_y_m;
        (
            f64::from(self.area.x) + fx * f64::from(self.cols - 1),
            f64::from(self.area.y) + fy * f64::from(self.rows - 1),
        )
    }

    /// The cell of a map point (clamped into the pane).
    pub fn cell(&self, p: Point) -> (u16, u16) {
        let (x, y) = self.cell_f(p);
        let right = f64::from(self.area.x + self.cols - 1);
        let bottom = f64::from(self.area.y + self.rows - 1);
        (
            x.round().clamp(f64::from(self.area.x), right) as u16,
            y.round().clamp(f64::from(self.area.y), bottom) as u16,
        )
    }

    /// The cell of a map point if it lies in the pane.
    pub fn visible(&self, p: Point) -> Option<(u16, u16)> {
        let (x, y) = self.cell_f(p);
        let (x, y) = (x.round(), y.round());
        let inside = x >= f64::from(self.area.x)
            && y >= f64::from(self.area.y)
            && x < f64::from(self.area.right())
            && y < f64::from(self.area.bottom());
        inside.then_some((x as u16, y as u16))
    }

    /// The map point at the centre of a cell.
    fn point(&self, x: u16, y: u16) -> Point {
        let fx = f64::from(x - self.area.x) / f64::from((self.cols - 1).max(1));
        let fy = f64::from(y - self.area.y) / f64::from((self.rows - 1).max(1));
        Point::new(
            self.min.x_m + fx * self.span_x_m,
            self.min.y_m + fy * self.span_y_m,
        )
    }

    /// The part of the segment from `a` to `b` inside the pane (Liang-Barsky), as cells.
    fn clip(&self, a: Point, b: Point) -> Option<((u16, u16), (u16, u16))> {
        let (p0, p1) = (self.cell_f(a), self.cell_f(b));
        let (lo_x, lo_y) = (f64::from(self.area.x), f64::from(self.area.y));
        let (hi_x, hi_y) = (
            f64::from(self.area.right()) - 1.0,
            f64::from(self.area.bottom()) - 1.0,
        );
        let (dx, dy) = (p1.0 - p0.0, p1.1 - p0.1);
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        for (p, q) in [
            (-dx, p0.0 - lo_x),
            (dx, hi_x - p0.0),
            (-dy, p0.1 - lo_y),
            (dy, hi_y - p0.1),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let t = q / p;
                if p < 0.0 {
                    t0 = t0.max(t);
                } else {
                    t1 = t1.min(t);
                }
            }
        }
        if t0 > t1 {
            return None;
        }
        let at = |t: f64| {
            (
                (p0.0 + t * dx).round().clamp(lo_x, hi_x) as u16,
                (p0.1 + t * dy).round().clamp(lo_y, hi_y) as u16,
            )
        };
        Some((at(t0), at(t1)))
    }
}

/// The cells strictly between two cells, along a Bresenham line.
fn between(a: (u16, u16), b: (u16, u16)) -> Vec<(u16, u16)> {
    let (mut x, mut y) = (i32::from(a.0), i32::from(a.1));
    let (x1, y1) = (i32::from(b.0), i32::from(b.1));
    let (dx, dy) = ((x1 - x).abs(), -(y1 - y).abs());
    let (sx, sy) = (if x < x1 { 1 } else { -1 }, if y < y1 { 1 } else { -1 });
    let mut err = dx + dy;
    let mut cells = Vec::new();
    // Bounded by the longer side of the pane.
    for _ in 0..=(dx - dy) {
        if (x, y) == (x1, y1) {
            break;
        }
        let e2 = 2 * err;
        if e2 >= dy {
            err += dy;
            x += sx;
        }
        if e2 <= dx {
            err += dx;
            y += sy;
        }
        if (x, y) != (x1, y1) {
            cells.push((x as u16, y as u16));
        }
    }
    cells
}

/// The line glyph for a link from cell `a` to `b` (cells are about twice as tall as wide).
fn link_glyph(a: (u16, u16), b: (u16, u16)) -> &'static str {
    let dx = f64::from(b.0) - f64::from(a.0);
    let dy = (f64::from(b.1) - f64::from(a.1)) * 2.0;
    let angle = dy.atan2(dx).to_degrees().rem_euclid(180.0);
    if !(22.5..157.5).contains(&angle) {
        "─"
    } else if (67.5..112.5).contains(&angle) {
        "│"
    } else if angle < 90.0 {
        // Right and down on the screen.
        "╲"
    } else {
        "╱"
    }
}

/// The arrow of a heading in radians, counter-clockwise from +X with the map's Y down
/// (thesis Fig. 3.11: 90 degrees points up the screen).
pub fn heading_arrow(theta_rad: f64) -> &'static str {
    const ARROWS: [&str; 8] = ["→", "↗", "↑", "↖", "←", "↙", "↓", "↘"];
    let eighth = (theta_rad / std::f64::consts::FRAC_PI_4).round() as i64;
    ARROWS[eighth.rem_euclid(8) as usize]
}

fn set(buf: &mut Buffer, (x, y): (u16, u16), symbol: &str, style: Style) {
    if let Some(cell) = buf.cell_mut(Position::new(x, y)) {
        cell.set_symbol(symbol);
        cell.set_style(style);
    }
}

fn blank(buf: &Buffer, (x, y): (u16, u16)) -> bool {
    buf.cell(Position::new(x, y))
        .is_some_and(|c| c.symbol() == " " || c.symbol() == ZONE_GLYPH)
}

/// Columns kept free right of the easternmost nodes for their labels.
pub fn label_room(show_ids: bool) -> u16 {
    if show_ids {
        5
    } else {
        3
    }
}

impl Widget for MapView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        if area.width < 4 || area.height < 3 {
            return;
        }
        let map = self.map;
        let projection =
            Projection::zoomed(map, area, label_room(self.show_ids), self.zoom, self.centre);
        let cells: Vec<Option<(u16, u16)>> = map
            .nodes()
            .iter()
            .map(|n| projection.visible(n.position))
            .collect();
        self.draw_zones(&projection, area, buf);
        let link_style = Style::new().fg(self.palette.link());
        let segment = |a: NodeIdx, b: NodeIdx| {
            projection
                .clip(map.position(a), map.position(b))
                .map(|(ca, cb)| (link_glyph(ca, cb), ends_and_between(ca, cb)))
        };
        for link in map.links() {
            if let Some((glyph, line)) = segment(link.a, link.b) {
                // Nodes are drawn over the ends after.
                for cell in line {
                    set(buf, cell, glyph, link_style);
                }
            }
        }
        for path in &self.paths {
            let style = Style::new().fg(path.colour).add_modifier(if path.dim {
                Modifier::DIM
            } else {
                Modifier::BOLD
            });
            for pair in path.nodes.windows(2) {
                if let Some((glyph, line)) = segment(pair[0], pair[1]) {
                    let glyph = match (path.dim, glyph) {
                        (false, glyph) => glyph,
                        (true, "│") => "┆",
                        (true, _) => OLD_PLAN_GLYPH,
                    };
                    for cell in line {
                        set(buf, cell, glyph, style);
                    }
                }
            }
        }
        for (i, cell) in cells.iter().enumerate() {
            let Some(cell) = *cell else { continue };
            let node = NodeIdx(i as u32);
            let state = self
                .node_states
                .get(i)
                .copied()
                .unwrap_or(NodeState::NotMapped);
            let mut style = Style::new()
                .fg(self.palette.node(state))
                .add_modifier(Modifier::BOLD);
            if self.selection.is_some_and(|s| s.contains(&node)) {
                style = style.add_modifier(Modifier::REVERSED);
            }
            let glyph = if self.locked.contains(&node) {
                LOCKED_GLYPH
            } else {
                node_glyph(state)
            };
            set(buf, cell, glyph, style);
        }
        // The cursor first: the labels then find room beside it, not under it.
        if let Some((x, y)) = self.cursor.and_then(|c| cells[c.index()]) {
            let style = Style::new()
                .fg(self.palette.cursor())
                .add_modifier(Modifier::BOLD);
            if x > area.x {
                set(buf, (x - 1, y), "[", style);
            }
            if x + 1 < area.right() {
                set(buf, (x + 1, y), "]", style);
            }
        }
        let shown = cells.iter().filter(|c| c.is_some()).count();
        self.draw_labels(&cells, area, buf, detail(shown, area));
        for robot in &self.robots {
            if let Some((gx, gy)) = robot.ghost.and_then(|g| projection.visible(g.position())) {
                // The legend names it (`legend`): the simulator's truth, not the central's.
                let style = Style::new().fg(robot.colour).add_modifier(Modifier::DIM);
                set(buf, (gx, gy), GHOST_GLYPH, style);
            }
            let Some((x, y)) = projection.visible(robot.pose.position()) else {
                continue;
            };
            let digit = char::from_digit(robot.id.0 % 10, 10).unwrap_or('?');
            let body = Style::new()
                .fg(Color::Black)
                .bg(robot.colour)
                .add_modifier(Modifier::BOLD);
            set(buf, (x, y), &digit.to_string(), body);
            let arrow_at = if x + 1 < area.right() { x + 1 } else { x - 1 };
            let arrow = Style::new().fg(robot.colour).add_modifier(Modifier::BOLD);
            let heading = if robot.lost {
                "?"
            } else {
                heading_arrow(robot.pose.theta_rad)
            };
            set(buf, (arrow_at, y), heading, arrow);
        }
    }
}

/// How many labels a pane has room for, by how crowded its nodes are: ids and stations, then
/// stations only, then none (level of detail, so labels drop out instead of colliding).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Detail {
    None,
    Stations,
    All,
}

fn detail(nodes_shown: usize, area: Rect) -> Detail {
    let cells = usize::from(area.width) * usize::from(area.height);
    if nodes_shown * 12 <= cells {
        Detail::All
    } else if nodes_shown * 4 <= cells {
        Detail::Stations
    } else {
        Detail::None
    }
}

/// `between` with both ends.
fn ends_and_between(a: (u16, u16), b: (u16, u16)) -> Vec<(u16, u16)> {
    let mut cells = vec![a];
    cells.extend(between(a, b));
    if b != a {
        cells.push(b);
    }
    cells
}

impl MapView<'_> {
    /// Outlines each zone: the cells inside it with a neighbour outside (thesis Fig. 4.11: a
    /// node zone is its nodes' circles, radius half the node's longest link, cut where another
    /// node is nearer).
    fn draw_zones(&self, projection: &Projection, area: Rect, buf: &mut Buffer) {
        if self.zones.iter().all(|z| z.nodes.is_empty()) {
            return;
        }
        let map = self.map;
        let mut radii_m = vec![0.0_f64; map.node_count()];
        for link in map.links() {
            for end in [link.a, link.b] {
                radii_m[end.index()] = radii_m[end.index()].max(link.length_m / 2.0);
            }
        }
        let (w, h) = (usize::from(area.width), usize::from(area.height));
        // Only cells near some zone node can be inside a zone: the box around their circles.
        let (mut lo, mut hi) = ((u16::MAX, u16::MAX), (0, 0));
        for &n in self.zones.iter().flat_map(|z| z.nodes) {
            let (c, r) = (map.position(n), radii_m[n.index()]);
            for corner in [
                Point::new(c.x_m - r, c.y_m - r),
                Point::new(c.x_m + r, c.y_m + r),
            ] {
                let (x, y) = projection.cell(corner);
                lo = (lo.0.min(x), lo.1.min(y));
                hi = (hi.0.max(x), hi.1.max(y));
            }
        }
        // Per cell, the node whose circle holds it (nearest node, ties to the lowest index).
        let owner: Vec<Option<NodeIdx>> = (0..w * h)
            .map(|i| {
                let (x, y) = (area.x + (i % w) as u16, area.y + (i / w) as u16);
                if x < lo.0 || x > hi.0 || y < lo.1 || y > hi.1 {
                    return None;
                }
                let p = projection.point(x, y);
                let n = map.nearest_node(p);
                (map.position(n).distance_m(p) <= radii_m[n.index()]).then_some(n)
            })
            .collect();
        for zone in &self.zones {
            let inside = |i: usize| owner[i].is_some_and(|n| zone.nodes.contains(&n));
            let mut style = self.palette.zone();
            if !zone.active {
                style = style.add_modifier(Modifier::DIM);
            }
            for i in 0..w * h {
                if !inside(i) {
                    continue;
                }
                let (cx, cy) = (i % w, i / w);
                let edge = cx == 0
                    || cy == 0
                    || cx + 1 == w
                    || cy + 1 == h
                    || !inside(i - 1)
                    || !inside(i + 1)
                    || !inside(i - w)
                    || !inside(i + w);
                if edge {
                    set(
                        buf,
                        (area.x + cx as u16, area.y + cy as u16),
                        ZONE_GLYPH,
                        style,
                    );
                }
            }
        }
    }

    /// Node ids (with `i`) and station numbers (`*5`) beside their nodes, where there is room.
    fn draw_labels(
        &self,
        cells: &[Option<(u16, u16)>],
        area: Rect,
        buf: &mut Buffer,
        detail: Detail,
    ) {
        if detail == Detail::None {
            return;
        }
        let style = Style::new().fg(self.palette.label());
        let station_style = Style::new()
            .fg(self.palette.station())
            .add_modifier(Modifier::BOLD);
        for (i, cell) in cells.iter().enumerate() {
            let Some((x, y)) = *cell else { continue };
            let node = NodeIdx(i as u32);
            let station = self.map.station_at(node);
            let id =
                (self.show_ids && detail == Detail::All).then(|| self.map.id(node).to_string());
            let text: Vec<(String, Style)> = match (id, station) {
                (Some(id), Some(s)) => vec![(id, style), (format!("*{s}"), station_style)],
                (Some(id), None) => vec![(id, style)],
                (None, Some(s)) => vec![(format!("*{s}"), station_style)],
                (None, None) => continue,
            };
            let len: u16 = text.iter().map(|(t, _)| t.chars().count() as u16).sum();
            let fits = |from: u16, row: u16| {
                from >= area.x
                    && row >= area.y
                    && row < area.bottom()
                    && from + len <= area.right()
                    && (from..from + len).all(|cx| blank(buf, (cx, row)))
            };
            // Beside the node, else on the row above or below it (links leave those free).
            let left = x.saturating_sub(len);
            let candidates = [
                (x + 1, y),
                (left, y),
                (x + 1, y.wrapping_sub(1)),
                (x + 1, y + 1),
                (left, y.wrapping_sub(1)),
                (left, y + 1),
            ];
            let Some(&(from, y)) = candidates.iter().find(|&&(c, r)| fits(c, r)) else {
                continue;
            };
            let mut cx = from;
            for (t, s) in text {
                for c in t.chars() {
                    set(buf, (cx, y), &c.to_string(), s);
                    cx += 1;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arrows_follow_the_compass_of_the_map() {
        assert_eq!(heading_arrow(0.0), "→");
        assert_eq!(heading_arrow(std::f64::consts::FRAC_PI_2), "↑");
        assert_eq!(heading_arrow(std::f64::consts::PI), "←");
        assert_eq!(heading_arrow(-std::f64::consts::FRAC_PI_2), "↓");
        assert_eq!(heading_arrow(-std::f64::consts::FRAC_PI_4), "↘");
    }

    #[test]
    fn a_line_has_every_cell_between_its_ends() {
        assert_eq!(between((0, 0), (3, 0)), vec![(1, 0), (2, 0)]);
        assert_eq!(between((0, 0), (0, 3)), vec![(0, 1), (0, 2)]);
        assert_eq!(between((0, 0), (2, 2)), vec![(1, 1)]);
        assert!(between((4, 4), (4, 4)).is_empty());
        assert_eq!(link_glyph((0, 0), (5, 0)), "─");
        assert_eq!(link_glyph((0, 0), (0, 5)), "│");
        assert_eq!(link_glyph((0, 0), (3, 3)), "╲");
        assert_eq!(link_glyph((3, 0), (0, 3)), "╱");
    }
}
