//! The leg controller seen as an FMI model: its variables, its step and its state.
//!
//! This is the only place that joins the generic `quadleg-fmi` layers (FMI 2.0
//! and 3.0) to the controllers. In embedded mode it drives the same [`ClosedLoop`] as the study, so
//! the FMU reproduces the study's numbers bit for bit.

pub mod docs;
pub mod links;
pub mod variables;

use quadleg_fmi::fmi2::Describe as _;
use quadleg_leg::kinematics::fk;
use quadleg_leg::{Plant, State, Vec3};
use serde::{Deserialize, Serialize};

use quadleg_core::fmu::ticks_in_step;
use quadleg_fmi::{Log, Model, ModelInfo, Result as ModelResult};

use crate::config::Config;
use crate::control::ControllerKind;
use crate::metrics::Summary;
use crate::port::{Advanced, Measured, PlantPort};
use crate::sim::{ClosedLoop, Sample, initial_joints};
use links::{Links, Remote, ShmSettings};

pub use quadleg_core::port::PlantMode;

/// What the outputs show at the current communication point.
#[derive(Clone, Copy, Debug)]
pub struct View {
    pub sample: Sample,
    pub summary: Summary,
}

/// The plant coupling of each plant mode: every mode ticks through the same
/// [`ClosedLoop`], and only this differs.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Port {
    Embedded(Plant),
    /// plant = external: the inputs `q_meas`, `qd_meas` are the measurement.
    External(Measured),
    Shm(Remote),
}

impl PlantPort for Port {
    #[inline]
    fn measure(&self) -> State {
        match self {
            Port::Embedded(p) => p.measure(),
            Port::External(p) => p.measure(),
            Port::Shm(p) => p.measure(),
        }
    }

    fn measured_at_start(&self) -> bool {
        !matches!(self, Port::External(_))
    }

    #[inline]
    fn advance(&mut self, tau: &Vec3, period: f64) -> Result<Advanced, crate::Error> {
        match self {
            Port::Embedded(p) => PlantPort::advance(p, tau, period),
            Port::External(p) => p.advance(tau, period),
            Port::Shm(p) => p.advance(tau, period),
        }
    }
}

/// A run, built when initialization ends.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Run {
    pub sim: Box<ClosedLoop<Port>>,
    /// The sample the last tick completed, with its torque; none before the first.
    pub last: Option<Sample>,
}

impl Run {
    /// The outputs' values: see the timing rules in `docs/fmu.md`.
    fn view(&self, inputs: &State) -> View {
        let sim = &self.sim;
        let sample = if sim.observed {
            // The state now, with the torque held over the period that led here.
            let held = self.last.unwrap_or_default();
            Sample {
                tau: held.tau,
                kp: held.kp,
                kd: held.kd,
                ..sim.sample
            }
        } else if let Some(last) = self.last {
            // Measured from outside: the measurement the last tick used, and its torque.
            last
        } else {
            // Nothing measured yet: show the inputs as they are.
            let p = fk(&sim.leg, &inputs.q);
            let p_d = sim.path.eval(sim.time()).p;
            Sample {
                q: inputs.q,
                qd: inputs.qd,
                p,
                p_d,
                e: p_d - p,
                ..Sample::default()
            }
        };
        View {
            sample,
            summary: sim.metrics.summary(),
        }
    }
}

/// The FMU's model: parameters, inputs and, once initialized, the run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LegController {
    pub config: Config,
    pub controller: ControllerKind,
    pub plant: PlantMode,
    pub inputs: State,
    pub shm: ShmSettings,
    /// The most control ticks one doStep may take (`max_step_ticks`).
    pub max_step_ticks: i32,
    pub run: Option<Run>,
    /// Telemetry samples that failed to publish; counts this instance's sends, so
    /// it is not part of a saved state.
    #[serde(skip)]
    pub telemetry_failures: u64,
    /// Ports to other processes; never part of a saved state.
    #[serde(skip)]
    links: Links,
    /// The remote plant must be configured and reset to this model's state first.
    #[serde(skip)]
    resync: bool,
    /// Built on demand to answer output reads during initialization mode.
    #[serde(skip)]
    provisional: Option<Run>,
    /// The outputs since the last step or set, so that reading all of them costs one view.
    #[serde(skip)]
    view: Option<View>,
}

impl LegController {
    fn build(&self) -> ModelResult<Run> {
        let mode = self.plant;
        let sim = ClosedLoop::with_port(&self.config, self.controller, |config| {
            Ok(match mode {
                PlantMode::Embedded => {
                    let q0 = initial_joints(config)?;
                    Port::Embedded(Plant::new(&config.leg, &config.plant, q0)?)
                }
                PlantMode::External => Port::External(Measured::default()),
                PlantMode::Shm => Port::Shm(Remote::at(State::at_rest(initial_joints(config)?))),
            })
        })
        .map_err(|e| e.to_string())?;
        Ok(Run {
            sim: Box::new(sim),
            last: None,
        })
    }

    /// The outputs' values now; during initialization, of a provisional run.
    fn view(&mut self) -> ModelResult<View> {
        if let Some(view) = self.view {
            return Ok(view);
        }
        let view = self.compute_view()?;
        self.view = Some(view);
        Ok(view)
    }

    fn compute_view(&mut self) -> ModelResult<View> {
        if self.run.is_none() && self.provisional.is_none() {
            self.provisional = Some(self.build()?);
        }
        let run = self
            .run
            .as_ref()
            .or(self.provisional.as_ref())
            .expect("built above");
        Ok(run.view(&self.inputs))
    }

    /// In shm mode: connects to the leg's plant if not yet connected, and configures
    /// and resets it to this model's state when it may differ (a new run, a restored
    /// or deserialized FMU state).
    fn sync_plant(&mut self) -> ModelResult {
        if self.plant != PlantMode::Shm {
            return Ok(());
        }
        if self.links.plant.is_none() {
            self.links.connect_plant(&self.shm)?;
            self.resync = true;
        }
        if self.resync {
            let Some(run) = &mut self.run else {
                return Err("the FMU is not initialized".into());
            };
            let sim = &mut run.sim;
            // A new run or a deserialized state has no link in its port yet.
            if let Port::Shm(remote) = &mut sim.port {
                remote.link.clone_from(&self.links.plant);
            }
            let state = State {
                q: sim.sample.q,
                qd: sim.sample.qd,
            };
            self.links
                .configure_and_reset(&self.config, state, sim.time())?;
            self.resync = false;
        }
        Ok(())
    }

    /// Any parameter or input change invalidates the provisional run and the view.
    fn changed(&mut self) {
        self.provisional = None;
        self.view = None;
    }
}

impl Model for LegController {
    fn info() -> &'static ModelInfo<Self> {
        variables::info()
    }

    fn new() -> Self {
        Self {
            config: Config::default(),
            controller: ControllerKind::ATJ,
            plant: PlantMode::Embedded,
            inputs: State::default(),
            shm: ShmSettings::default(),
            max_step_ticks: variables::DEFAULT_STEP_TICKS,
            run: None,
            telemetry_failures: 0,
            links: Links::default(),
            resync: false,
            provisional: None,
            view: None,
        }
    }

    fn setup_experiment(&mut self, _start_time: f64, _stop_time: Option<f64>) -> ModelResult {
        // The path's t = 0 is the experiment's start time: the model counts ticks.
        Ok(())
    }

    fn exit_initialization(&mut self, log: &mut Log) -> ModelResult {
        self.view = None;
        self.run = Some(match self.provisional.take() {
            Some(run) => run,
            None => self.build()?,
        });
        self.resync = true;
        self.sync_plant()?;
        if (self.shm.telemetry || self.plant == PlantMode::Shm)
            && let Some(note) = self.links.open_telemetry(&self.shm)?
        {
            log.warn(note);
        }
        Ok(())
    }

    fn state_restored(&mut self) {
        self.resync = true;
    }

    fn values_changed(&mut self) {
        self.changed();
    }

    fn do_step(&mut self, _time: f64, step: f64, log: &mut Log) -> ModelResult {
        let period = self.config.control_period;
        // First the bound, so that h = 1e300 is refused before anything else.
        let ticks = ticks_in_step(step, period, self.max_step_ticks)?;
        self.view = None;
        self.sync_plant()?;
        let inputs = self.inputs;
        let controller = self.controller;
        let run = self.run.as_mut().ok_or("the FMU is not initialized")?;
        for _ in 0..ticks {
            if let Port::External(measured) = &mut run.sim.port {
                measured.state = inputs;
            }
            run.last = Some(run.sim.tick().map_err(|e| e.to_string())?);
            if let Err(e) = self.links.publish(&run.view(&inputs), controller) {
                if self.telemetry_failures == 0 {
                    log.warn(format!(
                        "telemetry: {e}; the control loop goes on, and the output telemetry_failures counts every lost sample"
                    ));
                }
                self.telemetry_failures += 1;
            }
        }
        Ok(())
    }
}

quadleg_fmi::export_fmi2!(LegController);
quadleg_fmi::export_fmi3!(LegController);

/// `modelDescription.xml` for the FMU.
pub fn model_description() -> String {
    variables::info().xml()
}

#[cfg(test)]
mod tests {
    use std::sync::{Arc, Mutex};

    use quadleg_fmi::{Log, Model};
    use quadleg_msgs::Telemetry;

    use super::LegController;
    use super::links::TelemetrySink;

    struct Broken;

    impl TelemetrySink for Broken {
        fn publish(&mut self, _: Telemetry) -> Result<(), quadleg_ipc::TelemetryError> {
            Err(quadleg_ipc::TelemetryError::Send("ExceedsMaxLoans".into()))
        }
    }

    #[test]
    fn failed_telemetry_is_counted_and_warned_about_once() {
        let mut m = LegController::new();
        m.exit_initialization(&mut Log::default()).unwrap();
        m.links.telemetry = Some(Arc::new(Mutex::new(Broken)));
        let mut log = Log::default();
        m.do_step(0.0, 3e-3, &mut log).unwrap();
        m.do_step(3e-3, 2e-3, &mut log).unwrap();
        assert_eq!(m.telemetry_failures, 5, "every lost sample is counted");
        assert_eq!(log.warnings().len(), 1, "and the first one is logged");
        assert!(log.warnings()[0].contains("ExceedsMaxLoans"));
        assert!(log.warnings()[0].contains("telemetry_failures"));
    }
}
