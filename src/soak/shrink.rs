//! Shrinking a failing case to a small one that fails the same way: robots, zones, a sporadic
//! zone's windows, central restarts, the lossy radio and workstations are taken out one at a
//! time, greedily, for as long as the case still fails with the same kind of failure. A small
//! case is one a developer can read and step through in the console; the shrunk files replay
//! with the same `agv run` line as the original.
//!
//! Pure: each candidate is a `Case` (text) run on a `World` by `run_case`; the budget of runs is
//! passed in, so a shrink takes a bounded time and gives the same result every time.

use super::{run_case, Case, Verdict};
use crate::map::Map;
use crate::sim::Outcome;
use toml::{Table, Value};

/// The kind of a failure: a shrunk case must fail the same way, not merely fail.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FailureKind {
    Collision,
    /// A plan the central refused (`plan::verify`), or a command list applied after a newer
    /// one: a safety rule broken, whether or not two bodies touched.
    SafetyRule,
    /// A central restart that could not resume from its journal.
    ResumeFailure,
    /// A deadlock, a timeout or a robot stranded silent (`sim::Outcome`).
    Liveness,
    /// A recovery path a robot planned for itself that the central neither predicted nor held.
    RecoveryUnguarded,
}

impl FailureKind {
    /// The kind of `verdict`'s failure, the gravest first; `None` when it passed.
    pub fn of(verdict: &Verdict) -> Option<Self> {
        if verdict.first_contact_s.is_some() {
            Some(Self::Collision)
        } else if verdict.summary.plans_refused > 0 || verdict.summary.lists_out_of_order > 0 {
            Some(Self::SafetyRule)
        } else if !verdict.resume_failures.is_empty() {
            Some(Self::ResumeFailure)
        } else if verdict.summary.outcome != Outcome::Complete {
            Some(Self::Liveness)
        } else if verdict.summary.recovery_paths_unguarded > 0 {
            Some(Self::RecoveryUnguarded)
        } else {
            None
        }
    }
}

/// A shrunk case and what it did.
#[derive(Clone, Debug)]
pub struct Shrunk {
    pub case: Case,
    pub verdict: Verdict,
    /// Candidate cases run to get there.
    pub runs: usize,
    pub size: CaseSize,
}

/// What a case holds, as the shrink report counts it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CaseSize {
    pub robots: usize,
    pub zones: usize,
    pub windows: usize,
    pub restarts: usize,
    pub workstations: usize,
}

impl std::fmt::Display for CaseSize {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} robots ({} workstations), {} zones ({} windows), {} central restarts",
            self.robots, self.workstations, self.zones, self.windows, self.restarts
        )
    }
}

/// Shrinks `case`, whose run gave `verdict` (a failure), with at most `max_runs` candidate
/// runs. Returns the original when nothing smaller fails the same way, or when its files do
/// not parse as TOML.
pub fn shrink(case: &Case, verdict: &Verdict, map: &Map, max_runs: usize) -> Shrunk {
    let mut best = Shrunk {
        case: case.clone(),
        verdict: verdict.clone(),
        runs: 0,
        size: size_of(case).unwrap_or_default(),
    };
    let Some(kind) = FailureKind::of(verdict) else {
        return best;
    };
    'smaller: loop {
        let Some(candidates) = candidates(&best.case) else {
            return best;
        };
        for candidate in candidates {
            if best.runs >= max_runs {
                return best;
            }
            best.runs += 1;
            let Ok(run) = run_case(&candidate, map) else {
                continue;
            };
            if FailureKind::of(&run) == Some(kind) {
                best.size = size_of(&candidate).unwrap_or_default();
                best.case = candidate;
                best.verdict = run;
                continue 'smaller;
            }
        }
        return best;
    }
}

fn size_of(case: &Case) -> Option<CaseSize> {
    let mission: Table = case.mission_toml.parse().ok()?;
    let faults: Table = case.faults_toml.parse().ok()?;
    let zones = array(&faults, "zones");
    let robots = array(&mission, "robots");
    Some(CaseSize {
        robots: robots.len(),
        workstations: robots
            .iter()
            .map(|r| array_in(r, "workstations").len())
            .sum(),
        zones: zones.len(),
        windows: zones.iter().map(|z| array_in(z, "windows").len()).sum(),
        restarts: array(&faults, "central_restarts").len(),
    })
}

fn array<'a>(table: &'a Table, key: &str) -> &'a [Value] {
    table
        .get(key)
        .and_then(Value::as_array)
        .map_or(&[], Vec::as_slice)
}

fn array_in<'a>(value: &'a Value, key: &str) -> &'a [Value] {
    value.as_table().map_or(&[], |t| array(t, key))
}

/// Every case one step smaller than `case`, the largest steps first: a robot (while more than
/// one is left), a zone, a window of a sporadic zone with several, a central restart, the
/// lossy radio, a workstation.
fn candidates(case: &Case) -> Option<Vec<Case>> {
    let mission: Table = case.mission_toml.parse().ok()?;
    let faults: Table = case.faults_toml.parse().ok()?;
    let with_mission = |m: Table| Case {
        mission_toml: toml::to_string(&m).unwrap_or_default(),
        ..case.clone()
    };
    let with_faults = |f: Table| Case {
        faults_toml: toml::to_string(&f).unwrap_or_default(),
        ..case.clone()
    };
    let mut out = Vec::new();
    let robots = array(&mission, "robots").len();
    if robots > 1 {
        out.extend((0..robots).map(|i| with_mission(without(&mission, "robots", i))));
    }
    let zones = array(&faults, "zones");
    out.extend((0..zones.len()).map(|i| with_faults(without(&faults, "zones", i))));
    for (z, zone) in zones.iter().enumerate() {
        let windows = array_in(zone, "windows").len();
        if windows > 1 {
            out.extend(
                (0..windows)
                    .map(|w| with_faults(without_nested(&faults, "zones", z, "windows", w))),
            );
        }
    }
    let restarts = array(&faults, "central_restarts").len();
    out.extend((0..restarts).map(|i| with_faults(without(&faults, "central_restarts", i))));
    if faults.contains_key("packets") {
        let mut f = faults.clone();
        f.remove("packets");
        out.push(with_faults(f));
    }
    for (r, robot) in array(&mission, "robots").iter().enumerate() {
        for w in 0..array_in(robot, "workstations").len() {
            out.push(with_mission(without_nested(
                &mission,
                "robots",
                r,
                "workstations",
                w,
            )));
        }
    }
    Some(out)
}

/// `table` with element `i` of its array `key` taken out.
fn without(table: &Table, key: &str, i: usize) -> Table {
    let mut t = table.clone();
    if let Some(Value::Array(items)) = t.get_mut(key) {
        items.remove(i);
    }
    t
}

/// `table` with element `i` of the array `inner` of element `at` of its array `outer` taken
/// out (a zone's window, a robot's workstation).
fn without_nested(table: &Table, outer: &str, at: usize, inner: &str, i: usize) -> Table {
    let mut t = table.clone();
    if let Some(Value::Array(items)) = t.get_mut(outer) {
        if let Some(Value::Array(list)) = items
            .get_mut(at)
            .and_then(Value::as_table_mut)
            .and_then(|item| item.get_mut(inner))
        {
            list.remove(i);
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::soak::tests::shop_floor;
    use crate::soak::{add_central_restarts, draw_case, DEFAULT_RESTART_SHARE, SOAK_SALT};

    /// Every candidate is one step smaller, still loads, and the steps cover robots, zones,
    /// windows, restarts, the radio and workstations.
    #[test]
    fn each_candidate_is_one_step_smaller_and_loads() {
        let (map, path) = shop_floor();
        let mut case = draw_case(&map, &path, 17, 8, SOAK_SALT).unwrap();
        add_central_restarts(&mut case, SOAK_SALT, 1.0);
        let size = size_of(&case).unwrap();
        let all = candidates(&case).unwrap();
        assert!(!all.is_empty());
        for candidate in &all {
            let smaller = size_of(candidate).unwrap();
            let steps = (size.robots - smaller.robots)
                + (size.zones - smaller.zones)
                + (size.restarts - smaller.restarts);
            assert!(steps <= 1, "{size} -> {smaller}");
            assert!(
                candidate.mission_toml.len() < case.mission_toml.len()
                    || steps > 0
                    || candidate.faults_toml.len() < case.faults_toml.len()
            );
            run_case(candidate, &map).expect("a candidate loads");
        }
        let fewer_robots = all
            .iter()
            .filter(|c| size_of(c).unwrap().robots < size.robots)
            .count();
        assert_eq!(fewer_robots, size.robots);
        let fewer_restarts = all
            .iter()
            .filter(|c| size_of(c).unwrap().restarts < size.restarts)
            .count();
        assert_eq!(fewer_restarts, size.restarts);
    }

    /// A passing case is returned as it is; a shrink stays within its budget, and its result
    /// fails the same way as the original and is smaller. The failing case is
    /// the first of a few still open (README, Known limits); if all of them pass one day, pick
    /// another from `agv soak`.
    #[test]
    fn a_shrunk_case_fails_the_same_way_and_is_no_larger() {
        let (map, path) = shop_floor();
        let drawn = |n: u64| {
            let mut case = draw_case(&map, &path, n, 8, SOAK_SALT)?;
            add_central_restarts(&mut case, SOAK_SALT, DEFAULT_RESTART_SHARE);
            let verdict = run_case(&case, &map).ok()?;
            Some((case, verdict))
        };
        let (passing, verdict) = drawn(17).unwrap();
        assert!(verdict.passed(), "{:?}", verdict.problems);
        let same = shrink(&passing, &verdict, &map, 10);
        assert_eq!((same.case, same.runs), (passing, 0));

        let (case, verdict) = [2291, 5400, 7093, 9448]
            .into_iter()
            .filter_map(drawn)
            .find(|(_, verdict)| !verdict.passed())
            .expect("one of the open cases still fails");
        let kind = FailureKind::of(&verdict);
        let shrunk = shrink(&case, &verdict, &map, 40);
        assert!(shrunk.runs <= 40);
        assert_eq!(FailureKind::of(&shrunk.verdict), kind);
        let (before, after) = (size_of(&case).unwrap(), shrunk.size);
        assert!(after.robots <= before.robots && after.zones <= before.zones);
        assert!(after.workstations <= before.workstations && after.windows <= before.windows);
        assert_ne!(
            after, before,
            "case {}: nothing smaller fails the same way",
            case.number
        );
        // The shrunk case replays as its verdict says (runs are deterministic, so the shrink
        // is too).
        let replay = run_case(&shrunk.case, &map).unwrap();
        assert_eq!(replay.problems, shrunk.verdict.problems);
    }
}
