//! Where a controller stops working along one mass line: the smallest mass
//! uncertainty at which its RMSE norm exceeds `factor` × its nominal run's
//! (claim 5's rule), bracketed by bisection to the scenario's resolution.
//!
//! The grid brackets the crossing first: the first grid mass past the limit, and
//! the one before it. Bisection then narrows that bracket only, so it
//! finds the first crossing the grid can see; a line that crosses and comes back
//! between two grid masses looks to it like a line that never crossed there.

use serde::Serialize;

use super::row::{self, Row, Status};
use super::scenario::{MapScenario, Point};
use crate::config::Config;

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

/// The boundary of the mass line whose first point is `first`, from the grid's
/// runs along it (`kept`, in the mass axis's order) and the nominal run
/// `reference`, bisecting with new runs.
pub fn find(
    scenario: &MapScenario,
    base: &Config,
    first: &Point,
    kept: &[Kept],
    reference: &Kept,
) -> Boundary {
    let at = |u: f64| Point {
        mass_uncertainty: u,
        ..first.clone()
    };
    let limit = scenario.boundary.factor * reference.rmse_norm;
    let mut ascending: Vec<(f64, Kept)> = scenario
        .mass_uncertainty
        .values()
        .into_iter()
        .zip(kept.iter().copied())
        .collect();
    ascending.sort_by(|a, b| a.0.total_cmp(&b.0));
    let boundary = |found, below, above, runs| Boundary {
        line: at(ascending[0].0),
        found,
        reference: reference.rmse_norm,
        limit,
        below,
        above,
        runs,
    };
    if reference.status != Status::Ok {
        return boundary(Found::NoReference, f64::NAN, f64::NAN, 0);
    }
    let Some(j) = ascending.iter().position(|(_, k)| k.exceeds(limit)) else {
        return boundary(Found::Beyond, ascending[ascending.len() - 1].0, f64::NAN, 0);
    };
    if j == 0 {
        return boundary(Found::AtStart, f64::NAN, ascending[0].0, 0);
    }
    let (mut below, mut above) = (ascending[j - 1].0, ascending[j].0);
    let mut runs = 0;
    while above - below > scenario.boundary.resolution {
        let mid = below + (above - below) / 2.0;
        // Doubles too close to split: the bracket is as narrow as it can be.
        if mid <= below || mid >= above {
            break;
        }
        runs += 1;
        let row = row::run_point(scenario, base, at(mid));
        if Kept::of(&row).exceeds(limit) {
            above = mid;
        } else {
            below = mid;
        }
    }
    boundary(Found::Crossed, below, above, runs)
}
