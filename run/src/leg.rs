//! One leg on the runner's side: its FMU instance and its protocol-2 ports.

use iceoryx2::port::listener::Listener;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;
use quadleg_fmi::fmi2::ffi::ValueReference;
use quadleg_ipc::SetupError;
use quadleg_ipc::realtime::RealTimeServices;
use quadleg_ipc::scheduling::monotonic_ns;
use quadleg_ipc::telemetry::TelemetryPublisher;
use quadleg_msgs::Telemetry;
use quadleg_msgs::names::LegName;
use quadleg_msgs::telemetry::{OUTPUT_VALUES, fmu_outputs};
use quadleg_msgs::{JointCommand, JointState, REALTIME_VERSION, command_flags};

use crate::error::{FmuError, RunError};
use crate::fmu::{Fmu, Slave};

type S = ipc::Service;

/// The FMU variables the runner exchanges every tick.
pub struct Vrs {
    /// q_meas[1..3], qd_meas[1..3].
    pub inputs: [ValueReference; 6],
    /// tau[1..3].
    pub tau: [ValueReference; 3],
    /// rmse[1..3], rmse_norm, energy.
    pub metrics: [ValueReference; 5],
    /// The outputs a telemetry record holds, in its order.
    pub telemetry: [ValueReference; OUTPUT_VALUES],
    pub controller: ValueReference,
}

impl Vrs {
    pub fn of(fmu: &Fmu) -> Result<Self, FmuError> {
        let vr = |n: &str| fmu.variable(n).map(|v| v.vr);
        let three = |base: &str| -> Result<[ValueReference; 3], FmuError> {
            Ok([
                vr(&format!("{base}[1]"))?,
                vr(&format!("{base}[2]"))?,
                vr(&format!("{base}[3]"))?,
            ])
        };
        let (q, qd) = (three("q_meas")?, three("qd_meas")?);
        let rmse = three("rmse")?;
        let names = fmu_outputs();
        let mut telemetry = [0; OUTPUT_VALUES];
        for (slot, name) in telemetry.iter_mut().zip(&names) {
            *slot = vr(name)?;
        }
        Ok(Self {
            telemetry,
            controller: vr("controller")?,
            inputs: [q[0], q[1], q[2], qd[0], qd[1], qd[2]],
            tau: three("tau")?,
            metrics: [rmse[0], rmse[1], rmse[2], vr("rmse_norm")?, vr("energy")?],
        })
    }
}

/// One row of `--trace`: what the plant reported at t_k and what was sent for k.
#[derive(Clone, Copy, Debug, Default)]
pub struct TraceRow {
    pub state: JointState,
    pub tau: [f64; 3],
}

pub struct ControlledLeg<'a> {
    pub name: LegName,
    pub slave: Slave<'a>,
    states: Subscriber<S, JointState, ()>,
    commands: Publisher<S, JointCommand, ()>,
    pub wake: Listener<S>,
    /// The newest state received.
    pub latest: Option<JointState>,
    /// The plant's miss and saturation counters when the run started.
    pub first: Option<JointState>,
    /// The last period the FMU stepped, and the torque it gave.
    pub stepped: Option<(u64, [f64; 3])>,
    pub trace: Vec<TraceRow>,
    telemetry: TelemetryPublisher,
    controller: u32,
    /// Telemetry samples that failed to publish.
    pub telemetry_failures: u64,
    /// This period's state, read by the loop, or none if the plant sent none in time.
    pub state: Option<JointState>,
    /// This period's torque, from one doStep on `state`.
    pub command: Option<[f64; 3]>,
    /// When the plant last sent a state, ns (CLOCK_MONOTONIC).
    pub last_fresh: u64,
    /// The leg reached its last period and got the safe command.
    pub done: bool,
}

impl<'a> ControlledLeg<'a> {
    pub fn new(
        node: &Node<S>,
        name: LegName,
        slave: Slave<'a>,
        vrs: &Vrs,
    ) -> Result<Self, RunError> {
        let controller = slave
            .get_integer(vrs.controller)
            .map_err(|source| RunError::Setup {
                leg: name.clone(),
                source: Box::new(source),
            })? as u32;
        let telemetry = TelemetryPublisher::new(&name).map_err(RunError::Ipc)?;
        if let Some(note) = telemetry.note() {
            eprintln!("quadleg-run: {note}");
        }
        let services = RealTimeServices::open(node, &name).map_err(RunError::Ipc)?;
        let names = &services.names;
        let states = services
            .states
            .subscriber_builder()
            .buffer_size(2)
            .create()
            .map_err(SetupError::of("cannot subscribe to", &names.rt_state))?;
        let commands = services
            .commands
            .publisher_builder()
            .backpressure_strategy(BackpressureStrategy::DiscardData)
            .create()
            .map_err(SetupError::of("cannot publish on", &names.rt_command))?;
        if services.commands.dynamic_config().number_of_publishers() > 1 {
            return Err(RunError::SecondController {
                leg: name,
                service: names.rt_command.clone(),
            });
        }
        let wake = services
            .wake
            .listener_builder()
            .create()
            .map_err(SetupError::of("cannot listen on", &names.rt_wake))?;
        Ok(Self {
            name,
            slave,
            states,
            commands,
            wake,
            latest: None,
            first: None,
            stepped: None,
            trace: Vec::new(),
            state: None,
            command: None,
            last_fresh: 0,
            done: false,
            telemetry,
            controller,
            telemetry_failures: 0,
        })
    }

    /// Takes every state that arrived; returns the newest if it is newer than
    /// `after` (a period start, ns).
    pub fn receive(&mut self, after: u64) -> Result<Option<JointState>, RunError> {
        let mut fresh = None;
        while let Some(sample) = self
            .states
            .receive()
            .map_err(|e| self.port_failed("cannot receive the states", &e))?
        {
            let s = *sample;
            if s.version != REALTIME_VERSION {
                return Err(RunError::Protocol {
                    leg: self.name.clone(),
                    plant: s.version,
                });
            }
            if s.period_start_ns > after {
                fresh = Some(s);
            }
            self.latest = Some(s);
        }
        Ok(fresh)
    }

    fn port_failed(&self, action: &'static str, e: &dyn core::fmt::Debug) -> RunError {
        RunError::Port {
            leg: self.name.clone(),
            action,
            detail: format!("{e:?}"),
        }
    }

    /// Sends the command for period `state.k`; returns when it was sent.
    pub fn send(&self, state: &JointState, tau: [f64; 3], flags: u32) -> Result<u64, RunError> {
        let sample = self
            .commands
            .loan_uninit()
            .map_err(|e| self.port_failed("cannot loan a command", &e))?;
        let sent_ns = monotonic_ns();
        let sample = sample.write_payload(JointCommand {
            version: REALTIME_VERSION,
            flags,
            k: state.k,
            tau,
            state_stamp_ns: state.stamp_ns,
            sent_ns,
        });
        sample
            .send()
            .map_err(|e| self.port_failed("cannot send a command", &e))?;
        Ok(sent_ns)
    }

    /// Publishes the FMU's outputs after the step for `state` as telemetry, off
    /// the command's path. A failure is counted, and said once.
    pub fn publish_telemetry(&mut self, vrs: &Vrs, state: &JointState) {
        let mut v = [0.0; OUTPUT_VALUES];
        let read = self.slave.get_reals(&vrs.telemetry, &mut v);
        let sent = read.map_err(|e| e.to_string()).and_then(|()| {
            self.telemetry
                .publish(Telemetry::from_outputs(
                    self.controller,
                    state.k,
                    state.t,
                    &v,
                ))
                .map_err(|e| e.to_string())
        });
        if let Err(e) = sent {
            if self.telemetry_failures == 0 {
                eprintln!(
                    "quadleg-run: warning: leg `{}`: telemetry: {e}; the run goes on, counting lost samples",
                    self.name
                );
            }
            self.telemetry_failures += 1;
        }
    }

    /// Asks the plant for its safe action (zero torque plus damping), for the
    /// newest period it announced.
    pub fn send_safe(&self) {
        if let Some(s) = &self.latest {
            let _ = self.send(s, [0.0; 3], command_flags::SAFE);
        }
    }
}
