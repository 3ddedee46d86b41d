//! The study's figures (the paper's Figs. 6–9, torques, ATJ's gains and a drawing of
//! the leg), each described as panels ([`plot`]) and drawn as SVG and PNG.

mod layout;
mod plot;

pub use layout::{Layout, PanelLayout, Rect};
pub use plot::{ColorScale, Figure, Panel, Plot, Series, Style, YAxis, tick};

use plotters::style::RGBColor;

use quadleg_leg::Leg;
use quadleg_leg::kinematics::{Trig, arm_point};

use super::results::Run;
use super::runner::Study;
use crate::control::ControllerKind;

const DESIRED: RGBColor = RGBColor(40, 40, 40);

/// The colour each controller has in every figure.
pub fn color(kind: ControllerKind) -> RGBColor {
    match kind {
        ControllerKind::SMC => RGBColor(31, 119, 180),
        ControllerKind::TJ => RGBColor(214, 39, 40),
        ControllerKind::ATJ => RGBColor(44, 160, 44),
    }
}

const AXIS_COLORS: [RGBColor; 3] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
];

const AXES: [&str; 3] = ["x", "y", "z"];

fn nominal_runs(study: &Study) -> Vec<&Run> {
    study
        .results
        .controllers
        .iter()
        .filter_map(|&k| {
            study.runs.iter().find(|r| {
                r.record.controller == k
                    && study
                        .results
                        .nominal(k)
                        .is_some_and(|n| n.csv == r.record.csv)
            })
        })
        .collect()
}

fn time_series(run: &Run, f: impl Fn(&crate::sim::Sample) -> f64) -> Vec<(f64, f64)> {
    run.samples.iter().map(|s| (s.t, f(s))).collect()
}

/// Every figure of the report, in report order.
pub fn all(study: &Study) -> Vec<Figure> {
    let nominal = nominal_runs(study);
    let mut figures = Vec::new();
    if let Some(first) = nominal.first() {
        figures.push(path_figure(&nominal, first));
        if let Some(run) = leg_run(study) {
            figures.push(leg_figure(run, &study.scenario.model.leg));
        }
        figures.push(history_figure(&nominal, first));
        figures.push(torque_figure(&nominal));
        if let Some(atj) = nominal
            .iter()
            .find(|r| r.record.controller == ControllerKind::ATJ)
        {
            figures.push(gains_figure(atj));
        }
    }
    if !nominal.is_empty() {
        figures.push(bars_figure(&nominal));
    }
    if study.results.deviation_sweep_mm.len() > 1 {
        figures.push(sweep_figure(study, Sweep::Deviation));
    }
    if study.results.mass_sweep.len() > 1 {
        figures.push(sweep_figure(study, Sweep::Mass));
    }
    figures
}

fn path_figure(nominal: &[&Run], first: &Run) -> Figure {
    let mut series = vec![Series {
        name: "desired".into(),
        color: DESIRED,
        points: first.samples.iter().map(|s| (s.p_d.z, s.p_d.x)).collect(),
        style: Style::Dashed,
    }];
    series.extend(nominal.iter().map(|r| Series {
        name: r.record.controller.to_string(),
        color: color(r.record.controller),
        points: r.samples.iter().map(|s| (s.p.z, s.p.x)).collect(),
        style: Style::Line,
    }));
    Figure::new(
        "fig6a_path_xz",
        1,
        1,
        vec![Panel::new(
            "Foot path in the x–z plane (nominal run)",
            "z, fore-aft (m)",
            "x, up (m)",
            Plot::Lines(series),
        )],
    )
}

/// The run the leg's drawing shows: ATJ's nominal run, or the first controller's.
pub fn leg_run(study: &Study) -> Option<&Run> {
    let nominal = nominal_runs(study);
    nominal
        .iter()
        .find(|r| r.record.controller == ControllerKind::ATJ)
        .or(nominal.first())
        .copied()
}

/// How many instants the leg's drawing shows, evenly spaced from t = 0 to t_f.
pub const LEG_INSTANTS: usize = 8;

/// Which of a run's `samples` the leg is drawn at: [`LEG_INSTANTS`] of them, evenly
/// spaced, the first and the last included.
pub fn leg_instants(samples: usize) -> Vec<usize> {
    let last = samples.saturating_sub(1);
    (0..LEG_INSTANTS)
        .map(|i| (i * last + (LEG_INSTANTS - 1) / 2) / (LEG_INSTANTS - 1))
        .collect()
}

/// The hip, joint 2, the knee and the foot in {0} at q: the leg as three sticks.
pub fn leg_points(leg: &Leg, q: &nalgebra::Vector3<f64>) -> [nalgebra::Vector3<f64>; 4] {
    let t = Trig::new(q);
    let (l1, l2, l3) = (leg.l1(), leg.l2(), leg.l3());
    [
        nalgebra::Vector3::zeros(),
        arm_point(l1, 0.0, 0.0, &t),
        arm_point(l1, l2, 0.0, &t),
        arm_point(l1, l2, l3, &t),
    ]
}

/// The leg drawn to scale in the x–z plane (side view) at [`LEG_INSTANTS`] instants,
/// light to dark as time goes on, with the foot's path and the desired one.
pub fn leg_figure(run: &Run, leg: &Leg) -> Figure {
    let kind = run.record.controller;
    let instants = leg_instants(run.samples.len());
    let n = instants.len();
    // The legs first, so that the paths are drawn over them.
    let mut series: Vec<Series> = instants
        .iter()
        .enumerate()
        .map(|(i, &k)| {
            let s = &run.samples[k];
            // From a pale to a dark slate blue as time goes on.
            let f = i as f64 / (n.max(2) - 1) as f64;
            let mix = |pale: f64, dark: f64| (pale + (dark - pale) * f).round() as u8;
            let shade = RGBColor(mix(190.0, 25.0), mix(200.0, 45.0), mix(225.0, 110.0));
            let name = if i == 0 || i + 1 == n {
                format!("leg at t = {:.2} s", s.t)
            } else {
                String::new()
            };
            Series {
                name,
                color: shade,
                points: leg_points(leg, &s.q).iter().map(|p| (p.z, p.x)).collect(),
                style: Style::LineWithMarkers,
            }
        })
        .collect();
    series.extend([
        Series {
            name: "desired".into(),
            color: DESIRED,
            points: run.samples.iter().map(|s| (s.p_d.z, s.p_d.x)).collect(),
            style: Style::Dashed,
        },
        Series {
            name: format!("foot ({kind})"),
            color: color(kind),
            points: run.samples.iter().map(|s| (s.p.z, s.p.x)).collect(),
            style: Style::Line,
        },
    ]);
    Figure::new(
        "leg_nominal",
        1,
        1,
        vec![Panel::new(
            format!("The leg at {n} instants, to scale ({kind}, nominal)"),
            "z, fore-aft (m)",
            "x, up (m)",
            Plot::Scene(series),
        )],
    )
}

fn history_figure(nominal: &[&Run], first: &Run) -> Figure {
    let panels = (0..3)
        .map(|i| {
            let mut series = vec![Series {
                name: "desired".into(),
                color: DESIRED,
                points: time_series(first, |s| s.p_d[i]),
                style: Style::Dashed,
            }];
            series.extend(nominal.iter().map(|r| Series {
                name: r.record.controller.to_string(),
                color: color(r.record.controller),
                points: time_series(r, |s| s.p[i]),
                style: Style::Line,
            }));
            Panel::new(
                format!("Foot {} (nominal run)", AXES[i]),
                "t (s)",
                &format!("{} (m)", AXES[i]),
                Plot::Lines(series),
            )
        })
        .collect();
    Figure::new("fig6b_time_histories", 3, 1, panels)
}

/// The share of a run at its start that a torque panel's y range leaves out:
/// the first instants' corrective spike is tens of times the rest of the run.
const TORQUE_SETTLE: f64 = 0.02;

fn torque_figure(nominal: &[&Run]) -> Figure {
    let panels = (0..3)
        .map(|i| {
            // The last sample's torque is never computed.
            let series: Vec<Series> = nominal
                .iter()
                .map(|r| Series {
                    name: r.record.controller.to_string(),
                    color: color(r.record.controller),
                    points: time_series(r, |s| s.tau[i])[..r.samples.len() - 1].to_vec(),
                    style: Style::Line,
                })
                .collect();
            let t_end = series
                .iter()
                .flat_map(|s| s.points.last())
                .map(|p| p.0)
                .fold(0.0, f64::max);
            let settle = TORQUE_SETTLE * t_end;
            let (lo, hi) = span(
                series
                    .iter()
                    .flat_map(|s| s.points.iter().filter(|p| p.0 >= settle)),
            );
            let (all_lo, all_hi) = span(series.iter().flat_map(|s| s.points.iter()));
            let pad = 0.05 * (hi - lo).max(1e-9);
            let mut panel = Panel::new(
                format!("Joint {} torque (nominal)", i + 1),
                "t (s)",
                &format!("τ{} (N·m)", i + 1),
                Plot::Lines(series),
            );
            if all_lo < lo - pad || all_hi > hi + pad {
                panel.y_axis = YAxis::Clip(lo - pad, hi + pad);
                panel.title = format!(
                    "Joint {} torque (first {settle:.2} s: {} to {} N·m)",
                    i + 1,
                    tick(all_lo, (all_lo, all_hi)),
                    tick(all_hi, (all_lo, all_hi)),
                );
            }
            panel
        })
        .collect();
    Figure::new("torques", 3, 1, panels)
}

/// The least and greatest y of `points`.
fn span<'a>(points: impl Iterator<Item = &'a (f64, f64)>) -> (f64, f64) {
    points.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
        (lo.min(p.1), hi.max(p.1))
    })
}

fn gains_figure(atj: &Run) -> Figure {
    let gain_panel =
        |title: &str, unit: &str, pick: fn(&crate::sim::Sample) -> nalgebra::Vector3<f64>| {
            Panel::new(
                title,
                "t (s)",
                unit,
                Plot::Lines(
                    (0..3)
                        .map(|i| Series {
                            name: AXES[i].into(),
                            color: AXIS_COLORS[i],
                            points: time_series(atj, |s| pick(s)[i])[..atj.samples.len() - 1]
                                .to_vec(),
                            style: Style::Line,
                        })
                        .collect(),
                ),
            )
        };
    Figure::new(
        "atj_gains",
        2,
        1,
        vec![
            gain_panel("ATJ adapted K_p (nominal run)", "K_p (N/m)", |s| s.kp),
            gain_panel("ATJ adapted K_d (nominal run)", "K_d (N·s/m)", |s| s.kd),
        ],
    )
}

fn bars_figure(nominal: &[&Run]) -> Figure {
    let rmse_groups = nominal
        .iter()
        .map(|r| {
            let mut v: Vec<f64> = r.record.rmse.iter().map(|x| x * 1e3).collect();
            v.push(r.record.rmse_norm * 1e3);
            (
                r.record.controller.to_string(),
                color(r.record.controller),
                v,
            )
        })
        .collect();
    let energy_groups = nominal
        .iter()
        .map(|r| {
            (
                r.record.controller.to_string(),
                color(r.record.controller),
                vec![r.record.energy],
            )
        })
        .collect();
    Figure::new(
        "fig7_rmse_energy",
        1,
        2,
        vec![
            Panel::new(
                "RMSE (nominal run)",
                "axis",
                "RMSE (mm)",
                Plot::Bars {
                    categories: vec!["x".into(), "y".into(), "z".into(), "norm".into()],
                    groups: rmse_groups,
                },
            ),
            Panel::new(
                "Control energy (nominal run)",
                "",
                "E (J)",
                Plot::Bars {
                    categories: vec!["energy".into()],
                    groups: energy_groups,
                },
            ),
        ],
    )
}

#[derive(Clone, Copy)]
enum Sweep {
    Deviation,
    Mass,
}

fn sweep_figure(study: &Study, sweep: Sweep) -> Figure {
    let r = &study.results;
    let panels = (0..3)
        .map(|i| {
            let series = r
                .controllers
                .iter()
                .filter_map(|&k| {
                    let points: Vec<(f64, f64)> = match sweep {
                        Sweep::Deviation => r
                            .deviation_series(k)?
                            .iter()
                            .enumerate()
                            .map(|(j, run)| ((j + 1) as f64, run.rmse[i] * 1e3))
                            .collect(),
                        Sweep::Mass => r
                            .mass_series(k)?
                            .iter()
                            .map(|run| (run.mass_uncertainty * 100.0, run.rmse[i] * 1e3))
                            .collect(),
                    };
                    Some(Series {
                        name: k.to_string(),
                        color: color(k),
                        points,
                        style: Style::LineWithMarkers,
                    })
                })
                .collect();
            let mut panel = Panel::new(
                format!("RMSE in {}", AXES[i]),
                match sweep {
                    Sweep::Deviation => "initial deviation Δk, by its number k",
                    Sweep::Mass => "mass uncertainty (%)",
                },
                "RMSE (mm)",
                Plot::Lines(series),
            );
            panel.y_axis = spread_axis(&panel.plot);
            panel.x_whole = matches!(sweep, Sweep::Deviation);
            panel
        })
        .collect();
    Figure::new(
        match sweep {
            Sweep::Deviation => "fig8_rmse_vs_deviation",
            Sweep::Mass => "fig9_rmse_vs_mass",
        },
        1,
        3,
        panels,
    )
}

/// Series whose positive values span more than this ratio get a log axis: on a
/// linear one the smaller would lie flat on the floor.
const LOG_RATIO: f64 = 10.0;

fn spread_axis(plot: &Plot) -> YAxis {
    let Plot::Lines(series) = plot else {
        return YAxis::Fit;
    };
    let (lo, hi) = span(series.iter().flat_map(|s| s.points.iter()));
    if lo > 0.0 && hi / lo > LOG_RATIO {
        YAxis::Log
    } else {
        YAxis::Fit
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quadleg_leg::kinematics::fk;

    /// The sticks join where the model's joints are: link 1 is l1 long, link 2 l2,
    /// link 3 l3, and the last point is the project's FK.
    #[test]
    fn the_sticks_are_the_links() {
        let leg = Leg::default();
        for q in [[0.0, 0.0, 0.0], [0.3, -2.9, 1.2], [-1.0, 0.5, 2.5]] {
            let q = nalgebra::Vector3::from(q);
            let p = leg_points(&leg, &q);
            for (i, l) in [leg.l1(), leg.l2(), leg.l3()].into_iter().enumerate() {
                assert!(((p[i + 1] - p[i]).norm() - l).abs() < 1e-15);
            }
            assert_eq!(p[3], fk(&leg, &q));
        }
    }

    #[test]
    fn the_instants_span_the_run() {
        assert_eq!(
            leg_instants(3001),
            [0, 429, 857, 1286, 1714, 2143, 2571, 3000]
        );
        assert_eq!(leg_instants(8), [0, 1, 2, 3, 4, 5, 6, 7]);
    }
}
