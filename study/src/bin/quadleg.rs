//! `quadleg`: the study command line.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand};
use std::io::Write as _;

use quadleg_study::map::{self, MapScenario};
use quadleg_study::study::{self, Scenario};

#[derive(Parser)]
#[command(
    name = "quadleg",
    version,
    about = "Quadruped leg controllers: the paper's study and its tools"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the paper's study (docs/model.md §7) and write summary.json, CSVs, figures and report.md.
    Study {
        /// Output directory. An earlier study there is replaced, and nothing else:
        /// a map or a user's files beside it are kept (docs/study.md, "Output").
        #[arg(long, default_value = "results")]
        out: PathBuf,
        /// Scenario TOML file; the default is the paper's (scenarios/paper.toml).
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// Hide the progress bar.
        #[arg(long)]
        quiet: bool,
        /// Also write each run as a ROS 2 bag, runs/<run>.mcap beside its CSV.
        #[arg(long)]
        mcap: bool,
    },
    /// Draw a robustness map (docs/map.md): a grid of runs beyond the paper's sweep,
    /// written as map.csv, map.parquet, boundary.csv, heatmaps and report.md.
    Map {
        /// Map scenario TOML file; the default is scenarios/map.toml.
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// Output directory. An earlier map there is replaced, and nothing else
        /// (docs/study.md, "Output").
        #[arg(long, default_value = "results/map")]
        out: PathBuf,
        /// Hide the progress bars.
        #[arg(long)]
        quiet: bool,
        /// Print the grid's points as JSON lines and run nothing.
        #[arg(long)]
        plan: bool,
        /// Take the grid's runs from this map.csv (from `python -m quadleg map`,
        /// on a Dask cluster) instead of running them; the boundaries and the
        /// report are made here.
        #[arg(long, conflicts_with = "plan")]
        table: Option<PathBuf>,
        /// How the grid runs: `batched` (four runs in lock-step, in AVX2
        /// registers where the CPU has them), `portable` (batched, lane by
        /// lane) or `scalar` (one at a time). All three give the same bits
        /// (docs/map.md, "Speed").
        #[arg(long, value_enum, default_value_t = KernelArg::Batched)]
        kernel: KernelArg,
        /// A `quadleg study` output directory: the report sets its verdicts on
        /// claims 4 and 5 beside the map's; the study is not run again.
        /// Without it, `results` if its summary.json is a study's (a warning
        /// if it is not); otherwise the report leaves them out.
        #[arg(long)]
        study: Option<PathBuf>,
    },
    /// Print the default scenario, with every model parameter, as TOML.
    Defaults,
}

/// `quadleg map --kernel`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum KernelArg {
    Batched,
    Portable,
    Scalar,
}

impl KernelArg {
    fn engine(self) -> map::Engine {
        match self {
            Self::Batched => map::Engine::default(),
            Self::Portable => map::Engine::Batched(quadleg_study::batch::Kernel::Portable),
            Self::Scalar => map::Engine::Scalar,
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("quadleg: error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<(), quadleg_study::Error> {
    match cli.command {
        Command::Study {
            out,
            scenario,
            quiet,
            mcap,
        } => {
            let scenario = match scenario {
                Some(path) => Scenario::from_file(&path)?,
                None => Scenario::paper(),
            };
            let start = Instant::now();
            // Each run's CSV is written as soon as the run ends, while others compute.
            let mut staging = study::output::Staging::create(&out)?;
            if mcap {
                staging = staging.with_mcap(scenario.model.io_delay);
            }
            let result = study::run_study_with(&scenario, !quiet, |run| staging.run(run))?;
            let ran = start.elapsed();
            staging.finish(&result)?;
            if !quiet {
                eprintln!(
                    "quadleg: {} runs (and their series) in {:.3} s, the rest written in {:.3} s to {}",
                    result.runs.len(),
                    ran.as_secs_f64(),
                    (start.elapsed() - ran).as_secs_f64(),
                    out.display()
                );
                let verdict = |c: &study::claims::Claim| match c.holds {
                    Some(true) => "holds",
                    Some(false) => "does not hold",
                    None => "not evaluated",
                };
                for c in &result.claims {
                    eprintln!("  claim {}: {} — {}", c.id, verdict(c), c.text);
                }
                let delayed: Vec<String> = result
                    .delayed
                    .claims
                    .iter()
                    .map(|c| format!("{} {}", c.id, verdict(c)))
                    .collect();
                eprintln!(
                    "  with io_delay = {}: claim {}",
                    result.delayed.io_delay,
                    delayed.join(", ")
                );
                eprintln!("  report: {}", out.join("report.md").display());
            }
            Ok(())
        }
        Command::Map {
            scenario,
            out,
            quiet,
            plan,
            table,
            kernel,
            study,
        } => {
            let scenario = match scenario {
                Some(path) => MapScenario::from_file(&path)?,
                None => MapScenario::default_map(),
            };
            if plan {
                let mut stdout = std::io::stdout().lock();
                for point in scenario.points() {
                    let line = serde_json::to_string(&point)?;
                    match writeln!(stdout, "{line}") {
                        // A reader that has seen enough (`| head`) is not an error.
                        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => return Ok(()),
                        r => r.map_err(quadleg_study::Error::io("write the plan to", "stdout"))?,
                    }
                }
                return Ok(());
            }
            let start = Instant::now();
            let study = match study {
                Some(dir) => map::StudyClaims::read(&dir)?,
                // The default: a broken or older summary there is not this
                // command's to refuse, only to leave out.
                None => map::StudyClaims::read(Path::new("results")).unwrap_or_else(|e| {
                    eprintln!("quadleg: warning: {e}; the report leaves the study's verdicts out");
                    None
                }),
            };
            let (study, engine) = (study.as_ref(), kernel.engine());
            let map = match table {
                Some(table) => map::report_table(&scenario, &table, &out, !quiet, engine, study)?,
                None => map::run_to(&scenario, &out, !quiet, engine, study)?,
            };
            if !quiet {
                eprintln!(
                    "quadleg: {} runs and {} for the boundaries in {:.1} s; report: {}",
                    map.kept.len(),
                    map.extra_runs(),
                    start.elapsed().as_secs_f64(),
                    out.join("report.md").display()
                );
            }
            Ok(())
        }
        Command::Defaults => {
            print!("{}", Scenario::defaults_toml());
            Ok(())
        }
    }
}
