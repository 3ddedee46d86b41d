//! The message layouts are written once, in Rust: the rows of `ipc::layout` tile
//! each struct exactly, and the committed `docs/ipc.md` tables and
//! `python/quadleg_ipc.py` are what they generate. `cargo xtask generate` (or
//! `QUADLEG_REGENERATE=1` on this test) rewrites stale copies.

use std::path::Path;

use quadleg_plant::ipc::layout::{self, MESSAGES};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap()
}

/// Compares a committed copy with what it should be, or rewrites it.
fn current(path: &str, generated: &str) {
    let file = root().join(path);
    let committed = std::fs::read_to_string(&file).unwrap_or_default();
    if std::env::var_os("QUADLEG_REGENERATE").is_some() {
        if committed != generated {
            std::fs::write(&file, generated).unwrap();
            eprintln!("regenerated {path}");
        }
        return;
    }
    assert!(
        committed == generated,
        "{path} is stale: run `cargo xtask generate` and commit it"
    );
}

#[test]
fn the_rows_tile_every_message() {
    for m in MESSAGES {
        m.check().unwrap();
    }
    assert_eq!(
        layout::TELEMETRY.struct_format(),
        "<IIQQd3d3d3d3d3d3d3d3d3ddd"
    );
}

#[test]
fn the_python_module_is_current() {
    current("python/quadleg_ipc.py", &layout::python_module());
}

#[test]
fn the_tables_in_ipc_md_are_current() {
    let committed = std::fs::read_to_string(root().join("docs/ipc.md")).unwrap();
    current("docs/ipc.md", &layout::with_tables(&committed).unwrap());
}

/// `Telemetry::from_outputs` puts each of `fmu_outputs()` where the layout's row
/// says, so a host that publishes an FMU's telemetry writes the documented record.
#[test]
fn telemetry_from_outputs_follows_the_layout() {
    use quadleg_plant::ipc::Telemetry;
    use quadleg_plant::ipc::layout::TELEMETRY;
    use quadleg_plant::ipc::telemetry::{OUTPUT_VALUES, fmu_outputs};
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
    let q = TELEMETRY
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
