"""rt_trace, the benchmark's reading of the kernel's trace: each late wake-up gets
the cause the trace shows, and each late period the wake-up that made it late.
The traces are written here in ftrace's text format, one case per cause."""

import subprocess
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
import rt_trace  # noqa: E402


def line(t, cpu, comm, pid, name, args):
    return f"{comm:>16}-{pid:<6} [{cpu:03d}] d..1. {t:.6f}: {name}: {args}"


def sleep(t, cpu, comm, pid, timer, expires):
    return line(t, cpu, comm, pid, "hrtimer_start",
                f"hrtimer={timer} function=hrtimer_wakeup expires={round(expires * 1e9)} "
                f"softexpires={round(expires * 1e9)} mode=ABS was_armed=0")


def fire(t, cpu, comm, pid, timer):
    return line(t, cpu, comm, pid, "hrtimer_expire_entry",
                f"hrtimer={timer} function=hrtimer_wakeup now={round(t * 1e9)}")


def switch(t, cpu, prev, prev_pid, nxt, nxt_pid):
    return line(t, cpu, prev, prev_pid, "sched_switch",
                f"prev_comm={prev} prev_pid={prev_pid} prev_prio=120 prev_state=R+ ==> "
                f"next_comm={nxt} next_pid={nxt_pid} next_prio=19")


def test_a_kernel_thread_that_held_the_cpu_is_named():
    trace = [
        sleep(10.000000, 0, "quadleg-run", 7, "a", 10.000900),
        switch(10.000010, 0, "quadleg-run", 7, "kdamond.0", 344),
        # The interrupt comes on time, in kdamond; the loop runs 600 µs later.
        fire(10.000905, 0, "kdamond.0", 344, "a"),
        switch(10.001505, 0, "kdamond.0", 344, "quadleg-run", 7),
    ]
    [w] = rt_trace.wakeups(rt_trace.parse("\n".join(trace)), {"quadleg-run"})
    assert w.irq_delay_us == pytest.approx(5, abs=0.01)
    assert w.sched_delay_us == pytest.approx(600, abs=0.01)
    assert w.cause() == "the CPU was held by kdamond.0"


def test_a_late_interrupt_on_a_silent_cpu_is_the_hypervisors():
    trace = [
        sleep(20.000000, 1, "quadleg-plant", 8, "b", 20.000500),
        switch(20.000010, 1, "quadleg-plant", 8, "swapper/1", 0),
        # Nothing at all on CPU 1 until the interrupt, 1.2 ms after the expiry.
        fire(20.001700, 1, "<idle>", 0, "b"),
        switch(20.001710, 1, "swapper/1", 0, "quadleg-plant", 8),
    ]
    [w] = rt_trace.wakeups(rt_trace.parse("\n".join(trace)), {"quadleg-plant"})
    assert w.irq_delay_us == pytest.approx(1200, abs=0.01)
    assert w.busy_before_irq is None
    assert "hypervisor" in w.cause()


def test_an_interrupt_late_behind_a_busy_task_names_it():
    trace = [
        sleep(30.000000, 0, "cyclictest", 9, "c", 30.001000),
        switch(30.000010, 0, "cyclictest", 9, "stress-ng", 50),
        line(30.001100, 0, "stress-ng", 50, "page_fault_user", "address=0x1 ip=0x2 error_code=0x6"),
        fire(30.001600, 0, "stress-ng", 50, "c"),
        switch(30.001610, 0, "stress-ng", 50, "cyclictest", 9),
    ]
    [w] = rt_trace.wakeups(rt_trace.parse("\n".join(trace)), {"cyclictest"})
    assert w.busy_before_irq == "stress-ng"
    assert w.cause() == "the timer interrupt came late: stress-ng ran with interrupts off"


def test_a_late_period_is_given_the_wake_up_that_made_it_late():
    # The runner sleeps to P - 100 µs each period (1 ms, deadline 500 µs). Six
    # periods on time, then one whose state came 700 µs late: the plant woke late.
    trace, t = [], 40.0
    for k in range(8):
        p = t + k * 1e-3
        trace.append(sleep(p - 0.0009, 1, "quadleg-plant", 8, f"p{k}", p))
        late = 700e-6 if k == 7 else 20e-6
        trace.append(fire(p + late, 1, "<idle>", 0, f"p{k}"))
        trace.append(switch(p + late + 5e-6, 1, "swapper/1", 0, "quadleg-plant", 8))
        # The runner's next sleep, begun when its command for period k went out.
        trace.append(sleep(p + late + 40e-6, 0, "quadleg-run", 7, f"r{k}", p + 1e-3 - 100e-6))
    trace.sort(key=lambda s: float(s.split("] d..1. ")[1].split(":")[0]))
    r = rt_trace.explain(rt_trace.parse("\n".join(trace)), ["quadleg-run", "quadleg-plant"])
    [period] = r["late_periods"]
    assert period["period_start_us"] == pytest.approx(40.007e6, abs=1)
    assert period["done_after_us"] == pytest.approx(740, abs=1)
    # 700 µs for the interrupt, 5 µs to switch.
    assert period["why"].startswith("quadleg-plant woke 705 µs late at +0 µs: the timer interrupt came late")
    [(cause, n)] = r["late"]["quadleg-plant"].items()
    assert n == 1 and "hypervisor" in cause
    assert "quadleg-run" not in r["late"]


@pytest.mark.skipif(not rt_trace.available(), reason="tracefs is not writable here (needs root and a mounted tracefs)")
def test_a_recording_sees_a_sleep_and_leaves_tracefs_as_it_was():
    names = ["tracing_on", "current_tracer", "trace_clock", "buffer_size_kb", "set_event"]
    before = {n: (rt_trace.TRACEFS / n).read_text() for n in names}
    with rt_trace.recording(buffer_kb=2048) as rec:
        p = subprocess.Popen(["python3", "-c", "import time; time.sleep(0.02)"])
        p.wait()
        time.sleep(0.01)
    assert {n: (rt_trace.TRACEFS / n).read_text() for n in names} == before
    # The child's 20-ms sleep: armed, fired and switched to, in this order.
    wakes = rt_trace.wakeups(rt_trace.parse(rec.text), {"python3"})
    assert wakes, rec.text[-2000:]
    assert all(w.irq_delay_us >= 0 and w.sched_delay_us >= 0 for w in wakes), wakes
