//! Timing per tick, in histograms (`hdrhistogram`), printed as a table and
//! written as JSON (`--stats FILE`).

use hdrhistogram::Histogram;
use serde_json::{Value, json};

/// One latency's distribution, in ns, up to 10 s with 3 significant digits.
pub struct Timing(Histogram<u64>);

impl Default for Timing {
    fn default() -> Self {
        Self(Histogram::new_with_bounds(1, 10_000_000_000, 3).expect("valid bounds"))
    }
}

impl Timing {
    pub fn record(&mut self, ns: u64) {
        self.0.saturating_record(ns.max(1));
    }

    fn us(&self, q: f64) -> f64 {
        if self.0.is_empty() {
            0.0
        } else {
            self.0.value_at_quantile(q) as f64 / 1e3
        }
    }

    pub fn max_us(&self) -> f64 {
        if self.0.is_empty() {
            0.0
        } else {
            self.0.max() as f64 / 1e3
        }
    }

    pub fn json(&self) -> Value {
        json!({
            "p50": self.us(0.5),
            "p99": self.us(0.99),
            "p999": self.us(0.999),
            "max": self.max_us(),
            "count": self.0.len(),
        })
    }

    /// The histogram as (upper bound µs, count) buckets of `width_us`, for plots.
    pub fn buckets(&self, width_us: u64) -> Vec<(f64, u64)> {
        if self.0.is_empty() {
            return Vec::new();
        }
        self.0
            .iter_linear(width_us * 1000)
            .map(|v| {
                (
                    v.value_iterated_to() as f64 / 1e3,
                    v.count_since_last_iteration(),
                )
            })
            .collect()
    }

    fn row(&self, name: &str) -> String {
        format!(
            "  {name:<17} {:>9.1} {:>9.1} {:>9.1} {:>9.1}",
            self.us(0.5),
            self.us(0.99),
            self.us(0.999),
            self.max_us()
        )
    }
}

/// Per-leg results at the end of the run.
#[derive(Clone, Debug, Default)]
pub struct LegResult {
    pub leg: String,
    /// Periods whose command the plant saw miss its deadline, over this run.
    pub misses: u64,
    /// Periods whose torque the plant clipped, over this run.
    pub saturations: u64,
    pub rmse: [f64; 3],
    pub rmse_norm: f64,
    pub energy: f64,
    /// Telemetry samples that could not be published.
    pub telemetry_failures: u64,
}

/// Everything `--stats` writes.
#[derive(Default)]
pub struct Stats {
    pub ticks: u64,
    /// Commands the runner itself sent after the plant's deadline.
    pub late_sends: u64,
    pub wake: Timing,
    pub command: Timing,
    pub compute: Timing,
    pub legs: Vec<LegResult>,
    /// What the OS granted and refused, and how the runner waited.
    pub setup: Value,
}

impl Stats {
    pub fn misses(&self) -> u64 {
        self.legs.iter().map(|l| l.misses).sum()
    }

    pub fn table(&self) -> String {
        let mut s = format!(
            "quadleg-run: {} ticks, {} leg{}, {} misses (the plant's count; {} commands sent late by the runner's clock)\n  {:<17} {:>9} {:>9} {:>9} {:>9}   (µs)\n",
            self.ticks,
            self.legs.len(),
            if self.legs.len() == 1 { "" } else { "s" },
            self.misses(),
            self.late_sends,
            "",
            "p50",
            "p99",
            "p99.9",
            "max"
        );
        for (name, t) in [
            ("wake-up latency", &self.wake),
            ("command latency", &self.command),
            ("compute", &self.compute),
        ] {
            s.push_str(&t.row(name));
            s.push('\n');
        }
        for l in &self.legs {
            s.push_str(&format!(
                "  leg {}: {} misses, {} saturated, rmse {:.6e} / {:.6e} / {:.6e} m (norm {:.6e} m), energy {:.6e} J\n",
                l.leg, l.misses, l.saturations, l.rmse[0], l.rmse[1], l.rmse[2], l.rmse_norm, l.energy
            ));
        }
        if self.misses() > 0 {
            s.push_str("  misses: `quadleg-run --check` names what this machine lacks; docs/deploy.md, \"Finding late wake-ups\", shows how to trace them\n");
        }
        s
    }

    pub fn json(&self) -> Value {
        json!({
            "ticks": self.ticks,
            "misses": self.misses(),
            "late_sends": self.late_sends,
            "wake_latency_us": self.wake.json(),
            "command_latency_us": self.command.json(),
            "compute_us": self.compute.json(),
            "wake_latency_histogram_us": self.wake.buckets(5),
            "legs": self.legs.iter().map(|l| json!({
                "leg": l.leg,
                "misses": l.misses,
                "saturations": l.saturations,
                "rmse": l.rmse,
                "rmse_norm": l.rmse_norm,
                "energy": l.energy,
                "telemetry_failures": l.telemetry_failures,
            })).collect::<Vec<_>>(),
            "setup": self.setup,
        })
    }
}
