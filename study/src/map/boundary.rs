//! Where a controller stops working along one mass line: the smallest mass
//! uncertainty at which its RMSE norm exceeds `factor` × its nominal run's
//! (claim 5's rule), bracketed by bisection to the scenario's resolution.
//!
//! The grid brackets the crossing first: the first grid mass past the limit, and
//! the one before it. Bisection then narrows that bracket only, so it
//! finds the first crossing the grid can see; a line that crosses and comes back
//! between two grid masses looks to it like a line that never crossed there.

use serde::Serialize;

use super::row::{Row, Status};
use super::scenario::{MapScenario, Point};

/// What the map keeps of each run for its figures and boundaries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kept {
    pub status: Status,
    pub rmse_norm: f64,
    pub energy: f64,
}

impl Kept {
    pub fn of(row: &Row) -> Self {
        Self {
            status: row.status,
            rmse_norm: row.outcome.rmse_norm,
            energy: row.outcome.energy,
        }
    }

    /// Whether this run counts as past the boundary: it did not finish, or its
    /// RMSE norm exceeds `limit`.
    pub fn exceeds(&self, limit: f64) -> bool {
        self.status != Status::Ok || self.rmse_norm > limit
    }
}

/// How a line's search ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Found {
    /// The limit is crossed between `below` and `above`.
    Crossed,
    /// Already past the limit at the line's smallest mass, `above`.
    AtStart,
    /// No grid mass up to `below`, the largest, exceeds the limit.
    Beyond,
    /// The nominal run did not finish, so the line has no limit.
    NoReference,
}

/// One mass line's boundary.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Boundary {
    /// The line's point at its smallest mass.
    pub line: Point,
    pub found: Found,
    /// The nominal run's RMSE norm, and the limit, `factor` × it.
    pub reference: f64,
    pub limit: f64,
    /// The largest mass uncertainty known to stay within the limit (NaN if none).
    pub below: f64,
    /// The smallest known to exceed it (NaN if none).
    pub above: f64,
    /// Runs the bisection added to the grid's.
    pub runs: usize,
}

/// One line's search: finished, or a bracket that bisection narrows.
#[derive(Clone, Debug)]
pub enum Search {
    Done(Boundary),
    /// The limit is crossed in (below, above]; `at` is the line's point at u = 0.
    Bracket {
        boundary: Boundary,
        at: Point,
    },
}

impl Search {
    /// The line whose first point is `first`, from the grid's runs along it
    /// (`kept`, in the mass axis's order) and the nominal run `reference`:
    /// done if the grid decides it, else the grid's bracket of the crossing.
    pub fn start(scenario: &MapScenario, first: &Point, kept: &[Kept], reference: &Kept) -> Self {
        let limit = scenario.boundary.factor * reference.rmse_norm;
        let mut ascending: Vec<(f64, Kept)> = scenario
            .mass_uncertainty
            .values()
            .into_iter()
            .zip(kept.iter().copied())
            .collect();
        ascending.sort_by(|a, b| a.0.total_cmp(&b.0));
        let at = Point {
            mass_uncertainty: ascending[0].0,
            ..first.clone()
        };
        let boundary = |found, below, above| Boundary {
            line: at.clone(),
            found,
            reference: reference.rmse_norm,
            limit,
            below,
            above,
            runs: 0,
        };
        if reference.status != Status::Ok {
            return Self::Done(boundary(Found::NoReference, f64::NAN, f64::NAN));
        }
        let Some(j) = ascending.iter().position(|(_, k)| k.exceeds(limit)) else {
            return Self::Done(boundary(
                Found::Beyond,
                ascending[ascending.len() - 1].0,
                f64::NAN,
            ));
        };
        if j == 0 {
            return Self::Done(boundary(Found::AtStart, f64::NAN, ascending[0].0));
        }
        let (below, above) = (ascending[j - 1].0, ascending[j].0);
        Self::Bracket {
            boundary: boundary(Found::Crossed, below, above),
            at: at.clone(),
        }
    }

    /// The point to run next, if the bracket is still wider than `resolution`
    /// and its midpoint is a double between its ends.
    pub fn next(&self, resolution: f64) -> Option<Point> {
        let Self::Bracket { boundary: b, at } = self else {
            return None;
        };
        let mid = b.below + (b.above - b.below) / 2.0;
        // Doubles too close to split: the bracket is as narrow as it can be.
        (b.above - b.below > resolution && mid > b.below && mid < b.above).then(|| Point {
            mass_uncertainty: mid,
            ..at.clone()
        })
    }

    /// Narrows the bracket by the run at `next()`'s point.
    pub fn narrow(&mut self, mid: f64, run: &Kept) {
        if let Self::Bracket { boundary: b, .. } = self {
            b.runs += 1;
            if run.exceeds(b.limit) {
                b.above = mid;
            } else {
                b.below = mid;
            }
        }
    }

    pub fn boundary(self) -> Boundary {
        match self {
            Self::Done(b) | Self::Bracket { boundary: b, .. } => b,
        }
    }
}

/// Every line's boundary: the bisection's rounds run the next point of every
/// open line together (`run` takes a round's points, in order), so they fill
/// the batch lanes and the cores.
pub fn find_all(
    scenario: &MapScenario,
    mut searches: Vec<Search>,
    mut run: impl FnMut(Vec<Point>) -> Vec<Row>,
) -> Vec<Boundary> {
    loop {
        let next: Vec<(usize, Point)> = searches
            .iter()
            .enumerate()
            .filter_map(|(i, s)| s.next(scenario.boundary.resolution).map(|p| (i, p)))
            .collect();
        if next.is_empty() {
            return searches.into_iter().map(Search::boundary).collect();
        }
        let (lines, points): (Vec<usize>, Vec<Point>) = next.into_iter().unzip();
        let mids: Vec<f64> = points.iter().map(|p| p.mass_uncertainty).collect();
        for ((line, mid), row) in lines.into_iter().zip(mids).zip(run(points)) {
            searches[line].narrow(mid, &Kept::of(&row));
        }
    }
}
