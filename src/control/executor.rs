//! The command-list executor of the Robot Control Module (thesis 3.4.2, 3.4.3): what one robot
//! does each 80 ms control cycle with the lists the Central Control Module sends it.
//!
//! Online, the central owns the plan's progress: the robot aims at the first step of the latest
//! list and never moves on by itself; the central drops a step from the list once the robot has
//! done it, and a wait step is simply a step at the pose already reached. When no list arrives for
//! a few cycles in a row the executor goes Offline and runs the last list on its own, each step
//! held to its time slot so the silent robot keeps the plan's timing, waits included. A fresh
//! list brings it back Online; a list that only repeats the schedule from the step being driven
//! or an earlier one, heard just as the link comes back, does not (see [`RELINK_GRACE_S`]).
//!
//! Pure: the caller passes the time `now_s` (seconds on any monotonic clock) and the pose
//! estimate; nothing here reads a clock or does I/O.

use super::params::VelocityParams;
use super::recovery::{RobotRecovery, RECOVERY_MARGIN_S};
use super::velocity::{MotionState, TargetErrors, VelocityCommand, VelocityControl};
use crate::geometry::{Heading, Pose};

/// One control cycle of the thesis's robots, in seconds (thesis 3.4.2, 3.4.3).
pub const CYCLE_S: f64 = 0.080;

/// Consecutive cycles without a list after which the robot runs on its own (thesis 3.4.3).
pub const OFFLINE_AFTER_CYCLES: u32 = 4;

/// The time slot of one plan step in the offline timer, in seconds: the measured step times of
/// thesis 3.4.4 (about 5.0 s per link, 4.3 s per quarter turn) rounded up to 5000 ms.
pub const STEP_TIME_S: f64 = 5.0;

/// How long after the link comes back a list that merely repeats the offline schedule, from the
/// step being driven or an earlier one, is taken for the central's frozen copy of it: three
/// camera frames (3 x 170 ms, thesis 3.3), the central's own silence threshold. The central
/// advances a robot's list only on a fresh localisation, so while it has not localised the
/// robot again it keeps sending the list as it was when it lost the robot (or the Recovery Mode
/// path as it predicted it, thesis 5.1). Obeyed, that list would pull the robot back along its
/// path to where it went silent and restart its offline timer and its Recovery Mode timer
/// there, late against the central's, which run on (seeded fault-safety case 88: a zone that
/// blinked off for 30 ms kept a recovering robot in the fault). Within three frames of being
/// heard the central has localised the robot if the radio lets it, and from then on its lists
/// show where it saw the robot.
pub const RELINK_GRACE_S: f64 = 0.51;

/// The end of the mission (S0 T1) lets the robot finish driving to its last target only this
/// close: the central's arrival tolerance (4 cm) plus camera jitter. Farther, the central's
/// view and the robot's disagree, and the robot stops where it is.
pub const FINISH_WITHIN_M: f64 = 0.05;

/// One step of a command list (one `I..X..Y..D..` group of the thesis Fig. 3.10 packet), as a
/// domain value; `proto::command` owns the wire form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetStep {
    /// The plan step number k.
    pub index: u32,
    pub x_m: f64,
    pub y_m: f64,
    pub heading: Heading,
}

impl TargetStep {
    /// The target pose; D becomes radians here, as in the thesis's Velocity Control Function
    /// (thesis 3.4.2).
    pub fn pose(&self) -> Pose {
        Pose::new(self.x_m, self.y_m, self.heading.to_radians())
    }
}

/// What the central sends one robot every cycle (thesis 3.4.2, Fig. 3.10): the step the robot is
/// on first, then the rest of its plan. An empty list means the mission is over: hold still
/// (once the final approach of the last step is done, see [`RobotController::cycle`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CommandList {
    pub steps: Vec<TargetStep>,
    /// The packet's T flag: the central considers the robot at its final destination.
    pub at_destination: bool,
}

/// The executor's timing. `step_time_s` must be finite and non-negative; an
/// `offline_after_cycles` of 0 is taken as 1 (a robot cannot be silent for less than a cycle).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExecutorParams {
    /// The control cycle, seconds.
    pub cycle_s: f64,
    /// Missed cycles in a row that switch the robot to Offline.
    pub offline_after_cycles: u32,
    /// The offline time slot of one plan step, seconds.
    pub step_time_s: f64,
}

impl Default for ExecutorParams {
    fn default() -> Self {
        Self {
            cycle_s: CYCLE_S,
            offline_after_cycles: OFFLINE_AFTER_CYCLES,
            step_time_s: STEP_TIME_S,
        }
    }
}

impl ExecutorParams {
    /// How long the link is silent before the robot goes Offline: 4 x 80 ms = 320 ms with the
    /// thesis values (thesis 3.4.3).
    pub fn offline_after_s(&self) -> f64 {
        self.cycle_s * f64::from(self.offline_after_cycles.max(1))
    }
}

/// Whether the robot hears the central (thesis 3.4.2) or runs its last list alone (3.4.3).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum LinkMode {
    #[default]
    Online,
    /// Silent since the cycle at `since_s`, where the offline schedule starts.
    Offline { since_s: f64 },
}

/// One cycle's output: the body velocities, the Fig. 3.9 state, the link mode and the plan step
/// being driven to (`None` with no list or an empty one).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlOutput {
    pub linear_mps: f64,
    /// Counter-clockwise as seen on the map.
    pub angular_radps: f64,
    pub state: MotionState,
    pub mode: LinkMode,
    pub target_index: Option<u32>,
}

/// The per-robot executor: the last list, the link watch and the Velocity Control Function.
#[derive(Debug, Default)]
pub struct RobotController {
    velocity: VelocityControl,
    /// The latest list; `None` before the first one.
    list: Option<CommandList>,
    /// When the latest list arrived.
    heard_at_s: Option<f64>,
    /// A list arrived since the previous cycle.
    heard_since_cycle: bool,
    missed_cycles: u32,
    mode: LinkMode,
    /// Offline: the position in `list.steps` of the step being driven to (step j of the offline
    /// schedule). Online it stays 0. Invariant: the previous cycle aimed the Velocity Control
    /// Function at this step of this list, so its state says whether the step is done.
    offline_step: usize,
    /// The last step of the last list that had any: where the central's plan for the robot
    /// ends. An empty list (every step done) does not move it, as the central's own plan keeps
    /// its last step.
    plan_end: Option<TargetStep>,
    /// The robot's own Recovery Mode (thesis 5.1), if it carries the map.
    recovery: Option<Box<RobotRecovery>>,
    /// Offline: when the robot plans its shift of rest station if still silent.
    recovery_due_s: Option<f64>,
    /// Offline: when the robot first heard a packet again after its last silence.
    relinked_s: Option<f64>,
    /// That first packet is yet to push back the Recovery Mode timer (done in `cycle`, which
    /// has the step time).
    relink_pending: bool,
    /// Online since this time, after a silence: once that has lasted `RELINK_GRACE_S` the
    /// robot's Recovery Mode forgets the stations it tried.
    online_again_s: Option<f64>,
}

impl RobotController {
    /// A robot that has heard nothing yet: Online, holding still. Cycles before the first list
    /// count as missed, so a robot that never hears the central ends up Offline with nothing to
    /// run, which still holds it still.
    pub fn new() -> Self {
        Self::default()
    }

    /// A robot that plans its own Recovery Mode path when it stays silent (thesis 5.1).
    pub fn with_recovery(recovery: RobotRecovery) -> Self {
        Self {
            recovery: Some(Box::new(recovery)),
            ..Self::default()
        }
    }

    pub fn recovery(&self) -> Option<&RobotRecovery> {
        self.recovery.as_deref()
    }

    pub fn mode(&self) -> LinkMode {
        self.mode
    }

    pub fn list(&self) -> Option<&CommandList> {
        self.list.as_ref()
    }

    pub fn heard_at_s(&self) -> Option<f64> {
        self.heard_at_s
    }

    /// Cycles in a row without a list, up to now.
    pub fn missed_cycles(&self) -> u32 {
        self.missed_cycles
    }

    /// A list from the central. A fresh one is always Online: it was planned from where the
    /// central sees the robot now, so any offline schedule is dropped. Offline, a stale copy of
    /// the schedule (see [`RELINK_GRACE_S`]) only counts as heard: the schedule, its slots and
    /// the Recovery Mode timer stand, as the central's own timer does.
    pub fn receive(&mut self, list: CommandList, now_s: f64) {
        self.heard_at_s = Some(now_s);
        self.heard_since_cycle = true;
        self.missed_cycles = 0;
        if matches!(self.mode, LinkMode::Offline { .. }) {
            let relinked_s = self.relink(now_s);
            if now_s - relinked_s < RELINK_GRACE_S && self.is_stale_copy(&list) {
                return;
            }
        }
        if matches!(self.mode, LinkMode::Offline { .. }) {
            self.online_again_s = Some(now_s);
        }
        if let Some(&last) = list.steps.last() {
            self.plan_end = Some(last);
        }
        self.list = Some(list);
        self.mode = LinkMode::Online;
        self.offline_step = 0;
        self.recovery_due_s = None;
        self.relinked_s = None;
        self.relink_pending = false;
    }

    /// The camera's pose, relayed to the robot by radio (thesis 3.3), arrived: it carries no
    /// command, but the central may have localised the robot from the same frame (see
    /// [`RobotController::cycle`] for what that does to the Recovery Mode timer).
    pub fn receive_pose(&mut self, now_s: f64) {
        if matches!(self.mode, LinkMode::Offline { .. }) {
            self.relink(now_s);
        }
    }

    /// Offline: the first packet since the last silence opens the grace period of a stale copy
    /// and pushes back the Recovery Mode timer. Returns when the link came back.
    fn relink(&mut self, now_s: f64) -> f64 {
        *self.relinked_s.get_or_insert_with(|| {
            self.relink_pending = true;
            now_s
        })
    }

    /// Offline: `list` is the tail of the schedule being run, from the step the robot drives to
    /// or an earlier one. The central's list after a loss is such a tail (it has dropped at most
    /// the steps it saw done before it noticed the loss), and so is its Recovery Mode path
    /// against the robot's own, which also has the start step.
    fn is_stale_copy(&self, list: &CommandList) -> bool {
        let steps = self.steps();
        let Some(start) = steps.len().checked_sub(list.steps.len()) else {
            return false;
        };
        !list.steps.is_empty() && start <= self.offline_step && steps[start..] == list.steps[..]
    }

    /// The safety scanner's report on the cycle just driven (see
    /// [`VelocityControl::scanner_held`]); without a scanner, never called.
    pub fn scanner_held(&mut self, held: bool) {
        self.velocity.scanner_held(held);
    }

    /// One control cycle at the best pose estimate `pose`, at time `now_s`.
    pub fn cycle(
        &mut self,
        pose: Pose,
        now_s: f64,
        velocity: &VelocityParams,
        params: &ExecutorParams,
    ) -> ControlOutput {
        // Before the link watch, which forgets a relink it does not count (a pose is no list).
        if std::mem::take(&mut self.relink_pending) {
            self.extend_recovery(params);
        }
        self.watch_link(now_s, params);
        if self.mode == LinkMode::Online
            && self
                .online_again_s
                .is_some_and(|t| now_s - t >= RELINK_GRACE_S)
        {
            self.online_again_s = None;
            if let Some(recovery) = self.recovery.as_mut() {
                recovery.link_back();
            }
        }
        // Armed only while Offline; may hand the robot its own recovery list (thesis 5.1).
        self.recover_if_due(pose, now_s, params);
        let target = match self.mode {
            // Thesis 3.4.2: the central decides when a step is done, so the head of the list is
            // the target until a list without it arrives.
            LinkMode::Online => self.steps().first().copied(),
            LinkMode::Offline { since_s } => self.offline_target(now_s, since_s, params),
        };
        let Some(step) = target else {
            // Nothing to do: drop the target so the state reads Stop and the speeds are zero.
            // Except that the end of the mission (S0 T1) lets the robot finish its approach to
            // the last step: the central takes a step for done within its arrival tolerance
            // (4 cm), wider than the robot's own, and Fig. 3.9 leaves a target only for Stop or
            // a new one. Stopped at once, the robot would rest up to 4 cm off its station, a
            // hazard to a neighbour turning on the next node of a 16 cm link.
            let finishing = self.list.as_ref().is_some_and(|l| l.at_destination)
                && self.velocity.target().is_some_and(|target| {
                    TargetErrors::between(pose, target).distance_m <= FINISH_WITHIN_M
                });
            if !finishing {
                self.velocity.clear();
            }
            let command = self.velocity.update(pose, velocity);
            return self.output(command, None);
        };
        // Idempotent for the same target, so the 80 ms resend does not restart Fig. 3.9.
        self.velocity.set_target(step.pose());
        let command = self.velocity.update(pose, velocity);
        self.output(command, Some(step.index))
    }

    fn steps(&self) -> &[TargetStep] {
        self.list.as_ref().map_or(&[], |list| list.steps.as_slice())
    }

    /// Missed-cycle count of thesis 3.4.3: a cycle with no list since the previous one is
    /// missed; the `offline_after_cycles`-th in a row switches to Offline at this cycle's time.
    fn watch_link(&mut self, now_s: f64, params: &ExecutorParams) {
        if std::mem::take(&mut self.heard_since_cycle) {
            self.missed_cycles = 0;
            return;
        }
        self.missed_cycles = self.missed_cycles.saturating_add(1);
        let silent = self.missed_cycles >= params.offline_after_cycles.max(1);
        if silent {
            // The next list heard opens a new grace period.
            self.relinked_s = None;
        }
        if self.mode == LinkMode::Online && silent {
            self.mode = LinkMode::Offline { since_s: now_s };
            self.online_again_s = None;
            // The head of the last list, which the robot was already driving to, is step 0 of
            // the offline schedule.
            self.offline_step = 0;
            self.arm_recovery(now_s, params);
        }
    }

    /// Thesis 5.1: the timer is the list's steps times the step time, from now.
    fn arm_recovery(&mut self, now_s: f64, params: &ExecutorParams) {
        if self.recovery.is_some() {
            let slots = self.steps().len() as f64 * params.step_time_s;
            self.recovery_due_s = Some(now_s + slots + RECOVERY_MARGIN_S);
        }
    }

    /// Offline, heard again at `relinked_s`: the central may have localised the robot then, and
    /// a central that hears a silent robot clears its Recovery Mode timer and, if it loses the
    /// robot again (three frames later), starts a new one of the robot's remaining steps (thesis
    /// 5.1). The robot cannot tell whether it was heard, so its own timer runs out no earlier
    /// than that new one could: the slots of the steps the central can still count, from the
    /// end of the grace period, plus the margin. Otherwise a robot the central found and lost
    /// again would plan its path before the central has predicted and locked it (seeded
    /// fault-safety case 43).
    fn extend_recovery(&mut self, params: &ExecutorParams) {
        let (Some(due_s), Some(relinked_s)) = (self.recovery_due_s, self.relinked_s) else {
            return;
        };
        let slots = self.steps_the_central_may_count() as f64 * params.step_time_s;
        let latest_s = relinked_s + RELINK_GRACE_S + slots + RECOVERY_MARGIN_S;
        self.recovery_due_s = Some(due_s.max(latest_s));
    }

    /// Offline: the steps left counted from the first one on the node the robot is leaving (or
    /// turning on). A central that localises the robot drops the steps before the first one on
    /// the node it sees the robot on, and the robot belongs to the node it leaves until past the
    /// middle of the link.
    fn steps_the_central_may_count(&self) -> usize {
        let steps = self.steps();
        let Some(previous) = self.offline_step.checked_sub(1) else {
            return steps.len();
        };
        let on =
            |i: usize| (steps[i].x_m, steps[i].y_m) == (steps[previous].x_m, steps[previous].y_m);
        let first = (0..=previous)
            .rev()
            .take_while(|&i| on(i))
            .last()
            .unwrap_or(previous);
        steps.len() - first
    }

    /// Still silent when the timer runs out: plan the shift of rest station and run it offline.
    fn recover_if_due(&mut self, pose: Pose, now_s: f64, params: &ExecutorParams) {
        if !self.recovery_due_s.is_some_and(|due| now_s >= due) {
            return;
        }
        self.recovery_due_s = None;
        // The path starts where the central's plan for the robot ends, as the central's
        // prediction does (`RobotTrack::final_pose_of_plan`): with an empty last list (every
        // step done) that is the last step of the list before, not the nearest node, which
        // differs for a robot that stopped past the middle of a link (soak case 18613).
        let last = self.plan_end;
        let Some(recovery) = self.recovery.as_mut() else {
            return;
        };
        if let Some(steps) = recovery.plan(last.as_slice(), pose, now_s) {
            self.plan_end = steps.last().copied().or(self.plan_end);
            self.list = Some(CommandList {
                steps,
                at_destination: false,
            });
            self.mode = LinkMode::Offline { since_s: now_s };
            self.offline_step = 0;
            self.arm_recovery(now_s, params);
        }
    }

    /// The offline timer of thesis 3.4.3. Step j of the last list opens at
    /// `since_s + j * step_time_s` and is taken only once step j-1 is done (Stop), so an early
    /// step waits for its slot and a wait step lasts its whole slot.
    ///
    /// Slots are anchored at `since_s`, not at the end of the previous step (our choice): a late
    /// step delays the steps after it only until one of them falls back into its own slot, so
    /// the robot returns to the plan's timeline, which is what the other robots were planned
    /// against, instead of carrying the delay to the end of the list. A wait step reached late is
    /// shortened accordingly. After the last step the robot holds it.
    fn offline_target(
        &mut self,
        now_s: f64,
        since_s: f64,
        params: &ExecutorParams,
    ) -> Option<TargetStep> {
        let next = self.offline_step + 1;
        let done = self.velocity.state() == MotionState::Stop;
        let slot_open = || now_s >= since_s + next as f64 * params.step_time_s;
        // One step per cycle at most: bounded, and a late robot loses at most 80 ms per step.
        if next < self.steps().len() && done && slot_open() {
            self.offline_step = next;
        }
        self.steps().get(self.offline_step).copied()
    }

    fn output(&self, command: VelocityCommand, target_index: Option<u32>) -> ControlOutput {
        ControlOutput {
            linear_mps: command.linear_mps,
            angular_radps: command.angular_radps,
            state: command.state,
            mode: self.mode,
            target_index,
        }
    }
}

#[cfg(test)]
#[path = "executor_tests.rs"]
mod tests;
