"""Runs the FMU in lock-step with `quadleg-plant --leg leg0`, paced at 1 kHz of wall
time as on a robot, so a telemetry subscriber can watch the leg move."""

import sys
import time

from fmpy import simulate_fmu

fmu = sys.argv[1] if len(sys.argv) > 1 else "target/fmu/QuadLegController.fmu"
start = time.perf_counter()


def real_time(t, recorder):
    time.sleep(max(0.0, start + t - time.perf_counter()))
    return True


r = simulate_fmu(fmu, stop_time=3, output_interval=0.001, step_finished=real_time,
                 start_values={"plant": 3, "leg": "leg0", "controller": 3})
print(f"ATJ over shared memory: RMSE {r['rmse_norm'][-1] * 1e3:.3f} mm, energy {r['energy'][-1]:.4f} J")
