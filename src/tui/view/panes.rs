//! The panes around the map: robots, the selected robot's details (its Fig. 3.10 packet, fault
//! association and timers) or the replan being inspected, supervisor events, the message line,
//! the status bar, the mission picker and the help screen (printed from the key table).

use super::{legend, titled, MapView, PathLayer, RobotMark, ZoneLayer};
use super::{MIN_HEIGHT, MIN_WIDTH, OLD_PLAN_GLYPH};
use crate::console::events::{node_name, node_set};
use crate::console::log::Severity;
use crate::console::snapshot::{Module, PlannedPath, ReplanRecord, RobotSnapshot, RobotStatus};
use crate::tui::app::view_centre;
use crate::tui::app::{App, Mode, PromptKind};
use crate::tui::keymap::{self, Context, BINDINGS};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph, Widget, Wrap};

fn robot_colour(app: &App, id: crate::mission::RobotId) -> Color {
    let index = app
        .snapshot
        .robots
        .iter()
        .position(|r| r.id == id)
        .unwrap_or(0);
    app.palette.robot(index)
}

/// The record shown in history mode, if any.
fn history_record(app: &App) -> Option<&ReplanRecord> {
    match app.mode {
        Mode::History(i) => app.snapshot.history.get(i).map(|r| r.as_ref()),
        _ => None,
    }
}

pub fn map_pane(app: &App, area: Rect, buf: &mut Buffer) {
    let snapshot = &app.snapshot;
    let title = match (history_record(app), &app.mode) {
        (Some(record), Mode::History(i)) => format!(
            " replan #{} ({}/{}) at {:.1} s: old plans {OLD_PLAN_GLYPH}{OLD_PLAN_GLYPH}, new ━━ ",
            record.number,
            i + 1,
            snapshot.history.len(),
            record.t_s
        ),
        _ => {
            let zoom = match (app.map_view.zoom, app.map_view.follow) {
                (0, _) => String::new(),
                (z, Some(robot)) => format!(" · zoom {}x following {robot}", 1u32 << z),
                (z, None) => format!(" · zoom {}x", 1u32 << z),
            };
            // A central in another process has no seed of its own (the simulated fleet has it).
            let seed = if snapshot.attached {
                String::new()
            } else {
                format!(" · seed {}", snapshot.seed)
            };
            format!(
                " {} · {}{seed}{zoom} ",
                snapshot.mission_name, snapshot.map.name
            )
        }
    };
    let centre = view_centre(app);
    let zoom = app.map_view.zoom;
    let ghost = history_record(app).is_none()
        && snapshot
            .robots
            .iter()
            .any(|r| unseen(r) && r.pose != r.last_seen_pose);
    let block = titled(title).title_bottom(legend(app.palette, ghost));
    let inner = block.inner(area);
    block.render(area, buf);
    let zones = snapshot
        .zones
        .iter()
        .map(|z| ZoneLayer {
            nodes: &z.nodes,
            active: z.active,
        })
        .collect();
    let fault_mode = matches!(
        app.mode,
        Mode::Fault
            | Mode::Prompt {
                kind: PromptKind::SporadicPeriod,
                ..
            }
    );
    let view = match history_record(app) {
        Some(record) => {
            let colour = |id| robot_colour(app, id);
            let mut paths: Vec<PathLayer> = record
                .before
                .iter()
                .map(|p| PathLayer {
                    colour: colour(p.robot),
                    nodes: &p.nodes,
                    dim: true,
                })
                .collect();
            paths.extend(record.after.iter().map(|p| PathLayer {
                colour: colour(p.robot),
                nodes: &p.nodes,
                dim: false,
            }));
            MapView {
                map: &snapshot.map,
                palette: app.palette,
                node_states: &record.node_states,
                locked: &record.locked,
                zones,
                paths,
                robots: record
                    .poses
                    .iter()
                    .map(|&(id, pose)| RobotMark {
                        id,
                        pose,
                        colour: colour(id),
                        lost: false,
                        ghost: None,
                    })
                    .collect(),
                show_ids: app.show_ids,
                cursor: None,
                selection: None,
                zoom,
                centre,
            }
        }
        None => MapView {
            map: &snapshot.map,
            palette: app.palette,
            node_states: &snapshot.node_states,
            locked: &snapshot.locked,
            zones,
            paths: snapshot
                .robots
                .iter()
                .enumerate()
                .map(|(i, r)| PathLayer {
                    colour: app.palette.robot(i),
                    nodes: &r.path,
                    dim: false,
                })
                .collect(),
            robots: snapshot
                .robots
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    let lost = unseen(r);
                    RobotMark {
                        id: r.id,
                        // The central does not know where a lost robot is: it is drawn where
                        // it was last seen, its true pose only as the simulator's ghost.
                        pose: if lost { r.last_seen_pose } else { r.pose },
                        colour: app.palette.robot(i),
                        lost,
                        ghost: (lost && r.pose != r.last_seen_pose).then_some(r.pose),
                    }
                })
                .collect(),
            show_ids: app.show_ids,
            cursor: fault_mode.then_some(app.cursor),
            selection: fault_mode.then_some(&app.selection),
            zoom,
            centre,
        },
    };
    view.render(inner, buf);
}

/// The central does not see the robot now: silent, held since a restart, or recovering
/// while silent.
fn unseen(r: &RobotSnapshot) -> bool {
    matches!(r.status, RobotStatus::Lost | RobotStatus::Held)
        || (r.status == RobotStatus::Recovering && r.recovery_deadline_s.is_some())
}

fn status_style(status: RobotStatus) -> Style {
    match status {
        RobotStatus::Online => Style::new().fg(Color::Green),
        RobotStatus::Offline => Style::new().fg(Color::Yellow),
        RobotStatus::Lost => Style::new().fg(Color::Red).add_modifier(Modifier::BOLD),
        RobotStatus::Relinking => Style::new().fg(Color::Cyan),
        RobotStatus::Held => Style::new().fg(Color::Red),
        RobotStatus::Recovering => Style::new().fg(Color::Magenta).add_modifier(Modifier::BOLD),
    }
}

fn robot_badge(app: &App, index: usize, robot: &RobotSnapshot) -> Span<'static> {
    let mut style = Style::new()
        .fg(Color::Black)
        .bg(app.palette.robot(index))
        .add_modifier(Modifier::BOLD);
    if app.selected_robot == Some(robot.id) {
        style = style.add_modifier(Modifier::UNDERLINED);
    }
    Span::styled(robot.id.to_string(), style)
}

fn step_text(robot: &RobotSnapshot) -> String {
    if robot.done {
        "done".into()
    } else {
        format!("{}/{}", robot.step, robot.steps)
    }
}

/// A node in the console's words: `n34`, or `S6` for a station's node.
fn node_short(app: &App, node: crate::map::NodeIdx) -> String {
    let map = &app.snapshot.map;
    match map.station_at(node) {
        Some(st) => format!("S{st}"),
        None => format!("n{}", map.id(node)),
    }
}

fn goal_text(app: &App, robot: &RobotSnapshot) -> String {
    robot
        .next_goal
        .map_or_else(|| "-".into(), |goal| node_short(app, goal))
}

fn wheels_text(app: &App, robot: &RobotSnapshot) -> String {
    if !app.snapshot.robot_side {
        return "-".into();
    }
    format!(
        "L{:+.0} R{:+.0} mm/s",
        robot.wheel_left_mps * 1000.0,
        robot.wheel_right_mps * 1000.0
    )
}

/// The Velocity Control state in words, or `-` where only the robot knows it (attached,
/// replayed).
fn motion_text(app: &App, robot: &RobotSnapshot) -> &'static str {
    if app.snapshot.robot_side {
        robot.motion.words()
    } else {
        "-"
    }
}

/// The status word, with the operator's hold beside it.
fn status_span(robot: &RobotSnapshot) -> Span<'static> {
    let name = if robot.held {
        format!("{} held", robot.status.name())
    } else {
        robot.status.name().to_string()
    };
    Span::styled(format!(" {name:<12}"), status_style(robot.status))
}

pub fn robots_pane(app: &App, area: Rect, buf: &mut Buffer, compact: bool) {
    if let Some(record) = history_record(app) {
        return replan_moment(app, record, area, buf, compact);
    }
    let mut lines = Vec::new();
    if compact {
        lines.push(Line::styled(
            "robot status        step   node next  control      wheels",
            Style::new().add_modifier(Modifier::DIM),
        ));
    }
    for (i, robot) in app.snapshot.robots.iter().enumerate() {
        let node = node_short(app, robot.node);
        if compact {
            lines.push(Line::from(vec![
                robot_badge(app, i, robot),
                status_span(robot),
                Span::raw(format!(
                    "{:>7} {:>6} {:<5} {:<12} {}",
                    step_text(robot),
                    node,
                    goal_text(app, robot),
                    motion_text(app, robot),
                    wheels_text(app, robot)
                )),
            ]));
        } else {
            lines.push(Line::from(vec![
                robot_badge(app, i, robot),
                status_span(robot),
                Span::raw(format!(
                    "step {:<7} at {:<5} next {}",
                    step_text(robot),
                    node,
                    goal_text(app, robot)
                )),
            ]));
            lines.push(Line::raw(format!(
                "    {:<12} wheels {}",
                motion_text(app, robot),
                wheels_text(app, robot)
            )));
        }
    }
    if compact {
        Paragraph::new(lines).render(area, buf);
    } else {
        Paragraph::new(lines)
            .block(titled(" Robots (1-9 selects) "))
            .render(area, buf);
    }
}

/// While a replan is inspected, the robots as they stood at it: where, and whether its plan
/// changed.
fn replan_moment(app: &App, record: &ReplanRecord, area: Rect, buf: &mut Buffer, compact: bool) {
    let map = &app.snapshot.map;
    let mut lines = Vec::new();
    for (i, robot) in app.snapshot.robots.iter().enumerate() {
        let at = record
            .poses
            .iter()
            .find(|(id, _)| *id == robot.id)
            .map_or_else(
                || "-".into(),
                |(_, p)| node_short(app, map.nearest_node(p.position())),
            );
        let len = |side: &[PlannedPath]| {
            side.iter()
                .find(|p| p.robot == robot.id)
                .map_or(0, |p| p.nodes.len())
        };
        let changed = if record.changed.contains(&robot.id) {
            "changed"
        } else {
            "same plan"
        };
        lines.push(Line::from(vec![
            robot_badge(app, i, robot),
            Span::raw(format!(
                " at {at:<5} {changed:<9} {} -> {} nodes",
                len(&record.before),
                len(&record.after)
            )),
        ]));
    }
    let title = format!(
        " Robots at replan #{} ({:.1} s) ",
        record.number, record.t_s
    );
    if compact {
        Paragraph::new(lines).render(area, buf);
    } else {
        Paragraph::new(lines).block(titled(title)).render(area, buf);
    }
}

pub fn detail_pane(app: &App, area: Rect, buf: &mut Buffer) {
    let map = &app.snapshot.map;
    let (title, lines): (String, Vec<Line>) = if let Some(record) = history_record(app) {
        let nodes = |nodes: &[crate::map::NodeIdx]| -> String {
            let names: Vec<String> = nodes.iter().map(|&n| node_short(app, n)).collect();
            names.join(" ")
        };
        let side = |side: &[PlannedPath], robot| {
            side.iter()
                .find(|p| p.robot == robot)
                .map_or_else(|| "-".into(), |p| nodes(&p.nodes))
        };
        let changed: Vec<String> = record.changed.iter().map(|r| format!("{r}")).collect();
        let mut lines = vec![
            Line::raw(format!(
                "cause: {} ({})",
                record.cause,
                record.module.name()
            )),
            Line::raw(format!(
                "changed: {}",
                if changed.is_empty() {
                    "no robot's path".to_string()
                } else {
                    changed.join(", ")
                }
            )),
        ];
        for &robot in &record.changed {
            lines.push(Line::from(vec![
                Span::styled(
                    format!("{robot} before {OLD_PLAN_GLYPH} "),
                    Style::new().add_modifier(Modifier::DIM),
                ),
                Span::raw(side(&record.before, robot)),
            ]));
            lines.push(Line::from(vec![
                Span::styled(
                    format!("{robot} after  ━ "),
                    Style::new().add_modifier(Modifier::BOLD),
                ),
                Span::raw(side(&record.after, robot)),
            ]));
        }
        (
            format!(" Replan #{} ([ ] step, esc live) ", record.number),
            lines,
        )
    } else if let Some(robot) = app.selected_robot.and_then(|id| app.snapshot.robot(id)) {
        let goals: Vec<String> = robot.goals.iter().map(|g| node_name(map, *g)).collect();
        let association = match &robot.association {
            Some(a) => format!(
                "in fault F{}: entry node {}, predicted path {}, exit {}",
                a.fault,
                map.id(a.entry),
                node_set(map, &a.path),
                a.estimated_exit
                    .map_or("unknown".into(), |n| map.id(n).to_string())
            ),
            None => "none (the central hears it)".into(),
        };
        let now = app.snapshot.t_s;
        let recovery = match robot.recovery_deadline_s {
            Some(d) => format!("recovery timer {:.1} s left", (d - now).max(0.0)),
            None => "no recovery timer".into(),
        };
        let link = match robot.offline_since_s {
            Some(since) => format!("robot offline for {:.1} s", now - since),
            None => "robot online".into(),
        };
        let hold = if robot.held {
            "p releases it"
        } else {
            "p holds it"
        };
        (
            format!(
                " {} ({hold}, w withdraws, t sends to a station, esc closes) ",
                robot.id
            ),
            vec![
                Line::from(vec![
                    status_span(robot),
                    Span::raw(format!(
                        " · step {} · {} · {}",
                        step_text(robot),
                        node_name(map, robot.node),
                        motion_text(app, robot)
                    )),
                ]),
                Line::raw(format!("goals: {}", goals.join(", "))),
                Line::raw(format!("packet (Fig. 3.10): {}", robot.packet)),
                Line::raw(format!("fault: {association}")),
                Line::raw(format!(
                    "timers: heard {:.1} s ago; {recovery}; {link}",
                    (now - robot.seen_s).max(0.0)
                )),
            ],
        )
    } else {
        return;
    };
    Paragraph::new(lines)
        .wrap(Wrap { trim: false })
        .block(titled(title))
        .render(area, buf);
}

fn module_style(module: Module) -> Style {
    let colour = match module {
        Module::Planning => Color::Cyan,
        Module::Communication => Color::Red,
        Module::Recovery => Color::Magenta,
        Module::Planner => Color::Blue,
        Module::Mission => Color::Green,
        Module::Sim => Color::DarkGray,
        Module::Operator => Color::Yellow,
    };
    Style::new().fg(colour)
}

fn severity_style(severity: Severity) -> Style {
    match severity {
        Severity::Alarm => Style::new().fg(Color::Red).add_modifier(Modifier::BOLD),
        Severity::Warning => Style::new().fg(Color::Yellow),
        Severity::Notice | Severity::Info => Style::new(),
    }
}

/// Width of an event's time, glyph and sub-module columns.
const EVENT_PREFIX: usize = 24;

/// Splits `text` into lines of at most `width` characters, at spaces where it can.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let width = width.max(8);
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split(' ') {
        let mut word = word.to_string();
        loop {
            let room = width - line.chars().count().min(width);
            let need = word.chars().count() + usize::from(!line.is_empty());
            if need <= room {
                if !line.is_empty() {
                    line.push(' ');
                }
                line.push_str(&word);
                break;
            }
            if line.is_empty() {
                // A word longer than a line is cut.
                let cut: String = word.chars().take(width).collect();
                word = word.chars().skip(width).collect();
                lines.push(cut);
                if word.is_empty() {
                    break;
                }
            } else {
                lines.push(std::mem::take(&mut line));
            }
        }
    }
    if !line.is_empty() || lines.is_empty() {
        lines.push(line);
    }
    lines
}

/// An event as the rows it takes at `width`: time, severity glyph, sub-module, then its
/// text wrapped under itself.
fn event_rows(event: &crate::console::snapshot::EventLine, width: usize) -> Vec<Line<'static>> {
    let text_width = width.saturating_sub(EVENT_PREFIX);
    let style = severity_style(event.severity);
    wrap(&event.text, text_width)
        .into_iter()
        .enumerate()
        .map(|(i, part)| {
            if i == 0 {
                Line::from(vec![
                    Span::raw(format!("{:>8.2} ", event.t_s)),
                    Span::styled(format!("{} ", event.severity.glyph()), style),
                    Span::styled(
                        format!("{:<13} ", event.module.name()),
                        module_style(event.module),
                    ),
                    Span::styled(part, style),
                ])
            } else {
                Line::from(vec![
                    Span::raw(" ".repeat(EVENT_PREFIX)),
                    Span::styled(part, style),
                ])
            }
        })
        .collect()
}

fn event_line(event: &crate::console::snapshot::EventLine) -> Line<'static> {
    let style = severity_style(event.severity);
    Line::from(vec![
        Span::raw(format!("{:>7.2} ", event.t_s)),
        Span::styled(format!("{} ", event.severity.glyph()), style),
        Span::styled(
            format!("{:<13} ", event.module.name()),
            module_style(event.module),
        ),
        Span::styled(event.text.clone(), style),
    ])
}

pub fn events_pane(app: &App, area: Rect, buf: &mut Buffer) {
    let log = &app.log;
    let events = &app.snapshot.events;
    let focused = log.focused;
    let mut title = format!(" Events {}", log.len());
    if !log.filter.is_empty() {
        title.push_str(&format!(" matching \"{}\"", log.filter));
    }
    title.push_str(&match (log.back, focused) {
        (0, _) => " · newest ".to_string(),
        (n, _) => format!(" · {n} newer below (end follows) "),
    });
    if !focused {
        title.push_str("(tab scrolls) ");
    }
    let mut block = titled(title);
    if focused {
        block = block.border_style(Style::new().fg(Color::Cyan).add_modifier(Modifier::BOLD));
    }
    let inner = block.inner(area);
    block.render(area, buf);
    let rows = usize::from(inner.height);
    let width = usize::from(inner.width);
    // From the selected event up, as many as fit, wrapped.
    let mut shown: Vec<Line> = Vec::new();
    let mut k = log.back;
    while shown.len() < rows {
        let Some(event) = log.back_from_newest(events, k) else {
            break;
        };
        let mut lines = event_rows(event, width);
        if focused && k == log.back {
            for line in &mut lines {
                line.style = Style::new().add_modifier(Modifier::REVERSED);
            }
            // Seen without colour too: a marker in the time column.
            if let Some(first) = lines.first_mut().and_then(|l| l.spans.first_mut()) {
                first.content = format!(">{}", &first.content[1..]).into();
            }
        }
        // The selected event keeps its first rows when it alone overflows the pane.
        let room = rows - shown.len();
        if lines.len() > room {
            if !shown.is_empty() {
                break;
            }
            lines.truncate(room);
        }
        lines.append(&mut shown);
        shown = lines;
        k += 1;
    }
    Paragraph::new(shown).render(inner, buf);
}

/// The selected event, whole.
pub fn event_in_full(app: &App, area: Rect, buf: &mut Buffer) {
    let Some(event) = app.log.selected(&app.snapshot.events) else {
        return;
    };
    Clear.render(area, buf);
    let lines = vec![
        Line::from(vec![
            Span::raw(format!("{:.2} s · ", event.t_s)),
            Span::styled(event.module.name(), module_style(event.module)),
            Span::raw(" · "),
            Span::styled(event.severity.name(), severity_style(event.severity)),
        ]),
        Line::raw(""),
        Line::styled(event.text.clone(), severity_style(event.severity)),
    ];
    Paragraph::new(lines)
        .wrap(Wrap { trim: false })
        .block(titled(" Event (enter or esc closes) "))
        .render(area, buf);
}

/// Every alarm of the run, newest first, the unacknowledged bright.
pub fn alarm_list(app: &App, area: Rect, buf: &mut Buffer) {
    Clear.render(area, buf);
    let alarms = &app.snapshot.alarms;
    let mut lines: Vec<Line> = alarms
        .iter()
        .rev()
        .map(|alarm| {
            let (state, style) = match alarm.acknowledged_s {
                None => (
                    "NEW".to_string(),
                    Style::new().fg(Color::Red).add_modifier(Modifier::BOLD),
                ),
                Some(t) => (
                    format!("ack {t:.0} s"),
                    Style::new().add_modifier(Modifier::DIM),
                ),
            };
            let robot = alarm.robot.map_or_else(|| "-".into(), |r| r.to_string());
            Line::styled(
                format!(
                    "#{:<3} {:>8.1} s  {:<4} {:<10} {}  {}",
                    alarm.number,
                    alarm.t_s,
                    robot,
                    alarm.kind.name(),
                    state,
                    alarm.text
                ),
                style,
            )
        })
        .collect();
    if lines.is_empty() {
        lines.push(Line::raw("no alarm in this run"));
    }
    Paragraph::new(lines)
        .wrap(Wrap { trim: false })
        .block(titled(" Alarms (a acknowledges all, esc closes) "))
        .render(area, buf);
}

pub fn message_line(app: &App, events_shown: bool, area: Rect, buf: &mut Buffer) {
    let map = &app.snapshot.map;
    let bold = Style::new().add_modifier(Modifier::BOLD);
    let line = match &app.mode {
        Mode::Confirm { question, .. } => Line::styled(
            question.text(&app.snapshot),
            Style::new().fg(Color::Yellow).add_modifier(Modifier::BOLD),
        ),
        Mode::Prompt { kind, input } => {
            let question = match kind {
                PromptKind::SporadicPeriod => {
                    "sporadic zone: on and off for how many seconds each? ".to_string()
                }
                PromptKind::Station(robot) => format!("send {robot} to station number: S"),
                PromptKind::GotoNode => "cursor to node id: n".to_string(),
            };
            Line::from(vec![
                Span::styled(question, bold),
                Span::raw(format!("{input}_")),
            ])
        }
        Mode::Filter { input } => Line::from(vec![
            Span::styled("filter events (words: text, R2, comm, alarm): ", bold),
            Span::raw(format!("{input}_")),
        ]),
        _ if app.message.is_some() => Line::styled(
            app.message.clone().unwrap_or_default(),
            Style::new().fg(Color::Yellow),
        ),
        Mode::Fault => Line::raw(format!(
            "fault mode: cursor on {}; selected {}",
            node_name(map, app.cursor),
            node_set(map, &app.selection.iter().copied().collect::<Vec<_>>())
        )),
        Mode::History(_) => match history_record(app) {
            Some(r) => Line::raw(format!(
                "replan #{} at {:.1} s, {}: {}",
                r.number,
                r.t_s,
                r.module.name(),
                r.cause
            )),
            None => Line::raw(""),
        },
        _ => match app
            .snapshot
            .alarms
            .iter()
            .rev()
            .find(|a| a.acknowledged_s.is_none())
        {
            Some(alarm) => Line::styled(
                format!(
                    "ALARM #{} {:.1} s {} (a acks, A lists)",
                    alarm.number, alarm.t_s, alarm.text
                ),
                Style::new().fg(Color::Red).add_modifier(Modifier::BOLD),
            ),
            None if !events_shown => app
                .snapshot
                .events
                .last()
                .map(event_line)
                .unwrap_or_default(),
            None => Line::raw(""),
        },
    };
    Paragraph::new(line).render(area, buf);
}

pub fn status_bar(app: &App, area: Rect, buf: &mut Buffer) {
    let s = &app.snapshot;
    let state = if s.over {
        "over"
    } else if s.paused {
        "paused"
    } else {
        "running"
    };
    let bold = Style::new().add_modifier(Modifier::BOLD);
    let brk = if s.break_on_replan { " (break)" } else { "" };
    let summary = if area.width >= 120 {
        format!(
            " {:.1} s │ {} │ {state}{brk} │ replans {} │ collisions {} ",
            s.t_s, s.speed, s.replans, s.collisions
        )
    } else {
        format!(
            " {:.1}s {} {state}{brk} │ replans {} │ coll {} ",
            s.t_s, s.speed, s.replans, s.collisions
        )
    };
    let mut spans = vec![Span::styled(summary, bold)];
    let unacknowledged = s
        .alarms
        .iter()
        .filter(|a| a.acknowledged_s.is_none())
        .count();
    if unacknowledged > 0 {
        spans.push(Span::styled(
            format!(" ALARM {unacknowledged} "),
            Style::new()
                .bg(Color::Red)
                .fg(Color::White)
                .add_modifier(Modifier::BOLD),
        ));
    }
    // The mode's own keys, as many as fit, then always `? help`.
    let used: usize = spans.iter().map(|s| s.width()).sum();
    let help = " ? help";
    let mut room = usize::from(area.width).saturating_sub(used + help.len());
    let mut hints = keymap::hints(app.context());
    if app.snapshot.replay && app.context() == Context::Live {
        // A replay's own keys, then the live ones a replay keeps.
        hints.retain(|(label, _, _)| matches!(*label, "space" | "[" | "1-9" | "z"));
        hints.splice(0..0, keymap::hints(Context::Replay));
    }
    for (label, what, global) in hints {
        if global {
            continue;
        }
        let hint = format!(" {label} {what}");
        let width = Line::raw(hint.as_str()).width() + 1;
        if width > room {
            break;
        }
        room -= width;
        spans.push(Span::styled(format!(" {label}"), bold));
        spans.push(Span::raw(format!(" {what} ")));
    }
    if app.context() != Context::Help {
        spans.push(Span::styled(" ?", bold));
        spans.push(Span::raw(" help"));
    }
    Paragraph::new(Line::from(spans))
        .style(Style::new().bg(Color::DarkGray).fg(Color::White))
        .render(area, buf);
}

pub fn picker(app: &App, area: Rect, buf: &mut Buffer) {
    Clear.render(area, buf);
    let lines: Vec<Line> = match &app.missions {
        Err(why) => vec![Line::styled(why.clone(), Style::new().fg(Color::Red))],
        Ok(list) if list.is_empty() => vec![Line::raw("looking for missions/*.toml ...")],
        Ok(list) => list
            .iter()
            .enumerate()
            .map(|(i, path)| {
                let name = path.file_name().map_or_else(
                    || path.display().to_string(),
                    |n| n.to_string_lossy().into(),
                );
                let style = if i == app.picker_index {
                    Style::new().add_modifier(Modifier::REVERSED | Modifier::BOLD)
                } else {
                    Style::new()
                };
                Line::styled(format!(" {name} "), style)
            })
            .collect(),
    };
    Paragraph::new(lines)
        .block(titled(
            " Mission (enter loads it with its faults, esc keeps this run) ",
        ))
        .render(area, buf);
}

/// The help screen's lines: every binding, by where it applies.
fn help_lines(app: &App) -> Vec<Line<'static>> {
    let mut lines = Vec::new();
    let contexts = [
        Context::Global,
        Context::Live,
        Context::Log,
        Context::Filter,
        Context::Fault,
        Context::History,
        Context::MapView,
        Context::Alarms,
        Context::Picker,
        Context::Prompt,
        Context::Confirm,
        Context::Help,
        Context::Replay,
    ];
    for context in contexts {
        if context == Context::Replay && !app.snapshot.replay {
            continue;
        }
        lines.push(Line::styled(
            context.title(),
            Style::new().add_modifier(Modifier::BOLD | Modifier::UNDERLINED),
        ));
        for b in BINDINGS.iter().filter(|b| b.context == context) {
            lines.push(Line::from(vec![
                Span::styled(format!(" {:<11}", b.label), Style::new().fg(Color::Cyan)),
                Span::raw(b.help),
            ]));
        }
    }
    lines
}

/// The help screen: every key, scrolled with j/k, pgup/pgdn.
pub fn help(app: &App, area: Rect, buf: &mut Buffer) {
    Clear.render(area, buf);
    let lines = help_lines(app);
    let block = titled(" Keys (j/k scroll, esc or ? closes) ");
    let inner = block.inner(area);
    let total = lines.len() as u16;
    let scroll = app
        .help_scroll
        .min(total.saturating_sub(inner.height.saturating_sub(2)));
    let block = block.title_bottom(format!(
        " lines {}-{} of {total} ",
        scroll + 1,
        (scroll + inner.height).min(total)
    ));
    Paragraph::new(lines)
        .wrap(Wrap { trim: false })
        .scroll((scroll, 0))
        .block(block)
        .render(area, buf);
}

/// Below 80x24 nothing would fit: this says so, and what to do.
pub fn too_small(area: Rect, buf: &mut Buffer) {
    Clear.render(area, buf);
    let lines = vec![
        Line::styled(
            "terminal too small",
            Style::new().fg(Color::Yellow).add_modifier(Modifier::BOLD),
        ),
        Line::raw(format!(
            "{}x{} here; the console needs {MIN_WIDTH}x{MIN_HEIGHT}",
            area.width, area.height
        )),
        Line::raw("enlarge the window (the run goes on), or q quits"),
    ];
    let top = area.height.saturating_sub(3) / 2;
    let text = Rect {
        y: area.y + top,
        height: area.height.saturating_sub(top),
        ..area
    };
    Paragraph::new(lines)
        .alignment(ratatui::layout::Alignment::Center)
        .wrap(Wrap { trim: true })
        .render(text, buf);
}
