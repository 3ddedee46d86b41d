//! Runs a scenario's cases for every controller, in parallel across cores.

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use super::claims::{self, Claim};
use super::results::{Run, RunRecord, StudyResults};
use super::scenario::{Case, Scenario};
use crate::Error;
use crate::control::ControllerKind;
use crate::sim::{ClosedLoop, Sample};

/// A finished study: every run with its time series, the summary and the verdicts.
#[derive(Clone, Debug)]
pub struct Study {
    pub scenario: Scenario,
    pub results: StudyResults,
    pub runs: Vec<Run>,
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
) -> Result<Run, Error> {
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

/// Runs every (case, controller) pair of `scenario`; `progress` draws a bar on stderr.
pub fn run_study(scenario: &Scenario, progress: bool) -> Result<Study, Error> {
    run_study_with(scenario, progress, |_| Ok(()))
}

/// [`run_study`], handing each run to `done` on its worker thread as soon as it
/// finishes (the study command writes its CSV there, beside the runs still going).
pub fn run_study_with(
    scenario: &Scenario,
    progress: bool,
    done: impl Fn(&Run) -> Result<(), Error> + Sync,
) -> Result<Study, Error> {
    let kinds = scenario.controller_kinds()?;
    let jobs: Vec<(Case, ControllerKind)> = scenario
        .cases()
        .into_iter()
        .flat_map(|case| kinds.iter().map(move |&k| (case, k)))
        .collect();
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
    let runs: Vec<Run> = jobs
        .par_iter()
        .map(|(case, kind)| {
            let run = run_case(scenario, *kind, case, true).map_err(|e| {
                Error::Config(format!(
                    "{kind} run with deviation {:?} mm and mass uncertainty {}: {e}",
                    case.deviation_mm, case.mass_uncertainty
                ))
            });
            bar.inc(1);
            let run = run?;
            done(&run)?;
            Ok::<_, Error>(run)
        })
        .collect::<Result<_, _>>()?;
    bar.finish_and_clear();
    let results = StudyResults {
        controllers: kinds,
        nominal_deviation_mm: scenario.nominal_deviation_mm,
        deviation_sweep_mm: scenario.deviation_sweep_mm.clone(),
        mass_sweep: scenario.mass_sweep.clone(),
        runs: runs.iter().map(|r| r.record.clone()).collect(),
    };
    let claims = claims::evaluate(&results);
    Ok(Study {
        scenario: scenario.clone(),
        results,
        runs,
        claims,
    })
}
