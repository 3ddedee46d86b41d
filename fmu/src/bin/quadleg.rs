//! `quadleg`: the study command line.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand};
use quadleg::study::{self, Scenario};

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
    /// Run the paper's study (MODEL.md §7) and write summary.json, CSVs, figures and report.md.
    Study {
        /// Output directory; an earlier study there is replaced.
        #[arg(long, default_value = "results")]
        out: PathBuf,
        /// Scenario TOML file; the default is the paper's (scenarios/paper.toml).
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// Hide the progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Print the default scenario, with every model parameter, as TOML.
    Defaults,
    /// Write the FMU's modelDescription.xml and documentation/index.html into DIR.
    FmuFiles {
        #[arg(long)]
        out: PathBuf,
    },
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

fn run(cli: Cli) -> Result<(), quadleg::Error> {
    match cli.command {
        Command::Study {
            out,
            scenario,
            quiet,
        } => {
            let scenario = match scenario {
                Some(path) => Scenario::from_file(&path)?,
                None => Scenario::paper(),
            };
            let start = Instant::now();
            let result = study::run_study(&scenario, !quiet)?;
            let ran = start.elapsed();
            study::output::write(&result, &out)?;
            if !quiet {
                eprintln!(
                    "quadleg: {} runs in {:.3} s, written in {:.3} s to {}",
                    result.runs.len(),
                    ran.as_secs_f64(),
                    (start.elapsed() - ran).as_secs_f64(),
                    out.display()
                );
                for c in &result.claims {
                    let verdict = match c.holds {
                        Some(true) => "holds",
                        Some(false) => "does not hold",
                        None => "not evaluated",
                    };
                    eprintln!("  claim {}: {verdict} — {}", c.id, c.text);
                }
                eprintln!("  report: {}", out.join("report.md").display());
            }
            Ok(())
        }
        Command::FmuFiles { out } => {
            let io = |e: std::io::Error| {
                quadleg::Error::Config(format!("cannot write to {}: {e}", out.display()))
            };
            std::fs::create_dir_all(out.join("documentation")).map_err(io)?;
            std::fs::write(
                out.join("modelDescription.xml"),
                quadleg::model::model_description(),
            )
            .map_err(io)?;
            std::fs::write(
                out.join("documentation/index.html"),
                quadleg::model::docs::index_html(),
            )
            .map_err(io)?;
            std::fs::write(
                out.join("parameters.md"),
                quadleg::config::params::markdown(),
            )
            .map_err(io)?;
            Ok(())
        }
        Command::Defaults => {
            let text = toml::to_string_pretty(&Scenario::paper())
                .map_err(|e| quadleg::Error::Config(e.to_string()))?;
            print!("{text}");
            Ok(())
        }
    }
}
