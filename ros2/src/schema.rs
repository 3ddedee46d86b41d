//! The ROS 2 message types quadleg writes, and their `ros2msg` schema texts.
//!
//! The upstream `.msg` files are vendored under `ros2/msg/` (upstream commits
//! in its README); quadleg's own is the ROS 2 package `ros2/quadleg_msgs/`. A schema text is built as rosbag2 builds it
//! (`LocalMessageDefinitionSource::get_full_text`): the type's own `.msg` text,
//! then each type it uses, sorted, depth first and each once in the whole tree,
//! after a line of 80 `=` and a line `MSG: pkg/Type`. A field type without a
//! package (`Point` inside geometry_msgs) belongs to the using type's package.

use std::collections::BTreeSet;
use std::sync::OnceLock;

/// One ROS 2 message type.
#[derive(Debug)]
pub struct MessageType {
    /// The type's name as ROS 2 tools write it, `pkg/msg/Type`: the MCAP schema
    /// name and the Foxglove schema name.
    pub name: &'static str,
    text: OnceLock<String>,
    /// Its RIHS01 hash, computed once (`type_hash`).
    pub(crate) hash: OnceLock<String>,
}

impl MessageType {
    const fn new(name: &'static str) -> Self {
        Self {
            name,
            text: OnceLock::new(),
            hash: OnceLock::new(),
        }
    }

    /// The `ros2msg` schema text, with every type it uses.
    pub fn text(&self) -> &str {
        self.text.get_or_init(|| full_text(self.name))
    }
}

/// The schema encoding of every type here.
pub const SCHEMA_ENCODING: &str = "ros2msg";
/// The message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "cdr";

pub static JOINT_STATE: MessageType = MessageType::new("sensor_msgs/msg/JointState");
pub static POINT_STAMPED: MessageType = MessageType::new("geometry_msgs/msg/PointStamped");
pub static TF_MESSAGE: MessageType = MessageType::new("tf2_msgs/msg/TFMessage");
pub static STRING: MessageType = MessageType::new("std_msgs/msg/String");
pub static LEG_METRICS: MessageType = MessageType::new("quadleg_msgs/msg/LegMetrics");

/// Every `.msg` file, by `pkg/Type`.
const MSG_FILES: &[(&str, &str)] = &[
    (
        "builtin_interfaces/Time",
        include_str!("../msg/builtin_interfaces/msg/Time.msg"),
    ),
    (
        "geometry_msgs/Point",
        include_str!("../msg/geometry_msgs/msg/Point.msg"),
    ),
    (
        "geometry_msgs/PointStamped",
        include_str!("../msg/geometry_msgs/msg/PointStamped.msg"),
    ),
    (
        "geometry_msgs/Quaternion",
        include_str!("../msg/geometry_msgs/msg/Quaternion.msg"),
    ),
    (
        "geometry_msgs/Transform",
        include_str!("../msg/geometry_msgs/msg/Transform.msg"),
    ),
    (
        "geometry_msgs/TransformStamped",
        include_str!("../msg/geometry_msgs/msg/TransformStamped.msg"),
    ),
    (
        "geometry_msgs/Vector3",
        include_str!("../msg/geometry_msgs/msg/Vector3.msg"),
    ),
    (
        "quadleg_msgs/LegMetrics",
        include_str!("../quadleg_msgs/msg/LegMetrics.msg"),
    ),
    (
        "sensor_msgs/JointState",
        include_str!("../msg/sensor_msgs/msg/JointState.msg"),
    ),
    (
        "std_msgs/Header",
        include_str!("../msg/std_msgs/msg/Header.msg"),
    ),
    (
        "std_msgs/String",
        include_str!("../msg/std_msgs/msg/String.msg"),
    ),
    (
        "tf2_msgs/TFMessage",
        include_str!("../msg/tf2_msgs/msg/TFMessage.msg"),
    ),
];

const PRIMITIVES: &[&str] = &[
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
    "uint32", "int64", "uint64", "string", "wstring",
];

/// The `.msg` text of `pkg/Type`.
pub(crate) fn msg_file(name: &str) -> &'static str {
    MSG_FILES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
        .unwrap_or_else(|| panic!("no .msg file for {name} under ros2/msg/"))
}

/// The message types a `.msg` text uses, as `pkg/Type`, sorted.
fn uses(text: &str, package: &str) -> BTreeSet<String> {
    text.lines()
        .map(str::trim_start)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .filter_map(|l| l.split_whitespace().next())
        // float64[], Point[3], string<=8: the element type.
        .map(|ty| ty.split(['[', '<']).next().unwrap_or(ty))
        .filter(|ty| !PRIMITIVES.contains(ty))
        .map(|ty| {
            if ty.contains('/') {
                ty.to_owned()
            } else {
                format!("{package}/{ty}")
            }
        })
        .collect()
}

/// The full `ros2msg` text of `pkg/msg/Type`.
fn full_text(name: &str) -> String {
    fn append(name: &str, seen: &mut BTreeSet<String>, out: &mut String) {
        let text = msg_file(name);
        out.push_str(text);
        let package = name.split('/').next().unwrap_or_default();
        for used in uses(text, package) {
            if seen.insert(used.clone()) {
                out.push('\n');
                out.push_str(&"=".repeat(80));
                out.push_str("\nMSG: ");
                out.push_str(&used);
                out.push('\n');
                append(&used, seen, out);
            }
        }
    }
    let short = name.replacen("/msg/", "/", 1);
    let mut out = String::new();
    append(&short, &mut BTreeSet::new(), &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sizes and section order the research notes verified with
    /// mcap-ros2-support and rosbags.
    #[test]
    fn texts_as_rosbag2_builds_them() {
        let sections = |t: &MessageType| -> Vec<String> {
            t.text()
                .lines()
                .filter_map(|l| l.strip_prefix("MSG: "))
                .map(str::to_owned)
                .collect()
        };
        assert_eq!(JOINT_STATE.text().len(), 1780);
        assert_eq!(
            sections(&JOINT_STATE),
            ["std_msgs/Header", "builtin_interfaces/Time"]
        );
        assert_eq!(POINT_STAMPED.text().len(), 1080);
        assert_eq!(
            sections(&POINT_STAMPED),
            [
                "geometry_msgs/Point",
                "std_msgs/Header",
                "builtin_interfaces/Time"
            ]
        );
        assert_eq!(TF_MESSAGE.text().len(), 2508);
        assert_eq!(
            sections(&TF_MESSAGE),
            [
                "geometry_msgs/TransformStamped",
                "geometry_msgs/Transform",
                "geometry_msgs/Quaternion",
                "geometry_msgs/Vector3",
                "std_msgs/Header",
                "builtin_interfaces/Time"
            ]
        );
        assert_eq!(
            sections(&LEG_METRICS),
            ["std_msgs/Header", "builtin_interfaces/Time"]
        );
        assert!(STRING.text().ends_with("string data\n"));
        assert!(
            JOINT_STATE
                .text()
                .contains("\n\n================================================================================\nMSG: std_msgs/Header\n")
        );
    }
}
