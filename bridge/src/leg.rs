//! One bridged leg: its iceoryx2 telemetry subscriber, its zenoh publisher, its
//! liveliness token and its status queryable.

use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;
use iceoryx2::service::port_factory::publish_subscribe::PortFactory as PubSubFactory;
use quadleg_ipc::SetupError;
use quadleg_ipc::telemetry::{open_service, shortfall, subscriber_buffer};
use quadleg_msgs::Telemetry;
use quadleg_msgs::names::{LegName, Services};
use zenoh::bytes::Encoding;
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::Publisher;
use zenoh::qos::CongestionControl;
use zenoh::query::Queryable;
use zenoh::{Session, Wait};

use crate::error::BridgeError;
use crate::tap::Taps;
use crate::wire::{self, RECORD, SCHEMA};

type S = ipc::Service;

/// Rate control: publish every `decimate`-th sample. With `batch` = 1 (the
/// default) batching is adaptive: whatever is waiting goes out as one message, up
/// to `max_batch` records. With `batch` = N > 1, messages hold exactly N records,
/// and a partial batch goes out after `flush`.
#[derive(Clone, Copy, Debug)]
pub struct Rate {
    pub decimate: u64,
    pub batch: usize,
    pub max_batch: usize,
    pub flush: Duration,
}

#[derive(Default)]
struct Counters {
    latest: Option<Telemetry>,
    received: u64,
    lost: u64,
    published: u64,
}

pub struct BridgedLeg {
    pub leg: LegName,
    /// The leg's name for the taps, shared by every sample handed to them.
    name: Arc<str>,
    service: PubSubFactory<S, Telemetry, ()>,
    subscriber: Subscriber<S, Telemetry, ()>,
    publisher: Publisher<'static>,
    _token: LivelinessToken,
    _status: Queryable<()>,
    counters: Arc<Mutex<Counters>>,
    next_seq: Option<u64>,
    batch: Vec<u8>,
    batch_started: Instant,
    /// When the leg's last telemetry publisher went away, if it has.
    orphaned_since: Option<Instant>,
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

impl BridgedLeg {
    /// The leg's name as the taps get it.
    pub fn name(&self) -> &Arc<str> {
        &self.name
    }

    pub fn new(node: &Node<S>, session: &Session, leg: LegName) -> Result<Self, BridgeError> {
        let service = open_service(node, &leg)?;
        if let Some(note) = shortfall(&leg, &service) {
            eprintln!("quadleg-bridge: {note}");
        }
        let subscriber = service
            .subscriber_builder()
            .buffer_size(subscriber_buffer(&service))
            .create()
            .map_err(|e| {
                SetupError::new(
                    "cannot subscribe to",
                    format!("the telemetry of leg `{leg}`"),
                    e,
                )
            })?;
        let zenoh = |what: &'static str| {
            let leg = leg.clone();
            move |e: zenoh::Error| BridgeError::Zenoh {
                leg,
                what,
                detail: e.to_string(),
            }
        };
        let keys = Services::of(&leg).zenoh_keys(&leg);
        let key = keys.telemetry.clone();
        let publisher = session
            .declare_publisher(key.clone())
            .congestion_control(CongestionControl::Drop)
            .express(true)
            .encoding(Encoding::APPLICATION_OCTET_STREAM.with_schema(SCHEMA))
            .wait()
            .map_err(zenoh("cannot declare the zenoh publisher"))?;
        let token = session
            .liveliness()
            .declare_token(keys.alive)
            .wait()
            .map_err(zenoh("cannot declare the liveliness token"))?;
        let counters = Arc::new(Mutex::new(Counters::default()));
        let status = {
            let counters = Arc::clone(&counters);
            let name = leg.to_string();
            session
                .declare_queryable(keys.status)
                .callback(move |query| {
                    let c = lock(&counters);
                    let json = wire::status_json(
                        &name,
                        c.latest.as_ref(),
                        c.received,
                        c.lost,
                        c.published,
                    );
                    drop(c);
                    let _ = query
                        .reply(query.key_expr().clone(), json)
                        .encoding(Encoding::APPLICATION_JSON)
                        .wait();
                })
                .wait()
                .map_err(zenoh("cannot declare the status queryable"))?
        };
        Ok(Self {
            name: Arc::from(leg.as_str()),
            leg,
            service,
            subscriber,
            publisher,
            _token: token,
            _status: status,
            counters,
            next_seq: None,
            batch: Vec::new(),
            batch_started: Instant::now(),
            orphaned_since: None,
        })
    }

    /// Forwards every pending sample, and offers it to the taps (which never
    /// block); returns how many were received.
    pub fn pump(&mut self, rate: &Rate, taps: &mut Taps) -> Result<usize, BridgeError> {
        let mut n = 0;
        while let Some(sample) = self
            .subscriber
            .receive()
            .map_err(|e| BridgeError::Receive {
                leg: self.leg.clone(),
                detail: format!("{e:?}"),
            })?
        {
            let t = *sample;
            drop(sample);
            n += 1;
            let mut c = lock(&self.counters);
            c.received += 1;
            // A new publisher (a new FMU instance) starts again from 0.
            match self.next_seq {
                Some(expected) if t.seq > expected => c.lost += t.seq - expected,
                _ => {}
            }
            self.next_seq = Some(t.seq + 1);
            c.latest = Some(t);
            drop(c);
            taps.offer(&self.name, &t);
            if t.seq % rate.decimate == 0 {
                if self.batch.is_empty() {
                    self.batch_started = Instant::now();
                }
                wire::encode(&t, &mut self.batch);
                let chunk = if rate.batch > 1 {
                    rate.batch
                } else {
                    rate.max_batch
                };
                if self.batch.len() >= chunk * RECORD {
                    self.flush()?;
                }
            }
        }
        let due = rate.batch <= 1 || self.batch_started.elapsed() >= rate.flush;
        if !self.batch.is_empty() && due {
            self.flush()?;
        }
        Ok(n)
    }

    fn flush(&mut self) -> Result<(), BridgeError> {
        let records = (self.batch.len() / RECORD) as u64;
        let payload = std::mem::take(&mut self.batch);
        // Counted before the put: a subscriber that already has these records and
        // asks for the status (another thread answers it) sees them counted. A
        // put that fails takes its count back, and stops the bridge.
        lock(&self.counters).published += records;
        // Congestion control Drop: a slow zenoh subscriber loses messages, the bridge never waits.
        self.publisher.put(payload).wait().map_err(|e| {
            lock(&self.counters).published -= records;
            BridgeError::Zenoh {
                leg: self.leg.clone(),
                what: "zenoh put",
                detail: e.to_string(),
            }
        })
    }

    /// Whether any controller still publishes this leg's telemetry; a leg without
    /// one for `grace` is gone.
    pub fn gone(&mut self, grace: Duration) -> bool {
        if self.service.dynamic_config().number_of_publishers() > 0 {
            self.orphaned_since = None;
            return false;
        }
        let since = *self.orphaned_since.get_or_insert_with(Instant::now);
        since.elapsed() >= grace
    }
}
