//! The console model, below both of its shells: what an operator sees of a central
//! (`snapshot`), the central's events in the console's words (`events`), the console link's
//! wire format (`wire`: JSON lines, hello, state, commands) and the feed that builds that
//! state from a running central (`feed`). The terminal UI (`tui`) draws it, embedded or
//! attached; the central's process (`net`) serves it. Neither shell imports the other.

pub mod alarms;
pub mod events;
pub mod feed;
pub mod log;
pub mod record;
pub mod snapshot;
pub mod wire;

/// The event log keeps this many lines (a long shift's worth: hours of a busy fleet, some
/// tens of megabytes); past it the oldest go.
pub const MAX_EVENTS: usize = 200_000;
/// The console link's state line carries this many of the newest events.
pub const WIRE_EVENTS: usize = 500;
/// The replan history keeps this many replans.
pub const MAX_HISTORY: usize = 500;
