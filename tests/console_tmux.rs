//! End to end: the real `agv` binary under tmux, driven by keys as an operator over SSH
//! would, its screen read back with `capture-pane`. Skipped (with a notice) where tmux is not
//! installed, unless `AGV_REQUIRE_TMUX=1` (CI sets it), which makes a missing tmux a failure.

mod common;

use common::tmux::{tmux_present, Session};

#[test]
fn an_injected_fault_silences_a_robot_and_the_history_shows_the_replan() {
    if !tmux_present() {
        return;
    }
    let console = Session::start("wide", 200, 60, "console --paused --speed 8");
    let screen = console.capture_until("console", |s| s.contains("Robots (1-9 selects)"));
    assert!(screen.contains("Test A · shopfloor"), "{screen}");
    assert!(screen.contains("paused"), "{screen}");
    assert!(screen.contains("R1 online"), "{screen}");

    console.keys(&["f"]);
    let screen = console.capture();
    assert!(screen.contains("fault mode: cursor on node 35"), "{screen}");
    console.keys(&["Space", "j", "Space"]);
    let screen = console.capture();
    assert!(screen.contains("selected {35, 36}"), "{screen}");
    console.keys(&["Enter"]);
    let screen = console.capture();
    assert!(
        screen.contains("injected zone Z1 = {35, 36} (persistent)"),
        "{screen}"
    );
    assert!(screen.contains('░'), "the zone is outlined:\n{screen}");

    // Resume: R1 drives into the zone and goes silent.
    console.keys(&["Space"]);
    let screen = console.capture_until("lost robot", |s| {
        s.contains("R1 lost ") && s.contains("fault F1 =")
    });
    assert!(screen.contains("R1 lost at node"), "{screen}");
    assert!(
        screen.contains('■') || screen.contains('✕'),
        "faulted nodes drawn:\n{screen}"
    );
    // Colours as tmux re-encodes them (16-colour palette: 1 red, 2 green): a faulted node
    // (locked, so a square) in red, an unfaulted one in green.
    let coloured = console.capture_with(&["-e"]);
    assert!(coloured.contains("[38;5;1m■"), "a red faulted node");
    assert!(coloured.contains("[38;5;2m●"), "a green unfaulted node");

    console.keys(&["Space", "["]);
    let screen = console.capture();
    assert!(screen.contains("old plans dim, new bright"), "{screen}");
    console.keys(&["["; 80]);
    let screen = console.capture();
    assert!(screen.contains("replan #1 (1/"), "{screen}");
    assert!(
        screen.contains("cause: R1 lost (Communication)"),
        "{screen}"
    );

    console.keys(&["q"]);
    let screen = console.capture_until("exit", |s| s.contains("console-exited-"));
    assert!(screen.contains("console-exited-0"), "{screen}");
    assert!(
        !screen.contains("Robots (1-9 selects)"),
        "the terminal is restored:\n{screen}"
    );
}

#[test]
fn the_default_console_runs_test_a_at_80x24_and_quits_cleanly() {
    if !tmux_present() {
        return;
    }
    let console = Session::start("small", 80, 24, "");
    let first = console.capture_until("console", |s| s.contains("robot status"));
    assert!(first.contains("Test A"), "{first}");
    assert!(first.contains("running"), "{first}");
    for robot in ["R1", "R2", "R3"] {
        assert!(first.contains(robot), "{robot}:\n{first}");
    }
    // The robots move: their rows change as the run goes on.
    let later = console.capture_until("moving robots", |s| {
        let rows = |s: &str| -> Vec<String> {
            s.lines()
                .filter(|l| l.starts_with('R'))
                .map(str::to_string)
                .collect()
        };
        rows(s) != rows(&first)
    });
    assert!(later.contains("mm/s"), "{later}");
    console.keys(&["q"]);
    let screen = console.capture_until("exit", |s| s.contains("console-exited-"));
    assert!(screen.contains("console-exited-0"), "{screen}");
}
