//! The operating system's real-time tools, for the real-time plant and the
//! runner: one clock (CLOCK_MONOTONIC, in ns), absolute sleeps, SCHED_FIFO, CPU
//! affinity, locked memory and shallow idle states. Each request the OS refuses is an error to report
//! once, never a reason to stop.
//!
//! They are Linux's. Elsewhere (the FMUs' Windows build) the clock is the
//! standard library's monotonic one, sleeps are relative, and every real-time
//! request is refused as one the OS refused, with the reason.

#[cfg(not(target_os = "linux"))]
mod elsewhere;
#[cfg(target_os = "linux")]
mod linux;

#[cfg(not(target_os = "linux"))]
pub use elsewhere::*;
#[cfg(target_os = "linux")]
pub use linux::*;

/// A real-time request the OS can refuse.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Request {
    /// SCHED_FIFO at this priority (1–99).
    Fifo(i32),
    /// The calling thread pinned to this CPU.
    Cpu(usize),
    /// mlockall of present and future pages.
    LockMemory,
    /// A timer slack of 1 ns.
    TimerSlack,
    /// No idle state slower to leave than this many µs (`/dev/cpu_dma_latency`).
    IdleLatency(i32),
}

impl core::fmt::Display for Request {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Request::Fifo(p) => write!(f, "SCHED_FIFO priority {p}"),
            Request::Cpu(cpu) => write!(f, "CPU affinity {cpu}"),
            Request::LockMemory => f.write_str("mlockall"),
            Request::TimerSlack => f.write_str("timer slack"),
            Request::IdleLatency(us) => write!(f, "idle latency {us} µs"),
        }
    }
}

/// The OS refused `request`, for `reason` (its error text, or why the request
/// cannot be made here). A caller runs on without what it asked for.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{request} refused: {reason}")]
pub struct Refused {
    pub request: Request,
    pub reason: String,
}

impl Refused {
    /// `request` refused with the OS's last error.
    #[cfg(target_os = "linux")]
    fn last_os_error(request: Request) -> Self {
        Refused {
            request,
            reason: std::io::Error::last_os_error().to_string(),
        }
    }
}

/// What [`request`] got from the OS.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Granted {
    pub granted: Vec<String>,
    /// What the OS refused, each as its message.
    pub refused: Vec<String>,
}

/// Asks for a tight timer slack, and for SCHED_FIFO `priority` with locked memory
/// and no deep idle state (as cyclictest does) and CPU `cpu` when given. Each refusal is said once on stderr after `who`, and
/// the caller runs on without it.
pub fn request(who: &str, priority: Option<i32>, cpu: Option<usize>) -> Granted {
    let mut out = Granted::default();
    let mut try_ = |what: String, r: Result<(), Refused>| match r {
        Ok(()) => out.granted.push(what),
        Err(e) => {
            eprintln!("{who}: warning: {e}; running without it");
            out.refused.push(e.to_string());
        }
    };
    // The CPU first: mlockall faults in every mapped page, a long stretch in the
    // kernel that, unpinned and at SCHED_FIFO, could land on another loop's CPU
    // (measured: the plant woke 0.2 ms late while a runner started).
    if let Some(cpu) = cpu {
        try_(format!("CPU {cpu}"), pin_to(cpu));
    }
    try_("timer slack 1 ns".into(), tight_timer_slack());
    if let Some(p) = priority {
        try_(format!("SCHED_FIFO {p}"), set_fifo(p));
        try_("mlockall".into(), lock_memory());
        try_("idle latency 0 µs".into(), hold_idle_latency(0));
    }
    out
}
