//! The study end to end: scenario parsing, the runs, the files, and bad input.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use quadleg_study::study::{Scenario, output, run_study};

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quadleg-test-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

fn quadleg(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_quadleg"))
        .args(args)
        .output()
        .unwrap()
}

/// `quadleg study --quiet --out OUT --scenario SCENARIO`.
fn study(out: &Path, scenario: &Path) -> std::process::Output {
    quadleg(&[
        "study",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
        "--scenario",
        scenario.to_str().unwrap(),
    ])
}

/// A small scenario: two deviations and three masses, 0.5 s each.
const SMALL: &str = r#"
controllers = ["SMC", "TJ", "ATJ"]
nominal_deviation_mm = [20.0, 4.0, -12.0]
deviation_sweep_mm = [[0.0, 0.0, 0.0], [20.0, 4.0, -12.0]]
mass_sweep = [0.0, 0.1, 0.25]
[model.path]
duration = 1.0
"#;

#[test]
fn the_paper_scenario_has_the_papers_runs() {
    let s = Scenario::paper();
    let cases = s.cases();
    assert_eq!(
        cases.len(),
        6 + 7,
        "Δ0…Δ5 at u = 0, and Δ4 at the seven other masses"
    );
    assert_eq!(s.controller_kinds().unwrap().len(), 3);
    assert_eq!(
        s.model,
        quadleg_study::Config::default(),
        "the shipped file overrides nothing"
    );
}

#[test]
fn study_smoke_test_writes_every_file() {
    let dir = temp_dir("smoke");
    let scenario = dir.join("small.toml");
    fs::write(&scenario, SMALL).unwrap();
    let out = dir.join("results");
    let o = study(&out, &scenario);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let runs = summary["runs"].as_array().unwrap();
    assert_eq!(
        runs.len(),
        3 * 4,
        "(2 deviations + 2 more masses) × 3 controllers"
    );
    for run in runs {
        for key in ["rmse", "overshoot", "peak_torque", "deviation_mm"] {
            assert_eq!(run[key].as_array().unwrap().len(), 3, "{key}");
        }
        assert!(run["rmse_norm"].as_f64().unwrap() > 0.0);
        assert!(run["energy"].as_f64().unwrap() > 0.0);
        assert!(["SMC", "TJ", "ATJ"].contains(&run["controller"].as_str().unwrap()));
        let csv = fs::read_to_string(out.join(run["csv"].as_str().unwrap())).unwrap();
        assert_eq!(csv.lines().count(), 1 + 1001, "header and t = 0 … 1 s");
        assert!(csv.starts_with("t,q1,q2,q3,"));
    }
    let claims = summary["claims"].as_array().unwrap();
    assert_eq!(
        claims
            .iter()
            .map(|c| c["id"].as_u64().unwrap())
            .collect::<Vec<_>>(),
        [1, 2, 3, 4, 5]
    );
    for c in claims {
        assert!(c["holds"].is_boolean(), "claim {} evaluated", c["id"]);
        assert!(c["evidence"].is_object() && c["text"].is_string());
    }
    let report = fs::read_to_string(out.join("report.md")).unwrap();
    for stem in [
        "fig6a_path_xz",
        "fig6b_time_histories",
        "fig7_rmse_energy",
        "fig8_rmse_vs_deviation",
        "fig9_rmse_vs_mass",
        "torques",
        "atj_gains",
        "leg_nominal",
    ] {
        assert!(
            report.contains(&format!("figures/{stem}.png")),
            "{stem} embedded"
        );
        for ext in ["svg", "png"] {
            let len = fs::metadata(out.join(format!("figures/{stem}.{ext}")))
                .unwrap()
                .len();
            assert!(len > 1000, "{stem}.{ext} has {len} bytes");
        }
    }
    assert!(report.contains("**holds**") || report.contains("**does not hold**"));
    // The PNG really is a PNG.
    assert_eq!(
        &fs::read(out.join("figures/fig7_rmse_energy.png")).unwrap()[..4],
        b"\x89PNG"
    );

    // Running again replaces the earlier study and leaves no staging directory.
    let o = study(&out, &scenario);
    assert!(o.status.success());
    let leftovers: Vec<_> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n.to_string_lossy().starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn study_results_agree_with_a_single_run() {
    let scenario = Scenario::from_toml(SMALL, "small").unwrap();
    let study = run_study(&scenario, false).unwrap();
    let case = scenario.cases()[1];
    let single =
        quadleg_study::study::run_case(&scenario, quadleg_study::ControllerKind::ATJ, &case, false)
            .unwrap();
    let same = study
        .runs
        .iter()
        .find(|r| {
            r.record.controller == quadleg_study::ControllerKind::ATJ
                && r.record.deviation_mm == case.deviation_mm
                && r.record.mass_uncertainty == 0.0
        })
        .unwrap();
    assert_eq!(
        same.record, single.record,
        "parallel and serial runs agree bit for bit"
    );
    // summary.json and report.md, 12 CSVs, and 8 figures as SVG and PNG.
    assert_eq!(output::expected_files(&study).len(), 2 + 12 + 16);
}

/// Runs the CLI on a scenario text and returns its stderr, checking it failed cleanly.
fn fails_with(name: &str, scenario: &str) -> String {
    let dir = temp_dir(name);
    let file = dir.join("bad.toml");
    fs::write(&file, scenario).unwrap();
    let out = dir.join("results");
    let o = study(&out, &file);
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!o.status.success(), "{name} must fail");
    assert!(stderr.starts_with("quadleg: error: "), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!out.exists(), "{name} left output behind");
    let entries: Vec<_> = fs::read_dir(&dir).unwrap().collect();
    assert_eq!(entries.len(), 1, "only the scenario file remains");
    fs::remove_dir_all(&dir).unwrap();
    stderr
}

fn with_model(extra: &str) -> String {
    format!("{SMALL}{extra}")
}

#[test]
fn bad_scenarios_fail_with_a_clear_error_and_no_output() {
    let e = fails_with("unreachable", &with_model("step_length = 2.5\n"));
    assert!(
        e.contains("desired path at t =") && e.contains("out of the leg's reach"),
        "{e}"
    );

    let e = fails_with(
        "unreachable-start",
        &SMALL.replace("[20.0, 4.0, -12.0]]", "[2000.0, 4.0, -12.0]]"),
    );
    assert!(
        e.contains("initial foot position") && e.contains("out of the leg's reach"),
        "{e}"
    );

    let e = fails_with(
        "period",
        &with_model("[model]\ncontrol_period = 0.0\n")
            .replace("[model.path]\nduration = 1.0\n", ""),
    );
    assert!(
        e.contains("`model.control_period` = 0") && e.contains("must lie in [1e-5, 1]"),
        "{e}"
    );

    let e = fails_with(
        "negative-period",
        &format!("{SMALL}[model.tj]\nkp = [700.0, -1.0, 700.0]\n"),
    );
    assert!(
        e.contains("`model.tj.kp[2]` = -1") && e.contains("must lie in [0, ∞)"),
        "{e}"
    );

    let e = fails_with("substeps", &format!("{SMALL}[model.plant]\nsubsteps = 0\n"));
    assert!(
        e.contains("`model.plant.substeps` = 0") && e.contains("must lie in [1, 100]"),
        "{e}"
    );

    for bad in ["2", "-1"] {
        let e = fails_with(
            &format!("io-delay{bad}"),
            &SMALL.replace(
                "[model.path]",
                &format!("[model]\nio_delay = {bad}\n[model.path]"),
            ),
        );
        assert!(
            e.contains("`model.io_delay`")
                && e.contains(&format!("io_delay` = {bad}"))
                && e.contains("must lie in [0, 1]"),
            "{e}"
        );
    }

    let e = fails_with("nan", &format!("{SMALL}[model.atj]\nzeta = nan\n"));
    assert!(e.contains("atj.zeta") && e.contains("finite"), "{e}");

    let e = fails_with("nan-sweep", &SMALL.replace("0.25]", "nan]"));
    assert!(e.contains("mass_sweep") && e.contains("NaN"), "{e}");

    let e = fails_with(
        "unknown-key",
        &format!("{SMALL}[model.smc]\nlamda = [1.0, 1.0, 1.0]\n"),
    );
    assert!(
        e.contains("unknown field `lamda`") && e.contains("bad.toml"),
        "{e}"
    );

    let e = fails_with("unknown-top-key", &format!("speed = 3\n{SMALL}"));
    assert!(e.contains("unknown field `speed`"), "{e}");

    let e = fails_with("unknown-controller", &SMALL.replace("\"ATJ\"]", "\"PID\"]"));
    assert!(e.contains("unknown controller `PID`"), "{e}");

    let e = fails_with("garbled", "controllers = [\"SMC\"\n");
    assert!(e.contains("bad.toml"), "{e}");
}

#[test]
fn a_missing_scenario_file_is_named() {
    let o = quadleg(&[
        "study",
        "--scenario",
        "/nonexistent/scenario.toml",
        "--out",
        "/nonexistent/out",
    ]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("cannot read the scenario /nonexistent/scenario.toml"),
        "{e}"
    );
}

/// A user's file beside the study is kept; one in the way of the study's own
/// entries makes the study refuse before any run, naming it.
#[test]
fn a_users_files_are_kept_or_the_study_refuses() {
    let dir = temp_dir("foreign");
    let keep = dir.join("precious.txt");
    fs::write(&keep, "mine").unwrap();
    let scenario = dir.join("small.toml");
    fs::write(&scenario, SMALL).unwrap();
    let o = study(&dir, &scenario);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(fs::read_to_string(&keep).unwrap(), "mine");
    assert!(dir.join("summary.json").is_file());

    let other = temp_dir("foreign-report");
    fs::write(other.join("report.md"), "my notes").unwrap();
    let o = study(&other, &scenario);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("already holds `report.md`") && e.contains("Nothing was run"),
        "{e}"
    );
    assert_eq!(
        fs::read_to_string(other.join("report.md")).unwrap(),
        "my notes"
    );
    assert_eq!(
        fs::read_dir(&other).unwrap().count(),
        1,
        "nothing was created"
    );
    fs::remove_dir_all(&dir).unwrap();
    fs::remove_dir_all(&other).unwrap();
}

#[test]
fn defaults_prints_a_scenario_that_parses_back() {
    let o = quadleg(&["defaults"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    let back = Scenario::from_toml(&text, "defaults").unwrap();
    assert_eq!(back, Scenario::paper());
    // Only keys a scenario may set: the sweeps own the deviation and the mass.
    assert!(!text.contains("initial_deviation"), "{text}");
    assert!(!text.contains("mass_uncertainty"), "{text}");
    assert!(text.contains("omega_n = 100.0") && text.contains("boundary_layer = 0.05"));
}

/// Every omitted key keeps its default, at every level; unknown keys stay errors.
#[test]
fn partial_scenarios_keep_every_default() {
    use quadleg_study::study::scenario::Scenario;
    assert_eq!(
        Scenario::paper(),
        Scenario::default(),
        "scenarios/paper.toml is the default"
    );
    let only_model = Scenario::from_toml("[model]\ncontrol_period = 0.001\n", "t").unwrap();
    assert_eq!(only_model, Scenario::default());
    let s = Scenario::from_toml("[model.smc]\nboundary_layer = 0.1\n", "t").unwrap();
    assert_eq!(s.model.smc.boundary_layer, 0.1);
    assert_eq!(s.model.smc.lambda, Scenario::default().model.smc.lambda);
    assert_eq!(s.controllers.len(), 3);
    let s = Scenario::from_toml("[[model.leg.links]]\nmass = 0.2\n", "t").unwrap();
    let table_i = quadleg_leg::Leg::default().links;
    assert_eq!(s.model.leg.links[0].mass, 0.2);
    assert_eq!(s.model.leg.links[0].length, table_i[0].length);
    assert_eq!(s.model.leg.links[1..], table_i[1..]);
    let s = Scenario::from_toml("mass_sweep = [0.0]\n", "t").unwrap();
    assert_eq!(s.mass_sweep, vec![0.0]);
    assert_eq!(s.deviation_sweep_mm, Scenario::default().deviation_sweep_mm);
    for bad in [
        "[[model.leg.links]]\nmas = 0.2\n",
        "[model.smc]\nphi = 1.0\n",
        "speed = 1\n",
    ] {
        let e = Scenario::from_toml(bad, "t").unwrap_err().to_string();
        assert!(e.contains("unknown field"), "{bad}: {e}");
    }
}

/// The CSV series read back give the run's samples bit for bit: shortest
/// round-trip digits lose nothing, and the last row has no torque.
#[test]
fn csv_series_round_trip_exactly() {
    let scenario = Scenario::from_toml(SMALL, "small").unwrap();
    let study = run_study(&scenario, false).unwrap();
    let dir = temp_dir("csv-round-trip");
    let out = dir.join("results");
    output::write(&study, &out).unwrap();
    for run in &study.runs {
        let text = fs::read_to_string(out.join(&run.record.csv)).unwrap();
        let rows: Vec<&str> = text.lines().skip(1).collect();
        assert_eq!(rows.len(), run.samples.len());
        for (k, (row, s)) in rows.iter().zip(&run.samples).enumerate() {
            let cells: Vec<&str> = row.split(',').collect();
            assert_eq!(cells.len(), 25, "row {k}");
            let mut want = vec![s.t];
            for v in [s.q, s.qd, s.p, s.p_d, s.e, s.tau, s.kp, s.kd] {
                want.extend([v.x, v.y, v.z]);
            }
            let last = k + 1 == run.samples.len();
            for (i, (cell, w)) in cells.iter().zip(&want).enumerate() {
                if last && i >= 16 {
                    assert_eq!(*cell, "", "no torque at t_f");
                } else {
                    assert_eq!(
                        cell.parse::<f64>().unwrap().to_bits(),
                        w.to_bits(),
                        "row {k} col {i}"
                    );
                }
            }
        }
    }
    fs::remove_dir_all(&dir).unwrap();
}

/// [`SMALL`] in half the time (t_a = 0.2 s, t_f = 0.5 s): still every run the
/// five claims need.
fn tiny() -> String {
    SMALL.replace("duration = 1.0", "duration = 0.5\naccel_time = 0.2")
}

/// The report's one extra table: the five claims on the same cases with one period
/// of I/O delay, from runs that really had it; the study's own runs are unchanged.
#[test]
fn the_report_has_the_claims_with_one_period_of_delay() {
    use quadleg_study::ControllerKind::{ATJ, SMC, TJ};
    let scenario = Scenario::from_toml(&tiny(), "tiny").unwrap();
    assert_eq!(scenario.model.io_delay, 0);
    let study = run_study(&scenario, false).unwrap();
    let d = &study.delayed;
    assert!(d.extra_runs && d.io_delay == 1);
    assert_eq!(d.results.runs.len(), study.results.runs.len());
    assert_eq!(d.claims.len(), 5);
    assert!(d.claims.iter().all(|c| c.holds.is_some()), "{:?}", d.claims);
    let mut delayed_scenario = scenario.clone();
    delayed_scenario.model.io_delay = 1;
    // The nominal runs, run alone with and without the delay, are the study's.
    let case = scenario.cases()[1];
    assert_eq!(case.deviation_mm, scenario.nominal_deviation_mm);
    for kind in [SMC, TJ, ATJ] {
        let own = quadleg_study::study::run_case(&scenario, kind, &case, false).unwrap();
        let delayed =
            quadleg_study::study::run_case(&delayed_scenario, kind, &case, false).unwrap();
        assert_eq!(study.results.nominal(kind), Some(&own.record), "{kind}");
        assert_eq!(
            d.results.nominal(kind),
            Some(&delayed.record),
            "{kind} delayed"
        );
        assert_ne!(own.record.energy, delayed.record.energy, "{kind}");
    }
    // The series are the study's own runs only.
    assert_eq!(study.runs.len(), 12);
    assert!(study.runs.iter().all(|r| !r.samples.is_empty()));

    let report = output::report(&study);
    let at = report
        .find("## The claims with 1 period of I/O delay")
        .expect("the delay section");
    assert!(
        at < report.find("## Nominal run").unwrap(),
        "after the claims"
    );
    let table: Vec<&str> = report[at..]
        .lines()
        .skip_while(|l| !l.starts_with("| # |"))
        .take_while(|l| l.starts_with('|'))
        .collect();
    assert_eq!(
        table[0],
        "| # | claim | verdict, io_delay = 0 | verdict, io_delay = 1 | the numbers with io_delay = 1 |"
    );
    assert_eq!(table.len(), 2 + 5, "head, rule and the five claims");
    for (row, (own, delayed)) in table[2..].iter().zip(study.claims.iter().zip(&d.claims)) {
        let cells: Vec<&str> = row.split(" | ").collect();
        assert_eq!(cells[0], format!("| {}", own.id));
        let word = |c: &quadleg_study::study::claims::Claim| match c.holds {
            Some(true) => "**holds**",
            _ => "**does not hold**",
        };
        assert_eq!((cells[2], cells[3]), (word(own), word(delayed)), "{row}");
        assert!(cells[4].chars().any(|c| c.is_ascii_digit()), "{row}");
    }
    // The delayed TJ nominal energy is in the table as measured.
    let tj = d.results.nominal(TJ).unwrap();
    assert!(
        table[3].contains(&format!("{:.4}", tj.energy)),
        "{}",
        table[3]
    );
}

/// A scenario may set `io_delay = 1`: the study runs it, and its delay table is its
/// own runs, equal to the delayed runs of the same scenario without it.
#[test]
fn a_scenario_with_one_period_of_delay_runs() {
    let dir = temp_dir("io-delay");
    let text = tiny().replace("[model.path]", "[model]\nio_delay = 1\n[model.path]");
    let scenario = dir.join("delayed.toml");
    fs::write(&scenario, &text).unwrap();
    let out = dir.join("results");
    let o = study(&out, &scenario);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["scenario"]["model"]["io_delay"], 1);
    assert_eq!(summary["claims_with_io_delay"]["extra_runs"], false);
    assert_eq!(summary["claims_with_io_delay"]["claims"], summary["claims"]);
    let report = fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("these are the study's own runs"),
        "{report}"
    );

    // The same numbers as the delayed runs of the scenario without the delay.
    let undelayed = run_study(&Scenario::from_toml(&tiny(), "tiny").unwrap(), false).unwrap();
    let runs: Vec<serde_json::Value> = serde_json::from_value(summary["runs"].clone()).unwrap();
    let energies: Vec<f64> = runs.iter().map(|r| r["energy"].as_f64().unwrap()).collect();
    let want: Vec<f64> = undelayed
        .delayed
        .results
        .runs
        .iter()
        .map(|r| r.energy)
        .collect();
    assert_eq!(energies, want, "the CLI ran the delayed model");
    fs::remove_dir_all(&dir).unwrap();
}

/// The sweeps set the deviation and the mass of every run: a scenario that sets
/// them under `[model]` would be ignored, so it is refused, naming the key.
#[test]
fn keys_the_sweeps_own_are_refused() {
    for (extra, key, instead) in [
        (
            "[model]\ninitial_deviation = [5.0, 0.0, 0.0]\n",
            "model.initial_deviation",
            "`nominal_deviation_mm` and `deviation_sweep_mm`",
        ),
        (
            "[model.plant]\nmass_uncertainty = 0.3\n",
            "model.plant.mass_uncertainty",
            "`mass_sweep`",
        ),
    ] {
        let text = format!("mass_sweep = [0.0]\n{extra}");
        let e = Scenario::from_toml(&text, "s.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with(&format!(
                "s.toml: `{key}` is set for each run by the study's sweeps"
            )) && e.ends_with(&format!("set {instead} instead")),
            "{e}"
        );
    }
    // The plant's other key still takes effect.
    let s = Scenario::from_toml("[model.plant]\nsubsteps = 20\n", "s.toml").unwrap();
    assert_eq!(s.model.plant.substeps, 20);
}
