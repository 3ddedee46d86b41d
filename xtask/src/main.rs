//! Project automation: `cargo xtask test` runs every check and test; `cargo xtask fmu`
//! packages the FMU.

use std::env;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use quadleg_fmi::Platform;

mod anchor;
mod cross;
mod dds_router;
mod dist;
mod fmi3;
mod fmi_sim;
mod licenses;
mod package;
mod platforms;
mod release;
mod ssp;
mod zenohd;

type Result<T = ()> = std::result::Result<T, String>;

const USAGE: &str = "usage: cargo xtask <command>

commands:
  test    format check, clippy, every Rust test, then the Python tests
  fmu     build and package target/fmu/: QuadLegController.fmu, QuadLegPlant.fmu,
          QuadLegSystem.ssp, each with x86_64-linux, aarch64-linux and
          x86_64-windows binaries (installs the cross toolchain on first use)
  fmu --host-only  the same with this machine's binary only, for quick local work
  dist    the release in dist/ (docs/deploy.md): the FMUs and the SSP, a robot
          bundle per Linux target (x86-64, aarch64), the wheel, the licences,
          manifest.json and SHA256SUMS
  dist --host-only  the same with this machine's robot bundle only
  dist --out DIR    the release in DIR instead (with --host-only too)
  dist --check  the whole release twice, from this clone and from a clone in
          another directory; their SHA256SUMS must agree; then the release's
          tests (not part of `test`: two builds and the aarch64 bridge)
  cross   the robot computer's binaries for aarch64: quadleg-plant, quadleg-run
          and quadleg-bridge in target/cross/ (not part of `test`)
  bench   every criterion benchmark, then fmpy's, each platform's, the bridge's, the
          kernel's beside its anchor (4bc3941) and the real-time benchmarks
  bench-kernel  only the kernel's: the map, the study and the FMU beside the anchor,
          which it builds in target/anchor-4bc3941 on first use (this tree's
          FMU host-only, as `fmu --host-only` leaves it)
  generate  rewrite the generated contracts: docs/ipc.md's tables, python/quadleg_ipc.py,
          urdf/quadleg_leg.urdf, docs/figures/leg_nominal.png, modelDescription/,
          docs/parameters.md and the third-party licence lists in licenses/
  fmi-sim  the controller FMU under rust-fmi's fmi-sim against the study (installs
          libclang-dev and fmi-sim on first use; not part of `test`)
  fuzz N  N seeded random FMI call sequences against the FMU, each in its own
          process (`cargo xtask test` runs 300)";

fn main() -> ExitCode {
    let args: Vec<String> = env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("test") => test(),
        Some("bench") => bench(),
        Some("bench-kernel") => bench_kernel(),
        Some("fmu") => match args.get(1).map(String::as_str) {
            None => fmu(&Platform::ALL),
            Some("--host-only") => fmu(&[Platform::X86_64Linux]),
            Some(other) => Err(format!("fmu takes --host-only or nothing, not `{other}`")),
        }
        .map(|path| println!("xtask: wrote {}", path.display())),
        Some("dist") => dist_command(&args[1..]),
        Some("cross") => platforms::robot_binaries().map(|_| ()),
        Some("fuzz") => fuzz(args.get(1).map_or("5000", String::as_str)),
        Some("generate") => generate(),
        Some("fmi-sim") => {
            fmu(&[Platform::X86_64Linux]).and_then(|fmu| fmi_sim::check(&venv()?, &fmu))
        }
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

/// Where cargo builds: `$CARGO_TARGET_DIR`, or `target/` in `root`. Here, at the
/// crate's root, so that the modules that need it (cross builds, packaging, the
/// FMI host) depend on no sibling for it.
fn target_dir(root: &Path) -> PathBuf {
    env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from)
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
    // Every archive carries these lists, so a stale one fails before packaging.
    licenses::check_inputs()?;
    // The runner's tests load the packaged FMU, so it is packaged first, with
    // every platform's binary.
    let built = package_fmus(&Platform::ALL)?;
    let fmu = built[0].fmu.clone();
    run(cargo().args(["test", "--workspace", "--release"]))?;
    processes(false)?;
    // This machine's release, which test_dist.py installs and runs outside the
    // clone; `cargo xtask dist --check` does the same with aarch64's bundle.
    let release = target_dir(&root()).join("dist-test");
    dist::write(&release, &ROBOTS[..1], &built)?;
    // Each platform's binaries, run: the FMU crates' tests for aarch64 under
    // qemu here, the FMI host and the robot binaries by test_platforms.py.
    let hosts = platforms::hosts()?;
    platforms::aarch64_tests()?;
    let robot = cross::release_dir(Platform::Aarch64Linux);
    let python = venv()?;
    install_package(&python)?;
    debian(&[
        ("stress-ng", "stress-ng"),
        ("check_urdf", "liburdfdom-tools"),
        ("ip", "iproute2"),
        ("openssl", "openssl"),
        ("systemd-analyze", "systemd"),
        ("mmdebstrap", "mmdebstrap"),
    ])?;
    // The two-machine test's router (about 3 CPU-minutes to build, once).
    let zenohd = zenohd::install()?;
    // The ROS 2 test's DDS gateway (about 4 CPU-minutes to build, once).
    let dds_router = dds_router::install()?;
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
        .env("QUADLEG_RUN", target.join("release").join("quadleg-run"))
        .env("QUADLEG_ZENOHD", zenohd)
        .env("QUADLEG_DDS_ROUTER", dds_router)
        .env("QUADLEG_DIST", &release)
        .env("QUADLEG_PLATFORMS", platforms::describe(&hosts, &robot)))?;
    no_rebuilds()
}

/// The README's build of the study and map command.
const BUILD_QUADLEG: &[&str] = &["build", "--release", "--bin", "quadleg"];

/// After everything `test` built, a plain `cargo build --release` and `cargo
/// test --release` compile no dependency again: every command resolves the same
/// features for what it shares with the others (docs/architecture.md,
/// "Features"). Only the workspace's own crates may compile, where a test turns
/// on a feature of its own crate (the runner's fault injection).
/// The builds the README and docs run, each as they run it: `--bin` (unlike
/// `-p`) resolves features over the whole workspace, as a plain build does.
const DOCUMENTED_BUILDS: [&[&str]; 7] = [
    &["xtask", "fmu"],
    BUILD_QUADLEG,
    &["build", "--release", "--bin", "quadleg-run"],
    &["build", "--release", "--bin", "quadleg-bridge"],
    &["build", "--release", "--bin", "quadleg-plant"],
    &["build", "--release"],
    &["test", "--release", "--no-run"],
];

/// Once each documented build has run, running any of them again, in either
/// order, compiles no dependency: two that resolved different features would
/// rebuild each other's (zenoh's stack took 6 minutes).
fn no_rebuilds() -> Result {
    // The tests ran `cargo xtask fmu` and `cargo test`; this runs the builds too.
    for args in DOCUMENTED_BUILDS.iter().filter(|a| a[0] == "build") {
        cargo_log(args)?;
    }
    // Every pair in both orders: A then B in the forward pass, B then A in the reverse.
    let forward = DOCUMENTED_BUILDS.iter();
    for args in forward.clone().chain(forward.rev()) {
        let shown = format!("cargo {}", args.join(" "));
        eprintln!("xtask: $ {shown} (must compile no dependency)");
        let log = cargo_log(args)?;
        let deps = dependencies_compiled(&log);
        if !deps.is_empty() {
            return Err(format!(
                "{shown}, after every documented build had run, compiled dependencies again, so two of them resolve different features: {}",
                deps.join(", ")
            ));
        }
    }
    Ok(())
}

/// The binary `bin` of crates.io's `krate` at `version`, installed with `cargo
/// install --locked` into `target/<dir>/` when missing or of another version;
/// `configure` adds the install's own options and environment.
fn cargo_install(
    dir: &str,
    krate: &str,
    version: &str,
    bin: &str,
    configure: impl FnOnce(&mut Command),
) -> Result<PathBuf> {
    let prefix = target_dir(&root()).join(dir);
    let path = prefix.join("bin").join(bin);
    let record = fs::read_to_string(prefix.join(".crates.toml")).unwrap_or_default();
    if path.is_file() && record.contains(&format!("\"{krate} {version} ")) {
        return Ok(path);
    }
    let mut cmd = cargo();
    cmd.args(["install", krate, "--version", version, "--locked", "--root"])
        .arg(&prefix);
    configure(&mut cmd);
    run(&mut cmd)?;
    Ok(path)
}

/// Runs cargo with `args` and returns its stderr, where it logs what it compiles.
fn cargo_log(args: &[&str]) -> Result<String> {
    let shown = format!("cargo {}", args.join(" "));
    let out = cargo()
        .args(args)
        .output()
        .map_err(|e| format!("cannot start {shown}: {e}"))?;
    let log = String::from_utf8_lossy(&out.stderr).into_owned();
    if !out.status.success() {
        return Err(format!("{shown} failed ({}):\n{log}", out.status));
    }
    Ok(log)
}

/// The dependencies a cargo log says it compiled: `Compiling name vX` lines
/// without the `(path)` that cargo shows for the workspace's own crates.
fn dependencies_compiled(log: &str) -> Vec<&str> {
    log.lines()
        .filter_map(|l| l.trim_start().strip_prefix("Compiling "))
        .filter(|c| !c.contains(" ("))
        .collect()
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
            "quadleg-gen",
            "--test",
            "contracts",
            "--test",
            "urdf",
        ])
        .env("QUADLEG_REGENERATE", "1"))?;
    // The README's picture of the leg, as the study draws it.
    run(cargo()
        .args([
            "test",
            "--release",
            "--package",
            "quadleg-study",
            "--test",
            "leg_picture",
        ])
        .env("QUADLEG_REGENERATE", "1"))?;
    licenses::refresh()?;
    fmu(&[Platform::X86_64Linux]).map(|_| ())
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

/// `bench_kernel.py`: this tree's map, study and FMU beside the anchor's.
fn kernel_beside_anchor(python: &Path, fmu: &Path) -> Result {
    let (anchor, anchor_fmu) = anchor::build()?;
    run(Command::new(python)
        .arg("tests/python/bench_kernel.py")
        .arg(root().join("target/release/quadleg"))
        .arg(fmu)
        .arg(anchor)
        .arg(anchor_fmu)
        .current_dir(root()))
}

fn bench_kernel() -> Result {
    run(cargo().args(BUILD_QUADLEG))?;
    let fmu = fmu(&[Platform::X86_64Linux])?;
    let python = venv()?;
    kernel_beside_anchor(&python, &fmu)
}

fn bench() -> Result {
    run(cargo().args(["bench", "--workspace"]))?;
    let fmu = fmu(&Platform::ALL)?;
    processes(true)?;
    let python = venv()?;
    run(Command::new(&python)
        .arg("tests/python/bench_fmpy.py")
        .arg(&fmu)
        .current_dir(root()))?;
    run(Command::new(&python)
        .arg("tests/python/bench_system.py")
        .arg(&fmu)
        .current_dir(root()))?;
    let hosts = platforms::hosts()?;
    let robot = cross::release_dir(Platform::Aarch64Linux);
    run(Command::new(&python)
        .arg("tests/python/bench_platforms.py")
        .current_dir(root())
        .env("QUADLEG_FMU", &fmu)
        .env("QUADLEG_PLATFORMS", platforms::describe(&hosts, &robot)))?;
    debian(&[("stress-ng", "stress-ng"), ("cyclictest", "rt-tests")])?;
    run(Command::new(&python)
        .arg("tests/python/bench_bridge.py")
        .current_dir(root()))?;
    run(Command::new(&python)
        .arg("tests/python/bench_ros2.py")
        .current_dir(root())
        .env("QUADLEG_DDS_ROUTER", dds_router::install()?))?;
    install_package(&python)?;
    run(Command::new(&python)
        .arg("tests/python/bench_map.py")
        .arg(root().join("target/release/quadleg"))
        .arg(&fmu)
        .current_dir(root()))?;
    kernel_beside_anchor(&python, &fmu)?;
    // The real-time benchmark plots its histograms; only it needs matplotlib.
    run(pip_install(&python).arg("matplotlib==3.11.2"))?;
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
    apt_install(&missing)
}

/// Installs Debian packages with apt-get (nothing when `packages` is empty).
fn apt_install(packages: &[&str]) -> Result {
    if packages.is_empty() {
        return Ok(());
    }
    let missing = packages;
    eprintln!("xtask: installing Debian packages {missing:?}");
    run(Command::new("apt-get").args(["update", "-qq"]))?;
    run(Command::new("apt-get")
        .args(["install", "-y", "-qq", "--no-install-recommends"])
        .args(missing)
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
    run(pip_install(&python).arg("-r").arg(&requirements))?;
    fs::write(&stamp, wanted).map_err(|e| e.to_string())?;
    Ok(python)
}

/// The project's Python package (`quadleg.map`, `quadleg_ipc`), installed into
/// the venv as a user would install it, so the tests use what pip installs; its
/// dependencies come from the requirements.
fn install_package(python: &Path) -> Result {
    run(pip_install(python)
        .arg("--no-deps")
        .arg(root().join("python")))
}

/// `python -m pip install`, quietly; the caller adds what to install.
fn pip_install(python: &Path) -> Command {
    let mut pip = Command::new(python);
    pip.args([
        "-m",
        "pip",
        "install",
        "--quiet",
        "--disable-pip-version-check",
    ]);
    pip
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

/// Builds both FMUs' cdylibs for `platforms` and the generators, regenerates
/// `modelDescription/`, and writes `target/fmu/QuadLegController.fmu`,
/// `target/fmu/QuadLegPlant.fmu`, their FMI 3.0 twins and
/// `target/fmu/QuadLegSystem.ssp`. Returns the controller's path.
fn fmu(platforms: &[Platform]) -> Result<PathBuf> {
    let built = package_fmus(platforms)?;
    let controller = built.first().expect("the controller is built first");
    Ok(controller.fmu.clone())
}

/// Everything `cargo xtask fmu` packages, and what packaging each FMU left.
fn package_fmus(platforms: &[Platform]) -> Result<Vec<package::Built>> {
    let built = package::build_all(&root(), platforms)?;
    ssp::write(&root(), &built)?;
    fmi3::write(&root(), &built)?;
    Ok(built)
}

/// The Linux targets a release has a robot bundle for.
const ROBOTS: [Platform; 2] = [Platform::X86_64Linux, Platform::Aarch64Linux];

/// `cargo xtask dist [--out DIR] [--host-only] [--check]`.
fn dist_command(args: &[String]) -> Result {
    let mut out = root().join("dist");
    let mut robots: &[Platform] = &ROBOTS;
    let mut check = false;
    let mut args = args.iter();
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--out" => {
                out = args
                    .next()
                    .map(PathBuf::from)
                    .ok_or("--out takes a directory")?;
            }
            "--host-only" => robots = &ROBOTS[..1],
            "--check" => check = true,
            other => {
                return Err(format!(
                    "dist takes --out DIR, --host-only or --check, not `{other}`"
                ));
            }
        }
    }
    if !check {
        let built = package_fmus(&Platform::ALL)?;
        return dist::write(&out, robots, &built).map(|_| ());
    }
    if robots.len() != ROBOTS.len() {
        return Err("--check builds the whole release; it takes no --host-only".into());
    }
    dist_check(&out)
}

/// Builds the release in `out` and again from a clone of the commit in another
/// directory (sharing this one's compiled dependencies, whose paths are the
/// registry's in both), compares their SHA256SUMS, then runs the release's tests
/// on `out`, the aarch64 ones included.
fn dist_check(out: &Path) -> Result {
    let commit = release::commit()?;
    if commit.dirty {
        return Err(format!(
            "the working tree differs from {}: --check compares two builds of one commit, so commit first",
            commit.id
        ));
    }
    licenses::check()?;
    dist::write(out, &ROBOTS, &package_fmus(&Platform::ALL)?)?;
    let target = target_dir(&root());
    let clone = target.join("dist-check").join("clone");
    if clone.exists() {
        fs::remove_dir_all(&clone).map_err(|e| format!("{}: {e}", clone.display()))?;
    }
    run(Command::new("git")
        .args(["clone", "--quiet"])
        .arg(root())
        .arg(&clone))?;
    run(Command::new("git")
        .args(["checkout", "--quiet", &commit.id])
        .current_dir(&clone))?;
    let second = target.join("dist-check").join("dist");
    let built = run(
        Command::new(env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
            .args(["xtask", "dist", "--out"])
            .arg(&second)
            .current_dir(&clone)
            .env("CARGO_TARGET_DIR", &target),
    );
    // The clone's build left its sources in the shared target's fingerprints
    // (as paths under the target directory): while they exist, cargo would take
    // this clone's files for the workspace's and miss its edits. Without them,
    // it rebuilds what they named.
    fs::remove_dir_all(&clone).map_err(|e| format!("{}: {e}", clone.display()))?;
    built?;
    let sums = |dir: &Path| {
        fs::read_to_string(dir.join("SHA256SUMS")).map_err(|e| format!("{}: {e}", dir.display()))
    };
    let (a, b) = (sums(out)?, sums(&second)?);
    if a != b {
        let differ: Vec<&str> = a.lines().filter(|l| !b.lines().any(|m| m == *l)).collect();
        return Err(format!(
            "two builds of {} differ: {} and {} disagree on\n{}",
            commit.id,
            out.display(),
            second.display(),
            differ.join("\n")
        ));
    }
    eprintln!(
        "xtask: {} and {} have the same SHA256SUMS ({} files)",
        out.display(),
        second.display(),
        a.lines().count()
    );
    let python = venv()?;
    debian(&[
        ("systemd-analyze", "systemd"),
        ("qemu-aarch64", "qemu-user"),
        ("mmdebstrap", "mmdebstrap"),
    ])?;
    run(Command::new(python)
        .args([
            "-m",
            "pytest",
            "tests/python/test_dist.py",
            "-q",
            "-p",
            "no:cacheprovider",
        ])
        .current_dir(root())
        .env("QUADLEG_DIST", out))
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_dependency_is_a_compiled_crate_without_a_path() {
        let log = "   Compiling zenoh v1.10.2\n   Compiling quadleg-run v0.1.0 (/w/run)\n    Finished `release` profile\n   Compiling libc v0.2.180\n";
        assert_eq!(
            super::dependencies_compiled(log),
            ["zenoh v1.10.2", "libc v0.2.180"]
        );
        assert!(super::dependencies_compiled("    Finished `release`").is_empty());
    }
}
