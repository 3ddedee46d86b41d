//! The plant FMU's model against the embedded loop, and its description.

use quadleg_core::config::Config;
use quadleg_core::port::{Advanced, PlantPort};
use quadleg_core::{ClosedLoop, ControllerKind, Error};
use quadleg_fmi::{Log, Model};
use quadleg_leg::{State, Vec3};
use quadleg_plant_fmu::LegPlant;

/// The plant FMU's model as a plant port: the torque is its input, one period
/// its communication step, and the measurement its outputs.
#[derive(Clone)]
struct Fmu(LegPlant);

impl PlantPort for Fmu {
    fn measure(&self) -> State {
        let p = self.0.plant.as_ref().expect("initialized");
        p.state
    }

    fn advance(&mut self, tau: &Vec3, period: f64) -> Result<Advanced, Error> {
        self.0.tau = *tau;
        self.0
            .do_step(0.0, period, &mut Log::default())
            .map_err(|e| Error::Config(e.message))?;
        Ok(Advanced::Measured)
    }
}

fn fmu(config: &Config) -> Fmu {
    let mut m = LegPlant::new();
    m.config = config.clone();
    m.exit_initialization(&mut Log::default()).unwrap();
    Fmu(m)
}

#[test]
fn the_plant_fmu_closes_the_embedded_loop_bit_for_bit() {
    let mut config = Config::default();
    config.plant.mass_uncertainty = 0.25;
    for kind in [ControllerKind::SMC, ControllerKind::TJ, ControllerKind::ATJ] {
        let mut embedded = ClosedLoop::new(&config, kind).unwrap();
        let mut wired = ClosedLoop::with_port(&config, kind, |c| Ok(fmu(c))).unwrap();
        for _ in 0..config.ticks() {
            let a = embedded.tick().unwrap();
            let b = wired.tick().unwrap();
            assert_eq!(a, b, "{kind:?} at k = {}", a.k);
        }
        assert_eq!(embedded.metrics.summary(), wired.metrics.summary());
    }
}

#[test]
fn a_long_step_is_whole_periods_of_one_held_torque() {
    let config = Config::default();
    let mut one = fmu(&config);
    let mut many = fmu(&config);
    let tau = Vec3::new(0.3, -0.2, 0.1);
    one.0.tau = tau;
    one.0.do_step(0.0, 5e-3, &mut Log::default()).unwrap();
    for _ in 0..5 {
        many.advance(&tau, 1e-3).unwrap();
    }
    assert_eq!(one.measure(), many.measure());
    let e = one.0.do_step(0.0, 2.5e-3, &mut Log::default()).unwrap_err();
    assert!(e.message.contains("whole multiple"), "{}", e.message);
    let e = one.0.do_step(0.0, 1e300, &mut Log::default()).unwrap_err();
    assert!(e.message.contains("max_step_ticks"), "{}", e.message);
}

#[test]
fn a_failed_step_leaves_the_state_as_it_was() {
    let mut m = fmu(&Config::default());
    let before = m.measure();
    m.0.tau = Vec3::new(f64::NAN, 0.0, 0.0);
    assert!(m.0.do_step(0.0, 1e-3, &mut Log::default()).is_err());
    assert_eq!(m.measure(), before);
}

#[test]
fn every_parameter_the_plant_reads_comes_from_the_parameter_table() {
    let info = LegPlant::info();
    for key in quadleg_plant_fmu::variables::PARAMETERS {
        let p = quadleg_core::config::params::Param::by_key(key);
        for name in p.fmi_names() {
            assert!(
                info.variables.iter().any(|v| v.name == name),
                "`{name}` missing"
            );
        }
    }
    let xml = quadleg_plant_fmu::model_description();
    for name in [
        "tau[1]",
        "q[3]",
        "qd[2]",
        "p[1]",
        "deviation[1]",
        "max_step_ticks",
    ] {
        assert!(xml.contains(&format!("name=\"{name}\"")), "{name}");
    }
}
