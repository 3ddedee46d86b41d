//! `quadleg map`: a grid point is the study's run, the bisection agrees with a
//! dense scan, a diverging or failing run is a row, and bad grids are refused.

use quadleg_study::ControllerKind;
use quadleg_study::map::{self, Found, MapScenario, Status, boundary::Kept};
use quadleg_study::study::{Scenario, run_case, scenario::Case};

fn map(text: &str) -> MapScenario {
    MapScenario::from_toml(text, "test").unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_grid_point_is_the_study_run_at_that_point() {
    // Along x, 20 mm is exactly (20, 0, 0) mm, a deviation the study can run too.
    let m = map(r#"
        controllers = ["SMC", "TJ", "ATJ"]
        mass_uncertainty = [0.0, 0.15]
        deviation_mm = [20.0]
        directions = [[2.0, 0.0, 0.0]]
        [fixed]
        "atj.omega_n" = 80.0
    "#);
    let mut study = Scenario::paper();
    study.model.atj.omega_n = 80.0;
    let rows = map::rows(&m, 0..m.len() as u64).unwrap();
    assert_eq!(rows.len(), 6);
    for row in rows {
        let p = &row.point;
        assert_eq!(p.deviation_m, [0.02, 0.0, 0.0]);
        let case = Case {
            deviation_mm: [20.0, 0.0, 0.0],
            mass_uncertainty: p.mass_uncertainty,
        };
        let r = run_case(&study, p.controller, &case, false).unwrap().record;
        assert_eq!(row.status, Status::Ok);
        let o = row.outcome;
        // Bit for bit: the same closed loop, the same summary.
        assert_eq!(o.rmse, r.rmse, "{}", p.controller);
        assert_eq!(o.rmse_norm, r.rmse_norm);
        assert_eq!(o.energy, r.energy);
        assert_eq!(o.overshoot, r.overshoot);
        assert_eq!(o.peak_torque, r.peak_torque);
    }
}

#[test]
fn the_boundary_reference_is_the_study_nominal_run() {
    let m = map(r#"
        controllers = ["TJ"]
        mass_uncertainty = [0.0]
        deviation_mm = [1.0]
        directions = [[1.0, 0.0, 0.0]]
    "#);
    let reference = m.reference(&m.point(0));
    let row = map::row::run_point(&m, &m.base_config().unwrap(), reference);
    let study = Scenario::paper();
    let case = Case {
        deviation_mm: study.nominal_deviation_mm,
        mass_uncertainty: 0.0,
    };
    let nominal = run_case(&study, ControllerKind::TJ, &case, false)
        .unwrap()
        .record;
    assert_eq!(row.outcome.rmse_norm, nominal.rmse_norm);
}

#[test]
fn the_bisection_agrees_with_a_dense_scan() {
    let m = map(r#"
        controllers = ["SMC"]
        mass_uncertainty = { from = 0.0, to = 0.3, count = 5 }
        deviation_mm = [15.0]
        directions = [[5.0, 1.0, -3.0]]
    "#);
    let result = map::run(&m, false, map::Engine::default(), |_| Ok(())).unwrap();
    let [b] = &result.boundaries[..] else {
        panic!("one line")
    };
    assert_eq!(b.found, Found::Crossed);
    assert!(b.above - b.below <= 0.001, "{b:?}");
    // Every 0.05 % over the grid's bracket [0.15, 0.225]: the first run past the
    // limit lies in the bisection's last bracket.
    let step = 0.0005;
    let dense = format!(
        r#"
        controllers = ["SMC"]
        mass_uncertainty = {{ from = 0.15, to = 0.225, count = {} }}
        deviation_mm = [15.0]
        directions = [[5.0, 1.0, -3.0]]
        "#,
        (0.075 / step) as usize + 1
    );
    let dense = map(&dense);
    let rows = map::rows(&dense, 0..dense.len() as u64).unwrap();
    let first = rows
        .iter()
        .find(|r| Kept::of(r).exceeds(b.limit))
        .expect("the dense scan crosses the limit")
        .point
        .mass_uncertainty;
    assert!(
        first > b.below - 1e-12 && first <= b.above + step,
        "dense scan crosses at {first}, bisection brackets ({}, {}]",
        b.below,
        b.above
    );
    let last_within = rows
        .iter()
        .filter(|r| r.point.mass_uncertainty < first)
        .all(|r| !Kept::of(r).exceeds(b.limit));
    assert!(last_within, "the dense scan is monotone below its crossing");
}

#[test]
fn a_diverging_or_unreachable_run_is_a_row_not_an_error() {
    let m = map(r#"
        controllers = ["ATJ"]
        mass_uncertainty = [0.0]
        deviation_mm = [15.0, 2000.0]
        directions = [[5.0, 1.0, -3.0]]
        [params]
        control_period = [0.001, 0.01]
    "#);
    let dir = std::env::temp_dir().join(format!("quadleg-map-test-{}", std::process::id()));
    let result = map::run_to(&m, &dir, false, map::Engine::default(), None).unwrap();
    let status: Vec<Status> = result.kept.iter().map(|k: &Kept| k.status).collect();
    assert_eq!(
        status,
        [Status::Ok, Status::Failed, Status::Diverged, Status::Failed]
    );
    let csv = std::fs::read_to_string(dir.join("map.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 5, "a header and every row");
    assert!(lines[2].contains("failed") && lines[2].contains("out of the leg's reach"));
    assert!(lines[3].contains("diverged") && lines[3].contains(",NaN,"));
    assert!(std::fs::metadata(dir.join("map.parquet")).unwrap().len() > 0);
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("Runs that diverged: 1; runs that could not start: 2."));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_grids_are_refused_naming_the_key() {
    let base = r#"
        controllers = ["SMC"]
        mass_uncertainty = [0.0, 0.1]
        deviation_mm = [10.0]
        directions = [[1.0, 0.0, 0.0]]
    "#;
    let with = |old: &str, new: &str| base.replace(old, new);
    let cases = [
        (with(r#"["SMC"]"#, "[]"), "`controllers`"),
        (with(r#"["SMC"]"#, r#"["PID"]"#), "`controllers`"),
        (
            with("[0.0, 0.1]", "[]"),
            "`mass_uncertainty`: the axis is empty",
        ),
        (
            with("[0.0, 0.1]", "{ from = 0.0, to = 0.1, count = 0 }"),
            "`mass_uncertainty.count` = 0: an axis needs at least 1 point",
        ),
        (
            with("[0.0, 0.1]", "[0.0, nan]"),
            "`mass_uncertainty`: contains NaN",
        ),
        (
            with("[0.0, 0.1]", "[-1.0]"),
            "`mass_uncertainty`: -1 is out of range",
        ),
        (with("[10.0]", "[inf]"), "`deviation_mm`: contains inf"),
        (
            with("[[1.0, 0.0, 0.0]]", "[[0.0, 0.0, 0.0]]"),
            "`directions`",
        ),
        (
            format!("{base}\n[params]\n\"atj.omega_n\" = [-5.0]"),
            "`params.atj.omega_n`",
        ),
        (
            format!("{base}\n[params]\n\"tj.Kp[4]\" = [1.0]"),
            "`params.tj.Kp[4]`",
        ),
        (
            format!("{base}\n[params]\n\"no.such\" = [1.0]"),
            "`params.no.such`",
        ),
        (
            format!("{base}\n[params]\n\"deviation[1]\" = [1.0]"),
            "`params.deviation[1]`",
        ),
        (
            format!("{base}\n[fixed]\ncontrol_period = 1e300"),
            "`fixed.control_period`",
        ),
        (
            format!("{base}\n[fixed]\nio_delay = 0.5"),
            "`fixed.io_delay`",
        ),
        (
            format!("{base}\n[boundary]\nfactor = 0.5"),
            "`boundary.factor`",
        ),
        (format!("{base}\nextra = 1"), "unknown field `extra`"),
        (
            with("[10.0]", "{ from = 0.0, to = 30.0, count = 1000 }")
                .replace("[0.0, 0.1]", "{ from = 0.0, to = 0.5, count = 1001 }"),
            "more than the limit of 1000000",
        ),
        (
            with("[10.0]", "{ from = 0.0, to = 30.0, count = 1000000000000 }"),
            "`deviation_mm.count` = 1000000000000 is more than the limit",
        ),
        (
            with("[0.0, 0.1]", "[0.1, 0.0]"),
            "`mass_uncertainty`: the values must increase",
        ),
        (
            with("[10.0]", "[10.0, 10.0]"),
            "`deviation_mm`: the values must increase",
        ),
        (
            with("[[1.0, 0.0, 0.0]]", "[[1e200, 1e200, 0.0]]"),
            "`directions`",
        ),
        (
            with("[[1.0, 0.0, 0.0]]", "[[1e-200, 0.0, 0.0]]"),
            "`directions`",
        ),
        (
            format!("{base}\n[boundary]\nresolution = 1e-20"),
            "`boundary.resolution`",
        ),
        (
            format!("{base}\n[boundary]\nnominal_deviation_mm = [0.0, 0.0, 0.0]"),
            "`boundary.nominal_deviation_mm`",
        ),
        (
            format!("{base}\n[params]\n\"tj.Kp[+1]\" = [1.0]"),
            "`params.tj.Kp[+1]`",
        ),
        (
            format!("{base}\n[fixed]\n\"tj.Kp\" = 1.0\n\"tj.Kp[1]\" = 2.0"),
            "sets `tj.Kp[1]`, which",
        ),
        (
            format!("{base}\n[params]\n\"tj.Kp[2]\" = [1.0]\n[fixed]\n\"tj.Kp\" = 1.0"),
            "`params.tj.Kp[2]`: sets `tj.Kp[2]`, which `fixed.tj.Kp` sets too",
        ),
    ];
    for (text, key) in cases {
        match MapScenario::from_toml(&text, "bad.toml") {
            Ok(_) => panic!("accepted:\n{text}"),
            Err(e) => assert!(e.to_string().contains(key), "`{e}` should name {key}"),
        }
    }
}

#[test]
fn the_default_map_is_the_issue_size() {
    let m = MapScenario::default_map();
    assert!(m.len() >= 3 * 41 * 41);
    let u = m.mass_uncertainty.values();
    let d = m.deviation_mm.values();
    assert_eq!(
        (u[0], u[u.len() - 1], d[0], d[d.len() - 1]),
        (0.0, 0.5, 0.0, 30.0)
    );
}

#[test]
fn docs_map_md_lists_the_table_columns() {
    let m = map(r#"
        controllers = ["TJ"]
        mass_uncertainty = [0.0]
        deviation_mm = [1.0]
        directions = [[1.0, 0.0, 0.0]]
        [params]
        "atj.omega_n" = [50.0]
    "#);
    let docs =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/map.md")).unwrap();
    let table = map::table::markdown(&m);
    assert!(
        docs.contains(&table),
        "docs/map.md is stale; its column table should read:\n{table}"
    );
}

#[test]
fn an_axis_with_a_stray_key_is_refused() {
    for (axis, why) in [
        (
            "{ from = 0.0, to = 0.1, count = 2, step = 0.1 }",
            "unknown field `step`",
        ),
        ("{ values = [0.0], count = 3 }", "not a mix or a part"),
        ("{ from = 0.0, count = 3 }", "not a mix or a part"),
    ] {
        let text = format!(
            "controllers = [\"SMC\"]\nmass_uncertainty = {axis}\ndeviation_mm = [1.0]\ndirections = [[1.0, 0.0, 0.0]]\n"
        );
        let e = MapScenario::from_toml(&text, "bad.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains(why) && e.contains("mass_uncertainty"), "{e}");
    }
}

#[test]
fn a_table_made_elsewhere_gives_the_same_boundaries_and_report() {
    let text = r#"
        controllers = ["SMC", "TJ", "ATJ"]
        mass_uncertainty = { from = 0.0, to = 0.3, count = 4 }
        deviation_mm = [0.0, 25.0]
        directions = [[5.0, 1.0, -3.0]]
    "#;
    let m = map(text);
    let tmp = std::env::temp_dir().join(format!("quadleg-map-table-{}", std::process::id()));
    let (ran, read) = (tmp.join("ran"), tmp.join("read"));
    map::run_to(&m, &ran, false, map::Engine::default(), None).unwrap();
    map::report_table(
        &m,
        &ran.join("map.csv"),
        &read,
        false,
        map::Engine::default(),
        None,
    )
    .unwrap();
    for file in ["boundary.csv", "report.md"] {
        assert_eq!(
            std::fs::read_to_string(ran.join(file)).unwrap(),
            std::fs::read_to_string(read.join(file)).unwrap(),
            "{file}"
        );
    }
    // Another scenario's table is refused, naming the first column that differs.
    let other = map(&text.replace("25.0", "26.0"));
    let e = map::report_table(
        &other,
        &ran.join("map.csv"),
        &read,
        false,
        map::Engine::default(),
        None,
    )
    .err()
    .expect("refused")
    .to_string();
    assert!(e.contains("`deviation_mm`"), "{e}");
    let fewer = map(&text.replace("count = 4", "count = 3"));
    assert!(
        map::report_table(
            &fewer,
            &ran.join("map.csv"),
            &read,
            false,
            map::Engine::default(),
            None
        )
        .is_err()
    );
    std::fs::remove_dir_all(&tmp).unwrap();
}

#[test]
fn the_report_takes_claims_4_and_5_from_a_studys_summary_or_leaves_them_out() {
    use quadleg_study::map::StudyClaims;
    use quadleg_study::study::{output, run_study};
    let dir = std::env::temp_dir().join(format!("quadleg-study-claims-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    assert_eq!(
        StudyClaims::read(&dir).unwrap(),
        None,
        "no summary.json: nothing"
    );
    std::fs::write(dir.join("summary.json"), "{\"claims\": 3}").unwrap();
    let e = StudyClaims::read(&dir).unwrap_err().to_string();
    assert!(
        e.contains("summary.json") && e.contains("no claim 4"),
        "{e}"
    );
    let study = run_study(&Scenario::paper(), false).unwrap();
    let out = dir.join("study");
    output::write(&study, &out).unwrap();
    let read = StudyClaims::read(&out)
        .unwrap()
        .expect("the study's summary");
    assert_eq!(
        read.claim4,
        (study.claims[3].text.to_owned(), study.claims[3].holds)
    );
    assert_eq!(
        read.claim5,
        (study.claims[4].text.to_owned(), study.claims[4].holds)
    );
    assert_eq!(read.mass_sweep, study.scenario.mass_sweep);
    let m = map(r#"
        controllers = ["SMC", "TJ", "ATJ"]
        mass_uncertainty = [0.0, 0.3]
        deviation_mm = [10.0]
        directions = [[5.0, 1.0, -3.0]]
    "#);
    let with = dir.join("with");
    map::run_to(&m, &with, false, map::Engine::default(), Some(&read)).unwrap();
    let report = std::fs::read_to_string(with.join("report.md")).unwrap();
    assert!(
        report.contains(&format!("the study in `{}` says it", read.source)),
        "{report}"
    );
    let without = dir.join("without");
    map::run_to(&m, &without, false, map::Engine::default(), None).unwrap();
    let report = std::fs::read_to_string(without.join("report.md")).unwrap();
    assert!(
        report.contains("No study's verdicts are set beside these"),
        "{report}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
