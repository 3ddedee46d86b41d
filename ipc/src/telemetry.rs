//! The controller's telemetry publisher: one sample per control tick on
//! `quadleg/<leg>/telemetry`, never waiting for any subscriber.

use std::time::{Duration, Instant};

use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::prelude::*;

use quadleg_msgs::names::{LegName, Services, TELEMETRY_WAKE};
use quadleg_msgs::settings::telemetry::{
    MAX_NODES, MAX_PUBLISHERS, MAX_SUBSCRIBERS, SUBSCRIBER_BUFFER, WAKE_PORTS,
};
use quadleg_msgs::{TELEMETRY_VERSION, Telemetry};

use crate::error::{SetupError, TelemetryError};
use crate::node::{Role, node, service_name};

type S = ipc_threadsafe::Service;

/// Opens the telemetry service of `leg`, creating it with this build's settings
/// if it does not exist.
///
/// An opener asks only for what it needs: a service that a peer made with
/// smaller buffers, a shorter history or fewer ports (an earlier `docs/ipc.md`
/// said 256) is opened as it is, and [`shortfall`] says what it lacks, for the
/// caller's log. The payload's type name (its `.vN`) must match.
pub fn open_service<T: Service>(
    node: &Node<T>,
    leg: &LegName,
) -> Result<
    iceoryx2::service::port_factory::publish_subscribe::PortFactory<T, Telemetry, ()>,
    SetupError,
> {
    use iceoryx2::service::builder::publish_subscribe::{
        PublishSubscribeOpenError as Open, PublishSubscribeOpenOrCreateError as OpenOrCreate,
    };
    let name = Services::of(leg).telemetry;
    let service = service_name(&name)?;
    let builder = || {
        node.service_builder(&service)
            .publish_subscribe::<Telemetry>()
    };
    let made = builder()
        .enable_safe_overflow(true)
        .subscriber_max_buffer_size(SUBSCRIBER_BUFFER)
        // A reader that joins late (the bridge, woken by the announcement) first
        // gets the samples it missed, up to a full buffer.
        .history_size(SUBSCRIBER_BUFFER)
        .max_subscribers(MAX_SUBSCRIBERS)
        .max_publishers(MAX_PUBLISHERS)
        .max_nodes(MAX_NODES)
        .open_or_create();
    match made {
        Err(OpenOrCreate::PublishSubscribeOpenError(
            Open::DoesNotSupportRequestedMinBufferSize
            | Open::DoesNotSupportRequestedMinHistorySize
            | Open::DoesNotSupportRequestedAmountOfPublishers
            | Open::DoesNotSupportRequestedAmountOfSubscribers
            | Open::DoesNotSupportRequestedAmountOfNodes,
        )) => builder()
            .enable_safe_overflow(true)
            .open()
            .map_err(SetupError::of("cannot open", &name)),
        made => made.map_err(SetupError::of("cannot open", &name)),
    }
}

/// What an existing telemetry service lacks against this build's settings, as a
/// sentence for the log; `None` when it has them all. Such a service still works:
/// a reader that joins late gets a shorter history, one that stalls overflows
/// sooner.
pub fn shortfall<T: Service>(
    leg: &LegName,
    service: &iceoryx2::service::port_factory::publish_subscribe::PortFactory<T, Telemetry, ()>,
) -> Option<String> {
    let c = service.static_config();
    let short: Vec<String> = [
        ("a history of", c.history_size(), SUBSCRIBER_BUFFER),
        (
            "subscriber buffers of",
            c.subscriber_max_buffer_size(),
            SUBSCRIBER_BUFFER,
        ),
        (
            "room for subscribers:",
            c.max_subscribers(),
            MAX_SUBSCRIBERS,
        ),
        ("room for publishers:", c.max_publishers(), MAX_PUBLISHERS),
        ("room for nodes:", c.max_nodes(), MAX_NODES),
    ]
    .into_iter()
    .filter(|(_, has, wants)| has < wants)
    .map(|(what, has, wants)| format!("{what} {has} (this build makes {wants})"))
    .collect();
    (!short.is_empty()).then(|| {
        format!(
            "the telemetry service of leg `{leg}` was made by a peer with {}; telemetry flows, and a reader that joins late or stalls keeps fewer samples",
            short.join(", ")
        )
    })
}

/// The subscriber buffer to ask of `service`: this build's, or the service's
/// largest when a peer made it smaller.
pub fn subscriber_buffer<T: Service>(
    service: &iceoryx2::service::port_factory::publish_subscribe::PortFactory<T, Telemetry, ()>,
) -> usize {
    SUBSCRIBER_BUFFER.min(service.static_config().subscriber_max_buffer_size())
}

/// The [`TELEMETRY_WAKE`] event ids, as iceoryx2 takes them
/// (`quadleg_msgs::settings::telemetry`).
pub mod wake {
    use iceoryx2::prelude::EventId;
    use quadleg_msgs::settings::telemetry as settings;

    /// Samples were published.
    pub const SAMPLES: EventId = EventId::new(settings::WAKE_SAMPLES);
    /// A publisher started: a new leg may have appeared.
    pub const ANNOUNCED: EventId = EventId::new(settings::WAKE_ANNOUNCED);
    /// A publisher notifies SAMPLES at most this often.
    pub const INTERVAL: std::time::Duration = settings::WAKE_INTERVAL;
}

/// Opens the [`TELEMETRY_WAKE`] event, creating it if needed.
pub fn open_wake<T: Service>(
    node: &Node<T>,
) -> Result<iceoryx2::service::port_factory::event::PortFactory<T>, SetupError> {
    node.service_builder(&service_name(TELEMETRY_WAKE)?)
        .event()
        .max_nodes(WAKE_PORTS)
        .max_notifiers(WAKE_PORTS)
        .max_listeners(MAX_SUBSCRIBERS)
        .event_id_max_value(quadleg_msgs::settings::telemetry::WAKE_ANNOUNCED)
        .open_or_create()
        .map_err(SetupError::of("cannot open", TELEMETRY_WAKE))
}

pub struct TelemetryPublisher {
    publisher: Publisher<S, Telemetry, ()>,
    /// What the service lacks, if a peer made it smaller ([`shortfall`]).
    note: Option<String>,
    seq: u64,
    /// Wakes readers; none if the event could not be opened (readers then poll).
    wake: Option<(Notifier<S>, Instant)>,
    _service: iceoryx2::service::port_factory::publish_subscribe::PortFactory<S, Telemetry, ()>,
    _node: Node<S>,
}

impl TelemetryPublisher {
    pub fn new(leg: &LegName) -> Result<Self, SetupError> {
        let node = node::<S>(&format!("quadleg-telemetry-{leg}"), Role::Guest)?;
        let service = open_service(&node, leg)?;
        let note = shortfall(leg, &service);
        let publisher = service
            .publisher_builder()
            .backpressure_strategy(BackpressureStrategy::DiscardData)
            .create()
            .map_err(|e| {
                SetupError::new("cannot publish telemetry of leg", format!("`{leg}`"), e)
            })?;
        // Announce the leg, then wake readers as samples come. A failure here costs
        // readers their wake-ups, never the controller its telemetry.
        let wake = open_wake(&node)
            .ok()
            .and_then(|w| w.notifier_builder().create().ok());
        if let Some(n) = &wake {
            let _ = n.notify_with_custom_event_id(wake::ANNOUNCED);
        }
        let long_ago = Instant::now()
            .checked_sub(Duration::from_secs(1))
            .unwrap_or_else(Instant::now);
        Ok(Self {
            publisher,
            note,
            seq: 0,
            wake: wake.map(|n| (n, long_ago)),
            _service: service,
            _node: node,
        })
    }

    /// What the service lacks, if a peer made it with smaller settings: for the
    /// owner's log.
    pub fn note(&self) -> Option<&str> {
        self.note.as_deref()
    }

    /// Publishes `sample` with the next sequence number. Never blocks; a failed send
    /// is reported, not retried.
    #[inline]
    pub fn publish(&mut self, mut sample: Telemetry) -> Result<(), TelemetryError> {
        sample.version = TELEMETRY_VERSION;
        sample.seq = self.seq;
        self.seq += 1;
        let slot = self
            .publisher
            .loan_uninit()
            .map_err(|e| TelemetryError::Loan(format!("{e:?}")))?;
        slot.write_payload(sample)
            .send()
            .map_err(|e| TelemetryError::Send(format!("{e:?}")))?;
        if let Some((notifier, last)) = &mut self.wake {
            let now = Instant::now();
            if now - *last >= wake::INTERVAL {
                let _ = notifier.notify_with_custom_event_id(wake::SAMPLES);
                *last = now;
            }
        }
        Ok(())
    }
}
