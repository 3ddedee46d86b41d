//! The message layouts as data: one row per field, with its offset taken from the
//! Rust struct itself (`offset_of!`). The tables in `docs/ipc.md` and the Python
//! module `python/quadleg_ipc.py` are generated from these rows, and a test fails
//! when a committed copy is stale (`cargo xtask generate` rewrites them).

use std::fmt::Write as _;
use std::mem::{offset_of, size_of};

use super::names::{LegName, ROOT, Services};
use super::{
    JointCommand, JointState, LOCKSTEP_VERSION, PlantParams, PlantRequest, PlantResponse,
    REALTIME_VERSION, Telemetry, command_flags, flags, kind, state_status, status,
};

/// A field's element type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scalar {
    U32,
    U64,
    F64,
    /// A nested [`PlantParams`].
    Params,
}

impl Scalar {
    fn size(self) -> usize {
        match self {
            Self::U32 => 4,
            Self::U64 | Self::F64 => 8,
            Self::Params => size_of::<PlantParams>(),
        }
    }

    fn name(self) -> &'static str {
        match self {
            Self::U32 => "u32",
            Self::U64 => "u64",
            Self::F64 => "f64",
            Self::Params => "PlantParams",
        }
    }
}

pub struct Field {
    pub name: &'static str,
    pub offset: usize,
    pub scalar: Scalar,
    /// 1 for a scalar, 3 for a 3-vector.
    pub count: usize,
    pub meaning: &'static str,
}

pub struct Message {
    pub name: &'static str,
    /// The iceoryx2 type name; empty for a nested struct.
    pub type_name: &'static str,
    pub size: usize,
    /// Who sends it to whom, for the heading.
    pub direction: &'static str,
    pub fields: &'static [Field],
}

macro_rules! field {
    ($t:ty, $f:ident, $scalar:ident, $count:expr, $meaning:expr) => {
        Field {
            name: stringify!($f),
            offset: offset_of!($t, $f),
            scalar: Scalar::$scalar,
            count: $count,
            meaning: $meaning,
        }
    };
}

pub const PARAMS: Message = Message {
    name: "PlantParams",
    type_name: "",
    size: size_of::<PlantParams>(),
    direction: "",
    fields: &[
        field!(PlantParams, mass, F64, 3, "link masses, kg (nominal)"),
        field!(PlantParams, length, F64, 3, "link lengths, m"),
        field!(PlantParams, com, F64, 3, "joint-to-COM distances, m"),
        field!(PlantParams, inertia, F64, 3, "transverse inertias, kg·m²"),
        field!(
            PlantParams,
            gravity,
            F64,
            3,
            "gravity in the base frame (x up), m/s²"
        ),
        field!(
            PlantParams,
            mass_uncertainty,
            F64,
            1,
            "u: the plant uses masses and inertias × (1 + u); > −1"
        ),
        field!(
            PlantParams,
            substeps,
            U32,
            1,
            "RK4 substeps per step, 1 to 100"
        ),
        field!(PlantParams, reserved, U32, 1, "0 (not checked)"),
    ],
};

pub const REQUEST: Message = Message {
    name: "PlantRequest",
    type_name: "quadleg::PlantRequest.v1",
    size: size_of::<PlantRequest>(),
    direction: "controller → plant",
    fields: &[
        field!(PlantRequest, version, U32, 1, "1"),
        field!(
            PlantRequest,
            kind,
            U32,
            1,
            "1 = STEP, 2 = RESET, 3 = CONFIGURE"
        ),
        field!(
            PlantRequest,
            seq,
            U64,
            1,
            "increases by one per request; echoed in the response"
        ),
        field!(
            PlantRequest,
            flags,
            U32,
            1,
            "bit 0 NOTIFY: after responding, notify `…/controller/wake`"
        ),
        field!(PlantRequest, reserved, U32, 1, "0 (not checked)"),
        field!(
            PlantRequest,
            tau,
            F64,
            3,
            "STEP: joint torques to hold, N·m"
        ),
        field!(
            PlantRequest,
            dt,
            F64,
            1,
            "STEP: how long to hold them, s (> 0)"
        ),
        field!(PlantRequest, q, F64, 3, "RESET: joint angles, rad"),
        field!(PlantRequest, qd, F64, 3, "RESET: joint rates, rad/s"),
        field!(PlantRequest, t, F64, 1, "RESET: the plant's clock, s"),
        field!(PlantRequest, params, Params, 1, "CONFIGURE: the leg"),
    ],
};

pub const RESPONSE: Message = Message {
    name: "PlantResponse",
    type_name: "quadleg::PlantResponse.v1",
    size: size_of::<PlantResponse>(),
    direction: "plant → controller",
    fields: &[
        field!(PlantResponse, version, U32, 1, "1"),
        field!(
            PlantResponse,
            status,
            U32,
            1,
            "0 OK, 1 bad version, 2 bad request, 3 not ready, 4 diverged (see below)"
        ),
        field!(PlantResponse, seq, U64, 1, "the request's `seq`"),
        field!(
            PlantResponse,
            t,
            F64,
            1,
            "the plant's clock after the request, s"
        ),
        field!(
            PlantResponse,
            q,
            F64,
            3,
            "joint angles after the request, rad"
        ),
        field!(
            PlantResponse,
            qd,
            F64,
            3,
            "joint rates after the request, rad/s"
        ),
    ],
};

pub const TELEMETRY: Message = Message {
    name: "Telemetry",
    type_name: "quadleg::Telemetry.v1",
    size: size_of::<Telemetry>(),
    direction: "controller → readers, one per control tick",
    fields: &[
        field!(Telemetry, version, U32, 1, "1"),
        field!(Telemetry, controller, U32, 1, "1 SMC, 2 TJ, 3 ATJ"),
        field!(
            Telemetry,
            seq,
            U64,
            1,
            "0, 1, 2, … per publisher: a gap is a lost sample"
        ),
        field!(Telemetry, tick, U64, 1, "k: the sample describes t_k"),
        field!(Telemetry, t, F64, 1, "t_k, s"),
        field!(Telemetry, q, F64, 3, "joint angles at t_k, rad"),
        field!(Telemetry, qd, F64, 3, "joint rates, rad/s"),
        field!(Telemetry, p, F64, 3, "foot position FK(q), m"),
        field!(Telemetry, p_d, F64, 3, "desired foot position, m"),
        field!(Telemetry, e, F64, 3, "p_d − p, m"),
        field!(
            Telemetry,
            tau,
            F64,
            3,
            "the torque held over [t_{k−1}, t_k], N·m"
        ),
        field!(Telemetry, kp, F64, 3, "the proportional gains it used, N/m"),
        field!(Telemetry, kd, F64, 3, "the derivative gains, N·s/m"),
        field!(Telemetry, rmse, F64, 3, "RMSE per axis over [0, t_k], m"),
        field!(Telemetry, rmse_norm, F64, 1, "its norm, m"),
        field!(Telemetry, energy, F64, 1, "control energy over [0, t_k], J"),
    ],
};

pub const JOINT_STATE: Message = Message {
    name: "JointState",
    type_name: "quadleg::JointState.v2",
    size: size_of::<JointState>(),
    direction: "protocol 2, real-time plant → controller, once per period",
    fields: &[
        field!(JointState, version, U32, 1, "2"),
        field!(
            JointState,
            status,
            U32,
            1,
            "bits: 1 WAITING, 2 MISSED, 4 WATCHDOG, 8 SATURATED, 16 SAFE, 32 DIVERGED (see below)"
        ),
        field!(
            JointState,
            k,
            U64,
            1,
            "the period this state starts; a command for it carries the same k"
        ),
        field!(JointState, t, F64, 1, "t_k = k T, s"),
        field!(
            JointState,
            stamp_ns,
            U64,
            1,
            "CLOCK_MONOTONIC at publication, ns"
        ),
        field!(
            JointState,
            period_start_ns,
            U64,
            1,
            "CLOCK_MONOTONIC of period k's scheduled start, ns"
        ),
        field!(JointState, period_ns, U64, 1, "T, ns"),
        field!(
            JointState,
            deadline_ns,
            U64,
            1,
            "D: the command for k must arrive by period_start_ns + D, ns"
        ),
        field!(JointState, q, F64, 3, "joint angles at t_k, rad"),
        field!(JointState, qd, F64, 3, "joint rates at t_k, rad/s"),
        field!(
            JointState,
            tau,
            F64,
            3,
            "the torque applied over period k − 1 (after limits, hold or safe action), N·m"
        ),
        field!(
            JointState,
            misses,
            U64,
            1,
            "periods whose command missed its deadline, since the plant started"
        ),
        field!(
            JointState,
            saturations,
            U64,
            1,
            "periods whose torque was clipped, since the plant started"
        ),
    ],
};

pub const JOINT_COMMAND: Message = Message {
    name: "JointCommand",
    type_name: "quadleg::JointCommand.v2",
    size: size_of::<JointCommand>(),
    direction: "protocol 2, controller → real-time plant, once per period",
    fields: &[
        field!(JointCommand, version, U32, 1, "2"),
        field!(
            JointCommand,
            flags,
            U32,
            1,
            "bit 0 SAFE: apply the safe action instead of `tau`"
        ),
        field!(
            JointCommand,
            k,
            U64,
            1,
            "the period it is for: the `k` of the state it answers"
        ),
        field!(
            JointCommand,
            tau,
            F64,
            3,
            "joint torques to hold over period k, N·m (finite)"
        ),
        field!(
            JointCommand,
            state_stamp_ns,
            U64,
            1,
            "the answered state's `stamp_ns` (for latency; not checked)"
        ),
        field!(
            JointCommand,
            sent_ns,
            U64,
            1,
            "CLOCK_MONOTONIC when sent, ns (not checked)"
        ),
    ],
};

pub const MESSAGES: [&Message; 6] = [
    &PARAMS,
    &REQUEST,
    &RESPONSE,
    &TELEMETRY,
    &JOINT_STATE,
    &JOINT_COMMAND,
];

impl Message {
    /// Whether the rows tile the struct: contiguous, in order, to its last byte.
    pub fn check(&self) -> Result<(), String> {
        let mut at = 0;
        for f in self.fields {
            if f.offset != at {
                return Err(format!(
                    "{}.{} is at {} but the rows say {at}",
                    self.name, f.name, f.offset
                ));
            }
            at += f.scalar.size() * f.count;
        }
        if at == self.size {
            Ok(())
        } else {
            Err(format!(
                "{} has {} bytes but its rows cover {at}",
                self.name, self.size
            ))
        }
    }

    /// The Python `struct` format, little-endian, with nested structs inlined.
    pub fn struct_format(&self) -> String {
        let mut s = String::from("<");
        self.push_format(&mut s);
        s
    }

    fn push_format(&self, s: &mut String) {
        for f in self.fields {
            let code = match f.scalar {
                Scalar::U32 => "I",
                Scalar::U64 => "Q",
                Scalar::F64 => "d",
                Scalar::Params => {
                    PARAMS.push_format(s);
                    continue;
                }
            };
            if f.count > 1 {
                let _ = write!(s, "{}", f.count);
            }
            s.push_str(code);
        }
    }

    /// The table of `docs/ipc.md`.
    pub fn markdown(&self) -> String {
        let mut s = format!("### {} ({} bytes)", self.name, self.size);
        if !self.direction.is_empty() {
            let _ = write!(s, ", {}", self.direction);
        }
        s.push_str("\n\n| offset | field | type | meaning |\n|---|---|---|---|\n");
        for f in self.fields {
            let ty = if f.count > 1 {
                format!("{}[{}]", f.scalar.name(), f.count)
            } else {
                f.scalar.name().to_owned()
            };
            let _ = writeln!(s, "| {} | `{}` | {ty} | {} |", f.offset, f.name, f.meaning);
        }
        s
    }

    fn python_class(&self, out: &mut String) {
        let _ = writeln!(out, "class {}(ctypes.Structure):", self.name);
        let _ = writeln!(
            out,
            "    \"\"\"{} bytes{}.\"\"\"\n",
            self.size,
            if self.direction.is_empty() {
                String::new()
            } else {
                format!(", {}", self.direction)
            }
        );
        out.push_str("    _fields_ = [\n");
        for f in self.fields {
            let ty = match f.scalar {
                Scalar::U32 => "ctypes.c_uint32",
                Scalar::U64 => "ctypes.c_uint64",
                Scalar::F64 => "ctypes.c_double",
                Scalar::Params => "PlantParams",
            };
            if f.count > 1 {
                let _ = writeln!(
                    out,
                    "        (\"{}\", {ty} * {}),  # {}",
                    f.name, f.count, f.meaning
                );
            } else {
                let _ = writeln!(out, "        (\"{}\", {ty}),  # {}", f.name, f.meaning);
            }
        }
        out.push_str("    ]\n");
        if !self.type_name.is_empty() {
            let _ = writeln!(
                out,
                "\n    @staticmethod\n    def type_name():\n        \"\"\"The iceoryx2 type name a peer must declare.\"\"\"\n        return \"{}\"\n",
                self.type_name
            );
        }
        let _ = writeln!(
            out,
            "\n{}_FORMAT = struct.Struct(\"{}\")",
            upper(self.name),
            self.struct_format()
        );
        let _ = writeln!(
            out,
            "assert ctypes.sizeof({}) == {}_FORMAT.size == {}\n\n",
            self.name,
            upper(self.name),
            self.size
        );
    }
}

fn upper(name: &str) -> String {
    let mut s = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_ascii_uppercase() && i > 0 {
            s.push('_');
        }
        s.push(c.to_ascii_uppercase());
    }
    s
}

/// `python/quadleg_ipc.py`.
pub fn python_module() -> String {
    let mut s = String::from(
        "\"\"\"quadleg's shared-memory contract for Python peers: message layouts, codes and\n\
         names. Generated from plant/src/ipc/ by `cargo xtask generate`; do not edit.\n\
         Needs nothing but the standard library.\"\"\"\n\n\
         import ctypes\nimport struct\nfrom collections import namedtuple\n\n",
    );
    let _ = writeln!(
        s,
        "PROTOCOL_VERSION = {LOCKSTEP_VERSION}\nROOT = \"{ROOT}\"\n"
    );
    let _ = writeln!(
        s,
        "KIND_STEP, KIND_RESET, KIND_CONFIGURE = {}, {}, {}\nFLAG_NOTIFY = {}",
        kind::STEP,
        kind::RESET,
        kind::CONFIGURE,
        flags::NOTIFY
    );
    let _ = writeln!(
        s,
        "STATUS = {{{}: \"ok\", {}: \"bad version\", {}: \"bad request\", {}: \"not ready\", {}: \"diverged\"}}\n\n",
        status::OK,
        status::BAD_VERSION,
        status::BAD_REQUEST,
        status::NOT_READY,
        status::DIVERGED
    );
    // The names come from `Services`, with a placeholder leg turned into an f-string field.
    let leg = LegName::new("LEG").expect("a valid leg name");
    let sv = Services::of(&leg);
    let keys = sv.zenoh_keys(&leg);
    let f = |name: &str| format!("f\"{}\"", name.replace("LEG", "{leg}"));
    let _ = writeln!(
        s,
        "def services(leg):\n    \"\"\"The iceoryx2 service names of one leg.\"\"\"\n    return {{\n        \"request\": {},\n        \"response\": {},\n        \"plant_wake\": {},\n        \"controller_wake\": {},\n        \"telemetry\": {},\n    }}\n\n",
        f(&sv.request),
        f(&sv.response),
        f(&sv.plant_wake),
        f(&sv.controller_wake),
        f(&sv.telemetry)
    );
    let _ = writeln!(
        s,
        "def realtime_services(leg):\n    \"\"\"Protocol 2: the iceoryx2 service names of one leg.\"\"\"\n    return {{\n        \"state\": {},\n        \"command\": {},\n        \"wake\": {},\n    }}\n\n",
        f(&sv.rt_state),
        f(&sv.rt_command),
        f(&sv.rt_wake)
    );
    let _ = writeln!(
        s,
        "def zenoh_keys(leg):\n    \"\"\"The zenoh key expressions the bridge declares for one leg.\"\"\"\n    return {{\"telemetry\": {}, \"status\": {}, \"alive\": {}}}\n\n",
        f(&keys.telemetry),
        f(&keys.status),
        f(&keys.alive)
    );
    use super::telemetry as tm;
    let _ = writeln!(
        s,
        "# The telemetry service's settings: a peer that opens or creates it asks for exactly these.\n\
         TELEMETRY_SETTINGS = {{\"subscriber_max_buffer_size\": {b}, \"history_size\": {b}, \"max_subscribers\": {}, \"max_publishers\": {}, \"max_nodes\": {}}}\n\
         # The wake-up event all telemetry publishers notify: its name, settings and event ids.\n\
         TELEMETRY_WAKE = \"{}\"\n\
         TELEMETRY_WAKE_SETTINGS = {{\"max_nodes\": {w}, \"max_notifiers\": {w}, \"max_listeners\": {}, \"event_id_max_value\": 2}}\n\
         WAKE_SAMPLES, WAKE_ANNOUNCED = {}, {}\n\n",
        tm::MAX_SUBSCRIBERS,
        tm::MAX_PUBLISHERS,
        tm::MAX_NODES,
        super::names::TELEMETRY_WAKE,
        tm::MAX_SUBSCRIBERS,
        tm::wake::SAMPLES.as_value(),
        tm::wake::ANNOUNCED.as_value(),
        b = tm::SUBSCRIBER_BUFFER,
        w = tm::WAKE_PORTS,
    );
    {
        use super::realtime as rt;
        use state_status as st;
        let _ = writeln!(
            s,
            "# Protocol 2 (a plant that keeps its own time).\nREALTIME_VERSION = {REALTIME_VERSION}\n\
             STATE_WAITING, STATE_MISSED, STATE_WATCHDOG, STATE_SATURATED, STATE_SAFE, STATE_DIVERGED = {}, {}, {}, {}, {}, {}\n\
             COMMAND_SAFE = {}\n\
             # Service settings: a peer that opens or creates a protocol-2 service asks for these.\n\
             REALTIME_SETTINGS = {{\"max_nodes\": {}, \"state_subscriber_max_buffer_size\": {}, \"command_subscriber_max_buffer_size\": {}}}\n",
            st::WAITING,
            st::MISSED,
            st::WATCHDOG,
            st::SATURATED,
            st::SAFE,
            st::DIVERGED,
            command_flags::SAFE,
            super::server::MAX_NODES,
            rt::STATE_BUFFER,
            rt::COMMAND_BUFFER,
        );
    }
    for m in MESSAGES {
        m.python_class(&mut s);
    }
    s.push_str(
        "TelemetryRecord = namedtuple(\"TelemetryRecord\", [f[0] for f in Telemetry._fields_])\n\n\n\
         def decode_telemetry(payload):\n    \"\"\"The telemetry records in `payload` (one or more 264-byte records, as the\n    bridge sends them), each a TelemetryRecord with 3-vectors as tuples.\"\"\"\n    out = []\n    for r in TELEMETRY_FORMAT.iter_unpack(bytes(payload)):\n        head, rest = list(r[:5]), r[5:]\n        vectors = [tuple(rest[i:i + 3]) for i in range(0, 27, 3)]\n        out.append(TelemetryRecord(*head, *vectors, rest[27], rest[28]))\n    return out\n",
    );
    s
}

/// Replaces the generated tables between the markers of `docs/ipc.md`.
pub fn with_tables(ipc_md: &str) -> Result<String, String> {
    const BEGIN: &str = "<!-- generated from plant/src/ipc/layout.rs: begin -->";
    const END: &str = "<!-- generated from plant/src/ipc/layout.rs: end -->";
    let (head, rest) = ipc_md
        .split_once(BEGIN)
        .ok_or("docs/ipc.md has no begin marker")?;
    let (_, tail) = rest
        .split_once(END)
        .ok_or("docs/ipc.md has no end marker")?;
    let tables: Vec<String> = MESSAGES.iter().map(|m| m.markdown()).collect();
    Ok(format!(
        "{head}{BEGIN}\n\n{}\n{END}{tail}",
        tables.join("\n")
    ))
}
