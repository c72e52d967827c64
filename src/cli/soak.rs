//! `agv soak`: the seeded campaign of `soak` on threads; each failing case is written out as a
//! mission file and a fault file, with the `agv run` line that replays it, and the first ones
//! are shrunk to small cases that fail the same way (`soak::shrink`).

use crate::map::{read_map, Map};
use crate::soak::{
    add_central_restarts, draw_soak_case, generated_map_file, run_case, shrink, Case, Shrunk,
    Verdict, SOAK_SALT,
};
use anyhow::{Context, Result};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::Instant;

pub struct SoakArgs<'a> {
    pub missions: u64,
    pub seed: u64,
    pub jobs: usize,
    pub map: &'a Path,
    pub max_robots: usize,
    /// The share of cases (0 to 1) whose central is also killed and resumed from its journal.
    pub restarts: f64,
    /// The share of cases (0 to 1) drawn on a generated floor instead of `map`.
    pub generated_maps: f64,
    pub out: Option<&'a Path>,
    /// How many failing cases (the first ones) are shrunk.
    pub shrink: usize,
}

/// Candidate runs one shrink may take: a failing case has at most 8 robots, 3 zones of a few
/// windows, 2 restarts and 16 workstations, so a pass over its steps is about 40 runs, and a
/// shrink that keeps finding smaller cases stops here (about 10 s of runs on 2 cores).
const SHRINK_RUNS: usize = 150;

/// Some cases failed: `agv soak` exits 3 after its report, as `agv run` does.
#[derive(Debug, thiserror::Error)]
#[error("{failed} of {ran} soak cases failed")]
pub struct SoakFailed {
    pub failed: usize,
    pub ran: usize,
}

/// A generated floor a case ran on: its kind and its map.
type Floor = (&'static str, Box<Map>);

/// The map a case ran on: its generated floor, else the campaign's `map`.
fn floor_map<'a>(floor: &'a Option<Floor>, map: &'a Map) -> &'a Map {
    floor.as_ref().map_or(map, |(_, m)| &**m)
}

enum CaseResult {
    /// No plan up front: nothing to judge.
    Skipped,
    /// A case, what it did, and the generated floor it ran on (`None`: the campaign's map).
    Judged(Box<Case>, Verdict, Option<Floor>),
    /// The generator made a case that does not load (a bug of ours, reported as a failure).
    Broken(u64, String),
}

pub fn soak(args: SoakArgs) -> Result<()> {
    let map = read_map(args.map)?;
    let map_file = std::fs::canonicalize(args.map)
        .with_context(|| format!("cannot resolve {}", args.map.display()))?;
    let out_dir = match args.out {
        Some(dir) => dir.to_path_buf(),
        None => std::env::temp_dir().join(format!("agv-soak-{}", args.seed)),
    };
    let started = Instant::now();
    let next = AtomicU64::new(0);
    let results: Mutex<Vec<(u64, CaseResult)>> = Mutex::new(Vec::new());
    let progress = std::io::stderr().is_terminal();
    std::thread::scope(|scope| {
        for _ in 0..args.jobs.max(1) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= args.missions {
                    break;
                }
                let number = args.seed.wrapping_add(i);
                let drawn = draw_soak_case(
                    &map,
                    &map_file,
                    number,
                    args.max_robots,
                    SOAK_SALT,
                    args.generated_maps,
                );
                let result = match drawn {
                    None => CaseResult::Skipped,
                    Some((mut case, generated)) => {
                        add_central_restarts(&mut case, SOAK_SALT, args.restarts);
                        let floor = generated.map(|g| (g.kind, Box::new(g.map)));
                        match run_case(&case, floor_map(&floor, &map)) {
                            Ok(verdict) => CaseResult::Judged(Box::new(case), verdict, floor),
                            Err(e) => CaseResult::Broken(number, e),
                        }
                    }
                };
                let mut all = results.lock().unwrap_or_else(|e| e.into_inner());
                all.push((i, result));
                if progress && all.len() % 10 == 0 {
                    eprint!("\rsoak {}/{}", all.len(), args.missions);
                }
            });
        }
    });
    if progress {
        eprintln!();
    }
    let mut results = results.into_inner().unwrap_or_else(|e| e.into_inner());
    results.sort_by_key(|(i, _)| *i);
    let (mut ran, mut skipped, mut failed) = (0usize, 0usize, Vec::new());
    let mut on_generated = 0usize;
    // Passing cases whose robots planned recovery paths the central did not predict, all on
    // nodes it held for them: safe, and shown so the figure is not lost.
    let (mut differing_cases, mut differing_paths) = (0usize, 0u32);
    for (_, result) in &results {
        match result {
            CaseResult::Skipped => skipped += 1,
            CaseResult::Broken(number, error) => {
                ran += 1;
                failed.push((None, format!("case {number}: does not load: {error}")));
            }
            CaseResult::Judged(case, verdict, floor) => {
                ran += 1;
                on_generated += usize::from(floor.is_some());
                if verdict.passed() && verdict.summary.recovery_mismatches > 0 {
                    differing_cases += 1;
                    differing_paths += verdict.summary.recovery_mismatches;
                }
                if !verdict.passed() {
                    let replay = write_case(&out_dir, case)?;
                    let on = floor.as_ref().map_or(String::new(), |(kind, _)| {
                        format!(", on a generated {kind} floor")
                    });
                    failed.push((
                        Some(case.number),
                        format!(
                            "case {} (seed {}{on}): {}\n  replay: {replay}",
                            case.number,
                            case.seed,
                            verdict.problems.join("; ")
                        ),
                    ));
                }
            }
        }
    }
    let to_shrink: Vec<(&Case, &Verdict, &Map)> = results
        .iter()
        .filter_map(|(_, result)| match result {
            CaseResult::Judged(case, verdict, floor) if !verdict.passed() => {
                Some((&**case, verdict, floor_map(floor, &map)))
            }
            _ => None,
        })
        .take(args.shrink)
        .collect();
    let shrunk = shrink_all(&to_shrink, args.jobs);
    let mut shrunk_lines = std::collections::BTreeMap::new();
    for ((case, _, _), small) in to_shrink.iter().zip(&shrunk) {
        if small.case == **case {
            shrunk_lines.insert(
                case.number,
                "  shrunk: nothing smaller fails the same way".into(),
            );
            continue;
        }
        let mut small_case = small.case.clone();
        small_case.number = case.number;
        let replay = write_case_named(&out_dir, &small_case, "-min")?;
        shrunk_lines.insert(
            case.number,
            format!(
                "  shrunk in {} runs to {}: {}\n  replay shrunk: {replay}",
                small.runs,
                small.size,
                small.verdict.problems.join("; ")
            ),
        );
    }
    for (number, line) in &failed {
        println!("{line}");
        if let Some(shrunk) = number.and_then(|n| shrunk_lines.get(&n)) {
            println!("{shrunk}");
        }
    }
    println!(
        "soak {} ({on_generated} of the cases on generated floors): {ran} cases ran, {skipped} skipped (no plan up front), {} failed, in {:.1} s with {} jobs",
        map_file.display(),
        failed.len(),
        started.elapsed().as_secs_f64(),
        args.jobs.max(1)
    );
    if differing_cases > 0 {
        println!(
            "{differing_cases} passing cases had {differing_paths} recovery paths that differ from the central's prediction, every node of them held for the robot"
        );
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(SoakFailed {
            failed: failed.len(),
            ran,
        }
        .into())
    }
}

/// Shrinks each case (on its map) on `jobs` threads; the results in the cases' order.
fn shrink_all(cases: &[(&Case, &Verdict, &Map)], jobs: usize) -> Vec<Shrunk> {
    let next = AtomicU64::new(0);
    let done: Mutex<Vec<(usize, Shrunk)>> = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..jobs.max(1) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed) as usize;
                let Some((case, verdict, map)) = cases.get(i) else {
                    break;
                };
                let small = shrink(case, verdict, map, SHRINK_RUNS);
                done.lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .push((i, small));
            });
        }
    });
    let mut done = done.into_inner().unwrap_or_else(|e| e.into_inner());
    done.sort_by_key(|(i, _)| *i);
    done.into_iter().map(|(_, small)| small).collect()
}

/// Writes the case's files (mission, faults, and the generated floor if it has one) into
/// `dir` and returns the command that replays it.
fn write_case(dir: &Path, case: &Case) -> Result<String> {
    write_case_named(dir, case, "")
}

/// As `write_case`, with `suffix` after the case number in the file names.
fn write_case_named(dir: &Path, case: &Case, suffix: &str) -> Result<String> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mission: PathBuf = dir.join(format!("soak-{}{suffix}.toml", case.number));
    let faults: PathBuf = dir.join(format!("soak-{}{suffix}-faults.toml", case.number));
    std::fs::write(&mission, &case.mission_toml)
        .with_context(|| format!("cannot write {}", mission.display()))?;
    std::fs::write(&faults, &case.faults_toml)
        .with_context(|| format!("cannot write {}", faults.display()))?;
    if let Some(xml) = &case.map_xml {
        let floor = dir.join(generated_map_file(case.number));
        std::fs::write(&floor, xml).with_context(|| format!("cannot write {}", floor.display()))?;
    }
    Ok(format!(
        "agv run --mission {} --faults {} --seed {}",
        mission.display(),
        faults.display(),
        case.seed
    ))
}
