//! `quadleg-run --check`: the machine's real-time prerequisites, each with what
//! was found and what to change (docs/deploy.md). A prerequisite the requested
//! settings need (`--rt-priority` needs the rtprio and memlock limits, `--cpu` an
//! online CPU, every run its FMU's binary for this platform) makes the check
//! fail; the others (isolation, the clock source, the governor, RT throttling,
//! the kernel's preemption, idle states, kernel threads that hold a CPU) are
//! advice, since a run works without them, only with later wake-ups.

use std::fmt;
use std::fs;

use quadleg_fmi::Platform;

use crate::cli::Cli;
use crate::locate;

/// One prerequisite, as found on this machine.
#[derive(Debug)]
pub struct Finding {
    pub name: &'static str,
    pub verdict: Verdict,
    /// What was found.
    pub found: String,
    /// What to change, when the verdict is not Ok.
    pub fix: String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Ok,
    /// Not met, and the requested settings need it: the check fails.
    Missing,
    /// Not met; the run works, with later wake-ups or more misses.
    Advice,
}

impl fmt::Display for Finding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let tag = match self.verdict {
            Verdict::Ok => "ok     ",
            Verdict::Missing => "MISSING",
            Verdict::Advice => "advice ",
        };
        write!(f, "{tag} {:<16} {}", self.name, self.found)?;
        if self.verdict != Verdict::Ok {
            write!(f, "\n{:25}→ {}", "", self.fix)?;
        }
        Ok(())
    }
}

/// What this machine offers, read once: the inputs of [`judge`].
#[derive(Debug, Default)]
pub struct Machine {
    /// RLIMIT_RTPRIO's soft limit (None: unlimited).
    pub rtprio: Option<u64>,
    /// RLIMIT_MEMLOCK's soft limit, bytes (None: unlimited).
    pub memlock: Option<u64>,
    pub cap_sys_nice: bool,
    pub cap_ipc_lock: bool,
    /// /sys/devices/system/cpu/online and …/isolated, as CPU numbers.
    pub online: Vec<usize>,
    pub isolated: Vec<usize>,
    pub clocksource: Option<String>,
    /// scaling_governor of the requested CPU, when cpufreq exposes one.
    pub governor: Option<String>,
    /// /proc/sys/kernel/sched_rt_runtime_us and sched_rt_period_us.
    pub rt_runtime_us: Option<i64>,
    pub rt_period_us: Option<i64>,
    /// The timer slack the loop gets after setting its own, ns.
    pub timer_slack_ns: Option<u64>,
    /// The kernel's preemption model (none, voluntary, full, lazy, rt) and where
    /// it was read; None when no source says.
    pub preemption: Option<(String, &'static str)>,
    /// The requested CPU's idle states and their exit latencies, µs (None: no
    /// cpuidle driver, so an idle CPU just halts).
    pub idle_states: Option<Vec<(String, u64)>>,
    /// Whether this process may open /dev/cpu_dma_latency, as `--rt-priority` does.
    pub idle_latency_writable: bool,
    /// Kernel threads known to run long without yielding that may run on the
    /// requested CPU.
    pub long_kernel_threads: Vec<String>,
    /// /proc/sys/vm/stat_interval, s: how often every CPU runs vmstat's work.
    pub vmstat_interval_s: Option<u64>,
}

/// Kernel threads measured holding a CPU for long stretches: DAMON's monitor
/// (kdamond.N) ran 0.4–0.9 ms at a time, twice a second, on the machine of
/// docs/performance.md, and a non-preemptible kernel lets it finish first.
const LONG_KERNEL_THREADS: [&str; 1] = ["kdamond."];

/// A kernel file's text, trimmed; None when it cannot be read.
fn text(path: &str) -> Option<String> {
    fs::read_to_string(path).ok().map(|s| s.trim().to_owned())
}

impl Machine {
    /// Reads this machine's limits, capabilities and kernel settings.
    pub fn read(cpu: Option<usize>) -> Self {
        let caps = text("/proc/self/status")
            .and_then(|s| {
                s.lines()
                    .find_map(|l| l.strip_prefix("CapEff:"))
                    .and_then(|h| u64::from_str_radix(h.trim(), 16).ok())
            })
            .unwrap_or(0);
        let governor = cpu.and_then(|c| {
            text(&format!(
                "/sys/devices/system/cpu/cpu{c}/cpufreq/scaling_governor"
            ))
        });
        Self {
            rtprio: rlimit(libc::RLIMIT_RTPRIO),
            memlock: rlimit(libc::RLIMIT_MEMLOCK),
            cap_sys_nice: caps & (1 << 23) != 0,
            cap_ipc_lock: caps & (1 << 14) != 0,
            online: text("/sys/devices/system/cpu/online")
                .map(|s| cpu_list(&s))
                .unwrap_or_default(),
            isolated: text("/sys/devices/system/cpu/isolated")
                .map(|s| cpu_list(&s))
                .unwrap_or_default(),
            clocksource: text("/sys/devices/system/clocksource/clocksource0/current_clocksource"),
            governor,
            rt_runtime_us: text("/proc/sys/kernel/sched_rt_runtime_us")
                .and_then(|s| s.parse().ok()),
            rt_period_us: text("/proc/sys/kernel/sched_rt_period_us").and_then(|s| s.parse().ok()),
            timer_slack_ns: timer_slack(),
            preemption: preemption(),
            idle_states: cpu.and_then(idle_states),
            idle_latency_writable: fs::File::options()
                .write(true)
                .open("/dev/cpu_dma_latency")
                .is_ok(),
            long_kernel_threads: cpu.map(long_kernel_threads).unwrap_or_default(),
            vmstat_interval_s: text("/proc/sys/vm/stat_interval").and_then(|s| s.parse().ok()),
        }
    }
}

/// The preemption model, from the most direct source that answers: a PREEMPT_RT
/// kernel's /sys/kernel/realtime, debugfs (root, no lockdown), the command
/// line's `preempt=`, then the version string of a kernel built with one model.
fn preemption() -> Option<(String, &'static str)> {
    if text("/sys/kernel/realtime").is_some_and(|s| s.trim() == "1") {
        return Some(("rt".into(), "/sys/kernel/realtime"));
    }
    if let Some(s) = text("/sys/kernel/debug/sched/preempt") {
        // "none voluntary (full) lazy": the current model in parentheses.
        let current = s.split_whitespace().find_map(|w| w.strip_prefix('('));
        if let Some(m) = current.and_then(|w| w.strip_suffix(')')) {
            return Some((m.into(), "/sys/kernel/debug/sched/preempt"));
        }
    }
    let cmdline = text("/proc/cmdline").unwrap_or_default();
    if let Some(m) = cmdline
        .split_whitespace()
        .find_map(|w| w.strip_prefix("preempt="))
    {
        return Some((m.into(), "the kernel command line"));
    }
    let version = text("/proc/sys/kernel/version").unwrap_or_default();
    if version.contains("PREEMPT_RT") {
        Some(("rt".into(), "the kernel's version"))
    } else if version.contains("PREEMPT ") && !version.contains("PREEMPT_DYNAMIC") {
        Some(("full".into(), "the kernel's version"))
    } else {
        None
    }
}

/// cpuidle's states of `cpu` with their exit latencies.
fn idle_states(cpu: usize) -> Option<Vec<(String, u64)>> {
    let dir = format!("/sys/devices/system/cpu/cpu{cpu}/cpuidle");
    let mut states: Vec<(usize, String, u64)> = fs::read_dir(&dir)
        .ok()?
        .flatten()
        .filter_map(|e| {
            let n: usize = e
                .file_name()
                .to_str()?
                .strip_prefix("state")?
                .parse()
                .ok()?;
            let read = |f: &str| fs::read_to_string(e.path().join(f)).ok();
            let name = read("name")?.trim().to_owned();
            let latency = read("latency")?.trim().parse().ok()?;
            Some((n, name, latency))
        })
        .collect();
    states.sort();
    Some(states.into_iter().map(|(_, n, l)| (n, l)).collect())
}

/// The threads of [`LONG_KERNEL_THREADS`] whose affinity includes `cpu`.
fn long_kernel_threads(cpu: usize) -> Vec<String> {
    let Ok(procs) = fs::read_dir("/proc") else {
        return Vec::new();
    };
    let mut out: Vec<String> = procs
        .flatten()
        .filter_map(|e| {
            let comm = fs::read_to_string(e.path().join("comm")).ok()?;
            let comm = comm.trim();
            LONG_KERNEL_THREADS
                .iter()
                .any(|k| comm.starts_with(k))
                .then_some(())?;
            let status = fs::read_to_string(e.path().join("status")).ok()?;
            let allowed = status
                .lines()
                .find_map(|l| l.strip_prefix("Cpus_allowed_list:"))?;
            cpu_list(allowed)
                .contains(&cpu)
                .then(|| format!("{comm} (pid {})", e.file_name().to_string_lossy()))
        })
        .collect();
    out.sort();
    out
}

/// A resource's soft limit; None when unlimited.
fn rlimit(resource: libc::__rlimit_resource_t) -> Option<u64> {
    let mut lim = libc::rlimit {
        rlim_cur: 0,
        rlim_max: 0,
    };
    // SAFETY: a valid out-pointer to one rlimit.
    if unsafe { libc::getrlimit(resource, &mut lim) } != 0 || lim.rlim_cur == libc::RLIM_INFINITY {
        return None;
    }
    Some(lim.rlim_cur)
}

/// The slack this thread's sleeps get once the loop has asked for 1 ns.
fn timer_slack() -> Option<u64> {
    quadleg_ipc::scheduling::tight_timer_slack().ok()?;
    // SAFETY: PR_GET_TIMERSLACK takes no argument and returns the slack.
    let slack = unsafe { libc::prctl(libc::PR_GET_TIMERSLACK) };
    u64::try_from(slack).ok()
}

/// A kernel CPU list ("0-3,6"), as numbers; an empty text is no CPU.
pub fn cpu_list(text: &str) -> Vec<usize> {
    let mut out = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (a, b) = part.split_once('-').unwrap_or((part, part));
        if let (Ok(a), Ok(b)) = (a.parse::<usize>(), b.parse::<usize>()) {
            out.extend(a..=b);
        }
    }
    out
}

/// The FMU the run would load and whether it has this platform's binary.
pub fn fmu_finding(cli: &Cli) -> Finding {
    let name = "FMU platform";
    let platform = Platform::current();
    let path = match cli.fmu.clone().map_or_else(locate::default_fmu, Ok) {
        Ok(p) => p,
        Err(looked) => {
            let looked: Vec<String> = looked.iter().map(|p| p.display().to_string()).collect();
            return Finding {
                name,
                verdict: Verdict::Missing,
                found: format!("no controller FMU; looked in {}", looked.join(", ")),
                fix:
                    "pass --fmu PATH, or unpack the bundle so that share/quadleg/ sits beside bin/"
                        .into(),
            };
        }
    };
    let Some(platform) = platform else {
        return Finding {
            name,
            verdict: Verdict::Missing,
            found: format!(
                "{}: this machine is no platform the FMU is built for",
                path.display()
            ),
            fix: "run on x86-64 Linux, aarch64 Linux or x86-64 Windows".into(),
        };
    };
    let wanted = platform.binary(2, "QuadLegController");
    let has = fs::File::open(&path)
        .ok()
        .and_then(|f| zip::ZipArchive::new(f).ok())
        .map(|mut z| z.by_name(&wanted).is_ok());
    match has {
        Some(true) => Finding {
            name,
            verdict: Verdict::Ok,
            found: format!("{} has {wanted}", path.display()),
            fix: String::new(),
        },
        Some(false) => Finding {
            name,
            verdict: Verdict::Missing,
            found: format!("{} has no {wanted}", path.display()),
            fix: format!(
                "use the release's FMU, which carries {}",
                platform.rust_target()
            ),
        },
        None => Finding {
            name,
            verdict: Verdict::Missing,
            found: format!("{}: not a readable FMU archive", path.display()),
            fix: "pass --fmu with the release's QuadLegController.fmu".into(),
        },
    }
}

/// Each prerequisite's verdict on `machine` for the settings in `cli`.
pub fn judge(cli: &Cli, m: &Machine) -> Vec<Finding> {
    let mut out = Vec::new();
    let need = |b: bool| if b { Verdict::Missing } else { Verdict::Advice };
    let ok_or = |good: bool, bad: Verdict| if good { Verdict::Ok } else { bad };
    let realtime = cli.rt_priority.is_some();

    let wanted = cli.rt_priority.unwrap_or(80);
    let rt_ok = m.cap_sys_nice || m.rtprio.is_none_or(|l| l >= wanted as u64);
    out.push(Finding {
        name: "rtprio limit",
        verdict: ok_or(rt_ok, need(realtime)),
        found: match (m.rtprio, m.cap_sys_nice) {
            (_, true) => "CAP_SYS_NICE: any SCHED_FIFO priority".into(),
            (None, _) => "unlimited".into(),
            (Some(l), _) => format!("{l} (SCHED_FIFO {wanted} needs {wanted})"),
        },
        fix: format!(
            "LimitRTPRIO={wanted} in the unit, or `@quadleg - rtprio {wanted}` in /etc/security/limits.d/quadleg.conf"
        ),
    });

    let lock_ok = m.cap_ipc_lock || m.memlock.is_none();
    out.push(Finding {
        name: "memlock limit",
        verdict: ok_or(lock_ok, need(realtime)),
        found: match (m.memlock, m.cap_ipc_lock) {
            (_, true) => "CAP_IPC_LOCK: any amount".into(),
            (None, _) => "unlimited".into(),
            (Some(l), _) => format!("{} KiB (mlockall of the whole process needs unlimited)", l / 1024),
        },
        fix: "LimitMEMLOCK=infinity in the unit, or `@quadleg - memlock unlimited` in /etc/security/limits.d/quadleg.conf".into(),
    });

    if let Some(cpu) = cli.cpu {
        out.push(Finding {
            name: "CPU",
            verdict: ok_or(m.online.contains(&cpu), Verdict::Missing),
            found: format!("--cpu {cpu}; online: {}", list(&m.online)),
            fix: "pick an online CPU for --cpu".into(),
        });
    }
    let isolated = cli.cpu.is_some_and(|c| m.isolated.contains(&c));
    out.push(Finding {
        name: "CPU isolation",
        verdict: ok_or(isolated, Verdict::Advice),
        found: match cli.cpu {
            Some(c) => format!("--cpu {c}; isolated: {}", list(&m.isolated)),
            None => format!("no --cpu; isolated: {}", list(&m.isolated)),
        },
        fix: "pin the loop with --cpu N and keep other work off it: isolcpus=N nohz_full=N on the kernel command line (or CPUAffinity= of every other unit)".into(),
    });

    let slack_ok = m.timer_slack_ns.is_some_and(|s| s <= 1);
    out.push(Finding {
        name: "timer slack",
        verdict: ok_or(slack_ok, Verdict::Advice),
        found: m
            .timer_slack_ns
            .map_or("PR_SET_TIMERSLACK refused".into(), |s| format!("{s} ns after the loop's own setting")),
        fix: "a kernel without prctl(PR_SET_TIMERSLACK) lets sleeps end 50 µs late: use SCHED_FIFO (--rt-priority), whose sleeps have none".into(),
    });

    let good_clock = [
        "tsc",
        "arch_sys_counter",
        "kvm-clock",
        "hyperv_clocksource_tsc_page",
    ];
    let clock_ok = m
        .clocksource
        .as_deref()
        .is_some_and(|c| good_clock.contains(&c));
    out.push(Finding {
        name: "clock source",
        verdict: ok_or(clock_ok, Verdict::Advice),
        found: m.clocksource.clone().unwrap_or_else(|| "unknown".into()),
        fix: "a clock source without a vDSO read (hpet, acpi_pm) costs a system call per clock read: clocksource=tsc on the kernel command line, when the TSC is stable".into(),
    });

    if cli.cpu.is_some() {
        let gov_ok = m.governor.as_deref().is_none_or(|g| g == "performance");
        out.push(Finding {
            name: "CPU governor",
            verdict: ok_or(gov_ok, Verdict::Advice),
            found: m
                .governor
                .clone()
                .unwrap_or_else(|| "not exposed (no cpufreq)".into()),
            fix: "`cpupower frequency-set -g performance`: a CPU that clocks down wakes later"
                .into(),
        });
    }

    // Throttled: real-time threads may run only `runtime` of each `period`.
    let throttled = match (m.rt_runtime_us, m.rt_period_us) {
        (Some(r), Some(p)) => r >= 0 && r < p,
        (Some(r), None) => r >= 0,
        _ => false,
    };
    out.push(Finding {
        name: "RT throttling",
        verdict: ok_or(!throttled || !realtime || cli.spin_us == 0, Verdict::Advice),
        found: m
            .rt_runtime_us
            .map_or("unknown".into(), |r| {
                let p = m.rt_period_us.map_or("?".into(), |p| p.to_string());
                format!("sched_rt_runtime_us = {r} of sched_rt_period_us = {p}")
            }),
        fix: "real-time threads are paused for what is left of each period beyond their budget (50 ms of each second by default): keep --spin-us small, or set kernel.sched_rt_runtime_us = -1 on a machine whose real-time loop is isolated".into(),
    });

    // A kernel that does not preempt its own code lets any kernel thread on the
    // loop's CPU finish its stretch before a SCHED_FIFO thread that woke runs.
    let preemptible = m
        .preemption
        .as_ref()
        .is_some_and(|(p, _)| ["full", "lazy", "rt"].contains(&p.as_str()));
    out.push(Finding {
        name: "preemption",
        verdict: ok_or(preemptible, Verdict::Advice),
        found: m.preemption.as_ref().map_or(
            "unknown (no /sys/kernel/realtime, readable debugfs, preempt= or PREEMPT in the version)".into(),
            |(p, from)| format!("{p} (from {from})"),
        ),
        fix: "boot with preempt=full (a PREEMPT_DYNAMIC kernel) or use a PREEMPT_RT kernel: without it a kernel thread keeps the CPU until it yields, and the woken loop waits".into(),
    });

    if let Some(cpu) = cli.cpu {
        let deepest = m
            .idle_states
            .as_ref()
            .and_then(|s| s.iter().map(|(_, l)| *l).max())
            .unwrap_or(0);
        let held = realtime && m.idle_latency_writable;
        out.push(Finding {
            name: "idle states",
            verdict: ok_or(deepest <= 10 || held, Verdict::Advice),
            found: match &m.idle_states {
                None => format!("CPU {cpu}: no cpuidle driver, an idle CPU halts (waking it is the firmware's or hypervisor's cost)"),
                Some(s) => {
                    let states: Vec<String> =
                        s.iter().map(|(n, l)| format!("{n} {l} µs")).collect();
                    let hold = if held {
                        "; --rt-priority holds /dev/cpu_dma_latency at 0 µs"
                    } else {
                        ""
                    };
                    format!("CPU {cpu}: {}{hold}", states.join(", "))
                }
            },
            fix: "a CPU in a deep idle state wakes the loop late: run with --rt-priority as a user that may write /dev/cpu_dma_latency (root, or a udev rule giving the quadleg group write access), or disable the states (cpupower idle-set -D 10)".into(),
        });
        let holders = !m.long_kernel_threads.is_empty();
        out.push(Finding {
            name: "kernel threads",
            verdict: ok_or(!holders || preemptible, Verdict::Advice),
            found: if holders {
                format!("may run on CPU {cpu}: {}", m.long_kernel_threads.join(", "))
            } else {
                format!("none known to hold CPU {cpu}")
            },
            fix: format!("on a kernel without preemption they delay the loop by their whole stretch (DAMON's kdamond: 0.4–0.9 ms): keep them off CPU {cpu} (`taskset -pc OTHER_CPUS PID`, or isolcpus={cpu} nohz_full={cpu}, which keep unbound kernel threads elsewhere), or stop DAMON if nothing needs it (`echo off > /sys/kernel/mm/damon/admin/kdamonds/N/state`)"),
        });
    }

    // vmstat's per-CPU work cannot be moved; it runs once per interval on every
    // CPU that is not nohz_full, and without preemption the loop waits for it.
    let vmstat_ok = preemptible || m.vmstat_interval_s.is_none_or(|s| s >= 10);
    out.push(Finding {
        name: "vmstat interval",
        verdict: ok_or(vmstat_ok, Verdict::Advice),
        found: m.vmstat_interval_s.map_or("unknown".into(), |s| format!("vm.stat_interval = {s} s")),
        fix: "sysctl vm.stat_interval=10 (or nohz_full= for the loop's CPU): each interval every CPU runs vmstat_update, which held a loop's CPU 0.2–0.6 ms on a kernel without preemption".into(),
    });
    out
}

fn list(cpus: &[usize]) -> String {
    if cpus.is_empty() {
        "none".into()
    } else {
        cpus.iter()
            .map(usize::to_string)
            .collect::<Vec<_>>()
            .join(",")
    }
}

/// Prints every finding; true when none the settings need is missing.
pub fn report(cli: &Cli) -> bool {
    let mut findings = judge(cli, &Machine::read(cli.cpu));
    findings.push(fmu_finding(cli));
    for f in &findings {
        println!("{f}");
    }
    let missing = findings
        .iter()
        .filter(|f| f.verdict == Verdict::Missing)
        .count();
    if missing == 0 {
        println!("quadleg-run --check: every prerequisite of these settings is met");
    } else {
        println!("quadleg-run --check: {missing} prerequisite(s) of these settings missing");
    }
    missing == 0
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    fn cli(args: &[&str]) -> Cli {
        Cli::try_parse_from(["quadleg-run", "--check"].iter().chain(args)).unwrap()
    }

    fn verdict(findings: &[Finding], name: &str) -> Verdict {
        findings.iter().find(|f| f.name == name).unwrap().verdict
    }

    #[test]
    fn kernel_cpu_lists_are_read() {
        assert_eq!(cpu_list("0-2,5"), [0, 1, 2, 5]);
        assert_eq!(cpu_list(""), Vec::<usize>::new());
    }

    #[test]
    fn a_priority_needs_the_rtprio_and_memlock_limits() {
        let tight = Machine {
            rtprio: Some(0),
            memlock: Some(8 << 20),
            online: vec![0, 1],
            ..Machine::default()
        };
        let f = judge(&cli(&["--rt-priority", "80"]), &tight);
        assert_eq!(verdict(&f, "rtprio limit"), Verdict::Missing);
        assert_eq!(verdict(&f, "memlock limit"), Verdict::Missing);
        assert!(f[0].fix.contains("LimitRTPRIO=80"), "{}", f[0].fix);
        // Without --rt-priority the same limits are advice only.
        let f = judge(&cli(&[]), &tight);
        assert_eq!(verdict(&f, "rtprio limit"), Verdict::Advice);
        // A limit of 80 grants 80, not 90; CAP_SYS_NICE grants any.
        let eighty = Machine {
            rtprio: Some(80),
            ..tight
        };
        assert_eq!(
            verdict(
                &judge(&cli(&["--rt-priority", "80"]), &eighty),
                "rtprio limit"
            ),
            Verdict::Ok
        );
        assert_eq!(
            verdict(
                &judge(&cli(&["--rt-priority", "90"]), &eighty),
                "rtprio limit"
            ),
            Verdict::Missing
        );
        let cap = Machine {
            cap_sys_nice: true,
            ..eighty
        };
        assert_eq!(
            verdict(&judge(&cli(&["--rt-priority", "90"]), &cap), "rtprio limit"),
            Verdict::Ok
        );
    }

    #[test]
    fn a_cpu_must_be_online_and_is_better_isolated() {
        let m = Machine {
            online: vec![0, 1],
            isolated: vec![1],
            ..Machine::default()
        };
        assert_eq!(
            verdict(&judge(&cli(&["--cpu", "4"]), &m), "CPU"),
            Verdict::Missing
        );
        assert_eq!(
            verdict(&judge(&cli(&["--cpu", "0"]), &m), "CPU isolation"),
            Verdict::Advice
        );
        assert_eq!(
            verdict(&judge(&cli(&["--cpu", "1"]), &m), "CPU isolation"),
            Verdict::Ok
        );
    }

    #[test]
    fn a_kernel_without_preemption_and_its_long_threads_are_named() {
        let m = Machine {
            online: vec![0, 1],
            preemption: Some(("none".into(), "the kernel command line")),
            long_kernel_threads: vec!["kdamond.0 (pid 344)".into()],
            ..Machine::default()
        };
        let f = judge(&cli(&["--rt-priority", "80", "--cpu", "0"]), &m);
        assert_eq!(verdict(&f, "preemption"), Verdict::Advice);
        assert_eq!(verdict(&f, "kernel threads"), Verdict::Advice);
        let vmstat = Machine {
            vmstat_interval_s: Some(1),
            preemption: m.preemption.clone(),
            ..Machine::default()
        };
        assert_eq!(
            verdict(&judge(&cli(&[]), &vmstat), "vmstat interval"),
            Verdict::Advice
        );
        let threads = f.iter().find(|f| f.name == "kernel threads").unwrap();
        assert!(threads.found.contains("kdamond.0"), "{}", threads.found);
        assert!(threads.fix.contains("nohz_full=0"), "{}", threads.fix);
        // A preemptible kernel runs the loop first: the same threads are harmless.
        let full = Machine {
            preemption: Some(("full".into(), "/sys/kernel/debug/sched/preempt")),
            ..m
        };
        let f = judge(&cli(&["--rt-priority", "80", "--cpu", "0"]), &full);
        assert_eq!(verdict(&f, "preemption"), Verdict::Ok);
        assert_eq!(verdict(&f, "kernel threads"), Verdict::Ok);
        let vmstat = Machine {
            vmstat_interval_s: Some(1),
            preemption: full.preemption.clone(),
            ..Machine::default()
        };
        assert_eq!(
            verdict(&judge(&cli(&[]), &vmstat), "vmstat interval"),
            Verdict::Ok
        );
        // An unknown model is advice, never a failure.
        let unknown = Machine {
            preemption: None,
            ..full
        };
        assert_eq!(
            verdict(&judge(&cli(&[]), &unknown), "preemption"),
            Verdict::Advice
        );
    }

    #[test]
    fn deep_idle_states_are_advice_unless_the_loop_can_hold_them_off() {
        let deep = Machine {
            online: vec![0],
            idle_states: Some(vec![("POLL".into(), 0), ("C6".into(), 133)]),
            ..Machine::default()
        };
        let rt = cli(&["--rt-priority", "80", "--cpu", "0"]);
        assert_eq!(verdict(&judge(&rt, &deep), "idle states"), Verdict::Advice);
        let writable = Machine {
            idle_latency_writable: true,
            ..deep
        };
        let f = judge(&rt, &writable);
        assert_eq!(verdict(&f, "idle states"), Verdict::Ok);
        // Without --rt-priority nothing holds them off.
        assert_eq!(
            verdict(&judge(&cli(&["--cpu", "0"]), &writable), "idle states"),
            Verdict::Advice
        );
        let none = Machine {
            idle_states: None,
            ..writable
        };
        assert_eq!(
            verdict(&judge(&cli(&["--cpu", "0"]), &none), "idle states"),
            Verdict::Ok
        );
    }

    #[test]
    fn a_missing_fmu_names_where_it_looked() {
        let f = fmu_finding(&cli(&["--fmu", "/nonexistent/QuadLegController.fmu"]));
        assert_eq!(f.verdict, Verdict::Missing);
        assert!(f.found.contains("not a readable FMU"), "{}", f.found);
    }
}
