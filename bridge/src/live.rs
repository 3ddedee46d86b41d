//! `--foxglove [ADDR]`: the live view, a Foxglove WebSocket server (the
//! Foxglove SDK) offering the recording's channels. It is read-only: it
//! advertises no client publishing, services or parameters, only fetchAsset for
//! the URDF.

use std::collections::BTreeMap;
use std::net::SocketAddr;
use std::sync::mpsc::Receiver;
use std::sync::{Arc, OnceLock};
use std::time::Duration;

use foxglove::websocket::{ChannelView, Client, ServerListener};
use foxglove::{ChannelBuilder, PartialMetadata, RawChannel, Schema, WebSocketServer};
use quadleg_ros2::schema::{self, MESSAGE_ENCODING, MessageType, SCHEMA_ENCODING};
use quadleg_ros2::topics::{self, LegTopics};
use quadleg_ros2::{Encoder, Topic};

use crate::error::BridgeError;
use crate::tap::{Item, Outcome, Tap, TapError, drain};

/// Where `--foxglove` serves without an address.
pub const DEFAULT_ADDR: &str = "127.0.0.1:8765";

/// Samples the live view's thread may fall behind by.
pub const QUEUE: usize = 4096;

/// The live view's thread wakes this often and logs what came meanwhile: well
/// under a frame of a viewer's display.
const BATCH: Duration = Duration::from_millis(2);

/// Messages the SDK queues for each client (its default is 1024; the oldest are
/// dropped first): 6.5 s of one leg at 1 kHz, five messages a sample, so that a
/// client that stalls for a moment (a busy Python process, a GC pause, a slow
/// link) loses nothing.
pub const CLIENT_BACKLOG: usize = 32_768;

fn channel(topic: &str, ty: &'static MessageType) -> Result<Arc<RawChannel>, TapError> {
    ChannelBuilder::new(topic)
        .message_encoding(MESSAGE_ENCODING)
        .schema(Schema::new(ty.name, SCHEMA_ENCODING, ty.text().as_bytes()))
        .build_raw()
        .map_err(|e| TapError::failed(format!("cannot create the Foxglove channel {topic}"), e))
}

/// The protocol replays nothing to a new subscriber: this sends the URDF to each
/// client as it subscribes to `/robot_description`, as a latched ROS topic would.
struct Latch {
    robot_description: OnceLock<(Arc<RawChannel>, Vec<u8>)>,
}

impl ServerListener for Latch {
    fn on_subscribe(&self, client: Client, channel: ChannelView) {
        if let Some((rd, msg)) = self.robot_description.get()
            && channel.id() == rd.id()
        {
            rd.log_to_sink(msg, client.sink_id());
        }
    }
}

/// Starts the server on `addr` (its bound address is returned, port 0 chooses
/// one) and the tap that logs every sample to it.
pub fn start(addr: SocketAddr, prefix_frames: bool) -> Result<(Tap, SocketAddr), BridgeError> {
    let latch = Arc::new(Latch {
        robot_description: OnceLock::new(),
    });
    let server = WebSocketServer::new()
        .name("quadleg-bridge")
        .bind(addr.ip().to_string(), addr.port())
        .listener(Arc::clone(&latch) as Arc<dyn ServerListener>)
        .message_backlog_size(CLIENT_BACKLOG)
        .fetch_asset_handler_blocking_fn(|_client, uri: String| {
            if uri == quadleg_ros2::URDF_URI {
                Ok(quadleg_ros2::URDF.as_bytes().to_vec())
            } else {
                Err(format!(
                    "no asset {uri}: this server has {} only",
                    quadleg_ros2::URDF_URI
                ))
            }
        });
    // Not inside a tokio runtime: the SDK starts its own.
    let handle = server
        .start_blocking()
        .map_err(|e| BridgeError::Tap(format!("cannot serve Foxglove on {addr}: {e}")))?;
    let bound = SocketAddr::new(addr.ip(), handle.port());
    let rd = channel(topics::ROBOT_DESCRIPTION, &schema::STRING)?;
    let _ = latch
        .robot_description
        .set((rd, quadleg_ros2::sample::string_message(quadleg_ros2::URDF)));
    let tf = channel(topics::TF, &schema::TF_MESSAGE)?;
    let tap = Tap::spawn("live view", QUEUE, move |rx| {
        let outcome = serve(rx, &tf, prefix_frames);
        let _ = handle.stop();
        outcome
    })?;
    Ok((tap, bound))
}

struct LegChannels {
    encoder: Encoder,
    channels: Vec<Arc<RawChannel>>,
}

fn serve(rx: Receiver<Item>, tf: &Arc<RawChannel>, prefix_frames: bool) -> Outcome {
    let mut legs: BTreeMap<Arc<str>, LegChannels> = BTreeMap::new();
    let mut samples = 0u64;
    let mut failed = None;
    drain(&rx, BATCH, |item| {
        if failed.is_some() {
            return;
        }
        if let Err(e) = log(&mut legs, tf, prefix_frames, &item) {
            failed = Some(e);
        } else if item.sample.is_some() {
            samples += 1;
        }
    });
    if let Some(e) = failed {
        return Err(e);
    }
    Ok(format!(
        "live view served {samples} samples of {} legs",
        legs.len()
    ))
}

/// Logs one sample to its leg's channels (made when the leg appears), if
/// anyone watches.
fn log(
    legs: &mut BTreeMap<Arc<str>, LegChannels>,
    tf: &Arc<RawChannel>,
    prefix_frames: bool,
    item: &Item,
) -> Result<(), TapError> {
    if !legs.contains_key(&item.leg) {
        let names = LegTopics::of(&item.leg);
        let mut channels = Vec::with_capacity(Topic::ALL.len());
        for topic in Topic::ALL {
            channels.push(match topic {
                Topic::Tf => Arc::clone(tf),
                _ => channel(topic.name(&names), topic.message_type())?,
            });
        }
        let prefix = if prefix_frames {
            format!("{}/", item.leg)
        } else {
            String::new()
        };
        legs.insert(
            Arc::clone(&item.leg),
            LegChannels {
                encoder: Encoder::new(&prefix),
                channels,
            },
        );
    }
    let leg = legs.get_mut(&item.leg).expect("inserted above");
    let Some(sample) = &item.sample else {
        return Ok(());
    };
    // Encode only for someone watching.
    if !leg.channels.iter().any(|c| c.has_sinks()) {
        return Ok(());
    }
    let meta = PartialMetadata {
        log_time: Some(item.time_ns),
    };
    for ((_, bytes), ch) in leg
        .encoder
        .encode(sample, item.time_ns)
        .iter()
        .zip(&leg.channels)
    {
        ch.log_with_meta(bytes, meta);
    }
    Ok(())
}
