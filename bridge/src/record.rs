//! `--record FILE.mcap`: every sample of every leg into one ROS 2 bag, written
//! on the tap's own thread.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use std::sync::mpsc::Receiver;
use std::time::Duration;

use quadleg_ros2::{Options, Recorder};

use crate::error::BridgeError;
use crate::tap::{Item, Outcome, Tap, TapError, drain, unix_time_ns};

/// Samples the recording may fall behind by before it loses any: 32 s of one
/// leg at 1 kHz, 8.4 MB.
pub const QUEUE: usize = 32_768;

/// The writer wakes this often and writes what came meanwhile.
const BATCH: Duration = Duration::from_millis(10);

type FileRecorder = Recorder<BufWriter<File>>;

/// Opens `path` and starts the file now, so that a bad path or a full disk fails
/// before the bridge starts, and starts the tap that writes it.
pub fn start(path: &Path, prefix_frames: bool) -> Result<Tap, BridgeError> {
    let cannot = |e: &dyn std::fmt::Display| {
        BridgeError::Tap(format!("cannot record to {}: {e}", path.display()))
    };
    let file = File::create(path).map_err(|e| cannot(&e))?;
    let options = Options {
        library: concat!("quadleg-bridge ", env!("CARGO_PKG_VERSION")),
        robot_description: Some(quadleg_ros2::URDF),
        start_ns: unix_time_ns(),
        prefix_frames,
        ..Options::default()
    };
    let recorder = Recorder::new(BufWriter::with_capacity(1 << 16, file), &options)
        .map_err(|e| cannot(&chain(&e)))?;
    let path = path.to_path_buf();
    Tap::spawn("recording", QUEUE, move |rx| write(rx, recorder, &path))
}

/// An error with its causes: the MCAP writer's I/O error says what failed only
/// in its source.
fn chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        text.push_str(&format!(": {c}"));
        cause = c.source();
    }
    text
}

fn write(rx: Receiver<Item>, mut recorder: FileRecorder, path: &Path) -> Outcome {
    let what = format!("recording to {}", path.display());
    let fail = |e: &dyn std::fmt::Display| TapError::failed(what.clone(), e);
    let stopped = |e: &str| {
        eprintln!(
            "quadleg-bridge: {}; the recording stops, the bridge goes on",
            fail(&e)
        );
    };
    let mut samples = 0u64;
    let mut error = None;
    drain(&rx, BATCH, |item| {
        if error.is_some() {
            return; // the file is lost; keep draining
        }
        let Some(sample) = &item.sample else {
            return; // a leg appeared: its channels come with its first sample
        };
        match recorder.write(&item.leg, sample, item.time_ns) {
            Ok(()) => samples += 1,
            Err(e) => {
                stopped(&chain(&e));
                error = Some(chain(&e));
            }
        }
    });
    if let Some(e) = error {
        return Err(fail(&format!(
            "{e} after {samples} samples; the file is incomplete"
        )));
    }
    let messages = recorder.messages();
    let w = recorder.finish().map_err(|e| fail(&chain(&e)))?;
    w.into_inner()
        .map_err(|e| fail(&e.into_error()))?
        .sync_all()
        .map_err(|e| fail(&e))?;
    Ok(format!(
        "recorded {samples} samples ({messages} messages) to {}",
        path.display()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_that_cannot_be_written_is_refused_before_the_bridge_starts() {
        let e = start(Path::new("/nonexistent-quadleg-dir/run.mcap"), false).err();
        assert!(
            matches!(&e, Some(BridgeError::Tap(m)) if m.contains("cannot record to")),
            "{e:?}"
        );
    }
}
