//! The batched plant's lanes are the scalar plant's bits, on both kernels.

use quadleg_leg::batch::{Batch, Kernel};
use quadleg_leg::{Error, Leg, Plant, PlantConfig, State, Vec3, kinematics};

fn plant(u: f64, deviation: f64) -> Plant {
    let leg = Leg::default();
    let q0 = kinematics::ik(&leg, &Vec3::new(-0.63 + deviation, 0.124, -0.112)).unwrap();
    let config = PlantConfig {
        substeps: 10,
        mass_uncertainty: u,
    };
    Plant::new(&leg, &config, q0).unwrap()
}

fn bits(s: &State) -> Vec<u64> {
    s.q.iter().chain(s.qd.iter()).map(|x| x.to_bits()).collect()
}

/// Torques that swing the leg hard, different per lane and per period.
fn torque(lane: usize, k: usize) -> Vec3 {
    let t = k as f64 * 1e-3;
    let a = 0.4 + 0.3 * lane as f64;
    Vec3::new(
        a * (7.0 * t).sin(),
        -a * (5.0 * t).cos(),
        0.5 * a * (11.0 * t).sin(),
    )
}

fn lanes_equal_scalar(kernel: Kernel) {
    let mut scalar: Vec<Plant> = [(0.0, 0.0), (0.25, 0.01), (-0.3, -0.02), (0.5, 0.005)]
        .into_iter()
        .map(|(u, d)| plant(u, d))
        .collect();
    let mut batch = Batch::new(&scalar, kernel);
    for k in 0..2000 {
        let tau: [Vec3; 4] = std::array::from_fn(|i| torque(i, k));
        let got = batch.advance(tau.map(Some), [1e-3; 4]);
        for i in 0..4 {
            let want = scalar[i].advance(&tau[i], 1e-3).unwrap();
            let got = got[i]
                .clone()
                .expect("a lane with a torque reports")
                .unwrap();
            assert_eq!(bits(&got), bits(&want), "{kernel:?}, lane {i}, period {k}");
        }
    }
}

#[test]
fn every_lane_is_the_scalar_plant_bit_for_bit_on_the_portable_kernel() {
    lanes_equal_scalar(Kernel::Portable);
}

#[test]
fn every_lane_is_the_scalar_plant_bit_for_bit_on_the_detected_kernel() {
    lanes_equal_scalar(Kernel::detect());
}

#[test]
fn a_failing_lane_gets_the_scalar_error_and_leaves_the_others_alone() {
    for kernel in [Kernel::Portable, Kernel::detect()] {
        let plants = [
            plant(0.0, 0.0),
            plant(0.1, 0.0),
            plant(0.2, 0.0),
            plant(0.3, 0.0),
        ];
        let mut scalar = plants;
        let mut batch = Batch::new(&plants, kernel);
        // Lane 0: a NaN torque, refused before it steps. Lane 1: a torque so
        // large that the state overflows. Lane 2: no torque, so it waits.
        let tau = [
            Some(Vec3::new(f64::NAN, 0.0, 0.0)),
            Some(Vec3::new(1e300, -1e300, 1e300)),
            None,
            Some(Vec3::new(0.1, 0.2, 0.3)),
        ];
        let got = batch.advance(tau, [1e-3; 4]);
        for i in [0, 1, 3] {
            let want = scalar[i].advance(&tau[i].unwrap(), 1e-3);
            // As text: the refused torque's NaN is not equal to itself.
            assert_eq!(
                format!("{:?}", got[i]),
                format!("{:?}", Some(want)),
                "{kernel:?} lane {i}"
            );
            assert_eq!(bits(&batch.plant(i).state), bits(&scalar[i].state));
        }
        assert!(matches!(got[0], Some(Err(Error::InvalidParameter { .. }))));
        assert!(matches!(got[1], Some(Err(Error::Diverged(_)))));
        assert_eq!(got[2], None);
        assert_eq!(bits(&batch.plant(2).state), bits(&plants[2].state));
        // The lanes that failed stay where they were, so the batch goes on.
        let next = batch.advance([Some(Vec3::zeros()); 4], [1e-3; 4]);
        for (i, r) in next.iter().enumerate() {
            let want = scalar[i].advance(&Vec3::zeros(), 1e-3).unwrap();
            assert_eq!(bits(r.as_ref().unwrap().as_ref().unwrap()), bits(&want));
        }
    }
}

#[test]
fn a_batch_of_one_is_that_plant() {
    let mut one = plant(0.2, 0.01);
    let mut batch = Batch::new(&[one], Kernel::detect());
    for k in 0..100 {
        let tau = torque(1, k);
        let got = batch.advance([Some(tau), None, None, None], [2e-3; 4]);
        let want = one.advance(&tau, 2e-3).unwrap();
        assert_eq!(
            bits(got[0].as_ref().unwrap().as_ref().unwrap()),
            bits(&want)
        );
    }
}
