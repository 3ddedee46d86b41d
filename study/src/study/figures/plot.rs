//! One description of a figure (panels of lines, bars or cells) and its drawing,
//! as SVG and as PNG, with plotters.
//!
//! Text is drawn with the DejaVu Sans font compiled into the binary (plotters'
//! `ab_glyph` backend), so the PNGs need no system fonts. Each drawing also
//! says where it put its parts ([`Layout`]), so that a test can check that no
//! legend covers data and that every title fits.

use std::path::Path as FsPath;
use std::sync::Once;

use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::coord::{CoordTranslate, Shift};
use plotters::element::MultiLineText;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use super::layout::{Layout, PanelLayout, Rect, free_spot, trace};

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
    /// Cells over a grid, coloured by log10 of their value on the figure's one
    /// [`ColorScale`] (viridis); a NaN cell, a run that did not finish, is black.
    /// `line` is drawn over the cells in white.
    Heatmap {
        x: Vec<f64>,
        y: Vec<f64>,
        /// `values[j * x.len() + i]` is the cell at (x[i], y[j]).
        values: Vec<f64>,
        line: Vec<(f64, f64)>,
    },
}

/// How a panel's y axis shows its lines.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum YAxis {
    /// From the data's least to its greatest value.
    #[default]
    Fit,
    /// Log10: for series that differ by orders of magnitude.
    Log,
    /// This range only; points beyond it are drawn at its edge (the panel's
    /// title says what is off the scale).
    Clip(f64, f64),
}

pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub y_axis: YAxis,
    /// The x values are whole numbers (the study's deviations Δ1, Δ2, …): a tick
    /// at each, and none between.
    pub x_whole: bool,
    pub plot: Plot,
}

impl Panel {
    pub fn new(title: impl Into<String>, x_label: &str, y_label: &str, plot: Plot) -> Self {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            y_axis: YAxis::Fit,
            x_whole: false,
            plot,
        }
    }
}

/// The one colour scale of a figure's heatmaps: log10 of `lo`..`hi`, in `unit`,
/// drawn as a bar at the figure's right.
pub struct ColorScale {
    pub lo: f64,
    pub hi: f64,
    pub label: String,
}

/// A whole figure: panels on a grid, saved as `<stem>.svg` and `<stem>.png`.
pub struct Figure {
    pub stem: String,
    /// Above every panel: what the whole figure shows (a map's plane).
    pub title: Option<String>,
    pub rows: usize,
    pub cols: usize,
    pub panels: Vec<Panel>,
    /// Set when the panels are heatmaps.
    pub scale: Option<ColorScale>,
}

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

type DrawResult<T = ()> = Result<T, String>;

/// A panel's margin, and the room for its x and y tick labels, in pixels.
const MARGIN: u32 = 10;
const X_LABELS: u32 = 40;
const Y_LABELS: u32 = 70;
const TITLE_FONT: (&str, u32) = ("sans-serif", 20);
const LABEL_FONT: (&str, u32) = ("sans-serif", 14);
/// The legend's inner margin and the room for each entry's sample line.
const LEGEND_MARGIN: u32 = 8;
const LEGEND_SAMPLE: u32 = 30;
/// The colour bar's width, with its tick labels and caption.
const SCALE_WIDTH: u32 = 130;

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

/// The positive range of `values`, widened by a fifth of a decade each way.
fn log_bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (0.1, 10.0);
    }
    (lo / 10f64.powf(0.2), hi * 10f64.powf(0.2))
}

/// An axis's range, low to high.
type Range = (f64, f64);

/// A tick label with as many decimals as the ticks' spacing needs, and never
/// "-0": a tick at zero reads "0".
pub fn tick(v: f64, (lo, hi): Range) -> String {
    let step = (hi - lo).abs() / 10.0;
    let decimals = if step > 0.0 && step.is_finite() {
        (-step.log10().floor()).clamp(0.0, 12.0) as usize
    } else {
        0
    };
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_owned()
    } else {
        s
    }
}

/// A log axis's tick label: the number as a person writes it (0.01, 200, 1e-5).
fn log_tick(v: f64) -> String {
    crate::numbers::plain(v)
}

/// Widens the ranges about their centres so that one unit spans as many pixels
/// across as up in the panel's plotting area, as `draw_panel` lays it out.
fn to_scale<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    (x0, x1): Range,
    (y0, y1): Range,
) -> Result<(Range, Range), String> {
    let plot = plot_rect(area, title)?;
    let width = (plot.x1 - plot.x0).max(1) as f64;
    let height = (plot.y1 - plot.y0).max(1) as f64;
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

/// Where a panel's title lies: centred at the top of its area, inside the margin.
fn title_rect<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, title: &str) -> DrawResult<Rect> {
    let (x, y) = area.get_pixel_range();
    let (tw, th) = area
        .estimate_text_size(title, &TITLE_FONT.into_text_style(area))
        .map_err(err)?;
    let cx = (x.start + MARGIN as i32 + x.end - MARGIN as i32) / 2;
    let top = y.start + MARGIN as i32 + (th as i32 / 2).min(5);
    Ok(Rect::new(
        cx - tw as i32 / 2,
        top,
        cx + tw as i32 / 2,
        top + th as i32,
    ))
}

/// The size in pixels of a legend of these entries, as plotters draws it.
fn legend_size(names: &[&str]) -> DrawResult<(i32, i32)> {
    let font = LABEL_FONT.into_font();
    let style: TextStyle = font.into();
    let mut text = MultiLineText::<_, &str>::new((0, 0), &style);
    for n in names {
        text.push_line(*n);
    }
    let (w, h) = text
        .estimate_dimension()
        .map_err(|e| format!("cannot measure the legend: {e:?}"))?;
    Ok((
        w + (LEGEND_SAMPLE + 2 * LEGEND_MARGIN) as i32,
        h + 2 * LEGEND_MARGIN as i32,
    ))
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    scale: Option<&ColorScale>,
) -> DrawResult<PanelLayout> {
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(&panel.title, TITLE_FONT)
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS);
    let mut layout = PanelLayout {
        area: Rect::of(area.get_pixel_range()),
        title: title_rect(area, &panel.title)?,
        ..PanelLayout::default()
    };
    match &panel.plot {
        Plot::Lines(series) | Plot::Scene(series) => {
            let mut x = bounds(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
            let ys = || series.iter().flat_map(|s| s.points.iter().map(|p| p.1));
            let log = panel.y_axis == YAxis::Log;
            let mut y = match panel.y_axis {
                YAxis::Log => log_bounds(ys()),
                YAxis::Clip(lo, hi) => (lo, hi),
                YAxis::Fit => bounds(ys()),
            };
            if matches!(panel.plot, Plot::Scene(_)) {
                (x, y) = to_scale(area, &panel.title, x, y)?;
            }
            let (y, legend) = room_for_legend(area, panel, series, x, y, log)?;
            let lines = Lines {
                panel,
                series,
                legend,
                x,
                y,
                log,
            };
            if log {
                lines.draw(builder, (y.0..y.1).log_scale(), &mut layout)?;
            } else {
                lines.draw(builder, y.0..y.1, &mut layout)?;
            }
        }
        Plot::Heatmap { x, y, values, line } => {
            let scale = scale.ok_or("a heatmap needs its figure's colour scale")?;
            draw_heatmap(builder, panel, x, y, values, line, scale, &mut layout)?
        }
        Plot::Bars { categories, groups } => {
            draw_bars(area, builder, panel, categories, groups, &mut layout)?
        }
    }
    Ok(layout)
}

/// The plotting area `draw_panel` will get on `area`, worked out beforehand as
/// plotters lays it out: margins, the caption, then the label areas.
fn plot_rect<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, title: &str) -> DrawResult<Rect> {
    let (x, y) = area.get_pixel_range();
    let (_, th) = area
        .estimate_text_size(title, &TITLE_FONT.into_text_style(area))
        .map_err(err)?;
    let caption = (th + 2 * (th / 2).min(5)) as i32;
    let m = MARGIN as i32;
    Ok(Rect::new(
        x.start + m + Y_LABELS as i32,
        y.start + m + caption,
        x.end - m,
        y.end - m - X_LABELS as i32,
    ))
}

/// A point's pixel on `plot` for the ranges, linear in x and in y or log10 y.
fn pixel(
    plot: &Rect,
    (x0, x1): Range,
    (y0, y1): Range,
    log: bool,
    (x, y): (f64, f64),
) -> (i32, i32) {
    let (y, y0, y1) = if log {
        (y.log10(), y0.log10(), y1.log10())
    } else {
        (y, y0, y1)
    };
    let fx = (x - x0) / (x1 - x0);
    let fy = (y - y0) / (y1 - y0);
    (
        plot.x0 + (fx * (plot.x1 - plot.x0) as f64).round() as i32,
        plot.y1 - (fy * (plot.y1 - plot.y0) as f64).round() as i32,
    )
}

/// The y range with room for the legend, and the legend's size: the range as
/// given when a corner or side of the plot is clear of every series, else raised
/// at the top (a tenth of the range at a time, up to doubling it) until one is.
/// Unnamed series need no legend.
fn room_for_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    series: &[Series],
    x: Range,
    y: Range,
    log: bool,
) -> DrawResult<(Range, Option<(i32, i32)>)> {
    let names: Vec<&str> = series
        .iter()
        .map(|s| s.name.as_str())
        .filter(|n| !n.is_empty())
        .collect();
    if names.is_empty() {
        return Ok((y, None));
    }
    let size = legend_size(&names)?;
    let plot = plot_rect(area, &panel.title)?;
    let clip = panel.y_axis.clipper();
    for step in 0..=10 {
        let f = step as f64 / 10.0;
        let raised = if log {
            (y.0, y.1 * (y.1 / y.0).powf(f))
        } else {
            (y.0, y.1 + f * (y.1 - y.0))
        };
        let points: Vec<(i32, i32)> = series
            .iter()
            .flat_map(|s| {
                let px: Vec<_> = s
                    .points
                    .iter()
                    .map(|&(a, b)| pixel(&plot, x, raised, log, (a, clip(b))))
                    .collect();
                trace(&px)
            })
            .collect();
        if free_spot(&plot, size, &points).is_some() {
            return Ok((raised, Some(size)));
        }
    }
    Err(format!(
        "{}: no room for the legend clear of the data",
        panel.title
    ))
}

impl YAxis {
    /// What a point's y becomes on this axis: clamped to a clipped range.
    fn clipper(self) -> impl Fn(f64) -> f64 {
        move |v| match self {
            YAxis::Clip(lo, hi) => v.clamp(lo, hi),
            _ => v,
        }
    }
}

/// A panel of lines, laid out: its x and y ranges, whether y is log10, and the
/// legend's size when it has one ([`room_for_legend`] made sure it fits).
struct Lines<'p> {
    panel: &'p Panel,
    series: &'p [Series],
    legend: Option<(i32, i32)>,
    x: Range,
    y: Range,
    log: bool,
}

impl Lines<'_> {
    /// Draws the series on `y_spec` (the linear or log axis over `y`), then the
    /// legend where it covers none of them.
    fn draw<DB: DrawingBackend, Y: AsRangedCoord<Value = f64>>(
        &self,
        mut builder: ChartBuilder<'_, '_, DB>,
        y_spec: Y,
        layout: &mut PanelLayout,
    ) -> DrawResult
    where
        Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        let Lines {
            panel,
            series,
            legend,
            x,
            y,
            log,
        } = *self;
        let clip = panel.y_axis.clipper();
        let mut chart = builder.build_cartesian_2d(x.0..x.1, y_spec).map_err(err)?;
        let whole = |v: &f64| {
            if (v - v.round()).abs() < 1e-9 {
                format!("{}", v.round())
            } else {
                String::new()
            }
        };
        let x_label = |v: &f64| {
            if panel.x_whole { whole(v) } else { tick(*v, x) }
        };
        let x_ticks = if panel.x_whole {
            2 * (x.1 - x.0).ceil() as usize + 1
        } else {
            10
        };
        chart
            .configure_mesh()
            .x_labels(x_ticks)
            .x_desc(&panel.x_label)
            .y_desc(&panel.y_label)
            .label_style(LABEL_FONT)
            .x_label_formatter(&x_label)
            .y_label_formatter(&|v| if log { log_tick(*v) } else { tick(*v, y) })
            .draw()
            .map_err(err)?;
        layout.plot = Rect::of(chart.plotting_area().get_pixel_range());
        for s in series {
            let pts: Vec<(f64, f64)> = s.points.iter().map(|&(px, py)| (px, clip(py))).collect();
            let pixels: Vec<(i32, i32)> = pts.iter().map(|p| chart.backend_coord(p)).collect();
            layout.points.extend(trace(&pixels));
            let color = s.color;
            let stroke = color.stroke_width(2);
            let anno = match s.style {
                Style::Dashed => chart
                    .draw_series(DashedLineSeries::new(pts.iter().copied(), 8, 5, stroke))
                    .map_err(err)?,
                Style::Line => chart
                    .draw_series(LineSeries::new(pts.iter().copied(), stroke))
                    .map_err(err)?,
                Style::LineWithMarkers => {
                    chart
                        .draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.filled())))
                        .map_err(err)?;
                    chart
                        .draw_series(LineSeries::new(pts.iter().copied(), stroke))
                        .map_err(err)?
                }
            };
            // An unnamed series (one of several drawings of the leg) has no legend entry.
            if !s.name.is_empty() {
                let style = s.style;
                // The sample is drawn like its series: two strokes that meet for a
                // solid line and leave a gap for a dashed one, and a marker where
                // the series has markers (an invisible one elsewhere, so that every
                // sample is one type).
                let gap = if style == Style::Dashed { 5 } else { 0 };
                let marker = if style == Style::LineWithMarkers {
                    color.filled()
                } else {
                    color.mix(0.0).filled()
                };
                anno.label(&s.name).legend(move |p| {
                    EmptyElement::at(p)
                        + PathElement::new(vec![(0, 0), (8, 0)], stroke)
                        + PathElement::new(vec![(8 + gap, 0), (21, 0)], stroke)
                        + Circle::new((10, 0), 4, marker)
                });
            }
        }
        match legend {
            Some(size) => draw_legend(&mut chart, layout, size, &panel.title),
            None => Ok(()),
        }
    }
}

/// The legend, of `size`, at the first spot of the plot clear of every point the
/// layout holds.
fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    layout: &mut PanelLayout,
    size: (i32, i32),
    title: &str,
) -> DrawResult {
    let spot = free_spot(&layout.plot, size, &layout.points)
        .ok_or_else(|| format!("{title}: no room for the legend clear of the data"))?;
    layout.legend = Some(spot);
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::Coordinate(
            spot.x0 - layout.plot.x0,
            spot.y0 - layout.plot.y0,
        ))
        .margin(LEGEND_MARGIN)
        .legend_area_size(LEGEND_SAMPLE)
        .label_font(LABEL_FONT)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()
        .map_err(err)
}

fn draw_bars<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    mut builder: ChartBuilder<'_, '_, DB>,
    panel: &Panel,
    categories: &[String],
    groups: &[(String, RGBColor, Vec<f64>)],
    layout: &mut PanelLayout,
) -> DrawResult {
    let n = categories.len() as f64;
    let names: Vec<&str> = groups.iter().map(|g| g.0.as_str()).collect();
    let size = legend_size(&names)?;
    let (_, top) = bounds(groups.iter().flat_map(|g| g.2.iter().copied()).chain([0.0]));
    // Leave the legend's height above the tallest bar.
    let plot = plot_rect(area, &panel.title)?;
    let plot_h = (plot.y1 - plot.y0).max(1) as f64;
    let y1 = top * (1.0 + (size.1 as f64 + 12.0) / plot_h);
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
        .y_label_formatter(&|v| tick(*v, (0.0, y1)))
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .label_style(LABEL_FONT)
        .draw()
        .map_err(err)?;
    layout.plot = Rect::of(chart.plotting_area().get_pixel_range());
    let width = 0.8 / groups.len().max(1) as f64;
    for (j, (name, color, values)) in groups.iter().enumerate() {
        let color = *color;
        for (i, &v) in values.iter().enumerate() {
            let x = i as f64 - 0.4 + j as f64 * width;
            let a = chart.backend_coord(&(x, 0.0));
            let b = chart.backend_coord(&(x + width * 0.95, v));
            layout.points.extend(Rect::new(a.0, b.1, b.0, a.1).filled());
        }
        chart
            .draw_series(values.iter().enumerate().map(|(i, &v)| {
                let x = i as f64 - 0.4 + j as f64 * width;
                Rectangle::new([(x, 0.0), (x + width * 0.95, v)], color.filled())
            }))
            .map_err(err)?
            .label(name)
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], color.filled()));
    }
    draw_legend(&mut chart, layout, size, &panel.title)
}

/// Cell edges: half-way between neighbours, and the data's own first and last
/// values at the ends, so that the axes end where the data does (the first and
/// last cells are half as wide). A lone value spans one unit.
fn cell_edges(v: &[f64]) -> Vec<f64> {
    let n = v.len();
    if n == 1 {
        return vec![v[0] - 0.5, v[0] + 0.5];
    }
    let mut edges = vec![v[0]];
    edges.extend(v.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    edges.push(v[n - 1]);
    edges
}

#[allow(clippy::too_many_arguments)]
fn draw_heatmap<DB: DrawingBackend>(
    mut builder: ChartBuilder<'_, '_, DB>,
    panel: &Panel,
    x: &[f64],
    y: &[f64],
    values: &[f64],
    line: &[(f64, f64)],
    scale: &ColorScale,
    layout: &mut PanelLayout,
) -> DrawResult {
    let (xe, ye) = (cell_edges(x), cell_edges(y));
    let (lo, hi) = (scale.lo.log10(), scale.hi.log10());
    let (xr, yr) = ((xe[0], xe[x.len()]), (ye[0], ye[y.len()]));
    let mut chart = builder
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .label_style(LABEL_FONT)
        .x_label_formatter(&|v| tick(*v, xr))
        .y_label_formatter(&|v| tick(*v, yr))
        .draw()
        .map_err(err)?;
    layout.plot = Rect::of(chart.plotting_area().get_pixel_range());
    chart
        .draw_series((0..y.len()).flat_map(|j| {
            let (xe, ye) = (&xe, &ye);
            (0..x.len()).map(move |i| {
                let v = values[j * x.len() + i].log10();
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

/// The colour bar: the scale's range on a log axis, coloured as the cells are.
/// The axis is linear in log10 of the value, with each tick labelled by the
/// value itself, so that even a range within one decade has ticks.
fn draw_scale<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scale: &ColorScale,
) -> DrawResult<PanelLayout> {
    let (llo, lhi) = (scale.lo.log10(), scale.hi.log10());
    // The ticks and the caption at the bar's right, away from the panels.
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .margin_top(MARGIN + 30)
        .x_label_area_size(X_LABELS)
        .set_label_area_size(LabelAreaPosition::Right, SCALE_WIDTH - 2 * MARGIN - 30)
        .build_cartesian_2d(0.0..1.0, llo..lhi)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(&scale.label)
        .label_style(LABEL_FONT)
        .y_label_formatter(&|v| significant(10f64.powf(*v), 2))
        .draw()
        .map_err(err)?;
    let steps = 200;
    chart
        .draw_series((0..steps).map(|i| {
            let a = llo + (lhi - llo) * i as f64 / steps as f64;
            let b = llo + (lhi - llo) * (i + 1) as f64 / steps as f64;
            let color = ViridisRGB::get_color_normalized(0.5 * (a + b), llo, lhi);
            Rectangle::new([(0.0, a), (1.0, b)], color.filled())
        }))
        .map_err(err)?;
    Ok(PanelLayout {
        area: Rect::of(area.get_pixel_range()),
        plot: Rect::of(chart.plotting_area().get_pixel_range()),
        ..PanelLayout::default()
    })
}

/// `v` to `digits` significant digits, written as a person would (0.25, 1.3e-5).
fn significant(v: f64, digits: i32) -> String {
    if v == 0.0 || !v.is_finite() {
        return crate::numbers::plain(v);
    }
    let scale = 10f64.powi(digits - 1 - v.abs().log10().floor() as i32);
    crate::numbers::plain((v * scale).round() / scale)
}

fn draw_figure<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    figure: &Figure,
) -> DrawResult<Layout> {
    root.fill(&WHITE).map_err(err)?;
    let (w, h) = root.dim_in_pixel();
    let mut layout = Layout {
        size: (w, h),
        ..Layout::default()
    };
    let mut body = root.clone();
    if let Some(title) = &figure.title {
        layout.title = Some(title_rect(&root, title)?);
        body = root.titled(title, TITLE_FONT).map_err(err)?;
    }
    if let Some(scale) = &figure.scale {
        let (bw, _) = body.dim_in_pixel();
        let (panels, bar) = body.split_horizontally(bw.saturating_sub(SCALE_WIDTH));
        layout.scale = Some(draw_scale(&bar, scale)?);
        body = panels;
    }
    let areas = body.split_evenly((figure.rows, figure.cols));
    for (area, panel) in areas.iter().zip(&figure.panels) {
        layout
            .panels
            .push(draw_panel(area, panel, figure.scale.as_ref())?);
    }
    root.present().map_err(err)?;
    Ok(layout)
}

impl Figure {
    /// A figure of panels, with no figure title or colour scale.
    pub fn new(stem: impl Into<String>, rows: usize, cols: usize, panels: Vec<Panel>) -> Self {
        Figure {
            stem: stem.into(),
            title: None,
            rows,
            cols,
            panels,
            scale: None,
        }
    }

    fn size(&self) -> (u32, u32) {
        // A drawing to scale of the hanging leg is taller than it is wide.
        let cell = if self.panels.iter().any(|p| matches!(p.plot, Plot::Scene(_))) {
            (560, 760)
        } else {
            (560, 400)
        };
        let extra_w = if self.scale.is_some() { SCALE_WIDTH } else { 0 };
        let extra_h = if self.title.is_some() { 36 } else { 0 };
        (
            cell.0 * self.cols as u32 + extra_w,
            cell.1 * self.rows as u32 + extra_h,
        )
    }

    /// Writes `<dir>/<stem>.svg` and `<dir>/<stem>.png`, the two in parallel.
    pub fn save(&self, dir: &FsPath) -> DrawResult {
        register_font();
        let size = self.size();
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
        a.and(b).map(|_| ())
    }

    /// Draws the figure in memory and says where its parts went.
    pub fn layout(&self) -> DrawResult<Layout> {
        register_font();
        let size = self.size();
        let mut buffer = vec![0u8; size.0 as usize * size.1 as usize * 3];
        draw_figure(
            BitMapBackend::with_buffer(&mut buffer, size).into_drawing_area(),
            self,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A heatmap's axes end at its first and last values: the outer cells are
    /// half as wide, so no tick reads −10 % mass on a grid from 0.
    #[test]
    fn the_cells_end_where_the_data_does() {
        assert_eq!(cell_edges(&[0.0, 25.0, 50.0]), [0.0, 12.5, 37.5, 50.0]);
        assert_eq!(cell_edges(&[3.0]), [2.5, 3.5]);
    }
}
