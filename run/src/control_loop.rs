//! The loop, as ros2_control's controller manager runs one: each period it waits
//! for the period to start, **reads** every leg's state, **updates** every leg's
//! FMU (one doStep), **writes** every leg's command, then publishes telemetry,
//! which never delays a command.
//!
//! At t_f each leg takes one more step, which only observes the state at t_f, so
//! its metrics cover the whole run as the embedded loop's do; the leg then gets
//! the safe command at once.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use quadleg_ipc::scheduling::{monotonic_ns, sleep_until, spin_until};
use quadleg_msgs::{JointState, state_status};

use crate::cli::{Cli, Wake};
use crate::error::{FmuError, RunError};
use crate::faults::Faults;
use crate::leg::{ControlledLeg, TraceRow, Vrs};
use crate::stats::Stats;
use crate::status::{self, StatusLine};

/// What the loop keeps fixed for a run, checked once before the first period.
pub struct Schedule {
    /// The FMU's control period, s (equal to the plant's, checked at start-up).
    pub period: f64,
    pub period_ns: u64,
    /// A command later than this after its period's start is late.
    pub deadline_ns: u64,
    /// Wake this long before the period starts and spin for the state.
    pub spin_ns: u64,
    /// A leg whose plant sends nothing for this long stops the run: as given
    /// (for the message), and in ns (for the check each period).
    pub timeout_s: f64,
    pub timeout_ns: u64,
    /// The last period: at t_f, or at `--duration`.
    pub last_k: u64,
    pub wake: Wake,
}

impl Schedule {
    /// The schedule of a run whose first state is `clock`, refusing a
    /// `--duration` or `--spin-us` the loop cannot keep.
    pub fn new(cli: &Cli, clock: &JointState, period: f64, t_f: f64) -> Result<Self, RunError> {
        let duration = cli.duration.unwrap_or(t_f);
        if !(duration.is_finite() && duration > 0.0 && duration <= 86_400.0) {
            return Err(RunError::Duration(duration));
        }
        let spin_ns = cli.spin_us.saturating_mul(1000);
        if spin_ns >= clock.period_ns {
            return Err(RunError::Spin {
                spin_us: cli.spin_us,
                period_us: clock.period_ns / 1000,
            });
        }
        Ok(Self {
            period,
            period_ns: clock.period_ns,
            deadline_ns: clock.deadline_ns,
            spin_ns,
            timeout_s: cli.plant_timeout,
            timeout_ns: (cli.plant_timeout.max(0.0) * 1e9) as u64,
            last_k: (duration / period).round() as u64,
            wake: cli.wake,
        })
    }
}

/// The loop over every leg of one runner, on the first leg's clock.
pub struct ControlLoop<'l, 'a> {
    legs: &'l mut [ControlledLeg<'a>],
    vrs: &'l Vrs,
    schedule: Schedule,
    faults: &'l Faults,
    stats: &'l mut Stats,
    traced: bool,
    /// The start of the period the loop waits for next, ns (CLOCK_MONOTONIC).
    next_start: u64,
    /// This period's doSteps, all legs: recorded with the tick it belongs to.
    compute_ns: u64,
    /// The line a terminal shows, if it is wanted.
    status: Option<StatusLine>,
    /// The plants' miss counts at their first state, summed over the legs.
    first_misses: Option<u64>,
}

impl<'l, 'a> ControlLoop<'l, 'a> {
    pub fn new(
        legs: &'l mut [ControlledLeg<'a>],
        vrs: &'l Vrs,
        schedule: Schedule,
        cli: &'l Cli,
        first_start_ns: u64,
        stats: &'l mut Stats,
    ) -> Self {
        let traced = cli.trace.is_some();
        let now = monotonic_ns();
        for leg in legs.iter_mut() {
            // Room for a few minutes up front; a longer trace grows as it goes.
            if traced {
                leg.trace
                    .reserve((schedule.last_k as usize + 2).min(1 << 18));
            }
            leg.last_fresh = now;
            leg.done = false;
        }
        Self {
            next_start: first_start_ns + schedule.period_ns,
            legs,
            vrs,
            schedule,
            faults: &cli.faults,
            stats,
            traced,
            compute_ns: 0,
            status: status::wanted(cli.quiet).then(|| StatusLine::new(monotonic_ns())),
            first_misses: None,
        }
    }

    /// Runs until every leg reached its last period, or `stop` is set.
    pub fn run(&mut self, stop: &AtomicBool) -> Result<(), RunError> {
        while !stop.load(Ordering::Relaxed) && !self.legs.iter().all(|l| l.done) {
            let woke = self.wait();
            self.read(woke)?;
            self.update()?;
            self.write()?;
            self.publish();
            self.advance();
            self.show();
            self.check_plants()?;
        }
        if let Some(line) = &mut self.status {
            line.finish();
        }
        Ok(())
    }

    /// The status line, when a second has passed since it was last drawn.
    fn show(&mut self) {
        let states = || self.legs.iter().filter_map(|l| l.state.as_ref());
        let Some(first) = states().next() else {
            return;
        };
        let misses: u64 = states().map(|s| s.misses).sum();
        let since = misses.saturating_sub(*self.first_misses.get_or_insert(misses));
        let (ticks, worst) = (self.stats.ticks, self.stats.wake.max_us());
        let plant = states().map(|s| s.status).fold(0, |a, b| a | b);
        let t = first.t;
        if let Some(line) = &mut self.status {
            line.update(monotonic_ns(), || {
                status::line(t, ticks, since, worst, status::plant_state(plant))
            });
        }
    }

    /// Sleeps until the period that starts at `next_start` (less the spin), or
    /// on the first leg's wake-up event; returns when it woke.
    fn wait(&mut self) -> u64 {
        let s = &self.schedule;
        match s.wake {
            Wake::Deadline => {
                let deadline = self.next_start.saturating_sub(s.spin_ns);
                sleep_until(deadline);
                let woke = monotonic_ns();
                self.stats.wake.record(woke.saturating_sub(deadline));
                woke
            }
            Wake::Event => {
                let until = self.next_start + s.deadline_ns;
                let wait = until.saturating_sub(monotonic_ns());
                let _ = self.legs[0]
                    .wake
                    .timed_wait(|_| {}, Duration::from_nanos(wait));
                monotonic_ns()
            }
        }
    }

    /// Each running leg's state for this period, taken as soon as it is there
    /// (sleeping, or spinning with `--spin-us`, in short steps), or none for a
    /// leg whose plant did not send it before the deadline.
    fn read(&mut self, woke: u64) -> Result<(), RunError> {
        let give_up = self.next_start + self.schedule.deadline_ns;
        for (i, leg) in self.legs.iter_mut().enumerate() {
            leg.state = None;
            leg.command = None;
            if leg.done {
                continue;
            }
            let state = loop {
                if let Some(s) = leg.receive(self.next_start - 1)? {
                    break Some(s);
                }
                let now = monotonic_ns();
                if now > give_up {
                    break None;
                }
                if self.schedule.spin_ns > 0 {
                    spin_until(now + 1_000);
                } else {
                    sleep_until(now + 5_000);
                }
            };
            let Some(state) = state else { continue };
            leg.last_fresh = monotonic_ns();
            if self.schedule.wake == Wake::Event && i == 0 {
                self.stats.wake.record(woke.saturating_sub(state.stamp_ns));
            }
            if leg.first.is_none() {
                leg.first = Some(state);
            }
            if state.status & state_status::DIVERGED != 0 {
                return Err(RunError::Diverged {
                    leg: leg.name.clone(),
                    t: state.t,
                });
            }
            leg.state = Some(state);
        }
        Ok(())
    }

    /// Each leg's torque for the state it read: one doStep of its FMU.
    fn update(&mut self) -> Result<(), RunError> {
        let mut compute = 0;
        for leg in self.legs.iter_mut() {
            let Some(state) = leg.state else { continue };
            let began = monotonic_ns();
            let corrupt = self.faults.nan_at(state.k);
            let tau = command_for(leg, self.vrs, &state, self.schedule.period, corrupt)?;
            compute += monotonic_ns() - began;
            if self.traced {
                leg.trace.push(TraceRow { state, tau });
            }
            leg.command = Some(tau);
        }
        self.compute_ns = compute;
        Ok(())
    }

    /// Sends each leg's command; a leg at its last period gets the safe command
    /// instead, and is done.
    fn write(&mut self) -> Result<(), RunError> {
        for leg in self.legs.iter_mut() {
            let (Some(state), Some(tau)) = (leg.state, leg.command) else {
                continue;
            };
            if state.k >= self.schedule.last_k {
                leg.done = true;
                leg.send_safe();
                continue;
            }
            self.faults.delay(state.k);
            let sent = leg.send(&state, tau, 0)?;
            self.stats
                .command
                .record(sent.saturating_sub(state.stamp_ns));
            if sent > state.period_start_ns + state.deadline_ns {
                self.stats.late_sends += 1;
            }
        }
        Ok(())
    }

    /// Telemetry, once every leg's command is out.
    fn publish(&mut self) {
        for leg in self.legs.iter_mut() {
            if let Some(state) = leg.state {
                leg.publish_telemetry(self.vrs, &state);
            }
        }
    }

    /// The next period: one after the period the states were read for, or one
    /// after the awaited one when no plant sent a state.
    fn advance(&mut self) {
        match self.legs.iter().find_map(|l| l.state) {
            Some(s) => {
                self.stats.compute.record(self.compute_ns);
                self.stats.ticks += 1;
                self.next_start = s.period_start_ns + self.schedule.period_ns;
            }
            None => self.next_start += self.schedule.period_ns,
        }
    }

    /// Every leg's plant must keep sending, not just one of them.
    fn check_plants(&self) -> Result<(), RunError> {
        let now = monotonic_ns();
        let stalled = self
            .legs
            .iter()
            .find(|l| !l.done && now.saturating_sub(l.last_fresh) > self.schedule.timeout_ns);
        match stalled {
            Some(l) => Err(RunError::PlantStalled {
                leg: l.name.clone(),
                timeout_s: self.schedule.timeout_s,
            }),
            None => Ok(()),
        }
    }
}

/// The torque for the state's period k.
///
/// - The period after the last one stepped: one doStep from this state.
/// - The same period again (a plant still waiting for its first command): the
///   same torque, without stepping the FMU twice.
/// - Periods the runner slept through: the FMU steps through them with this
///   newer state, so its clock stays the plant's; those torques are not sent.
fn command_for(
    leg: &mut ControlledLeg,
    vrs: &Vrs,
    state: &JointState,
    period: f64,
    corrupt: bool,
) -> Result<[f64; 3], RunError> {
    let failed = |source: FmuError| RunError::Step {
        leg: leg.name.clone(),
        t: state.t,
        source: Box::new(source),
    };
    match leg.stepped {
        Some((k, tau)) if k == state.k => return Ok(tau),
        Some((k, _)) if k > state.k => {
            return Err(RunError::ClockWentBack {
                leg: leg.name.clone(),
                t: state.t,
                from: k,
                to: state.k,
            });
        }
        Some((k, _)) => {
            for skipped in k + 1..state.k {
                let s = JointState {
                    k: skipped,
                    t: skipped as f64 * period,
                    ..*state
                };
                step(leg, vrs, &s, period, false).map_err(failed)?;
            }
        }
        None => {}
    }
    let tau = step(leg, vrs, state, period, corrupt).map_err(failed)?;
    leg.stepped = Some((state.k, tau));
    Ok(tau)
}

/// One leg's doStep from the plant's state at t_k; the torque for period k.
fn step(
    leg: &ControlledLeg,
    vrs: &Vrs,
    state: &JointState,
    period: f64,
    corrupt: bool,
) -> Result<[f64; 3], FmuError> {
    let mut inputs = [
        state.q[0],
        state.q[1],
        state.q[2],
        state.qd[0],
        state.qd[1],
        state.qd[2],
    ];
    if corrupt {
        inputs[0] = f64::NAN;
    }
    leg.slave.set_reals(&vrs.inputs, &inputs)?;
    leg.slave.do_step(state.t, period)?;
    let mut tau = [0.0; 3];
    leg.slave.get_reals(&vrs.tau, &mut tau)?;
    Ok(tau)
}
