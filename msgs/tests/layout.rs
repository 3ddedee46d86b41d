//! Every message is written once, in `quadleg-msgs`: its layout rows come from
//! the struct (offsets, types) and its doc comments (meanings), and they tile the
//! struct exactly.

use quadleg_msgs::telemetry::{OUTPUT_VALUES, fmu_outputs};
use quadleg_msgs::{JointState, Layout, MESSAGES, PlantParams, Telemetry};

#[test]
fn the_rows_tile_every_message() {
    for m in MESSAGES {
        m.check().unwrap();
    }
    assert_eq!(
        Telemetry::LAYOUT.struct_format(),
        "<IIQQd3d3d3d3d3d3d3d3d3ddd"
    );
}

#[test]
fn the_meanings_are_the_fields_doc_comments() {
    for m in MESSAGES {
        for f in m.fields {
            assert!(
                !f.meaning.is_empty(),
                "{}.{} has no doc comment",
                m.name,
                f.name
            );
            assert_eq!(f.meaning, f.meaning.trim(), "{}.{}", m.name, f.name);
        }
    }
    let row = |m: &'static quadleg_msgs::Message, name: &str| {
        m.fields.iter().find(|f| f.name == name).unwrap()
    };
    assert_eq!(row(&Telemetry::LAYOUT, "rmse_norm").meaning, "its norm, m");
    assert_eq!(
        row(&PlantParams::LAYOUT, "substeps").meaning,
        "RK4 substeps per step, 1 to 100"
    );
    let k = row(&JointState::LAYOUT, "k");
    assert_eq!((k.offset, k.count), (8, 1));
    assert!(PlantParams::LAYOUT.is_nested() && !Telemetry::LAYOUT.is_nested());
}

/// `Telemetry::from_outputs` puts each of `fmu_outputs()` where the layout's row
/// says, so a host that publishes an FMU's telemetry writes the documented record.
#[test]
fn telemetry_from_outputs_follows_the_layout() {
    let names = fmu_outputs();
    assert_eq!(names.len(), OUTPUT_VALUES);
    assert_eq!((names[0].as_str(), names[28].as_str()), ("q[1]", "energy"));
    assert_eq!(names[18], "Kp[1]", "the FMU's name for the gains");
    let values: [f64; OUTPUT_VALUES] = std::array::from_fn(|i| i as f64 + 0.5);
    let t = Telemetry::from_outputs(3, 7, 0.25, &values);
    // SAFETY: Telemetry is repr(C) plain numbers; reading its bytes is sound.
    let bytes: &[u8] = unsafe {
        std::slice::from_raw_parts(
            (&t as *const Telemetry).cast::<u8>(),
            size_of::<Telemetry>(),
        )
    };
    let q = Telemetry::LAYOUT
        .fields
        .iter()
        .find(|f| f.name == "q")
        .unwrap()
        .offset;
    for (i, v) in values.iter().enumerate() {
        let at = q + 8 * i;
        assert_eq!(
            f64::from_le_bytes(bytes[at..at + 8].try_into().unwrap()),
            *v,
            "{}",
            names[i]
        );
    }
    assert_eq!((t.controller, t.tick, t.t), (3, 7, 0.25));
}

/// `write_le` writes each field at its row's offset, little endian: on this
/// little-endian host, the struct's own bytes.
#[test]
fn write_le_is_the_documented_layout() {
    let mut t = Telemetry {
        version: 1,
        controller: 2,
        seq: 3,
        tick: 4,
        ..Telemetry::default()
    };
    let mut x = 0.5;
    t.for_each_f64_mut(|_, v| {
        for e in v {
            *e = x;
            x += 1.0;
        }
    });
    let mut out = Vec::new();
    t.write_le(&mut out);
    assert_eq!(out.len(), Telemetry::LAYOUT.size);
    for f in Telemetry::LAYOUT.fields {
        let at = f.offset;
        match f.name {
            "version" => assert_eq!(&out[at..at + 4], &1u32.to_le_bytes()),
            "tick" => assert_eq!(&out[at..at + 8], &4u64.to_le_bytes()),
            "energy" => assert_eq!(&out[at..at + 8], &t.energy.to_le_bytes()),
            _ => {}
        }
    }
    assert_eq!(t.energy, 29.5, "t, then 29 outputs");
    let mut params = Vec::new();
    PlantParams {
        substeps: 7,
        ..PlantParams::default()
    }
    .write_le(&mut params);
    assert_eq!(params.len(), 136);
    assert_eq!(&params[128..132], &7u32.to_le_bytes());
}
