//! The operator console without a terminal: `update` as a pure function of key sequences, the
//! engine's commands, and the screens drawn into ratatui's `TestBackend` (insta text snapshots,
//! plus style checks on node and robot cells, which text snapshots cannot see).

use agv_supervisor::console::snapshot::Speed;
use agv_supervisor::map::{Map, NodeId, NodeIdx};
use agv_supervisor::mission::RobotId;
use agv_supervisor::supervise::communication::NodeState;
use agv_supervisor::tui::action::Action;
use agv_supervisor::tui::app::{receive, update, App, Effect, Mode};
use agv_supervisor::tui::keymap::{action_for, Key, BINDINGS};
use agv_supervisor::tui::view::{
    label_room, map_inner_area, node_glyph, view, Palette, Projection, LOCKED_GLYPH,
};
use agv_supervisor::tui::{Engine, EngineCommand, Setup};
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::layout::{Position, Rect};
use ratatui::style::{Color, Modifier};
use ratatui::Terminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn mission(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("missions")
        .join(name)
}

fn new_engine(name: &str) -> Engine {
    let setup = Setup {
        mission: mission(name),
        faults: None,
        seed: 1,
        speed: Speed::Factor(1.0),
        paused: true,
    };
    Engine::new(&setup).expect("loads").without_wall_clock()
}

fn nodes(map: &Map, ids: &[u32]) -> Vec<NodeIdx> {
    ids.iter()
        .map(|&id| map.index_of(NodeId(id)).expect("node on the map"))
        .collect()
}

/// Test A, seed 1, with the operator's zone over nodes 35 and 36 from t = 0: R1 drives into
/// it, goes silent at 7.36 s and the Communication Supervision maps fault F1.
fn faulted_test_a(until_s: f64) -> Engine {
    let mut engine = new_engine("test-a.toml");
    let map = engine.world().central().map().clone();
    engine.apply(EngineCommand::InjectZone {
        nodes: nodes(&map, &[35, 36]),
        period_s: None,
    });
    engine.run_until(until_s);
    engine
}

fn app(engine: &mut Engine, palette: Palette) -> App {
    App::new(Arc::new(engine.snapshot()), palette)
}

/// Feeds keys through the key table and `update`, collecting the effects.
fn press(app: &mut App, keys: &[Key]) -> Vec<Effect> {
    let mut effects = Vec::new();
    for &key in keys {
        if let Some(action) = action_for(app.context(), app.snapshot.replay, key) {
            effects.extend(update(app, action));
        }
    }
    effects
}

fn chars(text: &str) -> Vec<Key> {
    text.chars().map(Key::Char).collect()
}

fn render(app: &App, width: u16, height: u16) -> Buffer {
    let mut terminal = Terminal::new(TestBackend::new(width, height)).expect("test backend");
    terminal.draw(|frame| view(app, frame)).expect("draws");
    terminal.backend().buffer().clone()
}

fn text(buffer: &Buffer) -> String {
    let area = buffer.area;
    let mut out = String::new();
    for y in area.top()..area.bottom() {
        let mut line = String::new();
        for x in area.left()..area.right() {
            line.push_str(buffer[(x, y)].symbol());
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// The screen cell of a node on a `width` x `height` console.
fn node_cell(app: &App, map: &Map, node: NodeIdx, width: u16, height: u16) -> Position {
    let inner = map_inner_area(app, Rect::new(0, 0, width, height));
    let (x, y) = Projection::new(map, inner, label_room(app.show_ids)).cell(map.position(node));
    Position::new(x, y)
}

fn injected_ids(effects: &[Effect], map: &Map) -> Option<(Vec<u32>, Option<f64>)> {
    effects.iter().find_map(|e| match e {
        Effect::Engine(EngineCommand::InjectZone { nodes, period_s }) => {
            let mut ids: Vec<u32> = nodes.iter().map(|n| map.id(*n).0).collect();
            ids.sort_unstable();
            Some((ids, *period_s))
        }
        _ => None,
    })
}

// ---- update as a pure function ----

#[test]
fn fault_mode_injects_a_zone_over_the_selected_nodes() {
    let mut engine = new_engine("test-a.toml");
    let map = engine.world().central().map().clone();
    let mut app = app(&mut engine, Palette::Ansi16);
    assert!(press(&mut app, &[Key::Char('f')]).is_empty());
    assert_eq!(app.mode, Mode::Fault);
    // The cursor starts on R1's next node (35); j jumps to the nearest node below (36).
    assert_eq!(map.id(app.cursor), NodeId(35));
    press(&mut app, &chars(" j "));
    assert_eq!(map.id(app.cursor), NodeId(36));
    assert_eq!(app.selection.len(), 2);
    let effects = press(&mut app, &[Key::Enter]);
    assert_eq!(injected_ids(&effects, &map), Some((vec![35, 36], None)));
    assert_eq!(app.mode, Mode::Live);
    assert!(app.selection.is_empty());
}

#[test]
fn a_node_selected_twice_is_deselected_and_an_empty_selection_injects_nothing() {
    let mut engine = new_engine("test-a.toml");
    let mut app = app(&mut engine, Palette::Ansi16);
    press(&mut app, &chars("f  "));
    assert!(app.selection.is_empty());
    assert!(press(&mut app, &[Key::Enter]).is_empty());
    assert!(app
        .message
        .as_deref()
        .unwrap_or("")
        .contains("no node selected"));
    assert_eq!(app.mode, Mode::Fault);
}

#[test]
fn a_sporadic_zone_asks_for_its_period_and_refuses_a_bad_one() {
    let mut engine = new_engine("test-a.toml");
    let map = engine.world().central().map().clone();
    let mut app = app(&mut engine, Palette::Ansi16);
    press(&mut app, &chars("f p"));
    assert!(matches!(app.mode, Mode::Prompt { .. }));
    // Letters are not part of a number: the prompt ignores them (and `q` does not quit).
    press(&mut app, &chars("qx"));
    assert!(!app.quit);
    assert!(press(&mut app, &chars("..")).is_empty());
    assert!(
        press(&mut app, &[Key::Enter]).is_empty(),
        "\"..\" is no period"
    );
    assert!(matches!(app.mode, Mode::Prompt { .. }));
    press(&mut app, &[Key::Backspace, Key::Backspace]);
    press(&mut app, &chars("2.5"));
    let effects = press(&mut app, &[Key::Enter]);
    assert_eq!(injected_ids(&effects, &map), Some((vec![35], Some(2.5))));
    assert_eq!(app.mode, Mode::Live);
}

#[test]
fn speed_steps_up_and_down_the_ladder() {
    let mut engine = new_engine("test-a.toml");
    let mut app = app(&mut engine, Palette::Ansi16);
    let effects = press(&mut app, &chars("++"));
    assert_eq!(app.speed, Speed::Factor(4.0));
    assert_eq!(
        effects.last(),
        Some(&Effect::Engine(EngineCommand::SetSpeed(Speed::Factor(4.0))))
    );
    press(&mut app, &chars("++++++++"));
    assert_eq!(app.speed, Speed::Max);
    press(&mut app, &chars(&"-".repeat(20)));
    assert_eq!(app.speed, Speed::Factor(0.25));
}

#[test]
fn the_picker_switches_mission_and_a_bad_file_keeps_the_run() {
    let mut engine = new_engine("test-a.toml");
    let mut app = app(&mut engine, Palette::Ansi16);
    assert_eq!(press(&mut app, &chars("m")), vec![Effect::ListMissions]);
    assert_eq!(app.mode, Mode::Picker);
    let listed = vec![
        mission("fault-mission.toml"),
        mission("test-a.toml"),
        mission("test-b.toml"),
    ];
    update(&mut app, Action::MissionsListed(Ok(listed)));
    assert_eq!(
        app.picker_index, 1,
        "the picker opens on the current mission"
    );
    assert!(
        press(&mut app, &[Key::Char('j'), Key::Enter]).is_empty(),
        "asks first"
    );
    let effects = press(&mut app, &[Key::Char('y')]);
    assert_eq!(
        effects,
        vec![Effect::Engine(EngineCommand::LoadMission(mission(
            "test-b.toml"
        )))]
    );
    assert_eq!(app.mode, Mode::Live);

    engine.apply(EngineCommand::LoadMission(mission("test-b.toml")));
    assert_eq!(engine.snapshot().mission_name, "Test B");

    let bad = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/invalid/duplicate-robot.toml");
    engine.apply(EngineCommand::LoadMission(bad));
    let snapshot = engine.snapshot();
    assert_eq!(snapshot.mission_name, "Test B", "the run goes on");
    let message = snapshot.message.expect("the error is shown");
    assert!(message.contains("duplicate-robot.toml"), "{message}");
}

#[test]
fn history_steps_back_and_forward_through_the_replans() {
    // R1's loss at 7.4 s, its return from the zone at 21 s, then the first intervention of
    // the Planning Supervision.
    let mut engine = faulted_test_a(26.0);
    let mut app = app(&mut engine, Palette::Ansi16);
    let len = app.snapshot.history.len();
    assert!(len >= 3, "{len} replans");
    press(&mut app, &chars("["));
    assert_eq!(app.mode, Mode::History(len - 1));
    press(&mut app, &chars("[["));
    assert_eq!(app.mode, Mode::History(len - 3));
    press(&mut app, &chars("]"));
    assert_eq!(app.mode, Mode::History(len - 2));
    press(&mut app, &chars(&"[".repeat(len + 5)));
    assert_eq!(app.mode, Mode::History(0), "stops at the first");
    press(&mut app, &[Key::Esc]);
    assert_eq!(app.mode, Mode::Live);

    let mut fresh = new_engine("test-a.toml");
    let mut empty = App::new(Arc::new(fresh.snapshot()), Palette::Ansi16);
    press(&mut empty, &chars("["));
    assert_eq!(empty.mode, Mode::Live);
    assert_eq!(empty.message.as_deref(), Some("no replan yet"));
}

#[test]
fn a_robot_is_sent_to_a_station_and_a_station_that_does_not_exist_is_refused() {
    let mut engine = new_engine("test-a.toml");
    engine.run_until(2.0);
    let mut app = app(&mut engine, Palette::Ansi16);
    press(&mut app, &chars("9"));
    assert_eq!(app.message.as_deref(), Some("no robot R9 in this mission"));
    press(&mut app, &chars("2t99"));
    let effects = press(&mut app, &[Key::Enter]);
    assert_eq!(
        effects,
        vec![Effect::Engine(EngineCommand::SendToStation {
            robot: RobotId(2),
            station: 99
        })]
    );
    let replans = engine.snapshot().replans;
    engine.apply(EngineCommand::SendToStation {
        robot: RobotId(2),
        station: 99,
    });
    let snapshot = engine.snapshot();
    assert!(snapshot.message.unwrap().contains("no station S99"));
    assert_eq!(snapshot.replans, replans);

    engine.apply(EngineCommand::SendToStation {
        robot: RobotId(2),
        station: 5,
    });
    let snapshot = engine.snapshot();
    assert_eq!(snapshot.message, None);
    assert_eq!(snapshot.replans, replans + 1, "replanned at once");
    let r2 = snapshot.robot(RobotId(2)).unwrap();
    let station_5 = snapshot.map.station_node(agv_supervisor::map::StationId(5));
    assert_eq!(r2.goals.len(), 3, "{:?}", r2.goals);
    assert_eq!(
        r2.goals.get(1).copied(),
        station_5,
        "before its rest station"
    );
    let last = snapshot.history.last().unwrap();
    assert_eq!(last.cause, "asked by the operator");
}

#[test]
fn random_keys_in_every_mode_never_panic() {
    let mut engine = faulted_test_a(9.0);
    let mut app = app(&mut engine, Palette::Ansi16);
    let mut keys: Vec<Key> = BINDINGS
        .iter()
        .flat_map(|b| b.keys.iter().copied())
        .collect();
    keys.retain(|k| !matches!(k, Key::Char('q') | Key::Ctrl('c')));
    keys.extend([Key::Char('z'), Key::Char('Q'), Key::Char('0'), Key::Left]);
    // A fixed linear congruential sequence: the same keys every run.
    let mut state: u64 = 7;
    for i in 0..3000 {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let key = keys[(state >> 33) as usize % keys.len()];
        for effect in press(&mut app, &[key]) {
            if let Effect::Engine(command) = effect {
                if !matches!(command, EngineCommand::StepToNextPlanStep) {
                    engine.apply(command);
                }
            }
        }
        if i % 50 == 0 {
            receive(&mut app, Arc::new(engine.snapshot()));
        }
        let _ = render(&app, 80, 24);
    }
}

// ---- the engine ----

#[test]
fn the_same_commands_at_the_same_times_give_the_same_run() {
    let a = faulted_test_a(15.0).snapshot();
    let b = faulted_test_a(15.0).snapshot();
    assert_eq!(a.events, b.events);
    assert_eq!(a.robots, b.robots);
    assert_eq!(a.history, b.history);
}

#[test]
fn an_injected_zone_silences_a_robot_that_enters_it_and_clearing_it_lets_it_back() {
    let mut engine = faulted_test_a(12.0);
    let snapshot = engine.snapshot();
    let r1 = snapshot.robot(RobotId(1)).unwrap();
    assert_eq!(r1.status.name(), "lost");
    assert!(r1.association.is_some(), "associated with the mapped fault");
    let map = &snapshot.map;
    let states = &snapshot.node_states;
    let n35 = nodes(map, &[35])[0];
    assert_eq!(states[n35.index()], NodeState::Faulted);
    assert!(snapshot
        .events
        .iter()
        .any(|e| e.text.contains("R1 lost at n34") && e.text.contains("fault F1")));
    assert_eq!(snapshot.zones.len(), 1);
    assert!(snapshot.zones[0].injected && snapshot.zones[0].active);

    engine.apply(EngineCommand::ClearInjectedZones);
    engine.run_until(25.0);
    let snapshot = engine.snapshot();
    assert!(snapshot.zones.is_empty());
    assert_eq!(snapshot.robot(RobotId(1)).unwrap().status.name(), "online");
}

#[test]
fn stepping_runs_one_control_cycle_or_to_the_next_plan_step() {
    let mut engine = new_engine("test-a.toml");
    engine.apply(EngineCommand::StepCycle);
    let t1 = engine.time_s();
    engine.apply(EngineCommand::StepCycle);
    let t2 = engine.time_s();
    assert!((t2 - t1 - 0.08).abs() < 1e-6, "{t1} -> {t2}");
    let before: Vec<usize> = engine.snapshot().robots.iter().map(|r| r.step).collect();
    engine.apply(EngineCommand::StepToNextPlanStep);
    let after: Vec<usize> = engine.snapshot().robots.iter().map(|r| r.step).collect();
    assert_ne!(before, after);
    assert!(engine.snapshot().paused);
}

#[test]
fn a_forced_replan_is_recorded_as_the_operators() {
    let mut engine = new_engine("test-a.toml");
    engine.run_until(3.0);
    engine.apply(EngineCommand::ForceReplan);
    engine.run_until(3.2);
    let snapshot = engine.snapshot();
    assert_eq!(snapshot.replans, 1);
    assert_eq!(snapshot.history[0].cause, "asked by the operator");
    assert!(snapshot
        .events
        .iter()
        .any(|e| e.text.starts_with("replan #1 (asked by the operator)")));
}

// ---- screens ----

#[test]
fn main_screen_80x24() {
    let mut engine = faulted_test_a(12.0);
    let app = app(&mut engine, Palette::Ansi16);
    let buffer = render(&app, 80, 24);
    insta::assert_snapshot!("main_80x24", text(&buffer));
}

#[test]
fn main_screen_160x48() {
    let mut engine = faulted_test_a(12.0);
    let app = app(&mut engine, Palette::Ansi16);
    let buffer = render(&app, 160, 48);
    insta::assert_snapshot!("main_160x48", text(&buffer));
}

#[test]
fn fault_mode_screen() {
    let mut engine = new_engine("test-a.toml");
    let mut app = app(&mut engine, Palette::Ansi16);
    press(&mut app, &chars("f j l"));
    let buffer = render(&app, 80, 24);
    insta::assert_snapshot!("fault_mode_80x24", text(&buffer));
    // The selection is drawn reversed, the cursor in brackets.
    let map = app.snapshot.map.clone();
    for id in [35, 36] {
        let at = node_cell(&app, &map, nodes(&map, &[id])[0], 80, 24);
        assert!(
            buffer[at].modifier.contains(Modifier::REVERSED),
            "node {id} selected"
        );
    }
    let cursor = node_cell(&app, &map, app.cursor, 80, 24);
    assert_eq!(buffer[(cursor.x - 1, cursor.y)].symbol(), "[");
}

#[test]
fn help_screen() {
    let mut engine = new_engine("test-a.toml");
    let mut app = app(&mut engine, Palette::Ansi16);
    press(&mut app, &chars("?"));
    let screen = text(&render(&app, 160, 48));
    insta::assert_snapshot!("help_160x48", screen.clone());
    // Scrolled page by page, help shows every binding, at 160x48 and at 80x24.
    for (width, height) in [(160, 48), (80, 24)] {
        let mut app = App::new(app.snapshot.clone(), Palette::Ansi16);
        press(&mut app, &chars("?"));
        let mut seen = String::new();
        for _ in 0..40 {
            seen.push_str(&text(&render(&app, width, height)).replace(['│', '\n'], " "));
            press(&mut app, &[Key::Char('j'), Key::Char('j'), Key::Char('j')]);
        }
        let seen: String = seen.split_whitespace().collect::<Vec<_>>().join(" ");
        for binding in BINDINGS
            .iter()
            .filter(|b| b.context != agv_supervisor::tui::keymap::Context::Replay)
        {
            assert!(
                seen.contains(binding.help),
                "{width}x{height}: {} missing",
                binding.help
            );
        }
    }
}

#[test]
fn history_screen_shows_the_replan_a_loss_caused() {
    let mut engine = faulted_test_a(12.0);
    let mut app = app(&mut engine, Palette::Ansi16);
    let len = app.snapshot.history.len();
    press(&mut app, &chars(&"[".repeat(len)));
    assert_eq!(app.mode, Mode::History(0));
    let buffer = render(&app, 160, 48);
    let screen = text(&buffer);
    assert!(screen.contains("replan #1"), "{screen}");
    assert!(screen.contains("R1 lost"), "{screen}");
    insta::assert_snapshot!("history_160x48", screen);
}

#[test]
fn node_and_robot_cells_carry_their_colours() {
    for palette in [Palette::Ansi16, Palette::TrueColor] {
        let mut engine = faulted_test_a(12.0);
        let app = app(&mut engine, palette);
        let buffer = render(&app, 160, 48);
        let snapshot = app.snapshot.clone();
        let map = &snapshot.map;
        // A lost robot is drawn where the central last saw it.
        let robot_cells: Vec<Position> = snapshot
            .robots
            .iter()
            .map(|r| {
                let inner = map_inner_area(&app, Rect::new(0, 0, 160, 48));
                let pose = if r.status.name() == "lost" {
                    r.last_seen_pose
                } else {
                    r.pose
                };
                let (x, y) = Projection::new(map, inner, label_room(true)).cell(pose.position());
                Position::new(x, y)
            })
            .collect();
        // And its true pose as a ghost.
        let ghost_cells: Vec<Position> = snapshot
            .robots
            .iter()
            .filter(|r| r.status.name() == "lost")
            .map(|r| {
                let inner = map_inner_area(&app, Rect::new(0, 0, 160, 48));
                let (x, y) = Projection::new(map, inner, label_room(true)).cell(r.pose.position());
                Position::new(x, y)
            })
            .collect();
        let mut seen = std::collections::BTreeSet::new();
        for (i, state) in snapshot.node_states.iter().enumerate() {
            let node = NodeIdx(i as u32);
            let at = node_cell(&app, map, node, 160, 48);
            // A robot (and its arrow) drawn over a node hides it.
            if robot_cells
                .iter()
                .any(|r| r.y == at.y && (r.x == at.x || r.x + 1 == at.x))
                || ghost_cells.contains(&at)
            {
                continue;
            }
            let cell = &buffer[at];
            let glyph = if snapshot.locked.contains(&node) {
                LOCKED_GLYPH
            } else {
                node_glyph(*state)
            };
            assert_eq!(cell.symbol(), glyph, "node {}", map.id(node));
            assert_eq!(
                cell.fg,
                palette.node(*state),
                "node {} {state:?}",
                map.id(node)
            );
            seen.insert(*state);
        }
        for state in [
            NodeState::Faulted,
            NodeState::Unfaulted,
            NodeState::NotMapped,
        ] {
            assert!(seen.contains(&state), "{state:?} drawn");
        }
        if palette == Palette::Ansi16 {
            let n35 = node_cell(&app, map, nodes(map, &[35])[0], 160, 48);
            assert_eq!(buffer[n35].fg, Color::Red, "35 is faulted, red");
            assert_eq!(buffer[n35].symbol(), LOCKED_GLYPH, "and locked");
        }
        for (i, (robot, at)) in snapshot.robots.iter().zip(&robot_cells).enumerate() {
            let cell = &buffer[*at];
            assert_eq!(
                cell.symbol(),
                robot.id.0.to_string(),
                "R{} drawn",
                robot.id.0
            );
            assert_eq!(cell.bg, palette.robot(i));
        }
    }
}

#[test]
fn the_readme_key_table_is_the_key_table() {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
        .expect("README");
    let table = agv_supervisor::tui::keymap::markdown_table();
    assert!(
        readme.contains(&table),
        "README's key table differs; it should read:\n{table}"
    );
}

#[test]
fn a_recording_replays_and_scrubs() {
    use agv_supervisor::tui::replay::Replay;
    use agv_supervisor::tui::shell::Driven;
    let dir = std::env::temp_dir().join(format!("agv-replay-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let record = dir.join("test-g.jsonl");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_agv"))
        .args(["run", "--mission"])
        .arg(mission("test-g.toml"))
        .arg("--record")
        .arg(&record)
        .stdout(std::process::Stdio::null())
        .status()
        .expect("agv runs");
    assert!(status.success());
    let mut replay = Replay::load(&record, None, None).expect("loads");
    let start = replay.snapshot();
    assert!(start.replay && start.robots.len() == 3);
    replay.apply(EngineCommand::Scrub { by_s: 30.0 });
    let later = replay.snapshot();
    assert!((later.t_s - 30.0).abs() < 1e-9);
    // The recorded events in the live console's words.
    assert!(
        later.events.iter().any(|e| e.text.contains(" lost at n")),
        "{:?}",
        later.events
    );
    assert!(later
        .events
        .iter()
        .any(|e| e.text.starts_with("replan #1 (")));
    assert!(later.replans >= 1, "{} replans", later.replans);
    assert!(
        later.history[0].cause.contains("lost"),
        "{}",
        later.history[0].cause
    );
    assert_ne!(start.robots[0].pose, later.robots[0].pose, "R1 moved");
    replay.apply(EngineCommand::Scrub { by_s: -100.0 });
    assert_eq!(replay.snapshot().t_s, 0.0);
    replay.apply(EngineCommand::ForceReplan);
    assert!(replay.snapshot().message.is_some(), "refused, not ignored");
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- a shift's console: the log, alarms, per-robot control, sizes, large maps ----

fn receive_from(app: &mut App, engine: &mut Engine) {
    receive(app, Arc::new(engine.snapshot()));
}

fn apply_effects(engine: &mut Engine, effects: Vec<Effect>) {
    for effect in effects {
        if let Effect::Engine(command) = effect {
            engine.apply(command);
        }
    }
}

/// The log scrolled back stays on its event while the run goes on, and a filter narrows it
/// to one robot's events; Enter shows the selected event whole.
#[test]
fn event_log_scrolled_back_and_filtered() {
    for (width, height) in [(80, 24), (120, 40)] {
        let mut engine = faulted_test_a(26.0);
        let mut app = app(&mut engine, Palette::Ansi16);
        press(&mut app, &[Key::Tab]);
        assert_eq!(app.context(), agv_supervisor::tui::keymap::Context::Log);
        press(&mut app, &chars("kkkk"));
        let held = app.log.selected(&app.snapshot.events).unwrap().clone();
        engine.run_until(40.0);
        receive_from(&mut app, &mut engine);
        assert_eq!(
            app.log.selected(&app.snapshot.events),
            Some(&held),
            "new events do not move the view"
        );
        insta::assert_snapshot!(
            format!("log_scrolled_{width}x{height}"),
            text(&render(&app, width, height))
        );
        press(&mut app, &chars("/r1 comm"));
        press(&mut app, &[Key::Enter]);
        assert!(!app.log.is_empty());
        insta::assert_snapshot!(
            format!("log_filtered_{width}x{height}"),
            text(&render(&app, width, height))
        );
        for k in 0..app.log.len() {
            let e = app.log.back_from_newest(&app.snapshot.events, k).unwrap();
            assert!(e.text.to_lowercase().contains("r1"), "{}", e.text);
        }
        // The loss, found with the filter and opened in full.
        while !app
            .log
            .selected(&app.snapshot.events)
            .is_some_and(|e| e.text.starts_with("R1 lost at"))
        {
            let before = app.log.back;
            press(&mut app, &[Key::Char('k')]);
            assert_ne!(before, app.log.back, "the loss is in the filtered log");
        }
        press(&mut app, &[Key::Enter]);
        assert!(app.log.open);
        let screen = text(&render(&app, width, height));
        assert!(
            screen.contains("Event (enter or esc closes)") && screen.contains("{n23, n34}"),
            "the loss in full:\n{screen}"
        );
        insta::assert_snapshot!(format!("log_event_open_{width}x{height}"), screen);
    }
}

/// A loss raises an alarm that shows in the status bar until acknowledged; the alarm list
/// keeps it, acknowledged.
#[test]
fn an_alarm_is_raised_and_acknowledged() {
    for (width, height) in [(80, 24), (120, 40)] {
        let mut engine = faulted_test_a(12.0);
        let mut app = app(&mut engine, Palette::Ansi16);
        assert_eq!(app.snapshot.alarms.len(), 1);
        let alarm = &app.snapshot.alarms[0];
        assert_eq!(alarm.kind.name(), "lost");
        assert_eq!(alarm.robot, Some(RobotId(1)));
        let raised = text(&render(&app, width, height));
        assert!(raised.contains(" ALARM 1 "), "{raised}");
        insta::assert_snapshot!(format!("alarm_raised_{width}x{height}"), raised);
        let effects = press(&mut app, &chars("a"));
        apply_effects(&mut engine, effects);
        receive_from(&mut app, &mut engine);
        assert!(app.snapshot.alarms[0].acknowledged_s.is_some());
        press(&mut app, &chars("A"));
        let listed = text(&render(&app, width, height));
        assert!(!listed.contains(" ALARM 1 "), "{listed}");
        assert!(listed.contains("ack 12 s"), "{listed}");
        insta::assert_snapshot!(format!("alarm_acknowledged_{width}x{height}"), listed);
    }
}

/// The replan history at the SSH default size: the cause, the robots whose plans changed
/// and each one's nodes before and after; old plans dotted on the map.
#[test]
fn replan_history_shows_changed_robots_before_and_after() {
    for (width, height) in [(80, 24), (120, 40)] {
        let mut engine = faulted_test_a(12.0);
        let mut app = app(&mut engine, Palette::Ansi16);
        press(&mut app, &chars("["));
        let screen = text(&render(&app, width, height));
        assert!(
            screen.contains("cause: R1 lost (Communication)"),
            "{screen}"
        );
        assert!(screen.contains("changed: R2, R3"), "{screen}");
        assert!(
            screen.contains("R2 before") && screen.contains("R2 after"),
            "{screen}"
        );
        insta::assert_snapshot!(format!("history_{width}x{height}"), screen);
    }
}

/// Below 80x24 the console says it is too small instead of drawing labels on the wrong rows.
#[test]
fn a_terminal_too_small_says_so() {
    let mut engine = faulted_test_a(1.0);
    let app = app(&mut engine, Palette::Ansi16);
    for (width, height) in [(79, 24), (80, 23), (60, 20)] {
        let screen = text(&render(&app, width, height));
        assert!(screen.contains("terminal too small"), "{width}x{height}");
        assert!(
            screen.contains(&format!("{width}x{height} here")),
            "{screen}"
        );
    }
    insta::assert_snapshot!("too_small_60x20", text(&render(&app, 60, 20)));
    assert!(!text(&render(&app, 80, 24)).contains("too small"));
}

/// The warehouse (687 nodes) zoomed in twice and following R3: R3 stays in the middle of
/// the map pane as it drives; node ids drop out where they would collide.
#[test]
fn the_warehouse_map_zoomed_in_and_following_a_robot() {
    let mut engine = new_engine("scale/warehouse-shift.toml");
    engine.run_until(60.0);
    for (width, height) in [(80, 24), (120, 40)] {
        let mut app = app(&mut engine, Palette::Ansi16);
        press(&mut app, &chars("3zzF"));
        assert_eq!(app.map_view.follow, Some(RobotId(3)));
        assert_eq!(app.map_view.zoom, 2);
        let screen = text(&render(&app, width, height));
        assert!(screen.contains("zoom 4x following R3"), "{screen}");
        // R3 is drawn near the middle of the map pane.
        let inner = map_inner_area(&app, Rect::new(0, 0, width, height));
        let buffer = render(&app, width, height);
        let r3 = (inner.top()..inner.bottom())
            .flat_map(|y| (inner.left()..inner.right()).map(move |x| (x, y)))
            .find(|&(x, y)| buffer[(x, y)].symbol() == "3" && buffer[(x, y)].bg != Color::Reset)
            .unwrap_or_else(|| panic!("R3 drawn:\n{screen}"));
        let centre = (
            inner.left() + inner.width / 2,
            inner.top() + inner.height / 2,
        );
        assert!(
            r3.0.abs_diff(centre.0) <= 4 && r3.1.abs_diff(centre.1) <= 2,
            "{r3:?} near {centre:?}"
        );
        insta::assert_snapshot!(format!("warehouse_follow_{width}x{height}"), screen);
    }
}

/// A held robot stays on its node while the others are planned around it and go on; each
/// of the operator's actions is an event with the operator as its cause.
#[test]
fn a_held_robot_stays_and_the_others_are_planned_around_it() {
    let mut engine = new_engine("test-a.toml");
    engine.run_until(3.0);
    let r2 = engine.snapshot().robot(RobotId(2)).unwrap().node;
    let mut app = app(&mut engine, Palette::Ansi16);
    let effects = press(&mut app, &chars("2p"));
    assert_eq!(
        effects,
        vec![Effect::Engine(EngineCommand::HoldRobot(RobotId(2)))]
    );
    apply_effects(&mut engine, effects);
    let snapshot = engine.snapshot();
    assert!(snapshot.robot(RobotId(2)).unwrap().held);
    let held = snapshot
        .events
        .iter()
        .find(|e| e.text.starts_with("operator: R2 held at"))
        .expect("the hold is an event");
    assert_eq!(held.module.name(), "Operator");
    assert!(snapshot.history.last().unwrap().cause == "asked by the operator");
    // Long after the others are done: a hold is the operator's, not a deadlock.
    engine.run_until(400.0);
    let snapshot = engine.snapshot();
    assert!(!snapshot.over, "the run waits for the held robot");
    assert_eq!(snapshot.robot(RobotId(2)).unwrap().node, r2, "R2 stays");
    for other in [RobotId(1), RobotId(3)] {
        assert!(
            snapshot.robot(other).unwrap().done,
            "{other} finished around the held R2"
        );
    }
    assert_eq!(snapshot.collisions, 0);
    receive_from(&mut app, &mut engine);
    let effects = press(&mut app, &chars("p"));
    assert_eq!(
        effects,
        vec![Effect::Engine(EngineCommand::ReleaseRobot(RobotId(2)))]
    );
    apply_effects(&mut engine, effects);
    engine.run_until(800.0);
    let snapshot = engine.snapshot();
    assert!(
        snapshot.robot(RobotId(2)).unwrap().done,
        "released, R2 finishes: {:?}",
        snapshot.events.iter().rev().take(6).collect::<Vec<_>>()
    );
    assert!(snapshot
        .events
        .iter()
        .any(|e| e.text == "operator: R2 released"));
}

/// `R`, `q` with the embedded fleet running and loading a mission ask first; `n` keeps the
/// run. Prompts say what they refused.
#[test]
fn destructive_keys_ask_first_and_prompts_explain_refusals() {
    let mut engine = new_engine("test-a.toml");
    let mut app = app(&mut engine, Palette::Ansi16);
    assert!(press(&mut app, &chars("R")).is_empty());
    assert!(matches!(app.mode, Mode::Confirm { .. }));
    assert!(text(&render(&app, 80, 24)).contains("restart Test A?"));
    assert!(press(&mut app, &chars("n")).is_empty());
    assert_eq!(app.mode, Mode::Live);
    assert_eq!(
        press(&mut app, &chars("Ry")),
        vec![Effect::Engine(EngineCommand::Restart)]
    );
    press(&mut app, &chars("q"));
    assert!(!app.quit, "asked first");
    press(&mut app, &[Key::Esc]);
    press(&mut app, &[Key::Ctrl('c'), Key::Ctrl('c')]);
    assert!(app.quit, "ctrl-c twice quits");

    let mut app = App::new(Arc::new(engine.snapshot()), Palette::Ansi16);
    press(&mut app, &chars("2t1.5"));
    press(&mut app, &[Key::Enter]);
    let message = app.message.clone().unwrap_or_default();
    assert!(message.contains("not a station number"), "{message}");
    press(&mut app, &[Key::Esc, Key::Esc]);
    press(&mut app, &chars("f p0"));
    press(&mut app, &[Key::Enter]);
    let message = app.message.clone().unwrap_or_default();
    assert!(message.contains("a period above 0 s"), "{message}");
}

/// The stuck-robot alarm: a robot broken down on the floor completes no step, and the
/// watchdog's alarm reaches the console's alarms.
#[test]
fn a_robot_that_stops_making_steps_raises_the_stuck_alarm() {
    let mut engine = new_engine("test-a.toml");
    engine.run_until(20.0);
    engine.break_down(RobotId(2)).expect("R2 breaks down");
    engine.run_until(200.0);
    let snapshot = engine.snapshot();
    let stuck = snapshot
        .alarms
        .iter()
        .find(|a| a.kind.name() == "stuck")
        .expect("a stuck alarm");
    assert_eq!(stuck.robot, Some(RobotId(2)));
    assert!(stuck.text.contains("no step for"), "{}", stuck.text);
}

/// `agv run --record` of the warehouse, two runs; `agv replay` reads the header, draws the
/// warehouse it names (not the shop floor), offers the second run, and says when the map
/// file has changed since or cannot be found.
#[test]
fn a_warehouse_recording_replays_on_the_warehouse() {
    use agv_supervisor::tui::replay::Replay;
    use agv_supervisor::tui::shell::Driven;
    let dir = std::env::temp_dir().join(format!("agv-replay-wh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // The mission and its map copied, so the map can be changed after the recording.
    std::fs::create_dir_all(dir.join("maps")).unwrap();
    std::fs::create_dir_all(dir.join("missions")).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::copy(
        root.join("maps/warehouse.xml"),
        dir.join("maps/warehouse.xml"),
    )
    .unwrap();
    let mission_text = std::fs::read_to_string(mission("scale/warehouse-shift.toml"))
        .unwrap()
        .replace("../../maps/warehouse.xml", "../maps/warehouse.xml");
    std::fs::write(dir.join("missions/shift.toml"), mission_text).unwrap();
    let record = dir.join("shift.jsonl");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_agv"))
        .args(["run", "--mission"])
        .arg(dir.join("missions/shift.toml"))
        .args(["--runs", "2", "--record"])
        .arg(&record)
        .stdout(std::process::Stdio::null())
        .status()
        .expect("agv runs");
    assert!(status.success());
    let mut replay = Replay::load(&record, None, Some(2)).expect("loads run 2");
    assert!(
        replay.notice().contains("its SHA-256 matches"),
        "{}",
        replay.notice()
    );
    assert!(
        replay.notice().contains("run 2 of 2"),
        "{}",
        replay.notice()
    );
    let snapshot = replay.snapshot();
    assert_eq!(snapshot.map.name, "warehouse");
    assert_eq!(snapshot.map.node_count(), 687);
    assert_eq!(snapshot.seed, 2);
    assert_eq!(snapshot.robots.len(), 8);
    replay.apply(EngineCommand::Scrub { by_s: 60.0 });
    let later = replay.snapshot();
    assert!(
        later.robots.iter().all(|r| r.step > 1 && r.steps > r.step),
        "{:?}",
        later
            .robots
            .iter()
            .map(|r| (r.step, r.steps))
            .collect::<Vec<_>>()
    );
    let mut app = App::new(Arc::new(replay.snapshot()), Palette::Ansi16);
    for (width, height) in [(80, 24), (120, 40)] {
        let screen = text(&render(&app, width, height));
        assert!(
            screen
                .contains("replay Warehouse shift run 2/2 (map as recorded) · warehouse · seed 2"),
            "{screen}"
        );
        insta::assert_snapshot!(format!("replay_warehouse_{width}x{height}"), screen);
    }
    // Live-only keys are refused with a message.
    for key in ["f", "r", "m", "p"] {
        assert!(press(&mut app, &chars(key)).is_empty());
        let message = app.message.clone().unwrap_or_default();
        assert!(
            message.starts_with("a replay shows a recorded run"),
            "{key}: {message}"
        );
        assert_eq!(app.mode, Mode::Live);
    }
    assert!(Replay::load(&record, None, Some(3))
        .err()
        .is_some_and(|e| e.to_string().contains("runs 1 to 2")));
    // The map changed since the recording: said, not hidden.
    let mut xml = std::fs::read_to_string(dir.join("maps/warehouse.xml")).unwrap();
    xml.push_str("<!-- edited -->\n");
    std::fs::write(dir.join("maps/warehouse.xml"), xml).unwrap();
    let changed = Replay::load(&record, None, None).expect("loads");
    assert!(
        changed.notice().contains("CHANGED since the recording"),
        "{}",
        changed.notice()
    );
    // Gone: the error says where it looked and how to name it.
    std::fs::remove_file(dir.join("maps/warehouse.xml")).unwrap();
    let gone = Replay::load(&record, None, None)
        .err()
        .expect("no map")
        .to_string();
    assert!(
        gone.contains("is not found") && gone.contains("--map"),
        "{gone}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
