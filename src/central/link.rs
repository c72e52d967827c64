//! A robot's link with the central, as one state machine (thesis 4.2 and 5.1). The central owns
//! one per robot (`RobotTrack::link`); the console, the run report, the recovery timer and the
//! journal read their views of a robot's link from it. In a running central only the
//! transitions below change it; a resume builds it once from the journal's fields.
//!
//! ```text
//!  NeverHeard ──pose──▶ Connected ◀──confirmed──── Relinking
//!      │                 │    ▲                      ▲   │
//!      │ unheard         │    │ heard, not           │   │ unheard again
//!      ▼ lost_after_s    │    │ planned around       │   ▼
//!   Silent ◀─────────────┘    └── HeldSinceRestart ──┘  Silent
//!      │ ▲ Recovery Mode          (resumed from the      (its held nodes
//!      └─┘ (recovering)            journal)               kept)
//! ```
//!
//! A silent robot keeps the nodes reserved for it until a fresh pose shows where it is; heard
//! again, it is relinking until it has stayed heard for as long as a loss takes, and the nodes
//! it held are kept meanwhile (one frame through a flickering link proves where the robot is,
//! not that its new list reached it). Recovery Mode runs while the robot is silent and lasts
//! until the relink is confirmed.

use crate::map::NodeIdx;

/// One robot's link with the central.
#[derive(Clone, Debug, PartialEq)]
pub enum Link {
    /// Not localised since the mission began: it never had a command list.
    NeverHeard,
    /// Heard on a link the central trusts.
    Connected,
    /// Unheard for `lost_after_s`: inside a communication fault (thesis 4.2), or silent from
    /// the start.
    Silent(Silence),
    /// Heard again after a silence, not yet for long enough to trust that the link is back.
    Relinking(Relink),
    /// Not heard since the central resumed from its journal: its silence was the central's,
    /// not a fault's, so no fault is mapped for it (`Central::resume`).
    HeldSinceRestart {
        /// When the central resumed.
        since_s: f64,
        /// The others were planned around it since (a replan, or its Recovery Mode): heard
        /// again, it is then replanned as a robot heard after a silence is.
        planned_around: bool,
        silence: Silence,
    },
}

/// What the central keeps for a robot it cannot hear.
#[derive(Clone, Debug, PartialEq)]
pub struct Silence {
    /// Since when its offline schedule runs (thesis 3.4.3): its loss, or its recovery path.
    pub schedule_start_s: f64,
    /// Nodes held for it until a fresh pose shows it has left them: the node it was last seen
    /// on, every node of its last command list and of each recovery path foreseen for it.
    pub reserved: Vec<NodeIdx>,
    /// It was localised before it fell silent (a robot silent from the start had no list).
    pub heard_before: bool,
    /// Recovery Mode sent it off (thesis 5.1): it drives a path it planned by itself.
    pub recovering: bool,
}

/// A robot heard again after a silence.
#[derive(Clone, Debug, PartialEq)]
pub struct Relink {
    /// When the link counts as back, if the robot stays heard until then.
    pub confirm_at_s: f64,
    /// The nodes it held while silent: held again if it falls silent before `confirm_at_s`, as
    /// it may still be driving its old list.
    pub held: Vec<NodeIdx>,
    /// It was in Recovery Mode: that lasts until the link is confirmed.
    pub recovering: bool,
    /// The central has not replanned since it was heard (`Central::cycle`).
    pub replan_due: bool,
}

impl Link {
    /// Silent in a fault or since a restart: its steps are not tracked and its nodes are held.
    pub fn is_silent(&self) -> bool {
        matches!(self, Link::Silent(_) | Link::HeldSinceRestart { .. })
    }

    /// Silent in a communication fault, which the Communication Supervision maps (thesis 4.2):
    /// not a robot only unheard since a restart.
    pub fn is_lost(&self) -> bool {
        matches!(self, Link::Silent(_))
    }

    /// Localised at least once.
    pub fn heard(&self) -> bool {
        match self {
            Link::NeverHeard => false,
            Link::Connected | Link::Relinking(_) => true,
            Link::Silent(s) | Link::HeldSinceRestart { silence: s, .. } => s.heard_before,
        }
    }

    /// Heard on a link the central trusts: every pose then proves the link both ways.
    pub fn trusted(&self) -> bool {
        matches!(self, Link::NeverHeard | Link::Connected)
    }

    /// In Recovery Mode: silent after its timer ran out, or heard again since and the relink
    /// not yet confirmed.
    pub fn recovering(&self) -> bool {
        match self {
            Link::NeverHeard | Link::Connected => false,
            Link::Relinking(r) => r.recovering,
            Link::Silent(s) | Link::HeldSinceRestart { silence: s, .. } => s.recovering,
        }
    }

    pub fn silence(&self) -> Option<&Silence> {
        match self {
            Link::Silent(s) | Link::HeldSinceRestart { silence: s, .. } => Some(s),
            _ => None,
        }
    }

    pub fn relink(&self) -> Option<&Relink> {
        match self {
            Link::Relinking(r) => Some(r),
            _ => None,
        }
    }

    /// The nodes held for a silent robot (none for any other).
    pub fn reserved(&self) -> &[NodeIdx] {
        self.silence().map_or(&[], |s| &s.reserved)
    }

    /// When a silent robot's offline schedule started.
    pub fn schedule_start_s(&self) -> Option<f64> {
        self.silence().map(|s| s.schedule_start_s)
    }

    /// Since when it is held after a restart, and whether the others were planned around it.
    pub fn held_since_restart(&self) -> Option<(f64, bool)> {
        match self {
            Link::HeldSinceRestart {
                since_s,
                planned_around,
                ..
            } => Some((*since_s, *planned_around)),
            _ => None,
        }
    }

    /// Heard again, and the central has not replanned since.
    pub fn replan_due(&self) -> bool {
        self.relink().is_some_and(|r| r.replan_due)
    }

    // Transitions. Each names the event that causes it; one that does not apply to the state
    // leaves it as it is.

    /// A first pose of a robot never heard.
    pub(super) fn first_heard(&mut self) {
        if *self == Link::NeverHeard {
            *self = Link::Connected;
        }
    }

    /// Unheard for `lost_after_s` (or for as long after a restart): silent from `now_s`, with
    /// `hold` reserved on top of what it held already (a relink's nodes, those held since the
    /// restart).
    pub(super) fn lose(&mut self, now_s: f64, hold: impl IntoIterator<Item = NodeIdx>) {
        let heard_before = self.heard();
        let (mut reserved, recovering) = match std::mem::replace(self, Link::NeverHeard) {
            Link::NeverHeard | Link::Connected => (Vec::new(), false),
            Link::Relinking(r) => (r.held, r.recovering),
            Link::Silent(s) | Link::HeldSinceRestart { silence: s, .. } => {
                (s.reserved, s.recovering)
            }
        };
        add_once(&mut reserved, hold);
        *self = Link::Silent(Silence {
            schedule_start_s: now_s,
            reserved,
            heard_before,
            recovering,
        });
    }

    /// A pose of a silent robot. Silent in a fault, or held since a restart with the others
    /// planned around it, it is relinking until `confirm_at_s` and is replanned. Held since a
    /// restart with the others still on the plan made with it, it goes on with that plan: it
    /// is connected at once, unless it was in Recovery Mode, which lasts until a relink is
    /// confirmed (its nodes stay held meanwhile, with no replan). Returns whether a replan is
    /// due.
    pub(super) fn heard_again(&mut self, confirm_at_s: f64) -> bool {
        let (silence, replan_due) = match std::mem::replace(self, Link::NeverHeard) {
            Link::Silent(s)
            | Link::HeldSinceRestart {
                planned_around: true,
                silence: s,
                ..
            } => (s, true),
            Link::HeldSinceRestart {
                planned_around: false,
                silence,
                ..
            } if silence.recovering => (silence, false),
            Link::HeldSinceRestart {
                planned_around: false,
                ..
            } => {
                *self = Link::Connected;
                return false;
            }
            other => {
                *self = other;
                return false;
            }
        };
        *self = Link::Relinking(Relink {
            confirm_at_s,
            held: silence.reserved,
            recovering: silence.recovering,
            replan_due,
        });
        replan_due
    }

    /// The robot stayed heard through its relink: the link is back, its held nodes and its
    /// Recovery Mode are over.
    pub(super) fn confirm(&mut self) {
        if matches!(self, Link::Relinking(_)) {
            *self = Link::Connected;
        }
    }

    /// The central replanned since the robot was heard again.
    pub(super) fn replanned(&mut self) {
        if let Link::Relinking(r) = self {
            r.replan_due = false;
        }
    }

    /// The central resumed from its journal at `since_s` (taken at `taken_s`), and has not
    /// heard the robot since: it is held as silent, its relink's nodes and `hold` reserved. A
    /// relink whose replan was still due counts as planned around: heard again, the robot is
    /// replanned.
    pub(super) fn hold_since_restart(
        &mut self,
        since_s: f64,
        taken_s: f64,
        hold: impl IntoIterator<Item = NodeIdx>,
    ) {
        if self.is_silent() {
            return;
        }
        let heard_before = self.heard();
        let (mut reserved, recovering, planned_around) =
            match std::mem::replace(self, Link::NeverHeard) {
                Link::Relinking(r) => (r.held, r.recovering, r.replan_due),
                _ => (Vec::new(), false, false),
            };
        add_once(&mut reserved, hold);
        *self = Link::HeldSinceRestart {
            since_s,
            planned_around,
            silence: Silence {
                schedule_start_s: taken_s,
                reserved,
                heard_before,
                recovering,
            },
        };
    }

    /// A replan or a Recovery Mode path planned the others around a robot held since a restart.
    pub(super) fn planned_around(&mut self) {
        if let Link::HeldSinceRestart { planned_around, .. } = self {
            *planned_around = true;
        }
    }

    /// Its Recovery Mode timer ran out (thesis 5.1): it drives a path of its own from
    /// `now_s`, and `hold` is reserved. Returns whether it was recovering already.
    pub(super) fn start_recovery(
        &mut self,
        now_s: f64,
        hold: impl IntoIterator<Item = NodeIdx>,
    ) -> bool {
        let Some(silence) = self.silence_mut() else {
            return false;
        };
        silence.schedule_start_s = now_s;
        add_once(&mut silence.reserved, hold);
        std::mem::replace(&mut silence.recovering, true)
    }

    /// Adds `nodes` to those held for a silent robot, each once (nothing for any other).
    pub(super) fn hold(&mut self, nodes: impl IntoIterator<Item = NodeIdx>) {
        if let Some(silence) = self.silence_mut() {
            add_once(&mut silence.reserved, nodes);
        }
    }

    fn silence_mut(&mut self) -> Option<&mut Silence> {
        match self {
            Link::Silent(s) | Link::HeldSinceRestart { silence: s, .. } => Some(s),
            _ => None,
        }
    }
}

fn add_once(held: &mut Vec<NodeIdx>, nodes: impl IntoIterator<Item = NodeIdx>) {
    for n in nodes {
        if !held.contains(&n) {
            held.push(n);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn n(i: u32) -> NodeIdx {
        NodeIdx(i)
    }

    #[test]
    fn a_robot_lost_and_heard_again_is_trusted_only_once_the_relink_is_confirmed() {
        let mut link = Link::NeverHeard;
        link.first_heard();
        assert_eq!(link, Link::Connected);
        link.lose(2.0, [n(1), n(2), n(1)]);
        assert!(link.is_silent() && link.is_lost() && link.heard());
        assert_eq!(link.reserved(), &[n(1), n(2)]);
        assert_eq!(link.schedule_start_s(), Some(2.0));
        assert!(link.heard_again(9.0));
        assert!(!link.is_silent() && !link.trusted() && link.replan_due());
        assert!(
            link.reserved().is_empty(),
            "held, not reserved, while heard"
        );
        link.replanned();
        assert!(!link.replan_due());
        link.confirm();
        assert_eq!(link, Link::Connected);
    }

    #[test]
    fn lost_again_while_relinking_it_holds_its_old_nodes_again() {
        let mut link = Link::Connected;
        link.lose(1.0, [n(1), n(2)]);
        link.heard_again(3.0);
        link.lose(2.5, [n(3)]);
        assert_eq!(link.reserved(), &[n(1), n(2), n(3)]);
        assert_eq!(link.schedule_start_s(), Some(2.5));
    }

    #[test]
    fn recovery_mode_lasts_until_the_relink_is_confirmed() {
        let mut link = Link::Connected;
        link.lose(1.0, [n(1)]);
        assert!(!link.start_recovery(5.0, [n(4)]));
        assert!(link.recovering());
        assert_eq!(link.schedule_start_s(), Some(5.0));
        assert!(link.start_recovery(9.0, []), "sent off before");
        link.heard_again(10.0);
        assert!(link.recovering(), "heard, not yet confirmed");
        link.lose(10.2, []);
        assert!(link.recovering(), "lost again on its recovery path");
        link.heard_again(11.0);
        link.confirm();
        assert_eq!(link, Link::Connected);
    }

    #[test]
    fn a_robot_silent_from_the_start_was_never_heard() {
        let mut link = Link::NeverHeard;
        link.lose(0.5, [n(0)]);
        assert!(!link.heard());
        link.heard_again(2.0);
        assert!(link.heard());
    }

    #[test]
    fn held_since_a_restart_it_is_relinked_only_once_the_others_were_planned_around_it() {
        let mut link = Link::Connected;
        link.hold_since_restart(100.0, 99.0, [n(5)]);
        assert!(link.is_silent() && !link.is_lost());
        assert_eq!(link.held_since_restart(), Some((100.0, false)));
        assert_eq!(link.schedule_start_s(), Some(99.0));
        let mut still_on_plan = link.clone();
        assert!(!still_on_plan.heard_again(101.0));
        assert_eq!(still_on_plan, Link::Connected);
        link.planned_around();
        assert!(link.heard_again(101.0));
        assert_eq!(link.relink().map(|r| r.held.clone()), Some(vec![n(5)]));
    }

    #[test]
    fn held_since_a_restart_in_recovery_mode_it_relinks_before_its_recovery_is_over() {
        let mut link = Link::Connected;
        link.lose(1.0, [n(1)]);
        link.start_recovery(2.0, [n(2)]);
        link.heard_again(3.0);
        link.replanned();
        link.hold_since_restart(4.0, 3.5, []);
        assert!(!link.heard_again(5.0), "the others still follow its plan");
        assert!(link.recovering() && !link.trusted());
        assert_eq!(
            link.relink().map(|r| r.held.clone()),
            Some(vec![n(1), n(2)])
        );
        link.confirm();
        assert_eq!(link, Link::Connected);
    }

    #[test]
    fn a_replan_due_when_the_journal_was_taken_is_made_once_the_robot_is_heard() {
        let mut link = Link::Connected;
        link.lose(1.0, [n(1)]);
        link.heard_again(3.0);
        assert!(link.replan_due());
        link.hold_since_restart(4.0, 3.5, []);
        assert_eq!(link.held_since_restart(), Some((4.0, true)));
        assert!(link.heard_again(5.0), "replanned once heard");
    }

    #[test]
    fn a_relink_interrupted_by_a_restart_keeps_its_nodes_held() {
        let mut link = Link::Connected;
        link.lose(1.0, [n(1)]);
        link.start_recovery(2.0, [n(2)]);
        link.heard_again(3.0);
        link.hold_since_restart(4.0, 3.5, [n(3)]);
        assert_eq!(link.reserved(), &[n(1), n(2), n(3)]);
        assert!(link.recovering());
        link.lose(5.0, []);
        assert!(link.is_lost() && link.recovering());
    }

    #[test]
    fn transitions_that_do_not_apply_leave_the_state() {
        let mut link = Link::Connected;
        link.confirm();
        link.replanned();
        link.planned_around();
        link.hold([n(1)]);
        assert!(!link.heard_again(1.0));
        assert!(!link.start_recovery(1.0, [n(2)]));
        assert_eq!(link, Link::Connected);
        let mut silent = Link::NeverHeard;
        silent.lose(1.0, []);
        let before = silent.clone();
        silent.hold_since_restart(2.0, 1.5, [n(3)]);
        assert_eq!(
            silent, before,
            "silent in a fault stays so through a restart"
        );
    }
}
