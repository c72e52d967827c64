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
    Tab,
    PageUp,
    PageDown,
    Home,
    End,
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
            KeyCode::Tab | KeyCode::BackTab => Key::Tab,
            KeyCode::PageUp => Key::PageUp,
            KeyCode::PageDown => Key::PageDown,
            KeyCode::Home => Key::Home,
            KeyCode::End => Key::End,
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
    /// Typing a number (a period, a station, a node id).
    Prompt,
    /// The event log has the keys (Tab).
    Log,
    /// Typing the event log's filter (`/` in the log).
    Filter,
    /// The map has the keys: zoom, pan, follow (`z`).
    MapView,
    /// The alarm list (`A`).
    Alarms,
    /// A yes-or-no question before something that cannot be undone.
    Confirm,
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
            Context::Log => "event log (tab)",
            Context::Filter => "typing a log filter (/)",
            Context::MapView => "map view (z)",
            Context::Alarms => "alarm list (A)",
            Context::Confirm => "asked to confirm",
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
    /// The status bar's word for it, if it is hinted there.
    pub hint: Option<&'static str>,
    pub action: fn(Key) -> Action,
}

const fn bind(
    context: Context,
    keys: &'static [Key],
    label: &'static str,
    help: &'static str,
    hint: Option<&'static str>,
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
    bind(C::Global, &[K::Char('?')], "?", "help (every key)", Some("help"), |_| Action::ToggleHelp),
    bind(C::Global, &[K::Char('q'), K::Ctrl('c')], "q / ctrl-c", "quit (asks first while an embedded fleet runs)", Some("quit"), |_| Action::Quit),
    bind(C::Global, &[K::Tab], "tab", "event log: focus it or give the keys back", Some("log"), |_| Action::ToggleLogFocus),
    bind(C::Global, &[K::Char('a')], "a", "acknowledge every alarm", None, |_| Action::AcknowledgeAlarms),
    bind(C::Global, &[K::Char('A')], "A", "alarm list", None, |_| Action::OpenAlarms),
    bind(C::Global, &[K::Char('i')], "i", "node ids on or off", None, |_| Action::ToggleNodeIds),
    bind(C::Live, &[K::Char(' ')], "space", "pause / resume", Some("pause"), |_| Action::TogglePause),
    bind(C::Live, &[K::Char('.')], ".", "one control cycle (80 ms), paused", None, |_| Action::StepCycle),
    bind(C::Live, &[K::Char('s')], "s", "run to the next plan step, paused", None, |_| Action::StepToNextPlanStep),
    bind(C::Live, &[K::Char('+'), K::Char('=')], "+", "faster (0.25x .. 64x, max)", None, |_| Action::Faster),
    bind(C::Live, &[K::Char('-')], "-", "slower", None, |_| Action::Slower),
    bind(C::Live, &[K::Char('f')], "f", "fault mode: inject or clear a fault zone", Some("fault"), |_| Action::EnterFaultMode),
    bind(C::Live, &[K::Char('r')], "r", "replan now", None, |_| Action::ForceReplan),
    bind(C::Live, &[K::Char('b')], "b", "break on replan on or off", None, |_| Action::ToggleBreakOnReplan),
    bind(C::Live, &[K::Char('[')], "[", "replan history (the last replan)", Some("history"), |_| Action::HistoryBack),
    bind(C::Live, DIGITS, "1-9", "select a robot: its packet, fault, timers", Some("robot"), robot),
    bind(C::Live, &[K::Char('p')], "p", "pause / resume the selected robot (held at its node)", None, |_| Action::ToggleHoldRobot),
    bind(C::Live, &[K::Char('w')], "w", "withdraw the selected robot to its rest station", None, |_| Action::AskWithdraw),
    bind(C::Live, &[K::Char('t')], "t", "send the selected robot to a station", None, |_| Action::AskStation),
    bind(C::Live, &[K::Char('z')], "z", "map view: zoom, pan, follow", Some("map"), |_| Action::EnterMapView),
    bind(C::Live, &[K::Char('F')], "F", "follow the selected robot on the map (again: stop)", None, |_| Action::ToggleFollow),
    bind(C::Live, &[K::Char('e')], "e", "events pane on or off (small screens)", None, |_| Action::ToggleEvents),
    bind(C::Live, &[K::Char('m')], "m", "mission picker", None, |_| Action::OpenMissionPicker),
    bind(C::Live, &[K::Char('R')], "R", "restart the mission (asks first)", None, |_| Action::Restart),
    bind(C::Live, &[K::Esc], "esc", "deselect the robot", None, |_| Action::Back),
    bind(C::Fault, &[K::Left, K::Char('h')], "<- / h", "cursor to the nearest node on the left", Some("move"), |_| Action::MoveCursor(Direction::Left)),
    bind(C::Fault, &[K::Down, K::Char('j')], "v / j", "cursor to the nearest node below", None, |_| Action::MoveCursor(Direction::Down)),
    bind(C::Fault, &[K::Up, K::Char('k')], "^ / k", "cursor to the nearest node above", None, |_| Action::MoveCursor(Direction::Up)),
    bind(C::Fault, &[K::Right, K::Char('l')], "-> / l", "cursor to the nearest node on the right", None, |_| Action::MoveCursor(Direction::Right)),
    bind(C::Fault, &[K::Char('g')], "g", "cursor to a node by its id (asks it)", None, |_| Action::AskGotoNode),
    bind(C::Fault, &[K::Char(' ')], "space", "add / remove the node under the cursor", Some("select"), |_| Action::ToggleNodeSelection),
    bind(C::Fault, &[K::Enter], "enter", "inject a persistent zone over the selection", Some("inject"), |_| Action::InjectPersistentZone),
    bind(C::Fault, &[K::Char('p')], "p", "inject a sporadic zone (asks its period)", Some("sporadic"), |_| Action::AskSporadicPeriod),
    bind(C::Fault, &[K::Char('c')], "c", "clear the injected zone under the cursor", None, |_| Action::ClearZoneAtCursor),
    bind(C::Fault, &[K::Char('x')], "x", "clear every injected zone", None, |_| Action::ClearInjectedZones),
    bind(C::Fault, &[K::Esc], "esc", "leave fault mode", Some("back"), |_| Action::Back),
    bind(C::History, &[K::Char('[')], "[", "previous replan", Some("older"), |_| Action::HistoryBack),
    bind(C::History, &[K::Char(']')], "]", "next replan", Some("newer"), |_| Action::HistoryForward),
    bind(C::History, &[K::Esc], "esc", "back to live", Some("live"), |_| Action::Back),
    bind(C::Log, &[K::Up, K::Char('k')], "^ / k", "one event older", Some("older"), |_| Action::LogScroll(1)),
    bind(C::Log, &[K::Down, K::Char('j')], "v / j", "one event newer", None, |_| Action::LogScroll(-1)),
    bind(C::Log, &[K::PageUp], "pgup", "a page older", Some("page"), |_| Action::LogPage(true)),
    bind(C::Log, &[K::PageDown], "pgdn", "a page newer", None, |_| Action::LogPage(false)),
    bind(C::Log, &[K::Home], "home", "the oldest event", None, |_| Action::LogOldest),
    bind(C::Log, &[K::End], "end", "the newest event, and follow new ones", Some("newest"), |_| Action::LogNewest),
    bind(C::Log, &[K::Char('/')], "/", "filter by words: text, robot (R2), sub-module (comm), severity (alarm)", Some("filter"), |_| Action::AskLogFilter),
    bind(C::Log, &[K::Char('n')], "n", "the next older warning or alarm", None, |_| Action::LogJump(true)),
    bind(C::Log, &[K::Char('N')], "N", "the next newer warning or alarm", None, |_| Action::LogJump(false)),
    bind(C::Log, &[K::Enter], "enter", "the selected event in full (again: close)", Some("full"), |_| Action::LogOpen),
    bind(C::Log, &[K::Esc], "esc", "close the event, then give the keys back", None, |_| Action::Back),
    bind(C::Filter, &[], "text", "type the filter's words", Some("words"), typed),
    bind(C::Filter, &[K::Backspace], "backspace", "erase", None, typed),
    bind(C::Filter, &[K::Enter], "enter", "apply the filter (empty: every event)", Some("apply"), |_| Action::Submit),
    bind(C::Filter, &[K::Esc, K::Ctrl('c')], "esc", "keep the filter as it was", Some("cancel"), |_| Action::Back),
    bind(C::MapView, &[K::Left, K::Char('h')], "<- / h", "pan left", Some("pan"), |_| Action::Pan(Direction::Left)),
    bind(C::MapView, &[K::Down, K::Char('j')], "v / j", "pan down", None, |_| Action::Pan(Direction::Down)),
    bind(C::MapView, &[K::Up, K::Char('k')], "^ / k", "pan up", None, |_| Action::Pan(Direction::Up)),
    bind(C::MapView, &[K::Right, K::Char('l')], "-> / l", "pan right", None, |_| Action::Pan(Direction::Right)),
    bind(C::MapView, &[K::Char('z'), K::Char('+')], "z / +", "zoom in", Some("in"), |_| Action::Zoom(true)),
    bind(C::MapView, &[K::Char('Z'), K::Char('-')], "Z / -", "zoom out", Some("out"), |_| Action::Zoom(false)),
    bind(C::MapView, &[K::Char('F')], "F", "follow the selected robot (again: stop)", Some("follow"), |_| Action::ToggleFollow),
    bind(C::MapView, DIGITS, "1-9", "select a robot (and follow it while following)", None, robot),
    bind(C::MapView, &[K::Char('0')], "0", "the whole map again", None, |_| Action::ResetView),
    bind(C::MapView, &[K::Esc], "esc", "give the keys back (the view stays)", Some("back"), |_| Action::Back),
    bind(C::Alarms, &[K::Char('a')], "a", "acknowledge every alarm", Some("acknowledge"), |_| Action::AcknowledgeAlarms),
    bind(C::Alarms, &[K::Esc, K::Char('A')], "esc", "close the alarm list", Some("close"), |_| Action::Back),
    bind(C::Picker, &[K::Up, K::Char('k')], "^ / k", "previous mission", Some("up"), |_| Action::PickerUp),
    bind(C::Picker, &[K::Down, K::Char('j')], "v / j", "next mission", Some("down"), |_| Action::PickerDown),
    bind(C::Picker, &[K::Enter], "enter", "load it with its fault file (asks first)", Some("load"), |_| Action::PickerChoose),
    bind(C::Picker, &[K::Esc], "esc", "keep the current run", Some("cancel"), |_| Action::Back),
    bind(C::Prompt, NUMBER_CHARS, "0-9 .", "type the number", Some("number"), typed),
    bind(C::Prompt, &[K::Backspace], "backspace", "erase", None, typed),
    bind(C::Prompt, &[K::Enter], "enter", "confirm", Some("confirm"), |_| Action::Submit),
    bind(C::Prompt, &[K::Esc, K::Ctrl('c')], "esc", "cancel", Some("cancel"), |_| Action::Back),
    bind(C::Confirm, &[K::Char('y'), K::Enter, K::Ctrl('c')], "y / enter", "yes, do it", Some("yes"), |_| Action::Confirm),
    bind(C::Confirm, &[K::Char('n'), K::Esc], "n / esc", "no, keep things as they are", Some("no"), |_| Action::Back),
    bind(C::Help, &[K::Down, K::Char('j')], "v / j", "scroll down", Some("down"), |_| Action::HelpScroll(1)),
    bind(C::Help, &[K::Up, K::Char('k')], "^ / k", "scroll up", Some("up"), |_| Action::HelpScroll(-1)),
    bind(C::Help, &[K::PageDown, K::Char(' ')], "pgdn", "a page down", None, |_| Action::HelpScroll(10)),
    bind(C::Help, &[K::PageUp], "pgup", "a page up", None, |_| Action::HelpScroll(-10)),
    bind(C::Help, &[K::Esc, K::Char('?')], "esc / ?", "close help", Some("close"), |_| Action::ToggleHelp),
    bind(C::Replay, &[K::Char('<'), K::Char(',')], "<", "back 5 s of recorded time", Some("back 5 s"), |_| Action::ScrubBack),
    bind(C::Replay, &[K::Char('>')], ">", "forward 5 s of recorded time", Some("on 5 s"), |_| Action::ScrubForward),
];

/// The action `key` means in `context`: the context's own bindings first, then (outside a
/// prompt) the global ones, then (in a replay) the replay's, on top of the live ones.
pub fn action_for(context: Context, replay: bool, key: Key) -> Option<Action> {
    // The filter takes any character typed.
    if let (Context::Filter, Key::Char(c)) = (context, key) {
        return Some(Action::Type(c));
    }
    let mut order = vec![context];
    if !matches!(
        context,
        Context::Prompt | Context::Filter | Context::Confirm
    ) {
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
        .filter(|b| b.context == context)
        .filter_map(|b| b.hint.map(|hint| (b.label, hint, false)))
        .collect();
    if !matches!(
        context,
        Context::Prompt | Context::Filter | Context::Confirm | Context::Help
    ) {
        hints.extend(
            BINDINGS
                .iter()
                .filter(|b| b.context == Context::Global)
                .filter_map(|b| b.hint.map(|hint| (b.label, hint, true))),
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
