//! `--ros2`: every leg in the ROS 2 graph, live, as rmw_zenoh's nodes see it
//! (`quadleg_ros2::rmw_zenoh`): one node, `/quadleg/quadleg_bridge`, connected
//! to a zenoh router as a client, publishing each leg's joint states, foot,
//! desired foot and metrics under `/quadleg/<leg>/`, the links on `/tf`, and the
//! URDF on `/robot_description` (transient local: a node that joins later gets
//! it). Only publishers: nothing from ROS 2 reaches the leg. The messages are
//! the recording's, written on the tap's own thread.

use std::collections::BTreeMap;
use std::sync::mpsc::Receiver;
use std::time::Duration;

use quadleg_ros2::rmw_zenoh::{self, Node, Qos};
use quadleg_ros2::schema::{self, MessageType};
use quadleg_ros2::topics::{self, LegTopics};
use quadleg_ros2::{Encoder, Topic};
use zenoh::Wait;
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::Publisher;
use zenoh_ext::{AdvancedPublisher, AdvancedPublisherBuilderExt, CacheConfig, MissDetectionConfig};

use crate::error::BridgeError;
use crate::tap::{Item, Outcome, Tap, TapError, drain, unix_time_ns};

/// Samples the ROS 2 view may fall behind by before it loses any: 4 s of four
/// legs at 1 kHz.
const QUEUE: usize = 16_384;
/// The publisher wakes this often and sends what came meanwhile.
const BATCH: Duration = Duration::from_millis(5);

/// The node every topic belongs to.
pub const NAMESPACE: &str = topics::ROOT;
pub const NODE: &str = "quadleg_bridge";

/// Where the ROS 2 view goes.
#[derive(Clone, Debug)]
pub struct Settings {
    /// `ROS_DOMAIN_ID`: the first chunk of every key.
    pub domain: u32,
    /// The zenoh router's endpoint, `tcp/127.0.0.1:7447` as rmw_zenoh's nodes use.
    pub router: String,
    /// Frames named `<leg>/<link>`.
    pub prefix_frames: bool,
}

/// One publisher as rmw_zenoh's peers see it: its liveliness token, its GID
/// and its sequence numbers.
struct RosPublisher {
    sender: Sender,
    gid: [u8; 16],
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
    node: Node,
    _node_token: LivelinessToken,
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
        let token = self.node.publisher_token(self.next_id, topic, ty, qos);
        let key = rmw_zenoh::topic_key(self.node.domain, topic, ty);
        let sender = if qos.transient_local {
            let p = self
                .session
                .declare_publisher(key)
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
            gid: rmw_zenoh::gid(&token),
            sequence: 1,
            _token: declared,
        })
    }
}

impl RosPublisher {
    /// Sends one CDR message with its attachment, stamped `time_ns`.
    fn send(&mut self, cdr: &[u8], time_ns: u64) -> Result<(), String> {
        let attachment = rmw_zenoh::attachment(self.sequence, time_ns as i64, &self.gid);
        self.sequence += 1;
        let put = match &self.sender {
            Sender::Volatile(p) => p.put(cdr.to_vec()).attachment(attachment.to_vec()).wait(),
            Sender::Cached(p) => p.put(cdr.to_vec()).attachment(attachment.to_vec()).wait(),
        };
        put.map_err(|e| e.to_string())
    }
}

/// One leg's four topics.
struct LegPublishers {
    encoder: Encoder,
    by_topic: Vec<(Topic, RosPublisher)>,
}

/// Opens the session, declares the node, `/tf` and `/robot_description` (and
/// sends the URDF), so that an unreachable router fails now, and starts the tap.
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
    let node_token = session
        .liveliness()
        .declare_token(node.token())
        .wait()
        .map_err(|e| BridgeError::Session(format!("ROS 2 node token: {e}")))?;
    let mut graph = Graph {
        session,
        node,
        _node_token: node_token,
        next_id: 0,
    };
    let failed = |e: String| BridgeError::Tap(format!("ROS 2 view: {e}"));
    let mut description = graph
        .publisher(topics::ROBOT_DESCRIPTION, &schema::STRING, Qos::LATCHED)
        .map_err(failed)?;
    description
        .send(
            &quadleg_ros2::sample::string_message(quadleg_ros2::URDF),
            unix_time_ns(),
        )
        .map_err(failed)?;
    let tf = graph
        .publisher(topics::TF, &schema::TF_MESSAGE, Qos::DEFAULT)
        .map_err(failed)?;
    let prefix = settings.prefix_frames;
    Tap::spawn("ROS 2 view", QUEUE, move |rx| {
        publish(rx, graph, description, tf, prefix)
    })
}

fn publish(
    rx: Receiver<Item>,
    mut graph: Graph,
    _description: RosPublisher,
    mut tf: RosPublisher,
    prefix_frames: bool,
) -> Outcome {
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
                        graph.publisher(topic.name(&names), topic.message_type(), Qos::DEFAULT)?;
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
            for (topic, cdr) in leg.encoder.encode(&item.sample, item.time_ns) {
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
    match error {
        Some(e) => Err(TapError::failed("ROS 2 view", e)),
        None => Ok(format!(
            "ROS 2 view (domain {}): {sent} samples of {} legs published",
            graph.node.domain,
            legs.len()
        )),
    }
}
