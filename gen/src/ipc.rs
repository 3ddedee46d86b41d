//! The contract's other forms, generated from `quadleg-msgs`: the Python module
//! `python/quadleg_ipc.py` and the message tables of `docs/ipc.md`.

use std::fmt::Write as _;

use quadleg_msgs::layout::Scalar;
use quadleg_msgs::names::{LegName, ROOT, Services};
use quadleg_msgs::{
    LOCKSTEP_VERSION, MESSAGES, Message, REALTIME_VERSION, command_flags, flags, kind,
    state_status, status,
};

/// The table of `docs/ipc.md`.
fn markdown(m: &Message) -> String {
    let mut s = format!("### {} ({} bytes)", m.name, m.size);
    if !m.direction.is_empty() {
        let _ = write!(s, ", {}", m.direction);
    }
    s.push_str("\n\n| offset | field | type | meaning |\n|---|---|---|---|\n");
    for f in m.fields {
        let ty = if f.count > 1 {
            format!("{}[{}]", f.scalar.name(), f.count)
        } else {
            f.scalar.name().to_owned()
        };
        let _ = writeln!(s, "| {} | `{}` | {ty} | {} |", f.offset, f.name, f.meaning);
    }
    s
}

fn python_class(m: &Message, out: &mut String) {
    let _ = writeln!(out, "class {}(ctypes.Structure):", m.name);
    let _ = writeln!(
        out,
        "    \"\"\"{} bytes{}.\"\"\"\n",
        m.size,
        if m.direction.is_empty() {
            String::new()
        } else {
            format!(", {}", m.direction)
        }
    );
    out.push_str("    _fields_ = [\n");
    for f in m.fields {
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
    if !m.is_nested() {
        let _ = writeln!(
            out,
            "\n    @staticmethod\n    def type_name():\n        \"\"\"The iceoryx2 type name a peer must declare.\"\"\"\n        return \"{}\"\n",
            m.type_name
        );
    }
    let _ = writeln!(
        out,
        "\n{}_FORMAT = struct.Struct(\"{}\")",
        upper(m.name),
        m.struct_format()
    );
    let _ = writeln!(
        out,
        "assert ctypes.sizeof({}) == {}_FORMAT.size == {}\n\n",
        m.name,
        upper(m.name),
        m.size
    );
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
         names. Generated from msgs/src/ by `cargo xtask generate`; do not edit.\n\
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
    use quadleg_msgs::settings::telemetry as tm;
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
        quadleg_msgs::names::TELEMETRY_WAKE,
        tm::MAX_SUBSCRIBERS,
        tm::WAKE_SAMPLES,
        tm::WAKE_ANNOUNCED,
        b = tm::SUBSCRIBER_BUFFER,
        w = tm::WAKE_PORTS,
    );
    {
        use quadleg_msgs::settings::realtime as rt;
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
            rt::MAX_NODES,
            rt::STATE_BUFFER,
            rt::COMMAND_BUFFER,
        );
    }
    for m in MESSAGES {
        python_class(m, &mut s);
    }
    s.push_str(
        "TelemetryRecord = namedtuple(\"TelemetryRecord\", [f[0] for f in Telemetry._fields_])\n\n\n\
         def decode_telemetry(payload):\n    \"\"\"The telemetry records in `payload` (one or more 264-byte records, as the\n    bridge sends them), each a TelemetryRecord with 3-vectors as tuples.\"\"\"\n    out = []\n    for r in TELEMETRY_FORMAT.iter_unpack(bytes(payload)):\n        head, rest = list(r[:5]), r[5:]\n        vectors = [tuple(rest[i:i + 3]) for i in range(0, 27, 3)]\n        out.append(TelemetryRecord(*head, *vectors, rest[27], rest[28]))\n    return out\n",
    );
    s
}

/// Replaces the generated tables between the markers of `docs/ipc.md`.
pub fn with_tables(ipc_md: &str) -> Result<String, String> {
    const BEGIN: &str = "<!-- generated from msgs/src/: begin -->";
    const END: &str = "<!-- generated from msgs/src/: end -->";
    let (head, rest) = ipc_md
        .split_once(BEGIN)
        .ok_or("docs/ipc.md has no begin marker")?;
    let (_, tail) = rest
        .split_once(END)
        .ok_or("docs/ipc.md has no end marker")?;
    let tables: Vec<String> = MESSAGES.iter().map(|m| markdown(m)).collect();
    Ok(format!(
        "{head}{BEGIN}\n\n{}\n{END}{tail}",
        tables.join("\n")
    ))
}
