//! The robustness map (`quadleg map`, docs/map.md): a grid of closed-loop runs
//! beyond the paper's sweep, streamed to a table, with each controller's boundary
//! along every mass line, heatmaps and a report on claims 4 and 5.
//!
//! Memory stays bounded: runs go in batches to the table on disk, and of each run
//! the map keeps only a [`boundary::Kept`] (24 bytes) for the figures.

pub mod boundary;
pub mod report;
pub mod row;
pub mod scenario;
pub mod table;

use std::path::Path as FsPath;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

pub use boundary::{Boundary, Found, Kept};
pub use report::StudyClaims;
pub use row::{Engine, Outcome, Row, Status};
pub use scenario::{MapScenario, Point};

use crate::Error;
use crate::batch;
use crate::config::Config;
use crate::output_dir::Output;

/// Runs per batch: enough to keep both cores busy between writes.
const BATCH: usize = 512;

/// A finished map: what the figures and the report read.
pub struct Map {
    pub scenario: MapScenario,
    /// One per grid point, in index order.
    pub kept: Vec<Kept>,
    /// One per mass line, in index order.
    pub boundaries: Vec<Boundary>,
    /// The nominal runs the boundaries' limits come from, one per controller and plane.
    pub references: usize,
}

impl Map {
    /// The runs the boundaries' bisection added, beyond the grid and the nominal runs.
    pub fn bisection_runs(&self) -> usize {
        self.boundaries.iter().map(|b| b.runs).sum()
    }

    /// The runs beyond the grid's: the nominal runs and the bisection's.
    pub fn extra_runs(&self) -> usize {
        self.references + self.bisection_runs()
    }
}

/// The map's top-level entries in its output directory.
pub const ENTRIES: [&str; 5] = [
    "map.csv",
    "map.parquet",
    "boundary.csv",
    "report.md",
    "figures",
];

fn bar(progress: bool, len: usize, prefix: &'static str) -> ProgressBar {
    let bar = if progress {
        ProgressBar::new(len as u64).with_style(
            ProgressStyle::with_template(
                "{prefix} [{bar:30}] {pos}/{len} {msg} {elapsed} (eta {eta})",
            )
            .expect("a valid template")
            .progress_chars("=> "),
        )
    } else {
        ProgressBar::hidden()
    };
    bar.set_prefix(prefix);
    bar
}

/// The rows of the points `range`, run in parallel, in index order.
pub fn rows(scenario: &MapScenario, range: std::ops::Range<u64>) -> Result<Vec<Row>, Error> {
    let base = scenario.base_config()?;
    Ok(range
        .into_par_iter()
        .map(|i| {
            let point = scenario.point(i);
            row::run_point(scenario, &base, point)
        })
        .collect())
}

/// The rows of `points`, in their order, on every core: neighbours, which share
/// their ticks and substeps, go as the lanes of one batch. `done(n)` hears of
/// each batch's n rows.
fn run_points(
    scenario: &MapScenario,
    base: &Config,
    points: Vec<Point>,
    engine: Engine,
    done: impl Fn(usize) + Sync,
) -> Vec<Row> {
    let mut points = points.into_iter().peekable();
    let mut groups = Vec::new();
    while points.peek().is_some() {
        groups.push(points.by_ref().take(batch::LANES).collect::<Vec<Point>>());
    }
    groups
        .into_par_iter()
        .flat_map_iter(|group| {
            let runs = group
                .into_iter()
                .map(|p| (scenario.config_for(base, &p), p))
                .collect();
            let rows = row::run_many(runs, engine);
            done(rows.len());
            rows
        })
        .collect()
}

/// Runs every grid point with `engine`, handing each batch of rows (in index
/// order) to `write`, then finds every line's boundary.
pub fn run(
    scenario: &MapScenario,
    progress: bool,
    engine: Engine,
    mut write: impl FnMut(&[Row]) -> Result<(), Error>,
) -> Result<Map, Error> {
    let base = scenario.base_config()?;
    let len = scenario.len() as u64;
    let runs = bar(progress, len as usize, "map");
    runs.set_message("runs");
    let mut kept = Vec::with_capacity(len as usize);
    let mut start = 0;
    while start < len {
        let end = (start + BATCH as u64).min(len);
        let points = (start..end).map(|i| scenario.point(i)).collect();
        let batch = run_points(scenario, &base, points, engine, |n| runs.inc(n as u64));
        write(&batch)?;
        kept.extend(batch.iter().map(Kept::of));
        start = end;
    }
    runs.finish_and_clear();
    bound(scenario, kept, progress, engine)
}

/// The map of a grid whose runs are already done, `kept` in index order: the
/// nominal runs and every line's boundary, whose bisection runs with `engine`.
pub fn bound(
    scenario: &MapScenario,
    kept: Vec<Kept>,
    progress: bool,
    engine: Engine,
) -> Result<Map, Error> {
    let base = scenario.base_config()?;
    let line = scenario.line_len();
    // One nominal run per controller and plane: a plane's lines are contiguous.
    let per_plane = line * scenario.deviation_mm.values().len();
    let nominal: Vec<Point> = (0..kept.len() / per_plane)
        .map(|p| scenario.reference(&scenario.point((p * per_plane) as u64)))
        .collect();
    let references: Vec<Kept> = run_points(scenario, &base, nominal, engine, |_| ())
        .iter()
        .map(Kept::of)
        .collect();
    let lines = bar(progress, 0, "boundaries");
    lines.set_message("bisection runs");
    let searches = kept
        .chunks(line)
        .enumerate()
        .map(|(l, kept)| {
            let first = scenario.point((l * line) as u64);
            boundary::Search::start(scenario, &first, kept, &references[l * line / per_plane])
        })
        .collect();
    let boundaries = boundary::find_all(scenario, searches, |points| {
        lines.inc_length(points.len() as u64);
        run_points(scenario, &base, points, engine, |n| lines.inc(n as u64))
    });
    lines.finish_and_clear();
    Ok(Map {
        scenario: scenario.clone(),
        references: references.len(),
        kept,
        boundaries,
    })
}

/// `quadleg map --table FILE`: the boundaries, figures and report of a table
/// that was computed elsewhere (`python -m quadleg map` on a Dask cluster),
/// written into `out` with the table itself (and its `.parquet` twin, if there
/// is one beside it). The table must be this scenario's, row for row.
pub fn report_table(
    scenario: &MapScenario,
    table: &FsPath,
    out: &FsPath,
    progress: bool,
    engine: Engine,
    study: Option<&StudyClaims>,
) -> Result<Map, Error> {
    let output = Output::begin(out, "map", &ENTRIES)?;
    let kept = table::read_kept(scenario, table)?;
    let dir = output.dir();
    let copy = |from: &FsPath, name: &str| {
        std::fs::copy(from, dir.join(name))
            .map(|_| ())
            .map_err(Error::io("copy the table", from))
    };
    copy(table, "map.csv")?;
    let parquet = table.with_extension("parquet");
    if parquet.is_file() {
        copy(&parquet, "map.parquet")?;
    }
    let map = bound(scenario, kept, progress, engine)?;
    report::write(&map, dir, study)?;
    output.commit()?;
    Ok(map)
}

/// `quadleg map`: runs the map into `out` (replacing an earlier map there, and
/// nothing else) and writes the table, the boundaries, the figures and the
/// report, which sets `study`'s verdicts on claims 4 and 5 beside the map's.
pub fn run_to(
    scenario: &MapScenario,
    out: &FsPath,
    progress: bool,
    engine: Engine,
    study: Option<&StudyClaims>,
) -> Result<Map, Error> {
    let output = Output::begin(out, "map", &ENTRIES)?;
    let mut table = table::TableWriter::create(output.dir(), scenario)?;
    let map = run(scenario, progress, engine, |rows| table.write(rows))?;
    table.finish()?;
    report::write(&map, output.dir(), study)?;
    output.commit()?;
    Ok(map)
}
