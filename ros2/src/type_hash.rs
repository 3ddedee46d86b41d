//! RIHS01 type hashes (REP 2011), computed from the vendored `.msg` files as
//! rosidl computes them (`rosidl_generator_type_description`): each type's
//! fields as a type description, the types it uses sorted by name, written as
//! Python's `json.dumps` writes them (`", "` and `": "` between items, keys in
//! order, no default values), then SHA-256. rmw_zenoh puts the hash in every
//! key expression and liveliness token, so a peer with another definition of
//! the same name never matches. `tests/python/test_ros2_types.py` checks every
//! hash against the `.json` type descriptions that the ROS 2 wheels ship.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use sha2::{Digest, Sha256};

use crate::schema::{self, MessageType};

/// One field of a type description.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Field {
    name: String,
    type_id: u8,
    capacity: u64,
    string_capacity: u64,
    /// `pkg/msg/Type` of a nested field, empty otherwise.
    nested: String,
}

/// `type_description_interfaces/msg/FieldType`'s id of a `.msg` base type, and
/// its string capacity; None for a nested message type.
fn base_id(base: &str) -> Option<(u8, u64)> {
    let bounded = |prefix: &str| base.strip_prefix(prefix)?.parse::<u64>().ok();
    Some(match base {
        "int8" => (2, 0),
        // ROS 2 maps the .msg `char` to uint8, and `byte` to octet.
        "uint8" | "char" => (3, 0),
        "int16" => (4, 0),
        "uint16" => (5, 0),
        "int32" => (6, 0),
        "uint32" => (7, 0),
        "int64" => (8, 0),
        "uint64" => (9, 0),
        "float32" => (10, 0),
        "float64" => (11, 0),
        "bool" => (15, 0),
        "byte" => (16, 0),
        "string" => (17, 0),
        "wstring" => (18, 0),
        _ => {
            if let Some(n) = bounded("string<=") {
                (21, n)
            } else if let Some(n) = bounded("wstring<=") {
                (22, n)
            } else {
                return None;
            }
        }
    })
}

/// The field declared by one `.msg` line of `package`'s type, or None for a
/// comment, a blank line or a constant.
fn field(line: &str, package: &str) -> Option<Field> {
    let line = line.split('#').next().unwrap_or_default().trim();
    let (ty, rest) = line.split_once(char::is_whitespace)?;
    // `NAME=VALUE` is a constant (as rosidl_adapter reads it), not hashed.
    if rest.contains('=') {
        return None;
    }
    let name = rest.split_whitespace().next()?;
    // T[N] a fixed array, T[<=N] a bounded sequence, T[] a sequence.
    let (base, offset, capacity) = match ty.split_once('[') {
        None => (ty, 0, 0),
        Some((base, dims)) => {
            let dims = dims.trim_end_matches(']');
            match dims.strip_prefix("<=") {
                Some(n) => (base, 96, n.parse().ok()?),
                None if dims.is_empty() => (base, 144, 0),
                None => (base, 48, dims.parse().ok()?),
            }
        }
    };
    let (id, string_capacity, nested) = match base_id(base) {
        Some((id, sc)) => (id, sc, String::new()),
        None => {
            let (pkg, name) = base.split_once('/').unwrap_or((package, base));
            (1, 0, format!("{pkg}/msg/{name}"))
        }
    };
    Some(Field {
        name: name.to_owned(),
        type_id: id + offset,
        capacity,
        string_capacity,
        nested,
    })
}

/// The fields of `pkg/msg/Type`; a type with none gets rosidl's placeholder.
fn fields(name: &str) -> Vec<Field> {
    let package = name.split('/').next().unwrap_or_default();
    let text = schema::msg_file(&name.replacen("/msg/", "/", 1));
    let mut out: Vec<Field> = text.lines().filter_map(|l| field(l, package)).collect();
    if out.is_empty() {
        out.push(Field {
            name: "structure_needs_at_least_one_member".into(),
            type_id: 3,
            capacity: 0,
            string_capacity: 0,
            nested: String::new(),
        });
    }
    out
}

/// One type description, as `json.dumps` writes it.
fn description(name: &str, out: &mut String) {
    let _ = write!(out, "{{\"type_name\": \"{name}\", \"fields\": [");
    for (i, f) in fields(name).iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        let _ = write!(
            out,
            "{{\"name\": \"{}\", \"type\": {{\"type_id\": {}, \"capacity\": {}, \"string_capacity\": {}, \"nested_type_name\": \"{}\"}}}}",
            f.name, f.type_id, f.capacity, f.string_capacity, f.nested
        );
    }
    out.push_str("]}");
}

/// Every type `name` uses, directly or not, by `pkg/msg/Type`, sorted.
fn referenced(name: &str) -> BTreeSet<String> {
    let mut seen = BTreeSet::new();
    let mut todo = vec![name.to_owned()];
    while let Some(n) = todo.pop() {
        for f in fields(&n) {
            if !f.nested.is_empty() && seen.insert(f.nested.clone()) {
                todo.push(f.nested);
            }
        }
    }
    seen.remove(name);
    seen
}

/// The hashed text: the type's description and those of the types it uses.
pub fn hashed_json(name: &str) -> String {
    let mut out = String::from("{\"type_description\": ");
    description(name, &mut out);
    out.push_str(", \"referenced_type_descriptions\": [");
    for (i, r) in referenced(name).iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        description(r, &mut out);
    }
    out.push_str("]}");
    out
}

/// `RIHS01_<sha256 hex>` of `pkg/msg/Type`.
pub fn rihs01(name: &str) -> String {
    let digest = Sha256::digest(hashed_json(name).as_bytes());
    let mut out = String::from("RIHS01_");
    for b in digest {
        let _ = write!(out, "{b:02x}");
    }
    out
}

impl MessageType {
    /// This type's RIHS01 hash; a key and a token each need it.
    pub fn type_hash(&self) -> &str {
        self.hash.get_or_init(|| rihs01(self.name))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hashes_rmw_zenohs_design_document_gives() {
        // docs/design.md of rmw_zenoh gives these two in its key expressions.
        assert_eq!(
            rihs01("std_msgs/msg/String"),
            "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18"
        );
        assert_eq!(
            rihs01("sensor_msgs/msg/JointState"),
            "RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e"
        );
    }

    #[test]
    fn constants_comments_and_arrays_are_read_as_rosidl_reads_them() {
        let f = |l: &str| field(l, "quadleg_msgs");
        assert_eq!(f("uint8 SMC=1"), None);
        assert_eq!(f("uint8 SMC = 1"), None);
        assert_eq!(f("# uint8 x"), None);
        let e = f("float64[3] e  # the error").unwrap();
        assert_eq!((e.type_id, e.capacity), (11 + 48, 3));
        let names = f("string[] name").unwrap();
        assert_eq!((names.type_id, names.capacity), (17 + 144, 0));
        let bounded = f("string<=8[<=4] tags").unwrap();
        assert_eq!(
            (bounded.type_id, bounded.capacity, bounded.string_capacity),
            (21 + 96, 4, 8)
        );
        let header = f("std_msgs/Header header").unwrap();
        assert_eq!(
            (header.type_id, header.nested.as_str()),
            (1, "std_msgs/msg/Header")
        );
        let local = field("Point point", "geometry_msgs").unwrap();
        assert_eq!(local.nested, "geometry_msgs/msg/Point");
        // A default value is not hashed.
        assert_eq!(f("int32 x 5").unwrap().name, "x");
    }
}
