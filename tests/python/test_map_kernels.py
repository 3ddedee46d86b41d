"""`quadleg map` batched (four runs in lock-step, AVX2 where the CPU has it),
lane by lane (`--kernel portable`) and one run at a time (`--kernel scalar`)
write the same files, byte for byte: over the whole default map, and with the
portable kernel over a smaller one (the Rust tests hold it to the scalar runs
over the study). And the report takes claims 4 and 5 from a study's summary,
never by running the study again."""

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


SMALL = """
controllers = ["SMC", "TJ", "ATJ"]
mass_uncertainty = [0.0, 0.3]
deviation_mm = [10.0]
directions = [[5.0, 1.0, -3.0]]
"""


def test_the_report_takes_a_studys_verdicts_and_refuses_a_summary_that_is_not_one(tmp_path):
    scenario = tmp_path / "small.toml"
    scenario.write_text(SMALL)

    def quadleg(*args):
        return subprocess.run([str(QUADLEG), *map(str, args)], capture_output=True, text=True, timeout=300, cwd=tmp_path)

    # No results/ here: the report says that nothing is set beside the map.
    done = quadleg("map", "--quiet", "--scenario", scenario, "--out", "none")
    assert done.returncode == 0, done.stderr
    assert "No study's verdicts" in (tmp_path / "none/report.md").read_text()
    # The study's own summary: its verdicts, named by where they came from.
    assert quadleg("study", "--quiet", "--out", "results").returncode == 0
    done = quadleg("map", "--quiet", "--scenario", scenario, "--out", "with")
    assert done.returncode == 0, done.stderr
    assert "the study in `results/summary.json` says it" in (tmp_path / "with/report.md").read_text()
    # A summary that is not a study's: refused when named, before anything runs;
    # only a warning when it is the default one.
    (tmp_path / "results/summary.json").write_text('{"claims": []}')
    done = quadleg("map", "--quiet", "--scenario", scenario, "--out", "named", "--study", "results")
    assert done.returncode != 0 and "results/summary.json is not a study's summary.json" in done.stderr
    assert not (tmp_path / "named").exists()
    done = quadleg("map", "--quiet", "--scenario", scenario, "--out", "implicit")
    assert done.returncode == 0 and "warning" in done.stderr, done.stderr
    assert "No study's verdicts" in (tmp_path / "implicit/report.md").read_text()
