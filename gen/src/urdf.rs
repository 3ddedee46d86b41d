//! The leg's URDF as text, written from [`robot`] (`quadleg_leg::urdf`, built
//! from the one `Leg` definition) with quick-xml, so every attribute is escaped
//! and every number is written by Rust's shortest round-trip formatting: the file
//! holds the model's doubles exactly. `urdf/quadleg_leg.urdf` is [`urdf`]'s
//! output for the nominal leg; a test (`gen/tests/urdf.rs`) fails when that copy
//! is stale, and `cargo xtask generate` rewrites it.

use serde::Serialize;

use quadleg_leg::Leg;
pub use quadleg_leg::urdf::*;

/// The leg as URDF text: the XML declaration, a note that it is generated, and
/// the robot, indented by two spaces.
pub fn urdf(leg: &Leg) -> String {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    robot(leg)
        .serialize(ser)
        .expect("a robot of strings and numbers always serialises");
    format!(
        "<?xml version=\"1.0\"?>\n\
         <!-- Generated from quadleg's Leg (leg/src/leg.rs) by gen/src/urdf.rs: do not edit;\n     \
         `cargo xtask generate` rewrites it. Frames: docs/model.md §1; see docs/visualize.md. -->\n\
         {body}\n"
    )
}

/// Reads a URDF written by [`urdf`] back into its structs.
pub fn parse(text: &str) -> Result<Robot, String> {
    quick_xml::de::from_str(text).map_err(|e| e.to_string())
}
