//! Leg names and the service names derived from them.

use core::fmt;

/// A leg's name: 1–32 characters of `[A-Za-z0-9_-]`, so that every service name built
/// from it is valid everywhere (iceoryx2, zenoh key expressions, file names).
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LegName(String);

/// A name that is not a [`LegName`]. The contract crate has no dependencies, so
/// this error is written out by hand rather than with thiserror.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InvalidLegName {
    pub name: String,
}

impl fmt::Display for InvalidLegName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "invalid leg name `{}`: use 1 to 32 characters of A-Z, a-z, 0-9, '_' and '-'",
            self.name
        )
    }
}

impl std::error::Error for InvalidLegName {}

impl LegName {
    pub fn new(name: &str) -> Result<Self, InvalidLegName> {
        let ok = !name.is_empty()
            && name.len() <= 32
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        if ok {
            Ok(Self(name.to_owned()))
        } else {
            Err(InvalidLegName {
                name: name.to_owned(),
            })
        }
    }

    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl fmt::Display for LegName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// The root of every quadleg service name.
pub const ROOT: &str = "quadleg";

/// The event every telemetry publisher notifies, for all legs: readers such as the
/// bridge sleep on it instead of polling.
pub const TELEMETRY_WAKE: &str = "quadleg/telemetry/wake";

/// The zenoh key expressions of one leg (see `docs/telemetry.md`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ZenohKeys {
    /// Every telemetry sample, republished.
    pub telemetry: String,
    /// A queryable: the latest sample and the bridge's counters, as JSON.
    pub status: String,
    /// A liveliness token while the leg is bridged.
    pub alive: String,
}

/// The services of one leg.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Services {
    /// Publish-subscribe, [`super::PlantRequest`]: controller → plant.
    pub request: String,
    /// Publish-subscribe, [`super::PlantResponse`]: plant → controller.
    pub response: String,
    /// Event: the plant waits on it when idle; controllers notify it.
    pub plant_wake: String,
    /// Event: a blocked controller waits on it; the plant notifies it on request.
    pub controller_wake: String,
    /// Publish-subscribe, [`super::Telemetry`]: controller → bridge and tools.
    pub telemetry: String,
    /// Protocol 2, publish-subscribe, [`super::JointState`]: real-time plant → controller.
    pub rt_state: String,
    /// Protocol 2, publish-subscribe, [`super::JointCommand`]: controller → real-time plant.
    pub rt_command: String,
    /// Protocol 2, event: the plant notifies it once each period's state is published.
    pub rt_wake: String,
}

impl Services {
    pub fn of(leg: &LegName) -> Self {
        let base = format!("{ROOT}/{leg}");
        Self {
            request: format!("{base}/plant/request"),
            response: format!("{base}/plant/response"),
            plant_wake: format!("{base}/plant/wake"),
            controller_wake: format!("{base}/controller/wake"),
            telemetry: format!("{base}/telemetry"),
            rt_state: format!("{base}/rt/state"),
            rt_command: format!("{base}/rt/command"),
            rt_wake: format!("{base}/rt/wake"),
        }
    }

    /// The zenoh key expressions the bridge declares for this leg. The telemetry
    /// key is the iceoryx2 service name itself, so one name serves both transports.
    pub fn zenoh_keys(&self, leg: &LegName) -> ZenohKeys {
        let base = format!("{ROOT}/{leg}");
        ZenohKeys {
            telemetry: self.telemetry.clone(),
            status: format!("{base}/status"),
            alive: format!("{base}/alive"),
        }
    }

    /// The leg of a telemetry service name, for discovery.
    pub fn leg_of_telemetry(service: &str) -> Option<LegName> {
        let leg = service
            .strip_prefix(ROOT)?
            .strip_prefix('/')?
            .strip_suffix("/telemetry")?;
        LegName::new(leg).ok()
    }
}
