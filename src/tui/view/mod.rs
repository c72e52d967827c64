//! `view(&app, frame)`: draws the console and nothing else (no state changes, no I/O). The
//! layout follows the terminal: from 80x24 (the map, a compact robot list, one line for
//! messages, the status bar; events, robot details, help and the mission picker on keys) up
//! to wide screens (map left; robots, the selected robot and the events on the right).

mod map;
mod panes;

pub use map::{heading_arrow, label_room, MapView, PathLayer, Projection, RobotMark, ZoneLayer};
pub use map::{node_glyph, GHOST_GLYPH, LOCKED_GLYPH, OLD_PLAN_GLYPH, ZONE_GLYPH};

use super::app::{App, Mode};
use crate::supervise::communication::NodeState;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Widget};
use ratatui::Frame;

/// The colours a terminal can show: 16 (any terminal, over SSH) or 24-bit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Palette {
    Ansi16,
    TrueColor,
}

impl Palette {
    /// Truecolour when `COLORTERM` says so (`truecolor` or `24bit`), 16 colours otherwise.
    pub fn from_colorterm(colorterm: Option<&str>) -> Self {
        match colorterm {
            Some(v) if v.eq_ignore_ascii_case("truecolor") || v.eq_ignore_ascii_case("24bit") => {
                Palette::TrueColor
            }
            _ => Palette::Ansi16,
        }
    }

    /// Node states as the thesis colours them (Figs. 4.5-4.10): unfaulted green, faulted red,
    /// entry/exit yellow; and ours: frontier magenta, not mapped blue.
    pub fn node(self, state: NodeState) -> Color {
        match (self, state) {
            (Palette::Ansi16, NodeState::Unfaulted) => Color::Green,
            (Palette::Ansi16, NodeState::Faulted) => Color::Red,
            (Palette::Ansi16, NodeState::EntryExit) => Color::Yellow,
            (Palette::Ansi16, NodeState::Frontier) => Color::Magenta,
            (Palette::Ansi16, NodeState::NotMapped) => Color::Blue,
            (Palette::TrueColor, NodeState::Unfaulted) => Color::Rgb(60, 200, 90),
            (Palette::TrueColor, NodeState::Faulted) => Color::Rgb(235, 50, 50),
            (Palette::TrueColor, NodeState::EntryExit) => Color::Rgb(245, 205, 40),
            (Palette::TrueColor, NodeState::Frontier) => Color::Rgb(205, 80, 225),
            (Palette::TrueColor, NodeState::NotMapped) => Color::Rgb(80, 125, 245),
        }
    }

    /// Robot `index`'s colour (mission order); drawn as a background behind its number, so it
    /// never reads as a node state.
    pub fn robot(self, index: usize) -> Color {
        const ANSI: [Color; 6] = [
            Color::Cyan,
            Color::White,
            Color::LightBlue,
            Color::LightGreen,
            Color::LightYellow,
            Color::LightMagenta,
        ];
        const RGB: [Color; 6] = [
            Color::Rgb(0, 215, 255),
            Color::Rgb(250, 250, 250),
            Color::Rgb(170, 150, 255),
            Color::Rgb(170, 255, 140),
            Color::Rgb(255, 170, 215),
            Color::Rgb(255, 230, 140),
        ];
        match self {
            Palette::Ansi16 => ANSI[index % ANSI.len()],
            Palette::TrueColor => RGB[index % RGB.len()],
        }
    }

    /// Fault zone outlines: orange in truecolour; on 16 colours, whose only orange-ish colour is
    /// the entry nodes' yellow, a white shade pattern.
    pub fn zone(self) -> Style {
        match self {
            Palette::Ansi16 => Style::new().fg(Color::White),
            Palette::TrueColor => Style::new().fg(Color::Rgb(255, 140, 0)),
        }
    }

    pub fn link(self) -> Color {
        match self {
            Palette::Ansi16 => Color::DarkGray,
            Palette::TrueColor => Color::Rgb(110, 110, 110),
        }
    }

    pub fn label(self) -> Color {
        match self {
            Palette::Ansi16 => Color::Gray,
            Palette::TrueColor => Color::Rgb(170, 170, 170),
        }
    }

    pub fn station(self) -> Color {
        Color::White
    }

    pub fn cursor(self) -> Color {
        Color::White
    }
}

/// Below this the layout is the compact one.
const WIDE_MIN_WIDTH: u16 = 120;
const WIDE_MIN_HEIGHT: u16 = 30;
/// The smallest screen the console draws on: the SSH default.
pub const MIN_WIDTH: u16 = 80;
pub const MIN_HEIGHT: u16 = 24;

/// Draws the whole console.
pub fn view(app: &App, frame: &mut Frame) {
    let area = frame.area();
    let buf = frame.buffer_mut();
    draw(app, area, buf);
}

/// The panes of a screen of `area`.
struct Panes {
    map: Rect,
    /// The wide layout's robot list, or the compact one's bottom strip.
    robots: Option<Rect>,
    detail: Option<Rect>,
    events: Option<Rect>,
    message: Rect,
    status: Rect,
    wide: bool,
}

fn layout(app: &App, area: Rect) -> Panes {
    let [body, message, status] = Layout::vertical([
        Constraint::Min(3),
        Constraint::Length(1),
        Constraint::Length(1),
    ])
    .areas(area);
    let wide = area.width >= WIDE_MIN_WIDTH && area.height >= WIDE_MIN_HEIGHT;
    let history = matches!(app.mode, Mode::History(_));
    if wide {
        let [left, right] =
            Layout::horizontal([Constraint::Percentage(60), Constraint::Percentage(40)])
                .areas(body);
        let robots_height = app.snapshot.robots.len().min(12) as u16 * 2 + 3;
        let detail_height = if app.selected_robot.is_some() || history {
            14
        } else {
            0
        };
        let [robots, detail, events] = Layout::vertical([
            Constraint::Length(robots_height),
            Constraint::Length(detail_height),
            Constraint::Min(3),
        ])
        .areas(right);
        return Panes {
            map: left,
            robots: Some(robots),
            detail: (detail_height > 0).then_some(detail),
            events: Some(events),
            message,
            status,
            wide,
        };
    }
    // Compact: the map, and one strip below it for the robots, the log or the replan.
    let strip = if history {
        body.height / 2
    } else if app.log.focused || app.show_events {
        (body.height / 2).max(8)
    } else {
        app.snapshot.robots.len().min(5) as u16 + 1
    };
    let [map, bottom] =
        Layout::vertical([Constraint::Min(6), Constraint::Length(strip)]).areas(body);
    let (robots, detail, events) = if history {
        (None, Some(bottom), None)
    } else if app.log.focused || app.show_events {
        (None, None, Some(bottom))
    } else {
        (Some(bottom), None, None)
    };
    Panes {
        map,
        robots,
        detail,
        events,
        message,
        status,
        wide,
    }
}

/// The console into any buffer (the benchmark and the tests draw without a terminal).
pub fn draw(app: &App, area: Rect, buf: &mut ratatui::buffer::Buffer) {
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        panes::too_small(area, buf);
        return;
    }
    let panes = layout(app, area);
    panes::map_pane(app, panes.map, buf);
    if let Some(robots) = panes.robots {
        panes::robots_pane(app, robots, buf, !panes.wide);
    }
    if let Some(detail) = panes.detail {
        panes::detail_pane(app, detail, buf);
    }
    if let Some(events) = panes.events {
        panes::events_pane(app, events, buf);
    }
    // Compact: the selected robot's details over the bottom of the map (not while the map
    // has the keys: it would hide what the operator pans or follows).
    if !panes.wide
        && app.selected_robot.is_some()
        && !matches!(app.mode, Mode::History(_) | Mode::MapView)
    {
        let height = 8.min(panes.map.height);
        let popup = Rect {
            y: panes.map.bottom() - height,
            height,
            ..panes.map
        };
        ratatui::widgets::Clear.render(popup, buf);
        panes::detail_pane(app, popup, buf);
    }
    // An attached console whose central went quiet: everything drawn is greyed, the message
    // line says since when.
    if app.snapshot.stale.is_some() {
        let body = Rect {
            height: panes.message.y.saturating_sub(area.y),
            ..area
        };
        buf.set_style(body, Style::new().add_modifier(Modifier::DIM));
    }
    panes::message_line(app, panes.events.is_some(), panes.message, buf);
    panes::status_bar(app, panes.status, buf);
    match app.mode {
        Mode::Picker => panes::picker(app, centred(area, 60, 20), buf),
        Mode::Alarms => panes::alarm_list(app, centred(area, 110, 20), buf),
        _ => {}
    }
    if app.log.open {
        panes::event_in_full(app, centred(area, 90, 12), buf);
    }
    if app.help {
        panes::help(app, centred(area, 110, 44), buf);
    }
}

/// Where the map's cells are on a screen of `area` (the map pane inside its border), so tests
/// and tools can find a node's cell with a [`Projection`].
pub fn map_inner_area(app: &App, area: Rect) -> Rect {
    Block::bordered().inner(layout(app, area).map)
}

/// A box of at most `width` x `height` in the middle of `area`.
fn centred(area: Rect, width: u16, height: u16) -> Rect {
    let (w, h) = (width.min(area.width), height.min(area.height));
    Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    }
}

/// The legend: each node state in words, in its colour (and the ghost of a lost robot's true
/// pose when one is drawn).
pub fn legend(palette: Palette, ghost: bool) -> Line<'static> {
    let mut spans = Vec::new();
    for (state, name) in [
        (NodeState::Unfaulted, "unfaulted"),
        (NodeState::Faulted, "faulted"),
        (NodeState::EntryExit, "entry/exit"),
        (NodeState::Frontier, "frontier"),
        (NodeState::NotMapped, "not mapped"),
    ] {
        spans.push(Span::styled(
            node_glyph(state),
            Style::new()
                .fg(palette.node(state))
                .add_modifier(Modifier::BOLD),
        ));
        spans.push(Span::raw(format!("{name} ")));
    }
    spans.push(Span::raw(format!("{LOCKED_GLYPH}locked ")));
    spans.push(Span::styled(ZONE_GLYPH, palette.zone()));
    spans.push(Span::raw("zone"));
    if ghost {
        spans.push(Span::raw(format!(" {GHOST_GLYPH}sim")));
    }
    Line::from(spans)
}

fn titled(title: impl Into<Line<'static>>) -> Block<'static> {
    Block::bordered().title(title)
}
