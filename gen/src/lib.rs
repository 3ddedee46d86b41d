//! Every file quadleg generates from its one definitions, kept out of the
//! libraries they describe: the leg's URDF (from `quadleg-leg`), and the Python
//! module and `docs/ipc.md` tables of the shared-memory contract (from
//! `quadleg-msgs`). `cargo xtask generate` writes them; a test per file fails
//! when the committed copy is stale.

pub mod ipc;
pub mod urdf;
