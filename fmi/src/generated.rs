//! The one thing a model's generator binary does: `<tool> --out DIR` writes each
//! generated file (a relative path and its text) under DIR, for `cargo xtask fmu`.
//! The models build their texts; this writes them, so no model library does I/O.

use std::path::PathBuf;
use std::process::ExitCode;

/// The body of an FMU crate's file generator, `<tool> --out DIR`: writes each
/// (relative path, text) under DIR for `cargo xtask fmu`.
pub fn write(tool: &str, files: impl IntoIterator<Item = (&'static str, String)>) -> ExitCode {
    let mut args = std::env::args().skip(1);
    let out = match (args.next().as_deref(), args.next(), args.next()) {
        (Some("--out"), Some(dir), None) => PathBuf::from(dir),
        _ => {
            eprintln!("usage: {tool} --out DIR");
            return ExitCode::FAILURE;
        }
    };
    for (name, text) in files {
        let path = out.join(name);
        let written = path
            .parent()
            .map_or(Ok(()), std::fs::create_dir_all)
            .and_then(|()| std::fs::write(&path, text));
        if let Err(e) = written {
            eprintln!("{tool}: cannot write {}: {e}", path.display());
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
