//! The paper's five claims as rules over measured numbers (docs/model.md §7).
//!
//! Each rule reads a [`StudyResults`] and returns its verdict with the numbers it used.
//! Nothing here knows the expected outcome; the tests feed each rule inputs that make
//! it true and inputs that make it false.

use serde::Serialize;
use serde_json::{Value, json};

use super::results::{RunRecord, StudyResults};
use crate::control::ControllerKind::{self, ATJ, SMC, TJ};

/// One claim's verdict: `holds` is `None` when the study lacks the runs it needs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Claim {
    pub id: u8,
    pub holds: Option<bool>,
    pub text: &'static str,
    pub rule: &'static str,
    pub evidence: Value,
}

pub const TEXTS: [(&str, &str); 5] = [
    (
        "ATJ reduces overshoot compared with TJ.",
        "‖overshoot_ATJ‖ < ‖overshoot_TJ‖ in the nominal run",
    ),
    (
        "SMC has a lower RMSE and a lower control energy than TJ and ATJ.",
        "RMSE_SMC < RMSE_TJ, RMSE_ATJ and E_SMC < E_TJ, E_ATJ (norms, nominal run)",
    ),
    (
        "ATJ's RMSE is close to TJ's and its energy is lower.",
        "|RMSE_ATJ − RMSE_TJ| ≤ 0.25·RMSE_TJ and E_ATJ < E_TJ (norms, nominal run)",
    ),
    (
        "TJ and ATJ are less sensitive to the initial deviation than SMC.",
        "spread (max − min) of RMSE norm over Δ0…Δ5: TJ's and ATJ's each below SMC's",
    ),
    (
        "SMC performs well below 20 % mass uncertainty and degrades from 20 % on, while TJ and ATJ hold up through 25 %.",
        "SMC: RMSE < 2× nominal for all u < 20 % and > 2× at u = 20 % or 25 %; TJ, ATJ: < 2× nominal for all u ≤ 25 %",
    ),
];

fn claim(id: u8, verdict: Option<(bool, Value)>, missing: &str) -> Claim {
    let (text, rule) = TEXTS[usize::from(id) - 1];
    let (holds, evidence) = match verdict {
        Some((holds, evidence)) => (Some(holds), evidence),
        None => (None, json!({ "not_evaluated": missing })),
    };
    Claim {
        id,
        holds,
        text,
        rule,
        evidence,
    }
}

fn nominal3(r: &StudyResults) -> Option<[&RunRecord; 3]> {
    Some([r.nominal(SMC)?, r.nominal(TJ)?, r.nominal(ATJ)?])
}

fn nominal_tj_atj(r: &StudyResults) -> Option<[&RunRecord; 2]> {
    Some([r.nominal(TJ)?, r.nominal(ATJ)?])
}

const NEEDS_NOMINAL: &str = "the nominal runs of SMC, TJ and ATJ";
const NEEDS_TJ_ATJ: &str = "the nominal runs of TJ and ATJ";

pub fn claim1(r: &StudyResults) -> Claim {
    let v = nominal_tj_atj(r).map(|[tj, atj]| {
        let (o_tj, o_atj) = (tj.overshoot_norm(), atj.overshoot_norm());
        (
            o_atj < o_tj,
            json!({
                "overshoot_norm_m": { "TJ": o_tj, "ATJ": o_atj },
                "overshoot_m": { "TJ": tj.overshoot, "ATJ": atj.overshoot },
            }),
        )
    });
    claim(1, v, NEEDS_TJ_ATJ)
}

pub fn claim2(r: &StudyResults) -> Claim {
    let v = nominal3(r).map(|[smc, tj, atj]| {
        let lower_rmse = smc.rmse_norm < tj.rmse_norm && smc.rmse_norm < atj.rmse_norm;
        let lower_energy = smc.energy < tj.energy && smc.energy < atj.energy;
        (
            lower_rmse && lower_energy,
            json!({
                "rmse_norm_m": { "SMC": smc.rmse_norm, "TJ": tj.rmse_norm, "ATJ": atj.rmse_norm },
                "energy_J": { "SMC": smc.energy, "TJ": tj.energy, "ATJ": atj.energy },
                "smc_lowest_rmse": lower_rmse,
                "smc_lowest_energy": lower_energy,
            }),
        )
    });
    claim(2, v, NEEDS_NOMINAL)
}

pub fn claim3(r: &StudyResults) -> Claim {
    let v = nominal_tj_atj(r).map(|[tj, atj]| {
        let gap = (atj.rmse_norm - tj.rmse_norm).abs();
        let close = gap <= 0.25 * tj.rmse_norm;
        let cheaper = atj.energy < tj.energy;
        (
            close && cheaper,
            json!({
                "rmse_norm_m": { "TJ": tj.rmse_norm, "ATJ": atj.rmse_norm },
                "rmse_gap_m": gap,
                "rmse_gap_relative": gap / tj.rmse_norm,
                "energy_J": { "TJ": tj.energy, "ATJ": atj.energy },
                "rmse_close": close,
                "atj_lower_energy": cheaper,
            }),
        )
    });
    claim(3, v, NEEDS_TJ_ATJ)
}

fn spread(runs: &[&RunRecord]) -> f64 {
    let (lo, hi) = runs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| {
            (lo.min(r.rmse_norm), hi.max(r.rmse_norm))
        });
    hi - lo
}

pub fn claim4(r: &StudyResults) -> Claim {
    let series = |k: ControllerKind| r.deviation_series(k).filter(|s| s.len() >= 2);
    let v = (|| {
        let (smc, tj, atj) = (series(SMC)?, series(TJ)?, series(ATJ)?);
        let (s_smc, s_tj, s_atj) = (spread(&smc), spread(&tj), spread(&atj));
        let norms = |s: &[&RunRecord]| s.iter().map(|r| r.rmse_norm).collect::<Vec<_>>();
        Some((
            s_tj < s_smc && s_atj < s_smc,
            json!({
                "rmse_norm_spread_m": { "SMC": s_smc, "TJ": s_tj, "ATJ": s_atj },
                "deviations_mm": r.deviation_sweep_mm,
                "rmse_norm_m": { "SMC": norms(&smc), "TJ": norms(&tj), "ATJ": norms(&atj) },
            }),
        ))
    })();
    claim(
        4,
        v,
        "the deviation sweep (two or more deviations) of SMC, TJ and ATJ",
    )
}

/// The ratio RMSE(u)/RMSE(0) at every swept u, for one controller.
fn ratios(r: &StudyResults, k: ControllerKind) -> Option<Vec<(f64, f64)>> {
    let nominal = r.nominal(k)?.rmse_norm;
    let series = r.mass_series(k)?;
    Some(
        series
            .iter()
            .map(|run| (run.mass_uncertainty, run.rmse_norm / nominal))
            .collect(),
    )
}

pub fn claim5(r: &StudyResults) -> Claim {
    const LIMIT: f64 = 2.0;
    let near = |u: f64, x: f64| (u - x).abs() < 1e-9;
    let v = (|| {
        let (smc, tj, atj) = (ratios(r, SMC)?, ratios(r, TJ)?, ratios(r, ATJ)?);
        // The rule needs u = 20 % or 25 %, and at least one u < 20 % beyond the nominal.
        let has = |x: f64| smc.iter().any(|(u, _)| near(*u, x));
        if !(has(0.20) || has(0.25)) || !smc.iter().any(|(u, _)| *u > 0.0 && *u < 0.20 - 1e-9) {
            return None;
        }
        let smc_good_below = smc
            .iter()
            .filter(|(u, _)| *u < 0.20 - 1e-9)
            .all(|(_, q)| *q < LIMIT);
        let smc_degrades = smc
            .iter()
            .any(|(u, q)| (near(*u, 0.20) || near(*u, 0.25)) && *q > LIMIT);
        let holds_up = |s: &[(f64, f64)]| {
            s.iter()
                .filter(|(u, _)| *u <= 0.25 + 1e-9)
                .all(|(_, q)| *q < LIMIT)
        };
        let (tj_ok, atj_ok) = (holds_up(&tj), holds_up(&atj));
        let table = |s: &[(f64, f64)]| {
            s.iter()
                .map(|(u, q)| json!({ "u": u, "rmse_ratio": q }))
                .collect::<Vec<_>>()
        };
        Some((
            smc_good_below && smc_degrades && tj_ok && atj_ok,
            json!({
                "limit_ratio": LIMIT,
                "smc_below_limit_for_u_under_20pct": smc_good_below,
                "smc_above_limit_at_20_or_25pct": smc_degrades,
                "tj_below_limit_through_25pct": tj_ok,
                "atj_below_limit_through_25pct": atj_ok,
                "rmse_ratio_to_nominal": { "SMC": table(&smc), "TJ": table(&tj), "ATJ": table(&atj) },
            }),
        ))
    })();
    claim(
        5,
        v,
        "the mass sweep of SMC, TJ and ATJ with u = 0, some u < 20 %, and u = 20 % or 25 %",
    )
}

/// All five, in order.
pub fn evaluate(r: &StudyResults) -> Vec<Claim> {
    vec![claim1(r), claim2(r), claim3(r), claim4(r), claim5(r)]
}
