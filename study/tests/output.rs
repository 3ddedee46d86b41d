//! Nothing is lost: `quadleg study` and `quadleg map` replace only their own
//! output, refuse what is in the way before any run, and a command killed at any
//! moment leaves the previous output or the new one, whole.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

use quadleg_study::output_dir::{self, Manifest};

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quadleg-output-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

fn quadleg(cwd: &Path, args: &[&str]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_quadleg"));
    cmd.args(args).current_dir(cwd);
    cmd
}

fn ok(cmd: &mut Command) {
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn refused(cmd: &mut Command) -> String {
    let o = cmd.output().unwrap();
    assert!(!o.status.success(), "must be refused");
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(e.starts_with("quadleg: error: "), "{e}");
    e
}

/// A study of 1 s over two controllers (`controllers` given), and a small map.
fn study_scenario(controllers: &str) -> String {
    format!(
        "controllers = {controllers}\ndeviation_sweep_mm = [[0.0, 0.0, 0.0]]\nmass_sweep = [0.0, 0.1]\n[model.path]\nduration = 1.0\n"
    )
}

fn map_scenario(controllers: &str, directions: &str) -> String {
    format!(
        "controllers = {controllers}\nmass_uncertainty = {{ from = 0.0, to = 0.3, count = 4 }}\ndeviation_mm = [0.0, 10.0]\ndirections = {directions}\n[boundary]\nresolution = 0.05\n"
    )
}

/// `s.toml` and `m.toml` in `dir`: a small study and a small map, TJ only.
fn small_scenarios(dir: &Path) {
    fs::write(dir.join("s.toml"), study_scenario(r#"["TJ"]"#)).unwrap();
    fs::write(
        dir.join("m.toml"),
        map_scenario(r#"["TJ"]"#, "[[5.0, 1.0, -3.0]]"),
    )
    .unwrap();
}

/// The output in `out` is whole: its manifest's every file is there with its
/// size, every entry link resolves, and nothing half-written is visible.
fn whole(out: &Path, command: &str) -> Manifest {
    let m = output_dir::current(out, command)
        .unwrap_or_else(|| panic!("{} has no current {command} output", out.display()));
    for (file, bytes) in &m.files {
        let meta = fs::metadata(out.join(format!(".quadleg-{command}")).join(file))
            .unwrap_or_else(|e| panic!("{file} is listed but missing: {e}"));
        assert_eq!(meta.len(), *bytes, "{file} is not whole");
    }
    for entry in &m.entries {
        assert!(out.join(entry).exists(), "{entry} does not resolve");
    }
    m
}

fn controllers_of_study(out: &Path) -> serde_json::Value {
    let text = fs::read_to_string(out.join("summary.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["scenario"]["controllers"].clone()
}

/// The defect this fixes: with the default paths, `quadleg study` deleted the map.
#[test]
fn with_the_default_paths_the_study_and_the_map_keep_each_other() {
    let dir = temp_dir("defaults");
    small_scenarios(&dir);
    let map = || quadleg(&dir, &["map", "--quiet", "--scenario", "m.toml"]);
    let study = || quadleg(&dir, &["study", "--quiet", "--scenario", "s.toml"]);
    ok(&mut map());
    let map_csv = fs::read(dir.join("results/map/map.csv")).unwrap();
    ok(&mut study());
    assert_eq!(fs::read(dir.join("results/map/map.csv")).unwrap(), map_csv);
    whole(&dir.join("results/map"), "map");
    whole(&dir.join("results"), "study");
    // And the other way round, each replacing its own earlier output.
    ok(&mut study());
    ok(&mut map());
    whole(&dir.join("results"), "study");
    whole(&dir.join("results/map"), "map");
    assert!(dir.join("results/report.md").is_file());
    assert!(dir.join("results/map/report.md").is_file());
    // No generation but the current one is left of either.
    let hidden = |d: &Path| {
        fs::read_dir(d)
            .unwrap()
            .filter(|e| {
                let name = e.as_ref().unwrap().file_name();
                let name = name.to_string_lossy().into_owned();
                name.starts_with(".quadleg-") && !name.ends_with(".lock")
            })
            .count()
    };
    assert_eq!(hidden(&dir.join("results")), 2, "a link and a generation");
    assert_eq!(
        hidden(&dir.join("results/map")),
        2,
        "a link and a generation"
    );
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_out_that_is_a_file_is_refused_and_untouched() {
    let dir = temp_dir("out-file");
    small_scenarios(&dir);
    fs::write(dir.join("notes"), "my notes").unwrap();
    for args in [
        ["study", "--scenario", "s.toml", "--out", "notes"],
        ["map", "--scenario", "m.toml", "--out", "notes"],
    ] {
        let e = refused(&mut quadleg(&dir, &args));
        assert!(e.contains("notes: is a file, not a directory"), "{e}");
        assert_eq!(fs::read_to_string(dir.join("notes")).unwrap(), "my notes");
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 3, "nothing was added");
    }
    fs::remove_dir_all(&dir).unwrap();
}

/// One command's entries in the other's directory are in the way, and named.
#[test]
fn another_commands_output_is_in_the_way_and_named() {
    let dir = temp_dir("in-the-way");
    small_scenarios(&dir);
    ok(&mut quadleg(
        &dir,
        &["study", "--quiet", "--scenario", "s.toml", "--out", "out"],
    ));
    let report = fs::read(dir.join("out/report.md")).unwrap();
    let e = refused(&mut quadleg(
        &dir,
        &["map", "--scenario", "m.toml", "--out", "out"],
    ));
    assert!(
        e.contains("`report.md` (the `quadleg study` output's)")
            && e.contains("`figures` (the `quadleg study` output's)"),
        "{e}"
    );
    assert_eq!(fs::read(dir.join("out/report.md")).unwrap(), report);
    assert!(output_dir::current(&dir.join("out"), "map").is_none());
    fs::remove_dir_all(&dir).unwrap();
}

/// A map of fewer planes leaves no figure of the earlier map's behind.
#[test]
fn a_new_map_replaces_every_file_of_the_old_one() {
    let dir = temp_dir("replace-map");
    let two = map_scenario(r#"["TJ"]"#, "[[5.0, 1.0, -3.0], [0.0, 0.0, 1.0]]");
    let one = map_scenario(r#"["TJ"]"#, "[[5.0, 1.0, -3.0]]");
    let figures = |dir: &Path| {
        let mut names: Vec<String> = fs::read_dir(dir.join("out/figures"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    };
    for text in [&two, &one] {
        fs::write(dir.join("m.toml"), text).unwrap();
        ok(&mut quadleg(
            &dir,
            &["map", "--quiet", "--scenario", "m.toml", "--out", "out"],
        ));
    }
    let names = figures(&dir);
    assert_eq!(
        names,
        [
            "map_energy_0.png",
            "map_energy_0.svg",
            "map_rmse_0.png",
            "map_rmse_0.svg"
        ]
    );
    let m = whole(&dir.join("out"), "map");
    assert!(m.files.keys().all(|f| !f.contains("_1.")), "{:?}", m.files);
    fs::remove_dir_all(&dir).unwrap();
}

/// SIGKILL at evenly spread moments of a run that replaces an earlier output:
/// each time, the directory holds the old output or the new one, whole.
fn killed_at_any_moment(command: &str, old: &str, new: &str, identify: fn(&Path) -> String) {
    let dir = temp_dir(&format!("kill-{command}"));
    let run = |scenario: &str| {
        fs::write(dir.join("scenario.toml"), scenario).unwrap();
        let mut cmd = quadleg(
            &dir,
            &[
                command,
                "--quiet",
                "--scenario",
                "scenario.toml",
                "--out",
                "out",
            ],
        );
        cmd.stdout(Stdio::null()).stderr(Stdio::null());
        cmd
    };
    let out = dir.join("out");
    let start = Instant::now();
    ok(&mut run(new));
    let full = start.elapsed();
    let new_id = identify(&out);
    ok(&mut run(old));
    let old_id = identify(&out);
    assert_ne!(old_id, new_id, "the two outputs must differ");
    let (mut saw_old, mut saw_new) = (0, 0);
    for k in 0..16 {
        let mut child = run(new).spawn().unwrap();
        std::thread::sleep(full.mul_f64(f64::from(k) / 12.0));
        let _ = child.kill();
        child.wait().unwrap();
        whole(&out, command);
        let id = identify(&out);
        if id == old_id {
            saw_old += 1;
        } else {
            assert_eq!(id, new_id, "after a kill at {k}/12 of a run");
            saw_new += 1;
            // Back to the old output for the next kill.
            ok(&mut run(old));
        }
    }
    // The kills landed on both sides of the switch.
    assert!(saw_old > 0 && saw_new > 0, "old {saw_old}, new {saw_new}");
    // A later run clears what the killed ones left.
    ok(&mut run(new));
    let left: Vec<String> = fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".partial") || n.ends_with(".link"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_killed_study_leaves_the_old_study_or_the_new_one() {
    killed_at_any_moment(
        "study",
        &study_scenario(r#"["TJ"]"#),
        &study_scenario(r#"["SMC", "TJ", "ATJ"]"#),
        |out| controllers_of_study(out).to_string(),
    );
}

#[test]
fn a_killed_map_leaves_the_old_map_or_the_new_one() {
    killed_at_any_moment(
        "map",
        &map_scenario(r#"["TJ"]"#, "[[5.0, 1.0, -3.0]]"),
        &map_scenario(r#"["SMC", "TJ", "ATJ"]"#, "[[5.0, 1.0, -3.0]]"),
        |out| {
            // The table and the report must be of one map: never a new table
            // beside an old report.
            let table = fs::read_to_string(out.join("map.csv")).unwrap();
            let report = fs::read_to_string(out.join("report.md")).unwrap();
            let rows = table.lines().count() - 1;
            assert!(
                report.contains(&format!("{rows} runs over the grid")),
                "a table of {rows} rows beside another map's report"
            );
            rows.to_string()
        },
    );
}

/// A run while another holds the directory is refused, and says why; the other's
/// output is untouched.
#[test]
fn a_second_run_into_the_same_directory_is_refused() {
    let dir = temp_dir("lock");
    fs::write(dir.join("s.toml"), study_scenario(r#"["TJ"]"#)).unwrap();
    let args = ["study", "--quiet", "--scenario", "s.toml", "--out", "out"];
    ok(&mut quadleg(&dir, &args));
    let before = whole(&dir.join("out"), "study");
    // This test plays the first run: it holds the lock a run holds.
    let lock = fs::File::options()
        .write(true)
        .open(dir.join("out/.quadleg-study.lock"))
        .unwrap();
    lock.try_lock().unwrap();
    let e = refused(&mut quadleg(&dir, &args));
    assert!(e.contains("another `quadleg study` is writing here"), "{e}");
    assert_eq!(whole(&dir.join("out"), "study").files, before.files);
    drop(lock);
    ok(&mut quadleg(&dir, &args));
    fs::remove_dir_all(&dir).unwrap();
}
