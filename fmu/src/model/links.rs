//! The FMU's connections to other processes over iceoryx2: the leg's plant (plant =
//! shm) and the telemetry publisher. Ports cannot be saved in an FMU state, so they
//! live here, outside the serialised model; clones share them.

use std::fmt;
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};
use std::time::Duration;

use quadleg_ipc::TelemetryError;
use quadleg_ipc::client::{PlantLink, WaitPolicy};
use quadleg_ipc::params::params_of;
use quadleg_ipc::telemetry::TelemetryPublisher;
use quadleg_leg::{State, Vec3};
use quadleg_msgs::Telemetry;
use quadleg_msgs::names::LegName;
use serde::{Deserialize, Serialize};

use super::View;
use crate::config::Config;
use crate::control::ControllerKind;
use crate::port::{Advanced, PlantPort};

/// The shm and telemetry parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShmSettings {
    /// The leg whose plant and telemetry services to use.
    pub leg: String,
    /// Publish telemetry in embedded and external mode too (always on in shm mode).
    pub telemetry: bool,
    /// How long a doStep waits for the plant before failing, s.
    pub timeout: f64,
    /// How long it busy-spins before blocking, s.
    pub spin: f64,
}

impl Default for ShmSettings {
    fn default() -> Self {
        Self {
            leg: "leg0".into(),
            telemetry: false,
            timeout: 1.0,
            spin: 200e-6,
        }
    }
}

/// plant = shm: the leg's plant in another process, in lock-step over iceoryx2.
#[derive(Clone, Serialize, Deserialize)]
pub struct Remote {
    /// The state the plant answered with last.
    pub state: State,
    /// The connection; not part of a saved state, re-attached after a restore.
    #[serde(skip)]
    pub link: Option<Arc<Mutex<PlantLink>>>,
}

impl Remote {
    pub fn at(state: State) -> Self {
        Self { state, link: None }
    }
}

impl fmt::Debug for Remote {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Remote")
            .field("state", &self.state)
            .field("linked", &self.link.is_some())
            .finish()
    }
}

impl PlantPort for Remote {
    #[inline]
    fn measure(&self) -> State {
        self.state
    }

    #[inline]
    fn advance(&mut self, tau: &Vec3, period: f64) -> Result<Advanced, crate::Error> {
        let link = self
            .link
            .as_ref()
            .ok_or_else(|| crate::Error::Plant("not connected to a plant".into()))?;
        let r = lock(link)
            .step((*tau).into(), period)
            .map_err(|e| crate::Error::Plant(e.to_string()))?;
        self.state = State {
            q: Vec3::from(r.q),
            qd: Vec3::from(r.qd),
        };
        Ok(Advanced::Measured)
    }
}

/// Locks a shared port, recovering it after a panic elsewhere.
pub fn lock<T: ?Sized>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Where telemetry samples go: the iceoryx2 publisher, or in tests a stand-in that
/// fails on purpose, since iceoryx2 gives no way to make a send fail on demand.
pub trait TelemetrySink: Send {
    fn publish(&mut self, sample: Telemetry) -> Result<(), TelemetryError>;
}

impl TelemetrySink for TelemetryPublisher {
    #[inline]
    fn publish(&mut self, sample: Telemetry) -> Result<(), TelemetryError> {
        TelemetryPublisher::publish(self, sample)
    }
}

#[derive(Clone, Default)]
pub struct Links {
    pub plant: Option<Arc<Mutex<PlantLink>>>,
    pub(crate) telemetry: Option<Arc<Mutex<dyn TelemetrySink>>>,
}

impl fmt::Debug for Links {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Links")
            .field("plant", &self.plant.is_some())
            .field("telemetry", &self.telemetry.is_some())
            .finish()
    }
}

impl Links {
    pub fn connect_plant(&mut self, shm: &ShmSettings) -> Result<(), String> {
        let leg = LegName::new(&shm.leg).map_err(|e| e.to_string())?;
        let wait = WaitPolicy {
            spin: Duration::from_secs_f64(shm.spin),
            timeout: Duration::from_secs_f64(shm.timeout),
        };
        quadleg_ipc::node::quiet_logs();
        let link = PlantLink::connect(&leg, wait).map_err(|e| e.to_string())?;
        self.plant = Some(Arc::new(Mutex::new(link)));
        Ok(())
    }

    /// Gives the remote plant this model's parameters and state.
    pub fn configure_and_reset(&self, config: &Config, state: State, t: f64) -> Result<(), String> {
        let Some(link) = &self.plant else {
            return Err("not connected to a plant".into());
        };
        let mut link = lock(link);
        link.configure(params_of(&config.leg, &config.plant))
            .and_then(|_| link.reset(state.q.into(), state.qd.into(), t))
            .map(|_| ())
            .map_err(|e| e.to_string())
    }

    /// Opens the telemetry publisher once; returns what the service lacks if a
    /// peer made it with smaller settings, for the log.
    pub fn open_telemetry(&mut self, shm: &ShmSettings) -> Result<Option<String>, String> {
        if self.telemetry.is_some() {
            return Ok(None);
        }
        let leg = LegName::new(&shm.leg).map_err(|e| e.to_string())?;
        let publisher = TelemetryPublisher::new(&leg).map_err(|e| e.to_string())?;
        let note = publisher.note().map(str::to_owned);
        let publisher: Arc<Mutex<dyn TelemetrySink>> = Arc::new(Mutex::new(publisher));
        self.telemetry = Some(publisher);
        Ok(note)
    }

    /// Publishes the outputs after a tick. Telemetry never stops the control loop:
    /// a failed send is reported for the caller to count, never retried.
    #[inline]
    pub fn publish(&self, view: &View, controller: ControllerKind) -> Result<(), TelemetryError> {
        let Some(publisher) = &self.telemetry else {
            return Ok(());
        };
        let sample = quadleg_core::telemetry::record(controller, &view.sample, &view.summary);
        lock(publisher).publish(sample)
    }
}
