//! `quadleg-fmu-files --out DIR`: writes the FMU's generated files into DIR —
//! `modelDescription.xml`, `documentation/index.html` and `parameters.md`, and the
//! FMI 3.0 FMU's under `fmi3/`, and the description in the integer-enumerations
//! dialect for the SSP package under `integer-enumerations/` — for `cargo xtask fmu`, which packages them
//! without building the study.

use std::process::ExitCode;

fn main() -> ExitCode {
    let files = [
        ("modelDescription.xml", quadleg::model::model_description()),
        (
            "documentation/index.html",
            quadleg::model::docs::index_html(),
        ),
        ("parameters.md", quadleg::config::params::markdown()),
    ];
    let info = quadleg::model::variables::info();
    let fmi3 = quadleg_fmi::fmi3::files(info);
    let dialect = quadleg_fmi::fmi2::dialect_files(info);
    quadleg_fmi::generated::write(
        "quadleg-fmu-files",
        files.into_iter().chain(fmi3).chain(dialect),
    )
}
