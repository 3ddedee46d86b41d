//! `quadleg-plant-fmu-files --out DIR`: writes QuadLegPlant's generated files into
//! DIR — `modelDescription.xml` and `documentation/index.html`, and the FMI 3.0
//! FMU's under `fmi3/` — for `cargo xtask fmu`.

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
    let fmi3 = quadleg_fmi::fmi3::files(quadleg_plant_fmu::variables::info());
    quadleg_core::fmu::write_generated("quadleg-plant-fmu-files", files.into_iter().chain(fmi3))
}
