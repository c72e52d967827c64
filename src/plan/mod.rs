//! TEA*, the Time Enhanced A* of the Path Planning Sub-Module (thesis 2.2.2.2, 3.4.2, 4.2.3):
//! prioritised multi-robot planning over time layers, with waits and rotations as steps, the
//! paths of higher-priority robots as moving obstacles, locked fault areas as immovable
//! obstacles, and a dynamic cost on fault-prone nodes.
//!
//! Fleet rules, in the order the planner applies them:
//! - Robots with goals are planned in priority order (lower number first, then robot id). Each
//!   planned path is reserved node-at-k; a later robot may neither enter a reserved node-layer nor
//!   swap places with a robot along a link.
//! - Robots not yet planned are obstacles at their current node at k = 0 and k = 1 only, the
//!   thesis's deadlock rule.
//! - A robot holds its final node from its arrival to the horizon, so it may only end its path at
//!   a node that no earlier path visits later. A robot without goals is a static obstacle.
//! - The horizon is `T_max = 2 x (longest goal-chain lower bound) + 4 x robots + 16 + window`
//!   (window at most 16): room for detours and for every robot to wait a few steps for each other.
//! - A robot that finds no path is raised to the front of the order and the fleet replanned
//!   (thesis 2.1.2, adaptive priority), at most `min(2 x robots, 4)` times per round.
//! - Beyond the thesis: if a round fails, the next round has robots not yet planned block their
//!   node for 8 layers, then for good, so that an earlier robot waits for a later one to clear a
//!   corridor instead of walling it in. Only then is the error returned, naming the robot and
//!   the cause of the last failure.
//! - Every search and every replan has an expansion budget, so a replan ends in bounded time.
//!
//! Pure: no I/O, no clock, no randomness; the same request gives the same plan.

pub mod complete;
mod heuristic;
mod reservation;
mod search;
mod sipp;
mod step;
mod verify;

pub use step::{Action, PlanStep, Step};
pub use verify::{verify, PlanBreach};

use crate::geometry::Heading;
use crate::map::{Map, NodeId, NodeIdx};
use crate::mission::{Mission, RobotId};
use heuristic::{Heuristics, UNREACHABLE};
use reservation::Reservations;
use search::{Failure, Obstacles, Prechecks, Query, Scratch, NO_NODE, STEP_COST};
use sipp::IntervalSearch;
use std::collections::VecDeque;

/// How long robots not yet planned block their current node, tried in turn: the thesis's
/// k = 0 and 1 first (2.2.2.2), then 8 layers, then for good. Longer windows make robots planned
/// earlier wait for, or drive round, a robot that is still parked, instead of boxing it in.
const DEADLOCK_WINDOWS: [u32; 3] = [2, 8, u32::MAX];

/// The heuristic weight of a request that does not set one (`PlanRequest::heuristic_weight`).
pub const DEFAULT_HEURISTIC_WEIGHT: f64 = 1.0;

/// How much searching one replan may do, so that it ends in bounded time, and which planner
/// goes first.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// Expansions of one robot's search.
    pub search_expansions: u32,
    /// Expansions of the whole replan, every order and window included.
    pub plan_expansions: u64,
    /// Robots with goals from which the fleet is dense: the complete planner plans it first,
    /// and TEA* only if that finds no plan within its bound.
    pub dense_fleet_robots: u32,
}

impl Budget {
    /// The budget a mission's `[planner]` table sets, the defaults where it sets none.
    pub fn of_mission(planner: &crate::mission::PlannerConfig) -> Self {
        let defaults = Self::default();
        Self {
            search_expansions: planner
                .search_expansions
                .unwrap_or(defaults.search_expansions),
            plan_expansions: planner.plan_expansions.unwrap_or(defaults.plan_expansions),
            dense_fleet_robots: planner
                .dense_fleet_robots
                .unwrap_or(defaults.dense_fleet_robots),
        }
    }
}

impl Default for Budget {
    /// A few tens of milliseconds per robot, so a walled-in robot costs little, and well under a
    /// second per replan on the shop floor.
    fn default() -> Self {
        Self {
            search_expansions: 100_000,
            plan_expansions: 4_000_000,
            dense_fleet_robots: DENSE_FLEET_ROBOTS,
        }
    }
}
/// The largest extra cost of one node, in thousandths of a step (1000 steps): far above any
/// detour on a shop floor, and low enough that no path cost overflows.
const MAX_FAULT_EXTRA: u32 = 1_000_000;
/// Adaptive-priority raises per deadlock window, at most.
const MAX_RAISES_PER_WINDOW: usize = 4;

/// One robot's state and remaining goals at replan time.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotRequest {
    pub id: RobotId,
    pub node: NodeIdx,
    pub heading: Heading,
    /// Remaining workstations in order, then the rest station; empty when the mission is over.
    pub goals: Vec<NodeIdx>,
    /// Lower plans first.
    pub priority: u32,
    /// Recovery Mode: the robot may cross locked nodes and pays no fault cost (thesis 5).
    pub ignore_faults: bool,
}

/// Everything a replan needs besides the map.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanRequest {
    pub robots: Vec<RobotRequest>,
    /// Per node (map order): probability of a communication fault; empty means none anywhere.
    pub fault_probability: Vec<f64>,
    /// COST of thesis eq. 4.2, in steps.
    pub fault_cost: f64,
    /// Nodes of locked fault areas.
    pub locked: Vec<NodeIdx>,
    /// Weight on the heuristic: 1.0 is plain A*, optimal for each robot given the robots before
    /// it, as the thesis's TEA*. Above 1 the search is greedier and each path at most that factor
    /// costlier than its optimum: for large fleets, where waits make plain A* expand every
    /// detour that fits in a wait.
    pub heuristic_weight: f64,
    /// 1-robust plans (the default, see `search.rs`): no robot takes a node one layer before or
    /// after another holds it. `false` gives the thesis's TEA*, which forbids only same-layer
    /// conflicts and swaps; kept for experiments that measure what robustness buys.
    pub one_step_robust: bool,
    /// Turning on the spot takes steps, as on the thesis's robots (3.4.4): always on in the
    /// product. Off, a robot moves along any link in one step, for side-by-side figures with
    /// planners that have no headings (`agv bench mapf --headings off`).
    pub rotations: bool,
}

impl PlanRequest {
    /// The initial request of a mission: every robot at its start with all its goals, priority
    /// in file order.
    pub fn from_mission(mission: &Mission, map: &Map) -> Self {
        let robots = mission
            .robots
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let goals = r.goal_nodes(map);
                RobotRequest {
                    id: r.id,
                    node: r.start,
                    heading: r.heading,
                    goals,
                    priority: i as u32 + 1,
                    ignore_faults: false,
                }
            })
            .collect();
        Self {
            heuristic_weight: mission
                .planner
                .heuristic_weight
                .unwrap_or(DEFAULT_HEURISTIC_WEIGHT),
            one_step_robust: mission.planner.one_step_robust,
            ..Self::without_faults(robots, mission.planner.fault_cost)
        }
    }

    /// `robots` on a floor with no fault known yet and nothing locked: plain A* (weight 1),
    /// 1-robust; `fault_cost` is what a fault-prone node will cost (thesis eq. 4.2).
    pub fn without_faults(robots: Vec<RobotRequest>, fault_cost: f64) -> Self {
        Self {
            robots,
            fault_probability: Vec::new(),
            fault_cost,
            locked: Vec::new(),
            heuristic_weight: DEFAULT_HEURISTIC_WEIGHT,
            one_step_robust: true,
            rotations: true,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct RobotPlan {
    pub id: RobotId,
    /// 1 = planned first, after any adaptive raise.
    pub priority: u32,
    /// k = 0 (the start) to the arrival at the rest station.
    pub steps: Vec<PlanStep>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct FleetPlan {
    /// In the order of the request.
    pub robots: Vec<RobotPlan>,
    /// The last layer at which any robot arrives.
    pub makespan: Step,
    /// How many times a robot was raised to the front (adaptive priority).
    pub priority_raises: u32,
    /// Search expansions over all robots and attempts.
    pub expansions: u64,
    /// Made by the complete planner (`complete`): the fleet is dense
    /// (`Budget::dense_fleet_robots`), or prioritised TEA* found no plan.
    pub fallback: bool,
}

impl FleetPlan {
    /// A plan from each robot's (id, priority, states: node index and heading per
    /// layer, k = 0 first), in the request's order; the makespan is the longest path's. Made
    /// by TEA* (`fallback` false) unless the caller says otherwise.
    fn of_states(
        robots: impl Iterator<Item = (RobotId, u32, Vec<(u32, Heading)>)>,
        priority_raises: u32,
        expansions: u64,
    ) -> Self {
        let mut makespan = Step(0);
        let robots = robots
            .map(|(id, priority, states)| {
                makespan = makespan.max(Step(states.len().saturating_sub(1) as u32));
                RobotPlan {
                    id,
                    priority,
                    steps: steps_of(&states),
                }
            })
            .collect();
        Self {
            robots,
            makespan,
            priority_raises,
            expansions,
            fallback: false,
        }
    }
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanError {
    #[error("robot {0} appears twice in the request")]
    DuplicateRobot(RobotId),
    #[error("robot {robot}: node index {index} is not on the map")]
    UnknownNode { robot: RobotId, index: u32 },
    #[error("locked node index {index} is not on the map")]
    UnknownLockedNode { index: u32 },
    #[error("robots {0} and {1} are both on node {2}")]
    SharedNode(RobotId, RobotId, NodeId),
    #[error("robot {robot}: node {goal} cannot be reached from node {from}")]
    Unreachable {
        robot: RobotId,
        from: NodeId,
        goal: NodeId,
    },
    #[error("robot {robot}: node {goal} is cut off from node {from} by locked fault areas")]
    CutOff {
        robot: RobotId,
        from: NodeId,
        goal: NodeId,
    },
    #[error("robot {robot}: no conflict-free path within {horizon} steps, in any priority order tried (other robots block it)")]
    NoConflictFreePath { robot: RobotId, horizon: u32 },
    #[error("robot {robot}: a goal is held for good by a robot that rests there first, in every order tried")]
    GoalHeld { robot: RobotId },
    #[error("robot {robot}: its goals are walled off by robots resting on the way, in every order tried")]
    WalledOff { robot: RobotId },
    #[error("robot {robot}: no path found within the planner's search budget (a crowded or walled-in floor)")]
    SearchBudget { robot: RobotId },
    /// The complete fallback tried every configuration the fleet can reach: no 1-robust plan
    /// exists with these locks (`cause` is what prioritised TEA* ran into).
    #[error("{cause}; and no plan exists at all: {}", proof_of_no_plan(*.configurations))]
    NoPlanExists {
        /// The robot TEA* found no path for.
        robot: Option<RobotId>,
        cause: String,
        configurations: usize,
    },
    #[error("too many robots for one plan ({0}; at most 65534)")]
    TooManyRobots(usize),
    /// The plan found breaks the planner's own rules (`verify`): refused, never sent.
    #[error("the plan found breaks the planner's rules and is refused: {0}")]
    Breach(PlanBreach),
}

impl PlanError {
    /// The robot the failure is about, when it names one.
    pub fn robot(&self) -> Option<RobotId> {
        match self {
            PlanError::DuplicateRobot(robot)
            | PlanError::UnknownNode { robot, .. }
            | PlanError::Unreachable { robot, .. }
            | PlanError::CutOff { robot, .. }
            | PlanError::NoConflictFreePath { robot, .. }
            | PlanError::GoalHeld { robot }
            | PlanError::WalledOff { robot }
            | PlanError::SearchBudget { robot } => Some(*robot),
            PlanError::NoPlanExists { robot, .. } => *robot,
            PlanError::UnknownLockedNode { .. }
            | PlanError::SharedNode(..)
            | PlanError::TooManyRobots(_)
            | PlanError::Breach(_) => None,
        }
    }
}

/// One try at planning the fleet in a given order.
struct Attempt<'a> {
    request: &'a PlanRequest,
    order: &'a [usize],
    finished: &'a [usize],
    chain_bounds: &'a [Vec<u32>],
    horizon: u32,
    /// Robots not yet planned block their node for layers `k < window`.
    window: u32,
    weight_milli: u32,
}

/// The planner for one map: its move table, cached heuristic tables and reusable buffers.
pub struct Planner {
    node_ids: Vec<NodeId>,
    diagonal_links: bool,
    move_target: Vec<u32>,
    heuristics: Heuristics,
    scratch: Scratch,
    intervals: IntervalSearch,
    prechecks: Prechecks,
    reservations: Reservations,
    pending_starts: Vec<u16>,
    locked: Vec<bool>,
    fault_extra: Vec<u32>,
    /// Requests the complete fallback failed on lately (a digest each, with what it found): a
    /// central asks the same thing again every cycle while a robot is stuck, and the answer
    /// does not change.
    fallback_failures: VecDeque<(u64, complete::Failure)>,
    /// The complete fallback's bound (`complete::MAX_POPS`), lower for tests of many requests.
    fallback_pops: usize,
    budget: Budget,
    /// The complete planner's distance tables, kept across replans.
    complete_tables: complete::Tables,
}

/// Robots with goals from which a fleet counts as dense and the complete planner plans it
/// first (`Budget::dense_fleet_robots`). Measured on the Moving AI warehouse (README,
/// "Warehouse scale"): at 300 robots prioritised TEA* plans in 130-250 ms at 1.3x the lower
/// bound where the complete planner takes 40 ms at 2.2-2.6x; at 400 it found no plan for 2 of
/// 3 instances after 300 ms.
pub const DENSE_FLEET_ROBOTS: u32 = 400;

/// Fallback failures remembered (`Planner::fallback_failures`).
const FALLBACK_FAILURES_KEPT: usize = 64;

impl Planner {
    pub fn new(map: &Map) -> Self {
        let nodes = map.node_count();
        let mut move_target = vec![NO_NODE; nodes * Heading::COUNT];
        for i in 0..nodes {
            for h in 0..Heading::COUNT {
                if let Some(t) = map.move_target(NodeIdx(i as u32), Heading::wrapping(h)) {
                    move_target[i * Heading::COUNT + h] = t.0;
                }
            }
        }
        let diagonal_links = move_target
            .iter()
            .enumerate()
            .any(|(s, &t)| t != NO_NODE && s % 2 == 1);
        Self {
            node_ids: map.nodes().iter().map(|n| n.id).collect(),
            diagonal_links,
            heuristics: Heuristics::new(nodes, &move_target),
            move_target,
            scratch: Scratch::default(),
            intervals: IntervalSearch::default(),
            prechecks: Prechecks::default(),
            reservations: Reservations::new(nodes),
            pending_starts: vec![0; nodes],
            locked: vec![false; nodes],
            fault_extra: vec![0; nodes],
            fallback_failures: VecDeque::new(),
            fallback_pops: complete::MAX_POPS,
            budget: Budget::default(),
            complete_tables: complete::Tables::default(),
        }
    }

    /// Sets how much searching a replan may do.
    pub fn set_budget(&mut self, budget: Budget) {
        self.budget = budget;
    }

    /// Whether the fleet is dense (`Budget::dense_fleet_robots`).
    fn is_dense(&self, request: &PlanRequest) -> bool {
        let planned = request
            .robots
            .iter()
            .filter(|r| !r.goals.is_empty())
            .count();
        planned >= self.budget.dense_fleet_robots.max(1) as usize
    }

    /// Computes the tables `plan` will use for `request` (TEA*'s heuristic tables for its
    /// goals, unless the fleet is dense), so that a benchmark can time them apart. `plan`
    /// computes whatever is missing itself.
    pub fn prepare(&mut self, request: &PlanRequest) {
        if self.is_dense(request) {
            return;
        }
        self.heuristics.count_rotations(request.rotations);
        for robot in &request.robots {
            for &goal in &robot.goals {
                if goal.index() < self.nodes() {
                    self.heuristics.table(goal);
                }
            }
        }
    }

    /// The fewest steps `robot` needs to visit its goals in order alone on the floor (turns
    /// counted if `rotations`), or `None` if it cannot: what benchmarks hold sums of costs and
    /// makespans against. Leaves the tables it computes cached for the next `plan`.
    pub fn lower_bound(&mut self, robot: &RobotRequest, rotations: bool) -> Option<u32> {
        self.heuristics.count_rotations(rotations);
        let Some(&first) = robot.goals.first() else {
            return Some(0);
        };
        let start = robot.node.index() * Heading::COUNT + robot.heading.index();
        let mut steps = u32::from(*self.heuristics.table(first).get(start)?);
        for pair in robot.goals.windows(2) {
            steps += u32::from(self.heuristics.node_distance(pair[0], pair[1]));
        }
        (steps < u32::from(UNREACHABLE)).then_some(steps)
    }

    fn nodes(&self) -> usize {
        self.node_ids.len()
    }

    /// Bounds the complete fallback's search to `pops` constraint pops (never above
    /// `complete::MAX_POPS`); 0 turns the fallback off.
    pub fn limit_fallback(&mut self, pops: usize) {
        self.fallback_pops = pops.min(complete::MAX_POPS);
        self.fallback_failures.clear();
    }

    /// Plans every robot of the request (thesis TEA*, with adaptive priority).
    pub fn plan(&mut self, request: &PlanRequest) -> Result<FleetPlan, PlanError> {
        self.validate(request)?;
        self.heuristics.count_rotations(request.rotations);
        self.locked.fill(false);
        for n in &request.locked {
            self.locked[n.index()] = true;
        }
        for (i, extra) in self.fault_extra.iter_mut().enumerate() {
            let p = request.fault_probability.get(i).copied().unwrap_or(0.0);
            let cost = request.fault_cost * p * f64::from(STEP_COST);
            *extra = if cost.is_finite() && cost > 0.0 {
                cost.round().min(f64::from(MAX_FAULT_EXTRA)) as u32
            } else {
                0
            };
        }
        // A dense fleet: the complete planner first. If it finds no plan within its bound,
        // TEA* tries and explains what stops it (the complete planner's failure is remembered,
        // so it does not run twice).
        if self.is_dense(request) {
            if let Ok(paths) = self.fall_back(request) {
                return Ok(Self::complete_plan(request, paths, 0, 0));
            }
        }

        let mut chain_bounds = Vec::with_capacity(request.robots.len());
        for robot in &request.robots {
            let mut chain = vec![0u32; robot.goals.len()];
            for j in (1..robot.goals.len()).rev() {
                let d = self
                    .heuristics
                    .node_distance(robot.goals[j - 1], robot.goals[j]);
                if d == UNREACHABLE {
                    let (from, goal) = (
                        self.node_ids[robot.goals[j - 1].index()],
                        self.node_ids[robot.goals[j].index()],
                    );
                    return Err(PlanError::Unreachable {
                        robot: robot.id,
                        from,
                        goal,
                    });
                }
                chain[j - 1] = chain[j] + u32::from(d);
            }
            chain_bounds.push(chain);
        }
        let mut active: Vec<usize> = (0..request.robots.len())
            .filter(|&i| !request.robots[i].goals.is_empty())
            .collect();
        active.sort_by_key(|&i| (request.robots[i].priority, request.robots[i].id));
        let finished: Vec<usize> = (0..request.robots.len())
            .filter(|&i| request.robots[i].goals.is_empty())
            .collect();

        let mut longest_chain = 0u32;
        for &i in &active {
            let r = &request.robots[i];
            let first = self.heuristics.table(r.goals[0])
                [r.node.index() * Heading::COUNT + r.heading.index()];
            if first == UNREACHABLE {
                let (from, goal) = (
                    self.node_ids[r.node.index()],
                    self.node_ids[r.goals[0].index()],
                );
                return Err(PlanError::Unreachable {
                    robot: r.id,
                    from,
                    goal,
                });
            }
            longest_chain = longest_chain.max(u32::from(first) + chain_bounds[i][0]);
        }
        let weight = if request.heuristic_weight.is_finite() {
            request.heuristic_weight.clamp(1.0, 10.0)
        } else {
            1.0
        };
        let weight_milli = (weight * 1000.0).round() as u32;
        let initial_order = active;
        let mut expansions = 0u64;
        let mut priority_raises = 0;
        let mut last_failure = None;
        for window in DEADLOCK_WINDOWS {
            if expansions >= self.budget.plan_expansions {
                break;
            }
            let horizon = 2 * longest_chain + 4 * initial_order.len() as u32 + 16 + window.min(16);
            let mut order = initial_order.clone();
            let mut raises = 0;
            loop {
                let ctx = Attempt {
                    request,
                    order: &order,
                    finished: &finished,
                    chain_bounds: &chain_bounds,
                    horizon,
                    window,
                    weight_milli,
                };
                match self.attempt(&ctx, &mut expansions) {
                    Ok(mut paths) => {
                        let robots = request.robots.iter().enumerate().map(|(i, robot)| {
                            let rank = order.iter().position(|&a| a == i).or_else(|| {
                                finished
                                    .iter()
                                    .position(|&f| f == i)
                                    .map(|p| p + order.len())
                            });
                            let states = paths[i]
                                .take()
                                .unwrap_or_else(|| vec![(robot.node.0, robot.heading)]);
                            (robot.id, rank.unwrap_or(0) as u32 + 1, states)
                        });
                        let plan = FleetPlan::of_states(robots, priority_raises, expansions);
                        return Ok(plan);
                    }
                    Err((slot, failure)) => {
                        last_failure = Some((order[slot], failure, horizon));
                        if slot == 0
                            || raises >= (2 * order.len()).min(MAX_RAISES_PER_WINDOW)
                            || expansions >= self.budget.plan_expansions
                        {
                            break;
                        }
                        // Adaptive priority (thesis 2.1.2): plan the blocked robot first.
                        raises += 1;
                        priority_raises += 1;
                        let blocked = order.remove(slot);
                        order.insert(0, blocked);
                    }
                }
            }
        }
        let (robot, failure, horizon) = last_failure.expect("an attempt ran and failed");
        let error = self.explain(&request.robots[robot], failure, horizon);
        if matches!(
            error,
            PlanError::CutOff { .. } | PlanError::Unreachable { .. }
        ) {
            return Err(error);
        }
        match self.fall_back(request) {
            Ok(paths) => Ok(Self::complete_plan(
                request,
                paths,
                priority_raises,
                expansions,
            )),
            Err(complete::Failure::Unsolvable { configurations }) => Err(PlanError::NoPlanExists {
                robot: error.robot(),
                cause: error.to_string(),
                configurations,
            }),
            Err(complete::Failure::Budget) => Err(error),
        }
    }

    /// A plan of the complete planner: every robot takes part at once, and the request's order
    /// is their priority.
    fn complete_plan(
        request: &PlanRequest,
        paths: complete::Paths,
        priority_raises: u32,
        expansions: u64,
    ) -> FleetPlan {
        let robots = request
            .robots
            .iter()
            .zip(paths)
            .enumerate()
            .map(|(i, (robot, states))| (robot.id, i as u32 + 1, states));
        FleetPlan {
            fallback: true,
            ..FleetPlan::of_states(robots, priority_raises, expansions)
        }
    }

    /// The complete configuration search (`complete`), every robot of the request taking part:
    /// one at rest may step aside and come back. A request it failed on lately fails again at
    /// once.
    fn fall_back(&mut self, request: &PlanRequest) -> Result<complete::Paths, complete::Failure> {
        let digest = fallback_digest(request);
        if let Some(&(_, failure)) = self.fallback_failures.iter().find(|(d, _)| *d == digest) {
            return Err(failure);
        }
        let outcome = self.search_configurations(request);
        if let Err(failure) = outcome {
            if self.fallback_failures.len() == FALLBACK_FAILURES_KEPT {
                self.fallback_failures.pop_front();
            }
            self.fallback_failures.push_back((digest, failure));
        }
        outcome
    }

    fn search_configurations(
        &mut self,
        request: &PlanRequest,
    ) -> Result<complete::Paths, complete::Failure> {
        let agents: Vec<complete::Agent> = request
            .robots
            .iter()
            .map(|r| complete::Agent {
                node: r.node.0,
                heading: r.heading,
                goals: if r.goals.is_empty() {
                    vec![r.node.0]
                } else {
                    r.goals.iter().map(|g| g.0).collect()
                },
                ignore_faults: r.ignore_faults,
            })
            .collect();
        let floor = complete::Floor {
            nodes: self.nodes(),
            move_target: &self.move_target,
            no_node: NO_NODE,
            locked: &self.locked,
            rotations: request.rotations,
        };
        let max_pops = if request.locked.is_empty() {
            self.fallback_pops
        } else {
            self.fallback_pops.min(complete::MAX_POPS_WHILE_LOCKED)
        };
        if max_pops == 0 {
            return Err(complete::Failure::Budget);
        }
        complete::solve(&floor, &agents, max_pops, &mut self.complete_tables)
    }

    /// Plans the robots in `ctx.order`; on failure, the slot of the robot that found no path.
    #[allow(clippy::type_complexity)]
    fn attempt(
        &mut self,
        ctx: &Attempt,
        expansions: &mut u64,
    ) -> Result<Vec<Option<Vec<(u32, Heading)>>>, (usize, Failure)> {
        let nodes = self.nodes();
        let robots = &ctx.request.robots;
        self.reservations.reset(ctx.horizon);
        self.pending_starts.fill(0);
        for &i in ctx.order {
            self.pending_starts[robots[i].node.index()] += 1;
        }
        for &i in ctx.finished {
            self.reservations.hold(robots[i].node.index(), 0);
        }
        let mut paths: Vec<Option<Vec<(u32, Heading)>>> = vec![None; robots.len()];
        let any_fault_cost = self.fault_extra.iter().any(|&e| e > 0);
        for (slot, &i) in ctx.order.iter().enumerate() {
            let robot = &robots[i];
            self.pending_starts[robot.node.index()] -= 1;
            for g in &robot.goals {
                self.heuristics.table(*g);
            }
            let tables: Vec<&[u16]> = robot
                .goals
                .iter()
                .map(|g| self.heuristics.cached(*g))
                .collect();
            let goals: Vec<u32> = robot.goals.iter().map(|g| g.0).collect();
            let query = Query {
                start_node: robot.node.0,
                start_heading: robot.heading,
                goals: &goals,
                tables: &tables,
                chain: &ctx.chain_bounds[i],
                ignore_faults: robot.ignore_faults,
                horizon: ctx.horizon,
                weight_milli: ctx.weight_milli,
                one_step_robust: ctx.request.one_step_robust,
                diagonal_links: self.diagonal_links,
                rotations: ctx.request.rotations,
                max_expansions: self
                    .budget
                    .search_expansions
                    .min(self.budget.plan_expansions.saturating_sub(*expansions) as u32),
            };
            let obstacles = Obstacles {
                reservations: &self.reservations,
                pending_starts: &self.pending_starts,
                pending_window: ctx.window,
                locked: &self.locked,
                fault_extra: &self.fault_extra,
            };
            let result = self
                .prechecks
                .check(nodes, &self.move_target, &query, &obstacles)
                .and_then(|()| {
                    if query.one_step_robust && (robot.ignore_faults || !any_fault_cost) {
                        self.intervals
                            .search(nodes, &self.move_target, &query, &obstacles)
                    } else {
                        self.scratch
                            .search(nodes, &self.move_target, &query, &obstacles)
                    }
                });
            *expansions += u64::from(self.scratch.expansions + self.intervals.expansions);
            self.scratch.expansions = 0;
            self.intervals.expansions = 0;
            let found = result.map_err(|f| (slot, f))?;
            let last = found.states.len() as u32 - 1;
            for (k, &(n, _)) in found.states.iter().enumerate() {
                self.reservations.reserve(n as usize, k as u32, slot as u16);
            }
            self.reservations
                .hold(found.states[last as usize].0 as usize, last);
            paths[i] = Some(found.states);
        }
        Ok(paths)
    }

    fn validate(&self, request: &PlanRequest) -> Result<(), PlanError> {
        if request.robots.len() >= usize::from(u16::MAX) {
            return Err(PlanError::TooManyRobots(request.robots.len()));
        }
        let mut on_node: Vec<Option<RobotId>> = vec![None; self.nodes()];
        let mut ids = std::collections::BTreeSet::new();
        for r in &request.robots {
            if !ids.insert(r.id) {
                return Err(PlanError::DuplicateRobot(r.id));
            }
            for n in std::iter::once(&r.node).chain(&r.goals) {
                if n.index() >= self.nodes() {
                    return Err(PlanError::UnknownNode {
                        robot: r.id,
                        index: n.0,
                    });
                }
            }
            if let Some(other) = on_node[r.node.index()].replace(r.id) {
                return Err(PlanError::SharedNode(
                    other,
                    r.id,
                    self.node_ids[r.node.index()],
                ));
            }
        }
        if let Some(n) = request.locked.iter().find(|n| n.index() >= self.nodes()) {
            return Err(PlanError::UnknownLockedNode { index: n.0 });
        }
        Ok(())
    }

    /// Turns a search failure into the cause an operator can act on.
    fn explain(&self, robot: &RobotRequest, failure: Failure, horizon: u32) -> PlanError {
        let from = self.node_ids[robot.node.index()];
        if !robot.ignore_faults {
            // Which goal, if any, do the locked nodes cut off? A time-free flood fill tells.
            let mut seen = vec![false; self.nodes()];
            let mut stack = vec![robot.node.index()];
            seen[robot.node.index()] = true;
            while let Some(u) = stack.pop() {
                for h in 0..Heading::COUNT {
                    let v = self.move_target[u * Heading::COUNT + h];
                    if v != NO_NODE && !seen[v as usize] && !self.locked[v as usize] {
                        seen[v as usize] = true;
                        stack.push(v as usize);
                    }
                }
            }
            if let Some(goal) = robot.goals.iter().find(|g| !seen[g.index()]) {
                return PlanError::CutOff {
                    robot: robot.id,
                    from,
                    goal: self.node_ids[goal.index()],
                };
            }
        }
        match failure {
            Failure::GoalHeld => PlanError::GoalHeld { robot: robot.id },
            Failure::Unreachable => {
                let start = robot.node.index() * Heading::COUNT + robot.heading.index();
                let goal = robot.goals.iter().find(|g| {
                    self.heuristics
                        .cached(**g)
                        .get(start)
                        .is_none_or(|&d| d == UNREACHABLE)
                });
                PlanError::Unreachable {
                    robot: robot.id,
                    from,
                    goal: self.node_ids[goal.unwrap_or(&robot.goals[0]).index()],
                }
            }
            Failure::WalledOff => PlanError::WalledOff { robot: robot.id },
            Failure::Expansions => PlanError::SearchBudget { robot: robot.id },
            Failure::Horizon => PlanError::NoConflictFreePath {
                robot: robot.id,
                horizon,
            },
        }
    }
}

/// How the complete fallback proved that no plan exists.
fn proof_of_no_plan(configurations: usize) -> String {
    match configurations {
        0 => "two robots end on one node".into(),
        n => format!("the complete fallback tried all {n} configurations the fleet can reach"),
    }
}

/// What the complete fallback's failure depends on: the robots (where, their goals, whether
/// they cross faults) and the locked nodes. Not their headings: a turn costs time, not room,
/// so a plan exists or not whichever way the robots face (a robot turning on its node, or a
/// pose read a few degrees off, would otherwise make every request new).
fn fallback_digest(request: &PlanRequest) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut hasher = rustc_hash::FxHasher::default();
    for r in &request.robots {
        (r.node.0, r.ignore_faults).hash(&mut hasher);
        r.goals
            .iter()
            .map(|g| g.0)
            .collect::<Vec<_>>()
            .hash(&mut hasher);
    }
    request
        .locked
        .iter()
        .map(|n| n.0)
        .collect::<Vec<_>>()
        .hash(&mut hasher);
    hasher.finish()
}

/// Labels each state of a path with the action that reached it.
fn steps_of(states: &[(u32, Heading)]) -> Vec<PlanStep> {
    let mut steps = Vec::with_capacity(states.len());
    for (k, &(node, heading)) in states.iter().enumerate() {
        let action = match k.checked_sub(1).map(|p| states[p]) {
            None => Action::Start,
            Some((prev_node, _)) if prev_node != node => Action::Move,
            Some((_, prev_heading)) if prev_heading != heading => Action::Rotate,
            Some(_) => Action::Wait,
        };
        steps.push(PlanStep {
            k: Step(k as u32),
            node: NodeIdx(node),
            heading,
            action,
        });
    }
    steps
}

#[cfg(test)]
mod tests;
