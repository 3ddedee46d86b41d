//! The whole real-time loop on a simulated clock: the FMU (through its C ABI, with
//! plant = external) stepped on each state the real-time plant's logic publishes,
//! its torque latched as the command for that period. When every command is on
//! time, the numbers equal the embedded loop's bit for bit.

use quadleg_core::port::PlantMode;
use quadleg_core::{ClosedLoop, Config, ControllerKind};
use quadleg_fmi::Enumeration;
use quadleg_leg::leg::nominal_initial_joints;
use quadleg_leg::{Leg, PlantConfig};
use quadleg_msgs::{JointCommand, REALTIME_VERSION};
use quadleg_plant::realtime::{Driver, Settings};
use quadleg_testkit::host::{Instance, vr};

const T: f64 = 1e-3;

fn vrs(names: &[&str]) -> Vec<u32> {
    names.iter().map(|n| vr(n)).collect()
}

#[test]
fn on_time_real_time_runs_equal_the_embedded_runs_bit_for_bit() {
    let config = Config::default();
    let n = config.ticks();
    let inputs = vrs(&[
        "q_meas[1]",
        "q_meas[2]",
        "q_meas[3]",
        "qd_meas[1]",
        "qd_meas[2]",
        "qd_meas[3]",
    ]);
    let tau_vr = vrs(&["tau[1]", "tau[2]", "tau[3]"]);
    let metrics_vr = vrs(&["rmse[1]", "rmse[2]", "rmse[3]", "rmse_norm", "energy"]);
    for kind in [ControllerKind::SMC, ControllerKind::TJ, ControllerKind::ATJ] {
        let mut embedded = ClosedLoop::new(&config, kind).unwrap();
        let fmu = Instance::new(&format!("sim-{kind}")).unwrap();
        fmu.set_integer("controller", kind.code()).unwrap();
        fmu.set_integer("plant", PlantMode::External.code())
            .unwrap();
        let fmu = fmu.start().unwrap();
        let leg = Leg::default();
        let mut plant = Driver::new(
            &leg,
            &PlantConfig::default(),
            nominal_initial_joints(&leg).unwrap(),
            Settings::with_period(T),
        )
        .unwrap();
        for k in 0..=n {
            let s = plant.state(0, 0);
            assert_eq!(s.k, k);
            let meas = [s.q[0], s.q[1], s.q[2], s.qd[0], s.qd[1], s.qd[2]];
            fmu.set_reals(&inputs, &meas).unwrap();
            fmu.do_step(s.t, T).unwrap();
            if k == n {
                break; // t_f: this step only observed the last state.
            }
            let mut tau = [0.0; 3];
            fmu.get_reals(&tau_vr, &mut tau).unwrap();
            let want = embedded.tick().unwrap().tau;
            assert_eq!(tau, <[f64; 3]>::from(want), "{kind} tick {k}");
            let command = JointCommand {
                version: REALTIME_VERSION,
                k,
                tau,
                ..JointCommand::default()
            };
            plant.close_period(Some(&command)).unwrap();
        }
        let mut m = [0.0; 5];
        fmu.get_reals(&metrics_vr, &mut m).unwrap();
        let e = embedded.metrics.summary();
        assert_eq!(
            m,
            [e.rmse.x, e.rmse.y, e.rmse.z, e.rmse_norm, e.energy],
            "{kind} at t_f"
        );
        assert_eq!(plant.counts().misses, 0);
    }
}
