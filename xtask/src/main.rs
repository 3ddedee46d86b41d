//! Project automation: `cargo xtask test` runs every check and test; `cargo xtask fmu`
//! packages the FMU.

use std::env;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

type Result<T = ()> = std::result::Result<T, String>;

const USAGE: &str = "usage: cargo xtask <command>

commands:
  test    format check, clippy, every Rust test, then the Python tests
  fmu     build and package target/fmu/QuadLegController.fmu
  bench   every criterion benchmark, then fmpy's, the bridge's and the real-time benchmarks
  generate  rewrite the generated contracts: docs/ipc.md's tables, python/quadleg_ipc.py,
          modelDescription/ and docs/parameters.md
  fuzz N  N seeded random FMI call sequences against the FMU, each in its own
          process (`cargo xtask test` runs 300)";

fn main() -> ExitCode {
    let args: Vec<String> = env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("test") => test(),
        Some("bench") => bench(),
        Some("fmu") => fmu().map(|path| println!("xtask: wrote {}", path.display())),
        Some("fuzz") => fuzz(args.get(1).map_or("5000", String::as_str)),
        Some("generate") => generate(),
        Some("-h" | "--help") => {
            println!("{USAGE}");
            Ok(())
        }
        Some(other) => Err(format!("unknown command `{other}`\n\n{USAGE}")),
        None => Err(USAGE.to_owned()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The workspace root: xtask's manifest directory's parent.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the workspace")
        .to_path_buf()
}

fn cargo() -> Command {
    let mut cmd = Command::new(env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    cmd.current_dir(root());
    cmd
}

/// Runs `cmd`, echoing it, and fails with its exit status.
fn run(cmd: &mut Command) -> Result {
    let shown = format!("{cmd:?}").replace('"', "");
    eprintln!("xtask: $ {shown}");
    let status = cmd
        .status()
        .map_err(|e| format!("cannot start {shown}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{shown} failed ({status})"))
    }
}

fn test() -> Result {
    run(cargo().args(["fmt", "--all", "--check"]))?;
    run(cargo().args([
        "clippy",
        "--workspace",
        "--all-targets",
        "--release",
        "--",
        "-D",
        "warnings",
    ]))?;
    // The runner's tests load the packaged FMU, so it is packaged first.
    let fmu = fmu()?;
    run(cargo().args(["test", "--workspace", "--release"]))?;
    processes(false)?;
    let python = venv()?;
    debian(&[("stress-ng", "stress-ng")])?;
    let target = fmu
        .parent()
        .and_then(Path::parent)
        .expect("target/fmu/X.fmu")
        .to_path_buf();
    run(Command::new(python)
        .args([
            "-m",
            "pytest",
            "tests/python",
            "-q",
            "-p",
            "no:cacheprovider",
        ])
        .current_dir(root())
        .env("QUADLEG_FMU", &fmu)
        .env("QUADLEG_BIN", target.join("release").join("quadleg"))
        .env(
            "QUADLEG_PLANT",
            target.join("release").join("quadleg-plant"),
        )
        .env(
            "QUADLEG_BRIDGE",
            target.join("release").join("quadleg-bridge"),
        )
        .env("QUADLEG_RUN", target.join("release").join("quadleg-run")))
}

/// Builds the binaries the Python tests start (`quadleg-plant`, `quadleg-bridge`,
/// `quadleg-run`, `quadleg`), and with `examples` the bridge's load generator for
/// the benchmarks.
///
/// With `--tests` beside `--bins`, dependencies get the same features as in
/// `cargo test --workspace`, so nothing `cargo test` built is compiled again (a
/// bins-only build resolves other features and rebuilt zenoh and iceoryx2: 3.5
/// minutes of a cold CI run).
fn processes(examples: bool) -> Result {
    let mut cmd = cargo();
    cmd.args([
        "build",
        "--release",
        "--workspace",
        "--exclude",
        "xtask",
        "--bins",
        "--tests",
    ]);
    if examples {
        cmd.arg("--examples");
    }
    run(&mut cmd)
}

/// Rewrites every generated copy that is tracked in git.
fn generate() -> Result {
    run(cargo()
        .args([
            "test",
            "--release",
            "--package",
            "quadleg-plant",
            "--test",
            "contracts",
        ])
        .env("QUADLEG_REGENERATE", "1"))?;
    fmu().map(|_| ())
}

/// The hostile-host test's random sequences, `n` of them.
fn fuzz(n: &str) -> Result {
    n.parse::<u64>()
        .map_err(|_| format!("fuzz takes a number of sequences, not `{n}`"))?;
    run(cargo()
        .args([
            "test",
            "--release",
            "--package",
            "quadleg-fmu",
            "--test",
            "hostile_host",
            "--",
            "--exact",
            "random_call_sequences_never_crash_or_hang",
            "--nocapture",
        ])
        .env("QUADLEG_FUZZ_SEQUENCES", n))
}

fn bench() -> Result {
    run(cargo().args(["bench", "--workspace"]))?;
    let fmu = fmu()?;
    processes(true)?;
    let python = venv()?;
    run(Command::new(&python)
        .arg("tests/python/bench_fmpy.py")
        .arg(&fmu)
        .current_dir(root()))?;
    debian(&[("stress-ng", "stress-ng"), ("cyclictest", "rt-tests")])?;
    run(Command::new(&python)
        .arg("tests/python/bench_bridge.py")
        .current_dir(root()))?;
    // The real-time benchmark plots its histograms; only it needs matplotlib.
    run(Command::new(&python).args([
        "-m",
        "pip",
        "install",
        "--quiet",
        "--disable-pip-version-check",
        "matplotlib==3.11.2",
    ]))?;
    run(Command::new(&python)
        .arg("tests/python/bench_realtime.py")
        .current_dir(root()))
}

/// Installs the Debian packages whose commands the tests run, when a command is
/// missing: (command, package) pairs.
fn debian(needed: &[(&str, &str)]) -> Result {
    let on_path = |cmd: &str| {
        env::var_os("PATH").is_some_and(|p| env::split_paths(&p).any(|d| d.join(cmd).is_file()))
    };
    let missing: Vec<&str> = needed
        .iter()
        .filter(|(cmd, _)| !on_path(cmd))
        .map(|(_, pkg)| *pkg)
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    eprintln!("xtask: installing Debian packages {missing:?}");
    run(Command::new("apt-get").args(["update", "-qq"]))?;
    run(Command::new("apt-get")
        .args(["install", "-y", "-qq", "--no-install-recommends"])
        .args(&missing)
        .env("DEBIAN_FRONTEND", "noninteractive"))
}

/// The test virtual environment `.venv/`, created and filled from
/// `tests/python/requirements.txt` when missing or when the requirements changed.
fn venv() -> Result<PathBuf> {
    let root = root();
    let venv = root.join(".venv");
    let python = venv.join("bin").join("python");
    let requirements = root.join("tests/python/requirements.txt");
    let wanted = fs::read_to_string(&requirements)
        .map_err(|e| format!("{}: {e}", requirements.display()))?;
    let stamp = venv.join("quadleg-requirements.txt");
    if python.is_file() && fs::read_to_string(&stamp).ok().as_deref() == Some(wanted.as_str()) {
        return Ok(python);
    }
    let system = env::var_os("QUADLEG_PYTHON").unwrap_or_else(|| "python3".into());
    run(Command::new(system).args(["-m", "venv"]).arg(&venv))?;
    run(Command::new(&python)
        .args([
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
            "-r",
        ])
        .arg(&requirements))?;
    fs::write(&stamp, wanted).map_err(|e| e.to_string())?;
    Ok(python)
}

/// Writes `text` to the tracked file `path` when it differs, and says so.
fn refresh(path: &Path, text: &str) -> Result {
    if fs::read_to_string(path).ok().as_deref() != Some(text) {
        fs::create_dir_all(path.parent().expect("has a parent")).map_err(|e| e.to_string())?;
        fs::write(path, text).map_err(|e| e.to_string())?;
        eprintln!("xtask: regenerated {} (commit it)", path.display());
    }
    Ok(())
}

/// The most the shipped FMU library may weigh.
const MAX_SO_BYTES: usize = 4 * 1024 * 1024;

/// The FMU's name: modelIdentifier, binary name and archive name.
const MODEL_IDENTIFIER: &str = "QuadLegController";

/// Builds the cdylib and the generator, regenerates `modelDescription/`, and zips
/// `target/fmu/QuadLegController.fmu`.
fn fmu() -> Result<PathBuf> {
    let root = root();
    // The FMU and its file generator only: the study is another crate.
    run(cargo().args([
        "build",
        "--release",
        "--package",
        "quadleg-fmu",
        "--lib",
        "--bin",
        "quadleg-fmu-files",
    ]))?;
    let target = env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
    let release = target.join("release");
    let staging = target.join("fmu").join("staging");
    let _ = fs::remove_dir_all(&staging);
    run(Command::new(release.join("quadleg-fmu-files"))
        .arg("--out")
        .arg(&staging))?;

    // The shipped model description and the parameter table are generated; keep
    // the tracked copies current.
    let generated =
        fs::read_to_string(staging.join("modelDescription.xml")).map_err(|e| e.to_string())?;
    refresh(
        &root.join("modelDescription/modelDescription.xml"),
        &generated,
    )?;
    let parameters =
        fs::read_to_string(staging.join("parameters.md")).map_err(|e| e.to_string())?;
    refresh(&root.join("docs/parameters.md"), &parameters)?;

    // Ship the library stripped: the debug sections are most of its size, and a
    // host needs only the dynamic symbol table.
    let built = release.join("libquadleg.so");
    if !built.is_file() {
        return Err(format!(
            "the FMU library was not built: {}",
            built.display()
        ));
    }
    debian(&[("strip", "binutils")])?;
    let stripped = staging.join("QuadLegController.so");
    run(Command::new("strip")
        .arg("--strip-all")
        .arg("-o")
        .arg(&stripped)
        .arg(&built))?;
    let so = fs::read(&stripped).map_err(|e| e.to_string())?;
    if so.len() > MAX_SO_BYTES {
        return Err(format!(
            "the stripped FMU library has {} bytes, more than the {MAX_SO_BYTES} it may ship with",
            so.len()
        ));
    }
    let out = target.join("fmu").join(format!("{MODEL_IDENTIFIER}.fmu"));
    let partial = out.with_extension("fmu.partial");
    let file = fs::File::create(&partial).map_err(|e| format!("{}: {e}", partial.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let docs = fs::read(staging.join("documentation/index.html")).map_err(|e| e.to_string())?;
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), generated.as_bytes()),
        (format!("binaries/linux64/{MODEL_IDENTIFIER}.so"), &so),
        ("documentation/index.html".into(), &docs),
    ];
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options)
            .map_err(|e| e.to_string())?;
        zip.write_all(bytes).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    fs::rename(&partial, &out).map_err(|e| e.to_string())?;
    Ok(out)
}
