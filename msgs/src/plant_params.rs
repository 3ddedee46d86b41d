//! The leg's physical parameters, inside a CONFIGURE request.

use crate::layout::{Element, Scalar, Value};

crate::message! {
    /// The leg's physical parameters, as the plant needs them (nominal values; the
    /// plant applies `mass_uncertainty` itself).
    #[type_name("quadleg::PlantParams.v1")]
    #[direction("")]
    pub struct PlantParams {
        /// link masses, kg (nominal)
        pub mass: [f64; 3],
        /// link lengths, m
        pub length: [f64; 3],
        /// joint-to-COM distances, m
        pub com: [f64; 3],
        /// transverse inertias, kg·m²
        pub inertia: [f64; 3],
        /// gravity in the base frame (x up), m/s²
        pub gravity: [f64; 3],
        /// u: the plant uses masses and inertias × (1 + u); > −1
        pub mass_uncertainty: f64,
        /// RK4 substeps per step, 1 to 100
        pub substeps: u32,
        /// 0 (not checked)
        pub reserved: u32,
    }
}

impl Element for PlantParams {
    const SCALAR: Scalar = Scalar::Params;
    const COUNT: usize = 1;

    fn write_le(&self, out: &mut Vec<u8>) {
        PlantParams::write_le(self, out);
    }

    fn value(&self) -> Value<'_> {
        Value::Nested
    }
}

const _: () = assert!(size_of::<PlantParams>() == 136);
