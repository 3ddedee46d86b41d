//! Each claim rule on inputs that make it true and inputs that make it false.

use quadleg_study::ControllerKind::{self, ATJ, SMC, TJ};
use quadleg_study::study::claims::{claim1, claim2, claim3, claim4, claim5};
use quadleg_study::study::results::{RunRecord, StudyResults};

const NOMINAL: [f64; 3] = [20.0, 4.0, -12.0];
const DEVIATIONS: [[f64; 3]; 3] = [[0.0, 0.0, 0.0], [10.0, 2.0, -6.0], [20.0, 4.0, -12.0]];
const MASSES: [f64; 5] = [0.0, 0.10, 0.20, 0.25, 0.50];

fn record(controller: ControllerKind, deviation_mm: [f64; 3], u: f64) -> RunRecord {
    RunRecord {
        controller,
        deviation_mm,
        mass_uncertainty: u,
        rmse: [0.0; 3],
        rmse_norm: 1.0,
        energy: 1.0,
        overshoot: [0.0; 3],
        peak_torque: [0.0; 3],
        max_error_after_settle: [0.0; 3],
        csv: String::new(),
    }
}

/// A study with every run present and neutral numbers, to be edited per case.
fn study() -> StudyResults {
    let mut runs = Vec::new();
    for k in [SMC, TJ, ATJ] {
        for d in DEVIATIONS {
            runs.push(record(k, d, 0.0));
        }
        for u in MASSES.into_iter().filter(|u| *u > 0.0) {
            runs.push(record(k, NOMINAL, u));
        }
    }
    StudyResults {
        controllers: vec![SMC, TJ, ATJ],
        nominal_deviation_mm: NOMINAL,
        deviation_sweep_mm: DEVIATIONS.to_vec(),
        mass_sweep: MASSES.to_vec(),
        runs,
    }
}

fn edit(
    s: &mut StudyResults,
    k: ControllerKind,
    d: [f64; 3],
    u: f64,
    f: impl FnOnce(&mut RunRecord),
) {
    let run = s
        .runs
        .iter_mut()
        .find(|r| r.controller == k && r.deviation_mm == d && r.mass_uncertainty == u)
        .expect("the run exists");
    f(run);
}

#[test]
fn claim1_compares_overshoot_norms() {
    let mut s = study();
    edit(&mut s, TJ, NOMINAL, 0.0, |r| r.overshoot = [3.0, 0.0, 4.0]); // norm 5
    edit(&mut s, ATJ, NOMINAL, 0.0, |r| r.overshoot = [0.0, 4.9, 0.0]);
    assert_eq!(claim1(&s).holds, Some(true));
    edit(&mut s, ATJ, NOMINAL, 0.0, |r| r.overshoot = [1.0, 4.9, 1.0]); // norm > 5
    let c = claim1(&s);
    assert_eq!(c.holds, Some(false));
    assert_eq!(c.evidence["overshoot_norm_m"]["TJ"], 5.0);
}

#[test]
fn claim2_needs_both_lowest_rmse_and_lowest_energy() {
    let mut s = study();
    edit(&mut s, SMC, NOMINAL, 0.0, |r| {
        (r.rmse_norm, r.energy) = (0.5, 0.5)
    });
    assert_eq!(claim2(&s).holds, Some(true));
    edit(&mut s, ATJ, NOMINAL, 0.0, |r| r.energy = 0.4);
    let c = claim2(&s);
    assert_eq!(c.holds, Some(false));
    assert_eq!(c.evidence["smc_lowest_rmse"], true);
    assert_eq!(c.evidence["smc_lowest_energy"], false);
    edit(&mut s, ATJ, NOMINAL, 0.0, |r| {
        (r.energy, r.rmse_norm) = (1.0, 0.49)
    });
    assert_eq!(claim2(&s).holds, Some(false));
}

#[test]
fn claim3_is_a_quarter_band_on_rmse_and_lower_energy() {
    let mut s = study();
    edit(&mut s, ATJ, NOMINAL, 0.0, |r| {
        (r.rmse_norm, r.energy) = (1.25, 0.9)
    });
    assert_eq!(
        claim3(&s).holds,
        Some(true),
        "exactly on the band edge counts as close"
    );
    edit(&mut s, ATJ, NOMINAL, 0.0, |r| r.rmse_norm = 1.2501);
    assert_eq!(claim3(&s).holds, Some(false));
    edit(&mut s, ATJ, NOMINAL, 0.0, |r| {
        (r.rmse_norm, r.energy) = (0.8, 1.0)
    });
    assert_eq!(claim3(&s).holds, Some(false), "equal energy is not lower");
}

#[test]
fn claim4_compares_spreads_over_the_deviation_sweep() {
    let mut s = study();
    edit(&mut s, SMC, DEVIATIONS[2], 0.0, |r| r.rmse_norm = 3.0); // SMC spread 2
    edit(&mut s, TJ, DEVIATIONS[0], 0.0, |r| r.rmse_norm = 2.5); // TJ spread 1.5
    edit(&mut s, ATJ, DEVIATIONS[1], 0.0, |r| r.rmse_norm = 0.1); // ATJ spread 0.9
    let c = claim4(&s);
    assert_eq!(c.holds, Some(true));
    assert_eq!(c.evidence["rmse_norm_spread_m"]["SMC"], 2.0);
    edit(&mut s, ATJ, DEVIATIONS[1], 0.0, |r| r.rmse_norm = 3.5); // ATJ spread 2.5
    assert_eq!(claim4(&s).holds, Some(false));
}

#[test]
fn claim5_checks_every_part_of_the_mass_rule() {
    let degrade = |s: &mut StudyResults| edit(s, SMC, NOMINAL, 0.20, |r| r.rmse_norm = 2.5);
    let mut s = study();
    degrade(&mut s);
    assert_eq!(claim5(&s).holds, Some(true));
    // Degrading only at 25 % also satisfies "at 20 % or 25 %".
    let mut s = study();
    edit(&mut s, SMC, NOMINAL, 0.25, |r| r.rmse_norm = 2.01);
    assert_eq!(claim5(&s).holds, Some(true));
    // SMC that never degrades.
    assert_eq!(claim5(&study()).holds, Some(false));
    // SMC already bad below 20 %.
    let mut s = study();
    degrade(&mut s);
    edit(&mut s, SMC, NOMINAL, 0.10, |r| r.rmse_norm = 2.0);
    assert_eq!(claim5(&s).holds, Some(false), "2× is not under 2×");
    // TJ failing at 25 %, or ATJ at 20 %.
    let mut s = study();
    degrade(&mut s);
    edit(&mut s, TJ, NOMINAL, 0.25, |r| r.rmse_norm = 2.2);
    assert_eq!(claim5(&s).holds, Some(false));
    let mut s = study();
    degrade(&mut s);
    edit(&mut s, ATJ, NOMINAL, 0.20, |r| r.rmse_norm = 2.2);
    assert_eq!(claim5(&s).holds, Some(false));
    // Beyond 25 % TJ may do anything.
    let mut s = study();
    degrade(&mut s);
    edit(&mut s, TJ, NOMINAL, 0.50, |r| r.rmse_norm = 9.0);
    assert_eq!(claim5(&s).holds, Some(true));
}

#[test]
fn claims_without_their_runs_are_not_evaluated() {
    let mut s = study();
    s.runs.retain(|r| r.controller != SMC);
    for c in [claim1(&s), claim2(&s), claim3(&s), claim4(&s), claim5(&s)] {
        let needs_smc = matches!(c.id, 2 | 4 | 5);
        if needs_smc {
            assert_eq!(c.holds, None, "claim {}", c.id);
            assert!(c.evidence["not_evaluated"].is_string());
        } else {
            assert!(c.holds.is_some(), "claim {}", c.id);
        }
    }
}
