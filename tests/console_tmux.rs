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
    assert!(screen.contains("fault mode: cursor on n35"), "{screen}");
    console.keys(&["Space", "j", "Space"]);
    let screen = console.capture();
    assert!(screen.contains("selected {n35, n36}"), "{screen}");
    console.keys(&["Enter"]);
    let screen = console.capture();
    assert!(
        screen.contains("injected zone Z1 = {n35, n36} (persistent)"),
        "{screen}"
    );
    assert!(screen.contains('░'), "the zone is outlined:\n{screen}");

    // Resume: R1 drives into the zone and goes silent.
    console.keys(&["Space"]);
    let screen = console.capture_until("lost robot", |s| {
        s.contains("R1 lost ") && s.contains("fault F1 =")
    });
    assert!(screen.contains("R1 lost at n"), "{screen}");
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
    assert!(screen.contains("old plans ┄┄, new ━━"), "{screen}");
    console.keys(&["["; 80]);
    let screen = console.capture();
    assert!(screen.contains("replan #1 (1/"), "{screen}");
    assert!(
        screen.contains("cause: R1 lost (Communication)"),
        "{screen}"
    );

    console.keys(&["Escape", "q"]);
    console.capture_until("the quit question", |s| {
        s.contains("quit? the embedded fleet")
    });
    console.keys(&["y"]);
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
    console.capture_until("the quit question", |s| {
        s.contains("quit? the embedded fleet")
    });
    console.keys(&["y"]);
    let screen = console.capture_until("exit", |s| s.contains("console-exited-"));
    assert!(screen.contains("console-exited-0"), "{screen}");
}

/// A shift at the SSH default size: a zone injected, the lost robot's alarm, the log scrolled
/// back to the loss and read whole, one robot held and the others planned around it, and `R`
/// asking before it restarts.
#[test]
fn an_operator_shift_at_80x24() {
    if !tmux_present() {
        return;
    }
    let console = Session::start("shift", 80, 24, "console --paused --speed 8");
    console.capture_until("console", |s| s.contains("robot status"));
    console.keys(&["f", "Space", "j", "Space", "Enter"]);
    console.capture_until("the zone", |s| s.contains("injected zone Z1 = {n35, n36}"));
    console.keys(&["Space"]);
    let screen = console.capture_until("the loss alarm", |s| {
        s.contains("ALARM #1") && s.contains("R1 lost at n")
    });
    assert!(
        screen.contains(" ALARM 1 "),
        "the status bar counts it:\n{screen}"
    );
    console.keys(&["Space"]);
    console.capture_until("paused", |s| s.contains(" paused "));

    // The log, scrolled back event by event to the loss (the selected row starts with `>`).
    console.keys(&["Tab"]);
    let selected = |s: &str| {
        s.lines()
            .find(|l| l.starts_with("│>"))
            .unwrap_or_default()
            .to_string()
    };
    let mut found = false;
    for _ in 0..40 {
        let screen = console.capture_until("the log", |s| s.contains("Events "));
        if selected(&screen).contains("Communication R1 lost at n") {
            found = true;
            break;
        }
        console.keys(&["k"]);
    }
    assert!(found, "the loss event reached by scrolling back");
    console.keys(&["Enter"]);
    let full = console.capture_until("the event in full", |s| {
        s.contains("Event (enter or esc closes)")
    });
    assert!(full.contains("fault F1 = {n35"), "{full}");
    assert!(full.contains("entry {n"), "the whole text:\n{full}");
    console.keys(&["Escape", "Escape", "a"]);
    console.capture_until("acknowledged", |s| !s.contains(" ALARM 1 "));

    // R2 held: the operator's event, a replan the operator caused, R2 marked held.
    console.keys(&["2", "p"]);
    let held = console.capture_until("R2 held", |s| s.contains("online held"));
    assert!(held.contains("R2 online held"), "{held}");
    console.keys(&["Escape", "["]);
    let replan = console.capture_until("the operator's replan", |s| {
        s.contains("cause: asked by the operator")
    });
    assert!(replan.contains("changed:"), "{replan}");
    console.keys(&["Escape", "Tab", "End"]);
    let log = console.capture_until("the hold in the log", |s| {
        s.contains("operator: R2 held at")
    });
    assert!(log.contains("(asked by the operator)"), "{log}");

    // R asks first; n keeps the run.
    console.keys(&["Tab", "R"]);
    console.capture_until("the restart question", |s| s.contains("restart Test A?"));
    console.keys(&["n"]);
    let kept = console.capture_until("the run kept", |s| !s.contains("restart Test A?"));
    assert!(kept.contains("R2 online held"), "the run goes on:\n{kept}");
    console.keys(&["q"]);
    console.capture_until("the quit question", |s| {
        s.contains("quit? the embedded fleet")
    });
    console.keys(&["y"]);
    let screen = console.capture_until("exit", |s| s.contains("console-exited-"));
    assert!(screen.contains("console-exited-0"), "{screen}");
}
