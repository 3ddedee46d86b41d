//! `quadleg-plant-fmu-files --out DIR`: writes QuadLegPlant's generated files into
//! DIR — `modelDescription.xml` and `documentation/index.html`, and the FMI 3.0
//! FMU's under `fmi3/`, and the integer-enumerations dialect's description under
//! `integer-enumerations/` — for `cargo xtask fmu`.

use std::process::ExitCode;

fn main() -> ExitCode {
    let files = [
        (
            "modelDescription.xml",
            quadleg_plant_fmu::model_description(),
        ),
        (
            "documentation/index.html",
            quadleg_plant_fmu::docs::index_html(),
        ),
    ];
    let info = quadleg_plant_fmu::variables::info();
    let fmi3 = quadleg_fmi::fmi3::files(info);
    let dialect = quadleg_fmi::fmi2::dialect_files(info);
    quadleg_fmi::generated::write(
        "quadleg-plant-fmu-files",
        files.into_iter().chain(fmi3).chain(dialect),
    )
}
