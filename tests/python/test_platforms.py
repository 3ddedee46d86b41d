"""Every platform's binary, run: the FMUs carry x86_64-linux, aarch64-linux and
x86_64-windows binaries, and the FMI host built for each platform
(`testkit/src/bin/quadleg-fmi-host.rs`) runs the same call sequences through
them, natively, under qemu-user and under Wine, and the native host again under
qemu-x86_64 on a CPU without FMA (glibc would pick other code there; the
model's own math does not). Every number must be the native run's, bit for bit;
the misuse cases must give the same statuses and messages. The aarch64 plant
and runner run under qemu in real time.

`cargo xtask test` builds the hosts and says where they are in QUADLEG_PLATFORMS."""

import contextlib
import json
import os
import re
import shutil
import struct
import subprocess
import threading
import uuid
import zipfile
from pathlib import Path

import pytest

from conftest import FMU, FMU3, PLANT_FMU, PLANT_FMU3, SSP, ROOT, study_run

# Written by `cargo xtask test`: each platform's runner, host and environment.
PLATFORMS = json.loads(os.environ.get("QUADLEG_PLATFORMS", "{}"))
TUPLES = ["x86_64-linux", "aarch64-linux", "x86_64-windows"]
FMI2_FOLDER = {"x86_64-linux": "linux64", "aarch64-linux": "aarch64-linux", "x86_64-windows": "win64"}
EXTENSION = {"x86_64-linux": "so", "aarch64-linux": "so", "x86_64-windows": "dll"}
# An x86-64 CPU without FMA (or AVX), for qemu-x86_64's `-cpu`.
NO_FMA_CPU = "Nehalem"
# Seconds an emulated run may take before the test calls it hung.
LIMIT = 600


@contextlib.contextmanager
def serving(argv, env=None):
    """A plant process started with `argv`, once it says it is serving; its
    stderr drained on a thread; stopped by its PID at the end."""
    p = subprocess.Popen(argv, stderr=subprocess.PIPE, text=True, env=env)
    try:
        # Under Wine, iceoryx2 logs the missing GetFinalPathNameByHandleA first.
        seen = []
        while not any("serving" in line for line in seen):
            line = p.stderr.readline()
            assert line, f"the plant exited: {seen[-5:]}"
            seen.append(line)
        threading.Thread(target=p.stderr.read, daemon=True).start()
        yield p
    finally:
        p.terminate()
        try:
            p.wait(timeout=30)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


def hosts():
    assert PLATFORMS, "QUADLEG_PLATFORMS is not set: run these tests through `cargo xtask test`"
    return PLATFORMS["hosts"]


def binaries(archive, fmi):
    """(tuple, entry name) of every platform binary in an FMU archive."""
    names = zipfile.ZipFile(archive).namelist()
    identifier = Path(archive).stem
    out = {}
    for t in TUPLES:
        folder = FMI2_FOLDER[t] if fmi == 2 else t
        name = f"binaries/{folder}/{identifier}.{EXTENSION[t]}"
        if name in names:
            out[t] = name
    return out, names


@pytest.mark.parametrize("archive,fmi", [(FMU, 2), (PLANT_FMU, 2), (FMU3, 3), (PLANT_FMU3, 3)])
def test_every_fmu_carries_all_three_platforms_and_one_description(archive, fmi):
    found, names = binaries(archive, fmi)
    assert sorted(found) == sorted(TUPLES), names
    assert names.count("modelDescription.xml") == 1
    # Nothing else under binaries/: no stray platform, no debug files.
    assert sorted(n for n in names if n.startswith("binaries/")) == sorted(found.values())


@pytest.mark.parametrize("fmi2,fmi3", [(FMU, FMU3), (PLANT_FMU, PLANT_FMU3)])
def test_the_fmi3_archives_carry_the_very_binaries_the_host_runs(fmi2, fmi3):
    """One cdylib exports both standards: the FMI 3.0 archive's binaries are the
    FMI 2.0 archive's byte for byte, so running one runs the other."""
    a, _ = binaries(fmi2, 2)
    b, _ = binaries(fmi3, 3)
    for t in TUPLES:
        assert zipfile.ZipFile(fmi2).read(a[t]) == zipfile.ZipFile(fmi3).read(b[t]), t


def test_the_ssp_copies_carry_all_three_platforms_too(tmp_path):
    ssp = zipfile.ZipFile(SSP)
    for inner in ["resources/QuadLegController.fmu", "resources/QuadLegPlant.fmu"]:
        path = tmp_path / Path(inner).name
        path.write_bytes(ssp.read(inner))
        found, _ = binaries(path, 2)
        assert sorted(found) == sorted(TUPLES), inner


def elf_machine(data):
    assert data[:4] == b"\x7fELF", "an ELF file"
    return struct.unpack_from("<H", data, 18)[0]


def pe_machine(data):
    assert data[:2] == b"MZ", "a PE file"
    offset = struct.unpack_from("<I", data, 0x3C)[0]
    assert data[offset : offset + 4] == b"PE\0\0"
    return struct.unpack_from("<H", data, offset + 4)[0]


def highest_glibc(path):
    """The highest GLIBC_x.y version the ELF file at `path` needs (objdump -p)."""
    text = subprocess.run(["objdump", "-p", str(path)], capture_output=True, text=True, check=True).stdout
    versions = {tuple(int(x) for x in m) for m in re.findall(r"GLIBC_(\d+)\.(\d+)", text)}
    assert versions, f"{path} names no glibc version"
    return max(versions)


def test_each_binary_is_its_platform_and_the_linux_ones_need_at_most_glibc_2_28(tmp_path):
    seen = {}
    for archive in [FMU, PLANT_FMU]:
        found, _ = binaries(archive, 2)
        for t, name in found.items():
            data = zipfile.ZipFile(archive).read(name)
            if t == "x86_64-windows":
                assert pe_machine(data) == 0x8664, name  # IMAGE_FILE_MACHINE_AMD64
                continue
            assert elf_machine(data) == {"x86_64-linux": 62, "aarch64-linux": 183}[t], name
            path = tmp_path / f"{t}-{Path(name).name}"
            path.write_bytes(data)
            seen[f"{Path(archive).stem} {t}"] = highest_glibc(path)
    robot = Path(PLATFORMS["aarch64_bin"]) if PLATFORMS else None
    assert robot is not None, "QUADLEG_PLATFORMS is not set"
    for exe in ["quadleg-plant", "quadleg-run"]:
        data = (robot / exe).read_bytes()
        assert elf_machine(data) == 183, exe
        seen[f"{exe} aarch64-linux"] = highest_glibc(robot / exe)
    print("highest GLIBC_ needed:", {k: "%d.%d" % v for k, v in seen.items()})
    assert all(v <= (2, 28) for v in seen.values()), seen


@pytest.fixture(scope="module")
def unpacked(tmp_path_factory):
    """The two FMI 2.0 FMUs, unpacked once."""
    out = {}
    for archive in [FMU, PLANT_FMU]:
        d = tmp_path_factory.mktemp(archive.stem)
        zipfile.ZipFile(archive).extractall(d)
        out[archive.stem] = d
    return out


def host_of(platform):
    """The FMI host of `platform`; `x86_64-linux-no-fma` is the native one under
    qemu-x86_64 on a CPU without FMA."""
    if platform == "x86_64-linux-no-fma":
        h = hosts()["x86_64-linux"]
        qemu = shutil.which("qemu-x86_64")
        assert qemu, "qemu-x86_64 is missing (Debian's qemu-user)"
        return {**h, "runner": [qemu, "-cpu", NO_FMA_CPU, *h["runner"]]}
    return hosts()[platform]


def host(platform, *args):
    """Runs the FMI host of `platform` with `args` (paths as that platform writes them)."""
    h = host_of(platform)
    wine = platform == "x86_64-windows"
    argv = [f"Z:{a}" if wine and isinstance(a, Path) else str(a) for a in args]
    env = {**os.environ, **h["env"]}
    r = subprocess.run(h["runner"] + [h["host"], *argv], capture_output=True, text=True, env=env, timeout=LIMIT)
    assert r.returncode == 0, f"{platform} host failed ({r.returncode}):\n{r.stderr[-3000:]}"
    return r.stdout.splitlines()


def numbers(lines):
    """{tag: [floats]} of every line that carries numbers, and the other lines."""
    values, words = {}, []
    for line in lines:
        parts = line.split(" ")
        if parts[0] in ("step", "tau", "state") and parts[1].isdigit():
            values[" ".join(parts[:2])] = [float(x) for x in parts[2:]]
        elif parts[0] == "metrics":
            values["metrics"] = [float(x) for x in parts[1:]]
        else:
            words.append(line)
    return values, words


def agree(native, other, platform):
    """Every number the native run's, bit for bit (both print each double in
    its shortest exact form); every other line equal. Returns how many numbers
    were compared."""
    a, wa = numbers(native)
    b, wb = numbers(other)
    assert wa == wb, f"{platform}: the run's other lines differ"
    assert a.keys() == b.keys(), f"{platform}: not the same steps"
    compared = 0
    for tag, xs in a.items():
        ys = b[tag]
        assert len(xs) == len(ys), tag
        for i, (x, y) in enumerate(zip(xs, ys)):
            assert struct.pack("<d", x) == struct.pack("<d", y), f"{platform}: {tag} column {i}: {y!r} vs native {x!r}"
        compared += len(xs)
    return compared


@pytest.fixture(scope="module")
def native_runs(unpacked):
    return {c: host("x86_64-linux", "run", unpacked["QuadLegController"], c) for c in ["SMC", "TJ", "ATJ"]}


@pytest.mark.parametrize("controller", ["SMC", "TJ", "ATJ"])
def test_the_native_host_reproduces_the_study(native_runs, study, controller):
    """The host itself is right: its native run ends on the study's numbers."""
    values, words = numbers(native_runs[controller])
    assert "state restored: steps 1500..3000 again, bit for bit" in words
    assert "freed" in words
    (names,) = [w for w in words if w.startswith("outputs ")]
    columns = names.split(" ")[1:]
    last = values["step 2999"]
    run = study_run(study, controller)
    for key in ["rmse_norm", "energy"]:
        assert last[columns.index(key)] == run[key], key


OTHERS = ["aarch64-linux", "x86_64-windows", "x86_64-linux-no-fma"]


@pytest.mark.parametrize("platform", OTHERS)
@pytest.mark.parametrize("controller", ["SMC", "TJ", "ATJ"])
def test_each_platform_runs_the_nominal_run_bit_for_bit_as_native(unpacked, native_runs, platform, controller):
    other = host(platform, "run", unpacked["QuadLegController"], controller)
    compared = agree(native_runs[controller], other, platform)
    print(f"{platform} {controller}: {compared} numbers, every one the native run's")


@pytest.mark.parametrize("platform", OTHERS)
def test_each_platform_runs_the_plant_fmu_gauss_seidel_loop_bit_for_bit_as_native(unpacked, platform):
    args = ("system", unpacked["QuadLegController"], unpacked["QuadLegPlant"], "ATJ")
    native = host("x86_64-linux", *args)
    compared = agree(native, host(platform, *args), platform)
    print(f"{platform} Gauss-Seidel: {compared} numbers, every one the native run's")


@pytest.fixture(scope="module")
def native_misuse(unpacked):
    return host("x86_64-linux", "misuse", unpacked["QuadLegController"])


def test_the_misuse_cases_are_refused_natively(native_misuse):
    """The catalogue's expectations, once, on the native binary: the other
    platforms must then print the same lines."""
    cases = {}
    for line in native_misuse:
        if line.startswith("case "):
            name, statuses = line[5:].split(": ")
            cases[name] = [int(s) for s in statuses.split(" ")]
    ERROR = 3
    # The refused call, then the instance lives on (steps and reads: 0 0).
    assert cases["do_step_on_a_state"] == [ERROR, 0, 0]
    # Refused; reset; the real state still restores; it lives on.
    assert cases["set_state_to_an_instance"] == [ERROR, 0, 0, 0, 0]
    # Refused and the slot untouched (1); reset; the state restores; it lives on.
    assert cases["free_an_instance_as_state"] == [ERROR, 1, 0, 0, 0, 0]
    # fmi2FreeInstance on a state is ignored: the instance lives, the state too.
    assert cases["free_instance_on_a_state"] == [0, 0, 0]
    assert cases["made_up_and_null_instances"] == [ERROR, ERROR, 0, 0]
    assert cases["made_up_state"] == [ERROR]
    assert cases["garbage_state_bytes"] == [ERROR, 1]
    for step in ["1e300", "max", "nan", "infinity", "negative", "zero", "much_longer_than_the_path"]:
        assert cases[f"step_{step}"] == [ERROR], step
    assert cases["freed_instance"] == [ERROR]
    for case in ["duration_1e15", "period_1e-300", "mass_nan", "mass_minus_one", "substeps_max", "controller_min"]:
        assert cases[case] == [ERROR], case
    assert cases["step_in_initialization_mode"] == [ERROR]
    assert cases["run_too_long"] == [0, 0, ERROR]
    assert cases["nan_tolerance"] == [0, ERROR, 0, ERROR]
    for refused in ["wrong_guid", "model_exchange", "empty_name", "null_callbacks"]:
        assert cases[refused] == [1], f"{refused}: fmi2Instantiate returned NULL"
    assert native_misuse[-1] == "done"
    text = "\n".join(native_misuse)
    for message in [
        "the instance argument is an FMU state, not an instance",
        "one step may take at most max_step_ticks = 100000 control periods",
        "`path.duration` = 1e15 is out of range",
        "a run may have at most 4000000",
        "does not match this FMU's {",
    ]:
        assert message in text, message


@pytest.mark.parametrize("platform", ["aarch64-linux", "x86_64-windows"])
def test_each_platform_refuses_the_misuse_cases_as_native(unpacked, native_misuse, platform):
    other = host(platform, "misuse", unpacked["QuadLegController"])
    assert other == native_misuse


def test_shm_mode_works_on_windows_against_the_windows_plant_process(unpacked, native_runs):
    """iceoryx2 0.10 supports Windows: the FMU's DLL in shm mode, driven by the
    Windows host, against `quadleg-plant.exe`, both under Wine, gives the native
    embedded run's numbers, bit for bit (the plant is the same RK4)."""
    h = hosts()["x86_64-windows"]
    leg = f"win{uuid.uuid4().hex[:8]}"
    with serving(h["runner"] + [PLATFORMS["windows_plant"], "--leg", leg], {**os.environ, **h["env"]}):
        other = host("x86_64-windows", "shm", unpacked["QuadLegController"], leg, "ATJ")
    native = [l for l in native_runs["ATJ"] if not l.startswith("state ")]
    compared = agree(native, other, "x86_64-windows shm")
    print(f"x86_64-windows shm: {compared} numbers, every one the native run's")


@pytest.fixture(scope="module", autouse=True)
def wine_stops():
    """Wine's server outlives the programs by a few seconds: wait for it."""
    yield
    if PLATFORMS:
        env = {**os.environ, **hosts()["x86_64-windows"]["env"]}
        subprocess.run([PLATFORMS["wineserver"], "-w"], env=env, timeout=120)


def trace(path):
    """{k: (status, applied τ, commanded τ)} of each `--trace` row, the last of a repeated k."""
    rows = {}
    for line in Path(path).read_text().splitlines()[1:]:
        c = line.split(",")
        rows[int(c[1])] = (int(c[3]), [float(x) for x in c[10:13]], [float(x) for x in c[13:16]])
    return rows


# A 20-ms period: long enough for qemu's emulation, 150 periods over the 3-s path.
# SMC, since it tracks at that period (4.7 mm RMSE); TJ and ATJ saturate there.
PERIOD = 0.02
PERIODS = 150
CONTROLLER = "SMC"


def realtime_run(tmp_path, tag, prefix, plant, run):
    """A real-time run of the packaged FMU on `plant` and `run` (both started
    through `prefix`): the trace and the stats."""
    leg = f"{tag}{uuid.uuid4().hex[:8]}"
    stats, tr = tmp_path / f"{tag}.json", tmp_path / f"{tag}.csv"
    with serving(prefix + [str(plant), "--leg", leg, "--real-time", "--period", str(PERIOD)]):
        r = subprocess.run(
            prefix
            + [str(run), "--leg", leg, "--fmu", str(FMU), "--set", f"control_period={PERIOD}"]
            + ["--set", f"controller={CONTROLLER}"]
            + ["--stats", str(stats), "--trace", str(tr), "--plant-timeout", "2"],
            capture_output=True,
            text=True,
            timeout=LIMIT,
        )
        assert r.returncode == 0, r.stderr[-3000:]
    return trace(tr), json.loads(stats.read_text())


def test_the_aarch64_plant_and_runner_run_in_real_time_under_qemu_as_native(tmp_path):
    """Both aarch64 binaries under qemu-user (the runner loading the FMU's
    aarch64-linux binary), then both native ones, at 20 ms: every command of every
    period that met its deadline in both runs is the same."""
    from quadleg_ipc import STATE_MISSED

    robot = Path(PLATFORMS["aarch64_bin"])
    qemu = hosts()["aarch64-linux"]["runner"]
    native = Path(os.environ.get("QUADLEG_PLANT", ROOT / "target/release/quadleg-plant")).parent
    arm, arm_stats = realtime_run(tmp_path, "arm", qemu, robot / "quadleg-plant", robot / "quadleg-run")
    nat, nat_stats = realtime_run(tmp_path, "nat", [], native / "quadleg-plant", native / "quadleg-run")
    assert max(arm) >= PERIODS and max(nat) >= PERIODS, "both runs reach t_f"
    on_time = 0
    for k in range(PERIODS):
        # A period the runner slept through has no row (docs/ipc.md: it steps
        # the controller through it unsent): like a miss, the runs part there.
        if k not in arm or k not in nat:
            break
        (sa, applied_a, ta), (sn, applied_n, tn) = arm[k], nat[k]
        if (sa | sn) & STATE_MISSED:
            break
        assert ta == tn, f"tick {k}: aarch64 commanded {ta}, native {tn}"
        assert applied_a == applied_n, f"tick {k}: the plants applied different torques"
        on_time += 1
    misses = [arm_stats["legs"][0]["misses"], nat_stats["legs"][0]["misses"]]
    print(f"aarch64 under qemu: {on_time} of {PERIODS} periods on time in both runs; misses {misses}")
    assert on_time > 0
    assert arm_stats["legs"][0]["rmse_norm"] < 0.01, "SMC tracks at 20 ms under qemu too"
    if on_time == PERIODS and misses == [0, 0]:
        for key in ["rmse_norm", "energy"]:
            assert arm_stats["legs"][0][key] == nat_stats["legs"][0][key], key
