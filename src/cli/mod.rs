//! The command line: clap definitions and dispatch. This is the imperative shell: it reads
//! files, reads the clock and writes to the terminal; everything it calls is pure.

mod bench;
mod console;
mod map;
mod net;
mod plan;
mod run;
mod soak;
mod vision;

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "agv",
    version,
    about = "Supervise a fleet of AGVs that stays safe when the radio fails"
)]
struct Cli {
    /// Without a command: the console on the thesis shop floor running Test A.
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Plan a mission with TEA* and print each robot's steps and command packet.
    Plan {
        /// The mission file (TOML).
        #[arg(long)]
        mission: PathBuf,
        /// Use this map instead of the one the mission names.
        #[arg(long)]
        map: Option<PathBuf>,
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        #[command(flatten)]
        planner: PlannerArgs,
    },
    /// Run a mission on the simulated fleet, headless, for one or more seeds.
    Run {
        /// The mission file (TOML).
        #[arg(long)]
        mission: PathBuf,
        /// Use this map instead of the one the mission names.
        #[arg(long)]
        map: Option<PathBuf>,
        /// Inject the faults of this file (TOML) instead of the ones the mission names.
        #[arg(long)]
        faults: Option<PathBuf>,
        /// Number of seeded runs (seeds S, S+1, ...).
        #[arg(long, default_value_t = 1)]
        runs: u32,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Override the mission's supervisor mode.
        #[arg(long, value_enum)]
        supervisor: Option<SupervisorArg>,
        #[arg(long, value_enum, default_value_t = RunFormat::Table)]
        format: RunFormat,
        /// Write every central event as JSON lines.
        #[arg(long)]
        record: Option<PathBuf>,
        /// Steps of slack the plans keep between robots: 1 (1-robust) or 0 (the thesis's TEA*,
        /// for comparison); default: the mission's `[planner] robustness` (1 unless set).
        #[arg(long, value_parser = clap::value_parser!(u8).range(0..=1))]
        robustness: Option<u8>,
        /// Pace the run to wall time: simulated seconds per wall second (1 = real time). Without
        /// it the run goes as fast as the CPU allows.
        #[arg(long, value_parser = parse_speed)]
        speed: Option<f64>,
        /// Each robot's safety scanner: on (default) or off, as on the thesis's robots (to see
        /// what the plans and the supervisors do alone).
        #[arg(long, value_enum, default_value_t = Switch::On)]
        scanner: Switch,
    },
    /// The seeded campaign: random missions with random communication faults on a map, each
    /// run in the simulator and judged (no collision, every robot done); each failure is
    /// printed with the `agv run` line that replays it. Exits 3 when a case failed.
    Soak {
        /// How many cases (case numbers S, S+1, ...).
        #[arg(long, default_value_t = 100)]
        missions: u64,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Cases run at once (default: the machine's cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// The map the missions are drawn on.
        #[arg(long, default_value = "maps/shopfloor.xml")]
        map: PathBuf,
        /// Robots per mission, at most (2 at least).
        #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u64).range(2..=64))]
        max_robots: u64,
        /// The share of cases (0 to 1) whose central is also killed once or twice and resumed
        /// from its journal (`[[central_restarts]]` in the case's fault file).
        #[arg(long, default_value_t = crate::soak::DEFAULT_RESTART_SHARE, value_parser = parse_share)]
        restarts: f64,
        /// The share of cases (0 to 1) drawn on a generated floor instead of `--map`: a grid
        /// with obstacles, a one-lane loop with dead-end bays, or two rooms joined by a
        /// corridor with a passing siding; a failing case writes its map as `soak-N-map.xml`.
        #[arg(long, default_value_t = crate::soak::DEFAULT_GENERATED_SHARE, value_parser = parse_share)]
        generated_maps: f64,
        /// Where the files of failing cases go (default: a folder in the temporary directory).
        #[arg(long)]
        out: Option<PathBuf>,
        /// How many failing cases (the first ones) are shrunk to a small case that fails the
        /// same way, written beside the original as `soak-N-min.toml` (0: none).
        #[arg(long, default_value_t = 20)]
        shrink: usize,
    },
    /// The operator console: the simulated fleet in the terminal, with fault injection and
    /// the replan history (also what `agv` alone opens).
    Console {
        /// The mission file (TOML); default: missions/test-a.toml.
        #[arg(long)]
        mission: Option<PathBuf>,
        /// Inject the faults of this file (TOML) instead of the ones the mission names.
        #[arg(long)]
        faults: Option<PathBuf>,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Simulated seconds per wall second (0.01 to 1000), or "max".
        #[arg(long, default_value = "1", value_parser = parse_console_speed)]
        speed: crate::console::snapshot::Speed,
        /// Start paused (space resumes).
        #[arg(long)]
        paused: bool,
        /// Attach to `agv central` at this address (its fleet file's `[central] console`:
        /// `unix:PATH` or `HOST:PORT`) instead of running the fleet here.
        #[arg(long, value_name = "ADDR", conflicts_with_all = ["mission", "faults", "seed", "speed", "paused"])]
        attach: Option<String>,
        /// With `--attach` to a TCP port: the file holding the console key (hex, the fleet
        /// file's `[security] console_key`); without it a keyed port takes no command.
        #[arg(long, value_name = "FILE", requires = "attach")]
        key_file: Option<PathBuf>,
    },
    /// The console on a recording made by `agv run --record`: its poses and events, stepped
    /// through by time and by replan.
    Replay {
        /// The JSON lines file.
        file: PathBuf,
        /// The map to draw it on (default: the one its header names; a recording without a
        /// header, the shop floor).
        #[arg(long)]
        map: Option<PathBuf>,
        /// Which run of a multi-run recording (1-based; default the first).
        #[arg(long)]
        run: Option<u32>,
    },
    /// The Central Control Module as its own process: hears the camera, sends command lists
    /// over UDP, journals its state and resumes from it (thesis Fig. 3.1).
    Central {
        /// The fleet file (TOML): addresses, markers, timing.
        #[arg(long)]
        config: PathBuf,
        /// The mission file; default: the fleet file's `mission`.
        #[arg(long)]
        mission: Option<PathBuf>,
        /// Stop once every robot has finished its mission.
        #[arg(long)]
        exit_when_done: bool,
        /// Start the mission afresh even if a journal exists.
        #[arg(long)]
        fresh: bool,
    },
    /// The Robot Control Module of the fleet as its own process: command lists and camera
    /// poses in, wheel speeds out, online and offline on real datagram timing (thesis 3.4).
    RobotControl {
        #[arg(long)]
        config: PathBuf,
        #[arg(long)]
        mission: Option<PathBuf>,
    },
    /// Simulated robots, their radios and the overhead camera as UDP peers: wheel commands
    /// in, odometry and localisation packets out; datagrams of robots inside fault zones cut.
    SimFleet {
        #[arg(long)]
        config: PathBuf,
        #[arg(long)]
        mission: Option<PathBuf>,
        /// Inject the faults of this file (TOML) instead of the ones the mission names.
        #[arg(long)]
        faults: Option<PathBuf>,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Share of radio datagrams lost (0 to 1).
        #[arg(long, default_value_t = 0.0)]
        loss: f64,
        /// Extra delay of every radio datagram, ms.
        #[arg(long, default_value_t = 0.0)]
        delay_ms: f64,
        /// Random extra delay up to this, ms (reorders datagrams sent closer together).
        #[arg(long, default_value_t = 0.0)]
        jitter_ms: f64,
        /// Share of radio datagrams delivered twice.
        #[arg(long, default_value_t = 0.0)]
        duplicate: f64,
    },
    /// Benchmarks on standard instances.
    Bench {
        #[command(subcommand)]
        command: BenchCommand,
    },
    /// Work with map files.
    Map {
        #[command(subcommand)]
        command: MapCommand,
    },
    /// Calibrate the overhead camera from chessboard images (thesis 3.3); writes OpenCV's
    /// camera YAML (needs the `vision` feature).
    Calibrate {
        /// Directory of chessboard images (png, jpg, bmp, tif), one resolution.
        #[arg(long)]
        images: PathBuf,
        /// Inner corners of the board, COLUMNSxROWS.
        #[arg(long, default_value = "9x6")]
        board: String,
        /// Side of one square, millimetres.
        #[arg(long, default_value_t = 25.0)]
        square_mm: f64,
        #[arg(short, long, default_value = "camera.yaml")]
        output: PathBuf,
    },
    /// Register the map floor in the camera's view from 4 or more reference points (pixel and
    /// map position listed, or ArUco markers on the floor seen in --image); writes floor.yaml
    /// beside the calibration (needs the `vision` feature).
    RegisterFloor {
        #[arg(long)]
        calibration: PathBuf,
        /// TOML file of [[point]] (pixel, map_m) and [[marker]] (id, map_m) entries.
        #[arg(long)]
        points: PathBuf,
        /// The frame in which the floor markers are seen.
        #[arg(long)]
        image: Option<PathBuf>,
        #[arg(long, default_value = "4x4_50")]
        dictionary: String,
        /// Default: floor.yaml beside the calibration.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// The Robot Localisation Module (thesis 3.3): find the robots' ArUco markers in each frame
    /// and send their poses as the Fig. 3.8 packet (needs the `vision` feature).
    Localise(vision::LocaliseArgs),
}

#[derive(Subcommand)]
enum BenchCommand {
    /// Plan the first k agents of Moving AI scenarios (heading 0, resting at their goals) and
    /// print success, planning time, and sum of costs and makespan against their lower bounds.
    Mapf {
        /// The Moving AI grid (`.map`); one node per free cell, 4-connected.
        #[arg(long)]
        map: PathBuf,
        /// Scenario files (`.scen`), one or more.
        #[arg(long, required = true, num_args = 1..)]
        scen: Vec<PathBuf>,
        /// Fleet sizes, comma separated.
        #[arg(long, value_delimiter = ',', default_value = "10,100")]
        robots: Vec<usize>,
        /// Rotation steps: on (as the product plans) or off (for comparison with planners that
        /// have no headings).
        #[arg(long, value_enum, default_value_t = Switch::On)]
        headings: Switch,
        /// Weight on the heuristic (1 = plain A*).
        #[arg(long, default_value_t = crate::plan::DEFAULT_HEURISTIC_WEIGHT)]
        weight: f64,
        /// Steps of slack between robots: 1 (1-robust, as the product plans) or 0.
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(0..=1))]
        robustness: u8,
        /// Expansions of one robot's search, at most.
        #[arg(long, default_value_t = crate::plan::Budget::default().search_expansions)]
        search_budget: u32,
        /// Expansions of one whole plan, at most.
        #[arg(long, default_value_t = crate::plan::Budget::default().plan_expansions)]
        plan_budget: u64,
        /// Robots with goals from which the complete planner plans first.
        #[arg(long, default_value_t = crate::plan::DENSE_FLEET_ROBOTS)]
        dense_fleet: u32,
    },
}

#[derive(Subcommand)]
enum MapCommand {
    /// Convert a Moving AI grid (`.map`) into a map file: one node per free cell of its largest
    /// 4-connected part, `--cell-m` apart. Node ids are `row x width + column + 1`.
    Import {
        /// The Moving AI `.map` file.
        input: PathBuf,
        #[arg(short, long)]
        output: PathBuf,
        /// Side of one cell, metres.
        #[arg(long, default_value_t = 1.0)]
        cell_m: f64,
        /// A Moving AI scenario (`.scen`): station i on the goal cell of its agent i (the
        /// first `--robots` agents).
        #[arg(long)]
        scen: Option<PathBuf>,
        /// How many of the scenario's agents get a robot in `--mission` (and a station).
        #[arg(long, requires = "scen")]
        robots: Option<usize>,
        /// How many of the scenario's agents get a station on their goal cell: at least
        /// `--robots` (the default), more for a lifelong mission's pool of tasks.
        #[arg(long, requires = "scen")]
        stations: Option<usize>,
        /// Make `--mission` lifelong: a shift of this many simulated seconds, each robot given
        /// a new task (a station drawn from the pool, seed 1) when it finishes one.
        #[arg(long, requires = "mission")]
        lifelong_s: Option<f64>,
        /// Also write a mission: robot i starts on agent i's start cell at heading 0 and rests
        /// at station i, as `agv bench mapf` plans them.
        #[arg(long, requires = "scen")]
        mission: Option<PathBuf>,
    },
    /// Split links longer than twice the target length (thesis 3.2.2, Map Decomposition Module).
    Decompose {
        /// The map to decompose.
        input: PathBuf,
        /// Where to write the decomposed map.
        #[arg(short, long)]
        output: PathBuf,
        /// Target link length in metres.
        #[arg(long, default_value_t = 0.15)]
        link: f64,
    },
    /// Validate a map and print a summary of it.
    Check {
        /// The map to check.
        input: PathBuf,
    },
}

/// `agv plan`'s overrides of the mission's `[planner]` table.
#[derive(clap::Args)]
struct PlannerArgs {
    /// Weight on TEA*'s heuristic, 1 to 10 (1: each robot planned optimally).
    #[arg(long)]
    weight: Option<f64>,
    /// Steps of slack between robots: 1 (1-robust) or 0 (the thesis's TEA*).
    #[arg(long, value_parser = clap::value_parser!(u8).range(0..=1))]
    robustness: Option<u8>,
    /// Expansions of one robot's search, at most.
    #[arg(long)]
    search_budget: Option<u32>,
    /// Expansions of one whole plan, at most.
    #[arg(long)]
    plan_budget: Option<u64>,
    /// Robots with goals from which the complete planner plans first.
    #[arg(long)]
    dense_fleet: Option<u32>,
}

/// On or off.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Switch {
    On,
    Off,
}

#[derive(Clone, Copy, ValueEnum)]
enum RunFormat {
    Table,
    Json,
}

#[derive(Clone, Copy, ValueEnum)]
enum SupervisorArg {
    Critical,
    Strict,
    Off,
}

impl From<SupervisorArg> for crate::mission::SupervisorMode {
    fn from(arg: SupervisorArg) -> Self {
        match arg {
            SupervisorArg::Critical => Self::Critical,
            SupervisorArg::Strict => Self::Strict,
            SupervisorArg::Off => Self::Off,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    Text,
    Json,
}

/// Writes command output to stdout, returning write errors (a closed pipe) instead of panicking.
fn emit(text: &str) -> anyhow::Result<()> {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(())
}

/// Runs the command line; exit code 2 on bad input or an infeasible mission, 3 when `agv run`
/// had runs that did not complete.
pub fn run() -> ExitCode {
    let cli = Cli::parse();
    let command = cli.command.unwrap_or(Command::Console {
        mission: None,
        faults: None,
        seed: 1,
        speed: crate::console::snapshot::Speed::Factor(1.0),
        paused: false,
        attach: None,
        key_file: None,
    });
    let result = match command {
        Command::Console {
            mission,
            faults,
            seed,
            speed,
            paused,
            attach: None,
            ..
        } => console::console(mission, faults, seed, speed, paused),
        Command::Console {
            attach: Some(address),
            key_file,
            ..
        } => console::attach(&address, key_file.as_deref()),
        Command::Replay { file, map, run } => console::replay(&file, map.as_deref(), run),
        Command::Central {
            config,
            mission,
            exit_when_done,
            fresh,
        } => net::central(&config, mission, exit_when_done, fresh),
        Command::RobotControl { config, mission } => net::robot_control(&config, mission),
        Command::SimFleet {
            config,
            mission,
            faults,
            seed,
            loss,
            delay_ms,
            jitter_ms,
            duplicate,
        } => net::sim_fleet(
            &config,
            mission,
            faults,
            seed,
            crate::net::impair::Impairment {
                loss,
                delay_s: delay_ms / 1000.0,
                jitter_s: jitter_ms / 1000.0,
                duplicate,
            },
        ),
        Command::Plan {
            mission,
            map,
            format,
            planner,
        } => plan::run(&mission, map.as_deref(), format, &planner),
        Command::Soak {
            missions,
            seed,
            jobs,
            map,
            max_robots,
            restarts,
            generated_maps,
            out,
            shrink,
        } => soak::soak(soak::SoakArgs {
            missions,
            seed,
            jobs: jobs.unwrap_or_else(|| {
                std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
            }),
            map: &map,
            max_robots: max_robots as usize,
            restarts,
            generated_maps,
            out: out.as_deref(),
            shrink,
        }),
        Command::Run {
            mission,
            map,
            faults,
            runs,
            seed,
            supervisor,
            format,
            record,
            robustness,
            speed,
            scanner,
        } => run::run(run::RunArgs {
            mission: &mission,
            map: map.as_deref(),
            faults: faults.as_deref(),
            runs,
            seed,
            supervisor: supervisor.map(Into::into),
            format,
            record: record.as_deref(),
            one_step_robust: robustness.map(|r| r == 1),
            speed,
            scanner: scanner == Switch::On,
        }),
        Command::Map {
            command:
                MapCommand::Decompose {
                    input,
                    output,
                    link,
                },
        } => map::decompose(&input, &output, link),
        Command::Map {
            command: MapCommand::Check { input },
        } => map::check(&input),
        Command::Map {
            command:
                MapCommand::Import {
                    input,
                    output,
                    cell_m,
                    scen,
                    robots,
                    stations,
                    mission,
                    lifelong_s,
                },
        } => map::import(
            &input,
            &output,
            cell_m,
            scen.as_deref().map(|scen| map::ScenarioOut {
                scen,
                robots,
                stations,
                mission: mission.as_deref(),
                lifelong_s,
            }),
        ),
        Command::Bench {
            command:
                BenchCommand::Mapf {
                    map,
                    scen,
                    robots,
                    headings,
                    weight,
                    robustness,
                    search_budget,
                    plan_budget,
                    dense_fleet,
                },
        } => bench::mapf(&bench::MapfArgs {
            map: &map,
            scenarios: &scen,
            robots: &robots,
            rotations: headings == Switch::On,
            heuristic_weight: weight,
            one_step_robust: robustness == 1,
            budget: crate::plan::Budget {
                search_expansions: search_budget,
                plan_expansions: plan_budget,
                dense_fleet_robots: dense_fleet,
            },
        }),
        Command::Calibrate {
            images,
            board,
            square_mm,
            output,
        } => vision::calibrate(&images, &board, square_mm, &output),
        Command::RegisterFloor {
            calibration,
            points,
            image,
            dictionary,
            output,
        } => vision::register_floor(
            &calibration,
            &points,
            image.as_deref(),
            &dictionary,
            output.as_deref(),
        ),
        Command::Localise(args) => vision::localise(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // A reader that stopped reading (`agv plan | head`) is not an error of ours.
        Err(e)
            if e.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe) =>
        {
            ExitCode::SUCCESS
        }
        // Runs that did not complete: the report is out, the exit code says so.
        Err(e)
            if e.downcast_ref::<run::RunsFailed>().is_some()
                || e.downcast_ref::<soak::SoakFailed>().is_some() =>
        {
            eprintln!("error: {e:#}");
            ExitCode::from(3)
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

/// The console's `--speed`: a factor (as `agv run --speed`) or "max".
fn parse_console_speed(text: &str) -> Result<crate::console::snapshot::Speed, String> {
    use crate::console::snapshot::Speed;
    if text.eq_ignore_ascii_case("max") {
        return Ok(Speed::Max);
    }
    parse_speed(text).map(Speed::Factor)
}

/// A share for `agv soak --restarts` and `--generated-maps`: a number from 0 to 1.
fn parse_share(text: &str) -> Result<f64, String> {
    let share: f64 = text
        .parse()
        .map_err(|_| format!("expected a number, got {text:?}"))?;
    if (0.0..=1.0).contains(&share) {
        Ok(share)
    } else {
        Err(format!("expected a share from 0 to 1, got {text}"))
    }
}

/// A speed factor for `--speed`: a finite number from 0.01 to 1000.
fn parse_speed(text: &str) -> Result<f64, String> {
    let speed: f64 = text
        .parse()
        .map_err(|_| format!("expected a number, got {text:?}"))?;
    if speed.is_finite() && (0.01..=1000.0).contains(&speed) {
        Ok(speed)
    } else {
        Err(format!("expected a factor from 0.01 to 1000, got {text}"))
    }
}
