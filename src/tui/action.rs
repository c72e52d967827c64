//! The operator's intents (and the shell's answer to one of them, the mission list): the
//! closed set of things `update` handles. Keys become actions through the one table in
//! `keymap`; the engine's snapshots arrive through `app::receive`.

use std::path::PathBuf;

/// A compass direction on the screen (up is -Y on the map, thesis Fig. 3.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    Up,
    Down,
    Left,
    Right,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    Quit,
    ToggleHelp,
    TogglePause,
    StepCycle,
    StepToNextPlanStep,
    Faster,
    Slower,
    OpenMissionPicker,
    Restart,
    EnterFaultMode,
    MoveCursor(Direction),
    ToggleNodeSelection,
    InjectPersistentZone,
    AskSporadicPeriod,
    ClearInjectedZones,
    /// `esc`: leave the mode, the prompt or the selection.
    Back,
    ForceReplan,
    ToggleBreakOnReplan,
    HistoryBack,
    HistoryForward,
    SelectRobot(u32),
    AskStation,
    ToggleNodeIds,
    ToggleEvents,
    PickerUp,
    PickerDown,
    PickerChoose,
    /// A character typed into a prompt.
    Type(char),
    Erase,
    Submit,
    /// Tab: the event log takes the keys, or gives them back.
    ToggleLogFocus,
    /// Older (> 0) or newer by this many events.
    LogScroll(isize),
    /// A page older (`true`) or newer.
    LogPage(bool),
    LogOldest,
    LogNewest,
    AskLogFilter,
    /// The next warning or alarm, older (`true`) or newer.
    LogJump(bool),
    /// The selected event in full, or closed again.
    LogOpen,
    AcknowledgeAlarms,
    OpenAlarms,
    /// Hold the selected robot at its node, or release it.
    ToggleHoldRobot,
    /// Ask before withdrawing the selected robot to its rest station.
    AskWithdraw,
    EnterMapView,
    Pan(Direction),
    /// Zoom in (`true`) or out.
    Zoom(bool),
    ResetView,
    ToggleFollow,
    /// Fault mode: ask for a node id to put the cursor on.
    AskGotoNode,
    ClearZoneAtCursor,
    /// Yes to the question asked.
    Confirm,
    /// Help: scroll by this many lines.
    HelpScroll(i16),
    /// Replays: scrub simulated time back or forward.
    ScrubBack,
    ScrubForward,
    /// The shell listed `missions/*.toml` for the picker (or could not).
    MissionsListed(Result<Vec<PathBuf>, String>),
}
