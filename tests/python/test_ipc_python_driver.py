"""docs/ipc.md is enough to write a protocol-2 joint driver: the Python driver it
shows keeps its own clock and serves a whole quadleg-run run."""

import json
import subprocess
import sys

from conftest import ROOT, RUN, documented, unique_leg


def test_the_documented_python_driver_serves_a_real_time_run(tmp_path):
    code = documented("ipc.md", "python-driver")
    leg = unique_leg("pydrv")
    driver = subprocess.Popen([sys.executable, "-c", code, leg], stdout=subprocess.PIPE, text=True, cwd=ROOT)
    try:
        assert driver.stdout.readline().strip() == "serving"
        stats = tmp_path / "stats.json"
        r = subprocess.run(
            [str(RUN), "--leg", leg, "--duration", "0.5", "--stats", str(stats)],
            capture_output=True, text=True, timeout=60,
        )
        assert r.returncode == 0, r.stderr
        s = json.loads(stats.read_text())
        # The runner followed the driver's clock to t = 0.5 s; a Python clock
        # misses some deadlines, and the counts say how many.
        assert s["ticks"] >= 100, s
        assert s["legs"][0]["leg"] == leg
        assert s["legs"][0]["misses"] < 500
        assert s["command_latency_us"]["p50"] > 0
    finally:
        driver.kill()
        driver.wait(timeout=10)
