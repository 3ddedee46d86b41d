"""docs/ipc.md is enough to write a plant: the Python plant it shows serves a whole
FMU run in lock-step, answering every request by the documented rules."""

import subprocess
import sys

from conftest import CODES, PLANT_MODES, ROOT, documented, unique_leg


def test_the_documented_python_plant_serves_an_fmu_run(slave):
    code = documented("ipc.md", "python-plant")
    leg = unique_leg("py")
    plant = subprocess.Popen([sys.executable, "-c", code, leg], stdout=subprocess.PIPE, text=True, cwd=ROOT)
    try:
        assert plant.stdout.readline().strip() == "serving"
        s = slave("pyplant").instantiate()
        s.fmu.setupExperiment(startTime=0.0, stopTime=1.0)
        s.fmu.enterInitializationMode()
        s.fmu.setInteger([s.vr["controller"], s.vr["plant"]], [CODES["TJ"], PLANT_MODES["shm"]])
        s.fmu.setString([s.vr["leg"]], [leg])
        s.fmu.exitInitializationMode()
        start = s.get("q[1]", "q[2]", "q[3]")
        for k in range(500):
            s.fmu.doStep(k * 1e-3, 1e-3)
        # The plant held the leg where RESET put it, and answered all 500 steps.
        assert s.get("q[1]", "q[2]", "q[3]") == start
        assert s.get("tau[1]")[0] != 0.0, "the controller pushes against the held leg"
        assert not [m for st, _, m in s.messages if st >= 2], s.messages[-3:]
    finally:
        plant.kill()
        plant.wait(timeout=10)
