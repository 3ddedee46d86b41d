//! The loop: one clock (the first leg's plant), every leg stepped each period.
//!
//! Each period: wake at the plant's period start (or on its wake-up event), take
//! each leg's state, set `q_meas` and `qd_meas`, `fmi2DoStep(t_k, T)`, read `tau`
//! and send it as the command for k. At t_f each leg takes one more step, which
//! only observes the state at t_f, so its metrics cover the whole run as the
//! embedded loop's do; then every leg gets the safe command.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use iceoryx2::prelude::*;
use quadleg_core::port::PlantMode;
use quadleg_fmi::Enumeration;
use quadleg_plant::ipc::names::LegName;
use quadleg_plant::ipc::node::{self, Role};
use quadleg_plant::ipc::scheduling::{self, monotonic_ns, sleep_until, spin_until};
use quadleg_plant::ipc::{JointState, state_status};
use serde_json::json;

use crate::fmu::{Fmu, Slave};
use crate::leg::{ControlledLeg, TraceRow, Vrs};
use crate::stats::{LegResult, Stats};
use crate::{Cli, Wake, start};

/// The most legs one runner serves: a quadruped's four.
pub const MAX_LEGS: usize = 4;

/// How long the runner waits for a plant at start-up.
const STARTUP: Duration = Duration::from_secs(2);

/// The packaged FMU: `target/fmu/` beside the `target/<profile>/` this binary is in,
/// or under the working directory.
fn default_fmu() -> PathBuf {
    let name = "QuadLegController.fmu";
    std::env::current_exe()
        .ok()
        .and_then(|exe| Some(exe.parent()?.parent()?.join("fmu").join(name)))
        .filter(|p| p.is_file())
        .unwrap_or_else(|| Path::new("target/fmu").join(name))
}

pub fn run(cli: &Cli, stop: &AtomicBool) -> Result<(), String> {
    node::quiet_logs();
    let names = leg_names(cli)?;
    let path = cli.fmu.clone().unwrap_or_else(default_fmu);
    let fmu = Fmu::load(&path)
        .map_err(|e| format!("{e} (build it with `cargo xtask fmu`, or give --fmu PATH)"))?;
    let sets = cli
        .sets
        .iter()
        .map(|s| start::parse(&fmu, s))
        .collect::<Result<Vec<_>, _>>()?;
    let vrs = Vrs::of(&fmu)?;
    // The runner's own iceoryx2 node: a guest, since the FMU's telemetry node lives
    // in this process too and must not be taken for a dead one.
    let node =
        node::node::<ipc::Service>(&format!("quadleg-run-{}", std::process::id()), Role::Guest)?;
    let mut legs = Vec::new();
    let mut period_fmu = 0.0;
    let mut t_f = 0.0;
    for name in names {
        let slave = instantiate(&fmu, &name, &sets)?;
        let mut v = [0.0; 2];
        slave
            .get_reals(
                &[
                    fmu.variable("control_period")?.vr,
                    fmu.variable("path.duration")?.vr,
                ],
                &mut v,
            )
            .map_err(|e| format!("leg `{name}`: {e}"))?;
        (period_fmu, t_f) = (v[0], v[1]);
        legs.push(ControlledLeg::new(&node, name, slave, &vrs)?);
    }
    let mut stats = Stats {
        setup: realtime_setup(cli),
        ..Stats::default()
    };
    // A failed run still reports what it measured, and sends the safe command.
    let error = run_loop(cli, stop, &mut legs, &vrs, period_fmu, t_f, &mut stats).err();
    for leg in &legs {
        // A plant that never got a command stays WAITING for the next runner.
        if leg.stepped.is_some() {
            leg.send_safe();
        }
    }
    cli.faults.hang_on_stop();
    finish(&mut legs, &vrs, &mut stats);
    let traced = cli.trace.as_ref().map_or(Ok(()), |p| write_trace(p, &legs));
    drop(legs);
    eprint!("{}", stats.table());
    if let Some(path) = &cli.stats {
        let text = serde_json::to_string_pretty(&stats.json()).map_err(|e| e.to_string())?;
        std::fs::write(path, text + "\n").map_err(|e| format!("{}: {e}", path.display()))?;
    }
    if let Some(e) = error {
        return Err(e);
    }
    traced
}

fn leg_names(cli: &Cli) -> Result<Vec<LegName>, String> {
    if cli.legs.len() > MAX_LEGS {
        return Err(format!(
            "{} legs: one runner serves up to {MAX_LEGS}",
            cli.legs.len()
        ));
    }
    let mut names: Vec<LegName> = Vec::new();
    for n in &cli.legs {
        let leg = LegName::new(n)?;
        if names.contains(&leg) {
            return Err(format!("leg `{leg}` is named twice"));
        }
        names.push(leg);
    }
    Ok(names)
}

fn instantiate<'a>(
    fmu: &'a Fmu,
    name: &LegName,
    sets: &[(crate::fmu::Variable, start::Value)],
) -> Result<Slave<'a>, String> {
    let at = |e: String| format!("leg `{name}`: {e}");
    let slave = Slave::new(fmu, name.as_str()).map_err(at)?;
    slave.setup(0.0).map_err(at)?;
    slave.enter_init().map_err(at)?;
    slave
        .set_integer(fmu.variable("plant")?.vr, PlantMode::External.code())
        .map_err(at)?;
    slave
        .set_string(fmu.variable("leg")?.vr, name.as_str())
        .map_err(at)?;
    // The runner publishes telemetry itself, after the command (see leg.rs).
    slave
        .set_boolean(fmu.variable("telemetry")?.vr, false)
        .map_err(at)?;
    for (var, value) in sets {
        start::apply(&slave, var, value).map_err(at)?;
    }
    slave.exit_init().map_err(at)?;
    Ok(slave)
}

/// SCHED_FIFO, affinity and locked memory: each refusal is said once, and the
/// run goes on without it.
fn realtime_setup(cli: &Cli) -> serde_json::Value {
    let os = scheduling::request("quadleg-run", cli.rt_priority, cli.cpu);
    json!({
        "wake": format!("{:?}", cli.wake).to_lowercase(),
        "spin_us": cli.spin_us,
        "granted": os.granted,
        "refused": os.refused,
    })
}

/// Waits for every leg's first state and checks the plant's period.
fn first_states(
    legs: &mut [ControlledLeg],
    period_fmu: f64,
    stop: &AtomicBool,
) -> Result<JointState, String> {
    let until = monotonic_ns() + STARTUP.as_nanos() as u64;
    for leg in legs.iter_mut() {
        while leg.latest.is_none() {
            if stop.load(Ordering::Relaxed) {
                return Err("stopped by a signal before the plant was found".into());
            }
            leg.receive(0)?;
            if monotonic_ns() > until {
                return Err(format!(
                    "no real-time plant serves leg `{}` (waited {} s): start `quadleg-plant --real-time --leg {}`",
                    leg.name,
                    STARTUP.as_secs(),
                    leg.name
                ));
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        let s = leg.latest.expect("received");
        if s.k != 0 || s.status & state_status::WAITING == 0 {
            return Err(format!(
                "the plant of leg `{}` has already run (its clock is at k = {}): a plant serves one run; restart `quadleg-plant --real-time`",
                leg.name, s.k
            ));
        }
        let fmu_ns = (period_fmu * 1e9).round() as u64;
        if s.period_ns != fmu_ns {
            return Err(format!(
                "leg `{}`: the plant's period is {} s but the FMU's control_period is {period_fmu} s; give both the same (--set control_period=… or quadleg-plant --period …)",
                leg.name,
                s.period_ns as f64 * 1e-9
            ));
        }
    }
    let clock = legs[0].latest.expect("received");
    for leg in &legs[1..] {
        let s = leg.latest.expect("received");
        if s.period_start_ns.abs_diff(clock.period_start_ns) % clock.period_ns != 0 {
            return Err(format!(
                "leg `{}` is served on another clock than leg `{}`: serve every leg of one runner from one `quadleg-plant --real-time`",
                leg.name, legs[0].name
            ));
        }
    }
    Ok(clock)
}

#[allow(clippy::too_many_arguments)]
fn run_loop(
    cli: &Cli,
    stop: &AtomicBool,
    legs: &mut [ControlledLeg],
    vrs: &Vrs,
    period: f64,
    t_f: f64,
    stats: &mut Stats,
) -> Result<(), String> {
    let clock = first_states(legs, period, stop)?;
    let duration = cli.duration.unwrap_or(t_f);
    if !(duration.is_finite() && duration > 0.0 && duration <= 86_400.0) {
        return Err(format!(
            "--duration {duration}: use more than 0 and at most a day"
        ));
    }
    let last_k = (duration / period).round() as u64;
    let (period_ns, deadline_ns) = (clock.period_ns, clock.deadline_ns);
    let spin_ns = cli.spin_us.saturating_mul(1000);
    if spin_ns >= period_ns {
        return Err(format!(
            "--spin-us {}: use less than the period ({} µs)",
            cli.spin_us,
            period_ns / 1000
        ));
    }
    let timeout_ns = (cli.plant_timeout.max(0.0) * 1e9) as u64;
    for leg in legs.iter_mut() {
        // Room for a few minutes up front; a longer trace grows as it goes.
        if cli.trace.is_some() {
            leg.trace.reserve((last_k as usize + 2).min(1 << 18));
        }
    }
    let mut next_start = clock.period_start_ns + period_ns;
    let mut last_fresh = vec![monotonic_ns(); legs.len()];
    let mut done = vec![false; legs.len()];
    while !stop.load(Ordering::Relaxed) && !done.iter().all(|d| *d) {
        // Wake for the period that starts at next_start.
        let deadline = next_start.saturating_sub(spin_ns);
        let woke = match cli.wake {
            Wake::Deadline => {
                sleep_until(deadline);
                let woke = monotonic_ns();
                stats.wake.record(woke.saturating_sub(deadline));
                woke
            }
            Wake::Event => {
                let wait = (next_start + deadline_ns).saturating_sub(monotonic_ns());
                let _ = legs[0].wake.timed_wait(|_| {}, Duration::from_nanos(wait));
                monotonic_ns()
            }
        };
        let give_up = next_start + deadline_ns;
        let mut tick_start = None;
        let mut compute = 0;
        let mut pending = [None; MAX_LEGS];
        for (i, leg) in legs.iter_mut().enumerate() {
            if done[i] {
                continue;
            }
            // The state is published at the period start; take it as soon as it is
            // there, sleeping (or spinning, with --spin-us) in short steps.
            let state = loop {
                if let Some(s) = leg.receive(next_start - 1)? {
                    break Some(s);
                }
                let now = monotonic_ns();
                if now > give_up {
                    break None;
                }
                if spin_ns > 0 {
                    spin_until(now + 1_000);
                } else {
                    sleep_until(now + 5_000);
                }
            };
            let Some(state) = state else { continue };
            last_fresh[i] = monotonic_ns();
            if cli.wake == Wake::Event && i == 0 {
                stats.wake.record(woke.saturating_sub(state.stamp_ns));
            }
            tick_start.get_or_insert(state.period_start_ns);
            if leg.first.is_none() {
                leg.first = Some(state);
            }
            if state.status & state_status::DIVERGED != 0 {
                return Err(format!(
                    "leg `{}`: the plant reports that its dynamics diverged at t = {} s",
                    leg.name, state.t
                ));
            }
            let began = monotonic_ns();
            let tau =
                command_for(leg, vrs, &state, period, cli.faults.nan_at(state.k)).map_err(|e| {
                    format!(
                        "leg `{}` at t = {} s: {e}; every leg was sent the safe command",
                        leg.name, state.t
                    )
                })?;
            compute += monotonic_ns() - began;
            if cli.trace.is_some() {
                leg.trace.push(TraceRow { state, tau });
            }
            pending[i] = Some(state);
            if state.k >= last_k {
                // t_f: the step above only observed the final state; the leg is
                // done and goes to its safe action at once.
                done[i] = true;
                leg.send_safe();
                continue;
            }
            cli.faults.delay(state.k);
            let sent = leg.send(&state, tau, 0)?;
            stats.command.record(sent.saturating_sub(state.stamp_ns));
            if sent > state.period_start_ns + state.deadline_ns {
                stats.late_sends += 1;
            }
        }
        // Telemetry once every leg's command is out: it never delays a command.
        for (leg, state) in legs.iter_mut().zip(pending.iter_mut()) {
            if let Some(state) = state.take() {
                leg.publish_telemetry(vrs, &state);
            }
        }
        if let Some(s) = tick_start {
            stats.compute.record(compute);
            stats.ticks += 1;
            next_start = s + period_ns;
        } else {
            next_start += period_ns;
        }
        // Every leg's plant must keep sending, not just one of them.
        let now = monotonic_ns();
        if let Some(i) =
            (0..legs.len()).find(|&i| !done[i] && now.saturating_sub(last_fresh[i]) > timeout_ns)
        {
            return Err(format!(
                "no state from the plant of leg `{}` for {} s: the plant stopped or stalled; stopping",
                legs[i].name, cli.plant_timeout
            ));
        }
    }
    Ok(())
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
) -> Result<[f64; 3], String> {
    match leg.stepped {
        Some((k, tau)) if k == state.k => return Ok(tau),
        Some((k, _)) if k > state.k => {
            return Err(format!(
                "the plant's clock went back from period {k} to {}: was it restarted?",
                state.k
            ));
        }
        Some((k, _)) => {
            for skipped in k + 1..state.k {
                let s = JointState {
                    k: skipped,
                    t: skipped as f64 * period,
                    ..*state
                };
                step(leg, vrs, &s, period, false)?;
            }
        }
        None => {}
    }
    let tau = step(leg, vrs, state, period, corrupt)?;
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
) -> Result<[f64; 3], String> {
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

/// The per-leg results, the trace, and each instance terminated.
fn finish(legs: &mut [ControlledLeg], vrs: &Vrs, stats: &mut Stats) {
    for leg in legs.iter_mut() {
        let mut m = [0.0; 5];
        let _ = leg.slave.get_reals(&vrs.metrics, &mut m);
        let (first, last) = (
            leg.first.unwrap_or_default(),
            leg.latest.unwrap_or_default(),
        );
        stats.legs.push(LegResult {
            leg: leg.name.to_string(),
            misses: last.misses.saturating_sub(first.misses),
            saturations: last.saturations.saturating_sub(first.saturations),
            rmse: [m[0], m[1], m[2]],
            rmse_norm: m[3],
            energy: m[4],
            telemetry_failures: leg.telemetry_failures,
        });
        let _ = leg.slave.terminate();
    }
}

/// `--trace`: one CSV row per leg and tick.
pub fn write_trace(path: &Path, legs: &[ControlledLeg]) -> Result<(), String> {
    let mut s = String::from(
        "leg,k,t,status,q1,q2,q3,qd1,qd2,qd3,applied1,applied2,applied3,tau1,tau2,tau3,misses\n",
    );
    for leg in legs {
        for r in &leg.trace {
            let st = &r.state;
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                leg.name,
                st.k,
                st.t,
                st.status,
                st.q[0],
                st.q[1],
                st.q[2],
                st.qd[0],
                st.qd[1],
                st.qd[2],
                st.tau[0],
                st.tau[1],
                st.tau[2],
                r.tau[0],
                r.tau[1],
                r.tau[2],
                st.misses
            );
        }
    }
    std::fs::write(path, s).map_err(|e| format!("{}: {e}", path.display()))
}
