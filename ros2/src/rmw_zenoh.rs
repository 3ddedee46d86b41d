//! rmw_zenoh's wire rules (ROS 2 Kilted, rmw_zenoh_cpp ≥ 0.6: its
//! `docs/design.md`, `liveliness_utils.cpp` and `attachment_helpers.cpp`), so
//! that ROS 2 nodes on rmw_zenoh see quadleg's topics as ROS 2 topics:
//!
//! - a topic's data on `<domain>/<topic>/<pkg>::msg::dds_::<Type>_/RIHS01_<hash>`;
//! - a liveliness token per node (`NN`) and per publisher (`MP`) under
//!   `@ros2_lv/<domain>/…`, from which `ros2 node list` and `ros2 topic list`
//!   are built;
//! - on every sample a 33-byte attachment: the sequence number (from 1), the
//!   source time and the publisher's GID. An rmw_zenoh subscriber drops a sample
//!   without it.
//!
//! The payload is the CDR that [`crate::sample`] writes. The crate knows no
//! transport: the bridge declares these keys on its zenoh session.

use twox_hash::XxHash3_128;

use crate::schema::MessageType;

/// The zenoh key space of rmw_zenoh's graph.
pub const ADMIN_SPACE: &str = "@ros2_lv";

/// The QoS a publisher offers, as far as quadleg's publishers differ.
/// Everything else is rmw_zenoh's default: keep last, automatic liveliness,
/// infinite deadline, lifespan and lease.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Qos {
    pub reliable: bool,
    pub transient_local: bool,
    pub depth: u32,
}

impl Qos {
    /// ROS 2's default (`rclcpp::QoS(10)`, `rmw_qos_profile_default`): reliable,
    /// volatile, keep last 10. What `ros2 topic echo` asks for.
    pub const DEFAULT: Qos = Qos {
        reliable: true,
        transient_local: false,
        depth: 10,
    };
    /// quadleg's 1-kHz topics: reliable, volatile, keep last 1000, one second
    /// of samples. Over DDS a reliable writer keeps only its history for a
    /// reader that has not acknowledged yet: with ROS 2's default 10, a reader
    /// (or a socket) that lags 10 ms loses samples (measured: 132 of 3000 in a
    /// 3-s run on a busy machine, docs/ros2.md).
    pub const SAMPLES: Qos = Qos {
        reliable: true,
        transient_local: false,
        depth: 1000,
    };
    /// As robot_state_publisher offers `/robot_description`: reliable,
    /// transient local, keep last 1, so a node that joins later gets it.
    pub const LATCHED: Qos = Qos {
        reliable: true,
        transient_local: true,
        depth: 1,
    };

    /// rmw_zenoh's `qos_to_keyexpr`: `R:D:H,depth:DLs,DLns:LSs,LSns:LV,LVs,LVns`,
    /// each value written only where it differs from rmw_zenoh's own default
    /// (reliable, volatile, keep last 42, infinite durations, automatic).
    pub fn key(&self) -> String {
        let reliability = if self.reliable { "" } else { "2" };
        let durability = if self.transient_local { "1" } else { "" };
        let depth = if self.depth == 42 {
            String::new()
        } else {
            self.depth.to_string()
        };
        format!("{reliability}:{durability}:,{depth}:,:,:,,")
    }
}

/// The DDS type name rmw_zenoh puts in keys: `sensor_msgs/msg/JointState` →
/// `sensor_msgs::msg::dds_::JointState_`.
pub fn dds_type(ros_type: &str) -> String {
    let (namespace, name) = ros_type.rsplit_once('/').unwrap_or(("", ros_type));
    format!("{}::dds_::{name}_", namespace.replace('/', "::"))
}

/// A graph name in a token: every `/` as `%` (rmw_zenoh's `mangle_name`).
pub fn mangle(name: &str) -> String {
    name.replace('/', "%")
}

/// The key expression of a topic's data: `<domain>/<topic without its leading
/// and trailing slash>/<DDS type>/<RIHS01 hash>`.
pub fn topic_key(domain: u32, topic: &str, ty: &MessageType) -> String {
    let topic = topic.strip_prefix('/').unwrap_or(topic);
    let topic = topic.strip_suffix('/').unwrap_or(topic);
    format!("{domain}/{topic}/{}/{}", dds_type(ty.name), ty.type_hash())
}

/// One node of a zenoh session: its ids come from one counter per session,
/// from 0, shared by nodes and their entities (rmw_zenoh's `get_next_entity_id`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Node {
    pub domain: u32,
    /// The session's zenoh id, as zenoh prints it.
    pub zid: String,
    pub id: u64,
    /// The node's namespace, `/` or `/quadleg/leg0`.
    pub namespace: String,
    pub name: String,
}

impl Node {
    /// The node's liveliness token (`NN`); the default enclave, `/`.
    pub fn token(&self) -> String {
        format!(
            "{ADMIN_SPACE}/{}/{}/{}/{}/NN/%/{}/{}",
            self.domain,
            self.zid,
            self.id,
            self.id,
            mangle(&self.namespace),
            self.name
        )
    }

    /// The liveliness token of this node's publisher `id` on the fully
    /// qualified `topic` (`MP`).
    pub fn publisher_token(&self, id: u64, topic: &str, ty: &MessageType, qos: Qos) -> String {
        format!(
            "{ADMIN_SPACE}/{}/{}/{}/{id}/MP/%/{}/{}/{}/{}/{}/{}",
            self.domain,
            self.zid,
            self.id,
            mangle(&self.namespace),
            self.name,
            mangle(topic),
            dds_type(ty.name),
            ty.type_hash(),
            qos.key()
        )
    }
}

/// A publisher's GID, as rmw_zenoh makes it: XXH3-128 of its liveliness token,
/// the low 64 bits first, each little-endian.
pub fn gid(token: &str) -> [u8; 16] {
    XxHash3_128::oneshot(token.as_bytes()).to_le_bytes()
}

/// The attachment of one sample, as zenoh-ext's serializer writes rmw_zenoh's
/// three fields: the sequence number (i64), the source time in ns since the UNIX
/// epoch (i64), then the GID as a sequence (its length, 16, as one LEB128 byte).
pub fn attachment(sequence: i64, source_time_ns: i64, gid: &[u8; 16]) -> [u8; 33] {
    let mut out = [0; 33];
    out[..8].copy_from_slice(&sequence.to_le_bytes());
    out[8..16].copy_from_slice(&source_time_ns.to_le_bytes());
    out[16] = 16;
    out[17..].copy_from_slice(gid);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schema::{JOINT_STATE, STRING};

    #[test]
    fn keys_and_tokens_as_rmw_zenohs_design_document_writes_them() {
        // design.md's examples: a talker on /chatter, std_msgs/msg/String, depth 7.
        assert_eq!(
            topic_key(0, "/chatter", &STRING),
            "0/chatter/std_msgs::msg::dds_::String_/RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18"
        );
        let talker = Node {
            domain: 2,
            zid: "8b20917502ee955ac4476e0266340d5c".into(),
            id: 0,
            namespace: "/".into(),
            name: "talker".into(),
        };
        let qos = Qos {
            depth: 7,
            ..Qos::DEFAULT
        };
        assert_eq!(
            talker.publisher_token(10, "/chatter", &STRING, qos),
            "@ros2_lv/2/8b20917502ee955ac4476e0266340d5c/0/10/MP/%/%/talker/%chatter/std_msgs::msg::dds_::String_/RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18/::,7:,:,:,,"
        );
        let listener = Node {
            zid: "aac3178e146ba6f1fc6e6a4085e77f21".into(),
            name: "listener".into(),
            ..talker
        };
        assert_eq!(
            listener.token(),
            "@ros2_lv/2/aac3178e146ba6f1fc6e6a4085e77f21/0/0/NN/%/%/listener"
        );
    }

    #[test]
    fn the_qos_text_writes_only_what_differs_from_rmw_zenohs_default() {
        assert_eq!(Qos::DEFAULT.key(), "::,10:,:,:,,");
        assert_eq!(Qos::LATCHED.key(), ":1:,1:,:,:,,");
        let best_effort = Qos {
            reliable: false,
            ..Qos::DEFAULT
        };
        assert_eq!(best_effort.key(), "2::,10:,:,:,,");
        let default_depth = Qos {
            depth: 42,
            ..Qos::DEFAULT
        };
        assert_eq!(default_depth.key(), "::,:,:,:,,");
    }

    #[test]
    fn a_namespaced_topic_keeps_its_slashes_in_the_key_and_mangles_them_in_tokens() {
        assert_eq!(
            topic_key(7, "/quadleg/leg0/joint_states", &JOINT_STATE),
            format!(
                "7/quadleg/leg0/joint_states/sensor_msgs::msg::dds_::JointState_/{}",
                JOINT_STATE.type_hash()
            )
        );
        assert_eq!(mangle("/quadleg/leg0"), "%quadleg%leg0");
        assert_eq!(
            dds_type("quadleg_msgs/msg/LegMetrics"),
            "quadleg_msgs::msg::dds_::LegMetrics_"
        );
    }

    #[test]
    fn the_attachment_is_33_bytes_in_rmw_zenohs_order() {
        let g =
            gid("@ros2_lv/0/1/0/1/MP/%/%/n/%t/std_msgs::msg::dds_::String_/RIHS01_x/::,10:,:,:,,");
        let a = attachment(1, 1_766_000_000_123_456_789, &g);
        assert_eq!(&a[..8], &1i64.to_le_bytes());
        assert_eq!(&a[8..16], &1_766_000_000_123_456_789i64.to_le_bytes());
        assert_eq!(a[16], 16);
        assert_eq!(&a[17..], &g);
        // XXH3-128 of no bytes is xxHash's published 99aa06d3…497f; rmw_zenoh
        // copies its low 64 bits first.
        assert_eq!(
            gid(""),
            0x99aa06d3014798d86001c324468d497f_u128.to_le_bytes()
        );
        assert_eq!(&gid("")[..8], &0x6001c324468d497f_u64.to_le_bytes());
        // The GID is the token's: another token, another GID; the same, the same.
        assert_ne!(g, gid("@ros2_lv/0/1/0/2/MP"));
        assert_eq!(
            g,
            gid("@ros2_lv/0/1/0/1/MP/%/%/n/%t/std_msgs::msg::dds_::String_/RIHS01_x/::,10:,:,:,,")
        );
    }
}
