//! Runs a scenario's cases for every controller, in parallel across cores.

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use super::claims::{self, Claim};
use super::results::{Run, RunRecord, StudyResults};
use super::scenario::{Case, Scenario};
use crate::Error;
use crate::batch::{self, Ended, Kernel};
use crate::config::Config;
use crate::control::ControllerKind;
use crate::sim::{ClosedLoop, Sample};

/// A finished study: every run with its time series, the summary and the verdicts,
/// and the same claims with one period of I/O delay.
#[derive(Clone, Debug)]
pub struct Study {
    pub scenario: Scenario,
    pub results: StudyResults,
    pub runs: Vec<Run>,
    pub claims: Vec<Claim>,
    pub delayed: Delayed,
}

/// The I/O delay the study's second set of claims is evaluated with.
pub const DELAY: u32 = 1;

/// The study's cases again with `io_delay` = [`DELAY`]: the same (case, controller)
/// pairs, metrics only (no series, no CSV), and the five claims on them.
#[derive(Clone, Debug)]
pub struct Delayed {
    pub io_delay: u32,
    /// Whether these are extra runs; false when the scenario itself has the delay,
    /// and these are the study's own runs.
    pub extra_runs: bool,
    pub results: StudyResults,
    pub claims: Vec<Claim>,
}

/// One closed-loop run over the path's duration, keeping every sample when `record`.
///
/// The last sample is the state at t_f, whose torque is never computed (it stays zero).
pub fn run_case(
    scenario: &Scenario,
    kind: ControllerKind,
    case: &Case,
    record: bool,
) -> Result<Run, quadleg_core::Error> {
    let config = scenario.config_for(case);
    let mut sim = ClosedLoop::new(&config, kind)?;
    let ticks = config.ticks();
    let mut samples: Vec<Sample> = Vec::with_capacity(if record { ticks as usize + 1 } else { 0 });
    for _ in 0..ticks {
        let sample = sim.tick()?;
        if record {
            samples.push(sample);
        }
    }
    if record {
        samples.push(sim.sample);
    }
    Ok(Run {
        record: RunRecord::new(
            kind,
            case.deviation_mm,
            case.mass_uncertainty,
            &sim.metrics.summary(),
        ),
        samples,
    })
}

/// The runs of `jobs` (scenario, case, controller, whether to keep the series)
/// in lanes through `quadleg_core::batch`: each is [`run_case`]'s, bit for bit.
fn run_batch(
    jobs: &[(&Scenario, Case, ControllerKind, bool)],
) -> Vec<Result<Run, quadleg_core::Error>> {
    let configs: Vec<Config> = jobs
        .iter()
        .map(|(s, case, ..)| s.config_for(case))
        .collect();
    let runs: Vec<(&Config, ControllerKind)> = configs
        .iter()
        .zip(jobs)
        .map(|(c, job)| (c, job.2))
        .collect();
    let mut samples: Vec<Vec<Sample>> = configs
        .iter()
        .zip(jobs)
        .map(|(c, job)| Vec::with_capacity(if job.3 { c.ticks() as usize + 1 } else { 0 }))
        .collect();
    let ended = batch::run_all(&runs, Kernel::detect(), |i, sample| {
        if jobs[i].3 {
            samples[i].push(*sample);
        }
    });
    ended
        .into_iter()
        .zip(samples)
        .zip(jobs)
        .map(
            |((ended, mut samples), &(_, case, kind, record))| match ended {
                Ended::Finished(l) => {
                    if record {
                        samples.push(l.sample);
                    }
                    Ok(Run {
                        record: RunRecord::new(
                            kind,
                            case.deviation_mm,
                            case.mass_uncertainty,
                            &l.metrics.summary(),
                        ),
                        samples,
                    })
                }
                Ended::Failed(e) | Ended::Diverged(e) => Err(e),
            },
        )
        .collect()
}

/// Runs every (case, controller) pair of `scenario`; `progress` draws a bar on stderr.
pub fn run_study(scenario: &Scenario, progress: bool) -> Result<Study, Error> {
    run_study_with(scenario, progress, |_| Ok(()))
}

/// [`run_study`], handing each run to `done` on its worker thread as soon as it
/// finishes (the study command writes its CSV there, beside the runs still going).
///
/// The runs with `io_delay` = [`DELAY`] (unless the scenario has it already) go in
/// the same parallel batch; they keep no series and are not handed to `done`.
pub fn run_study_with(
    scenario: &Scenario,
    progress: bool,
    done: impl Fn(&Run) -> Result<(), Error> + Sync,
) -> Result<Study, Error> {
    let kinds = scenario.controller_kinds()?;
    let pairs: Vec<(Case, ControllerKind)> = scenario
        .cases()
        .into_iter()
        .flat_map(|case| kinds.iter().map(move |&k| (case, k)))
        .collect();
    let mut delayed_scenario = scenario.clone();
    delayed_scenario.model.io_delay = DELAY;
    let extra_runs = scenario.model.io_delay != DELAY;
    // The study's own runs first, then the delayed ones: (scenario, case, kind, own).
    let mut jobs: Vec<(&Scenario, Case, ControllerKind, bool)> =
        pairs.iter().map(|&(c, k)| (scenario, c, k, true)).collect();
    if extra_runs {
        jobs.extend(pairs.iter().map(|&(c, k)| (&delayed_scenario, c, k, false)));
    }
    let bar = if progress {
        ProgressBar::new(jobs.len() as u64).with_style(
            ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} runs {elapsed}")
                .expect("a valid template")
                .progress_chars("=> "),
        )
    } else {
        ProgressBar::hidden()
    };
    bar.set_prefix("study");
    // Four jobs at a time in lock-step (neighbours share their ticks), each
    // the bits of `run_case`'s run (study/tests/batch.rs).
    let mut all: Vec<Run> = jobs
        .par_chunks(batch::LANES)
        .flat_map_iter(|chunk| {
            let runs = run_batch(chunk);
            runs.into_iter()
                .zip(chunk)
                .map(|(run, &(scenario, case, kind, own))| {
                    let run = run.map_err(|source| Error::Run {
                    run: format!(
                        "{kind} run with deviation {:?} mm, mass uncertainty {} and io_delay {}",
                        case.deviation_mm, case.mass_uncertainty, scenario.model.io_delay
                    ),
                    source,
                });
                    bar.inc(1);
                    let run = run?;
                    if own {
                        done(&run)?;
                    }
                    Ok::<_, Error>(run)
                })
        })
        .collect::<Result<_, _>>()?;
    bar.finish_and_clear();
    let extra = all.split_off(pairs.len());
    let runs = all;
    let results_of = |runs: &[Run]| StudyResults {
        controllers: kinds.clone(),
        nominal_deviation_mm: scenario.nominal_deviation_mm,
        deviation_sweep_mm: scenario.deviation_sweep_mm.clone(),
        mass_sweep: scenario.mass_sweep.clone(),
        runs: runs.iter().map(|r| r.record.clone()).collect(),
    };
    let results = results_of(&runs);
    let claims = claims::evaluate(&results);
    let delayed = if extra_runs {
        let results = results_of(&extra);
        Delayed {
            io_delay: DELAY,
            extra_runs,
            claims: claims::evaluate(&results),
            results,
        }
    } else {
        Delayed {
            io_delay: DELAY,
            extra_runs,
            results: results.clone(),
            claims: claims.clone(),
        }
    };
    Ok(Study {
        scenario: scenario.clone(),
        results,
        runs,
        claims,
        delayed,
    })
}
