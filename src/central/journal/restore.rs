//! Between a running `Central` and its `Journal`: taking one, and resuming from one with the
//! times re-based and every robot the journal has connected held until a fresh pose (see the
//! journal's module doc).

use super::{
    heading, ActionRecord, CommRecord, Counters, FaultRecord, Journal, JournalError, LostRecord,
    MissionIdentity, NodeCounts, PoseRecord, RecoveryState, RestartHold, RobotRecord, StayRecord,
    StepRecord, JOURNAL_VERSION,
};
use crate::central::link::{Link, Relink, Silence};
use crate::central::{Central, CentralConfig, RobotTrack};
use crate::control::recovery::RECOVERY_MARGIN_S;
use crate::geometry::Pose;
use crate::map::{Map, NodeId, NodeIdx};
use crate::mission::{Mission, RobotId};
use crate::plan::{PlanStep, Step};
use crate::supervise::communication::{CommState, CommunicationSupervisor, Fault, LostRobot, Stay};
use std::collections::{BTreeMap, BTreeSet};

impl Central {
    /// The journal of the central as it is at `now_s` (on its clock): take it after a cycle.
    pub fn journal(&self, now_s: f64) -> Journal {
        let ids = |nodes: &mut dyn Iterator<Item = NodeIdx>| -> Vec<u32> {
            nodes.map(|n| self.map.id(n).0).collect()
        };
        let robots = self
            .robots
            .iter()
            .zip(&self.recovery)
            .map(|(t, r)| RobotRecord {
                id: t.id.0,
                pose: PoseRecord {
                    x_m: t.pose.x_m,
                    y_m: t.pose.y_m,
                    theta_rad: t.pose.theta_rad,
                },
                node: self.map.id(t.node).0,
                seen_s: t.seen_s - now_s,
                goals: ids(&mut t.goals.iter().copied()),
                goals_reached: t.goals_reached,
                done: t.done,
                done_at_s: t.done_at_s.map(|d| d - now_s),
                steps: t
                    .steps
                    .iter()
                    .map(|s| StepRecord {
                        k: s.k.0,
                        node: self.map.id(s.node).0,
                        heading: s.heading.compass(),
                        action: ActionRecord::of(s.action),
                    })
                    .collect(),
                current: t.current as u32,
                step_started_s: t.step_started_s - now_s,
                silent: t.is_silent(),
                heard: t.heard(),
                schedule_start_s: t.link.schedule_start_s().unwrap_or(now_s) - now_s,
                reserved: ids(&mut t.reserved_nodes()),
                relink_confirm_at_s: t.link.relink().map(|r| r.confirm_at_s - now_s),
                relink_reserved: ids(&mut t
                    .link
                    .relink()
                    .into_iter()
                    .flat_map(|r| r.held.iter().copied())),
                recovery: RecoveryState {
                    tried: ids(&mut r.tried.iter().copied()),
                    tried_alt: r
                        .tried_alt
                        .as_ref()
                        .map(|alt| ids(&mut alt.iter().copied())),
                    active: t.link.recovering(),
                    deadline_s: r.deadline_s.map(|d| d - now_s),
                },
                held_by_operator: t.held_by_operator,
            })
            .collect();
        let comm = self.comm.state();
        let communication = CommRecord {
            unfaulted: ids(&mut (0..comm.unfaulted.len())
                .filter(|&i| comm.unfaulted[i])
                .map(|i| NodeIdx(i as u32))),
            faults: comm
                .faults
                .iter()
                .map(|f| FaultRecord {
                    id: f.id,
                    nodes: ids(&mut f.nodes.iter().copied()),
                    entry_exit: ids(&mut f.entry_exit.iter().copied()),
                    inside: f.inside.iter().map(|r| r.0).collect(),
                })
                .collect(),
            next_fault_id: comm.next_id,
            lost: comm
                .lost
                .iter()
                .map(|l| LostRecord {
                    robot: l.robot.0,
                    fault: l.fault,
                    entry: self.map.id(l.entry).0,
                    path: ids(&mut l.path.iter().copied()),
                    estimated_exit: l.estimated_exit.map(|n| self.map.id(n).0),
                })
                .collect(),
            stays_counted: (0..comm.losses.len())
                .filter(|&i| comm.losses[i] != 0.0 || comm.visits[i] != 0.0)
                .map(|i| NodeCounts {
                    node: self.map.id(NodeIdx(i as u32)).0,
                    losses: comm.losses[i],
                    visits: comm.visits[i],
                })
                .collect(),
            stays: comm
                .stays
                .iter()
                .map(|s| StayRecord {
                    robot: s.robot.0,
                    node: self.map.id(s.node).0,
                    heard_share: s.heard_share,
                })
                .collect(),
        };
        Journal {
            version: JOURNAL_VERSION,
            mission: self.identity.clone(),
            now_s,
            mission_offset_s: self.mission_clock_offset_s,
            robots,
            counters: Counters {
                planning_interventions: self.planning_interventions,
                communication_interventions: self.communication_interventions,
                recovery_activations: self.recovery_activations,
                recovered_robots: self.recovered_robots.iter().map(|r| r.0).collect(),
            },
            communication,
            found: self
                .robots
                .iter()
                .filter(|t| t.link.replan_due())
                .map(|t| t.id.0)
                .collect(),
            window_locks: ids(&mut self.window_locks.iter().copied()),
            locked: ids(&mut self.locked.iter().copied()),
            restart_holds: self
                .robots
                .iter()
                .filter_map(|t| {
                    let (since_s, planned_around) = t.link.held_since_restart()?;
                    Some(RestartHold {
                        robot: t.id.0,
                        since_s: since_s - now_s,
                        planned_around,
                    })
                })
                .collect(),
        }
    }

    /// The central of `mission` resumed from `journal`, with no plan made: every robot keeps
    /// the plan it had. `now_s` is the journal's moment on the new clock: now, or now less the
    /// downtime if the caller knows it (see the module doc). Robots the journal has connected
    /// are held as silent until a fresh pose. A journal of another version, another mission or
    /// map, or one that does not fit the map is refused.
    pub fn resume(
        map: Map,
        mission: &Mission,
        config: CentralConfig,
        journal: Journal,
        now_s: f64,
    ) -> Result<Central, JournalError> {
        Self::resume_after_downtime(map, mission, config, journal, now_s, now_s)
    }

    /// As `resume`, for a caller that knows how long the central was down: `taken_s` is the
    /// journal's moment on the new clock and `now_s` the restart's. The journal's times and
    /// each held robot's Recovery Mode timer count from `taken_s`, as the robots' own timers
    /// ran through the downtime (the central's prediction must still come first); the wait
    /// for a fresh pose (`lost_after_s`) and the progress watchdog count from `now_s`, as the
    /// silence was the central's.
    pub fn resume_after_downtime(
        map: Map,
        mission: &Mission,
        config: CentralConfig,
        journal: Journal,
        taken_s: f64,
        now_s: f64,
    ) -> Result<Central, JournalError> {
        if journal.version != JOURNAL_VERSION {
            return Err(JournalError::Version {
                found: journal.version,
                supported: JOURNAL_VERSION,
            });
        }
        let this = MissionIdentity::of(mission, &map);
        if journal.mission != this {
            return Err(JournalError::OtherMission {
                journal: journal.mission.describe(),
                this: this.describe(),
            });
        }
        let mission_ids: Vec<u32> = mission.robots.iter().map(|t| t.id.0).collect();
        let journal_ids: Vec<u32> = journal.robots.iter().map(|r| r.id).collect();
        if mission_ids != journal_ids {
            return Err(JournalError::Robots {
                journal: journal_ids,
                mission: mission_ids,
            });
        }
        let decode = Decoder {
            map: &map,
            robots: &mission_ids,
            base_s: taken_s,
        };
        let mut tracks = Vec::new();
        let mut recoveries = Vec::new();
        for record in &journal.robots {
            let (track, recovery) = decode.robot(record)?;
            tracks.push(track);
            recoveries.push(recovery);
        }
        let comm = CommunicationSupervisor::from_state(&map, decode.comm(&journal.communication)?)?;
        let robot_set = |field, list: &[u32]| -> Result<Vec<RobotId>, JournalError> {
            list.iter().map(|&r| decode.robot_id(field, r)).collect()
        };
        let found = robot_set("found", &journal.found)?;
        let recovered = robot_set(
            "counters.recovered_robots",
            &journal.counters.recovered_robots,
        )?;
        let mut restart_holds = BTreeMap::new();
        for hold in &journal.restart_holds {
            let robot = decode.robot_id("restart_holds", hold.robot)?;
            let since_s = decode.time("restart_holds.since_s", hold.since_s)?;
            restart_holds.insert(robot, (since_s, hold.planned_around));
        }
        let window_locks = decode.nodes("window_locks", &journal.window_locks)?;
        let locked = decode.nodes("locked", &journal.locked)?;

        let mut central = Central::unplanned(map, mission, config);
        central.robots = tracks;
        // The progress watchdog starts afresh: the central was away, not the robots stalled.
        for (watch, track) in central.watch.iter_mut().zip(&mut central.robots) {
            watch.since_s = now_s;
            track.last_step_s = now_s;
        }
        for (recovery, (tried, tried_alt, deadline_s)) in
            central.recovery.iter_mut().zip(recoveries)
        {
            recovery.tried = tried;
            recovery.tried_alt = tried_alt;
            recovery.deadline_s = deadline_s;
        }
        for track in &mut central.robots {
            // A robot held since an earlier restart: the journal has it silent. A robot named
            // in `found` that is not relinking has no replan due.
            let link = std::mem::replace(&mut track.link, Link::NeverHeard);
            track.link = match (link, restart_holds.get(&track.id)) {
                (Link::Silent(silence), Some(&(since_s, planned_around))) => {
                    Link::HeldSinceRestart {
                        since_s,
                        planned_around,
                        silence,
                    }
                }
                (Link::Relinking(relink), _) => Link::Relinking(Relink {
                    replan_due: found.contains(&track.id),
                    ..relink
                }),
                (link, _) => link,
            };
        }
        central.comm = comm;
        central.planning_interventions = journal.counters.planning_interventions;
        central.communication_interventions = journal.counters.communication_interventions;
        central.recovery_activations = journal.counters.recovery_activations;
        central.recovered_robots = recovered.into_iter().collect::<BTreeSet<_>>();
        central.window_locks = window_locks;
        central.locked = locked;
        // The journal's moment was `journal.now_s` on the old clock and is `taken_s` on this
        // one: the mission's clock goes on from where it was (plus the downtime).
        central.mission_clock_offset_s = journal.mission_offset_s + journal.now_s - taken_s;
        for i in 0..central.robots.len() {
            if !central.robots[i].is_silent() {
                central.hold_until_heard(i, taken_s, now_s);
            }
        }
        Ok(central)
    }

    /// The safety choice of the journal's module doc: robot `i`, connected when the journal was
    /// taken, is silent until a fresh pose, as after a loss but with no fault mapped. Its
    /// Recovery Mode timer gives it the margin a robot waits before planning by itself, so the
    /// central's prediction still comes first. Unheard for `lost_after_s` after the restart, it
    /// is lost as any robot is (`detect_losses`).
    fn hold_until_heard(&mut self, i: usize, taken_s: f64, now_s: f64) {
        let step_time_s = self.config.step_time_s;
        let track = &mut self.robots[i];
        // Its lists stopped coming when the central went down, no earlier than the journal;
        // the nodes a relink held stay held.
        track.hold_since_restart(now_s, taken_s);
        // The journal is up to `JOURNAL_EVERY_S` older than the outage, and the robot may have
        // finished its current step in between, so that its last list (and its own timer) was
        // one step shorter than the journal's: the central's timer counts one step less, to
        // come no later than the robot's (held-out soak case 14120: 3 s late).
        let remaining = track.remaining_steps().saturating_sub(1) as f64;
        self.recovery[i].deadline_s = Some(taken_s + remaining * step_time_s + RECOVERY_MARGIN_S);
    }
}

/// Journal records to the domain's types, on one map, with times re-based to `base_s`.
struct Decoder<'a> {
    map: &'a Map,
    robots: &'a [u32],
    base_s: f64,
}

/// Recovery Mode's state: stations tried, those it may count instead, deadline.
type RecoveryParts = (Vec<NodeIdx>, Option<Vec<NodeIdx>>, Option<f64>);

impl Decoder<'_> {
    fn node(&self, field: &'static str, id: u32) -> Result<NodeIdx, JournalError> {
        self.map
            .index_of(NodeId(id))
            .ok_or(JournalError::UnknownNode { field, node: id })
    }

    fn nodes(&self, field: &'static str, ids: &[u32]) -> Result<Vec<NodeIdx>, JournalError> {
        ids.iter().map(|&id| self.node(field, id)).collect()
    }

    fn node_set(
        &self,
        field: &'static str,
        ids: &[u32],
    ) -> Result<BTreeSet<NodeIdx>, JournalError> {
        ids.iter().map(|&id| self.node(field, id)).collect()
    }

    fn robot_id(&self, field: &'static str, id: u32) -> Result<RobotId, JournalError> {
        if self.robots.contains(&id) {
            Ok(RobotId(id))
        } else {
            Err(JournalError::UnknownRobot { field, robot: id })
        }
    }

    fn finite(field: &'static str, value: f64) -> Result<f64, JournalError> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(JournalError::NotFinite { field, value })
        }
    }

    /// A time relative to the journal's moment, on the new clock.
    fn time(&self, field: &'static str, relative_s: f64) -> Result<f64, JournalError> {
        Ok(self.base_s + Self::finite(field, relative_s)?)
    }

    fn time_opt(
        &self,
        field: &'static str,
        relative_s: Option<f64>,
    ) -> Result<Option<f64>, JournalError> {
        relative_s.map(|t| self.time(field, t)).transpose()
    }

    fn robot(&self, r: &RobotRecord) -> Result<(RobotTrack, RecoveryParts), JournalError> {
        let pose = Pose::new(
            Self::finite("robots.pose.x_m", r.pose.x_m)?,
            Self::finite("robots.pose.y_m", r.pose.y_m)?,
            Self::finite("robots.pose.theta_rad", r.pose.theta_rad)?,
        );
        let goals = self.nodes("robots.goals", &r.goals)?;
        let mut track = RobotTrack::new(
            RobotId(r.id),
            pose,
            self.node("robots.node", r.node)?,
            goals,
        );
        track.steps = r
            .steps
            .iter()
            .map(|s| {
                Ok(PlanStep {
                    k: Step(s.k),
                    node: self.node("robots.steps.node", s.node)?,
                    heading: heading("robots.steps.heading", s.heading)?,
                    action: s.action.action(),
                })
            })
            .collect::<Result<_, JournalError>>()?;
        if r.current as usize > track.steps.len() {
            return Err(JournalError::Current {
                robot: r.id,
                current: r.current,
                steps: track.steps.len(),
            });
        }
        track.current = r.current as usize;
        track.seen_s = self.time("robots.seen_s", r.seen_s)?;
        track.trusted_s = track.seen_s;
        track.step_started_s = self.time("robots.step_started_s", r.step_started_s)?;
        track.done = r.done;
        track.done_at_s = self.time_opt("robots.done_at_s", r.done_at_s)?;
        track.goals_reached = r.goals_reached;
        track.held_by_operator = r.held_by_operator;
        // Not journaled: a robot the central had heard is taken to have had its lists.
        track.driven = r.heard;
        let schedule_start_s = self.time("robots.schedule_start_s", r.schedule_start_s)?;
        let reserved = self.nodes("robots.reserved", &r.reserved)?;
        let relink_confirm_at_s =
            self.time_opt("robots.relink_confirm_at_s", r.relink_confirm_at_s)?;
        let relink_held = self.nodes("robots.relink_reserved", &r.relink_reserved)?;
        // The journal's flat fields, back to the one link state they were taken from.
        track.link = match (r.silent, relink_confirm_at_s) {
            (true, _) => Link::Silent(Silence {
                schedule_start_s,
                reserved,
                heard_before: r.heard,
                recovering: r.recovery.active,
            }),
            (false, Some(confirm_at_s)) => Link::Relinking(Relink {
                confirm_at_s,
                held: relink_held,
                recovering: r.recovery.active,
                replan_due: false,
            }),
            (false, None) if r.heard => Link::Connected,
            (false, None) => Link::NeverHeard,
        };
        let recovery = (
            self.nodes("robots.recovery.tried", &r.recovery.tried)?,
            r.recovery
                .tried_alt
                .as_ref()
                .map(|alt| self.nodes("robots.recovery.tried_alt", alt))
                .transpose()?,
            self.time_opt("robots.recovery.deadline_s", r.recovery.deadline_s)?,
        );
        Ok((track, recovery))
    }

    fn comm(&self, c: &CommRecord) -> Result<CommState, JournalError> {
        let n = self.map.node_count();
        let mut unfaulted = vec![false; n];
        for &id in &c.unfaulted {
            unfaulted[self.node("communication.unfaulted", id)?.index()] = true;
        }
        let (mut losses, mut visits) = (vec![0.0; n], vec![0.0; n]);
        let mut counted = BTreeSet::new();
        for counts in &c.stays_counted {
            let field = "communication.stays_counted";
            let i = self.node(field, counts.node)?.index();
            if !counted.insert(i) {
                return Err(JournalError::DuplicateNode {
                    field,
                    node: counts.node,
                });
            }
            (losses[i], visits[i]) = (counts.losses, counts.visits);
        }
        let faults = c
            .faults
            .iter()
            .map(|f| {
                Ok(Fault {
                    id: f.id,
                    nodes: self.node_set("communication.faults.nodes", &f.nodes)?,
                    entry_exit: self.node_set("communication.faults.entry_exit", &f.entry_exit)?,
                    inside: f
                        .inside
                        .iter()
                        .map(|&r| self.robot_id("communication.faults.inside", r))
                        .collect::<Result<_, _>>()?,
                })
            })
            .collect::<Result<_, JournalError>>()?;
        let lost = c
            .lost
            .iter()
            .map(|l| {
                Ok(LostRobot {
                    robot: self.robot_id("communication.lost.robot", l.robot)?,
                    fault: l.fault,
                    entry: self.node("communication.lost.entry", l.entry)?,
                    path: self.nodes("communication.lost.path", &l.path)?,
                    estimated_exit: l
                        .estimated_exit
                        .map(|e| self.node("communication.lost.estimated_exit", e))
                        .transpose()?,
                })
            })
            .collect::<Result<_, JournalError>>()?;
        let stays = c
            .stays
            .iter()
            .map(|s| {
                Ok(Stay {
                    robot: self.robot_id("communication.stays.robot", s.robot)?,
                    node: self.node("communication.stays.node", s.node)?,
                    heard_share: s.heard_share,
                })
            })
            .collect::<Result<_, JournalError>>()?;
        Ok(CommState {
            unfaulted,
            faults,
            next_id: c.next_fault_id,
            lost,
            losses,
            visits,
            stays,
        })
    }
}
