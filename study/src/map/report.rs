//! The map's boundaries table, heatmaps and report: where each controller stops
//! working, and claims 4 and 5 judged over the whole map beside the paper's sweep.

use std::fmt::Write as _;
use std::path::Path as FsPath;

use super::boundary::Found;
use super::{Map, Status};
use crate::Error;
use crate::control::ControllerKind::{self, ATJ, SMC, TJ};
use crate::study::figures::{ColorScale, Figure, Panel, Plot};

/// Heatmap figures drawn at most; a bigger grid has its planes in the table.
const MAX_PLANES: usize = 8;

/// Claim 5's interval for SMC's boundary, and the mass TJ and ATJ must hold through.
const SMC_FROM: f64 = 0.20;
const SMC_TO: f64 = 0.25;

/// One plane of the grid: a (parameter values, direction) combination, with a
/// deviation × mass grid for each controller.
struct Plane {
    title: String,
    /// For each controller, the first point index of each of its mass lines.
    lines: Vec<(ControllerKind, Vec<usize>)>,
}

fn planes(map: &Map) -> Vec<Plane> {
    let s = &map.scenario;
    let line = s.line_len();
    let devs = s.deviation_mm.values().len();
    let per_plane = line * devs;
    let kinds = s.controller_kinds();
    let planes = s.len() / per_plane / kinds.len();
    (0..planes)
        .map(|p| {
            let first = s.point((p * per_plane) as u64);
            let mut title: Vec<String> = first
                .params
                .iter()
                .map(|(k, v)| format!("{k} = {v}"))
                .collect();
            let d = first.direction;
            title.push(format!("direction ({:.3}, {:.3}, {:.3})", d[0], d[1], d[2]));
            Plane {
                title: title.join(", "),
                lines: kinds
                    .iter()
                    .enumerate()
                    .map(|(c, &k)| {
                        let start = (c * planes + p) * per_plane;
                        (k, (0..devs).map(|j| start + j * line).collect())
                    })
                    .collect(),
            }
        })
        .collect()
}

/// The estimate of a line's boundary: the smallest mass seen past the limit.
fn boundary_of(map: &Map, first: usize) -> Option<f64> {
    let b = &map.boundaries[first / map.scenario.line_len()];
    matches!(b.found, Found::Crossed | Found::AtStart).then_some(b.above)
}

fn heatmap(map: &Map, plane: &Plane, k: usize, energy: bool) -> Figure {
    let s = &map.scenario;
    let x: Vec<f64> = s
        .mass_uncertainty
        .values()
        .iter()
        .map(|u| 100.0 * u)
        .collect();
    let y = s.deviation_mm.values();
    let panels = plane
        .lines
        .iter()
        .map(|(kind, lines)| {
            let values: Vec<f64> = lines
                .iter()
                .flat_map(|&l| map.kept[l..l + s.line_len()].iter())
                .map(|k| match (k.status, energy) {
                    (Status::Ok, true) => k.energy,
                    (Status::Ok, false) => 1e3 * k.rmse_norm,
                    _ => f64::NAN,
                })
                .collect();
            let line = if energy {
                Vec::new()
            } else {
                lines
                    .iter()
                    .zip(&y)
                    .filter_map(|(&l, d)| boundary_of(map, l).map(|u| (100.0 * u, *d)))
                    .collect()
            };
            Panel::new(
                kind.to_string(),
                "mass uncertainty (%)",
                "deviation (mm)",
                Plot::Heatmap {
                    x: x.clone(),
                    y: y.clone(),
                    values,
                    line,
                },
            )
        })
        .collect::<Vec<_>>();
    // One colour scale for every panel, so that a colour means one value across
    // the controllers.
    let (lo, hi) = panels
        .iter()
        .flat_map(|p| match &p.plot {
            Plot::Heatmap { values, .. } => values.as_slice(),
            _ => &[],
        })
        .filter(|v| v.is_finite() && **v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        });
    let (lo, hi) = if lo.is_finite() && lo < hi {
        (lo, hi)
    } else if lo.is_finite() {
        (lo / 10.0, lo * 10.0)
    } else {
        (0.1, 10.0)
    };
    let (what, unit) = if energy {
        ("Control energy", "energy (J)")
    } else {
        ("RMSE norm", "RMSE norm (mm)")
    };
    let mut figure = Figure::new(
        format!("{}_{k}", if energy { "map_energy" } else { "map_rmse" }),
        1,
        panels.len(),
        panels,
    );
    figure.title = Some(format!(
        "{what} over deviation × mass at {}; one log colour scale, black: did not finish{}",
        plane.title,
        if energy { "" } else { "; white: the boundary" }
    ));
    figure.scale = Some(ColorScale {
        lo,
        hi,
        label: unit.into(),
    });
    figure
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// A mass as a percentage with the digits that decide a verdict
/// ([`crate::numbers::percent`]).
fn pct(u: f64) -> String {
    if u.is_finite() {
        format!("{} %", crate::numbers::percent(u))
    } else {
        "—".into()
    }
}

/// The boundaries as CSV, one row per mass line.
fn boundaries_csv(map: &Map) -> String {
    let s = &map.scenario;
    let mut out = String::from("controller");
    for k in s.params.keys() {
        let _ = write!(out, ",{k}");
    }
    out.push_str(",direction_x,direction_y,direction_z,deviation_mm,found,reference_rmse_norm,limit,below,above,runs\n");
    let mut digits = ryu::Buffer::new();
    let mut f = |x: f64| digits.format(x).to_owned();
    for b in &map.boundaries {
        let p = &b.line;
        let _ = write!(out, "{}", p.controller);
        for (_, v) in &p.params {
            let _ = write!(out, ",{}", f(*v));
        }
        let found = serde_json::to_value(b.found).expect("a plain enum");
        let _ = writeln!(
            out,
            ",{},{},{},{},{},{},{},{},{},{}",
            f(p.direction[0]),
            f(p.direction[1]),
            f(p.direction[2]),
            f(p.deviation_mm),
            found.as_str().unwrap_or_default(),
            f(b.reference),
            f(b.limit),
            f(b.below),
            f(b.above),
            b.runs
        );
    }
    out
}

/// Claim 5 on one set of lines, one per controller at the same deviation.
fn claim5_holds(map: &Map, lines: &[(ControllerKind, usize)]) -> Option<bool> {
    let max_mass = map
        .scenario
        .mass_uncertainty
        .values()
        .into_iter()
        .fold(f64::NEG_INFINITY, f64::max);
    let mut holds = true;
    for &(kind, l) in lines {
        let b = &map.boundaries[l / map.scenario.line_len()];
        let ok = match (kind, b.found) {
            (_, Found::NoReference) => return None,
            (SMC, Found::Crossed) => (SMC_FROM..=SMC_TO).contains(&b.above),
            (SMC, Found::Beyond | Found::AtStart) => false,
            (_, Found::Crossed | Found::AtStart) => b.above > SMC_TO,
            (_, Found::Beyond) => max_mass >= SMC_TO,
        };
        holds &= ok;
    }
    Some(holds)
}

/// Claim 4 at one mass column of a plane: TJ's and ATJ's spread of RMSE norm over
/// the deviations each below SMC's. None when a run there did not finish.
fn claim4_holds(map: &Map, plane: &Plane, m: usize) -> Option<bool> {
    let spread = |kind| -> Option<f64> {
        let (_, lines) = plane.lines.iter().find(|(k, _)| *k == kind)?;
        let v: Vec<f64> = lines
            .iter()
            .map(|&l| map.kept[l + m])
            .map(|k| (k.status == Status::Ok).then_some(k.rmse_norm))
            .collect::<Option<_>>()?;
        let (lo, hi) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(*x), hi.max(*x))
            });
        Some(hi - lo)
    };
    let smc = spread(SMC)?;
    Some(spread(TJ)? < smc && spread(ATJ)? < smc)
}

/// A study's own verdicts on claims 4 and 5, which the report sets beside the
/// map's: read from the `summary.json` a `quadleg study` wrote, not run again.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyClaims {
    /// Where they were read, as the report names it.
    pub source: String,
    /// (text, verdict) of claim 4 and of claim 5.
    pub claim4: (String, Option<bool>),
    pub claim5: (String, Option<bool>),
    /// The study's mass sweep, which claim 5 is judged over.
    pub mass_sweep: Vec<f64>,
}

impl StudyClaims {
    /// `dir`/summary.json's claims; None when there is no such file.
    pub fn read(dir: &FsPath) -> Result<Option<Self>, Error> {
        let path = dir.join("summary.json");
        let text = match std::fs::read_to_string(&path) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            r => r.map_err(Error::io("read", &path))?,
        };
        let bad = |what: &str| Error::Summary {
            path: path.clone(),
            message: what.to_owned(),
        };
        let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| bad(&e.to_string()))?;
        let claim = |id: u64| -> Result<(String, Option<bool>), Error> {
            let c = v["claims"]
                .as_array()
                .and_then(|cs| cs.iter().find(|c| c["id"].as_u64() == Some(id)))
                .ok_or_else(|| bad(&format!("no claim {id}")))?;
            let text = c["text"]
                .as_str()
                .ok_or_else(|| bad("a claim without its text"))?;
            Ok((text.to_owned(), c["holds"].as_bool()))
        };
        let (claim4, claim5) = (claim(4)?, claim(5)?);
        let mass_sweep = v["scenario"]["mass_sweep"]
            .as_array()
            .and_then(|a| {
                a.iter()
                    .map(serde_json::Value::as_f64)
                    .collect::<Option<Vec<f64>>>()
            })
            .ok_or_else(|| bad("no scenario.mass_sweep"))?;
        Ok(Some(Self {
            source: path.display().to_string(),
            claim4,
            claim5,
            mass_sweep,
        }))
    }
}

fn verdict(h: Option<bool>) -> &'static str {
    match h {
        Some(true) => "holds",
        Some(false) => "does not hold",
        None => "not evaluated",
    }
}

fn report(map: &Map, planes: &[Plane], study: Option<&StudyClaims>) -> Result<String, Error> {
    let s = &map.scenario;
    let mut r = String::new();
    let _ = writeln!(
        r,
        "# Robustness map\n\n{} runs over the grid ({}), in `map.csv` and `map.parquet`; {} nominal runs for the boundaries' references and {} more by the boundary bisection. \
         A controller's boundary on a mass line is the smallest mass uncertainty at which its RMSE norm exceeds {} × that of its nominal run \
         (deviation {:?} mm, u = 0, the plane's parameters), or the run does not finish, bracketed to {} by bisection (`boundary.csv`).\n",
        s.len(),
        s.shape()
            .iter()
            .map(usize::to_string)
            .collect::<Vec<_>>()
            .join(" × "),
        map.references,
        map.bisection_runs(),
        s.boundary.factor,
        s.boundary.nominal_deviation_mm,
        pct(s.boundary.resolution),
    );
    let counts = |status| map.kept.iter().filter(|k| k.status == status).count();
    let _ = writeln!(
        r,
        "Runs that diverged: {}; runs that could not start: {}.\n",
        counts(Status::Diverged),
        counts(Status::Failed)
    );
    for (k, plane) in planes.iter().enumerate() {
        let _ = writeln!(r, "## {}\n", plane.title);
        if k < MAX_PLANES {
            let _ = writeln!(
                r,
                "![RMSE](figures/map_rmse_{k}.png)\n\n![energy](figures/map_energy_{k}.png)\n\nBlack cells: runs that did not finish. White line: the boundary.\n"
            );
        }
        let _ = writeln!(
            r,
            "### Where each controller stops working\n\n| controller | lines crossed | boundary min | median | max | lines beyond the grid |\n|---|---|---|---|---|---|"
        );
        for (kind, lines) in &plane.lines {
            let b: Vec<f64> = lines.iter().filter_map(|&l| boundary_of(map, l)).collect();
            let lo = b.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = b.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let beyond = lines
                .iter()
                .filter(|&&l| map.boundaries[l / s.line_len()].found == Found::Beyond)
                .count();
            let _ = writeln!(
                r,
                "| {kind} | {} of {} | {} | {} | {} | {beyond} |",
                b.len(),
                lines.len(),
                pct(lo),
                pct(median(b.clone())),
                pct(hi)
            );
        }
        let devs = s.deviation_mm.values();
        let _ = writeln!(
            r,
            "\n| deviation (mm) | {} |\n|---|{}",
            plane
                .lines
                .iter()
                .map(|(k, _)| k.name())
                .collect::<Vec<_>>()
                .join(" | "),
            "---|".repeat(plane.lines.len())
        );
        let every = (devs.len() / 10).max(1);
        for j in (0..devs.len()).step_by(every) {
            let cells: Vec<String> = plane
                .lines
                .iter()
                .map(|(_, lines)| {
                    let b = &map.boundaries[lines[j] / s.line_len()];
                    match b.found {
                        Found::Crossed => format!("{} – {}", pct(b.below), pct(b.above)),
                        Found::Beyond => format!("> {}", pct(b.below)),
                        Found::AtStart => format!("≤ {}", pct(b.above)),
                        Found::NoReference => "no reference".into(),
                    }
                })
                .collect();
            let _ = writeln!(r, "| {} | {} |", devs[j], cells.join(" | "));
        }
        let has_all = [SMC, TJ, ATJ]
            .iter()
            .all(|k| plane.lines.iter().any(|(c, _)| c == k));
        let _ = writeln!(r, "\n### Claims 4 and 5 over this plane\n");
        if !has_all {
            let _ = writeln!(
                r,
                "Not evaluated: the claims compare SMC, TJ and ATJ, and this map lacks one.\n"
            );
            continue;
        }
        let c5: Vec<Option<bool>> = (0..devs.len())
            .map(|j| {
                let lines: Vec<(ControllerKind, usize)> =
                    plane.lines.iter().map(|(k, l)| (*k, l[j])).collect();
                claim5_holds(map, &lines)
            })
            .collect();
        let c4: Vec<Option<bool>> = (0..s.line_len())
            .map(|m| claim4_holds(map, plane, m))
            .collect();
        let tally = |v: &[Option<bool>]| {
            let yes = v.iter().filter(|h| **h == Some(true)).count();
            let judged = v.iter().filter(|h| h.is_some()).count();
            (yes, judged)
        };
        let (y5, n5) = tally(&c5);
        let (y4, n4) = tally(&c4);
        let masses = s.mass_uncertainty.values();
        let held_at: Vec<String> = masses
            .iter()
            .zip(&c4)
            .filter(|(_, h)| **h == Some(true))
            .map(|(u, _)| pct(*u))
            .collect();
        let over_map = format!(
            "Over the map, claim 5 holds on **{y5} of {n5}** deviations judged: SMC's boundary within {}–{} and TJ's and ATJ's beyond {}. \
             Claim 4, with the spread taken over every deviation of this plane at each mass, holds at **{y4} of {n4}** masses judged{}.",
            pct(SMC_FROM),
            pct(SMC_TO),
            pct(SMC_TO),
            if held_at.is_empty() {
                String::new()
            } else if held_at.len() <= 12 {
                format!(" ({})", held_at.join(", "))
            } else {
                format!(" (from {} to {})", held_at[0], held_at[held_at.len() - 1])
            }
        );
        let _ = match study {
            Some(st) => writeln!(
                r,
                "- **Claim 5** ({}): the study in `{}` says it **{}** (mass {} at the nominal deviation).\n\
                 - **Claim 4** ({}): that study says it **{}** (its deviations at u = 0).\n\n{over_map}\n",
                st.claim5.0,
                st.source,
                verdict(st.claim5.1),
                st.mass_sweep
                    .iter()
                    .map(|u| pct(*u))
                    .collect::<Vec<_>>()
                    .join(", "),
                st.claim4.0,
                verdict(st.claim4.1),
            ),
            None => writeln!(
                r,
                "{over_map} No study's verdicts are set beside these: `quadleg map --study DIR` reads \
                 the `summary.json` that `quadleg study --out DIR` writes.\n"
            ),
        };
    }
    let _ = writeln!(
        r,
        "## Files\n\n- `map.csv`, `map.parquet`: one row per grid point (docs/map.md lists the columns).\n- `boundary.csv`: one row per mass line.\n- `figures/`: the heatmaps, as SVG and PNG."
    );
    Ok(r)
}

/// The heatmaps of the first [`MAX_PLANES`] planes: the RMSE norm's and the
/// energy's for each.
pub fn figures(map: &Map) -> Vec<Figure> {
    figures_of(map, &planes(map))
}

fn figures_of(map: &Map, planes: &[Plane]) -> Vec<Figure> {
    planes
        .iter()
        .take(MAX_PLANES)
        .enumerate()
        .flat_map(|(k, p)| [heatmap(map, p, k, false), heatmap(map, p, k, true)])
        .collect()
}

/// Writes `boundary.csv`, the heatmaps and `report.md` into `out`.
pub fn write(map: &Map, out: &FsPath, study: Option<&StudyClaims>) -> Result<(), Error> {
    let path = out.join("boundary.csv");
    std::fs::write(&path, boundaries_csv(map)).map_err(Error::io("write", &path))?;
    let planes = planes(map);
    let figures = figures_of(map, &planes);
    let dir = out.join("figures");
    std::fs::create_dir_all(&dir).map_err(Error::io("create", &dir))?;
    for f in &figures {
        f.save(&dir).map_err(|message| Error::Figure {
            name: f.stem.clone(),
            message,
        })?;
    }
    let path = out.join("report.md");
    std::fs::write(&path, report(map, &planes, study)?).map_err(Error::io("write", &path))?;
    Ok(())
}
