//! Full console frames at 200x60 into ratatui's `TestBackend`: Test A with an injected zone,
//! 12 s in (a mapped fault, locked nodes, three robots and their paths, a full event log).

use agv_supervisor::console::snapshot::Speed;
use agv_supervisor::map::NodeId;
use agv_supervisor::tui::app::App;
use agv_supervisor::tui::view::{view, Palette};
use agv_supervisor::tui::{Engine, EngineCommand, Setup};
use ratatui::backend::TestBackend;
use ratatui::Terminal;
use std::path::Path;
use std::sync::Arc;

fn main() {
    divan::main();
}

/// The console's engine on `mission` (under `missions/`), seed 1, paused, without the wall
/// clock in its texts.
fn engine(mission: &str) -> Engine {
    let setup = Setup {
        mission: Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("missions")
            .join(mission),
        faults: None,
        seed: 1,
        speed: Speed::Factor(1.0),
        paused: true,
    };
    Engine::new(&setup)
        .expect("the mission loads")
        .without_wall_clock()
}

/// Draws `app` into a 200x60 test terminal, once per iteration.
fn bench_frames(bencher: divan::Bencher, app: &App) {
    let mut terminal = Terminal::new(TestBackend::new(200, 60)).expect("test backend");
    bencher.bench_local(|| {
        terminal.draw(|frame| view(app, frame)).expect("draws");
    });
}

#[divan::bench(sample_count = 200)]
fn draw_frame_200x60(bencher: divan::Bencher) {
    let mut engine = engine("test-a.toml");
    let map = engine.world().central().map().clone();
    let nodes = [35, 36].map(|id| map.index_of(NodeId(id)).expect("node"));
    engine.apply(EngineCommand::InjectZone {
        nodes: nodes.to_vec(),
        period_s: None,
    });
    engine.run_until(12.0);
    let app = App::new(Arc::new(engine.snapshot()), Palette::TrueColor);
    bench_frames(bencher, &app);
}

/// The warehouse (687 nodes, eight robots and their paths) a minute in, at 200x60: the whole
/// map, and zoomed in four times following R3.
#[divan::bench(args = ["whole map", "zoomed, following R3"], sample_count = 100)]
fn draw_warehouse_200x60(bencher: divan::Bencher, view_kind: &str) {
    let mut engine = engine("scale/warehouse-shift.toml");
    engine.run_until(60.0);
    let mut app = App::new(Arc::new(engine.snapshot()), Palette::TrueColor);
    if view_kind != "whole map" {
        app.selected_robot = Some(agv_supervisor::mission::RobotId(3));
        app.map_view.zoom = 2;
        app.map_view.follow = app.selected_robot;
    }
    bench_frames(bencher, &app);
}
