//! The controller side of the contract: a [`PlantLink`] sends one request and waits
//! for the matching response, spinning for a bounded time and then blocking on the
//! leg's wake-up event, all under a timeout.
//!
//! Thread-safe ports (`ipc_threadsafe`), because an FMU host may call from any thread.

use std::time::{Duration, Instant};

use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;
use iceoryx2::service::builder::publish_subscribe::PublishSubscribeOpenError;
use iceoryx2::service::port_factory::publish_subscribe::PortFactory;

use quadleg_msgs::names::{LegName, Services};
use quadleg_msgs::settings::lockstep::IDLE_SPIN;
use quadleg_msgs::{
    LOCKSTEP_VERSION, PlantParams, PlantRequest, PlantResponse, flags, kind, status,
};

use crate::error::{LinkError, SetupError};
use crate::node::{Role, node, service_name};

type S = ipc_threadsafe::Service;

/// How a link waits for a response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaitPolicy {
    /// Busy-spin this long before blocking.
    pub spin: Duration,
    /// Give up after this long.
    pub timeout: Duration,
}

impl Default for WaitPolicy {
    fn default() -> Self {
        Self {
            spin: Duration::from_micros(200),
            timeout: Duration::from_secs(1),
        }
    }
}

/// A connection to the plant serving one leg.
pub struct PlantLink {
    leg: LegName,
    wait: WaitPolicy,
    seq: u64,
    /// Whether the next request asks the plant to notify us: set after a response
    /// had to be waited for beyond the spin, cleared when spinning sufficed.
    notify_next: bool,
    last_request: Option<Instant>,
    requests: Publisher<S, PlantRequest, ()>,
    responses: Subscriber<S, PlantResponse, ()>,
    wake_plant: Notifier<S>,
    woken: Listener<S>,
    _node: Node<S>,
}

// SAFETY-free: every field is Send + Sync with the thread-safe service type.
const _: fn() = || {
    fn send_sync<T: Send + Sync>() {}
    send_sync::<PlantLink>();
};

/// Opens a publish-subscribe service that only the plant creates.
fn open_pubsub<T: core::fmt::Debug + ZeroCopySend>(
    node: &Node<S>,
    leg: &LegName,
    name: &str,
) -> Result<PortFactory<S, T, ()>, LinkError> {
    match node
        .service_builder(&service_name(name)?)
        .publish_subscribe::<T>()
        .open()
    {
        Ok(f) => Ok(f),
        Err(PublishSubscribeOpenError::DoesNotExist) => Err(LinkError::NoPlant {
            leg: leg.clone(),
            service: name.to_owned(),
        }),
        Err(e) => Err(SetupError::new("cannot open", name, e).into()),
    }
}

impl PlantLink {
    /// Opens the leg's services, which only a plant creates: fails at once if none runs.
    pub fn connect(leg: &LegName, wait: WaitPolicy) -> Result<Self, LinkError> {
        let names = Services::of(leg);
        let node = node::<S>(&format!("quadleg-controller-{leg}"), Role::Guest)?;
        let request_service = open_pubsub::<PlantRequest>(&node, leg, &names.request)?;
        let response_service = open_pubsub::<PlantResponse>(&node, leg, &names.response)?;
        let open_event = |name: &str| {
            node.service_builder(&service_name(name)?)
                .event()
                .open()
                .map_err(|e| {
                    LinkError::from(SetupError::new(
                        "cannot open",
                        format!("{name} (is the plant for leg `{leg}` running?)"),
                        e,
                    ))
                })
        };
        let wake_service = open_event(&names.plant_wake)?;
        let woken_service = open_event(&names.controller_wake)?;
        let link = Self {
            requests: request_service
                .publisher_builder()
                .backpressure_strategy(BackpressureStrategy::DiscardData)
                .create()
                .map_err(SetupError::of("cannot publish on", &names.request))?,
            responses: response_service
                .subscriber_builder()
                .create()
                .map_err(SetupError::of("cannot subscribe to", &names.response))?,
            wake_plant: wake_service
                .notifier_builder()
                .create()
                .map_err(SetupError::of("cannot notify on", &names.plant_wake))?,
            woken: woken_service
                .listener_builder()
                .create()
                .map_err(SetupError::of("cannot listen on", &names.controller_wake))?,
            leg: leg.clone(),
            wait,
            seq: 0,
            notify_next: true,
            last_request: None,
            _node: node,
        };
        Ok(link)
    }

    pub fn leg(&self) -> &LegName {
        &self.leg
    }

    /// Sets the plant's parameters.
    pub fn configure(&mut self, params: PlantParams) -> Result<PlantResponse, LinkError> {
        self.call(PlantRequest {
            kind: kind::CONFIGURE,
            params,
            ..PlantRequest::default()
        })
    }

    /// Puts the leg at (q, q̇) and its clock at t.
    pub fn reset(&mut self, q: [f64; 3], qd: [f64; 3], t: f64) -> Result<PlantResponse, LinkError> {
        self.call(PlantRequest {
            kind: kind::RESET,
            q,
            qd,
            t,
            ..PlantRequest::default()
        })
    }

    /// Holds `tau` for `dt` seconds.
    #[inline]
    pub fn step(&mut self, tau: [f64; 3], dt: f64) -> Result<PlantResponse, LinkError> {
        self.call(PlantRequest {
            kind: kind::STEP,
            tau,
            dt,
            ..PlantRequest::default()
        })
    }

    /// One round trip: send, then wait for the response with the same sequence number.
    fn call(&mut self, mut req: PlantRequest) -> Result<PlantResponse, LinkError> {
        self.seq += 1;
        req.version = LOCKSTEP_VERSION;
        req.seq = self.seq;
        if self.notify_next {
            req.flags |= flags::NOTIFY;
        }
        let sent_at = Instant::now();
        // Zero-copy: the request is written once, into the shared segment.
        let unsent = |e: &dyn core::fmt::Debug| LinkError::Send {
            leg: self.leg.clone(),
            detail: format!("{e:?}"),
        };
        let slot = self.requests.loan_uninit().map_err(|e| unsent(&e))?;
        slot.write_payload(req).send().map_err(|e| unsent(&e))?;
        // A plant idle for long sleeps on its wake-up event.
        let plant_may_sleep = self
            .last_request
            .is_none_or(|t| sent_at - t > IDLE_SPIN / 2);
        if plant_may_sleep {
            let _ = self.wake_plant.notify();
        }
        self.last_request = Some(sent_at);
        let response = self.wait_for(req.seq, sent_at)?;
        if req.flags & flags::NOTIFY != 0 {
            let _ = self.woken.try_wait(|_| {});
        }
        if response.status != status::OK {
            return Err(LinkError::Refused {
                leg: self.leg.clone(),
                seq: req.seq,
                kind: req.kind,
                status: response.status,
            });
        }
        Ok(response)
    }

    fn take(&self, seq: u64) -> Result<Option<PlantResponse>, LinkError> {
        while let Some(sample) = self.responses.receive().map_err(|e| LinkError::Receive {
            leg: self.leg.clone(),
            detail: format!("{e:?}"),
        })? {
            if sample.seq == seq {
                return Ok(Some(*sample));
            }
            // An answer to an earlier, abandoned request: skip it.
        }
        Ok(None)
    }

    fn wait_for(&mut self, seq: u64, sent_at: Instant) -> Result<PlantResponse, LinkError> {
        let spin_until = sent_at + self.wait.spin;
        let deadline = sent_at + self.wait.timeout;
        let mut polls = 0u32;
        loop {
            if let Some(r) = self.take(seq)? {
                self.notify_next = false;
                return Ok(r);
            }
            polls = polls.wrapping_add(1);
            // Reading the clock costs as much as a poll: look at it every 32 polls.
            if polls.is_multiple_of(32) && Instant::now() >= spin_until {
                break;
            }
            core::hint::spin_loop();
        }
        // The plant is slow, descheduled or gone: block, and ask for notifications.
        self.notify_next = true;
        loop {
            if let Some(r) = self.take(seq)? {
                return Ok(r);
            }
            let now = Instant::now();
            if now >= deadline {
                return Err(LinkError::Timeout {
                    leg: self.leg.clone(),
                    timeout: self.wait.timeout,
                    seq,
                });
            }
            // Wake on the plant's notification, or re-check after at most 1 ms
            // (this request may have gone out without the notify flag).
            let slice = (deadline - now).min(Duration::from_millis(1));
            let _ = self.woken.timed_wait(|_| {}, slice);
        }
    }
}
