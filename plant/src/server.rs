//! The plant side of the contract: one [`LegServer`] per leg, each integrating the
//! leg with the same [`Plant`] code the embedded loop uses, so results match bit
//! for bit.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;

use quadleg_ipc::SetupError;
use quadleg_ipc::node::service_name;
use quadleg_ipc::params::leg_from;
use quadleg_leg::{Leg, Plant, PlantConfig, State, Vec3};
use quadleg_msgs::names::{LegName, Services};
use quadleg_msgs::settings::lockstep::{BUFFER, IDLE_SPIN, MAX_NODES};
use quadleg_msgs::{LOCKSTEP_VERSION, PlantRequest, PlantResponse, flags, kind, status};

use crate::error::PlantError;

type S = ipc::Service;

/// The plant-side state of one leg: what the requests have set up so far.
#[derive(Default)]
pub struct LegState {
    nominal: Option<(Leg, PlantConfig)>,
    plant: Option<Plant>,
    t: f64,
}

impl LegState {
    /// Answers one request. Pure: no I/O, so a hardware driver can reuse the rules.
    pub fn handle(&mut self, req: &PlantRequest) -> PlantResponse {
        let mut resp = PlantResponse {
            version: LOCKSTEP_VERSION,
            seq: req.seq,
            ..PlantResponse::default()
        };
        resp.status = if req.version != LOCKSTEP_VERSION {
            status::BAD_VERSION
        } else {
            match req.kind {
                kind::CONFIGURE => match leg_from(&req.params) {
                    Ok(nominal) => {
                        self.nominal = Some(nominal);
                        self.plant = None;
                        status::OK
                    }
                    Err(_) => status::BAD_REQUEST,
                },
                kind::RESET => self.reset(req),
                kind::STEP => self.step(req),
                _ => status::BAD_REQUEST,
            }
        };
        if let Some(p) = &self.plant {
            resp.q = p.state.q.into();
            resp.qd = p.state.qd.into();
        }
        resp.t = self.t;
        resp
    }

    fn reset(&mut self, req: &PlantRequest) -> u32 {
        let Some((leg, config)) = &self.nominal else {
            return status::NOT_READY;
        };
        let finite = req
            .q
            .iter()
            .chain(&req.qd)
            .chain([&req.t])
            .all(|x| x.is_finite());
        if !finite {
            return status::BAD_REQUEST;
        }
        match Plant::new(leg, config, Vec3::from(req.q)) {
            Ok(mut plant) => {
                plant.state = State {
                    q: Vec3::from(req.q),
                    qd: Vec3::from(req.qd),
                };
                self.plant = Some(plant);
                self.t = req.t;
                status::OK
            }
            Err(_) => status::BAD_REQUEST,
        }
    }

    fn step(&mut self, req: &PlantRequest) -> u32 {
        let Some(plant) = &mut self.plant else {
            return status::NOT_READY;
        };
        if !(req.dt.is_finite() && req.dt > 0.0 && req.tau.iter().all(|x| x.is_finite())) {
            return status::BAD_REQUEST;
        }
        match plant.advance(&Vec3::from(req.tau), req.dt) {
            Ok(_) => {
                self.t += req.dt;
                status::OK
            }
            Err(_) => status::DIVERGED,
        }
    }
}

/// One served leg: its ports and its state.
pub struct LegServer {
    pub leg: LegName,
    state: LegState,
    requests: Subscriber<S, PlantRequest, ()>,
    responses: Publisher<S, PlantResponse, ()>,
    notify_controller: Notifier<S>,
}

impl LegServer {
    /// Creates (or takes over from a dead plant) the leg's services. Returns the
    /// server and the listener of its wake-up event, for the caller's wait set.
    pub fn new(node: &Node<S>, leg: LegName) -> Result<(Self, Listener<S>), PlantError> {
        let names = Services::of(&leg);
        let request_service = node
            .service_builder(&service_name(&names.request)?)
            .publish_subscribe::<PlantRequest>()
            .max_nodes(MAX_NODES)
            .max_publishers(MAX_NODES)
            .subscriber_max_buffer_size(BUFFER)
            .open_or_create()
            .map_err(SetupError::of("cannot open", &names.request))?;
        if request_service.dynamic_config().number_of_subscribers() > 0 {
            return Err(PlantError::Busy {
                leg,
                what: "plant process",
                service: names.request.clone(),
                port: "subscriber",
            });
        }
        let response_service = node
            .service_builder(&service_name(&names.response)?)
            .publish_subscribe::<PlantResponse>()
            .max_nodes(MAX_NODES)
            .max_subscribers(MAX_NODES)
            .subscriber_max_buffer_size(BUFFER)
            .open_or_create()
            .map_err(SetupError::of("cannot open", &names.response))?;
        let event = |name: &str| {
            node.service_builder(&service_name(name)?)
                .event()
                .max_nodes(MAX_NODES)
                .open_or_create()
                .map_err(SetupError::of("cannot open", name))
        };
        let wake_service = event(&names.plant_wake)?;
        let controller_service = event(&names.controller_wake)?;
        let wake = wake_service
            .listener_builder()
            .create()
            .map_err(SetupError::of("cannot listen on", &names.plant_wake))?;
        let server = Self {
            requests: request_service
                .subscriber_builder()
                .buffer_size(BUFFER)
                .create()
                .map_err(SetupError::of("cannot subscribe to", &names.request))?,
            responses: response_service
                .publisher_builder()
                .backpressure_strategy(BackpressureStrategy::DiscardData)
                .create()
                .map_err(SetupError::of("cannot publish on", &names.response))?,
            notify_controller: controller_service
                .notifier_builder()
                .create()
                .map_err(SetupError::of("cannot notify on", &names.controller_wake))?,
            leg,
            state: LegState::default(),
        };
        Ok((server, wake))
    }

    /// Answers every pending request; returns how many.
    pub fn poll(&mut self) -> Result<usize, PlantError> {
        let mut served = 0;
        while let Some(sample) = self
            .requests
            .receive()
            .map_err(PlantError::port(&self.leg, "cannot receive a request"))?
        {
            let req = *sample;
            drop(sample);
            let resp = self.state.handle(&req);
            self.responses
                .loan_uninit()
                .map_err(PlantError::port(&self.leg, "cannot loan a response"))?
                .write_payload(resp)
                .send()
                .map_err(PlantError::port(&self.leg, "cannot send a response"))?;
            if req.flags & flags::NOTIFY != 0 {
                // A stale controller may be gone already; that is not the plant's error.
                let _ = self.notify_controller.notify();
            }
            served += 1;
        }
        Ok(served)
    }
}

/// Serves `legs` until `stop` is set: spin while requests come, sleep on the legs'
/// wake-up events after [`IDLE_SPIN`] without any. `ready` runs once every leg's
/// services exist.
pub fn serve(
    node: &Node<S>,
    legs: &[LegName],
    stop: &AtomicBool,
    ready: impl FnOnce(),
) -> Result<(), PlantError> {
    let (mut servers, wakes): (Vec<_>, Vec<_>) = legs
        .iter()
        .map(|leg| LegServer::new(node, leg.clone()))
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .unzip();
    let waitset = WaitSetBuilder::new()
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<S>()
        .map_err(SetupError::of("cannot create", "a wait set"))?;
    let guards = wakes
        .iter()
        .map(|w| waitset.attach_notification(w))
        .collect::<Result<Vec<_>, _>>()
        .map_err(SetupError::of("cannot attach", "a wake-up event"))?;
    ready();
    let mut last_request = Instant::now();
    while !stop.load(Ordering::Relaxed) {
        let mut served = 0;
        for s in &mut servers {
            served += s.poll()?;
        }
        if served > 0 {
            last_request = Instant::now();
        } else if last_request.elapsed() > IDLE_SPIN {
            // Sleep until a controller notifies, or 50 ms pass (to see `stop`).
            waitset
                .wait_and_process_once_with_timeout(
                    |_| CallbackProgression::Continue,
                    Duration::from_millis(50),
                )
                .map_err(SetupError::of("cannot wait on", "the wait set"))?;
            for w in &wakes {
                let _ = w.try_wait(|_| {});
            }
        } else {
            core::hint::spin_loop();
        }
    }
    drop(guards);
    Ok(())
}
