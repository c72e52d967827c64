//! The one key table: which key does what in which context. `action_for` reads it to turn a
//! key into an [`Action`], the help screen prints it, the status bar's hints come from it and
//! the README's key table is checked against it, so none of them can drift from the others.

use super::action::{Action, Direction};
use crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

/// A key as the table names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Key {
    Char(char),
    Ctrl(char),
    Enter,
    Esc,
    Backspace,
    Up,
    Down,
    Left,
    Right,
}

impl Key {
    /// The table's key for a terminal key press (releases and repeats of other kinds are none).
    pub fn from_event(event: KeyEvent) -> Option<Self> {
        if event.kind == KeyEventKind::Release {
            return None;
        }
        let ctrl = event.modifiers.contains(KeyModifiers::CONTROL);
        Some(match event.code {
            KeyCode::Char(c) if ctrl => Key::Ctrl(c.to_ascii_lowercase()),
            KeyCode::Char(c) => Key::Char(c),
            KeyCode::Enter => Key::Enter,
            KeyCode::Esc => Key::Esc,
            KeyCode::Backspace => Key::Backspace,
            KeyCode::Up => Key::Up,
            KeyCode::Down => Key::Down,
            KeyCode::Left => Key::Left,
            KeyCode::Right => Key::Right,
            _ => return None,
        })
    }
}

/// Where a binding applies. `Global` bindings apply in every context but a prompt.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Context {
    Global,
    /// The running (or paused) fleet.
    Live,
    /// Choosing nodes for an injected fault zone.
    Fault,
    /// Stepping through the replans of the run.
    History,
    /// The mission picker.
    Picker,
    /// Typing a number (a period, a station).
    Prompt,
    /// The help screen.
    Help,
    /// A recording being replayed (`agv replay`).
    Replay,
}

impl Context {
    pub fn title(self) -> &'static str {
        match self {
            Context::Global => "everywhere",
            Context::Live => "running fleet",
            Context::Fault => "fault mode (f)",
            Context::History => "replan history ([)",
            Context::Picker => "mission picker (m)",
            Context::Prompt => "typing a number",
            Context::Help => "help (?)",
            Context::Replay => "replay (agv replay)",
        }
    }
}

pub struct Binding {
    pub context: Context,
    pub keys: &'static [Key],
    /// How the help screen and the hints write the keys.
    pub label: &'static str,
    pub help: &'static str,
    /// Shown in the status bar's hints.
    pub hint: bool,
    pub action: fn(Key) -> Action,
}

const fn bind(
    context: Context,
    keys: &'static [Key],
    label: &'static str,
    help: &'static str,
    hint: bool,
    action: fn(Key) -> Action,
) -> Binding {
    Binding {
        context,
        keys,
        label,
        help,
        hint,
        action,
    }
}

use Context as C;
use Key as K;

const DIGITS: &[Key] = &[
    K::Char('1'),
    K::Char('2'),
    K::Char('3'),
    K::Char('4'),
    K::Char('5'),
    K::Char('6'),
    K::Char('7'),
    K::Char('8'),
    K::Char('9'),
];

const NUMBER_CHARS: &[Key] = &[
    K::Char('0'),
    K::Char('1'),
    K::Char('2'),
    K::Char('3'),
    K::Char('4'),
    K::Char('5'),
    K::Char('6'),
    K::Char('7'),
    K::Char('8'),
    K::Char('9'),
    K::Char('.'),
];

fn typed(key: Key) -> Action {
    match key {
        Key::Char(c) => Action::Type(c),
        _ => Action::Erase,
    }
}

fn robot(key: Key) -> Action {
    match key {
        Key::Char(c) => Action::SelectRobot(c.to_digit(10).unwrap_or(0)),
        _ => Action::Back,
    }
}

/// Every binding, in the order the help screen lists them (one row each, so it reads as a table).
#[rustfmt::skip]
pub const BINDINGS: &[Binding] = &[
    bind(C::Global, &[K::Char('q'), K::Ctrl('c')], "q / ctrl-c", "quit", true, |_| Action::Quit),
    bind(C::Global, &[K::Char('?')], "?", "help", true, |_| Action::ToggleHelp),
    bind(C::Global, &[K::Char('i')], "i", "node ids on or off", false, |_| Action::ToggleNodeIds),
    bind(C::Live, &[K::Char(' ')], "space", "pause / resume", true, |_| Action::TogglePause),
    bind(C::Live, &[K::Char('.')], ".", "one control cycle (80 ms), paused", false, |_| Action::StepCycle),
    bind(C::Live, &[K::Char('s')], "s", "run to the next plan step, paused", false, |_| Action::StepToNextPlanStep),
    bind(C::Live, &[K::Char('+'), K::Char('=')], "+", "faster (0.25x .. 64x, max)", false, |_| Action::Faster),
    bind(C::Live, &[K::Char('-')], "-", "slower", false, |_| Action::Slower),
    bind(C::Live, &[K::Char('f')], "f", "fault mode: inject a fault zone", true, |_| Action::EnterFaultMode),
    bind(C::Live, &[K::Char('r')], "r", "replan now", false, |_| Action::ForceReplan),
    bind(C::Live, &[K::Char('b')], "b", "break on replan on or off", false, |_| Action::ToggleBreakOnReplan),
    bind(C::Live, &[K::Char('[')], "[", "replan history (the last replan)", true, |_| Action::HistoryBack),
    bind(C::Live, DIGITS, "1-9", "select a robot: its packet, fault, timers", false, robot),
    bind(C::Live, &[K::Char('t')], "t", "send the selected robot to a station", false, |_| Action::AskStation),
    bind(C::Live, &[K::Char('e')], "e", "events pane on or off (small screens)", false, |_| Action::ToggleEvents),
    bind(C::Live, &[K::Char('m')], "m", "mission picker", true, |_| Action::OpenMissionPicker),
    bind(C::Live, &[K::Char('R')], "R", "restart the mission", false, |_| Action::Restart),
    bind(C::Live, &[K::Esc], "esc", "deselect the robot", false, |_| Action::Back),
    bind(C::Fault, &[K::Left, K::Char('h')], "<- / h", "cursor to the nearest node left", true, |_| Action::MoveCursor(Direction::Left)),
    bind(C::Fault, &[K::Down, K::Char('j')], "v / j", "cursor to the nearest node below", false, |_| Action::MoveCursor(Direction::Down)),
    bind(C::Fault, &[K::Up, K::Char('k')], "^ / k", "cursor to the nearest node above", false, |_| Action::MoveCursor(Direction::Up)),
    bind(C::Fault, &[K::Right, K::Char('l')], "-> / l", "cursor to the nearest node right", false, |_| Action::MoveCursor(Direction::Right)),
    bind(C::Fault, &[K::Char(' ')], "space", "add / remove the node under the cursor", true, |_| Action::ToggleNodeSelection),
    bind(C::Fault, &[K::Enter], "enter", "inject a persistent zone over the selection", true, |_| Action::InjectPersistentZone),
    bind(C::Fault, &[K::Char('p')], "p", "inject a sporadic zone (asks its period)", true, |_| Action::AskSporadicPeriod),
    bind(C::Fault, &[K::Char('x')], "x", "clear the injected zones", true, |_| Action::ClearInjectedZones),
    bind(C::Fault, &[K::Esc], "esc", "leave fault mode", true, |_| Action::Back),
    bind(C::History, &[K::Char('[')], "[", "previous replan", true, |_| Action::HistoryBack),
    bind(C::History, &[K::Char(']')], "]", "next replan", true, |_| Action::HistoryForward),
    bind(C::History, &[K::Esc], "esc", "back to live", true, |_| Action::Back),
    bind(C::Picker, &[K::Up, K::Char('k')], "^ / k", "previous mission", true, |_| Action::PickerUp),
    bind(C::Picker, &[K::Down, K::Char('j')], "v / j", "next mission", true, |_| Action::PickerDown),
    bind(C::Picker, &[K::Enter], "enter", "load it (with its fault file) and start", true, |_| Action::PickerChoose),
    bind(C::Picker, &[K::Esc], "esc", "keep the current run", true, |_| Action::Back),
    bind(C::Prompt, NUMBER_CHARS, "0-9 .", "type the number", true, typed),
    bind(C::Prompt, &[K::Backspace], "backspace", "erase", false, typed),
    bind(C::Prompt, &[K::Enter], "enter", "confirm", true, |_| Action::Submit),
    bind(C::Prompt, &[K::Esc, K::Ctrl('c')], "esc", "cancel", true, |_| Action::Back),
    bind(C::Help, &[K::Esc, K::Char('?')], "esc / ?", "close help", true, |_| Action::ToggleHelp),
    bind(C::Replay, &[K::Char('<'), K::Char(',')], "<", "back 5 s of recorded time", true, |_| Action::ScrubBack),
    bind(C::Replay, &[K::Char('>')], ">", "forward 5 s of recorded time", true, |_| Action::ScrubForward),
];

/// The action `key` means in `context`: the context's own bindings first, then (outside a
/// prompt) the global ones, then (in a replay) the replay's, on top of the live ones.
pub fn action_for(context: Context, replay: bool, key: Key) -> Option<Action> {
    let mut order = vec![context];
    if context != Context::Prompt {
        order.push(Context::Global);
    }
    if replay && context == Context::Live {
        order.insert(0, Context::Replay);
    }
    order.into_iter().find_map(|c| {
        BINDINGS
            .iter()
            .find(|b| b.context == c && b.keys.contains(&key))
            .map(|b| (b.action)(key))
    })
}

/// The status bar's hints for a context: `(keys, what, global)`, the context's own first.
pub fn hints(context: Context) -> Vec<(&'static str, &'static str, bool)> {
    let mut hints: Vec<_> = BINDINGS
        .iter()
        .filter(|b| b.hint && b.context == context)
        .map(|b| (b.label, short(b.help), false))
        .collect();
    if !matches!(context, Context::Prompt | Context::Help) {
        hints.extend(
            BINDINGS
                .iter()
                .filter(|b| b.hint && b.context == Context::Global)
                .map(|b| (b.label, short(b.help), true)),
        );
    }
    hints
}

/// The key table as Markdown, for the README (a test checks the README holds it verbatim).
pub fn markdown_table() -> String {
    let mut out = String::from("| where | keys | what it does |\n|---|---|---|\n");
    for b in BINDINGS {
        out.push_str(&format!(
            "| {} | `{}` | {} |\n",
            b.context.title(),
            b.label,
            b.help
        ));
    }
    out
}

/// The first words of a help text, up to its first colon or parenthesis.
fn short(help: &'static str) -> &'static str {
    let end = help.find([':', '(']).unwrap_or(help.len());
    help[..end].trim_end()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_key_means_two_things_in_one_context() {
        for (i, a) in BINDINGS.iter().enumerate() {
            for b in &BINDINGS[i + 1..] {
                if a.context == b.context {
                    for key in a.keys {
                        assert!(!b.keys.contains(key), "{key:?} twice in {:?}", a.context);
                    }
                }
            }
        }
    }

    #[test]
    fn the_context_wins_over_the_global_keys() {
        assert_eq!(
            action_for(Context::Fault, false, Key::Char(' ')),
            Some(Action::ToggleNodeSelection)
        );
        assert_eq!(
            action_for(Context::Live, false, Key::Char(' ')),
            Some(Action::TogglePause)
        );
        assert_eq!(
            action_for(Context::Fault, false, Key::Char('q')),
            Some(Action::Quit)
        );
        // A prompt takes digits, not the global keys; ctrl-c cancels it.
        assert_eq!(action_for(Context::Prompt, false, Key::Char('q')), None);
        assert_eq!(
            action_for(Context::Prompt, false, Key::Char('7')),
            Some(Action::Type('7'))
        );
        assert_eq!(
            action_for(Context::Live, false, Key::Char('3')),
            Some(Action::SelectRobot(3))
        );
        assert_eq!(action_for(Context::Live, false, Key::Char('<')), None);
        assert_eq!(
            action_for(Context::Live, true, Key::Char('<')),
            Some(Action::ScrubBack)
        );
    }
}
