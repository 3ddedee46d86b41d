"""Where late wake-ups and missed deadlines come from, read from the kernel's own
trace (ftrace, through tracefs): for each wake-up of a traced thread, how late
the timer interrupt came and how long the woken thread then waited for its CPU,
and which task held it meanwhile. Used by bench_realtime.py; also a script:

    python3 tests/python/rt_trace.py TRACE [THREAD,...]

reads a saved /sys/kernel/tracing/trace (the events of `EVENTS`, trace_clock
mono) and prints each late wake-up with its cause."""

import collections
import contextlib
import dataclasses
import re
import sys
from pathlib import Path

TRACEFS = Path("/sys/kernel/tracing")
EVENTS = [
    "sched:sched_switch", "sched:sched_wakeup", "sched:sched_waking",
    "timer:hrtimer_start", "timer:hrtimer_expire_entry",
    "irq_vectors:local_timer_entry", "irq:irq_handler_entry", "irq:softirq_entry",
    "exceptions:page_fault_user", "workqueue:workqueue_execute_start",
]
LINE = re.compile(r"^\s*(.+?)-(\d+)\s+\[(\d+)\]\s+\S+\s+([\d.]+):\s+(\w+):\s*(.*)$")


@dataclasses.dataclass(frozen=True)
class Event:
    t_us: float
    cpu: int
    comm: str
    pid: int
    name: str
    args: str


@dataclasses.dataclass(frozen=True)
class Wakeup:
    """One timed sleep's end: the timer's expiry, the interrupt that handled it,
    and the switch to the woken thread."""

    thread: str
    cpu: int
    expires_us: float
    irq_delay_us: float
    sched_delay_us: float
    held_by: str
    # The task the interrupt came in, when the CPU traced anything between the
    # expiry and the interrupt (None: it traced nothing, so it was not running).
    busy_before_irq: str | None

    @property
    def latency_us(self):
        return self.irq_delay_us + self.sched_delay_us

    def cause(self):
        """The larger share of the delay, in words."""
        if self.irq_delay_us >= self.sched_delay_us:
            if self.busy_before_irq:
                return f"the timer interrupt came late: {self.busy_before_irq} ran with interrupts off"
            return "the timer interrupt came late: the CPU traced nothing meanwhile (the hypervisor held it)"
        return f"the CPU was held by {self.held_by}"


def available():
    """Whether this process may set tracefs up (root, tracefs mounted)."""
    return (TRACEFS / "set_event").exists() and (TRACEFS / "tracing_on").stat().st_mode & 0o200 != 0


class Recording:
    """The trace text of a `recording` block, once the block has ended."""

    text = ""


@contextlib.contextmanager
def recording(buffer_kb=30000):
    """Traces `EVENTS` on every CPU while the block runs, and keeps the trace in
    memory (a file would be written back to disk in the next measurement).
    tracefs is the machine's: what was set before is set back after."""
    names = ["tracing_on", "current_tracer", "trace_clock", "buffer_size_kb"]
    saved = {n: (TRACEFS / n).read_text() for n in names}
    saved_events = (TRACEFS / "set_event").read_text()
    clock = re.search(r"\[(\w+)\]", saved["trace_clock"]).group(1)
    current = saved["current_tracer"].strip()
    try:
        (TRACEFS / "tracing_on").write_text("0")
        (TRACEFS / "current_tracer").write_text("nop")
        (TRACEFS / "trace_clock").write_text("mono")
        (TRACEFS / "buffer_size_kb").write_text(str(buffer_kb))
        (TRACEFS / "trace").write_text("")
        (TRACEFS / "set_event").write_text("\n".join(EVENTS) + "\n")
        (TRACEFS / "tracing_on").write_text("1")
        rec = Recording()
        yield rec
        (TRACEFS / "tracing_on").write_text("0")
        rec.text = (TRACEFS / "trace").read_text()
    finally:
        (TRACEFS / "tracing_on").write_text("0")
        (TRACEFS / "set_event").write_text(saved_events if saved_events.strip() else "\n")
        (TRACEFS / "trace").write_text("")
        (TRACEFS / "trace_clock").write_text(clock)
        (TRACEFS / "buffer_size_kb").write_text(saved["buffer_size_kb"].strip())
        (TRACEFS / "current_tracer").write_text(current)
        (TRACEFS / "tracing_on").write_text(saved["tracing_on"].strip())


def parse(text):
    """The trace's events, in order."""
    out = []
    for line in text.splitlines():
        m = LINE.match(line)
        if m:
            out.append(Event(float(m[4]) * 1e6, int(m[3]), m[1], int(m[2]), m[5], m[6]))
    return out


def _field(args, key):
    return re.search(rf"\b{key}=(\S+)", args).group(1)


def wakeups(events, threads):
    """Every timed sleep's end of the threads named in `threads` (their comm)."""
    armed = {}  # hrtimer -> (pid, thread, expiry)
    fired = {}  # pid -> (thread, expiry, interrupt time)
    # cpu -> its last event that is not an interrupt's entry: an interrupt that
    # wakes a halted CPU is no sign that it ran.
    last = {}
    work = {}  # cpu -> the work item its kworker began last
    out = []
    for e in events:
        if e.name == "workqueue_execute_start":
            # "work struct 0x…: function vmstat_update"
            work[e.cpu] = e.args.rsplit(" ", 1)[-1]
        if not (e.name.endswith("_entry") and e.name != "softirq_entry"):
            last[e.cpu] = e.t_us
        if e.name == "hrtimer_start" and "function=hrtimer_wakeup" in e.args and e.comm in threads:
            armed[_field(e.args, "hrtimer")] = (e.pid, e.comm, int(_field(e.args, "expires")) / 1000)
        elif e.name == "hrtimer_expire_entry" and "function=hrtimer_wakeup" in e.args:
            hit = armed.pop(_field(e.args, "hrtimer"), None)
            if hit:
                pid, thread, expires = hit
                # An idle CPU that halted again counts as one that did not run.
                busy = e.comm if last.get(e.cpu, 0.0) > expires and e.pid != 0 else None
                fired[pid] = (thread, expires, e.t_us, busy)
        elif e.name == "sched_switch":
            hit = fired.pop(int(_field(e.args, "next_pid")), None)
            if hit:
                thread, expires, irq, busy = hit
                held = re.search(r"prev_comm=(.+?) prev_pid", e.args).group(1)
                if held.startswith("kworker/") and e.cpu in work:
                    held += f" ({work[e.cpu]})"
                out.append(Wakeup(thread, e.cpu, expires, irq - expires, e.t_us - irq, held, busy))
    return out


def late_periods(events, runner="quadleg-run", period_us=1000, spin_us=100, deadline_us=500):
    """The periods whose command the runner finished after the deadline: its sleep
    for the next period began later than P + D. Each as (P, µs after P)."""
    out = []
    first = None
    for e in events:
        if e.name == "hrtimer_start" and e.comm == runner and "mode=ABS" in e.args and "function=hrtimer_wakeup" in e.args:
            start = int(_field(e.args, "expires")) / 1000 + spin_us - period_us
            first = first or start
            done = e.t_us - start
            # The first periods are the run's start: the plant counts no miss
            # before the first command.
            if start > first + 5 * period_us and deadline_us < done < 20 * period_us:
                out.append((start, done))
    return out


def explain(events, threads, late_us=200.0, **period):
    """The late wake-ups by thread and cause, and each late period with the
    runner's and the plant's wake-ups at its start."""
    ws = wakeups(events, set(threads))
    by = collections.defaultdict(collections.Counter)
    for w in ws:
        if w.latency_us > late_us:
            by[w.thread][w.cause()] += 1
    counts = collections.Counter(w.thread for w in ws)
    # A period's command is late when either process woke late into it: a
    # wake-up due before the deadline that came after the period had begun.
    deadline_us = period.get("deadline_us", 500)
    periods = []
    for start, done in late_periods(events, **period):
        near = [w for w in ws if w.thread in ("quadleg-run", "quadleg-plant") and w.latency_us > late_us
                and w.expires_us <= start + deadline_us and w.expires_us + w.latency_us > start]
        if near:
            w = max(near, key=lambda w: w.expires_us + w.latency_us)
            why = f"{w.thread} woke {w.latency_us:.0f} µs late at {w.expires_us - start:+.0f} µs: {w.cause()}"
        else:
            why = "neither woke late into the period"
        periods.append({"period_start_us": start, "done_after_us": done, "why": why})
    # Page faults inside each thread's loop: after its first 50 ms of absolute
    # sleeps (a start's sleeps are relative).
    sleeps = collections.defaultdict(list)
    for e in events:
        if e.name == "hrtimer_start" and e.comm in threads and "function=hrtimer_wakeup" in e.args and "mode=ABS" in e.args:
            sleeps[e.comm].append(e.t_us)
    faults = collections.Counter(
        e.comm for e in events
        if e.name == "page_fault_user" and e.comm in sleeps and sleeps[e.comm][0] + 50e3 < e.t_us < sleeps[e.comm][-1])
    return {
        "wakeups": dict(counts),
        "late": {t: dict(c) for t, c in by.items()},
        "late_periods": periods,
        "user_page_faults": dict(faults),
    }


def main():
    threads = sys.argv[2].split(",") if len(sys.argv) > 2 else ["quadleg-run", "quadleg-plant", "cyclictest"]
    r = explain(parse(Path(sys.argv[1]).read_text()), threads)
    for t, n in r["wakeups"].items():
        print(f"{t}: {n} timed wake-ups")
        for cause, k in r["late"].get(t, {}).items():
            print(f"  {k} later than 200 µs: {cause}")
    for p in r["late_periods"]:
        print(f"period at {p['period_start_us'] / 1e6:.6f} s done {p['done_after_us']:.0f} µs after its start: {p['why']}")


if __name__ == "__main__":
    main()
