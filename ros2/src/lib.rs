//! The ROS 2 view of quadleg's telemetry: each sample as ROS 2 messages in
//! CDR, with their `ros2msg` schemas, and an MCAP writer whose files are ROS 2
//! bags (`docs/visualize.md`).
//!
//! - [`topics`]: every topic name, the one definition.
//! - [`schema`]: the message types and their schema texts, from the `.msg`
//!   files vendored under `ros2/msg/`.
//! - [`cdr`]: the CDR encoder.
//! - [`frames`]: the URDF's link and joint names, and the link frames at q.
//! - [`sample`]: one sample as its messages ([`Encoder`]).
//! - [`recorder`]: samples into an MCAP file ([`Recorder`]).
//!
//! The crate knows no transport: the bridge feeds it iceoryx2 telemetry, the
//! study its runs.

pub mod cdr;
pub mod frames;
pub mod recorder;
pub mod sample;
pub mod schema;
pub mod topics;

pub use recorder::{Options, Recorder};
pub use sample::{Encoder, LegSample, Topic};
