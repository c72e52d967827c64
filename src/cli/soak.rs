//! `agv soak`: the seeded campaign of `soak` on threads; each failing case is written out as a
//! mission file and a fault file, with the `agv run` line that replays it.

use crate::map::read_map;
use crate::soak::{add_central_restarts, draw_case, run_case, Case, Verdict, SOAK_SALT};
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
    pub out: Option<&'a Path>,
}

/// Some cases failed: `agv soak` exits 3 after its report, as `agv run` does.
#[derive(Debug, thiserror::Error)]
#[error("{failed} of {ran} soak cases failed")]
pub struct SoakFailed {
    pub failed: usize,
    pub ran: usize,
}

enum CaseResult {
    /// No plan up front: nothing to judge.
    Skipped,
    Judged(Box<Case>, Verdict),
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
                let drawn = draw_case(&map, &map_file, number, args.max_robots, SOAK_SALT);
                let result = match drawn {
                    None => CaseResult::Skipped,
                    Some(mut case) => {
                        add_central_restarts(&mut case, SOAK_SALT, args.restarts);
                        match run_case(&case, &map) {
                            Ok(verdict) => CaseResult::Judged(Box::new(case), verdict),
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
    for (_, result) in &results {
        match result {
            CaseResult::Skipped => skipped += 1,
            CaseResult::Broken(number, error) => {
                ran += 1;
                failed.push(format!("case {number}: does not load: {error}"));
            }
            CaseResult::Judged(case, verdict) => {
                ran += 1;
                if !verdict.passed() {
                    let replay = write_case(&out_dir, case)?;
                    failed.push(format!(
                        "case {} (seed {}): {}\n  replay: {replay}",
                        case.number,
                        case.seed,
                        verdict.problems.join("; ")
                    ));
                }
            }
        }
    }
    for line in &failed {
        println!("{line}");
    }
    println!(
        "soak {}: {ran} cases ran, {skipped} skipped (no plan up front), {} failed, in {:.1} s with {} jobs",
        map_file.display(),
        failed.len(),
        started.elapsed().as_secs_f64(),
        args.jobs.max(1)
    );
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

/// Writes the case's two files into `dir` and returns the command that replays it.
fn write_case(dir: &Path, case: &Case) -> Result<String> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mission: PathBuf = dir.join(format!("soak-{}.toml", case.number));
    let faults: PathBuf = dir.join(format!("soak-{}-faults.toml", case.number));
    std::fs::write(&mission, &case.mission_toml)
        .with_context(|| format!("cannot write {}", mission.display()))?;
    std::fs::write(&faults, &case.faults_toml)
        .with_context(|| format!("cannot write {}", faults.display()))?;
    Ok(format!(
        "agv run --mission {} --faults {} --seed {}",
        mission.display(),
        faults.display(),
        case.seed
    ))
}
