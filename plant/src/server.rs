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

use super::names::{LegName, Services};
use super::node::service_name;
use super::{LOCKSTEP_VERSION, PlantParams, PlantRequest, PlantResponse, flags, kind, status};
use crate::{Leg, Link, Plant, PlantConfig, State, Vec3};

/// How long the plant keeps spinning after its last request before it sleeps on
/// its wake-up events. Controllers that have been quiet longer notify it.
pub const IDLE_SPIN: Duration = Duration::from_millis(20);

/// Limits for the per-leg services: room for one plant, a few controllers and
/// restarts whose stale ports are not yet cleaned.
pub const MAX_NODES: usize = 16;
pub const BUFFER: usize = 4;

type S = ipc::Service;

/// The plant's numbers from a CONFIGURE request, checked.
pub fn leg_from(params: &PlantParams) -> Result<(Leg, PlantConfig), String> {
    let link = |i: usize| Link {
        mass: params.mass[i],
        length: params.length[i],
        com: params.com[i],
        inertia: params.inertia[i],
    };
    let leg = Leg {
        links: [link(0), link(1), link(2)],
        gravity: Vec3::from(params.gravity),
    };
    let config = PlantConfig {
        substeps: params.substeps,
        mass_uncertainty: params.mass_uncertainty,
    };
    leg.validate().map_err(|e| e.to_string())?;
    config.validate().map_err(|e| e.to_string())?;
    Ok((leg, config))
}

/// The CONFIGURE parameters for a nominal leg and plant configuration.
pub fn params_of(leg: &Leg, config: &PlantConfig) -> PlantParams {
    let pick = |f: fn(&Link) -> f64| [f(&leg.links[0]), f(&leg.links[1]), f(&leg.links[2])];
    PlantParams {
        mass: pick(|l| l.mass),
        length: pick(|l| l.length),
        com: pick(|l| l.com),
        inertia: pick(|l| l.inertia),
        gravity: [leg.gravity.x, leg.gravity.y, leg.gravity.z],
        mass_uncertainty: config.mass_uncertainty,
        substeps: config.substeps,
        reserved: 0,
    }
}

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

fn err<E: core::fmt::Debug>(what: &str, service: &str) -> impl Fn(E) -> String {
    move |e| format!("{what} {service}: {e:?}")
}

impl LegServer {
    /// Creates (or takes over from a dead plant) the leg's services. Returns the
    /// server and the listener of its wake-up event, for the caller's wait set.
    pub fn new(node: &Node<S>, leg: LegName) -> Result<(Self, Listener<S>), String> {
        let names = Services::of(&leg);
        let request_service = node
            .service_builder(&service_name(&names.request)?)
            .publish_subscribe::<PlantRequest>()
            .max_nodes(MAX_NODES)
            .max_publishers(MAX_NODES)
            .subscriber_max_buffer_size(BUFFER)
            .open_or_create()
            .map_err(err("cannot open", &names.request))?;
        if request_service.dynamic_config().number_of_subscribers() > 0 {
            return Err(format!(
                "leg `{leg}` is already served by another plant process ({} has a subscriber)",
                names.request
            ));
        }
        let response_service = node
            .service_builder(&service_name(&names.response)?)
            .publish_subscribe::<PlantResponse>()
            .max_nodes(MAX_NODES)
            .max_subscribers(MAX_NODES)
            .subscriber_max_buffer_size(BUFFER)
            .open_or_create()
            .map_err(err("cannot open", &names.response))?;
        let event = |name: &str| {
            node.service_builder(&service_name(name)?)
                .event()
                .max_nodes(MAX_NODES)
                .open_or_create()
                .map_err(err("cannot open", name))
        };
        let wake_service = event(&names.plant_wake)?;
        let controller_service = event(&names.controller_wake)?;
        let wake = wake_service
            .listener_builder()
            .create()
            .map_err(err("cannot listen on", &names.plant_wake))?;
        let server = Self {
            requests: request_service
                .subscriber_builder()
                .buffer_size(BUFFER)
                .create()
                .map_err(err("cannot subscribe to", &names.request))?,
            responses: response_service
                .publisher_builder()
                .backpressure_strategy(BackpressureStrategy::DiscardData)
                .create()
                .map_err(err("cannot publish on", &names.response))?,
            notify_controller: controller_service
                .notifier_builder()
                .create()
                .map_err(err("cannot notify on", &names.controller_wake))?,
            leg,
            state: LegState::default(),
        };
        Ok((server, wake))
    }

    /// Answers every pending request; returns how many.
    pub fn poll(&mut self) -> Result<usize, String> {
        let mut served = 0;
        while let Some(sample) = self
            .requests
            .receive()
            .map_err(|e| format!("receive on leg {}: {e:?}", self.leg))?
        {
            let req = *sample;
            drop(sample);
            let resp = self.state.handle(&req);
            self.responses
                .loan_uninit()
                .map_err(|e| format!("loan on leg {}: {e:?}", self.leg))?
                .write_payload(resp)
                .send()
                .map_err(|e| format!("send on leg {}: {e:?}", self.leg))?;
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
) -> Result<(), String> {
    let (mut servers, wakes): (Vec<_>, Vec<_>) = legs
        .iter()
        .map(|leg| LegServer::new(node, leg.clone()))
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .unzip();
    let waitset = WaitSetBuilder::new()
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<S>()
        .map_err(|e| format!("cannot create a wait set: {e:?}"))?;
    let guards = wakes
        .iter()
        .map(|w| waitset.attach_notification(w))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| format!("cannot attach a wake-up event: {e:?}"))?;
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
                .map_err(|e| format!("wait set: {e:?}"))?;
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
