//! The panes around the map: robots, the selected robot's details (its Fig. 3.10 packet, fault
//! association and timers) or the replan being inspected, supervisor events, the message line,
//! the status bar, the mission picker and the help screen (printed from the key table).

use super::{legend, titled, MapView, PathLayer, RobotMark, ZoneLayer};
use crate::console::events::{node_name, node_set};
use crate::console::snapshot::{Module, ReplanRecord, RobotSnapshot, RobotStatus};
use crate::tui::app::{App, Mode, PromptKind};
use crate::tui::keymap::{self, Context, BINDINGS};
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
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
            " replan #{} ({}/{}) at {:.1} s: old plans dim, new bright ",
            record.number,
            i + 1,
            snapshot.history.len(),
            record.t_s
        ),
        _ => format!(
            " {} · {} · seed {} ",
            snapshot.mission_name, snapshot.map.name, snapshot.seed
        ),
    };
    let block = titled(title).title_bottom(legend(app.palette));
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
                    })
                    .collect(),
                show_ids: app.show_ids,
                cursor: None,
                selection: None,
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
                .map(|(i, r)| RobotMark {
                    id: r.id,
                    pose: r.pose,
                    colour: app.palette.robot(i),
                })
                .collect(),
            show_ids: app.show_ids,
            cursor: fault_mode.then_some(app.cursor),
            selection: fault_mode.then_some(&app.selection),
        },
    };
    view.render(inner, buf);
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

fn goal_text(app: &App, robot: &RobotSnapshot) -> String {
    let map = &app.snapshot.map;
    match robot.next_goal {
        Some(goal) => match map.station_at(goal) {
            Some(st) => format!("st{st}"),
            None => format!("n{}", map.id(goal)),
        },
        None => "-".into(),
    }
}

fn wheels_text(robot: &RobotSnapshot) -> String {
    format!(
        "L{:+.0} R{:+.0} mm/s",
        robot.wheel_left_mps * 1000.0,
        robot.wheel_right_mps * 1000.0
    )
}

pub fn robots_pane(app: &App, area: Rect, buf: &mut Buffer, compact: bool) {
    let map = &app.snapshot.map;
    let mut lines = Vec::new();
    if compact {
        lines.push(Line::styled(
            "robot status      step   node next  control     wheels",
            Style::new().add_modifier(Modifier::DIM),
        ));
    }
    for (i, robot) in app.snapshot.robots.iter().enumerate() {
        let status = Span::styled(
            format!(" {:<10}", robot.status.name()),
            status_style(robot.status),
        );
        if compact {
            lines.push(Line::from(vec![
                robot_badge(app, i, robot),
                status,
                Span::raw(format!(
                    "{:>7} {:>6} {:<5} {:<11} {}",
                    step_text(robot),
                    map.id(robot.node).to_string(),
                    goal_text(app, robot),
                    robot.motion.name(),
                    wheels_text(robot)
                )),
            ]));
        } else {
            lines.push(Line::from(vec![
                robot_badge(app, i, robot),
                status,
                Span::raw(format!(
                    "step {:<7} node {:<4} next {}",
                    step_text(robot),
                    map.id(robot.node).to_string(),
                    goal_text(app, robot)
                )),
            ]));
            lines.push(Line::raw(format!(
                "    {:<11} wheels {}",
                robot.motion.name(),
                wheels_text(robot)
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

pub fn detail_pane(app: &App, area: Rect, buf: &mut Buffer) {
    let map = &app.snapshot.map;
    let (title, lines): (String, Vec<Line>) = if let Some(record) = history_record(app) {
        let paths = |side: &[crate::console::snapshot::PlannedPath]| -> Vec<Line<'static>> {
            side.iter()
                .filter(|p| record.changed.contains(&p.robot))
                .map(|p| Line::raw(format!("  {}: {}", p.robot, node_set(map, &p.nodes))))
                .collect()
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
            Line::styled("before:", Style::new().add_modifier(Modifier::DIM)),
        ];
        lines.extend(paths(&record.before));
        lines.push(Line::styled(
            "after:",
            Style::new().add_modifier(Modifier::BOLD),
        ));
        lines.extend(paths(&record.after));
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
        (
            format!(" {} (t sends it to a station, esc closes) ", robot.id),
            vec![
                Line::from(vec![
                    Span::styled(robot.status.name(), status_style(robot.status)),
                    Span::raw(format!(
                        " · step {} · {} · {}",
                        step_text(robot),
                        node_name(map, robot.node),
                        robot.motion.name()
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

fn event_line(event: &crate::console::snapshot::EventLine) -> Line<'static> {
    Line::from(vec![
        Span::raw(format!("{:>7.2} ", event.t_s)),
        Span::styled(
            format!("{:<13} ", event.module.name()),
            module_style(event.module),
        ),
        Span::raw(event.text.clone()),
    ])
}

pub fn events_pane(app: &App, area: Rect, buf: &mut Buffer) {
    let rows = usize::from(area.height.saturating_sub(2));
    let events = &app.snapshot.events;
    let lines: Vec<Line> = events
        .iter()
        .skip(events.len().saturating_sub(rows))
        .map(event_line)
        .collect();
    Paragraph::new(lines)
        .block(titled(" Supervisor events "))
        .render(area, buf);
}

pub fn message_line(app: &App, compact_event: bool, area: Rect, buf: &mut Buffer) {
    let map = &app.snapshot.map;
    let line = match &app.mode {
        Mode::Prompt { kind, input } => {
            let question = match kind {
                PromptKind::SporadicPeriod => {
                    "sporadic zone: on and off for how many seconds each? ".to_string()
                }
                PromptKind::Station(robot) => format!("send {robot} to station number: "),
            };
            Line::from(vec![
                Span::styled(question, Style::new().add_modifier(Modifier::BOLD)),
                Span::raw(format!("{input}_")),
            ])
        }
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
        _ if !compact_event => app
            .snapshot
            .events
            .last()
            .map(event_line)
            .unwrap_or_default(),
        _ => Line::raw(""),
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
    let mut spans = Vec::new();
    let mut hints = keymap::hints(app.context());
    // The global keys (help, quit) first: on a narrow screen they are the ones still seen.
    let global = hints.iter().filter(|h| h.2).count();
    hints.rotate_right(global);
    spans.push(Span::styled(
        format!(
            " {} │ {:.1} s │ {} │ {}{} │ replans {} │ collisions {} │",
            s.mission_name,
            s.t_s,
            s.speed,
            state,
            if s.break_on_replan {
                " (break on replan)"
            } else {
                ""
            },
            s.replans,
            s.collisions
        ),
        Style::new().add_modifier(Modifier::BOLD),
    ));
    for (label, help, _) in hints {
        spans.push(Span::styled(
            format!(" {label}"),
            Style::new().add_modifier(Modifier::BOLD),
        ));
        spans.push(Span::raw(format!(" {help}")));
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

pub fn help(app: &App, area: Rect, buf: &mut Buffer) {
    Clear.render(area, buf);
    let block = titled(" Keys (esc or ? closes) ");
    let inner = block.inner(area);
    block.render(area, buf);
    let mut lines = Vec::new();
    let contexts = [
        Context::Global,
        Context::Live,
        Context::Fault,
        Context::History,
        Context::Picker,
        Context::Prompt,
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
    let columns = if lines.len() > usize::from(inner.height) {
        2
    } else {
        1
    };
    let per_column = lines.len().div_ceil(columns);
    let areas =
        Layout::horizontal(vec![Constraint::Ratio(1, columns as u32); columns]).split(inner);
    for (c, column) in areas.iter().enumerate() {
        let chunk: Vec<Line> = lines
            .iter()
            .skip(c * per_column)
            .take(per_column)
            .cloned()
            .collect();
        Paragraph::new(chunk).render(*column, buf);
    }
}
