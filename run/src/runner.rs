//! A run: the FMU loaded, one instance per leg set up against its plant, the
//! loop run (see [`crate::control_loop`]), then every leg sent the safe command
//! and the results written, also after a failure.

use std::fmt::Write as _;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use iceoryx2::prelude::*;
use quadleg_core::port::PlantMode;
use quadleg_fmi::Enumeration;
use quadleg_ipc::node::{self, Role};
use quadleg_ipc::scheduling::{self, monotonic_ns};
use quadleg_msgs::names::LegName;
use quadleg_msgs::{JointState, state_status};
use serde_json::json;

use crate::cli::{Cli, MAX_LEGS};
use crate::control_loop::{ControlLoop, Schedule};
use crate::error::{FmuError, RunError};
use crate::fmu::{Fmu, Slave};
use crate::leg::{ControlledLeg, Vrs};
use crate::start;
use crate::stats::{LegResult, Stats};

/// How long the runner waits for a plant at start-up.
const STARTUP: Duration = Duration::from_secs(2);

pub fn run(cli: &Cli, stop: &AtomicBool) -> Result<(), RunError> {
    node::quiet_logs();
    let names = leg_names(cli)?;
    // Pinned and locked before anything else: the start's long kernel work
    // (unpacking, mapping, locking pages) then runs on the loop's own CPU, not
    // on a plant's (measured: the plant woke 0.2–0.6 ms late while a runner
    // started on its CPU).
    let setup = realtime_setup(cli);
    let path = match &cli.fmu {
        Some(p) => p.clone(),
        None => crate::locate::default_fmu().map_err(|looked| RunError::NoFmu { looked })?,
    };
    let fmu = Fmu::load(&path).map_err(|e| RunError::Load(e.into()))?;
    let sets = cli
        .sets
        .iter()
        .map(|s| start::parse(&fmu, s))
        .collect::<Result<Vec<_>, _>>()?;
    let vrs = Vrs::of(&fmu).map_err(|e| RunError::Load(e.into()))?;
    // The runner's own iceoryx2 node: a guest, since the FMU's telemetry node lives
    // in this process too and must not be taken for a dead one.
    let node =
        node::node::<ipc::Service>(&format!("quadleg-run-{}", std::process::id()), Role::Guest)
            .map_err(RunError::Ipc)?;
    let mut legs = Vec::new();
    let mut period_fmu = 0.0;
    let mut t_f = 0.0;
    for name in names {
        let slave = instantiate(&fmu, &name, &sets)?;
        let mut v = [0.0; 2];
        let read = |v: &mut [f64; 2]| -> Result<(), FmuError> {
            let vrs = [
                fmu.variable("control_period")?.vr,
                fmu.variable("path.duration")?.vr,
            ];
            slave.get_reals(&vrs, v)
        };
        read(&mut v).map_err(|source| RunError::Setup {
            leg: name.clone(),
            source: Box::new(source),
        })?;
        (period_fmu, t_f) = (v[0], v[1]);
        legs.push(ControlledLeg::new(&node, name, slave, &vrs)?);
    }
    let mut stats = Stats {
        setup,
        ..Stats::default()
    };
    // A failed run still reports what it measured, and sends the safe command.
    let error = run_loop(cli, stop, &mut legs, &vrs, (period_fmu, t_f), &mut stats).err();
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
        let text = serde_json::to_string_pretty(&stats.json()).expect("JSON of numbers");
        std::fs::write(path, text + "\n").map_err(|source| RunError::Write {
            path: path.clone(),
            source,
        })?;
    }
    if let Some(e) = error {
        return Err(e);
    }
    traced
}

fn leg_names(cli: &Cli) -> Result<Vec<LegName>, RunError> {
    if cli.legs.len() > MAX_LEGS {
        return Err(RunError::TooManyLegs {
            count: cli.legs.len(),
        });
    }
    let mut names: Vec<LegName> = Vec::new();
    for n in &cli.legs {
        let leg = LegName::new(n).map_err(RunError::LegName)?;
        if names.contains(&leg) {
            return Err(RunError::LegNamedTwice(leg));
        }
        names.push(leg);
    }
    Ok(names)
}

fn instantiate<'a>(
    fmu: &'a Fmu,
    name: &LegName,
    sets: &[(crate::fmu::Variable, start::Value)],
) -> Result<Slave<'a>, RunError> {
    let at = |source: FmuError| RunError::Setup {
        leg: name.clone(),
        source: Box::new(source),
    };
    let slave = Slave::new(fmu, name.as_str()).map_err(at)?;
    let coupled = || -> Result<(), FmuError> {
        slave.setup(0.0)?;
        slave.enter_init()?;
        slave.set_integer(fmu.variable("plant")?.vr, PlantMode::External.code())?;
        slave.set_string(fmu.variable("leg")?.vr, name.as_str())?;
        // The runner publishes telemetry itself, after the command (see leg.rs).
        slave.set_boolean(fmu.variable("telemetry")?.vr, false)
    };
    coupled().map_err(at)?;
    for (var, value) in sets {
        start::apply(&slave, var, value).map_err(|source| RunError::StartValue {
            leg: name.clone(),
            name: var.name.clone(),
            value: format!("{value:?}"),
            source: Box::new(source),
        })?;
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
) -> Result<JointState, RunError> {
    let until = monotonic_ns() + STARTUP.as_nanos() as u64;
    for leg in legs.iter_mut() {
        while leg.latest.is_none() {
            if stop.load(Ordering::Relaxed) {
                return Err(RunError::StoppedBeforePlant);
            }
            leg.receive(0)?;
            if monotonic_ns() > until {
                return Err(RunError::NoPlant {
                    leg: leg.name.clone(),
                    waited_s: STARTUP.as_secs(),
                });
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        let s = leg.latest.expect("received");
        if s.k != 0 || s.status & state_status::WAITING == 0 {
            return Err(RunError::PlantAlreadyRan {
                leg: leg.name.clone(),
                k: s.k,
            });
        }
        let fmu_ns = (period_fmu * 1e9).round() as u64;
        if s.period_ns != fmu_ns {
            return Err(RunError::PeriodMismatch {
                leg: leg.name.clone(),
                plant_s: s.period_ns as f64 * 1e-9,
                fmu_s: period_fmu,
            });
        }
    }
    let clock = legs[0].latest.expect("received");
    for leg in &legs[1..] {
        let s = leg.latest.expect("received");
        if s.period_start_ns.abs_diff(clock.period_start_ns) % clock.period_ns != 0 {
            return Err(RunError::TwoClocks {
                leg: leg.name.clone(),
                first: legs[0].name.clone(),
            });
        }
    }
    Ok(clock)
}

/// Waits for the plants, checks the schedule, and runs the loop.
fn run_loop(
    cli: &Cli,
    stop: &AtomicBool,
    legs: &mut [ControlledLeg],
    vrs: &Vrs,
    (period, t_f): (f64, f64),
    stats: &mut Stats,
) -> Result<(), RunError> {
    let clock = first_states(legs, period, stop)?;
    let schedule = Schedule::new(cli, &clock, period, t_f)?;
    ControlLoop::new(legs, vrs, schedule, cli, clock.period_start_ns, stats).run(stop)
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
pub fn write_trace(path: &Path, legs: &[ControlledLeg]) -> Result<(), RunError> {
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
    std::fs::write(path, s).map_err(|source| RunError::Write {
        path: path.into(),
        source,
    })
}
