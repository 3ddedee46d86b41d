//! Every file quadleg generates from its one definitions, kept out of the
//! libraries they describe: the leg's URDF (from `quadleg-leg`), the Python
//! module and `docs/ipc.md` tables of the shared-memory contract (from
//! `quadleg-msgs`), and, through the binaries `quadleg-fmu-files` and
//! `quadleg-plant-fmu-files`, each FMU's description files (from its model's
//! variable table). `cargo xtask generate` and `cargo xtask fmu` write them; a
//! test per file fails when the committed copy is stale.

pub mod ipc;
pub mod urdf;
