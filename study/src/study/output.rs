//! Writes a study to disk: `summary.json`, per-run CSV series, figures and `report.md`.
//!
//! Everything is written into a staging generation and made current only when all
//! of it succeeded ([`crate::output_dir`]), so a failure or a kill leaves the
//! previous study, whole, and nothing beside the study's own entries is touched.

use std::fmt::Write as _;
use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path as FsPath, PathBuf};

use rayon::prelude::*;
use serde_json::json;

use super::claims::Claim;
use super::figures;
use super::results::{Run, RunRecord};
use super::runner::Study;
use crate::Error;
use crate::output_dir::Output;

/// The study's top-level entries in its output directory.
pub const ENTRIES: [&str; 4] = ["summary.json", "report.md", "runs", "figures"];

/// Writes the study to `out`, replacing an earlier study there and nothing else.
pub fn write(study: &Study, out: &FsPath) -> Result<(), Error> {
    let staging = Staging::create(out)?;
    study.runs.par_iter().try_for_each(|run| staging.run(run))?;
    staging.finish(study)
}

/// A study's output being written: files go into a staging generation
/// ([`crate::output_dir`]), which becomes the output only once every file is
/// written. Dropped unfinished, it removes itself and the previous study stays.
///
/// Runs can be written as they finish ([`Staging::run`], from any thread), so the
/// study command writes its CSVs while other runs are still computing.
pub struct Staging {
    output: Output,
    /// With `--mcap`: the runs' `io_delay`, and each run is also written as
    /// `runs/<run>.mcap`.
    mcap: Option<u32>,
}

impl Staging {
    /// Checks `out` (refusing, before any run, what the study did not write) and
    /// creates the staging generation in it.
    pub fn create(out: &FsPath) -> Result<Self, Error> {
        let output = Output::begin(out, "study", &ENTRIES)?;
        for d in ["runs", "figures"] {
            let d = output.dir().join(d);
            fs::create_dir_all(&d).map_err(Error::io("create", &d))?;
        }
        Ok(Self { output, mcap: None })
    }

    /// Also writes each run as a ROS 2 bag, `runs/<run>.mcap` beside its CSV;
    /// `io_delay` is the runs' ([`super::recording`]).
    pub fn with_mcap(mut self, io_delay: u32) -> Self {
        self.mcap = Some(io_delay);
        self
    }

    /// Writes one run's CSV series (and its MCAP file, if asked).
    pub fn run(&self, run: &Run) -> Result<(), Error> {
        let dir = self.output.dir();
        write_csv(run, &dir.join(&run.record.csv))?;
        match self.mcap {
            Some(io_delay) => super::recording::write_mcap(
                run,
                io_delay,
                &dir.join(super::recording::mcap_path(&run.record.csv)),
            ),
            None => Ok(()),
        }
    }

    /// Writes the figures, `summary.json` and `report.md`, then makes the whole
    /// output current.
    pub fn finish(self, study: &Study) -> Result<(), Error> {
        let dir = self.output.dir();
        let fig_dir = dir.join("figures");
        // Each figure's SVG and PNG, and the summary with the report, are tasks of
        // their own: two cores draw in about half the time.
        let (figures, texts) = rayon::join(
            || {
                figures::all(study).par_iter().try_for_each(|figure| {
                    figure.save(&fig_dir).map_err(|message| Error::Figure {
                        name: figure.stem.to_string(),
                        message,
                    })
                })
            },
            || write_texts(study, dir),
        );
        figures.and(texts)?;
        self.output.commit()
    }
}

/// `summary.json` and `report.md`.
fn write_texts(study: &Study, dir: &FsPath) -> Result<(), Error> {
    let summary = json!({
        "generator": concat!("quadleg ", env!("CARGO_PKG_VERSION")),
        "units": "SI (m, kg, s, rad, N·m, J); mass_uncertainty as a fraction; deviation_mm in mm",
        "runs": study.results.runs,
        "claims": study.claims,
        "claims_with_io_delay": {
            "io_delay": study.delayed.io_delay,
            "extra_runs": study.delayed.extra_runs,
            "claims": study.delayed.claims,
        },
        "scenario": study.scenario,
    });
    let text = serde_json::to_string_pretty(&summary)?;
    let path = dir.join("summary.json");
    fs::write(&path, text + "\n").map_err(Error::io("write", &path))?;
    let path = dir.join("report.md");
    fs::write(&path, report(study)).map_err(Error::io("write", &path))
}

/// The CSV header: one column per scalar, in the order of [`write_csv`].
pub const CSV_HEADER: &str = "t,q1,q2,q3,qd1,qd2,qd3,px,py,pz,pdx,pdy,pdz,ex,ey,ez,\
tau1,tau2,tau3,kp_x,kp_y,kp_z,kd_x,kd_y,kd_z";

/// One run's series. Numbers are written by `ryu` (shortest round-trip digits,
/// no allocation): `std`'s formatting was a third of the study command's time.
fn write_csv(run: &Run, path: &FsPath) -> Result<(), Error> {
    let io = |e| Error::io("write", path)(e);
    let file = fs::File::create(path).map_err(io)?;
    let mut w = BufWriter::with_capacity(1 << 16, file);
    let last = run.samples.len().saturating_sub(1);
    let mut digits = ryu::Buffer::new();
    let mut line = Vec::with_capacity(512);
    let mut put = |line: &mut Vec<u8>, x: f64| {
        line.push(b',');
        line.extend_from_slice(digits.format(x).as_bytes());
    };
    writeln!(w, "{CSV_HEADER}").map_err(io)?;
    for (i, s) in run.samples.iter().enumerate() {
        line.clear();
        put(&mut line, s.t);
        for v in [s.q, s.qd, s.p, s.p_d, s.e] {
            put(&mut line, v.x);
            put(&mut line, v.y);
            put(&mut line, v.z);
        }
        if i == last {
            // No torque is computed at t_f: the run ends there.
            line.extend_from_slice(b",,,,,,,,,");
        } else {
            for v in [s.tau, s.kp, s.kd] {
                put(&mut line, v.x);
                put(&mut line, v.y);
                put(&mut line, v.z);
            }
        }
        line.push(b'\n');
        // The line starts with the separator `put` wrote before t.
        w.write_all(&line[1..]).map_err(io)?;
    }
    w.flush().map_err(io)
}

fn mm3(v: &[f64; 3]) -> String {
    format!("{:.3} / {:.3} / {:.3}", v[0] * 1e3, v[1] * 1e3, v[2] * 1e3)
}

fn verdict(c: &Claim) -> &'static str {
    match c.holds {
        Some(true) => "**holds**",
        Some(false) => "**does not hold**",
        None => "not evaluated",
    }
}

fn dev(d: &[f64; 3]) -> String {
    format!("({}, {}, {})", d[0], d[1], d[2])
}

fn run_row(r: &RunRecord) -> String {
    format!(
        "| {} | {} | {:.0} % | {} | {:.3} | {:.4} | {} | {:.3} / {:.3} / {:.3} | {} |",
        r.controller,
        dev(&r.deviation_mm),
        r.mass_uncertainty * 100.0,
        mm3(&r.rmse),
        r.rmse_norm * 1e3,
        r.energy,
        mm3(&r.overshoot),
        r.peak_torque[0],
        r.peak_torque[1],
        r.peak_torque[2],
        mm3(&r.max_error_after_settle),
    )
}

const RUN_TABLE_HEAD: &str = "| controller | Δ (mm) | u | RMSE x / y / z (mm) | RMSE norm (mm) | energy (J) | overshoot x / y / z (mm) | peak τ1 / τ2 / τ3 (N·m) | max \\|e\\| after 0.2 s x / y / z (mm) |\n|---|---|---|---|---|---|---|---|---|\n";

fn figure(md: &mut String, stem: &str, caption: &str) {
    let _ = writeln!(
        md,
        "![{caption}](figures/{stem}.png)\n\n*{caption}* ([SVG](figures/{stem}.svg))\n"
    );
}

/// ATJ's gains at a few instants of the nominal run: the numbers behind its figure.
fn gains_table(md: &mut String, study: &Study) {
    let nominal = study.results.nominal(crate::control::ControllerKind::ATJ);
    let Some(run) = nominal.and_then(|n| study.runs.iter().find(|r| r.record.csv == n.csv)) else {
        return;
    };
    md.push_str("ATJ's adapted gains in the nominal run (each held over the period starting at t):\n\n| t (s) | K_p x / y / z (N/m) | K_d x / y / z (N·s/m) |\n|---|---|---|\n");
    let period = study.scenario.model.control_period;
    // The last sample, at t_f, has no torque and so no gains.
    let last = run.samples.len().saturating_sub(2);
    let instants = [0.0, 0.001, 0.1, 0.5, 1.0, 1.5, 2.0, 2.5]
        .map(|t| ((t / period).round() as usize).min(last));
    for k in instants.into_iter().chain([last]) {
        let s = &run.samples[k];
        let _ = writeln!(
            md,
            "| {:.3} | {:.2} / {:.2} / {:.2} | {:.3} / {:.3} / {:.3} |",
            s.t, s.kp.x, s.kp.y, s.kp.z, s.kd.x, s.kd.y, s.kd.z
        );
    }
    md.push('\n');
}

/// The leg's drawing and the numbers behind it: q, p and p_d at each instant drawn.
fn leg_table(md: &mut String, study: &Study) {
    let Some(run) = figures::leg_run(study) else {
        return;
    };
    let kind = run.record.controller;
    let _ = writeln!(
        md,
        "The leg itself in {kind}'s nominal run: links 2 and 3 as sticks from joint 2 through the knee to the foot, seen from the side (x up, z fore-aft) and drawn to scale, at {} instants from pale (t = 0) to dark (t_f), with the foot's path and the desired one. Link 1, the hip offset l1, runs along y, across the page: it shows as the dot at the hip. The same links, frames and masses are `urdf/quadleg_leg.urdf`.\n\n| t (s) | q1 / q2 / q3 (rad) | foot p x / y / z (mm) | desired p_d x / y / z (mm) | \\|e\\| (mm) |\n|---|---|---|---|---|",
        figures::LEG_INSTANTS
    );
    for k in figures::leg_instants(run.samples.len()) {
        let s = &run.samples[k];
        let _ = writeln!(
            md,
            "| {:.3} | {:.4} / {:.4} / {:.4} | {:.1} / {:.1} / {:.1} | {:.1} / {:.1} / {:.1} | {:.2} |",
            s.t,
            s.q.x,
            s.q.y,
            s.q.z,
            s.p.x * 1e3,
            s.p.y * 1e3,
            s.p.z * 1e3,
            s.p_d.x * 1e3,
            s.p_d.y * 1e3,
            s.p_d.z * 1e3,
            s.e.norm() * 1e3
        );
    }
    md.push('\n');
    figure(
        md,
        "leg_nominal",
        &format!(
            "The leg at {} instants of {kind}'s nominal run, with the foot's path and the desired one",
            figures::LEG_INSTANTS
        ),
    );
}

/// One claim's deciding numbers, in a table cell, read from its evidence.
fn claim_numbers(c: &Claim) -> String {
    if c.holds.is_none() {
        return format!(
            "needs {}",
            c.evidence["not_evaluated"].as_str().unwrap_or("more runs")
        );
    }
    let e = &c.evidence;
    let num = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
    let trio = |v: &serde_json::Value, scale: f64, digits: usize| {
        ["SMC", "TJ", "ATJ"]
            .map(|k| format!("{:.digits$}", num(&v[k]) * scale))
            .join(" / ")
    };
    match c.id {
        1 => format!(
            "‖overshoot‖ TJ {:.3} mm, ATJ {:.3} mm",
            num(&e["overshoot_norm_m"]["TJ"]) * 1e3,
            num(&e["overshoot_norm_m"]["ATJ"]) * 1e3
        ),
        2 => format!(
            "RMSE norm SMC / TJ / ATJ {} mm; energy {} J",
            trio(&e["rmse_norm_m"], 1e3, 3),
            trio(&e["energy_J"], 1.0, 4)
        ),
        3 => format!(
            "RMSE gap {:.1} % of TJ's; energy TJ {:.4} J, ATJ {:.4} J",
            num(&e["rmse_gap_relative"]) * 100.0,
            num(&e["energy_J"]["TJ"]),
            num(&e["energy_J"]["ATJ"])
        ),
        4 => format!(
            "RMSE-norm spread over the deviations SMC / TJ / ATJ {} mm",
            trio(&e["rmse_norm_spread_m"], 1e3, 3)
        ),
        5 => {
            let ratios = |k: &str| {
                e["rmse_ratio_to_nominal"][k]
                    .as_array()
                    .map(|rows| {
                        rows.iter()
                            .filter(|r| num(&r["u"]) > 0.0 && num(&r["u"]) <= 0.25 + 1e-9)
                            .map(|r| format!("{:.2}", num(&r["rmse_ratio"])))
                            .collect::<Vec<_>>()
                            .join(", ")
                    })
                    .unwrap_or_default()
            };
            let us = e["rmse_ratio_to_nominal"]["SMC"]
                .as_array()
                .map(|rows| {
                    rows.iter()
                        .map(|r| num(&r["u"]))
                        .filter(|u| *u > 0.0 && *u <= 0.25 + 1e-9)
                        .map(|u| format!("{:.0}", u * 100.0))
                        .collect::<Vec<_>>()
                        .join(", ")
                })
                .unwrap_or_default();
            format!(
                "RMSE ratio to nominal at u = {us} %: SMC {}; TJ {}; ATJ {}",
                ratios("SMC"),
                ratios("TJ"),
                ratios("ATJ")
            )
        }
        _ => String::new(),
    }
}

/// The one table of the claims with one period of I/O delay, beside the study's own.
fn delay_table(md: &mut String, study: &Study) {
    let d = &study.delayed;
    let own = study.scenario.model.io_delay;
    let _ = writeln!(
        md,
        "## The claims with {} period of I/O delay\n\nThe same {} runs with `io_delay = {}`: the torque held over each control period is the one the controller computed a period earlier (zero over the first), as a robot's computation delay or a Jacobi co-simulation master (libcosim) applies it. The controller, the plant and the rules are unchanged; the energy is the work of the torque held.{}\n",
        d.io_delay,
        d.results.runs.len(),
        d.io_delay,
        if d.extra_runs {
            ""
        } else {
            " The scenario sets this delay itself, so these are the study's own runs."
        }
    );
    let _ = writeln!(
        md,
        "| # | claim | verdict, io_delay = {own} | verdict, io_delay = {} | the numbers with io_delay = {} |\n|---|---|---|---|---|",
        d.io_delay, d.io_delay
    );
    for (c, delayed) in study.claims.iter().zip(&d.claims) {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            c.id,
            c.text,
            verdict(c),
            verdict(delayed),
            claim_numbers(delayed)
        );
    }
    md.push('\n');
}

/// The Markdown report: claims first, then each figure with the numbers behind it.
pub fn report(study: &Study) -> String {
    let r = &study.results;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# quadleg study report\n\nA reproduction of Shojaei, Rahmanei & Sadati's comparison of SMC, TJ and ATJ on a 3-DOF quadruped leg, with every equation and default fixed by `docs/model.md`. {} runs of {} s at T = {} ms. Every number below was measured in this run; each verdict is computed from those numbers by the rule shown.\n",
        r.runs.len(),
        study.scenario.model.path.duration,
        study.scenario.model.control_period * 1e3
    );
    md.push_str("## The paper's claims\n\n| # | claim | rule | verdict |\n|---|---|---|---|\n");
    for c in &study.claims {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} |",
            c.id,
            c.text,
            c.rule,
            verdict(c)
        );
    }
    md.push_str("\nThe evidence behind each verdict, as measured:\n\n");
    for c in &study.claims {
        let evidence = serde_json::to_string_pretty(&c.evidence).unwrap_or_default();
        let _ = writeln!(
            md,
            "**Claim {}** — {}\n\n```json\n{evidence}\n```\n",
            c.id,
            verdict(c)
        );
    }
    delay_table(&mut md, study);

    md.push_str("## Nominal run (Figs. 6 and 7)\n\n");
    let _ = writeln!(
        md,
        "Initial deviation Δ = {} mm, no mass uncertainty.\n",
        dev(&r.nominal_deviation_mm)
    );
    md.push_str(RUN_TABLE_HEAD);
    for k in &r.controllers {
        if let Some(run) = r.nominal(*k) {
            let _ = writeln!(md, "{}", run_row(run));
        }
    }
    md.push('\n');
    figure(
        &mut md,
        "fig6a_path_xz",
        "Fig. 6a: the foot path in the x–z plane",
    );
    leg_table(&mut md, study);
    figure(
        &mut md,
        "fig6b_time_histories",
        "Fig. 6b: x, y and z against time",
    );
    figure(
        &mut md,
        "fig7_rmse_energy",
        "Fig. 7: RMSE per axis and control energy",
    );
    figure(&mut md, "torques", "Joint torques of the nominal run");
    gains_table(&mut md, study);
    figure(
        &mut md,
        "atj_gains",
        "ATJ's adapted gains K_p and K_d in the nominal run",
    );

    md.push_str("## Initial deviation (Fig. 8)\n\nΔk = k·(5, 1, −3) mm, no mass uncertainty.\n\n");
    md.push_str(RUN_TABLE_HEAD);
    for k in &r.controllers {
        for run in r.deviation_series(*k).unwrap_or_default() {
            let _ = writeln!(md, "{}", run_row(run));
        }
    }
    md.push('\n');
    figure(
        &mut md,
        "fig8_rmse_vs_deviation",
        "Fig. 8: RMSE per axis against the initial deviation",
    );

    let _ = writeln!(
        md,
        "## Mass uncertainty (Fig. 9)\n\nThe plant's masses and inertias × (1 + u), at Δ = {} mm; SMC keeps the nominal model.\n",
        dev(&r.nominal_deviation_mm)
    );
    md.push_str(RUN_TABLE_HEAD);
    for k in &r.controllers {
        for run in r.mass_series(*k).unwrap_or_default() {
            let _ = writeln!(md, "{}", run_row(run));
        }
    }
    md.push('\n');
    figure(
        &mut md,
        "fig9_rmse_vs_mass",
        "Fig. 9: RMSE per axis against mass uncertainty",
    );

    md.push_str(
        "## Files\n\n- `summary.json`: every run's metrics and the claims with their evidence (SI units).\n- `runs/*.csv`: each run's time series (t, q, q̇, p, p_d, e, τ, K_p, K_d); the last row, at t_f, has no torque.\n- `figures/`: every figure as SVG and PNG.\n",
    );
    md
}

/// The files a study writes, relative to its output directory (for tests and the CLI).
pub fn expected_files(study: &Study) -> Vec<PathBuf> {
    let mut files = vec![PathBuf::from("summary.json"), PathBuf::from("report.md")];
    files.extend(study.runs.iter().map(|r| PathBuf::from(&r.record.csv)));
    for f in figures::all(study) {
        files.push(PathBuf::from(format!("figures/{}.svg", f.stem)));
        files.push(PathBuf::from(format!("figures/{}.png", f.stem)));
    }
    files
}
