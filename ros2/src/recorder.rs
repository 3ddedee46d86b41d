//! An MCAP file of samples that is a ROS 2 bag: profile `ros2`, every channel
//! with a `ros2msg` schema and CDR messages, `/robot_description` once.

use std::collections::BTreeMap;
use std::io::{Seek, Write};

pub use mcap::McapError;
use mcap::records::MessageHeader;

use quadleg_msgs::Telemetry;

use crate::sample::{Encoder, Topic, string_message};
use crate::schema::{self, MESSAGE_ENCODING, MessageType, SCHEMA_ENCODING};
use crate::topics::{self, LegTopics};

/// rosbag2's QoS of a topic as its MCAP channel metadata `offered_qos_profiles`:
/// reliable, keep-last, volatile, or transient-local for `/robot_description`
/// so that `ros2 bag play` latches it.
fn qos(latched: bool) -> BTreeMap<String, String> {
    let durability = if latched { 1 } else { 2 };
    let forever = "\n    sec: 9223372036\n    nsec: 854775807";
    let yaml = format!(
        "- history: 3\n  depth: 0\n  reliability: 1\n  durability: {durability}\n  deadline:{forever}\n  lifespan:{forever}\n  liveliness: 1\n  liveliness_lease_duration:{forever}\n  avoid_ros_namespace_conventions: false"
    );
    BTreeMap::from([("offered_qos_profiles".to_owned(), yaml)])
}

/// What a recording is made with.
#[derive(Clone, Debug)]
pub struct Options<'a> {
    /// The MCAP header's `library`.
    pub library: &'a str,
    /// The URDF for `/robot_description`, written once at `start_ns`.
    pub robot_description: Option<&'a str>,
    pub start_ns: u64,
    /// Name each leg's TF frames `<leg>/<link>` instead of the URDF's `<link>`
    /// (for several legs in one file).
    pub prefix_frames: bool,
    /// A chunk ends once it holds this many bytes (1 MiB by default). Chunks
    /// stream to the file as they fill; a bounded chunk bounds the writer's
    /// memory (its message index) and what a killed recorder loses.
    pub chunk_size: u64,
}

impl Default for Options<'_> {
    fn default() -> Self {
        Self {
            library: concat!("quadleg-ros2 ", env!("CARGO_PKG_VERSION")),
            robot_description: None,
            start_ns: 0,
            prefix_frames: false,
            chunk_size: mcap::WriteOptions::DEFAULT_CHUNK_SIZE,
        }
    }
}

struct LegChannels {
    encoder: Encoder,
    /// The channel id of each [`Topic::ALL`].
    channels: [u16; Topic::ALL.len()],
}

/// Writes samples of any number of legs into one MCAP file.
pub struct Recorder<W: Write + Seek> {
    writer: mcap::Writer<W>,
    legs: BTreeMap<String, LegChannels>,
    prefix_frames: bool,
    messages: u64,
}

impl<W: Write + Seek> Recorder<W> {
    pub fn new(w: W, options: &Options) -> Result<Self, McapError> {
        let mut writer = mcap::WriteOptions::new()
            .profile("ros2")
            .library(options.library)
            .compression(None)
            .use_chunks(true)
            .chunk_size(Some(options.chunk_size))
            .create(w)?;
        let mut messages = 0;
        if let Some(urdf) = options.robot_description {
            let id = channel(
                &mut writer,
                topics::ROBOT_DESCRIPTION,
                &schema::STRING,
                true,
            )?;
            let header = MessageHeader {
                channel_id: id,
                sequence: 0,
                log_time: options.start_ns,
                publish_time: options.start_ns,
            };
            writer.write_to_known_channel(&header, &string_message(urdf))?;
            messages += 1;
        }
        Ok(Self {
            writer,
            legs: BTreeMap::new(),
            prefix_frames: options.prefix_frames,
            messages,
        })
    }

    /// Writes the messages of `sample` of `leg`, logged and stamped at `time_ns`.
    pub fn write(&mut self, leg: &str, sample: &Telemetry, time_ns: u64) -> Result<(), McapError> {
        if !self.legs.contains_key(leg) {
            let names = LegTopics::of(leg);
            let mut channels = [0; Topic::ALL.len()];
            for (id, topic) in channels.iter_mut().zip(Topic::ALL) {
                *id = channel(
                    &mut self.writer,
                    topic.name(&names),
                    topic.message_type(),
                    false,
                )?;
            }
            let prefix = if self.prefix_frames {
                format!("{leg}/")
            } else {
                String::new()
            };
            let encoder = Encoder::new(&prefix);
            self.legs
                .insert(leg.to_owned(), LegChannels { encoder, channels });
        }
        let l = self.legs.get_mut(leg).expect("inserted above");
        let header = |channel_id| MessageHeader {
            channel_id,
            // MCAP's per-publisher counter: the sample's seq, wrapping at 2³².
            sequence: sample.seq as u32,
            log_time: time_ns,
            publish_time: time_ns,
        };
        for ((_, bytes), &id) in l.encoder.encode(sample, time_ns).iter().zip(&l.channels) {
            self.writer.write_to_known_channel(&header(id), bytes)?;
        }
        self.messages += Topic::ALL.len() as u64;
        Ok(())
    }

    /// Messages written so far.
    pub fn messages(&self) -> u64 {
        self.messages
    }

    /// Writes the last chunk, the summary and the footer, and returns the writer.
    pub fn finish(mut self) -> Result<W, McapError> {
        self.writer.finish()?;
        Ok(self.writer.into_inner())
    }
}

fn channel<W: Write + Seek>(
    w: &mut mcap::Writer<W>,
    topic: &str,
    ty: &MessageType,
    latched: bool,
) -> Result<u16, McapError> {
    let schema = w.add_schema(ty.name, SCHEMA_ENCODING, ty.text().as_bytes())?;
    w.add_channel(schema, topic, MESSAGE_ENCODING, &qos(latched))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Cursor;

    /// What one sample costs to encode and write (printed; run with --release
    /// --nocapture for the figure in docs/visualize.md).
    #[test]
    fn cost_of_a_sample() {
        let path =
            std::env::temp_dir().join(format!("quadleg-ros2-cost-{}.mcap", std::process::id()));
        let file =
            std::io::BufWriter::with_capacity(1 << 16, std::fs::File::create(&path).unwrap());
        let mut r = Recorder::new(file, &Options::default()).unwrap();
        let n = 20_000u64;
        let start = std::time::Instant::now();
        for k in 0..n {
            let s = Telemetry {
                tick: k,
                seq: k,
                q: [0.001 * k as f64, -3.0, 1.0],
                ..Telemetry::default()
            };
            r.write("leg0", &s, k * 1_000_000).unwrap();
        }
        r.finish().unwrap();
        let each = start.elapsed() / n as u32;
        let size = std::fs::metadata(&path).unwrap().len();
        let _ = std::fs::remove_file(&path);
        eprintln!(
            "one sample: {each:?} to encode and write, {} bytes in the file",
            size / n
        );
        assert!(size / n < 1200);
    }

    #[test]
    fn one_file_two_legs() {
        let mut r = Recorder::new(
            Cursor::new(Vec::new()),
            &Options {
                robot_description: Some("<robot name=\"x\"/>"),
                ..Options::default()
            },
        )
        .unwrap();
        for k in 0..10u64 {
            let s = Telemetry {
                tick: k,
                seq: k,
                ..Telemetry::default()
            };
            r.write("leg0", &s, k * 1_000_000).unwrap();
            r.write("leg1", &s, k * 1_000_000).unwrap();
        }
        assert_eq!(r.messages(), 1 + 2 * 10 * 5);
        let bytes = r.finish().unwrap().into_inner();
        let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
        let stats = summary.stats.expect("statistics");
        assert_eq!(stats.message_count, 101);
        // /tf is one channel for both legs; five schemas in all.
        assert_eq!(summary.channels.len(), 1 + 2 * 4 + 1);
        assert_eq!(summary.schemas.len(), 5);
        let tf = summary
            .channels
            .values()
            .find(|c| c.topic == topics::TF)
            .unwrap();
        assert_eq!(tf.schema.as_ref().unwrap().name, "tf2_msgs/msg/TFMessage");
        assert_eq!(tf.message_encoding, "cdr");
    }
}
