"""The release, as a user takes it (docs/deploy.md): from `$QUADLEG_DIST` alone,
copied to a directory with no clone, its sums check, fmpy runs each FMU, the
wheel installs into a fresh venv and makes a map (x86-64, and aarch64 under
qemu-user from an arm64 Debian root), the units pass `systemd-analyze verify`,
and the unpacked bundle's plant, runner and bridge run a leg.

`cargo xtask test` builds this machine's release (`dist --host-only`);
`cargo xtask dist --check` runs these tests on the whole release, where the
aarch64 bundle's tests run too."""

import hashlib
import io
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tarfile
import tempfile
import threading
import time
import zipfile
from pathlib import Path

import pytest
from conftest import ROOT, free_port, unique_leg, zenoh_client

DIST = Path(os.environ["QUADLEG_DIST"]) if os.environ.get("QUADLEG_DIST") else None
pytestmark = pytest.mark.skipif(DIST is None, reason="QUADLEG_DIST is not set: `cargo xtask test` sets it")

VERSION = re.search(r'^version = "(.+)"$', (ROOT / "python/pyproject.toml").read_text(), re.M).group(1)
X86 = "x86_64-unknown-linux-gnu"
ARM = "aarch64-unknown-linux-gnu"
BINARIES = ["quadleg", "quadleg-plant", "quadleg-run", "quadleg-bridge"]
UNITS = ["quadleg-plant.service", "quadleg-run.service", "quadleg-bridge.service"]
# Two small grids of the map (docs/map.md): every controller, a failing run among them.
SCENARIO = """controllers = ["SMC", "TJ", "ATJ"]
mass_uncertainty = [0.0, 0.3]
deviation_mm = [0.0, 20.0]
directions = [[5.0, 1.0, -3.0]]
"""


def outside(name):
    """A fresh directory outside the repository, readable by every user (the
    check runs as nobody), that is no clone of anything."""
    d = Path(tempfile.mkdtemp(prefix=f"quadleg-{name}-"))
    d.chmod(0o755)
    assert not (d / ".git").exists() and ROOT not in d.parents
    return d


@pytest.fixture(scope="module")
def release(tmp_path_factory):
    """A copy of the release, in a directory of its own."""
    d = outside("release")
    for f in DIST.rglob("*"):
        if f.is_file():
            (d / f.relative_to(DIST)).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(f, d / f.relative_to(DIST))
    yield d
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="module")
def manifest(release):
    return json.loads((release / "manifest.json").read_text())


def bundle_name(target):
    return f"quadleg-{VERSION}-{target}.tar.gz"


def unpack(release, target, into):
    """The bundle of `target`, unpacked as docs/deploy.md says, into `into`."""
    with tarfile.open(release / bundle_name(target)) as t:
        t.extractall(into, filter="tar")
    return into / f"quadleg-{VERSION}-{target}"


@pytest.fixture(scope="module")
def bundle(release, tmp_path_factory):
    d = outside("bundle")
    yield unpack(release, X86, d)
    shutil.rmtree(d, ignore_errors=True)


def test_every_file_is_summed_and_the_sums_check(release):
    done = subprocess.run(["sha256sum", "--strict", "-c", "SHA256SUMS"], cwd=release, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    listed = {line.split("  ", 1)[1] for line in (release / "SHA256SUMS").read_text().splitlines()}
    present = {str(f.relative_to(release)) for f in release.rglob("*") if f.is_file()} - {"SHA256SUMS"}
    assert listed == present
    # A changed byte is caught.
    wheel = release / f"quadleg-{VERSION}-py3-none-any.whl"
    copy = outside("tampered")
    shutil.copytree(release, copy, dirs_exist_ok=True)
    data = bytearray((copy / wheel.name).read_bytes())
    data[100] ^= 1
    (copy / wheel.name).write_bytes(bytes(data))
    assert subprocess.run(["sha256sum", "--quiet", "-c", "SHA256SUMS"], cwd=copy, capture_output=True).returncode != 0
    shutil.rmtree(copy)


def test_the_manifest_names_the_commit_the_compiler_and_what_each_file_is(release, manifest):
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    assert manifest["version"] == VERSION and manifest["commit"] == head
    assert manifest["rustc"].startswith("rustc ")
    for fmu in manifest["fmus"]:
        with zipfile.ZipFile(release / fmu["file"]) as z:
            md = z.read("modelDescription.xml").decode()
            key = "guid" if fmu["fmi"] == "2.0" else "instantiationToken"
            assert f'{key}="{fmu["guid"]}"' in md
            folders = sorted({n.split("/")[1] for n in z.namelist() if n.startswith("binaries/")})
            assert sorted(fmu["platforms"]) == folders
    targets = {b["target"] for b in manifest["binaries"]}
    assert X86 in targets
    for b in manifest["binaries"]:
        with tarfile.open(release / b["file"]) as t:
            elf = t.extractfile(f"quadleg-{VERSION}-{b['target']}/{b['path']}").read()
        versions = {tuple(map(int, v.split("."))) for v in re.findall(rb"GLIBC_([0-9.]+[0-9])", elf) for v in [v.decode()]}
        assert tuple(map(int, b["glibc"].split("."))) == max(versions), b


@pytest.mark.parametrize("target", [X86, ARM])
def test_a_bundle_holds_the_binaries_their_parts_the_docs_and_the_licences(release, manifest, target):
    if not (release / bundle_name(target)).is_file():
        assert target == ARM, "every release has this machine's bundle"
        pytest.skip("the aarch64 bundle is built by `cargo xtask dist` (not --host-only): `dist --check` runs this")
    top = f"quadleg-{VERSION}-{target}"
    with tarfile.open(release / bundle_name(target)) as t:
        members = {m.name: m for m in t.getmembers()}
    files = {n[len(top) + 1 :] for n, m in members.items() if m.isfile()}
    share = "share/quadleg/"
    expected = {f"bin/{b}" for b in BINARIES} | {
        "README.md",
        "deploy.md",
        "LICENSE-MIT",
        "LICENSE-APACHE",
        *(f"THIRD-PARTY-{p}.md" for p in ["quadleg-study", "quadleg-plant", "quadleg-run", "quadleg-bridge"]),
        *(share + f for f in ["QuadLegController.fmu", "QuadLegPlant.fmu", "fmi3/QuadLegController.fmu", "fmi3/QuadLegPlant.fmu"]),
        share + "quadleg_leg.urdf",
        *(share + "zenoh/" + c for c in ["router.json5", "robot.json5", "robot-tls.json5"]),
        *(share + "systemd/" + u for u in UNITS),
    }
    assert files == expected
    for name, m in members.items():
        assert name == top or name.startswith(top + "/")
        assert (m.uid, m.gid, m.uname, m.gname) == (0, 0, "", "")
        assert m.mtime == manifest["source_time"], name
        executable = m.isdir() or name.startswith(f"{top}/bin/")
        assert m.mode == (0o755 if executable else 0o644), name
    # Each binary is for its target: the ELF machine field (x86-64 62, aarch64 183).
    with tarfile.open(release / bundle_name(target)) as t:
        for b in BINARIES:
            elf = t.extractfile(f"{top}/bin/{b}").read(20)
            assert elf[:4] == b"\x7fELF" and int.from_bytes(elf[18:20], "little") == (62 if target == X86 else 183)


def test_every_archive_carries_the_licences(release):
    own = {"LICENSE-MIT", "LICENSE-APACHE"}
    for name in ["QuadLegController.fmu", "QuadLegPlant.fmu", "fmi3/QuadLegController.fmu", "QuadLegSystem.ssp"]:
        with zipfile.ZipFile(release / name) as z:
            found = {Path(n).name for n in z.namelist() if n.startswith("documentation/licenses/")}
        assert own < found and any(f.startswith("THIRD-PARTY-") for f in found), name
    with zipfile.ZipFile(release / f"quadleg-{VERSION}-py3-none-any.whl") as z:
        found = {Path(n).name for n in z.namelist() if ".dist-info/licenses/" in n}
        meta = z.read(f"quadleg-{VERSION}.dist-info/METADATA").decode()
    assert found == own | {"THIRD-PARTY-quadleg-fmu.md"}
    assert "License-Expression: MIT OR Apache-2.0" in meta
    # The third-party lists are cargo-about's, naming crates the binaries link.
    text = (release / "QuadLegController.fmu").read_bytes()
    with zipfile.ZipFile(io.BytesIO(text)) as z:
        lic = z.read("documentation/licenses/THIRD-PARTY-quadleg-fmu.md").decode()
    assert "nalgebra" in lic and "Generated from Cargo.lock by cargo-about" in lic


@pytest.mark.parametrize("name", ["QuadLegController.fmu", "fmi3/QuadLegController.fmu", "QuadLegPlant.fmu", "fmi3/QuadLegPlant.fmu"])
def test_fmpy_runs_each_fmu_of_the_release(release, name):
    from fmpy import simulate_fmu

    result = simulate_fmu(str(release / name), stop_time=0.05, output_interval=0.01)
    import numpy as np

    assert len(result) >= 5
    for column in result.dtype.names:
        assert np.isfinite(np.asarray(result[column], dtype=float)).all(), column


def venv(d, *packages):
    """A fresh venv in `d` with `packages` installed by pip from the index."""
    subprocess.run([sys.executable, "-m", "venv", str(d)], check=True)
    python = d / "bin/python"
    done = subprocess.run(
        [str(python), "-m", "pip", "install", "--quiet", "--disable-pip-version-check", *packages],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    return python


def clean_env():
    """The environment with nothing that points into the repository."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("QUADLEG_") and k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["PATH"] = ":".join(p for p in env.get("PATH", "").split(":") if str(ROOT) not in p)
    return env


def map_table(argv, work, timeout=1800):
    """`argv` (a map of SCENARIO written to `work`/map.toml, into `work`/out), run
    in `work` with no QUADLEG_FMU: its map.csv."""
    (work / "map.toml").write_text(SCENARIO)
    done = subprocess.run([*map(str, argv)], cwd=work, env=clean_env(), capture_output=True, text=True, timeout=timeout)
    assert done.returncode == 0, done.stderr[-3000:]
    return (work / "out/map.csv").read_bytes()


def python_map(python, work):
    """`python -m quadleg map` of SCENARIO in `work`: the table."""
    return map_table([python, "-m", "quadleg", "map", "map.toml", "--out", "out"], work)


@pytest.fixture(scope="module")
def rust_table(bundle, tmp_path_factory):
    """The same map made by the bundle's own `quadleg map`."""
    work = outside("rustmap")
    yield map_table([bundle / "bin/quadleg", "map", "--scenario", "map.toml", "--out", "out", "--quiet"], work, timeout=600)
    shutil.rmtree(work, ignore_errors=True)


def test_the_wheel_in_a_fresh_venv_makes_the_map_with_its_own_fmu(release, rust_table, tmp_path_factory):
    work = outside("wheel")
    wheel = release / f"quadleg-{VERSION}-py3-none-any.whl"
    python = venv(work / "venv", str(wheel))
    probe = subprocess.run(
        [
            str(python),
            "-c",
            "import hashlib, quadleg, pathlib; "
            "print(hashlib.sha256(quadleg.fmu_path(2).read_bytes()).hexdigest(), hashlib.sha256(quadleg.fmu_path(fmi=3).read_bytes()).hexdigest(), "
            "quadleg.find_fmu() == quadleg.fmu_path(), (pathlib.Path(quadleg.__file__).parent / 'py.typed').is_file())",
        ],
        cwd=work,
        env=clean_env(),
        capture_output=True,
        text=True,
    )
    assert probe.returncode == 0, probe.stderr
    sha = lambda p: hashlib.sha256((release / p).read_bytes()).hexdigest()
    assert probe.stdout.split() == [sha("QuadLegController.fmu"), sha("fmi3/QuadLegController.fmu"), "True", "True"]
    assert python_map(python, work) == rust_table, "the wheel's map is the bundle's, byte for byte"
    shutil.rmtree(work, ignore_errors=True)


def test_the_wheel_works_with_the_lowest_versions_it_declares(release, rust_table, tmp_path_factory):
    """pyproject.toml's lower bounds, installed exactly: the map is the same."""
    work = outside("lowest")
    wheel = release / f"quadleg-{VERSION}-py3-none-any.whl"
    with zipfile.ZipFile(wheel) as z:
        meta = z.read(f"quadleg-{VERSION}.dist-info/METADATA").decode()
    lowest = [re.sub(r">=", "==", line.split(": ", 1)[1]) for line in meta.splitlines() if line.startswith("Requires-Dist:") and "extra ==" not in line]
    assert sorted(p.split("==")[0] for p in lowest) == ["fmpy", "numpy", "pandas"]
    python = venv(work / "venv", *lowest)
    subprocess.run([str(python), "-m", "pip", "install", "--quiet", "--no-deps", str(wheel)], check=True)
    assert python_map(python, work) == rust_table
    shutil.rmtree(work, ignore_errors=True)


@pytest.fixture(scope="module")
def arm64_python(tmp_path_factory):
    """Debian's arm64 Python 3.11 in a root made by mmdebstrap (extracted only: no
    maintainer script needs to run), started through qemu-aarch64 -L."""
    root = outside("arm64root")
    tar = root / "root.tar"
    done = subprocess.run(
        ["mmdebstrap", "--quiet", "--variant=extract", "--arch=arm64", "--include=python3,libpython3.11-stdlib,python3.11-minimal,libstdc++6", "bookworm", str(tar)],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    sysroot = root / "sysroot"
    sysroot.mkdir()
    subprocess.run(["tar", "-xf", str(tar), "-C", str(sysroot)], check=True)
    tar.unlink()
    yield sysroot, ["qemu-aarch64", "-L", str(sysroot)]
    shutil.rmtree(root, ignore_errors=True)


def test_the_wheel_on_aarch64_runs_the_aarch64_binary_and_gives_the_same_table(release, rust_table, arm64_python, tmp_path_factory):
    """fmpy 0.3.32 names aarch64 Linux `linux64` for FMI 2.0 (FMPy issue #395): the
    package names the FMU's aarch64-linux library itself. The wheel and its
    dependencies' aarch64 wheels are installed by pip for that platform; the
    arm64 Python runs the map under qemu-user."""
    sysroot, qemu = arm64_python
    work = outside("wheel-arm64")
    site = work / "site"
    wheel = release / f"quadleg-{VERSION}-py3-none-any.whl"
    done = subprocess.run(
        [sys.executable, "-m", "pip", "install", "--quiet", "--disable-pip-version-check", "--target", str(site)]
        + ["--platform", "manylinux2014_aarch64", "--platform", "manylinux_2_28_aarch64", "--platform", "manylinux_2_17_aarch64"]
        + ["--python-version", "3.11", "--implementation", "cp", "--abi", "cp311", "--only-binary=:all:", str(wheel)],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    python = sysroot / "usr/bin/python3.11"
    env = clean_env() | {"PYTHONPATH": str(site)}
    probe = subprocess.run(
        [*qemu, str(python), "-c", "import platform, fmpy; print(platform.machine(), fmpy.platform)"],
        cwd=work, env=env, capture_output=True, text=True, timeout=300,
    )
    assert probe.returncode == 0, probe.stderr
    # fmpy also says on import that it has no aarch64 logging proxy, which the
    # package does not use (python/quadleg/fmu_runner.py).
    assert probe.stdout.strip().splitlines()[-1].split() == ["aarch64", "linux64"], "fmpy's own rule would load the x86-64 library"
    (work / "map.toml").write_text(SCENARIO)
    done = subprocess.run(
        [*qemu, str(python), "-m", "quadleg", "map", "map.toml", "--out", "out"],
        cwd=work, env=env, capture_output=True, text=True, timeout=1800,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    assert (work / "out/map.csv").read_bytes() == rust_table, "aarch64's table is x86-64's, bit for bit"
    shutil.rmtree(work, ignore_errors=True)


def test_the_units_pass_systemd_analyze_verify(bundle, tmp_path_factory):
    """The shipped units, with /opt/quadleg replaced by where the bundle is."""
    units = outside("units")
    for u in UNITS:
        text = (bundle / "share/quadleg/systemd" / u).read_text()
        assert "/opt/quadleg/bin/" in text
        (units / u).write_text(text.replace("/opt/quadleg", str(bundle)))
    done = subprocess.run(["systemd-analyze", "verify", *[str(units / u) for u in UNITS]], capture_output=True, text=True, cwd=units)
    assert done.returncode == 0 and not (done.stdout + done.stderr).strip(), done.stdout + done.stderr
    plant, run, bridge = ((bundle / "share/quadleg/systemd" / u).read_text() for u in UNITS)
    for unit in (plant, run):
        for key in ["LimitRTPRIO=80", "LimitMEMLOCK=infinity", "CPUAffinity=", "--rt-priority 80", "User=quadleg"]:
            assert key in unit
    assert "PartOf=quadleg-plant.service" in run and "After=quadleg-plant.service" in run
    assert "ExecStartPre=/opt/quadleg/bin/quadleg-run --check" in run
    assert "Restart=on-failure" in plant and "Restart=on-failure" in bridge
    # A unit systemd cannot read is caught by the same check.
    (units / "quadleg-bridge.service").write_text(bridge.replace("Restart=", "Restrat=").replace("/opt/quadleg", str(bundle)))
    done = subprocess.run(["systemd-analyze", "verify", str(units / "quadleg-bridge.service")], capture_output=True, text=True, cwd=units)
    assert "Restrat" in done.stdout + done.stderr
    shutil.rmtree(units, ignore_errors=True)


class Started:
    """A process of the bundle, ready once its stderr says `ready`; its stderr
    drained on a thread; stopped by its PID."""

    def __init__(self, argv, ready, cwd, prefix=()):
        self.proc = subprocess.Popen([*prefix, *map(str, argv)], stderr=subprocess.PIPE, text=True, cwd=cwd, env=clean_env())
        self.lines = []
        deadline = time.monotonic() + 120
        while not any(ready in line for line in self.lines):
            line = self.proc.stderr.readline()
            assert line and time.monotonic() < deadline, f"{argv[0]} exited or hung: {self.lines[-5:]}"
            self.lines.append(line)
        threading.Thread(target=lambda: self.lines.extend(self.proc.stderr), daemon=True).start()

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                return self.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
        return self.proc.wait()


def run_a_leg(bundle, work, prefix=(), period=None):
    """The bundle's plant, bridge and runner on one leg, from `work` (no
    --fmu: the runner finds the bundle's); a zenoh client counts the telemetry."""
    leg = unique_leg("dist")
    timing = ["--period", str(period)] if period else []
    started = []
    try:
        started.append(Started([bundle / "bin/quadleg-plant", "--real-time", "--leg", leg, *timing], "serving", work, prefix))
        port = free_port()
        started.append(Started([bundle / "bin/quadleg-bridge", "--port", port], "zenoh on", work, prefix))
        session = zenoh_client(port)
        samples = []
        sub = session.declare_subscriber(f"quadleg/{leg}/telemetry", lambda s: samples.append(s))
        sets = ["--set", f"control_period={period}", "--set", "controller=SMC"] if period else []
        done = subprocess.run(
            [*prefix, str(bundle / "bin/quadleg-run"), "--leg", leg, "--stats", "stats.json", "--plant-timeout", "2", *sets],
            cwd=work, env=clean_env(), capture_output=True, text=True, timeout=600,
        )
        assert done.returncode == 0, done.stderr[-3000:]
        time.sleep(1.0)  # the last telemetry on its way through the bridge
        sub.undeclare()
        session.close()
        return json.loads((work / "stats.json").read_text()), samples
    finally:
        for p in reversed(started):
            p.stop()


def test_the_unpacked_bundle_runs_a_leg_with_its_own_parts(bundle, tmp_path_factory):
    work = outside("leg")
    stats, samples = run_a_leg(bundle, work)
    leg = stats["legs"][0]
    assert stats["ticks"] >= 2500 and leg["rmse_norm"] < 0.01, stats
    assert samples, "the bundle's bridge published the run's telemetry"
    shutil.rmtree(work, ignore_errors=True)


def test_the_aarch64_bundle_runs_a_leg_under_qemu_at_20_ms(release, arm64_python, tmp_path_factory):
    if not (release / bundle_name(ARM)).is_file():
        pytest.skip("the aarch64 bundle is built by `cargo xtask dist` (not --host-only): `dist --check` runs this")
    sysroot, qemu = arm64_python
    d = outside("bundle-arm64")
    arm = unpack(release, ARM, d)
    stats, samples = run_a_leg(arm, d, prefix=qemu, period=0.02)
    leg = stats["legs"][0]
    assert stats["ticks"] >= 145 and leg["rmse_norm"] < 0.01, stats
    assert samples
    shutil.rmtree(d, ignore_errors=True)


def test_check_names_what_a_badly_set_up_machine_lacks(bundle):
    """As an unprivileged user with no rtprio and 64 KiB of memlock, --rt-priority
    80 --cpu 99 misses three needed prerequisites and names the fix of each."""
    done = subprocess.run(
        ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", "--inh-caps=-all", "--bounding-set=-all"]
        + ["prlimit", "--rtprio=0", "--memlock=65536"]
        + [str(bundle / "bin/quadleg-run"), "--check", "--rt-priority", "80", "--cpu", "99"],
        cwd="/", env=clean_env(), capture_output=True, text=True,
    )
    assert done.returncode == 1, done.stdout + done.stderr
    missing = [line for line in done.stdout.splitlines() if line.startswith("MISSING")]
    assert [line.split()[1:3] for line in missing] == [["rtprio", "limit"], ["memlock", "limit"], ["CPU", "--cpu"]], done.stdout
    assert "LimitRTPRIO=80" in done.stdout and "LimitMEMLOCK=infinity" in done.stdout
    assert re.search(r"ok +FMU platform .*share/quadleg/QuadLegController.fmu has binaries/linux64/", done.stdout), done.stdout
    # The same settings as root: everything they need is there.
    ok = subprocess.run([str(bundle / "bin/quadleg-run"), "--check", "--rt-priority", "80", "--cpu", "0"], capture_output=True, text=True, cwd="/")
    assert ok.returncode == 0 and "MISSING" not in ok.stdout, ok.stdout


def test_check_and_the_runner_say_where_they_looked_for_an_fmu(bundle, tmp_path_factory):
    loose = outside("loose")
    shutil.copy2(bundle / "bin/quadleg-run", loose / "quadleg-run")
    done = subprocess.run([str(loose / "quadleg-run"), "--check"], cwd=loose, env=clean_env(), capture_output=True, text=True)
    assert done.returncode == 1
    assert "MISSING FMU platform" in done.stdout and "share/quadleg/QuadLegController.fmu" in done.stdout, done.stdout
    shutil.rmtree(loose, ignore_errors=True)


def test_the_bridge_finds_a_bundled_config_by_name(bundle, tmp_path_factory):
    """`--config robot.json5` from the bundle's share/quadleg/zenoh/: zenoh reads
    it (its router is unreachable, which a peer survives), and a name the bundle
    lacks is an error that names it."""
    work = outside("bridgecfg")
    missing = subprocess.run([str(bundle / "bin/quadleg-bridge"), "--config", "nothere.json5"], cwd=work, env=clean_env(), capture_output=True, text=True, timeout=60)
    assert missing.returncode != 0 and "nothere.json5" in missing.stderr, missing.stderr
    cfg = (bundle / "share/quadleg/zenoh/robot.json5").read_text()
    port = free_port()
    (bundle / "share/quadleg/zenoh/test-loopback.json5").write_text(cfg.replace("192.0.2.10:7447", "127.0.0.1:1").replace("127.0.0.1:7447", f"127.0.0.1:{port}"))
    b = Started([bundle / "bin/quadleg-bridge", "--config", "test-loopback.json5"], "zenoh on", work)
    try:
        from conftest import sockets_of

        assert any(p == port for _, _, p in sockets_of(b.proc.pid, listening=True))
    finally:
        b.stop()
        (bundle / "share/quadleg/zenoh/test-loopback.json5").unlink()
    shutil.rmtree(work, ignore_errors=True)
