//! Linux's real-time calls.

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
