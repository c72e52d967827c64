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
    pub pose: Pose,
    pub colour: Color,
}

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
}

/// Map metres to cells of a pane, keeping room on the right for labels.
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
    pub fn new(map: &Map, area: Rect, label_room: u16) -> Self {
        let mut min = Point::new(f64::INFINITY, f64::INFINITY);
        let mut max = Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for node in map.nodes() {
            let p = node.position;
            min = Point::new(min.x_m.min(p.x_m), min.y_m.min(p.y_m));
            max = Point::new(max.x_m.max(p.x_m), max.y_m.max(p.y_m));
        }
        Self {
            area,
            min,
            span_x_m: (max.x_m - min.x_m).max(1e-9),
            span_y_m: (max.y_m - min.y_m).max(1e-9),
            cols: area.width.saturating_sub(label_room).max(1),
            rows: area.height.max(1),
        }
    }

    /// The cell of a map point (clamped into the pane).
    pub fn cell(&self, p: Point) -> (u16, u16) {
        let fx = ((p.x_m - self.min.x_m) / self.span_x_m).clamp(0.0, 1.0);
        let fy = ((p.y_m - self.min.y_m) / self.span_y_m).clamp(0.0, 1.0);
        let col = (fx * f64::from(self.cols - 1)).round() as u16;
        let row = (fy * f64::from(self.rows - 1)).round() as u16;
        (self.area.x + col, self.area.y + row)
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
        let projection = Projection::new(map, area, label_room(self.show_ids));
        let cells: Vec<(u16, u16)> = map
            .nodes()
            .iter()
            .map(|n| projection.cell(n.position))
            .collect();
        self.draw_zones(&projection, area, buf);
        let link_style = Style::new().fg(self.palette.link());
        for link in map.links() {
            let (a, b) = (cells[link.a.index()], cells[link.b.index()]);
            let glyph = link_glyph(a, b);
            for cell in between(a, b) {
                set(buf, cell, glyph, link_style);
            }
        }
        for path in &self.paths {
            let mut style = Style::new().fg(path.colour);
            style = if path.dim {
                style.add_modifier(Modifier::DIM)
            } else {
                style.add_modifier(Modifier::BOLD)
            };
            for pair in path.nodes.windows(2) {
                let (a, b) = (cells[pair[0].index()], cells[pair[1].index()]);
                let glyph = link_glyph(a, b);
                for cell in between(a, b) {
                    set(buf, cell, glyph, style);
                }
            }
        }
        for (i, &cell) in cells.iter().enumerate() {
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
        self.draw_labels(&cells, area, buf);
        if let Some(cursor) = self.cursor {
            let (x, y) = cells[cursor.index()];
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
        for robot in &self.robots {
            let (x, y) = projection.cell(robot.pose.position());
            let digit = char::from_digit(robot.id.0 % 10, 10).unwrap_or('?');
            let body = Style::new()
                .fg(Color::Black)
                .bg(robot.colour)
                .add_modifier(Modifier::BOLD);
            set(buf, (x, y), &digit.to_string(), body);
            let arrow_at = if x + 1 < area.right() { x + 1 } else { x - 1 };
            let arrow = Style::new().fg(robot.colour).add_modifier(Modifier::BOLD);
            set(
                buf,
                (arrow_at, y),
                heading_arrow(robot.pose.theta_rad),
                arrow,
            );
        }
    }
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
                if x >= area.x + projection.cols || x < lo.0 || x > hi.0 || y < lo.1 || y > hi.1 {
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
    fn draw_labels(&self, cells: &[(u16, u16)], area: Rect, buf: &mut Buffer) {
        let style = Style::new().fg(self.palette.label());
        let station_style = Style::new()
            .fg(self.palette.station())
            .add_modifier(Modifier::BOLD);
        for (i, &(x, y)) in cells.iter().enumerate() {
            let node = NodeIdx(i as u32);
            let station = self.map.station_at(node);
            let id = self.show_ids.then(|| self.map.id(node).to_string());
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
