//! The wire rules of Eclipse's ROS 2 ↔ DDS gateway, `zenoh-plugin-ros2dds`
//! 1.10.2 (its `ros2_utils.rs` and `liveliness_mgt.rs`), so that its DDS side
//! (Fast DDS, CycloneDDS: ROS 2's default middlewares) offers quadleg's topics:
//!
//! - a topic's data on the topic name without its leading `/`, with neither
//!   domain nor type in the key: the gateway's config sets the DDS domain;
//! - per publisher a liveliness token `@/<zid>/@ros2_lv/MP/<key>/<type>/<qos>`,
//!   with `/` written `§`. From it the gateway declares the DDS writer before
//!   any subscriber exists (so `ros2 topic list` shows the topic), with the
//!   QoS and the type hash the token gives;
//! - no attachment: the payload is the CDR that [`crate::sample`] writes, and
//!   the gateway writes it to DDS as it is.
//!
//! The crate knows no transport: the bridge declares these keys on its zenoh
//! session.

use crate::rmw_zenoh::Qos;
use crate::schema::MessageType;

/// The zenoh key space of the gateway's graph, after the zenoh id: the name
/// rmw_zenoh's graph uses too.
pub use crate::rmw_zenoh::ADMIN_SPACE;

/// What the gateway writes for `/` inside one chunk of a token.
const SLASH: &str = "§";

/// The key expression of a topic's data: the topic without its leading slash,
/// as the gateway keys it with its config's default `namespace: "/"`. A
/// gateway configured with another namespace prefixes its keys with it and
/// does not get these.
pub fn topic_key(topic: &str) -> String {
    topic.strip_prefix('/').unwrap_or(topic).to_string()
}

/// The gateway's QoS chunk, `<keyless>:<reliability>:<durability>:<history>,<depth>:<user data>`,
/// with CycloneDDS's enum values (reliable 1, transient local 1, volatile 0,
/// keep last 0), and as user data the type hash, as ROS 2's middlewares put it
/// there since Iron (`typehash=RIHS01_…;`). An empty first field: ROS 2's
/// messages have no DDS key.
pub fn qos_key(qos: Qos, ty: &MessageType) -> String {
    let reliability = if qos.reliable { 1 } else { 0 };
    let durability = if qos.transient_local { 1 } else { 0 };
    format!(
        ":{reliability}:{durability}:0,{}:typehash={};",
        qos.depth,
        ty.type_hash()
    )
}

/// The liveliness token that announces a publisher of session `zid` on
/// `topic` to every gateway.
pub fn publisher_token(zid: &str, topic: &str, ty: &MessageType, qos: Qos) -> String {
    format!(
        "@/{zid}/{ADMIN_SPACE}/MP/{}/{}/{}",
        topic_key(topic).replace('/', SLASH),
        ty.name.replace('/', SLASH),
        qos_key(qos, ty)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schema::{JOINT_STATE, STRING};

    #[test]
    fn a_topic_is_its_name_and_its_publisher_a_token_with_escaped_slashes() {
        assert_eq!(
            topic_key("/quadleg/leg0/joint_states"),
            "quadleg/leg0/joint_states"
        );
        assert_eq!(
            publisher_token(
                "8b20917502ee955ac4476e0266340d5c",
                "/quadleg/leg0/joint_states",
                &JOINT_STATE,
                Qos::SAMPLES
            ),
            format!(
                "@/8b20917502ee955ac4476e0266340d5c/@ros2_lv/MP/quadleg§leg0§joint_states/sensor_msgs§msg§JointState/:1:0:0,1000:typehash={};",
                JOINT_STATE.type_hash()
            )
        );
    }

    #[test]
    fn the_qos_chunk_names_every_policy_the_gateway_reads() {
        assert_eq!(
            qos_key(Qos::LATCHED, &STRING),
            ":1:1:0,1:typehash=RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18;"
        );
        let best_effort = Qos {
            reliable: false,
            ..Qos::DEFAULT
        };
        assert!(qos_key(best_effort, &STRING).starts_with(":0:0:0,10:"));
    }
}
