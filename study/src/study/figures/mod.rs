//! The study's figures (the paper's Figs. 6–9, torques, ATJ's gains and a drawing of
//! the leg), each written as SVG and as PNG from one description.
//!
//! Text is drawn with the DejaVu Sans font compiled into the binary (plotters'
//! `ab_glyph` backend), so the PNGs need no system fonts.

use std::path::Path as FsPath;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use quadleg_leg::Leg;
use quadleg_leg::kinematics::{Trig, arm_point};

use super::results::Run;
use super::runner::Study;
use crate::control::ControllerKind;

/// A curve or a set of markers in one panel.
pub struct Series {
    pub name: String,
    pub color: RGBColor,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
}

#[derive(Clone, Copy, PartialEq)]
pub enum Style {
    Line,
    Dashed,
    LineWithMarkers,
}

/// One chart: lines over a numeric axis, lines to scale, or grouped bars over categories.
pub enum Plot {
    Lines(Vec<Series>),
    /// Lines drawn to scale, a metre as long across as up: a drawing of the leg.
    Scene(Vec<Series>),
    Bars {
        categories: Vec<String>,
        /// One group per entry: (name, colour, one value per category).
        groups: Vec<(String, RGBColor, Vec<f64>)>,
    },
    /// Cells over a grid, coloured by log10 of their value (viridis); a NaN cell,
    /// a run that did not finish, is black. `line` is drawn over the cells in white.
    Heatmap {
        x: Vec<f64>,
        y: Vec<f64>,
        /// `values[j * x.len() + i]` is the cell at (x[i], y[j]).
        values: Vec<f64>,
        line: Vec<(f64, f64)>,
    },
}

pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub plot: Plot,
}

/// A whole figure: panels on a grid, saved as `<stem>.svg` and `<stem>.png`.
pub struct Figure {
    pub stem: String,
    pub rows: usize,
    pub cols: usize,
    pub panels: Vec<Panel>,
}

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

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TTF shipped by the `dejavu` crate.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

type DrawResult = Result<(), String>;

/// A panel's margin, and the room for its x and y tick labels, in pixels.
const MARGIN: u32 = 10;
const X_LABELS: u32 = 40;
const Y_LABELS: u32 = 70;
const TITLE_FONT: (&str, u32) = ("sans-serif", 20);

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1e-6)
    };
    (lo - pad, hi + pad)
}

/// An axis's range, low to high.
type Range = (f64, f64);

/// Widens the ranges about their centres so that one unit spans as many pixels
/// across as up in the panel's plotting area, as `draw_panel` lays it out.
fn to_scale<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    (x0, x1): Range,
    (y0, y1): Range,
) -> Result<(Range, Range), String> {
    let (w, h) = area.dim_in_pixel();
    let (_, text_h) = area
        .estimate_text_size(title, &TITLE_FONT.into_text_style(area))
        .map_err(err)?;
    // plotters puts the caption in min(h/2, 5) pixels of padding above and below.
    let caption = text_h + 2 * (text_h / 2).min(5);
    let width = w.saturating_sub(2 * MARGIN + Y_LABELS).max(1) as f64;
    let height = h.saturating_sub(2 * MARGIN + X_LABELS + caption).max(1) as f64;
    let per_pixel = ((x1 - x0) / width).max((y1 - y0) / height);
    let widen = |lo: f64, hi: f64, pixels: f64| {
        let mid = 0.5 * (lo + hi);
        (
            mid - 0.5 * per_pixel * pixels,
            mid + 0.5 * per_pixel * pixels,
        )
    };
    Ok((widen(x0, x1, width), widen(y0, y1, height)))
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel) -> DrawResult {
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(&panel.title, TITLE_FONT)
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS);
    match &panel.plot {
        Plot::Lines(series) | Plot::Scene(series) => {
            let mut x = bounds(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
            let mut y = bounds(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
            if matches!(panel.plot, Plot::Scene(_)) {
                (x, y) = to_scale(area, &panel.title, x, y)?;
            }
            let mut chart = builder
                .build_cartesian_2d(x.0..x.1, y.0..y.1)
                .map_err(err)?;
            chart
                .configure_mesh()
                .x_desc(&panel.x_label)
                .y_desc(&panel.y_label)
                .label_style(("sans-serif", 14))
                .draw()
                .map_err(err)?;
            for s in series {
                let color = s.color;
                let stroke = color.stroke_width(2);
                let anno = match s.style {
                    Style::Dashed => chart
                        .draw_series(DashedLineSeries::new(
                            s.points.iter().copied(),
                            8,
                            5,
                            stroke,
                        ))
                        .map_err(err)?,
                    Style::Line => chart
                        .draw_series(LineSeries::new(s.points.iter().copied(), stroke))
                        .map_err(err)?,
                    Style::LineWithMarkers => {
                        chart
                            .draw_series(
                                s.points.iter().map(|&p| Circle::new(p, 4, color.filled())),
                            )
                            .map_err(err)?;
                        chart
                            .draw_series(LineSeries::new(s.points.iter().copied(), stroke))
                            .map_err(err)?
                    }
                };
                // An unnamed series (one of several drawings of the leg) has no legend entry.
                if !s.name.is_empty() {
                    anno.label(&s.name).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
                }
            }
            chart
                .configure_series_labels()
                // The hanging leg leaves its drawing's upper left empty.
                .position(match panel.plot {
                    Plot::Scene(_) => SeriesLabelPosition::UpperLeft,
                    _ => SeriesLabelPosition::MiddleRight,
                })
                .label_font(("sans-serif", 14))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(err)?;
        }
        Plot::Heatmap { x, y, values, line } => draw_heatmap(builder, panel, x, y, values, line)?,
        Plot::Bars { categories, groups } => {
            let n = categories.len() as f64;
            let (_, y1) = bounds(groups.iter().flat_map(|g| g.2.iter().copied()).chain([0.0]));
            let mut chart = builder
                .build_cartesian_2d(-0.5..n - 0.5, 0.0..y1)
                .map_err(err)?;
            let label = |x: &f64| {
                let i = x.round();
                if (x - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < categories.len() {
                    categories[i as usize].clone()
                } else {
                    String::new()
                }
            };
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(categories.len().max(1) * 2 + 1)
                .x_label_formatter(&label)
                .x_desc(&panel.x_label)
                .y_desc(&panel.y_label)
                .label_style(("sans-serif", 14))
                .draw()
                .map_err(err)?;
            let width = 0.8 / groups.len().max(1) as f64;
            for (j, (name, color, values)) in groups.iter().enumerate() {
                let color = *color;
                chart
                    .draw_series(values.iter().enumerate().map(|(i, &v)| {
                        let x = i as f64 - 0.4 + j as f64 * width;
                        Rectangle::new([(x, 0.0), (x + width * 0.95, v)], color.filled())
                    }))
                    .map_err(err)?
                    .label(name)
                    .legend(move |(x, y)| {
                        Rectangle::new([(x, y - 5), (x + 15, y + 5)], color.filled())
                    });
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperMiddle)
                .label_font(("sans-serif", 14))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(err)?;
        }
    }
    Ok(())
}

/// Each cell spans half-way to its neighbours; a lone value spans one unit.
fn cell_edges(v: &[f64]) -> Vec<f64> {
    let half = |a: f64, b: f64| 0.5 * (a + b);
    let n = v.len();
    if n == 1 {
        return vec![v[0] - 0.5, v[0] + 0.5];
    }
    let mut edges = vec![v[0] - 0.5 * (v[1] - v[0])];
    edges.extend(v.windows(2).map(|w| half(w[0], w[1])));
    edges.push(v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]));
    edges
}

fn draw_heatmap<DB: DrawingBackend>(
    mut builder: ChartBuilder<'_, '_, DB>,
    panel: &Panel,
    x: &[f64],
    y: &[f64],
    values: &[f64],
    line: &[(f64, f64)],
) -> DrawResult {
    use plotters::style::colors::colormaps::ViridisRGB;
    let (xe, ye) = (cell_edges(x), cell_edges(y));
    let logs: Vec<f64> = values.iter().map(|v| v.log10()).collect();
    let (lo, hi) = logs
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        });
    let (lo, hi) = if lo < hi {
        (lo, hi)
    } else {
        (lo - 1.0, lo + 1.0)
    };
    let mut chart = builder
        .build_cartesian_2d(xe[0]..xe[x.len()], ye[0]..ye[y.len()])
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(err)?;
    chart
        .draw_series((0..y.len()).flat_map(|j| {
            let (xe, ye, logs) = (&xe, &ye, &logs);
            (0..x.len()).map(move |i| {
                let v = logs[j * x.len() + i];
                let color = if v.is_finite() {
                    ViridisRGB::get_color_normalized(v, lo, hi)
                } else {
                    BLACK
                };
                Rectangle::new([(xe[i], ye[j]), (xe[i + 1], ye[j + 1])], color.filled())
            })
        }))
        .map_err(err)?;
    if !line.is_empty() {
        chart
            .draw_series(LineSeries::new(line.iter().copied(), WHITE.stroke_width(2)))
            .map_err(err)?;
    }
    Ok(())
}

fn draw_figure<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, figure: &Figure) -> DrawResult {
    root.fill(&WHITE).map_err(err)?;
    let areas = root.split_evenly((figure.rows, figure.cols));
    for (area, panel) in areas.iter().zip(&figure.panels) {
        draw_panel(area, panel)?;
    }
    root.present().map_err(err)
}

impl Figure {
    /// Writes `<dir>/<stem>.svg` and `<dir>/<stem>.png`, the two in parallel.
    pub fn save(&self, dir: &FsPath) -> DrawResult {
        register_font();
        // A drawing to scale of the hanging leg is taller than it is wide.
        let cell = if self.panels.iter().any(|p| matches!(p.plot, Plot::Scene(_))) {
            (560, 760)
        } else {
            (560, 400)
        };
        let size = (cell.0 * self.cols as u32, cell.1 * self.rows as u32);
        let svg = dir.join(format!("{}.svg", self.stem));
        let png = dir.join(format!("{}.png", self.stem));
        let (a, b) = rayon::join(
            || {
                draw_figure(SVGBackend::new(&svg, size).into_drawing_area(), self)
                    .map_err(|e| format!("{}: {e}", svg.display()))
            },
            || {
                draw_figure(BitMapBackend::new(&png, size).into_drawing_area(), self)
                    .map_err(|e| format!("{}: {e}", png.display()))
            },
        );
        a.and(b)
    }
}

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
    Figure {
        stem: "fig6a_path_xz".into(),
        rows: 1,
        cols: 1,
        panels: vec![Panel {
            title: "Foot path in the x–z plane (nominal run)".into(),
            x_label: "z, fore-aft (m)".into(),
            y_label: "x, up (m)".into(),
            plot: Plot::Lines(series),
        }],
    }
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
    Figure {
        stem: "leg_nominal".into(),
        rows: 1,
        cols: 1,
        panels: vec![Panel {
            title: format!("The leg at {n} instants, side view to scale ({kind}, nominal)"),
            x_label: "z, fore-aft (m)".into(),
            y_label: "x, up (m)".into(),
            plot: Plot::Scene(series),
        }],
    }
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
            Panel {
                title: format!("Foot {} (nominal run)", AXES[i]),
                x_label: "t (s)".into(),
                y_label: format!("{} (m)", AXES[i]),
                plot: Plot::Lines(series),
            }
        })
        .collect();
    Figure {
        stem: "fig6b_time_histories".into(),
        rows: 3,
        cols: 1,
        panels,
    }
}

fn torque_figure(nominal: &[&Run]) -> Figure {
    let panels = (0..3)
        .map(|i| Panel {
            title: format!("Joint {} torque (nominal run)", i + 1),
            x_label: "t (s)".into(),
            y_label: format!("τ{} (N·m)", i + 1),
            plot: Plot::Lines(
                nominal
                    .iter()
                    .map(|r| Series {
                        name: r.record.controller.to_string(),
                        color: color(r.record.controller),
                        // The last sample's torque is never computed.
                        points: time_series(r, |s| s.tau[i])[..r.samples.len() - 1].to_vec(),
                        style: Style::Line,
                    })
                    .collect(),
            ),
        })
        .collect();
    Figure {
        stem: "torques".into(),
        rows: 3,
        cols: 1,
        panels,
    }
}

fn gains_figure(atj: &Run) -> Figure {
    let gain_panel =
        |title: &str, unit: &str, pick: fn(&crate::sim::Sample) -> nalgebra::Vector3<f64>| Panel {
            title: title.into(),
            x_label: "t (s)".into(),
            y_label: unit.into(),
            plot: Plot::Lines(
                (0..3)
                    .map(|i| Series {
                        name: AXES[i].into(),
                        color: AXIS_COLORS[i],
                        points: time_series(atj, |s| pick(s)[i])[..atj.samples.len() - 1].to_vec(),
                        style: Style::Line,
                    })
                    .collect(),
            ),
        };
    Figure {
        stem: "atj_gains".into(),
        rows: 2,
        cols: 1,
        panels: vec![
            gain_panel("ATJ adapted K_p (nominal run)", "K_p (N/m)", |s| s.kp),
            gain_panel("ATJ adapted K_d (nominal run)", "K_d (N·s/m)", |s| s.kd),
        ],
    }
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
    Figure {
        stem: "fig7_rmse_energy".into(),
        rows: 1,
        cols: 2,
        panels: vec![
            Panel {
                title: "RMSE (nominal run)".into(),
                x_label: "axis".into(),
                y_label: "RMSE (mm)".into(),
                plot: Plot::Bars {
                    categories: vec!["x".into(), "y".into(), "z".into(), "norm".into()],
                    groups: rmse_groups,
                },
            },
            Panel {
                title: "Control energy (nominal run)".into(),
                x_label: "".into(),
                y_label: "E (J)".into(),
                plot: Plot::Bars {
                    categories: vec!["energy".into()],
                    groups: energy_groups,
                },
            },
        ],
    }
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
                            .map(|(j, run)| (j as f64, run.rmse[i] * 1e3))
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
            Panel {
                title: format!("RMSE in {}", AXES[i]),
                x_label: match sweep {
                    Sweep::Deviation => "initial deviation Δk (k)".into(),
                    Sweep::Mass => "mass uncertainty (%)".into(),
                },
                y_label: "RMSE (mm)".into(),
                plot: Plot::Lines(series),
            }
        })
        .collect();
    Figure {
        stem: match sweep {
            Sweep::Deviation => "fig8_rmse_vs_deviation".into(),
            Sweep::Mass => "fig9_rmse_vs_mass".into(),
        },
        rows: 1,
        cols: 3,
        panels,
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
