//! One full console frame at 200x60 into ratatui's `TestBackend`: Test A with an injected zone,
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

#[divan::bench(sample_count = 200)]
fn draw_frame_200x60(bencher: divan::Bencher) {
    let setup = Setup {
        mission: Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/test-a.toml"),
        faults: None,
        seed: 1,
        speed: Speed::Factor(1.0),
        paused: true,
    };
    let mut engine = Engine::new(&setup)
        .expect("Test A loads")
        .without_wall_clock();
    let map = engine.world().central().map().clone();
    let nodes = [35, 36].map(|id| map.index_of(NodeId(id)).expect("node"));
    engine.apply(EngineCommand::InjectZone {
        nodes: nodes.to_vec(),
        period_s: None,
    });
    engine.run_until(12.0);
    let app = App::new(Arc::new(engine.snapshot()), Palette::TrueColor);
    let mut terminal = Terminal::new(TestBackend::new(200, 60)).expect("test backend");
    bencher.bench_local(|| {
        terminal.draw(|frame| view(&app, frame)).expect("draws");
    });
}
