//! A robustness map's scenario, read from TOML (`scenarios/map.toml` is the
//! default), and the grid it spans.
//!
//! Every value outside the grid's own axes (controller, mass uncertainty, the
//! deviation's magnitude and direction) is named by its FMU parameter, so a
//! scenario means the same to `quadleg map` and to the Python package's workers,
//! which drive the FMU. `docs/map.md` states the format; the Python copy of the
//! grid's expansion is checked against [`MapScenario::points`] by a test.

use std::collections::BTreeMap;
use std::path::Path as FsPath;

use serde::{Deserialize, Serialize};

use crate::Error;
use crate::config::{Config, params};
use crate::control::ControllerKind;
use crate::study::scenario;

/// The default map scenario, shipped in the repository and compiled in.
pub const DEFAULT_MAP: &str = include_str!("../../../scenarios/map.toml");

/// The finest boundary resolution: far above a double's spacing near any mass
/// a map can take, so every bisection step narrows the bracket.
pub const MIN_RESOLUTION: f64 = 1e-9;

/// The most grid points one map may have: the map keeps 24 bytes per point for
/// its figures and boundaries (24 MB at the limit), and streams everything else.
pub const MAX_POINTS: usize = 1_000_000;

/// FMU parameters that a scenario may not set: the grid's own axes, and the
/// settings of the other plant modes, which a map does not use.
pub const RESERVED: [&str; 9] = [
    "controller",
    "plant",
    "mass_uncertainty",
    "deviation",
    "leg",
    "telemetry",
    "shm_timeout",
    "shm_spin",
    "max_step_ticks",
];

/// One axis: evenly spaced (`{ from, to, count }`) or listed (`{ values }`, or a
/// bare list).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Axis {
    /// `count` is signed so that a negative count is refused by its key path
    /// ([`Axis::check`]), not by serde's type name.
    Range {
        from: f64,
        to: f64,
        count: i64,
    },
    Values {
        values: Vec<f64>,
    },
    List(Vec<f64>),
}

/// By hand rather than `untagged`, which would let unknown keys through and
/// lose the reason a table does not fit.
impl<'de> Deserialize<'de> for Axis {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = Axis;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a list of numbers, { from, to, count } or { values }")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Axis, A::Error> {
                let mut values = Vec::new();
                while let Some(x) = seq.next_element()? {
                    values.push(x);
                }
                Ok(Axis::List(values))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Axis, A::Error> {
                use serde::de::Error;
                const FIELDS: &[&str] = &["from", "to", "count", "values"];
                let (mut from, mut to, mut count, mut values) = (None, None, None, None);
                while let Some(key) = map.next_key::<String>()? {
                    match key.as_str() {
                        "from" => from = Some(map.next_value()?),
                        "to" => to = Some(map.next_value()?),
                        "count" => count = Some(map.next_value::<Count>()?.0),
                        "values" => values = Some(map.next_value()?),
                        other => return Err(A::Error::unknown_field(other, FIELDS)),
                    }
                }
                match (from, to, count, values) {
                    (Some(from), Some(to), Some(count), None) => {
                        Ok(Axis::Range { from, to, count })
                    }
                    (None, None, None, Some(values)) => Ok(Axis::Values { values }),
                    _ => Err(A::Error::custom(
                        "an axis is { from, to, count } or { values }, not a mix or a part",
                    )),
                }
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// A range's number of points, as a scenario writes it: a whole number.
struct Count(i64);

impl<'de> Deserialize<'de> for Count {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Count;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a whole number of points")
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Count, E> {
                Ok(Count(v))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Count, E> {
                Ok(Count(i64::try_from(v).unwrap_or(i64::MAX)))
            }
        }
        d.deserialize_i64(Visitor)
    }
}

impl Axis {
    /// The axis's values. A range's i-th value is `from + (to − from)·i/(count − 1)`,
    /// in that order of operations, which the Python package repeats exactly.
    pub fn values(&self) -> Vec<f64> {
        match self {
            Self::Range { from, count: 1, .. } => vec![*from],
            Self::Range { from, to, count } => (0..(*count).max(0))
                .map(|i| from + (to - from) * i as f64 / (count - 1) as f64)
                .collect(),
            Self::Values { values } | Self::List(values) => values.clone(),
        }
    }

    fn check(&self, key: &str) -> Result<(), String> {
        if let Self::Range { from, to, count } = self {
            if *count < 1 {
                return Err(format!(
                    "`{key}.count` = {count}: an axis needs at least 1 point"
                ));
            }
            if *count > MAX_POINTS as i64 {
                return Err(format!(
                    "`{key}.count` = {count} is more than the limit of {MAX_POINTS} points"
                ));
            }
            for (name, x) in [("from", from), ("to", to)] {
                if !x.is_finite() {
                    return Err(format!("`{key}.{name}` = {x} is not a finite number"));
                }
            }
        }
        let values = self.values();
        if values.is_empty() {
            return Err(format!("`{key}`: the axis is empty"));
        }
        if let Some(x) = values.iter().find(|x| !x.is_finite()) {
            return Err(format!(
                "`{key}`: contains {x}, which is not a finite number"
            ));
        }
        Ok(())
    }
}

/// A value held fixed over the whole map: one number, or three for a vector.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Fixed {
    One(f64),
    Three([f64; 3]),
}

/// How a controller's boundary is found along each mass line.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BoundarySettings {
    /// The boundary is where the RMSE norm first exceeds `factor` × the nominal
    /// run's (claim 5's rule).
    pub factor: f64,
    /// The bisection stops when the bracket is this narrow, in mass uncertainty
    /// (at least [`MIN_RESOLUTION`]).
    pub resolution: f64,
    /// Where a controller's nominal run starts, in mm: its RMSE norm there at
    /// u = 0, with the plane's parameters, is the value the limit multiplies
    /// (the study's nominal run, Δ4, by default).
    pub nominal_deviation_mm: [f64; 3],
}

impl Default for BoundarySettings {
    fn default() -> Self {
        Self {
            factor: 2.0,
            resolution: 0.001,
            nominal_deviation_mm: [20.0, 4.0, -12.0],
        }
    }
}

/// A robustness map: controllers × parameter axes × directions × deviation
/// magnitudes × mass uncertainties, over one model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapScenario {
    /// Controllers, by name.
    pub controllers: Vec<String>,
    /// Mass uncertainty u, as a fraction.
    pub mass_uncertainty: Axis,
    /// The initial deviation's magnitude, in mm.
    pub deviation_mm: Axis,
    /// The initial deviation's directions; each is normalised.
    pub directions: Vec<[f64; 3]>,
    /// Further axes, by FMU parameter name (a vector's name sets its three elements).
    #[serde(default)]
    pub params: BTreeMap<String, Axis>,
    /// FMU parameters held fixed; every other keeps the model's default.
    #[serde(default)]
    pub fixed: BTreeMap<String, Fixed>,
    #[serde(default)]
    pub boundary: BoundarySettings,
    /// The axes' values, expanded once: a point is looked up for every run.
    #[serde(skip)]
    axes: std::sync::OnceLock<Axes>,
}

/// Every axis's values, outermost first.
#[derive(Clone, Debug, PartialEq)]
struct Axes {
    controllers: Vec<ControllerKind>,
    params: Vec<Vec<f64>>,
    directions: Vec<[f64; 3]>,
    deviation_mm: Vec<f64>,
    mass_uncertainty: Vec<f64>,
}

/// One grid point, everything a run needs besides the scenario's fixed model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Point {
    pub index: u64,
    pub controller: ControllerKind,
    /// The parameter axes' values, in the scenario's (sorted) key order.
    #[serde(serialize_with = "as_map")]
    pub params: Vec<(String, f64)>,
    /// The unit direction.
    pub direction: [f64; 3],
    pub deviation_mm: f64,
    /// The deviation as the model takes it, in m: `(deviation_mm · direction_i) · 1e-3`.
    pub deviation_m: [f64; 3],
    pub mass_uncertainty: f64,
}

impl Point {
    /// The deviation's components in mm.
    pub fn deviation_components_mm(&self) -> [f64; 3] {
        self.direction.map(|u| self.deviation_mm * u)
    }
}

/// `--plan` prints the parameters as a JSON object, name to value.
fn as_map<S: serde::Serializer>(params: &[(String, f64)], s: S) -> Result<S::Ok, S::Error> {
    s.collect_map(params.iter().map(|(k, v)| (k, v)))
}

/// A model's refusal of a value, named by the scenario's key.
fn keyed(key: &str, e: quadleg_core::Error) -> String {
    match e {
        quadleg_core::Error::Parameter { value, reason, .. } => {
            format!("`{key}` = {value}: {reason}")
        }
        e => format!("`{key}`: {e}"),
    }
}

/// Applies one `[fixed]` key to `config`; the message names the key.
fn set_fixed(config: &mut Config, name: &str, value: &Fixed) -> Result<(), String> {
    match *value {
        Fixed::One(x) => params::set_by_fmi_name(config, name, x),
        Fixed::Three(v) if !name.ends_with(']') => (0..3)
            .try_for_each(|i| params::set_by_fmi_name(config, &format!("{name}[{}]", i + 1), v[i])),
        Fixed::Three(_) => Err("an element takes one number".into()),
    }
    .map_err(|e| format!("`fixed.{name}`: {e}"))
}

/// `|d|`, with the sum of squares in a fixed order that the Python copy repeats.
fn norm(d: [f64; 3]) -> f64 {
    ((d[0] * d[0] + d[1] * d[1]) + d[2] * d[2]).sqrt()
}

/// `d / |d|`.
fn unit(d: [f64; 3]) -> [f64; 3] {
    let n = norm(d);
    d.map(|x| x / n)
}

/// A direction must have a length that is a positive, finite double.
fn check_direction(key: &str, d: [f64; 3]) -> Result<(), String> {
    let n = norm(d);
    if d.iter().all(|x| x.is_finite()) && n.is_finite() && n > 0.0 {
        Ok(())
    } else {
        Err(format!(
            "`{key}`: {d:?} has no direction: its length is not a positive finite number"
        ))
    }
}

impl MapScenario {
    /// The shipped default map (`scenarios/map.toml`).
    pub fn default_map() -> Self {
        Self::from_toml(DEFAULT_MAP, "scenarios/map.toml").expect("the shipped map parses")
    }

    /// Parses and validates a map scenario; `origin` names it in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, Error> {
        scenario::parse_checked(text, origin, Self::validate)
    }

    pub fn from_file(path: &FsPath) -> Result<Self, Error> {
        Self::from_toml(&scenario::read(path)?, &path.display().to_string())
    }

    pub fn controller_kinds(&self) -> Vec<ControllerKind> {
        self.axes().controllers.clone()
    }

    /// The model every point starts from: the defaults with `fixed` applied.
    pub fn base_config(&self) -> Result<Config, quadleg_core::Error> {
        let mut config = Config::default();
        for (name, value) in &self.fixed {
            set_fixed(&mut config, name, value).map_err(quadleg_core::Error::Config)?;
        }
        Ok(config)
    }

    /// The nominal run of `point`'s controller and parameters: the boundary's
    /// reference, at the nominal deviation (in m as the study takes it) and u = 0.
    pub fn reference(&self, point: &Point) -> Point {
        let d = self.boundary.nominal_deviation_mm;
        Point {
            direction: unit(d),
            deviation_mm: norm(d),
            deviation_m: d.map(|x| x * 1e-3),
            mass_uncertainty: 0.0,
            ..point.clone()
        }
    }

    /// The model of one point.
    pub fn config_for(&self, base: &Config, point: &Point) -> Config {
        let mut config = base.clone();
        for (name, value) in &point.params {
            params::set_by_fmi_name(&mut config, name, *value).expect("validated");
        }
        config.initial_deviation = point.deviation_m.into();
        config.plant.mass_uncertainty = point.mass_uncertainty;
        config
    }

    fn axes(&self) -> &Axes {
        self.axes.get_or_init(|| Axes {
            controllers: self
                .controllers
                .iter()
                .map(|c| c.parse().expect("validated"))
                .collect(),
            params: self.params.values().map(Axis::values).collect(),
            directions: self.directions.iter().copied().map(unit).collect(),
            deviation_mm: self.deviation_mm.values(),
            mass_uncertainty: self.mass_uncertainty.values(),
        })
    }

    /// The number of points in each dimension, outermost first: controllers, each
    /// parameter axis, directions, deviation magnitudes, mass uncertainties.
    pub fn shape(&self) -> Vec<usize> {
        let axes = self.axes();
        let mut shape = vec![self.controllers.len()];
        shape.extend(axes.params.iter().map(Vec::len));
        shape.push(axes.directions.len());
        shape.push(axes.deviation_mm.len());
        shape.push(axes.mass_uncertainty.len());
        shape
    }

    /// How many points the grid has, saturating.
    pub fn len(&self) -> usize {
        self.shape()
            .into_iter()
            .fold(1usize, |n, k| n.saturating_mul(k))
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Points in a mass line: consecutive indices share everything but the mass.
    pub fn line_len(&self) -> usize {
        self.axes().mass_uncertainty.len()
    }

    /// The grid point at `index` (mass innermost, controller outermost).
    pub fn point(&self, index: u64) -> Point {
        let shape = self.shape();
        let mut rest = index as usize;
        let mut at = vec![0; shape.len()];
        for (slot, n) in at.iter_mut().zip(&shape).rev() {
            *slot = rest % n;
            rest /= n;
        }
        let axes = self.axes();
        let params: Vec<(String, f64)> = self
            .params
            .keys()
            .zip(&axes.params)
            .zip(&at[1..])
            .map(|((name, values), &i)| (name.clone(), values[i]))
            .collect();
        let n = shape.len();
        let direction = axes.directions[at[n - 3]];
        let deviation_mm = axes.deviation_mm[at[n - 2]];
        Point {
            index,
            controller: axes.controllers[at[0]],
            params,
            direction,
            deviation_mm,
            deviation_m: direction.map(|u| (deviation_mm * u) * 1e-3),
            mass_uncertainty: axes.mass_uncertainty[at[n - 1]],
        }
    }

    /// Every point, in index order.
    pub fn points(&self) -> impl Iterator<Item = Point> + '_ {
        (0..self.len() as u64).map(|i| self.point(i))
    }

    fn validate(&self) -> Result<(), String> {
        if self.controllers.is_empty() {
            return Err("`controllers` must name at least one controller".into());
        }
        for c in &self.controllers {
            c.parse::<ControllerKind>()
                .map_err(|e| format!("`controllers`: {e}"))?;
        }
        self.mass_uncertainty.check("mass_uncertainty")?;
        if let Some(u) = self
            .mass_uncertainty
            .values()
            .into_iter()
            .find(|u| *u <= -1.0)
        {
            return Err(format!(
                "`mass_uncertainty`: {u} is out of range: the plant's masses are nominal × (1 + u), so u must exceed −1"
            ));
        }
        self.deviation_mm.check("deviation_mm")?;
        // Increasing, so that a mass line is a bisection's bracket and a heatmap's
        // cells do not overlap.
        for (key, axis) in [
            ("mass_uncertainty", &self.mass_uncertainty),
            ("deviation_mm", &self.deviation_mm),
        ] {
            if let Some(w) = axis.values().windows(2).find(|w| w[1] <= w[0]) {
                return Err(format!(
                    "`{key}`: the values must increase, but {} follows {}",
                    w[1], w[0]
                ));
            }
        }
        if self.directions.is_empty() {
            return Err("`directions`: the axis is empty".into());
        }
        for d in &self.directions {
            check_direction("directions", *d)?;
        }
        let reserved = |name: &str, table: &str| {
            let base = name.split('[').next().unwrap_or(name);
            if RESERVED.contains(&base) {
                Err(format!(
                    "`{table}.{name}`: the map sets `{base}` itself, or does not use it"
                ))
            } else {
                Ok(())
            }
        };
        // Each FMU variable is set by one key at most, so no order of applying
        // them can matter (the Python side applies them in file order).
        let mut set_by: BTreeMap<String, String> = BTreeMap::new();
        let keys = self.fixed.keys().map(|k| ("fixed", k));
        for (table, name) in keys.chain(self.params.keys().map(|k| ("params", k))) {
            reserved(name, table)?;
            let key = format!("{table}.{name}");
            for element in params::fmi_elements(name).map_err(|e| format!("`{key}`: {e}"))? {
                if let Some(other) = set_by.insert(element.clone(), key.clone()) {
                    return Err(format!(
                        "`{key}`: sets `{element}`, which `{other}` sets too"
                    ));
                }
            }
        }
        for (name, axis) in &self.params {
            axis.check(&format!("params.{name}"))?;
        }
        let len = self.len();
        if len > MAX_POINTS {
            let mut keys = vec!["`controllers`".to_owned()];
            keys.extend(self.params.keys().map(|k| format!("`params.{k}`")));
            keys.extend(["`directions`", "`deviation_mm`", "`mass_uncertainty`"].map(String::from));
            return Err(format!(
                "the grid has {len} points, more than the limit of {MAX_POINTS} ({}); split it into several maps",
                keys.join(" × ")
            ));
        }
        // Each key alone first, so that a bad value is named by its own key.
        for (name, value) in &self.fixed {
            let mut config = Config::default();
            set_fixed(&mut config, name, value)?;
            config
                .validate()
                .map_err(|e| keyed(&format!("fixed.{name}"), e))?;
        }
        let base = self.base_config().map_err(|e| e.to_string())?;
        base.validate()
            .map_err(|e| format!("`fixed` (the keys together): {e}"))?;
        for (name, axis) in &self.params {
            let key = format!("params.{name}");
            for x in axis.values() {
                let mut config = base.clone();
                params::set_by_fmi_name(&mut config, name, x)
                    .map_err(|e| format!("`{key}`: {e}"))?;
                config.validate().map_err(|e| keyed(&key, e))?;
            }
        }
        if !(self.boundary.factor.is_finite() && self.boundary.factor > 1.0) {
            return Err(format!(
                "`boundary.factor` = {}: must be a finite number above 1",
                self.boundary.factor
            ));
        }
        check_direction(
            "boundary.nominal_deviation_mm",
            self.boundary.nominal_deviation_mm,
        )?;
        if !(self.boundary.resolution.is_finite() && self.boundary.resolution >= MIN_RESOLUTION) {
            return Err(format!(
                "`boundary.resolution` = {}: must be a finite number of at least {}",
                crate::numbers::plain(self.boundary.resolution),
                crate::numbers::plain(MIN_RESOLUTION)
            ));
        }
        Ok(())
    }
}
