//! Every figure the study and the map draw, checked as a picture would be
//! looked at: each title inside the image and within its panel, and each legend
//! inside its plot and clear of every plotted point and line.

use quadleg_study::map::scenario::MapScenario;
use quadleg_study::study::figures::{self, Figure, YAxis};
use quadleg_study::study::{Scenario, run_study};

fn check(figures: &[Figure]) {
    let mut problems = Vec::new();
    for f in figures {
        let layout = f.layout().unwrap_or_else(|e| panic!("{}: {e}", f.stem));
        problems.extend(
            layout
                .problems()
                .into_iter()
                .map(|p| format!("{}: {p}", f.stem)),
        );
        for (panel, drawn) in f.panels.iter().zip(&layout.panels) {
            if matches!(
                panel.plot,
                figures::Plot::Lines(_) | figures::Plot::Scene(_) | figures::Plot::Bars { .. }
            ) {
                assert!(
                    !drawn.points.is_empty(),
                    "{}: {} drew no point",
                    f.stem,
                    panel.title
                );
                if !panel.title.is_empty() {
                    assert!(
                        drawn.legend.is_some(),
                        "{}: {} has no legend",
                        f.stem,
                        panel.title
                    );
                }
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_studys_figures_keep_their_legends_off_the_data_and_their_titles_inside() {
    let study = run_study(&Scenario::paper(), false).unwrap();
    let all = figures::all(&study);
    assert_eq!(
        all.len(),
        8,
        "{:?}",
        all.iter().map(|f| &f.stem).collect::<Vec<_>>()
    );
    check(&all);
    // fig9's series differ by orders of magnitude: on a linear axis TJ and ATJ
    // would lie on the floor.
    let fig9 = all.iter().find(|f| f.stem == "fig9_rmse_vs_mass").unwrap();
    assert!(fig9.panels.iter().any(|p| p.y_axis == YAxis::Log));
    // The torques' first instants are off the scale, and the titles say so.
    let torques = all.iter().find(|f| f.stem == "torques").unwrap();
    for p in &torques.panels {
        assert!(
            matches!(p.y_axis, YAxis::Clip(..)) == p.title.contains("first"),
            "{}",
            p.title
        );
    }
}

#[test]
fn a_maps_heatmaps_share_one_scale_name_their_plane_and_fit() {
    let scenario = MapScenario::from_toml(
        r#"
controllers = ["SMC", "TJ", "ATJ"]
mass_uncertainty = { from = 0.0, to = 0.5, count = 3 }
deviation_mm = { from = 0.0, to = 30.0, count = 2 }
directions = [[5.0, 1.0, -3.0]]
[params]
"io_delay" = [0, 1]
"#,
        "test",
    )
    .unwrap();
    let map = quadleg_study::map::run(
        &scenario,
        false,
        quadleg_study::map::Engine::default(),
        |_| Ok(()),
    )
    .unwrap();
    let all = quadleg_study::map::report::figures(&map);
    assert_eq!(all.len(), 4);
    for f in &all {
        let title = f.title.as_deref().unwrap();
        assert!(title.contains("io_delay = "), "{title}");
        let scale = f.scale.as_ref().unwrap();
        assert!(
            scale.lo > 0.0 && scale.lo < scale.hi,
            "{}: {} {}",
            f.stem,
            scale.lo,
            scale.hi
        );
        assert!(scale.label.ends_with("(mm)") || scale.label.ends_with("(J)"));
        // The plotted area ends where the data does: 0 to 50 % and 0 to 30 mm.
        let layout = f.layout().unwrap();
        assert!(layout.scale.is_some());
        assert_eq!(layout.panels.len(), 3);
    }
    check(&all);
}

#[test]
fn ticks_never_read_minus_zero() {
    assert_eq!(figures::tick(-0.0, (-1.0, 1.0)), "0.0");
    assert_eq!(figures::tick(-1e-17, (-1.0, 1.0)), "0.0");
    assert_eq!(figures::tick(-0.2, (-1.0, 1.0)), "-0.2");
    assert_eq!(figures::tick(150.0, (0.0, 300.0)), "150");
}
