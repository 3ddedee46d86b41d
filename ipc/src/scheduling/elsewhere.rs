//! The real-time tools where Linux's are not: a monotonic clock, relative
//! sleeps, and a refusal for every real-time request.

use std::sync::OnceLock;

use super::{Refused, Request};
use std::time::{Duration, Instant};

/// Why a request is refused here.
const NOT_LINUX: &str = "needs Linux (SCHED_FIFO, mlockall, sched_setaffinity, PR_SET_TIMERSLACK and /dev/cpu_dma_latency are Linux's)";

/// Monotonic ns since this process first asked. Not comparable between
/// processes, unlike Linux's CLOCK_MONOTONIC: protocol 2 needs Linux.
pub fn monotonic_ns() -> u64 {
    static ORIGIN: OnceLock<Instant> = OnceLock::new();
    let origin = ORIGIN.get_or_init(Instant::now);
    u64::try_from(origin.elapsed().as_nanos()).unwrap_or(u64::MAX)
}

/// Sleeps until [`monotonic_ns`] reads `deadline_ns`.
pub fn sleep_until(deadline_ns: u64) {
    let now = monotonic_ns();
    if deadline_ns > now {
        std::thread::sleep(Duration::from_nanos(deadline_ns - now));
    }
}

/// Busy-waits until `deadline_ns`.
pub fn spin_until(deadline_ns: u64) {
    while monotonic_ns() < deadline_ns {
        std::hint::spin_loop();
    }
}

fn refused(request: Request) -> Result<(), Refused> {
    Err(Refused {
        request,
        reason: NOT_LINUX.to_owned(),
    })
}

pub fn set_fifo(priority: i32) -> Result<(), Refused> {
    refused(Request::Fifo(priority))
}

pub fn pin_to(cpu: usize) -> Result<(), Refused> {
    refused(Request::Cpu(cpu))
}

pub fn lock_memory() -> Result<(), Refused> {
    refused(Request::LockMemory)
}

pub fn tight_timer_slack() -> Result<(), Refused> {
    refused(Request::TimerSlack)
}

pub fn hold_idle_latency(us: i32) -> Result<(), Refused> {
    refused(Request::IdleLatency(us))
}
