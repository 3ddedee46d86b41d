//! The plant through the FMI 3.0 layer: its tracked description is the generated
//! one, and its vectors are arrays.

use quadleg_fmi::Model;
use quadleg_fmi::fmi3;
use quadleg_plant_fmu::LegPlant;

#[test]
fn the_tracked_fmi3_description_is_generated_from_the_table() {
    let shipped = include_str!("../../modelDescription/fmi3/QuadLegPlant.xml");
    assert!(
        shipped == fmi3::model_description(LegPlant::info()),
        "modelDescription/fmi3/QuadLegPlant.xml is stale: run `cargo xtask fmu` and commit it"
    );
    let md = fmi3::xml::parse(shipped).unwrap();
    let arrays: Vec<(&str, u32, u64)> = md
        .model_variables
        .variables
        .iter()
        .map(|v| v.attributes())
        .filter(|a| a.len > 1)
        .map(|a| (a.name, a.value_reference, a.len))
        .take(4)
        .collect();
    assert_eq!(
        arrays,
        [("tau", 1, 3), ("q", 2, 3), ("qd", 3, 3), ("p", 4, 3)],
        "the wiring's ends are arrays, numbered from 1 after time"
    );
}
