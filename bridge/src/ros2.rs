//! `--ros2`: every leg in the ROS 2 graph, live, through a zenoh router the
//! bridge connects to as a client: each leg's joint states, foot, desired foot
//! and metrics under `/quadleg/<leg>/`, the links on `/tf`, and the URDF on
//! `/robot_description` (transient local: a node that joins later gets it).
//! Only publishers: nothing from ROS 2 reaches the leg. The messages are the
//! recording's, written on the tap's own thread.
//!
//! Two wires ([`Wire`]): rmw_zenoh's, for nodes on rmw_zenoh
//! (`quadleg_ros2::rmw_zenoh`: one node, `/quadleg/quadleg_bridge`), or that of
//! zenoh's ROS 2 ↔ DDS gateway, for nodes on Fast DDS or CycloneDDS
//! (`quadleg_ros2::ros2dds`).

use std::collections::BTreeMap;
use std::sync::mpsc::Receiver;
use std::time::Duration;

use quadleg_ros2::rmw_zenoh::{self, Node, Qos};
use quadleg_ros2::ros2dds;
use quadleg_ros2::schema::{self, MessageType};
use quadleg_ros2::topics::{self, LegTopics};
use quadleg_ros2::{Encoder, Topic};
use zenoh::Wait;
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::Publisher;
use zenoh::qos::CongestionControl;
use zenoh_ext::{AdvancedPublisher, AdvancedPublisherBuilderExt, CacheConfig, MissDetectionConfig};

use crate::error::BridgeError;
use crate::tap::{Item, Outcome, Tap, TapError, drain, unix_time_ns};

/// Samples the ROS 2 view may fall behind by before it loses any: 4 s of four
/// legs at 1 kHz.
const QUEUE: usize = 16_384;
/// The publisher wakes this often and sends what came meanwhile.
const BATCH: Duration = Duration::from_millis(5);
/// How long the view's zenoh session may take to close when the bridge stops.
const CLOSE: Duration = Duration::from_secs(1);
/// How long the stopping bridge waits for the view to send what it holds: a
/// hung router leaves the view's thread in a socket write until the router's
/// lease (10 s) runs out.
const PATIENCE: Duration = Duration::from_secs(2);

/// The node every topic belongs to.
pub const NAMESPACE: &str = topics::ROOT;
pub const NODE: &str = "quadleg_bridge";

/// Whose rules the ROS 2 view's keys and tokens follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Wire {
    /// rmw_zenoh's: ROS 2 nodes on rmw_zenoh connect to the same router.
    RmwZenoh,
    /// zenoh-plugin-ros2dds's: the router is (or reaches) that gateway, and ROS
    /// 2 nodes on DDS get the topics from it.
    Ros2dds,
}

impl Wire {
    /// For the bridge's messages: `rmw_zenoh, domain 0` or `zenoh-plugin-ros2dds`.
    pub fn describe(self, domain: u32) -> String {
        match self {
            Wire::RmwZenoh => format!("rmw_zenoh, domain {domain}"),
            Wire::Ros2dds => "zenoh-plugin-ros2dds".into(),
        }
    }
}

/// Where the ROS 2 view goes.
#[derive(Clone, Debug)]
pub struct Settings {
    pub wire: Wire,
    /// `ROS_DOMAIN_ID`: the first chunk of every key (rmw_zenoh's wire only;
    /// the DDS gateway's config sets its own).
    pub domain: u32,
    /// The zenoh router's endpoint, `tcp/127.0.0.1:7447` as rmw_zenoh's nodes use.
    pub router: String,
    /// Frames named `<leg>/<link>`.
    pub prefix_frames: bool,
}

/// One publisher as ROS 2's peers see it: its liveliness token and, on
/// rmw_zenoh's wire, its GID and sequence numbers.
struct RosPublisher {
    sender: Sender,
    /// The GID of every sample's attachment (rmw_zenoh's wire only).
    gid: Option<[u8; 16]>,
    /// The next sample's sequence number, from 1.
    sequence: i64,
    _token: LivelinessToken,
}

enum Sender {
    Volatile(Publisher<'static>),
    /// Keeps its last samples for subscribers that join later.
    Cached(AdvancedPublisher<'static>),
}

/// The zenoh session and the graph entities declared on it.
struct Graph {
    session: zenoh::Session,
    wire: Wire,
    node: Node,
    _node_token: Option<LivelinessToken>,
    /// The session's entity counter: the node took 0.
    next_id: u64,
}

impl Graph {
    fn publisher(
        &mut self,
        topic: &str,
        ty: &MessageType,
        qos: Qos,
    ) -> Result<RosPublisher, String> {
        self.next_id += 1;
        let (key, token) = match self.wire {
            Wire::RmwZenoh => (
                rmw_zenoh::topic_key(self.node.domain, topic, ty),
                self.node.publisher_token(self.next_id, topic, ty, qos),
            ),
            Wire::Ros2dds => (
                ros2dds::topic_key(topic),
                ros2dds::publisher_token(&self.node.zid, topic, ty, qos),
            ),
        };
        let sender = if qos.transient_local {
            let p = self
                .session
                .declare_publisher(key)
                .congestion_control(congestion(qos))
                .cache(CacheConfig::default().max_samples(qos.depth as usize))
                .sample_miss_detection(
                    MissDetectionConfig::default().sporadic_heartbeat(Duration::from_millis(500)),
                )
                .publisher_detection()
                .wait()
                .map_err(|e| format!("declaring {topic}: {e}"))?;
            Sender::Cached(p)
        } else {
            let p = self
                .session
                .declare_publisher(key)
                .congestion_control(congestion(qos))
                .wait()
                .map_err(|e| format!("declaring {topic}: {e}"))?;
            Sender::Volatile(p)
        };
        let declared = self
            .session
            .liveliness()
            .declare_token(&token)
            .wait()
            .map_err(|e| format!("the liveliness token of {topic}: {e}"))?;
        Ok(RosPublisher {
            sender,
            gid: (self.wire == Wire::RmwZenoh).then(|| rmw_zenoh::gid(&token)),
            sequence: 1,
            _token: declared,
        })
    }
}

/// A reliable topic waits for room on the way to the router rather than drop
/// a sample: only this tap's thread waits, and its queue (QUEUE) stands
/// between it and the control loop, which never does.
fn congestion(qos: Qos) -> CongestionControl {
    if qos.reliable {
        CongestionControl::Block
    } else {
        CongestionControl::Drop
    }
}

impl RosPublisher {
    /// Sends one CDR message, stamped `time_ns`, with rmw_zenoh's attachment
    /// where it has a GID.
    fn send(&mut self, cdr: &[u8], time_ns: u64) -> Result<(), String> {
        let attachment = self
            .gid
            .map(|gid| rmw_zenoh::attachment(self.sequence, time_ns as i64, &gid).to_vec());
        self.sequence += 1;
        let put = match &self.sender {
            Sender::Volatile(p) => p.put(cdr.to_vec()).attachment(attachment).wait(),
            Sender::Cached(p) => p.put(cdr.to_vec()).attachment(attachment).wait(),
        };
        put.map_err(|e| e.to_string())
    }
}

/// One leg's four topics.
struct LegPublishers {
    encoder: Encoder,
    by_topic: Vec<(Topic, RosPublisher)>,
}

/// Opens the session, declares the node (rmw_zenoh's wire), `/tf` and
/// `/robot_description`, so that an unreachable router fails now, and starts
/// the tap, which sends the URDF first.
pub fn start(settings: &Settings) -> Result<Tap, BridgeError> {
    let config = crate::settings::ros2_client(&settings.router)?;
    let session = zenoh::open(config)
        .wait()
        .map_err(|e| BridgeError::Session(format!("ROS 2 (router {}): {e}", settings.router)))?;
    let node = Node {
        domain: settings.domain,
        zid: session.zid().to_string(),
        id: 0,
        namespace: NAMESPACE.into(),
        name: NODE.into(),
    };
    // The gateway announces the DDS side's nodes itself.
    let node_token = match settings.wire {
        Wire::RmwZenoh => Some(
            session
                .liveliness()
                .declare_token(node.token())
                .wait()
                .map_err(|e| BridgeError::Session(format!("ROS 2 node token: {e}")))?,
        ),
        Wire::Ros2dds => None,
    };
    let mut graph = Graph {
        session,
        wire: settings.wire,
        node,
        _node_token: node_token,
        next_id: 0,
    };
    let failed = |e: String| BridgeError::Tap(format!("ROS 2 view: {e}"));
    let description = graph
        .publisher(topics::ROBOT_DESCRIPTION, &schema::STRING, Qos::LATCHED)
        .map_err(failed)?;
    let tf = graph
        .publisher(topics::TF, &schema::TF_MESSAGE, Qos::SAMPLES)
        .map_err(failed)?;
    let prefix = settings.prefix_frames;
    Ok(Tap::spawn("ROS 2 view", QUEUE, move |rx| {
        publish(rx, graph, description, tf, prefix)
    })?
    .with_patience(PATIENCE))
}

fn publish(
    rx: Receiver<Item>,
    mut graph: Graph,
    mut description: RosPublisher,
    mut tf: RosPublisher,
    prefix_frames: bool,
) -> Outcome {
    // Sent here, not by `start`: a put may wait for the router (Block), and only
    // this thread may wait.
    description
        .send(
            &quadleg_ros2::sample::string_message(quadleg_ros2::URDF),
            unix_time_ns(),
        )
        .map_err(|e| TapError::failed("ROS 2 view: the robot description", e))?;
    let mut legs: BTreeMap<String, LegPublishers> = BTreeMap::new();
    let mut sent = 0u64;
    let mut error = None;
    drain(&rx, BATCH, |item| {
        if error.is_some() {
            return;
        }
        let result = (|| -> Result<(), String> {
            if !legs.contains_key(&*item.leg) {
                let names = LegTopics::of(&item.leg);
                let mut by_topic = Vec::new();
                for topic in Topic::ALL.into_iter().filter(|t| *t != Topic::Tf) {
                    let p =
                        graph.publisher(topic.name(&names), topic.message_type(), Qos::SAMPLES)?;
                    by_topic.push((topic, p));
                }
                let frame_prefix = if prefix_frames {
                    format!("{}/", item.leg)
                } else {
                    String::new()
                };
                legs.insert(
                    item.leg.to_string(),
                    LegPublishers {
                        encoder: Encoder::new(&frame_prefix),
                        by_topic,
                    },
                );
            }
            let leg = legs.get_mut(&*item.leg).expect("inserted above");
            let Some(sample) = &item.sample else {
                return Ok(()); // the leg appeared: its publishers are declared
            };
            for (topic, cdr) in leg.encoder.encode(sample, item.time_ns) {
                let publisher = match topic {
                    Topic::Tf => &mut tf,
                    _ => {
                        let (_, p) = leg
                            .by_topic
                            .iter_mut()
                            .find(|(t, _)| *t == topic)
                            .expect("every leg topic has a publisher");
                        p
                    }
                };
                publisher.send(cdr, item.time_ns)?;
            }
            sent += 1;
            Ok(())
        })();
        if let Err(e) = result {
            error = Some(e);
        }
    });
    // A router that hangs would hold a plain close for zenoh's 10 s.
    if let Err(e) = graph.session.close().timeout(CLOSE).wait() {
        eprintln!("quadleg-bridge: ROS 2 view: closing its zenoh session: {e}");
    }
    match error {
        Some(e) => Err(TapError::failed("ROS 2 view", e)),
        None => Ok(format!(
            "ROS 2 view ({}): {sent} samples of {} legs published",
            graph.wire.describe(graph.node.domain),
            legs.len()
        )),
    }
}
