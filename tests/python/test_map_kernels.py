"""`quadleg map` batched (four runs in lock-step, AVX2 where the CPU has it),
lane by lane (`--kernel portable`) and one run at a time (`--kernel scalar`)
write the same files, byte for byte: over the whole default map, and with the
portable kernel over a smaller one (the Rust tests hold it to the scalar runs
over the study)."""

import subprocess

from conftest import QUADLEG, ROOT

FILES = ["map.csv", "boundary.csv", "report.md"]


def run_map(out, *args):
    done = subprocess.run(
        [str(QUADLEG), "map", "--quiet", "--out", str(out), *map(str, args)],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert done.returncode == 0, done.stderr
    return {name: (out / name).read_bytes() for name in FILES}


def test_the_default_map_batched_is_the_scalar_map_byte_for_byte(tmp_path):
    batched = run_map(tmp_path / "batched")
    scalar = run_map(tmp_path / "scalar", "--kernel", "scalar")
    for name in FILES:
        assert batched[name] == scalar[name], f"{name} differs between the batched and the scalar map"
    rows = batched["map.csv"].decode().splitlines()
    assert len(rows) == 1 + 3 * 41 * 41
    # Not a map of nothing: most runs finish, and the rows carry numbers.
    assert sum(",ok," in r for r in rows) > 4000


def test_the_portable_kernel_is_the_batched_one(tmp_path):
    scenario = tmp_path / "small.toml"
    text = (ROOT / "scenarios/map.toml").read_text()
    text = text.replace("count = 41 }", "count = 9 }")
    assert text.count("count = 9 }") == 2
    scenario.write_text(text)
    batched = run_map(tmp_path / "batched", "--scenario", scenario)
    portable = run_map(tmp_path / "portable", "--scenario", scenario, "--kernel", "portable")
    assert batched == portable
