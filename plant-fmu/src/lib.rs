//! The leg's plant as an FMI co-simulation FMU, `QuadLegPlant`: the same
//! [`Plant`] (RK4 on the leg's dynamics) as the study's embedded mode and
//! `quadleg-plant`, on the same generic layer as the controller FMU.
//!
//! Wired to the controller FMU in plant = external mode (tau → tau, q → q_meas,
//! qd → qd_meas) it closes the study's loop in any FMI master; see `docs/fmu.md`
//! for which loop each master computes.

pub mod docs;
pub mod variables;

use quadleg_core::config::Config;
use quadleg_core::fmu::{DEFAULT_STEP_TICKS, ticks_in_step};
use quadleg_core::sim::initial_joints;
use quadleg_fmi::fmi2::Describe as _;
use quadleg_fmi::{Log, Model, ModelInfo, Result as ModelResult};
use quadleg_leg::kinematics::fk;
use quadleg_leg::{Plant, State, Vec3};
use serde::{Deserialize, Serialize};

/// What the outputs show: the state at the current communication point.
#[derive(Clone, Copy, Debug)]
pub struct View {
    pub q: Vec3,
    pub qd: Vec3,
    /// Foot position FK(q).
    pub p: Vec3,
}

/// The FMU's model: parameters, the torque input and, once initialized, the plant.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LegPlant {
    /// The leg, the plant's settings, the control period, and the initial foot
    /// position p_start + deviation; the rest of the configuration is unused.
    pub config: Config,
    pub max_step_ticks: i32,
    /// The torque held over the next communication step.
    pub tau: Vec3,
    pub plant: Option<Plant>,
    /// Built on demand to answer output reads before initialization ends.
    #[serde(skip)]
    provisional: Option<Plant>,
}

impl LegPlant {
    /// The plant at rest in q(0) = IK(p_start + deviation), as the controller FMU
    /// and the study place it (docs/model.md §5).
    fn build(&self) -> ModelResult<Plant> {
        let q0 = initial_joints(&self.config).map_err(|e| e.to_string())?;
        Plant::new(&self.config.leg, &self.config.plant, q0).map_err(|e| e.to_string().into())
    }

    fn view(&mut self) -> ModelResult<View> {
        if self.plant.is_none() && self.provisional.is_none() {
            self.provisional = Some(self.build()?);
        }
        let plant = self
            .plant
            .as_ref()
            .or(self.provisional.as_ref())
            .expect("built above");
        let State { q, qd } = plant.state;
        Ok(View {
            q,
            qd,
            p: fk(&self.config.leg, &q),
        })
    }
}

impl Model for LegPlant {
    fn info() -> &'static ModelInfo<Self> {
        variables::info()
    }

    fn new() -> Self {
        Self {
            config: Config::default(),
            max_step_ticks: DEFAULT_STEP_TICKS,
            tau: Vec3::zeros(),
            plant: None,
            provisional: None,
        }
    }

    fn setup_experiment(&mut self, _start_time: f64, _stop_time: Option<f64>) -> ModelResult {
        Ok(())
    }

    fn exit_initialization(&mut self, _log: &mut Log) -> ModelResult {
        self.plant = Some(match self.provisional.take() {
            Some(plant) => plant,
            None => self.build()?,
        });
        Ok(())
    }

    fn values_changed(&mut self) {
        // A parameter may have moved the initial state.
        self.provisional = None;
    }

    /// Holds `tau` over the step, one [`Plant::advance`] per control period, as the
    /// embedded loop does: with a step of one period the two agree bit for bit.
    fn do_step(&mut self, _time: f64, step: f64, _log: &mut Log) -> ModelResult {
        let period = self.config.control_period;
        let ticks = ticks_in_step(step, period, self.max_step_ticks)?;
        let tau = self.tau;
        let plant = self.plant.as_mut().ok_or("the FMU is not initialized")?;
        for _ in 0..ticks {
            plant.advance(&tau, period).map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

quadleg_fmi::export_fmi2!(LegPlant);
quadleg_fmi::export_fmi3!(LegPlant);

/// `modelDescription.xml` for the FMU.
pub fn model_description() -> String {
    variables::info().xml()
}
