//! Protocol version 2: the plant as a joint driver that keeps its own time.
//!
//! Every period k the plant publishes the leg's state at t_k ([`JointState`]),
//! waits until t_k + D, latches the newest command for k that has arrived
//! ([`JointCommand`]), and integrates period k with it, exactly as the embedded
//! loop does. A late or missing command is a miss: the last command is held. After
//! `watchdog` periods in a row without a fresh command, the safe action (zero
//! torque plus joint damping) is applied until commands resume. Torques are
//! clipped to the actuator limits.
//!
//! [`Driver`] is that logic with no clock and no I/O, so tests run it on a
//! simulated clock; [`serve`] runs it on CLOCK_MONOTONIC over iceoryx2.

use std::sync::atomic::{AtomicBool, Ordering};

use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;

use quadleg_ipc::SetupError;
use quadleg_ipc::realtime::RealTimeServices;
use quadleg_ipc::scheduling::{monotonic_ns, sleep_until};
use quadleg_leg::{Leg, Plant, PlantConfig, Vec3};
use quadleg_msgs::names::LegName;
use quadleg_msgs::settings::realtime::COMMAND_BUFFER;
use quadleg_msgs::{JointCommand, JointState, REALTIME_VERSION, command_flags, state_status};

use crate::error::PlantError;

type S = ipc::Service;

/// Per-joint torque limits, N·m: about three times the largest torque the study's
/// nominal runs ask for (6.9 N·m, TJ's knee), so a nominal run never saturates.
pub const DEFAULT_TORQUE_LIMIT: [f64; 3] = [20.0, 20.0, 20.0];

/// The safe action's joint damping, N·m·s/rad: τ = −B q̇, within the limits.
pub const DEFAULT_DAMPING: f64 = 1.0;

/// A real-time plant's schedule and its safety settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// T, s.
    pub period: f64,
    /// D, s after the period's start: a command for period k counts if the plant
    /// has it when it latches at t_k + D.
    pub deadline: f64,
    /// Periods in a row without a fresh command before the safe action.
    pub watchdog: u32,
    /// |τ_i| ≤ limit_i, N·m.
    pub torque_limit: [f64; 3],
    /// B of the safe action τ = −B q̇.
    pub damping: f64,
}

impl Settings {
    /// T = `period`, D = T/2, and a watchdog of 10 ms' worth of periods.
    pub fn with_period(period: f64) -> Self {
        Self {
            period,
            deadline: period / 2.0,
            watchdog: ((0.010 / period).round() as u32).max(1),
            torque_limit: DEFAULT_TORQUE_LIMIT,
            damping: DEFAULT_DAMPING,
        }
    }

    pub fn validate(&self) -> Result<(), PlantError> {
        if !(self.period.is_finite() && self.period >= 1e-5 && self.period <= 1.0) {
            return Err(PlantError::Settings(format!(
                "--period {} s: use 10 µs to 1 s",
                self.period
            )));
        }
        if !(self.deadline > 0.0 && self.deadline < self.period) {
            return Err(PlantError::Settings(format!(
                "--deadline {} s: use more than 0 and less than the period ({} s)",
                self.deadline, self.period
            )));
        }
        if self.watchdog == 0 {
            return Err(PlantError::Settings(
                "--watchdog 0: use at least 1 period".into(),
            ));
        }
        if !self.torque_limit.iter().all(|l| l.is_finite() && *l > 0.0) {
            return Err(PlantError::Settings(format!(
                "torque limits {:?}: use finite values above 0",
                self.torque_limit
            )));
        }
        if !(self.damping.is_finite() && self.damping >= 0.0) {
            return Err(PlantError::Settings(format!(
                "damping {}: use a finite value ≥ 0",
                self.damping
            )));
        }
        Ok(())
    }

    pub fn period_ns(&self) -> u64 {
        (self.period * 1e9).round() as u64
    }

    pub fn deadline_ns(&self) -> u64 {
        (self.deadline * 1e9).round() as u64
    }
}

/// What the plant counts over a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Periods integrated.
    pub periods: u64,
    /// Periods whose command missed the deadline (the last command was held, or
    /// the watchdog acted).
    pub misses: u64,
    /// Periods whose torque was clipped.
    pub saturations: u64,
    /// Periods under the watchdog's safe action.
    pub watchdog_periods: u64,
    /// Commands ignored: another version, another period, or a torque that is not finite.
    pub rejected: u64,
}

/// One leg's real-time plant, without a clock: the caller publishes [`Driver::state`]
/// at each period's start and calls [`Driver::close_period`] at its deadline.
#[derive(Clone, Debug)]
pub struct Driver {
    plant: Plant,
    settings: Settings,
    /// The period the published state starts.
    k: u64,
    /// False until the first command arrives: the clock waits at k = 0.
    started: bool,
    /// The last commanded torque, after the limits: what a miss holds.
    held: Vec3,
    /// The last command asked for the safe action: a miss keeps applying it.
    held_safe: bool,
    /// What was applied over the last period.
    applied: Vec3,
    status: u32,
    missing_in_row: u32,
    counts: Counts,
}

impl Driver {
    pub fn new(
        leg: &Leg,
        config: &PlantConfig,
        q0: Vec3,
        settings: Settings,
    ) -> Result<Self, PlantError> {
        settings.validate()?;
        let plant = Plant::new(leg, config, q0)?;
        Ok(Self {
            plant,
            settings,
            k: 0,
            started: false,
            held: Vec3::zeros(),
            held_safe: false,
            applied: Vec3::zeros(),
            status: state_status::WAITING,
            missing_in_row: 0,
            counts: Counts::default(),
        })
    }

    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    pub fn counts(&self) -> Counts {
        self.counts
    }

    pub fn k(&self) -> u64 {
        self.k
    }

    /// The state to publish at the start of the current period.
    pub fn state(&self, period_start_ns: u64, stamp_ns: u64) -> JointState {
        let s = self.plant.state;
        JointState {
            version: REALTIME_VERSION,
            status: self.status,
            k: self.k,
            t: self.k as f64 * self.settings.period,
            stamp_ns,
            period_start_ns,
            period_ns: self.settings.period_ns(),
            deadline_ns: self.settings.deadline_ns(),
            q: s.q.into(),
            qd: s.qd.into(),
            tau: self.applied.into(),
            misses: self.counts.misses,
            saturations: self.counts.saturations,
        }
    }

    /// Whether a command may drive the current period: version 2, a finite torque,
    /// and this period's k. A SAFE command is taken even when late (its k is an
    /// earlier period): a request to make the leg safe is never dropped.
    pub fn accepts(&self, c: &JointCommand) -> bool {
        let safe = c.flags & command_flags::SAFE != 0;
        c.version == REALTIME_VERSION
            && c.tau.iter().all(|x| x.is_finite())
            && (c.k == self.k || (safe && c.k < self.k))
    }

    /// Counts a command that [`Driver::accepts`] refused.
    pub fn reject(&mut self) {
        self.counts.rejected += 1;
    }

    /// Closes the current period at its deadline with the newest accepted command
    /// that arrived by then, if any, and integrates it. Before the first command
    /// the clock waits: nothing moves and nothing is missed.
    pub fn close_period(&mut self, command: Option<&JointCommand>) -> Result<(), PlantError> {
        if self.status & state_status::DIVERGED != 0 {
            return Ok(());
        }
        if !self.started {
            if command.is_none() {
                return Ok(());
            }
            self.started = true;
        }
        let mut status = 0;
        let wanted = match command {
            Some(c) if c.flags & command_flags::SAFE != 0 => {
                self.missing_in_row = 0;
                self.held_safe = true;
                status |= state_status::SAFE;
                self.safe_action()
            }
            Some(c) => {
                self.missing_in_row = 0;
                self.held_safe = false;
                let tau = Vec3::from(c.tau);
                self.held = self.clip(&tau).0;
                tau
            }
            None => {
                self.counts.misses += 1;
                self.missing_in_row = self.missing_in_row.saturating_add(1);
                status |= state_status::MISSED;
                if self.missing_in_row >= self.settings.watchdog {
                    status |= state_status::WATCHDOG;
                    self.counts.watchdog_periods += 1;
                    self.safe_action()
                } else if self.held_safe {
                    // After a SAFE command, holding means staying safe.
                    status |= state_status::SAFE;
                    self.safe_action()
                } else {
                    self.held
                }
            }
        };
        let (tau, clipped) = self.clip(&wanted);
        if clipped {
            status |= state_status::SATURATED;
            self.counts.saturations += 1;
        }
        if let Err(e) = self.plant.advance(&tau, self.settings.period) {
            self.status = status | state_status::DIVERGED;
            return Err(PlantError::Diverged {
                k: self.k,
                source: e,
            });
        }
        self.applied = tau;
        self.status = status;
        self.k += 1;
        self.counts.periods += 1;
        Ok(())
    }

    /// Zero torque plus joint damping, τ = −B q̇.
    fn safe_action(&self) -> Vec3 {
        -self.settings.damping * self.plant.state.qd
    }

    fn clip(&self, tau: &Vec3) -> (Vec3, bool) {
        let limit = Vec3::from(self.settings.torque_limit);
        let clipped = tau.zip_map(&limit, |t, l| t.clamp(-l, l));
        (clipped, clipped != *tau)
    }
}

/// One leg's iceoryx2 ports in real-time mode.
struct RealTimeLeg {
    leg: LegName,
    driver: Driver,
    states: Publisher<S, JointState, ()>,
    commands: Subscriber<S, JointCommand, ()>,
    /// Wakes controllers that sleep until the state arrives.
    wake: Notifier<S>,
}

impl RealTimeLeg {
    fn new(node: &Node<S>, leg: LegName, driver: Driver) -> Result<Self, PlantError> {
        let services = RealTimeServices::open(node, &leg)?;
        let names = &services.names;
        if services.states.dynamic_config().number_of_publishers() > 0 {
            return Err(PlantError::Busy {
                leg,
                what: "real-time plant",
                service: names.rt_state.clone(),
                port: "publisher",
            });
        }
        let wake = services
            .wake
            .notifier_builder()
            .create()
            .map_err(SetupError::of("cannot notify on", &names.rt_wake))?;
        let (states, commands) = (&services.states, &services.commands);
        Ok(Self {
            wake,
            states: states
                .publisher_builder()
                .backpressure_strategy(BackpressureStrategy::DiscardData)
                .create()
                .map_err(SetupError::of("cannot publish on", &names.rt_state))?,
            commands: commands
                .subscriber_builder()
                .buffer_size(COMMAND_BUFFER)
                .create()
                .map_err(SetupError::of("cannot subscribe to", &names.rt_command))?,
            leg,
            driver,
        })
    }

    fn publish(&mut self, period_start_ns: u64) -> Result<(), PlantError> {
        let sample = self
            .states
            .loan_uninit()
            .map_err(PlantError::port(&self.leg, "cannot loan a state sample"))?;
        let sample = sample.write_payload(self.driver.state(period_start_ns, monotonic_ns()));
        sample
            .send()
            .map(|_| ())
            .map_err(PlantError::port(&self.leg, "cannot send the state"))
    }

    /// Takes every command that has arrived and closes the period with the newest
    /// one for it.
    fn latch(&mut self) -> Result<(), PlantError> {
        let mut newest: Option<JointCommand> = None;
        while let Some(sample) = self
            .commands
            .receive()
            .map_err(PlantError::port(&self.leg, "commands"))?
        {
            let c = *sample;
            if self.driver.accepts(&c) {
                newest = Some(c);
            } else if c.k >= self.driver.k() {
                // A command for a period already closed is late, counted as a miss
                // of its own period; anything else is malformed.
                self.driver.reject();
            }
        }
        self.driver.close_period(newest.as_ref())
    }
}

/// What [`serve`] reports when it stops.
#[derive(Clone, Debug)]
pub struct Report {
    pub legs: Vec<(LegName, Counts)>,
    /// Periods the process itself woke too late for and skipped (a stalled machine).
    pub overruns: u64,
}

/// Runs `legs` in real time until `stop` is set. Every leg shares one clock: the
/// periods start at the same instants. `ready` runs once the services exist.
pub fn serve(
    node: &Node<S>,
    legs: Vec<(LegName, Driver)>,
    stop: &AtomicBool,
    ready: impl FnOnce(),
) -> Result<Report, PlantError> {
    let mut ports = legs
        .into_iter()
        .map(|(leg, driver)| RealTimeLeg::new(node, leg, driver))
        .collect::<Result<Vec<_>, _>>()?;
    let Some(first) = ports.first() else {
        return Err(PlantError::NoLegs);
    };
    let settings = *first.driver.settings();
    let (period, deadline) = (settings.period_ns(), settings.deadline_ns());
    ready();
    // Periods start on a whole period from now, so the first one is a full one.
    let epoch = monotonic_ns() + period;
    let mut j: u64 = 0;
    let mut overruns = 0;
    while !stop.load(Ordering::Relaxed) {
        let start = epoch + j * period;
        sleep_until(start);
        for p in &mut ports {
            p.publish(start)?;
        }
        for p in &ports {
            // A controller that polls instead loses nothing when this fails.
            let _ = p.wake.notify();
        }
        sleep_until(start + deadline);
        for p in &mut ports {
            // A diverged leg says so once and holds its state (status DIVERGED).
            if let Err(e) = p.latch() {
                eprintln!("quadleg-plant: leg `{}`: {e}", p.leg);
            }
        }
        // A process stalled past a whole period resumes at the current one; the
        // leg does not move over the periods it slept through.
        let next = j + 1;
        let behind = monotonic_ns().saturating_sub(epoch) / period;
        if behind > next {
            overruns += behind - next;
            j = behind;
        } else {
            j = next;
        }
    }
    Ok(Report {
        legs: ports
            .iter()
            .map(|p| (p.leg.clone(), p.driver.counts()))
            .collect(),
        overruns,
    })
}
