//! The README shows the study's drawing of the leg from a tracked copy,
//! `docs/figures/leg_nominal.png`: it must be the picture the study draws.
//! `cargo xtask generate` (or `QUADLEG_REGENERATE=1` on this test) rewrites a
//! stale copy.

use std::fs;
use std::path::Path;

use quadleg_study::ControllerKind;
use quadleg_study::study::figures::leg_figure;
use quadleg_study::study::scenario::Case;
use quadleg_study::study::{Scenario, run_case};

const TRACKED: &str = "docs/figures/leg_nominal.png";

#[test]
fn the_readmes_leg_picture_is_current() {
    // The run the study draws: ATJ's nominal run of the paper's scenario.
    let scenario = Scenario::paper();
    let case = Case {
        deviation_mm: scenario.nominal_deviation_mm,
        mass_uncertainty: 0.0,
    };
    let run = run_case(&scenario, ControllerKind::ATJ, &case, true).unwrap();
    let figure = leg_figure(&run, &scenario.model.leg);
    let dir = std::env::temp_dir().join(format!("quadleg-test-leg-{}", std::process::id()));
    fs::create_dir_all(&dir).unwrap();
    figure.save(&dir).unwrap();
    let drawn = fs::read(dir.join(format!("{}.png", figure.stem))).unwrap();
    fs::remove_dir_all(&dir).unwrap();

    let file = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .join(TRACKED);
    let tracked = fs::read(&file).unwrap_or_default();
    if std::env::var_os("QUADLEG_REGENERATE").is_some() {
        if tracked != drawn {
            fs::write(&file, &drawn).unwrap();
            eprintln!("regenerated {TRACKED}");
        }
        return;
    }
    assert!(
        tracked == drawn,
        "{TRACKED} is stale: run `cargo xtask generate` and commit it"
    );
}
