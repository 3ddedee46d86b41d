//! A run as a ROS 2 bag: `runs/<run>.mcap` beside its CSV (`quadleg study --mcap`).
//!
//! Each tick k of the run is one sample with the values the controller FMU
//! (plant = embedded) outputs at t_k, and so the values its telemetry carries:
//! the state at t_k, the torque and gains held over the period before t_k
//! (τ_{k−1}; zero at t_0), and the metrics over [0, t_k]. The CSV's row k has
//! τ_k, the command computed at t_k, instead. Messages are logged and stamped at
//! t_k itself, from 0.

use std::fs;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use quadleg_core::metrics::Metrics;
use quadleg_leg::Vec3;
use quadleg_msgs::Telemetry;
use quadleg_ros2::topics::STUDY_LEG;
use quadleg_ros2::{Options, Recorder};

use super::results::Run;
use crate::Error;

/// The recording of the run whose CSV is `csv`: the same path, ending `.mcap`.
pub fn mcap_path(csv: &str) -> PathBuf {
    Path::new(csv).with_extension("mcap")
}

/// The run's samples as the FMU outputs them at each t_k, with `io_delay` the
/// run's: the metrics are replayed tick by tick in the closed loop's order
/// (observe t_k, then the torque held over the next period), so they are its
/// numbers bit for bit.
pub fn samples(run: &Run, io_delay: u32) -> impl Iterator<Item = Telemetry> + '_ {
    let controller = run.record.controller;
    let mut metrics = Metrics::default();
    let mut previous: Option<&quadleg_core::Sample> = None;
    run.samples.iter().map(move |s| {
        metrics.observe(s.t, &s.e, &s.q);
        let summary = metrics.summary();
        let held = previous.map_or((Vec3::zeros(), Vec3::zeros(), Vec3::zeros()), |p| {
            (p.tau, p.kp, p.kd)
        });
        let applied = match (io_delay, previous) {
            (0, _) => s.tau,
            (_, Some(p)) => p.tau,
            (_, None) => Vec3::zeros(),
        };
        metrics.apply(&applied);
        previous = Some(s);
        // The FMU outputs at t_k the torque and gains held over the period
        // before it, beside the metrics so far.
        let outputs = quadleg_core::Sample {
            tau: held.0,
            kp: held.1,
            kd: held.2,
            ..*s
        };
        quadleg_core::telemetry::record(controller, &outputs, &summary)
    })
}

/// A time in seconds as whole nanoseconds.
fn nanos(t: f64) -> u64 {
    (t * 1e9).round() as u64
}

/// Writes `run` as a ROS 2 bag at `path`, with the URDF on `/robot_description`.
pub fn write_mcap(run: &Run, io_delay: u32, path: &Path) -> Result<(), Error> {
    let fail = |e: &dyn std::fmt::Display| Error::Recording {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let file = fs::File::create(path).map_err(|e| fail(&e))?;
    let options = Options {
        library: concat!("quadleg ", env!("CARGO_PKG_VERSION")),
        robot_description: Some(quadleg_ros2::URDF),
        ..Options::default()
    };
    let mut recorder =
        Recorder::new(BufWriter::with_capacity(1 << 16, file), &options).map_err(|e| fail(&e))?;
    for s in samples(run, io_delay) {
        recorder
            .write(STUDY_LEG, &s, nanos(s.t))
            .map_err(|e| fail(&e))?;
    }
    let w = recorder.finish().map_err(|e| fail(&e))?;
    w.into_inner().map_err(|e| fail(&e.into_error()))?;
    Ok(())
}
