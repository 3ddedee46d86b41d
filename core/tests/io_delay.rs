//! `io_delay`: the loop against a hand-written one that holds the previous torque,
//! the energy under the held torque, a host that applies the output one period late,
//! and the parameter's range.

use quadleg_core::config::Config;
use quadleg_core::path::Path;
use quadleg_core::port::Measured;
use quadleg_core::sim::initial_joints;
use quadleg_core::{AnyController, ClosedLoop, Command, Controller, ControllerKind};
use quadleg_leg::kinematics::fk;
use quadleg_leg::{Plant, Vec3};
use serde::Deserialize;
use serde::de::value::{Error as DeError, MapDeserializer};

/// A shorter run than the paper's, with a large mass uncertainty so that SMC's
/// model differs from the plant: 0.4 s is enough for the delay to matter.
fn config(io_delay: u32) -> Config {
    let mut config = Config {
        io_delay,
        ..Config::default()
    };
    config.path.duration = 0.4;
    config.path.accel_time = 0.1;
    config.plant.mass_uncertainty = 0.2;
    config
}

/// What one hand-written run gives: per tick the state, the command and the torque
/// held; at the end, the energy under the held torques and under the commands.
struct HandRun {
    q: Vec<Vec3>,
    qd: Vec<Vec3>,
    commands: Vec<Vec3>,
    held: Vec<Vec3>,
    energy_held: f64,
    energy_commanded: f64,
}

/// The loop written out with the Plant and controller API alone: the controller
/// computes τ_k from the state at t_k; the plant holds τ_k (delay 0) or τ_{k−1},
/// zero first (delay 1).
fn hand_run(config: &Config, kind: ControllerKind, delay: u32) -> HandRun {
    let mut plant =
        Plant::new(&config.leg, &config.plant, initial_joints(config).unwrap()).unwrap();
    let mut controller = AnyController::new(kind, config);
    let mut previous = Vec3::zeros();
    let mut run = HandRun {
        q: vec![plant.state.q],
        qd: vec![plant.state.qd],
        commands: Vec::new(),
        held: Vec::new(),
        energy_held: 0.0,
        energy_commanded: 0.0,
    };
    for k in 0..config.ticks() {
        let t = k as f64 * config.control_period;
        let (q, qd) = (plant.state.q, plant.state.qd);
        let Command { tau, .. } = controller.step(t, &q, &qd).unwrap();
        let held = if delay == 0 { tau } else { previous };
        previous = tau;
        plant.advance(&held, config.control_period).unwrap();
        let dq = plant.state.q - q;
        run.energy_held += held.dot(&dq).abs();
        run.energy_commanded += tau.dot(&dq).abs();
        run.q.push(plant.state.q);
        run.qd.push(plant.state.qd);
        run.commands.push(tau);
        run.held.push(held);
    }
    run
}

fn bits(v: &Vec3) -> [u64; 3] {
    [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
}

/// ClosedLoop's run against the hand-written one, bit for bit.
fn assert_matches_hand_loop(delay: u32) {
    for kind in ControllerKind::ALL {
        let config = config(delay);
        let hand = hand_run(&config, kind, delay);
        let mut sim = ClosedLoop::new(&config, kind).unwrap();
        let mut peak = Vec3::zeros();
        for k in 0..config.ticks() as usize {
            let s = sim.tick().unwrap();
            assert_eq!(bits(&s.q), bits(&hand.q[k]), "{kind} q at tick {k}");
            assert_eq!(bits(&s.qd), bits(&hand.qd[k]), "{kind} q̇ at tick {k}");
            assert_eq!(
                bits(&s.tau),
                bits(&hand.commands[k]),
                "{kind}: Sample.tau is the command τ_{k}"
            );
            assert_eq!(
                bits(&sim.applied),
                bits(&hand.held[k]),
                "{kind}: the torque held over period {k}"
            );
            peak = peak.sup(&hand.held[k].abs());
        }
        let n = config.ticks() as usize;
        assert_eq!(bits(&sim.sample.q), bits(&hand.q[n]), "{kind} q at t_f");
        assert_eq!(bits(&sim.sample.qd), bits(&hand.qd[n]), "{kind} q̇ at t_f");
        let summary = sim.metrics.summary();
        assert_eq!(
            summary.energy.to_bits(),
            hand.energy_held.to_bits(),
            "{kind}: the energy is the work under the held torque"
        );
        assert_eq!(
            bits(&summary.peak_torque),
            bits(&peak),
            "{kind}: peak of the held torque"
        );
        let last_p = fk(&config.leg, &hand.q[n]);
        let p_d = Path::new(&config.path).eval(config.path.duration).p;
        assert_eq!(
            bits(&sim.sample.e),
            bits(&(p_d - last_p)),
            "{kind} e at t_f"
        );
    }
}

#[test]
fn io_delay_0_holds_the_torque_computed_from_the_same_sample() {
    assert_matches_hand_loop(0);
}

#[test]
fn io_delay_1_holds_the_previous_torque_and_zero_first() {
    assert_matches_hand_loop(1);
    // The first period is free motion under gravity: the leg falls from rest.
    let config = config(1);
    let mut sim = ClosedLoop::new(&config, ControllerKind::TJ).unwrap();
    let first = sim.tick().unwrap();
    assert_eq!(sim.applied, Vec3::zeros());
    assert_ne!(first.tau, Vec3::zeros(), "the controller did compute τ_0");
    let mut free = Plant::new(&config.leg, &config.plant, first.q).unwrap();
    free.advance(&Vec3::zeros(), config.control_period).unwrap();
    assert_eq!(sim.sample.q, free.state.q);
    let second = sim.tick().unwrap();
    assert_eq!(sim.applied, first.tau, "τ_0 is held over the second period");
    assert_ne!(second.tau, first.tau);
}

#[test]
fn the_delay_changes_the_trajectory_and_the_energy_counts_the_held_torque() {
    // The two energies differ, so the bit-for-bit energy check above can tell them
    // apart; and a delayed run is a different run.
    for kind in ControllerKind::ALL {
        let hand = hand_run(&config(1), kind, 1);
        assert_ne!(hand.energy_held, hand.energy_commanded, "{kind}");
        let undelayed = hand_run(&config(0), kind, 0);
        assert_ne!(hand.q.last(), undelayed.q.last(), "{kind}");
        assert_eq!(undelayed.energy_held, undelayed.energy_commanded, "{kind}");
    }
}

/// A host that measures the plant itself and applies the FMU's `tau` output one
/// period late (a Jacobi master: the plant gets the output of the step before,
/// zero at first) gives, with io_delay = 1, the embedded run with io_delay = 1.
#[test]
fn a_jacobi_host_of_the_external_port_matches_the_embedded_delay() {
    for kind in ControllerKind::ALL {
        let config = config(1);
        let mut embedded = ClosedLoop::new(&config, kind).unwrap();
        let mut host = embedded.port;
        let mut external =
            ClosedLoop::with_port(&config, kind, |_| Ok(Measured::default())).unwrap();
        let mut output = Vec3::zeros();
        for k in 0..config.ticks() {
            let want = embedded.tick().unwrap();
            external.port.state = host.state;
            let got = external.tick().unwrap();
            assert_eq!(got, want, "{kind} tick {k}");
            host.advance(&output, config.control_period).unwrap();
            output = got.tau;
        }
        assert_eq!(host.state, embedded.port.state, "{kind} at t_f");
        // The external loop observes t_f at the tick after: take it there.
        external.port.state = host.state;
        external.tick().unwrap();
        let (a, b) = (embedded.metrics.summary(), external.metrics.summary());
        assert_eq!(a.rmse, b.rmse, "{kind} RMSE");
        assert_eq!(a.energy.to_bits(), b.energy.to_bits(), "{kind} energy");
    }
}

fn config_from(key: &str, value: i64) -> Result<Config, DeError> {
    Config::deserialize(MapDeserializer::<_, DeError>::new(
        [(key, value)].into_iter(),
    ))
}

#[test]
fn io_delay_outside_0_and_1_is_refused_naming_the_range() {
    for bad in [2, 7] {
        let e = config(bad).validate().unwrap_err().to_string();
        assert!(
            e.contains(&format!("`io_delay` = {bad}")) && e.contains("must lie in [0, 1]"),
            "{e}"
        );
        assert!(ClosedLoop::new(&config(bad), ControllerKind::TJ).is_err());
    }
    // A negative value cannot reach a Config: reading it names the same range.
    let e = config_from("io_delay", -1).unwrap_err().to_string();
    assert!(
        e.contains("`io_delay` = -1") && e.contains("must lie in [0, 1]"),
        "{e}"
    );
    let e = config_from("io_delay", 2).unwrap().validate().unwrap_err();
    assert!(e.to_string().contains("must lie in [0, 1]"), "{e}");
    for good in [0, 1] {
        let c = config_from("io_delay", good).unwrap();
        assert_eq!(i64::from(c.io_delay), good);
        c.validate().unwrap();
    }
    assert_eq!(Config::default().io_delay, 0, "no delay by default");
}
