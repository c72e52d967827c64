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
    /// Replays: scrub simulated time back or forward.
    ScrubBack,
    ScrubForward,
    /// The shell listed `missions/*.toml` for the picker (or could not).
    MissionsListed(Result<Vec<PathBuf>, String>),
}
