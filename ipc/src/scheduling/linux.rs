//! Linux's real-time calls.

use std::fs::File;
use std::io::Write;
use std::sync::Mutex;

use super::{Refused, Request};

/// CLOCK_MONOTONIC, ns: the one time base of protocol 2.
pub fn monotonic_ns() -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid out-pointer to one timespec; CLOCK_MONOTONIC always exists.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

/// Sleeps until CLOCK_MONOTONIC reads `deadline_ns` (clock_nanosleep with
/// TIMER_ABSTIME: no drift, and a signal only shortens the wait, which the loop
/// resumes). Returns at once when the deadline has passed.
pub fn sleep_until(deadline_ns: u64) {
    let ts = libc::timespec {
        tv_sec: (deadline_ns / 1_000_000_000) as libc::time_t,
        tv_nsec: (deadline_ns % 1_000_000_000) as libc::c_long,
    };
    loop {
        // SAFETY: a valid timespec; the remainder pointer may be null with TIMER_ABSTIME.
        let r = unsafe {
            libc::clock_nanosleep(
                libc::CLOCK_MONOTONIC,
                libc::TIMER_ABSTIME,
                &ts,
                std::ptr::null_mut(),
            )
        };
        if r != libc::EINTR {
            return;
        }
        if monotonic_ns() >= deadline_ns {
            return;
        }
    }
}

/// Busy-waits until `deadline_ns`: the last microseconds before a deadline, where
/// a sleep would wake too late.
pub fn spin_until(deadline_ns: u64) {
    while monotonic_ns() < deadline_ns {
        std::hint::spin_loop();
    }
}

/// SCHED_FIFO at `priority` (1–99) for the calling thread.
pub fn set_fifo(priority: i32) -> Result<(), Refused> {
    let param = libc::sched_param {
        sched_priority: priority,
    };
    // SAFETY: pid 0 is the calling thread; `param` is a valid sched_param.
    if unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) } == 0 {
        Ok(())
    } else {
        Err(Refused::last_os_error(Request::Fifo(priority)))
    }
}

/// Pins the calling thread to `cpu`.
pub fn pin_to(cpu: usize) -> Result<(), Refused> {
    // SAFETY: a zeroed cpu_set_t is a valid empty set; CPU_SET writes within it
    // for cpu < CPU_SETSIZE, which is checked first.
    unsafe {
        if cpu >= libc::CPU_SETSIZE as usize {
            return Err(Refused {
                request: Request::Cpu(cpu),
                reason: format!("beyond CPU_SETSIZE ({})", libc::CPU_SETSIZE),
            });
        }
        let mut set: libc::cpu_set_t = std::mem::zeroed();
        libc::CPU_SET(cpu, &mut set);
        if libc::sched_setaffinity(0, size_of::<libc::cpu_set_t>(), &set) == 0 {
            Ok(())
        } else {
            Err(Refused::last_os_error(Request::Cpu(cpu)))
        }
    }
}

/// Locks the process's memory, present and future, so that no page fault waits
/// for the disk in the loop.
pub fn lock_memory() -> Result<(), Refused> {
    // SAFETY: mlockall takes flags only.
    if unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) } == 0 {
        Ok(())
    } else {
        Err(Refused::last_os_error(Request::LockMemory))
    }
}

/// Timer slack of 1 ns for the calling thread: Linux otherwise lets a normal
/// thread's sleeps end up to 50 µs late, to batch wake-ups.
pub fn tight_timer_slack() -> Result<(), Refused> {
    // SAFETY: PR_SET_TIMERSLACK takes one integer argument.
    if unsafe { libc::prctl(libc::PR_SET_TIMERSLACK, 1 as libc::c_ulong) } == 0 {
        Ok(())
    } else {
        Err(Refused::last_os_error(Request::TimerSlack))
    }
}

/// Keeps every CPU out of idle states that take longer than `us` µs to leave,
/// for the rest of the process: a CPU in a deep C-state wakes the loop later.
/// The kernel holds the request while `/dev/cpu_dma_latency` stays open, so the
/// file is kept open here; a later call replaces the value.
pub fn hold_idle_latency(us: i32) -> Result<(), Refused> {
    static HELD: Mutex<Option<File>> = Mutex::new(None);
    let refused = |e: std::io::Error| Refused {
        request: Request::IdleLatency(us),
        reason: e.to_string(),
    };
    let mut held = HELD.lock().unwrap_or_else(|p| p.into_inner());
    let mut file = match held.take() {
        Some(f) => f,
        None => File::options()
            .write(true)
            .open("/dev/cpu_dma_latency")
            .map_err(refused)?,
    };
    // The device takes the value as a native-endian i32.
    file.write_all(&us.to_ne_bytes()).map_err(refused)?;
    *held = Some(file);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The kernel's current target, the smallest of every open request.
    fn target_us() -> Option<i32> {
        let bytes = std::fs::read("/dev/cpu_dma_latency").ok()?;
        Some(i32::from_ne_bytes(bytes.get(..4)?.try_into().ok()?))
    }

    #[test]
    fn an_idle_latency_request_holds_until_the_process_ends() {
        match hold_idle_latency(1234) {
            // The default target is 2 000 s; the held request lowers it, and a
            // second call replaces the value on the same open file.
            Ok(()) => {
                assert!(target_us().is_some_and(|t| t <= 1234), "{:?}", target_us());
                hold_idle_latency(0).unwrap();
                assert_eq!(target_us(), Some(0));
            }
            Err(e) => assert_eq!(e.request, Request::IdleLatency(1234), "{e}"),
        }
    }
}
