//! The committed `docs/ipc.md` tables and `python/quadleg_ipc.py` are what
//! `quadleg-msgs` generates. `cargo xtask generate` (or
//! `QUADLEG_REGENERATE=1` on this test) rewrites stale copies.

use std::path::Path;

use quadleg_gen::ipc;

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
fn the_python_module_is_current() {
    current("python/quadleg_ipc.py", &ipc::python_module());
}

#[test]
fn the_tables_in_ipc_md_are_current() {
    let committed = std::fs::read_to_string(root().join("docs/ipc.md")).unwrap();
    current("docs/ipc.md", &ipc::with_tables(&committed).unwrap());
}
