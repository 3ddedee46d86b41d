//! `quadleg-fmu-files --out DIR`: writes the FMU's generated files into DIR —
//! `modelDescription.xml`, `documentation/index.html` and `parameters.md`, and the
//! FMI 3.0 FMU's under `fmi3/` — for `cargo xtask fmu`, which packages them
//! without building the study.

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let out = match (args.next().as_deref(), args.next(), args.next()) {
        (Some("--out"), Some(dir), None) => PathBuf::from(dir),
        _ => {
            eprintln!("usage: quadleg-fmu-files --out DIR");
            return ExitCode::FAILURE;
        }
    };
    let files = [
        ("modelDescription.xml", quadleg::model::model_description()),
        (
            "documentation/index.html",
            quadleg::model::docs::index_html(),
        ),
        ("parameters.md", quadleg::config::params::markdown()),
    ];
    // The FMI 3.0 FMU's files, under fmi3/.
    let fmi3 = quadleg_fmi::fmi3::files(quadleg::model::variables::info());
    for (name, text) in files.into_iter().chain(fmi3) {
        let path = out.join(name);
        let written = path
            .parent()
            .map_or(Ok(()), std::fs::create_dir_all)
            .and_then(|()| std::fs::write(&path, text));
        if let Err(e) = written {
            eprintln!("quadleg-fmu-files: cannot write {}: {e}", path.display());
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
