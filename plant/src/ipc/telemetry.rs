//! The controller's telemetry publisher: one sample per control tick on
//! `quadleg/<leg>/telemetry`, never waiting for any subscriber.

use iceoryx2::port::publisher::Publisher;
use iceoryx2::prelude::*;

use super::names::{LegName, Services};
use super::node::{Role, node, service_name};
use super::{PROTOCOL_VERSION, Telemetry};

type S = ipc_threadsafe::Service;

/// Room for a subscriber that polls every quarter second at 1 kHz.
pub const SUBSCRIBER_BUFFER: usize = 256;
pub const MAX_SUBSCRIBERS: usize = 8;
pub const MAX_PUBLISHERS: usize = 4;
pub const MAX_NODES: usize = 16;

/// Opens the telemetry service of `leg` (creating it if needed) for subscribers.
pub fn open_service<T: Service>(
    node: &Node<T>,
    leg: &LegName,
) -> Result<iceoryx2::service::port_factory::publish_subscribe::PortFactory<T, Telemetry, ()>, String>
{
    let name = Services::of(leg).telemetry;
    node.service_builder(&service_name(&name)?)
        .publish_subscribe::<Telemetry>()
        .enable_safe_overflow(true)
        .subscriber_max_buffer_size(SUBSCRIBER_BUFFER)
        // A reader that joins late (the bridge discovers legs every 100 ms) first
        // gets the newest samples it missed, up to a full buffer.
        .history_size(SUBSCRIBER_BUFFER)
        .max_subscribers(MAX_SUBSCRIBERS)
        .max_publishers(MAX_PUBLISHERS)
        .max_nodes(MAX_NODES)
        .open_or_create()
        .map_err(|e| format!("cannot open {name}: {e:?}"))
}

pub struct TelemetryPublisher {
    publisher: Publisher<S, Telemetry, ()>,
    seq: u64,
    _service: iceoryx2::service::port_factory::publish_subscribe::PortFactory<S, Telemetry, ()>,
    _node: Node<S>,
}

impl TelemetryPublisher {
    pub fn new(leg: &LegName) -> Result<Self, String> {
        let node = node::<S>(&format!("quadleg-telemetry-{leg}"), Role::Guest)?;
        let service = open_service(&node, leg)?;
        let publisher = service
            .publisher_builder()
            .backpressure_strategy(BackpressureStrategy::DiscardData)
            .create()
            .map_err(|e| format!("cannot publish telemetry of leg `{leg}`: {e:?}"))?;
        Ok(Self {
            publisher,
            seq: 0,
            _service: service,
            _node: node,
        })
    }

    /// Publishes `sample` with the next sequence number. Never blocks; a failed send
    /// is reported, not retried.
    #[inline]
    pub fn publish(&mut self, mut sample: Telemetry) -> Result<(), String> {
        sample.version = PROTOCOL_VERSION;
        sample.seq = self.seq;
        self.seq += 1;
        let slot = self
            .publisher
            .loan_uninit()
            .map_err(|e| format!("telemetry loan failed: {e:?}"))?;
        slot.write_payload(sample)
            .send()
            .map(|_| ())
            .map_err(|e| format!("telemetry send failed: {e:?}"))
    }
}
