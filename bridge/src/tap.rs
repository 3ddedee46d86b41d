//! Taps on the bridge's stream of samples: the MCAP recording and the Foxglove
//! live view. Each tap is a thread behind a bounded queue. The receiving loop
//! only offers a sample to it, which never blocks: when a tap falls behind (a
//! slow or full disk, a stalled WebSocket) its queue fills and it loses samples,
//! counted, while the loop goes on receiving and forwarding over zenoh.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, TrySendError, sync_channel};
use std::thread::JoinHandle;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use crate::error::BridgeError;
use quadleg_msgs::Telemetry;

/// One sample for a tap: whose, what, and when the bridge took it.
#[derive(Clone, Debug)]
pub struct Item {
    pub leg: Arc<str>,
    /// `None` when the leg has just appeared, before its first sample: a tap
    /// that advertises topics (the ROS 2 view, the live view) does so then, so
    /// that its peers have matched them when the samples come.
    pub sample: Option<Telemetry>,
    /// CLOCK_REALTIME when the bridge received the sample from iceoryx2, ns:
    /// the messages' log time and header stamp.
    pub time_ns: u64,
}

/// Why a tap stopped working: what it was doing, and the library's message with
/// its causes; or its thread panicked.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TapError {
    #[error("{what}: {detail}")]
    Failed { what: String, detail: String },
    #[error("the {tap} thread panicked")]
    Panicked { tap: &'static str },
}

impl TapError {
    pub fn failed(what: impl Into<String>, detail: impl std::fmt::Display) -> Self {
        TapError::Failed {
            what: what.into(),
            detail: detail.to_string(),
        }
    }
}

/// What a tap says when it ends: its summary, or why it failed.
pub type Outcome = Result<String, TapError>;

/// How a tap ended, and the samples it had no room for.
#[derive(Debug)]
pub struct Closed {
    pub outcome: Outcome,
    pub dropped: u64,
    pub offered: u64,
}

impl Closed {
    /// "; N of M samples lost (the NAME fell behind)", or nothing.
    fn lost(&self, name: &str) -> String {
        if self.dropped > 0 {
            format!(
                "; {} of {} samples lost (the {name} fell behind)",
                self.dropped, self.offered
            )
        } else {
            String::new()
        }
    }
}

pub struct Tap {
    name: &'static str,
    tx: SyncSender<Item>,
    /// Samples the tap had no room for (only the loop's thread counts them).
    dropped: u64,
    offered: u64,
    worker: JoinHandle<Outcome>,
    /// Closed (without a message) when the worker returns.
    finished: Receiver<()>,
    /// How long `close` waits for the worker; `None`: as long as it takes.
    patience: Option<Duration>,
}

impl Tap {
    /// Starts `work` on its own thread, fed through a queue of `capacity` samples.
    pub fn spawn(
        name: &'static str,
        capacity: usize,
        work: impl FnOnce(Receiver<Item>) -> Outcome + Send + 'static,
    ) -> Result<Self, BridgeError> {
        let (tx, rx) = sync_channel(capacity);
        let (done, finished) = sync_channel::<()>(0);
        let worker = std::thread::Builder::new()
            .name(format!("quadleg-{name}"))
            .spawn(move || {
                let _done = done; // dropped on return or panic: `finished` closes
                work(rx)
            })
            .map_err(|e| BridgeError::Tap(format!("cannot start the {name} thread: {e}")))?;
        Ok(Self {
            name,
            tx,
            dropped: 0,
            offered: 0,
            worker,
            finished,
            patience: None,
        })
    }

    /// `close` waits at most `limit` for the tap, then leaves it behind: for a
    /// tap whose peer may hang (a network write can wait until a lease runs
    /// out), so that the bridge still stops promptly.
    pub fn with_patience(mut self, limit: Duration) -> Self {
        self.patience = Some(limit);
        self
    }

    /// Hands the tap a leg's announcement (`sample: None`); not a sample, so
    /// not counted. A tap with no room learns of the leg from its first sample
    /// instead.
    fn announce(&mut self, item: Item) {
        let _ = self.tx.try_send(item);
    }

    /// Hands `item` to the tap, or counts it lost if the tap has no room. Never blocks.
    #[inline]
    pub fn offer(&mut self, item: Item) {
        self.offered += 1;
        match self.tx.try_send(item) {
            Ok(()) => {}
            Err(TrySendError::Full(_) | TrySendError::Disconnected(_)) => self.dropped += 1,
        }
    }

    /// Closes the queue, waits for the tap to finish what it holds (or its
    /// patience), and reports.
    pub fn close(self) -> Closed {
        let Self {
            name,
            tx,
            dropped,
            offered,
            worker,
            finished,
            patience,
        } = self;
        drop(tx);
        if let Some(limit) = patience
            && finished.recv_timeout(limit) == Err(RecvTimeoutError::Timeout)
        {
            return Closed {
                outcome: Ok(format!(
                    "{name}: left behind, still sending after {} s (its peer takes nothing)",
                    limit.as_secs_f64()
                )),
                dropped,
                offered,
            };
        }
        let outcome = worker
            .join()
            .unwrap_or(Err(TapError::Panicked { tap: name }));
        Closed {
            outcome,
            dropped,
            offered,
        }
    }
}

/// Calls `f` on every item until the queue closes, waking at most once per
/// `period` and then taking everything queued: a wake-up per sample (a futex
/// wake and a context switch each) would cost more than the work itself.
pub fn drain(rx: &Receiver<Item>, period: Duration, mut f: impl FnMut(Item)) {
    while let Ok(item) = rx.recv() {
        f(item);
        rx.try_iter().for_each(&mut f);
        std::thread::sleep(period);
    }
}

/// Every tap the bridge runs.
#[derive(Default)]
pub struct Taps(Vec<Tap>);

impl Taps {
    pub fn push(&mut self, tap: Tap) {
        self.0.push(tap);
    }

    /// Tells every tap that `leg` appeared.
    pub fn appeared(&mut self, leg: &Arc<str>) {
        let item = Item {
            leg: Arc::clone(leg),
            sample: None,
            time_ns: unix_time_ns(),
        };
        for tap in &mut self.0 {
            tap.announce(item.clone());
        }
    }

    /// Offers a received telemetry record to every tap.
    #[inline]
    pub fn offer(&mut self, leg: &Arc<str>, t: &Telemetry) {
        if self.0.is_empty() {
            return;
        }
        let item = Item {
            leg: Arc::clone(leg),
            sample: Some(*t),
            time_ns: unix_time_ns(),
        };
        for tap in &mut self.0 {
            tap.offer(item.clone());
        }
    }

    /// Closes every tap; an error if any failed.
    pub fn close(self) -> Result<(), BridgeError> {
        let mut failed = Vec::new();
        for tap in self.0 {
            let name = tap.name;
            let closed = tap.close();
            let lost = closed.lost(name);
            match closed.outcome {
                Ok(s) => eprintln!("quadleg-bridge: {s}{lost}"),
                Err(e) => {
                    eprintln!("quadleg-bridge: {name}: {e}{lost}");
                    failed.push(name);
                }
            }
        }
        match failed.as_slice() {
            [] => Ok(()),
            names => Err(BridgeError::Tap(format!(
                "the {} failed",
                names.join(" and ")
            ))),
        }
    }
}

/// CLOCK_REALTIME, ns since the Unix epoch.
pub fn unix_time_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Barrier, Mutex};
    use std::time::{Duration, Instant};

    /// A tap whose worker is stuck (a disk that does not answer) never slows the
    /// offering loop: its queue fills, the rest is counted lost, and every offer
    /// returns at once.
    #[test]
    fn a_stuck_tap_never_blocks_the_loop() {
        let release = Arc::new(Barrier::new(2));
        let got = Arc::new(Mutex::new(0u64));
        let (r, g) = (Arc::clone(&release), Arc::clone(&got));
        let tap = Tap::spawn("test", 100, move |rx| {
            r.wait();
            *g.lock().unwrap() = rx.iter().count() as u64;
            Ok("done".into())
        })
        .unwrap();
        let mut taps = Taps::default();
        taps.push(tap);
        let leg: Arc<str> = Arc::from("leg0");
        let mut worst = Duration::ZERO;
        let start = Instant::now();
        for k in 0..100_000u64 {
            let t0 = Instant::now();
            taps.offer(
                &leg,
                &Telemetry {
                    tick: k,
                    ..Telemetry::default()
                },
            );
            worst = worst.max(t0.elapsed());
        }
        let total = start.elapsed();
        assert_eq!(taps.0[0].dropped, 100_000 - 100);
        release.wait();
        taps.close().unwrap();
        assert_eq!(*got.lock().unwrap(), 100);
        eprintln!(
            "100 000 offers to a stuck tap: {:.0} ns each on average, worst {worst:?}",
            total.as_nanos() as f64 / 1e5
        );
        assert!(total < Duration::from_millis(500), "{total:?}");
    }

    /// A tap with patience that never finishes (a write to a hung peer) is left
    /// behind after it, and says so; one that finishes in time reports its own.
    #[test]
    fn a_patient_close_leaves_a_hung_tap_behind_and_waits_for_a_quick_one() {
        let hung = Tap::spawn("hung", 10, |_rx| {
            std::thread::sleep(Duration::from_secs(3600));
            Ok("never".into())
        })
        .unwrap()
        .with_patience(Duration::from_millis(200));
        let started = Instant::now();
        let closed = hung.close();
        assert!(started.elapsed() < Duration::from_secs(2));
        assert!(closed.outcome.unwrap().contains("left behind"));
        let quick = Tap::spawn("quick", 10, |rx| Ok(format!("{} items", rx.iter().count())))
            .unwrap()
            .with_patience(Duration::from_secs(5));
        assert_eq!(quick.close().outcome.unwrap(), "0 items");
    }
}
