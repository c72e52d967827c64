//! The event log pane's state: how far back the operator has scrolled, the filter, and the
//! events it lets through. Pure: `refresh` takes the newest log; nothing here draws.
//!
//! The view is anchored on an event, not a row: scrolled back, new events do not move what
//! the operator reads (`back` grows with each new match); at `back == 0` it follows the newest.

use crate::console::log::{EventLog, Severity};
use crate::console::snapshot::EventLine;

#[derive(Clone, Debug, Default)]
pub struct LogView {
    /// Tab gave the log the keys.
    pub focused: bool,
    /// Matching events between the one selected and the newest: 0 follows the newest.
    pub back: usize,
    /// The filter as applied (space-separated words, all must match); empty lets all through.
    pub filter: String,
    /// The selected event shown whole.
    pub open: bool,
    /// Absolute indices (events dropped from the log's front included) of the matches.
    matches: Vec<usize>,
    /// The log's absolute length scanned for `matches`.
    scanned: usize,
}

/// Whether `event` passes every word of `filter`: a word matches the text, the sub-module's
/// name or the severity's name, ignoring case (`R2`, `comm`, `alarm`).
pub fn matches(event: &EventLine, filter: &str) -> bool {
    let text = event.text.to_lowercase();
    let module = event.module.name().to_lowercase();
    filter.split_whitespace().all(|word| {
        let word = word.to_lowercase();
        text.contains(&word) || module.starts_with(&word) || event.severity.name() == word
    })
}

impl LogView {
    /// Takes in the events logged since the last call. Scrolled back, the view stays on the
    /// event it was on.
    pub fn refresh(&mut self, log: &EventLog) {
        let end = log.dropped() + log.len();
        if end < self.scanned {
            // A new run (restart, new mission): its log starts over.
            self.matches.clear();
            self.scanned = 0;
            self.back = 0;
            self.open = false;
        }
        let before = self.matches.len();
        for absolute in self.scanned.max(log.dropped())..end {
            if let Some(event) = log.get(absolute - log.dropped()) {
                if self.filter.is_empty() || matches(event, &self.filter) {
                    self.matches.push(absolute);
                }
            }
        }
        self.scanned = end;
        // Let go of matches dropped from the log's front.
        let first_kept = self.matches.partition_point(|&a| a < log.dropped());
        self.matches.drain(..first_kept);
        if self.back > 0 {
            self.back += self.matches.len() + first_kept - before;
        }
        self.back = self.back.min(self.matches.len().saturating_sub(1));
    }

    /// Applies a new filter to the whole log; the view follows the newest match.
    pub fn set_filter(&mut self, filter: &str, log: &EventLog) {
        self.filter = filter.trim().to_string();
        self.matches.clear();
        self.scanned = 0;
        self.back = 0;
        self.open = false;
        self.refresh(log);
    }

    /// How many events pass the filter.
    pub fn len(&self) -> usize {
        self.matches.len()
    }

    pub fn is_empty(&self) -> bool {
        self.matches.is_empty()
    }

    /// The `k`-th match counted back from the newest (0 is the newest).
    pub fn back_from_newest<'a>(&self, log: &'a EventLog, k: usize) -> Option<&'a EventLine> {
        let i = self.matches.len().checked_sub(k + 1)?;
        log.get(self.matches[i].checked_sub(log.dropped())?)
    }

    /// The selected event.
    pub fn selected<'a>(&self, log: &'a EventLog) -> Option<&'a EventLine> {
        self.back_from_newest(log, self.back)
    }

    /// One event older (`by` > 0) or newer, within the matches.
    pub fn scroll(&mut self, by: isize) {
        let last = self.matches.len().saturating_sub(1);
        self.back = self.back.saturating_add_signed(by).min(last);
    }

    pub fn oldest(&mut self) {
        self.back = self.matches.len().saturating_sub(1);
    }

    pub fn newest(&mut self) {
        self.back = 0;
    }

    /// Moves to the next match at least a warning, older (`older`) or newer than the selected;
    /// false if there is none.
    pub fn jump_to_warning(&mut self, log: &EventLog, older: bool) -> bool {
        let is_warning = |k: usize| {
            self.back_from_newest(log, k)
                .is_some_and(|e| e.severity >= Severity::Warning)
        };
        let found = if older {
            (self.back + 1..self.matches.len()).find(|&k| is_warning(k))
        } else {
            (0..self.back).rev().find(|&k| is_warning(k))
        };
        match found {
            Some(k) => {
                self.back = k;
                true
            }
            None => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::console::snapshot::Module;

    fn log(n: usize) -> EventLog {
        let mut log = EventLog::new();
        for i in 0..n {
            let module = if i % 3 == 0 {
                Module::Communication
            } else {
                Module::Mission
            };
            let mut line = EventLine::new(i as f64, module, format!("R{} event {i}", i % 4));
            if i % 10 == 5 {
                line = line.with_severity(Severity::Alarm);
            }
            log.push(line);
        }
        log
    }

    /// Scrolled back, the selected event stays the same as new events arrive; at the newest,
    /// the view follows.
    #[test]
    fn scrolled_back_the_view_stays_on_its_event() {
        let mut events = log(20);
        let mut view = LogView::default();
        view.refresh(&events);
        view.scroll(5);
        let held = view.selected(&events).unwrap().text.clone();
        for i in 20..30 {
            events.push(EventLine::new(
                i as f64,
                Module::Mission,
                format!("new {i}"),
            ));
        }
        view.refresh(&events);
        assert_eq!(view.selected(&events).unwrap().text, held);
        view.newest();
        events.push(EventLine::new(30.0, Module::Mission, "newest".into()));
        view.refresh(&events);
        assert_eq!(view.selected(&events).unwrap().text, "newest");
    }

    /// A filter's words must all match text, module or severity; n/N jump between warnings.
    #[test]
    fn the_filter_matches_text_module_and_severity_and_jumps_find_alarms() {
        let events = log(40);
        let mut view = LogView::default();
        view.set_filter("r1 comm", &events);
        assert!(!view.is_empty());
        for k in 0..view.len() {
            let e = view.back_from_newest(&events, k).unwrap();
            assert!(e.text.starts_with("R1") && e.module == Module::Communication);
        }
        view.set_filter("alarm", &events);
        assert_eq!(view.len(), 4, "events 5, 15, 25, 35");
        view.set_filter("", &events);
        assert!(view.jump_to_warning(&events, true));
        assert_eq!(view.selected(&events).unwrap().text, "R3 event 35");
        assert!(view.jump_to_warning(&events, true));
        assert_eq!(view.selected(&events).unwrap().text, "R1 event 25");
        assert!(view.jump_to_warning(&events, false));
        assert_eq!(view.selected(&events).unwrap().text, "R3 event 35");
        assert!(!view.jump_to_warning(&events, false), "none newer");
    }
}
