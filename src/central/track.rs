//! One robot as the Central Control Module sees it: its last pose and node, its remaining
//! goals, its plan and the step it is executing.

use super::link::Link;
use super::{command_list, CentralConfig};
use crate::control::CommandList;
use crate::geometry::{wrap_angle_rad, Heading, Pose};
use crate::map::{Map, NodeIdx};
use crate::mission::RobotId;
use crate::plan::{Action, PlanStep, RobotPlan, Step};
use crate::supervise::planning::RobotProgress;
use std::collections::BTreeSet;

/// A step the robot completed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepDone {
    pub k: Step,
    /// The goal (workstation or rest station node) this step reached, if any.
    pub goal: Option<NodeIdx>,
    /// The step was the last of the mission.
    pub mission_done: bool,
}

#[derive(Clone, Debug)]
pub struct RobotTrack {
    pub id: RobotId,
    /// The last localisation (the start pose until the first one).
    pub pose: Pose,
    pub node: NodeIdx,
    pub seen_s: f64,
    /// The last localisation on a link the central trusts: any outside a relink not yet
    /// confirmed, and the confirmation itself. One frame heard through a flickering link proves
    /// the uplink for a moment, not that a list reached the robot (`lists_maybe_held`).
    pub trusted_s: f64,
    /// Workstations still to visit, in order, then the rest station.
    pub goals: Vec<NodeIdx>,
    pub steps: Vec<PlanStep>,
    /// Index into `steps` of the step being executed.
    pub current: usize,
    pub step_started_s: f64,
    pub done: bool,
    /// When the robot last finished its mission (it may be given more work after).
    pub done_at_s: Option<f64>,
    /// Goals reached so far (for the report's tasks completed).
    pub goals_reached: u32,
    /// When it last completed a step it was seen to make (`advance`, `catch_up`; not the start
    /// step a new plan completes at once).
    pub last_step_s: f64,
    /// Its link with the central: the one source of whether it is heard, silent, relinking,
    /// held since a restart or in Recovery Mode, and of the nodes held for it meanwhile.
    pub(super) link: Link,
    /// Seen to complete a move or a rotation of a list it was sent: proof that a list reached
    /// it. A pose heard proves the uplink only; a robot lost before this may never have had a
    /// list, and its own Recovery Mode then plans from where it stands (`lists_maybe_held`).
    pub driven: bool,
    /// The plans replaced since the robot was last heard on a trusted link (`trusted_s`), each
    /// with when it was replaced and its current step: the robot may still hold any of them
    /// (`lists_maybe_held`).
    replaced: Vec<(f64, Vec<PlanStep>, usize)>,
    /// When the start step of the plan installed last is done (`install`, `install_way_out`).
    start: StartRule,
    /// Held at its node by the operator (`Central::hold`): planned as a robot with no goals,
    /// so the others are planned around it, and left alone by the watchdog and the stall
    /// retry until released. Its goals stay.
    pub held_by_operator: bool,
}

/// When a plan's start step (k = 0, the node the robot belongs to) counts as done.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum StartRule {
    /// At once, unless the start is the robot's next goal: then once it has arrived there.
    AtGoalOnArrival,
    /// At once: the plan leads the robot off a locked node (`install_way_out`).
    AtOnce,
}

impl RobotTrack {
    pub fn new(id: RobotId, pose: Pose, node: NodeIdx, goals: Vec<NodeIdx>) -> Self {
        let done = goals.is_empty();
        Self {
            id,
            pose,
            node,
            seen_s: 0.0,
            trusted_s: 0.0,
            goals,
            steps: Vec::new(),
            current: 0,
            step_started_s: 0.0,
            done,
            done_at_s: done.then_some(0.0),
            goals_reached: 0,
            last_step_s: 0.0,
            link: Link::NeverHeard,
            driven: false,
            replaced: Vec::new(),
            start: StartRule::AtGoalOnArrival,
            held_by_operator: false,
        }
    }

    /// The lists the robot may still hold instead of its plan's, each with its current step:
    /// every plan replaced after the robot was last heard on a trusted link (`trusted_s`), as
    /// the new lists may never have reached it (soak case 17099: a Recovery Mode path installed
    /// while the robot was silent, and a replan while it was heard for 30 ms, neither received);
    /// else none at all, for a robot never seen to drive a list (`driven`): its lists may all
    /// have been lost (held-out soak case 14472: heard at once, in a zone 0.2 s into the run).
    pub fn lists_maybe_held(&self) -> Vec<(Vec<PlanStep>, usize)> {
        if !self.link.heard() {
            return Vec::new();
        }
        let lists: Vec<_> = self
            .replaced
            .iter()
            .filter(|(installed_s, ..)| *installed_s > self.trusted_s)
            .map(|(_, steps, current)| (steps.clone(), *current))
            .collect();
        if lists.is_empty() && !self.driven {
            return vec![(Vec::new(), 0)];
        }
        lists
    }

    /// The central stops holding the robot where it stands (`Central::cycle`, `hold_list`) and
    /// sends its plan again: until it is heard on a trusted link, the robot may still hold the
    /// hold list, one step on the node and heading of the step before the current one, and its
    /// own Recovery Mode would plan from there (soak case 24: lost as it was released, the
    /// robot planned from the node it was held on, 30 s before the central's timer for the
    /// plan it was sent).
    pub fn hold_ended(&mut self, now_s: f64) {
        if let Some(held_on) = self.hold_step() {
            let trusted_s = self.trusted_s;
            self.replaced
                .retain(|(installed_s, ..)| *installed_s > trusted_s);
            self.replaced.push((now_s, vec![held_on], 0));
        }
    }

    /// The step a hold list holds the robot on, if it is not the current one's list anyway.
    pub fn hold_step(&self) -> Option<PlanStep> {
        let before = self.current.checked_sub(1)?;
        self.steps.get(before).copied()
    }

    /// Takes a new plan. Its start step (k = 0, the node the robot belongs to) is done at once,
    /// unless that node is the robot's next goal (see `start_waits_for_arrival`).
    pub fn install(&mut self, plan: &RobotPlan, now_s: f64) {
        self.install_from(plan, StartRule::AtGoalOnArrival, now_s);
    }

    /// Takes a plan that leads the robot off a locked node (`Central::send_off_locked_nodes`):
    /// its start step is done at once even on its next goal, which it comes back to once the
    /// lock is gone. Held there until arrival, a robot already driving away would be turned
    /// back onto the locked node, in a silent robot's way (soak case 8018).
    pub fn install_way_out(&mut self, plan: &RobotPlan, now_s: f64) {
        self.install_from(plan, StartRule::AtOnce, now_s);
    }

    fn install_from(&mut self, plan: &RobotPlan, start: StartRule, now_s: f64) {
        let before = std::mem::replace(&mut self.steps, plan.steps.clone());
        if before != self.steps {
            self.replaced_by_new_list(before, now_s);
        }
        self.current = 0;
        self.step_started_s = now_s;
        self.start = start;
        if self
            .steps
            .first()
            .is_some_and(|s| s.action == Action::Start && !self.start_waits_for_arrival(s))
        {
            self.complete_current(now_s);
        }
    }

    /// The plan it keeps through a replan that did not plan it (silent, cut off by locks, or
    /// unroutable now), re-based on that replan: the step it is on becomes step 1, as the
    /// first step after the start is for every robot the replan planned (thesis 4.1: plans
    /// restart at k = 0). Without this the Planning Supervision would compare its old step
    /// count with the others' fresh ones and replan at every cycle. Its nodes and their order
    /// are unchanged; the steps already done are dropped but the last.
    pub fn rebase(&mut self) {
        let from = self.current.saturating_sub(1).min(self.steps.len());
        self.steps.drain(..from);
        self.current -= from;
        for (k, step) in self.steps.iter_mut().enumerate() {
            step.k = Step(k as u32);
        }
    }

    /// Cuts the plan short before the first step still to come onto one of `avoid`, so the
    /// robot holds where it is. A move already begun (the robot has left the node before) onto
    /// one of `avoid` is turned back to the node it left while the robot still belongs to that
    /// node (short of the middle of the link): finished, it would take the robot into a silent
    /// robot's way (soak case 5111: a robot heard again drove on across the node a silent
    /// robot arrived at). Past the middle it is left to finish, as is any other move begun:
    /// stopping between nodes would hold the link. Returns the node it now stops short of, if
    /// the plan was cut.
    ///
    /// The list cut is one the robot may still hold until it is heard on a trusted link, as a
    /// replaced one is (soak case 7397: a robot lost just after its plan was cut short of a
    /// node a silent robot held ran the whole list and planned its retreat from its end, a
    /// retreat the central never foresaw).
    pub fn stop_short_of(
        &mut self,
        avoid: &BTreeSet<NodeIdx>,
        map: &Map,
        within_m: f64,
        now_s: f64,
    ) -> Option<NodeIdx> {
        if self.done {
            return None;
        }
        let begun = self.current < self.steps.len()
            && self.move_not_begun_if_heard(map, within_m).is_none()
            && self.steps[self.current].action == Action::Move;
        if begun && self.current > 0 {
            let (step, before) = (self.steps[self.current], self.steps[self.current - 1]);
            if avoid.contains(&step.node) && before.node == self.node && step.node != self.node {
                // Copied only when cut: this runs every cycle for every connected robot while
                // any robot is silent.
                self.replaced_by_new_list(self.steps.clone(), now_s);
                self.steps.truncate(self.current);
                self.steps.push(PlanStep {
                    node: before.node,
                    heading: before.heading,
                    ..step
                });
                return Some(step.node);
            }
        }
        let from = self.current + usize::from(begun);
        let cut = (from..self.steps.len())
            .find(|&i| self.steps[i].node != self.node && avoid.contains(&self.steps[i].node))?;
        let node = self.steps[cut].node;
        self.replaced_by_new_list(self.steps.clone(), now_s);
        self.steps.truncate(cut);
        Some(node)
    }

    /// A robot only past the middle of the link to its next goal belongs to the goal's node but
    /// has not reached it: a start step on its next goal stays current (the robot drives there)
    /// until the robot has arrived.
    fn start_waits_for_arrival(&self, step: &PlanStep) -> bool {
        match self.start {
            StartRule::AtGoalOnArrival => self.goals.first() == Some(&step.node),
            StartRule::AtOnce => false,
        }
    }

    /// `before` (with the current step) was the robot's list until `now_s`: until the robot is
    /// heard on a trusted link it may still hold it (`lists_maybe_held`).
    fn replaced_by_new_list(&mut self, before: Vec<PlanStep>, now_s: f64) {
        let trusted_s = self.trusted_s;
        self.replaced
            .retain(|(installed_s, ..)| *installed_s > trusted_s);
        self.replaced.push((now_s, before, self.current));
    }

    /// Completes every step whose end condition holds now, in order.
    pub fn advance(&mut self, map: &Map, config: &CentralConfig, now_s: f64) -> Vec<StepDone> {
        let mut done = Vec::new();
        while !self.done && self.current < self.steps.len() {
            let step = self.steps[self.current];
            let at_node =
                map.position(step.node).distance_m(self.pose.position()) <= config.arrived_within_m;
            let complete = match step.action {
                Action::Start => at_node || !self.start_waits_for_arrival(&step),
                Action::Move => at_node,
                Action::Rotate => {
                    wrap_angle_rad(self.pose.theta_rad - step.heading.to_radians()).abs()
                        <= config.heading_within_rad
                }
                Action::Wait => now_s - self.step_started_s >= config.step_time_s,
            };
            if !complete {
                break;
            }
            self.driven |= matches!(step.action, Action::Move | Action::Rotate);
            done.push(self.complete_current(now_s));
        }
        if !done.is_empty() {
            self.last_step_s = now_s;
        }
        done
    }

    fn complete_current(&mut self, now_s: f64) -> StepDone {
        let step = self.steps[self.current];
        // The planner ends a path on the rest station only once it is free for good, so a path
        // may pass the rest station, step aside for another robot and come back: the last goal
        // is reached by the last step alone. Taken at a pass, a replan while the robot is
        // aside would plan it with no goal and leave it done wherever it stood.
        let last_step = self.current + 1 >= self.steps.len();
        let reached = self.goals.first() == Some(&step.node) && (self.goals.len() > 1 || last_step);
        let goal = reached.then(|| self.goals.remove(0));
        if goal.is_some() {
            self.goals_reached += 1;
        }
        self.current += 1;
        self.step_started_s = now_s;
        let mission_done = self.current >= self.steps.len() && self.goals.is_empty();
        if mission_done {
            self.done = true;
            self.done_at_s = Some(now_s);
        }
        StepDone {
            k: step.k,
            goal,
            mission_done,
        }
    }

    /// The steps not yet done, current first.
    fn remaining(&self) -> &[PlanStep] {
        &self.steps[self.current.min(self.steps.len())..]
    }

    /// How many steps are left (the Recovery Mode timer counts them, thesis 5.1).
    pub fn remaining_steps(&self) -> usize {
        if self.done || !self.link.heard() {
            0
        } else {
            self.remaining().len()
        }
    }

    /// The distinct nodes the robot still has to visit, in order, without the node it is on.
    pub fn remaining_nodes(&self) -> Vec<NodeIdx> {
        let mut nodes = Vec::new();
        for step in self.remaining() {
            if step.node != self.node && !nodes.contains(&step.node) {
                nodes.push(step.node);
            }
        }
        nodes
    }

    /// Its link with the central.
    pub fn link(&self) -> &Link {
        &self.link
    }

    /// Silent in a fault or since a restart (`Link::is_silent`).
    pub fn is_silent(&self) -> bool {
        self.link.is_silent()
    }

    /// Localised at least once (`Link::heard`).
    pub fn heard(&self) -> bool {
        self.link.heard()
    }

    /// The node the robot was last seen on and every node of its remaining steps: what is
    /// held for it when it falls silent (nothing is freed without a fresh pose).
    fn last_seen_and_remaining(&self) -> Vec<NodeIdx> {
        let mut nodes = vec![self.node];
        nodes.extend(self.remaining().iter().map(|s| s.node));
        nodes
    }

    /// Unheard for `lost_after_s`: silent from `now_s`, holding the node it was last seen on
    /// and every node of its remaining steps on top of what it held already.
    pub(super) fn lose(&mut self, now_s: f64) {
        let nodes = self.last_seen_and_remaining();
        self.link.lose(now_s, nodes);
    }

    /// Held since the central resumed at `since_s` from a journal taken at `taken_s`: its
    /// lists stopped coming then, and its remaining nodes are held from there.
    pub(super) fn hold_since_restart(&mut self, since_s: f64, taken_s: f64) {
        let nodes = self.last_seen_and_remaining();
        self.link.hold_since_restart(since_s, taken_s, nodes);
    }

    /// Recovery Mode sent the silent robot along the plan it was just given (thesis 5.1): its
    /// schedule runs from `now_s`, and the path's nodes are held.
    pub(super) fn recovering_along_plan(&mut self, now_s: f64) {
        let nodes = self.last_seen_and_remaining();
        self.link.start_recovery(now_s, nodes);
    }

    /// Adds `nodes` to those held for the silent robot, each once.
    pub fn hold(&mut self, nodes: impl IntoIterator<Item = NodeIdx>) {
        self.link.hold(nodes);
    }

    pub fn reserved_nodes(&self) -> impl Iterator<Item = NodeIdx> + '_ {
        self.link.reserved().iter().copied()
    }

    /// Where the plan ends (node and heading): a silent robot's predicted resting place.
    /// A robot never heard is where it started, with no list to run.
    pub fn final_pose_of_plan(&self) -> (NodeIdx, Heading) {
        match self.steps.last() {
            Some(step) if self.link.heard() => (step.node, step.heading),
            _ => (self.node, Heading::nearest(self.pose.theta_rad)),
        }
    }

    /// Where a silent robot should be now if it keeps to its offline time slots (thesis 3.4.3):
    /// one step per `step_time_s` since its schedule started.
    pub fn predicted_node(&self, now_s: f64, step_time_s: f64) -> NodeIdx {
        let remaining = self.remaining();
        if remaining.is_empty() {
            return self.node;
        }
        let elapsed = if step_time_s > 0.0 {
            let start_s = self.link.schedule_start_s().unwrap_or(now_s);
            ((now_s - start_s) / step_time_s).max(0.0) as usize
        } else {
            0
        };
        remaining[elapsed.min(remaining.len() - 1)].node
    }

    /// A silent robot is seen again on `node`: the steps of its plan before the first one on
    /// that node were done while it was silent. That step itself is left to `advance`, which
    /// checks its end condition: a robot belongs to a node once past the middle of the link
    /// there, so being seen on it is no arrival (nor a finished turn or wait).
    pub fn catch_up(&mut self, node: NodeIdx, now_s: f64) -> Vec<StepDone> {
        let Some(offset) = self.remaining().iter().position(|s| s.node == node) else {
            return Vec::new();
        };
        let mut done = Vec::new();
        for _ in 0..offset {
            if self.done || self.current >= self.steps.len() {
                break;
            }
            done.push(self.complete_current(now_s));
        }
        // Found further along its list than it was lost: it had the list.
        self.driven |= offset > 0;
        if !done.is_empty() {
            self.last_step_s = now_s;
        }
        done
    }

    pub fn progress(&self) -> RobotProgress<'_> {
        RobotProgress {
            id: self.id,
            steps: &self.steps,
            current: self.current.min(self.steps.len().saturating_sub(1)),
            position: self.pose.position(),
            node: self.node,
            done: self.done,
            plan_over: !self.done && self.current >= self.steps.len(),
        }
    }

    /// Of the `tasks` the mission gave the robot (its workstations and its arrival at rest),
    /// those done: all of them once it is done and heard, else its goals reached short of the
    /// last. `goals_reached` counts arrivals, and a robot may arrive more often than it was
    /// given goals: Recovery Mode's new rest station is one more, and a robot sent off its
    /// rest station (a lock) reaches it again on its way back.
    pub fn tasks_done(&self, tasks: u32) -> u32 {
        if self.done && !self.link.is_silent() {
            tasks
        } else {
            self.goals_reached.min(tasks.saturating_sub(1))
        }
    }

    /// Gives the robot `goals` to reach from where it stands, whether or not it had finished
    /// its mission.
    pub fn reopen(&mut self, goals: Vec<NodeIdx>) {
        self.goals = goals;
        self.done = false;
        self.done_at_s = None;
    }

    /// The node a move the robot has not begun yet would take it to: its current step is a
    /// move and it still stands at the node of the step before.
    pub fn move_not_begun(&self, map: &Map, within_m: f64) -> Option<NodeIdx> {
        self.move_not_begun_if_heard(map, within_m)
            .filter(|_| !self.link.is_silent())
    }

    /// As `move_not_begun`, from the last pose even while the robot is silent.
    pub fn move_not_begun_if_heard(&self, map: &Map, within_m: f64) -> Option<NodeIdx> {
        let step = self.steps.get(self.current)?;
        let before = self.steps.get(self.current.checked_sub(1)?)?;
        let at_start = map.position(before.node).distance_m(self.pose.position()) <= within_m;
        (!self.done && step.action == Action::Move && at_start).then_some(step.node)
    }

    /// The list that holds the robot where it stands, on the node and heading of the step
    /// before its current one (see `Central::cycle`).
    pub fn hold_list(&self, map: &Map) -> CommandList {
        match self.hold_step() {
            Some(step) => command_list(map, std::slice::from_ref(&step), false),
            None => self.command_list(map),
        }
    }

    /// The remaining steps, current first. A plan run out (the mission is over, a replan
    /// parked the robot where it stands, or the plan was cut short) sends its last step, the
    /// node and heading the robot is held on, while the robot belongs to that node. An empty
    /// list would stop the robot wherever it is, even halfway through a turn, off every
    /// heading the planner can hold; and its Recovery Mode would start from that pose (or,
    /// at rest, from the pose its last approach ends at) rather than from the step the
    /// central predicts it from (soak cases 976 and 341; a replan plans every robot from the
    /// heading nearest its pose, so a robot caught turning has a plan that ends elsewhere).
    /// A robot that has left the node (a plan cut short behind a move past the middle of its
    /// link) gets the empty list and stops where it is: sent back, it drove into a silent
    /// robot arriving at the node it had left (held-out soak case 8111).
    pub fn command_list(&self, map: &Map) -> CommandList {
        let remaining = if self.done {
            &[]
        } else {
            &self.steps[self.current.min(self.steps.len())..]
        };
        match (remaining, self.steps.last()) {
            ([], Some(last)) if last.node == self.node => {
                command_list(map, std::slice::from_ref(last), self.done)
            }
            _ => command_list(map, remaining, self.done),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point;
    use crate::map::{MapBuilder, NodeId};
    use crate::mission::SupervisorConfig;

    /// 1 (0, 0) - 2 (0.2, 0) - 3 (0.4, 0).
    fn row() -> Map {
        let mut b = MapBuilder::new("row", 0.5, 0.1);
        for (id, x) in [(1, 0.0), (2, 0.2), (3, 0.4)] {
            b.node(NodeId(id), Point::new(x, 0.0)).unwrap();
        }
        b.link(NodeId(1), NodeId(2)).unwrap();
        b.link(NodeId(2), NodeId(3)).unwrap();
        b.build().unwrap()
    }

    fn config() -> CentralConfig {
        CentralConfig {
            supervisor: SupervisorConfig::default(),
            fault_cost: 0.0,
            step_time_s: 5.0,
            arrived_within_m: 0.04,
            heading_within_rad: 10f64.to_radians(),
            association_jump_m: 0.3,
            one_step_robust: true,
            heuristic_weight: 1.0,
            plan_budget: crate::plan::Budget::default(),
            lost_after_s: 0.51,
            lifelong: None,
            stall_retry_s: 5.0,
            watchdog_s: 30.0,
        }
    }

    /// A track on node 1 heading +X with `goals` (node ids) and a plan through `path`
    /// (node id, compass heading, action), k = 0 first.
    /// Robot 1 on node 1, bound for node 3 along the row: its start, then a move to node 2
    /// and one to node 3, facing east.
    fn east_to_node_3(map: &Map) -> RobotTrack {
        track(
            map,
            &[3],
            &[
                (1, 2, Action::Start),
                (2, 2, Action::Move),
                (3, 2, Action::Move),
            ],
        )
    }

    fn track(map: &Map, goals: &[u32], path: &[(u32, u8, Action)]) -> RobotTrack {
        let n = |id| map.index_of(NodeId(id)).unwrap();
        let pose = Pose::new(0.0, 0.0, 0.0);
        let mut t = RobotTrack::new(
            RobotId(1),
            pose,
            n(1),
            goals.iter().map(|&g| n(g)).collect(),
        );
        let steps = path
            .iter()
            .enumerate()
            .map(|(k, &(id, h, action))| PlanStep {
                k: Step(k as u32),
                node: n(id),
                heading: Heading::new(h).unwrap(),
                action,
            })
            .collect();
        t.install(
            &RobotPlan {
                id: RobotId(1),
                priority: 1,
                steps,
            },
            0.0,
        );
        t
    }

    fn at(t: &mut RobotTrack, x_m: f64, theta_rad: f64) {
        t.pose = Pose::new(x_m, 0.0, theta_rad);
    }

    /// Heard, but never seen to drive a list: the robot may hold no list at all, and its own
    /// Recovery Mode would plan from where it stands. A wait done by the clock proves nothing;
    /// the move to node 2 does.
    #[test]
    fn a_robot_never_seen_to_drive_may_hold_no_list() {
        let map = row();
        let mut t = track(
            &map,
            &[3],
            &[
                (1, 2, Action::Start),
                (1, 2, Action::Wait),
                (2, 2, Action::Move),
                (3, 2, Action::Move),
            ],
        );
        assert_eq!(
            t.lists_maybe_held(),
            Vec::new(),
            "never heard: it has no list to hold"
        );
        t.link.first_heard();
        t.seen_s = 0.1;
        t.advance(&map, &config(), 6.0);
        assert_eq!(t.current, 2, "the wait is done");
        assert_eq!(t.lists_maybe_held(), vec![(Vec::new(), 0)]);
        at(&mut t, 0.2, 0.0);
        t.advance(&map, &config(), 7.0);
        assert!(t.driven);
        assert_eq!(t.lists_maybe_held(), Vec::new());
    }

    /// Every plan replaced since the robot was last heard on a trusted link may still be the
    /// list it holds: a frame heard through a flickering link (`seen_s` moves on, `trusted_s`
    /// does not) proves no list reached it. Once the link is trusted again, none is.
    #[test]
    fn the_lists_replaced_since_the_link_was_last_trusted_may_be_held() {
        let map = row();
        let path = |nodes: &[u32]| -> RobotPlan {
            let n = |id| map.index_of(NodeId(id)).unwrap();
            RobotPlan {
                id: RobotId(1),
                priority: 1,
                steps: nodes
                    .iter()
                    .enumerate()
                    .map(|(k, &id)| PlanStep {
                        k: Step(k as u32),
                        node: n(id),
                        heading: Heading::new(2).unwrap(),
                        action: if k == 0 { Action::Start } else { Action::Move },
                    })
                    .collect(),
            }
        };
        let mut t = track(&map, &[3], &[(1, 2, Action::Start), (2, 2, Action::Move)]);
        let first = t.steps.clone();
        t.link.first_heard();
        (t.driven, t.seen_s, t.trusted_s) = (true, 1.0, 1.0);
        assert_eq!(t.lists_maybe_held(), Vec::new());
        t.install(&path(&[1, 2, 3]), 2.0);
        let second = t.steps.clone();
        // Heard for one frame at 2.5 s, on a relink not yet confirmed.
        t.seen_s = 2.5;
        t.install(&path(&[2, 3]), 3.0);
        let held: Vec<_> = t.lists_maybe_held().into_iter().map(|(s, _)| s).collect();
        assert_eq!(held, vec![first, second.clone()]);
        // Trusted at 3.5 s: the plan of 3.0 s has reached it, and an older one is dropped at the
        // next install.
        t.trusted_s = 3.5;
        assert_eq!(t.lists_maybe_held(), Vec::new());
        t.install(&path(&[2, 1]), 4.0);
        assert_eq!(t.replaced.len(), 1);
        assert_eq!(t.lists_maybe_held().len(), 1);
        assert_ne!(t.lists_maybe_held()[0].0, second);
    }

    /// Released from a hold, the robot may still hold the hold list (one step, on the node and
    /// heading before its current step) until it is heard on a trusted link again.
    #[test]
    fn a_hold_list_may_be_held_until_the_link_is_trusted_again() {
        let map = row();
        let mut t = east_to_node_3(&map);
        t.link.first_heard();
        (t.driven, t.seen_s, t.trusted_s) = (true, 1.0, 1.0);
        t.current = 2;
        let held_on = t.steps[1];
        assert_eq!(t.hold_step(), Some(held_on));
        assert_eq!(t.hold_list(&map).steps.len(), 1);
        t.hold_ended(2.0);
        assert_eq!(t.lists_maybe_held(), vec![(vec![held_on], 0)]);
        t.trusted_s = 2.5;
        assert_eq!(t.lists_maybe_held(), Vec::new());
        // On its plan's first step there is no step before: the hold list is its own list.
        t.current = 0;
        assert_eq!(t.hold_step(), None);
    }

    /// A plan kept through a replan is re-based on it: the last step done becomes k = 0 and the
    /// current one k = 1, as for a robot the replan planned; what is left to do is unchanged.
    #[test]
    fn a_kept_plan_is_re_based_on_the_replan() {
        let map = row();
        let mut t = track(
            &map,
            &[3],
            &[
                (1, 2, Action::Start),
                (2, 2, Action::Move),
                (2, 2, Action::Wait),
                (3, 2, Action::Move),
            ],
        );
        at(&mut t, 0.2, 0.0);
        t.advance(&map, &config(), 0.1);
        t.advance(&map, &config(), 6.0);
        assert_eq!(t.current, 3, "start, move to 2 and the wait are done");
        let (before, list) = (t.remaining_nodes(), t.command_list(&map));
        t.rebase();
        assert_eq!(t.current, 1);
        assert_eq!(t.steps.len(), 2);
        let ks: Vec<u32> = t.steps.iter().map(|s| s.k.0).collect();
        assert_eq!(ks, [0, 1]);
        assert_eq!(t.remaining_nodes(), before);
        let after = t.command_list(&map);
        assert_eq!(after.steps.len(), list.steps.len());
        assert_eq!((after.steps[0].x_m, after.steps[0].index), (0.4, 1));
        // Nothing done yet: nothing is dropped.
        let mut fresh = track(&map, &[3], &[(1, 2, Action::Start), (2, 2, Action::Move)]);
        fresh.current = 0;
        fresh.rebase();
        assert_eq!((fresh.current, fresh.steps.len()), (0, 2));
    }

    /// A plan run out sends its last step, not an empty list, while the robot belongs to its
    /// node: before the mission is over (a replan parked the robot where it stands) and after
    /// it (at rest), so a robot caught turning is held on the planned heading, and its
    /// Recovery Mode starts where the central predicts (soak cases 976 and 341). A robot that
    /// has left the node stops where it is (case 8111).
    #[test]
    fn a_plan_run_out_holds_the_robot_on_its_last_step() {
        let map = row();
        let n = |id| map.index_of(NodeId(id)).unwrap();
        let mut parked = track(&map, &[3], &[(2, 4, Action::Start)]);
        assert_eq!(parked.current, 1, "the start is done at once");
        assert!(
            parked.command_list(&map).steps.is_empty(),
            "on node 1, it has left node 2: it stops where it is"
        );
        parked.node = n(2);
        let list = parked.command_list(&map);
        assert!(!list.at_destination);
        assert_eq!(list.steps.len(), 1);
        let held = list.steps[0];
        assert_eq!((held.x_m, held.heading.compass(), held.index), (0.2, 4, 0));
        let mut resting = track(&map, &[2], &[(1, 2, Action::Start), (2, 6, Action::Move)]);
        resting.done = true;
        resting.node = n(2);
        let list = resting.command_list(&map);
        assert!(list.at_destination);
        let rest: Vec<(f64, u8)> = list
            .steps
            .iter()
            .map(|s| (s.x_m, s.heading.compass()))
            .collect();
        assert_eq!(rest, [(0.2, 6)]);
        let mut unplanned = track(&map, &[3], &[]);
        unplanned.steps.clear();
        assert!(unplanned.command_list(&map).steps.is_empty());
    }

    /// A kept plan is cut short before the first node to avoid. A move already under way onto
    /// a node to avoid is turned back to the node it left while the robot still belongs to that
    /// node; past the middle of the link it is left to finish (stopping on the link would hold
    /// it), and the cut comes after it.
    #[test]
    fn a_plan_stops_short_of_nodes_to_avoid_and_turns_back_a_move_short_of_the_middle() {
        let map = row();
        let n = |id| map.index_of(NodeId(id)).unwrap();
        let path = [
            (1, 2, Action::Start),
            (2, 2, Action::Move),
            (3, 2, Action::Move),
        ];
        let run = |at_x: f64, node: u32, avoid: u32| {
            let mut t = track(&map, &[3], &path);
            at(&mut t, 0.0, 0.0);
            t.advance(&map, &config(), 0.1);
            at(&mut t, at_x, 0.0);
            t.node = n(node);
            let cut = t.stop_short_of(&BTreeSet::from([n(avoid)]), &map, 0.04, 0.0);
            let targets: Vec<f64> = t.command_list(&map).steps.iter().map(|s| s.x_m).collect();
            (cut, t.steps.len(), t.remaining_nodes(), targets)
        };
        let plan = |at_x, node, avoid| {
            let (cut, steps, nodes, _) = run(at_x, node, avoid);
            (cut, steps, nodes)
        };
        assert_eq!(plan(0.0, 1, 3), (Some(n(3)), 2, vec![n(2)]));
        assert_eq!(plan(0.0, 1, 2), (Some(n(2)), 1, vec![]));
        // Short of the middle of the link to node 2, which is to be avoided: back to node 1
        // (the node it belongs to, so no node is left ahead), its list a move to x = 0.
        assert_eq!(plan(0.08, 1, 2), (Some(n(2)), 2, vec![]));
        assert_eq!(run(0.08, 1, 2).3, vec![0.0]);
        // Past the middle it belongs to node 2: that move goes on.
        assert_eq!(plan(0.12, 2, 2), (None, 3, vec![n(3)]));
        assert_eq!(run(0.12, 2, 2).3, vec![0.2, 0.4]);
        // Short of the middle, with only a later node to avoid: the move goes on, cut after.
        assert_eq!(plan(0.08, 1, 3), (Some(n(3)), 2, vec![n(2)]));
        // The node it stands on is never a reason to stop.
        assert_eq!(plan(0.0, 1, 1), (None, 3, vec![n(2), n(3)]));
    }

    /// A list cut short is a new list the robot may never have heard: until it is heard on a
    /// trusted link, the uncut one is among the lists it may hold (soak case 7397), and a cut
    /// that changes nothing records nothing.
    #[test]
    fn a_list_cut_short_may_still_be_held_uncut() {
        let map = row();
        let n = |id| map.index_of(NodeId(id)).unwrap();
        let mut t = east_to_node_3(&map);
        t.link.first_heard();
        at(&mut t, 0.0, 0.0);
        t.advance(&map, &config(), 0.1);
        (t.driven, t.seen_s, t.trusted_s) = (true, 1.0, 1.0);
        let uncut = t.steps.clone();
        let current = t.current;
        assert_eq!(
            t.stop_short_of(&BTreeSet::from([n(1)]), &map, 0.04, 2.0),
            None
        );
        assert_eq!(t.lists_maybe_held(), Vec::new(), "nothing was cut");
        assert_eq!(
            t.stop_short_of(&BTreeSet::from([n(3)]), &map, 0.04, 2.0),
            Some(n(3))
        );
        assert_ne!(t.steps, uncut);
        assert_eq!(t.lists_maybe_held(), vec![(uncut, current)]);
        t.trusted_s = 2.5;
        assert_eq!(t.lists_maybe_held(), Vec::new(), "heard since the cut");
    }

    /// A robot sent off its next goal (locked) while already driving away is not turned back
    /// to arrive there first: its way-out plan's start is done at once.
    #[test]
    fn a_way_out_starts_at_once_even_on_the_next_goal() {
        let map = row();
        let n = |id| map.index_of(NodeId(id)).unwrap();
        let plan = RobotPlan {
            id: RobotId(1),
            priority: 1,
            steps: vec![
                PlanStep {
                    k: Step(0),
                    node: n(1),
                    heading: Heading::new(2).unwrap(),
                    action: Action::Start,
                },
                PlanStep {
                    k: Step(1),
                    node: n(2),
                    heading: Heading::new(2).unwrap(),
                    action: Action::Move,
                },
            ],
        };
        let fresh = |way_out: bool| {
            let mut t = track(&map, &[1], &[(1, 2, Action::Start)]);
            at(&mut t, 0.07, 0.0);
            if way_out {
                t.install_way_out(&plan, 1.0);
            } else {
                t.install(&plan, 1.0);
            }
            t.current
        };
        assert_eq!(fresh(false), 0, "on its goal, the start waits for arrival");
        assert_eq!(fresh(true), 1, "a way out does not");
    }

    #[test]
    fn a_move_not_begun_names_the_node_ahead_and_the_hold_list_keeps_the_robot_put() {
        let map = row();
        let mut t = east_to_node_3(&map);
        at(&mut t, 0.0, 0.0);
        t.advance(&map, &config(), 0.1);
        assert_eq!(
            t.current, 1,
            "the start step is done, the move to 2 is current"
        );
        assert_eq!(t.move_not_begun(&map, 0.04), map.index_of(NodeId(2)));
        let hold = t.hold_list(&map);
        assert_eq!(hold.steps.len(), 1);
        assert_eq!((hold.steps[0].x_m, hold.steps[0].y_m), (0.0, 0.0));
        assert!(!hold.at_destination);
        // Under way: the move has begun, so nothing is held.
        at(&mut t, 0.05, 0.0);
        assert_eq!(t.move_not_begun(&map, 0.04), None);
    }

    #[test]
    fn a_rest_station_passed_on_the_way_is_reached_only_by_the_last_step() {
        let map = row();
        // Rest at 2: the plan passes it, steps aside to 3 for another robot and comes back.
        let mut t = track(
            &map,
            &[2],
            &[
                (1, 2, Action::Start),
                (2, 2, Action::Move),
                (3, 2, Action::Move),
                (3, 6, Action::Rotate),
                (2, 6, Action::Move),
            ],
        );
        at(&mut t, 0.2, 0.0);
        let done = t.advance(&map, &config(), 1.0);
        assert_eq!(done.len(), 1);
        assert_eq!(done[0].goal, None, "passing the rest station is no arrival");
        assert_eq!(
            t.goals.len(),
            1,
            "a replan now must still send it back to 2"
        );
        at(&mut t, 0.4, std::f64::consts::PI);
        assert_eq!(t.advance(&map, &config(), 2.0).len(), 2);
        assert!(!t.done);
        at(&mut t, 0.2, std::f64::consts::PI);
        let done = t.advance(&map, &config(), 3.0);
        assert_eq!(done[0].goal, map.index_of(NodeId(2)));
        assert!(done[0].mission_done && t.done && t.goals_reached == 1);
        assert_eq!(t.tasks_done(1), 1);
        // Sent off its rest station and back, it arrives twice, and has still done 1 task.
        let rest = map.index_of(NodeId(2)).unwrap();
        t.reopen(vec![rest]);
        assert_eq!(
            t.tasks_done(1),
            0,
            "away from rest, its arrival is not done"
        );
        t.goals_reached += 1;
        t.goals.clear();
        t.done = true;
        assert_eq!(t.tasks_done(1), 1);
        t.lose(4.0);
        assert_eq!(t.tasks_done(1), 0, "silent at rest is not done");
    }

    #[test]
    fn a_robot_heard_again_past_the_middle_of_a_link_has_not_arrived() {
        let map = row();
        let mut t = east_to_node_3(&map);
        // Silent since node 1, seen again 7 cm short of node 3: it belongs to node 3 already.
        at(&mut t, 0.33, 0.0);
        let done = t.catch_up(map.index_of(NodeId(3)).unwrap(), 10.0);
        assert_eq!(done.len(), 1, "the move to 2 was done while silent");
        assert!(!t.done && t.goals.len() == 1);
        assert!(t.advance(&map, &config(), 10.1).is_empty());
        at(&mut t, 0.4, 0.0);
        let done = t.advance(&map, &config(), 12.0);
        assert!(done[0].mission_done && t.done);
    }
}
