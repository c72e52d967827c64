//! The supervisor event log as the console keeps it: every event of the run, in order, each
//! with how much it asks of the operator (`Severity`). The log is shared between the engine
//! that appends and the UI that draws a snapshot of it, so it is kept in sealed chunks behind
//! `Arc`s: a snapshot copies a list of chunk pointers, not the events, and a run of hours
//! keeps its whole log (bounded by `MAX_EVENTS`, memory, not by a screenful).

use super::snapshot::{EventLine, Module};
use std::sync::Arc;

/// Events per sealed chunk.
const CHUNK: usize = 1024;

/// How much an event asks of the operator, lowest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub enum Severity {
    /// Progress: steps, goals, plans made as planned.
    #[default]
    Info,
    /// The supervision intervened (a replan, a lock, a robot heard again).
    Notice,
    /// Something went wrong that the system handles (a loss, a failed plan, Recovery Mode).
    Warning,
    /// The operator must look (`console::alarms`): it stays until acknowledged.
    Alarm,
}

impl Severity {
    /// One cell, so severity reads without colour too.
    pub fn glyph(self) -> &'static str {
        match self {
            Severity::Info => " ",
            Severity::Notice => "·",
            Severity::Warning => "▲",
            Severity::Alarm => "!",
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Severity::Info => "info",
            Severity::Notice => "notice",
            Severity::Warning => "warning",
            Severity::Alarm => "alarm",
        }
    }

    /// The severity `name` names (the wire's and the record's word for it).
    pub fn from_name(name: &str) -> Option<Self> {
        [
            Severity::Info,
            Severity::Notice,
            Severity::Warning,
            Severity::Alarm,
        ]
        .into_iter()
        .find(|s| s.name() == name)
    }

    /// The severity an event of `module` has when nothing says more: the supervision's own
    /// work is a notice, the floor's and the mission's progress information.
    pub fn of_module(module: Module) -> Self {
        match module {
            Module::Planning | Module::Communication | Module::Recovery | Module::Operator => {
                Severity::Notice
            }
            Module::Planner | Module::Mission | Module::Sim => Severity::Info,
        }
    }
}

/// The whole run's events, oldest first; cheap to clone.
#[derive(Clone, Debug, Default)]
pub struct EventLog {
    chunks: Vec<Arc<Vec<EventLine>>>,
    len: usize,
    /// Events dropped from the front to stay within `MAX_EVENTS`.
    dropped: usize,
}

impl EventLog {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// How many of the oldest events were let go to bound memory.
    pub fn dropped(&self) -> usize {
        self.dropped
    }

    pub fn push(&mut self, event: EventLine) {
        match self.chunks.last_mut() {
            Some(last) if last.len() < CHUNK => Arc::make_mut(last).push(event),
            _ => self.chunks.push(Arc::new(vec![event])),
        }
        self.len += 1;
        if self.len > super::MAX_EVENTS && self.chunks.len() > 1 {
            let first = self.chunks.remove(0);
            self.len -= first.len();
            self.dropped += first.len();
        }
    }

    pub fn get(&self, i: usize) -> Option<&EventLine> {
        let first = self.chunks.first().map_or(0, |c| c.len());
        if i < first {
            return self.chunks.first().and_then(|c| c.get(i));
        }
        // Every chunk but the first and the last is full.
        let rest = i - first;
        self.chunks.get(1 + rest / CHUNK)?.get(rest % CHUNK)
    }

    pub fn last(&self) -> Option<&EventLine> {
        self.chunks.last().and_then(|c| c.last())
    }

    pub fn iter(&self) -> impl DoubleEndedIterator<Item = &EventLine> + '_ {
        self.chunks.iter().flat_map(|c| c.iter())
    }
}

impl From<Vec<EventLine>> for EventLog {
    fn from(events: Vec<EventLine>) -> Self {
        let mut log = Self::new();
        for event in events {
            log.push(event);
        }
        log
    }
}

impl PartialEq for EventLog {
    fn eq(&self, other: &Self) -> bool {
        self.len == other.len && self.iter().eq(other.iter())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(i: usize) -> EventLine {
        EventLine::new(i as f64, Module::Mission, format!("event {i}"))
    }

    /// Indexing crosses chunk boundaries, and a clone taken before more events are pushed
    /// keeps what it saw.
    #[test]
    fn the_log_indexes_across_chunks_and_a_clone_is_a_snapshot() {
        let mut log = EventLog::new();
        for i in 0..2500 {
            log.push(line(i));
        }
        let before = log.clone();
        log.push(line(2500));
        assert_eq!(before.len(), 2500);
        assert_eq!(log.len(), 2501);
        for i in [0, 1023, 1024, 2047, 2048, 2500] {
            assert_eq!(log.get(i).unwrap().text, format!("event {i}"));
        }
        assert!(log.get(2501).is_none());
        assert_eq!(before.last().unwrap().text, "event 2499");
        assert_eq!(log.iter().next_back().unwrap().text, "event 2500");
    }

    /// Past `MAX_EVENTS` the oldest chunk goes, and the count of what went is kept.
    #[test]
    fn the_log_is_bounded_and_counts_what_it_let_go() {
        let mut log = EventLog::new();
        for i in 0..crate::console::MAX_EVENTS + 10 {
            log.push(line(i));
        }
        assert!(log.len() <= crate::console::MAX_EVENTS);
        assert_eq!(log.len() + log.dropped(), crate::console::MAX_EVENTS + 10);
        assert_eq!(log.get(0).unwrap().text, format!("event {}", log.dropped()));
    }
}
