//! The one conversion from a tick of the closed loop to its telemetry record,
//! which the FMU publishes and the study records: both write the same record
//! for the same tick.

use quadleg_msgs::Telemetry;

use crate::metrics::Summary;
use crate::{ControllerKind, Sample};

/// The record of `sample` with the metrics `summary` so far. Its `seq` is the
/// tick; a publisher numbers its own samples instead.
pub fn record(controller: ControllerKind, sample: &Sample, summary: &Summary) -> Telemetry {
    Telemetry {
        controller: controller.code() as u32,
        seq: sample.k,
        tick: sample.k,
        t: sample.t,
        q: sample.q.into(),
        qd: sample.qd.into(),
        p: sample.p.into(),
        p_d: sample.p_d.into(),
        e: sample.e.into(),
        tau: sample.tau.into(),
        kp: sample.kp.into(),
        kd: sample.kd.into(),
        rmse: summary.rmse.into(),
        rmse_norm: summary.rmse_norm,
        energy: summary.energy,
        ..Telemetry::default()
    }
}
