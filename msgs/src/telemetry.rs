//! Controller → anyone: one sample per control tick (`quadleg/<leg>/telemetry`).
//! The only sample type: the recorder, the ROS 2 encoder, the bridge's wire
//! format and the study all read this struct.

use crate::layout::{Field, Layout, Scalar};

crate::message! {
    /// One leg's sample at one control tick, as the controller outputs it.
    #[type_name("quadleg::Telemetry.v1")]
    #[direction("controller → readers, one per control tick")]
    pub struct Telemetry {
        /// 1
        pub version: u32,
        /// 1 SMC, 2 TJ, 3 ATJ
        pub controller: u32,
        /// 0, 1, 2, … per publisher: a gap is a lost sample
        pub seq: u64,
        /// k: the sample describes t_k
        pub tick: u64,
        /// t_k, s
        pub t: f64,
        /// joint angles at t_k, rad
        pub q: [f64; 3],
        /// joint rates, rad/s
        pub qd: [f64; 3],
        /// foot position FK(q), m
        pub p: [f64; 3],
        /// desired foot position, m
        pub p_d: [f64; 3],
        /// p_d − p, m
        pub e: [f64; 3],
        /// the torque held over [t_{k−1}, t_k], N·m
        pub tau: [f64; 3],
        /// the proportional gains it used, N/m
        pub kp: [f64; 3],
        /// the derivative gains, N·s/m
        pub kd: [f64; 3],
        /// RMSE per axis over [0, t_k], m
        pub rmse: [f64; 3],
        /// its norm, m
        pub rmse_norm: f64,
        /// control energy over [0, t_k], J
        pub energy: f64,
    }
}

const _: () = assert!(size_of::<Telemetry>() == 264);
const _: () = assert!(align_of::<Telemetry>() == 8);

/// Whether a row is one of the FMU's outputs: every `f64` field but `t`, the
/// FMU's own time.
const fn is_output(f: &Field) -> bool {
    matches!(f.scalar, Scalar::F64) && !(f.name.len() == 1 && f.name.as_bytes()[0] == b't')
}

/// How many outputs [`Telemetry::from_outputs`] takes: the values of the rows
/// that [`fmu_outputs`] names.
pub const OUTPUT_VALUES: usize = {
    let rows = Telemetry::LAYOUT.fields;
    let (mut n, mut i) = (0, 0);
    while i < rows.len() {
        if is_output(&rows[i]) {
            n += rows[i].count;
        }
        i += 1;
    }
    n
};

/// The FMU outputs a telemetry record holds, in the record's order (`q[1]` …
/// `energy`): the names of its `f64` rows but `t`, with `[1]`…`[3]` for
/// 3-vectors. A host that publishes telemetry for an FMU reads these.
///
/// The gains are `Kp`, `Kd` in the FMU (the paper's symbols, which users' models
/// name) and `kp`, `kd` in the record; `fmu/tests/fmu_abi.rs` checks that every
/// name is an output of the FMU.
pub fn fmu_outputs() -> Vec<String> {
    let mut names = Vec::with_capacity(OUTPUT_VALUES);
    for f in Telemetry::LAYOUT.fields.iter().filter(|f| is_output(f)) {
        let name = match f.name {
            "kp" => "Kp",
            "kd" => "Kd",
            other => other,
        };
        if f.count == 1 {
            names.push(name.to_owned());
        } else {
            names.extend((1..=f.count).map(|i| format!("{name}[{i}]")));
        }
    }
    names
}

impl Telemetry {
    /// A record from the values of [`fmu_outputs`], in that order. Each value
    /// goes where its layout row says; nothing here lists the fields again.
    pub fn from_outputs(controller: u32, tick: u64, t: f64, v: &[f64; OUTPUT_VALUES]) -> Self {
        let mut record = Self {
            controller,
            tick,
            t,
            ..Self::default()
        };
        let mut at = 0;
        record.for_each_f64_mut(|row, values| {
            if is_output(row) {
                values.copy_from_slice(&v[at..at + values.len()]);
                at += values.len();
            }
        });
        record
    }
}
