//! The line `quadleg-run` keeps up to date on a terminal, once a second, so that a
//! long run shows it is alive: periods, misses, the worst wake-up so far and the
//! plant's state. Off with `--quiet` or when stderr is not a terminal (a log, a
//! pipe, a service), where the summary at the end is what is read.

use std::io::{IsTerminal, Write};

use quadleg_msgs::state_status;

/// How often the line is redrawn.
pub const EVERY_NS: u64 = 1_000_000_000;

/// Whether to draw the line at all.
pub fn wanted(quiet: bool) -> bool {
    !quiet && std::io::stderr().is_terminal()
}

/// The line's state: when it is next due, and whether anything was drawn.
pub struct StatusLine {
    next_ns: u64,
    drawn: bool,
}

impl StatusLine {
    pub fn new(now_ns: u64) -> Self {
        Self {
            next_ns: now_ns + EVERY_NS,
            drawn: false,
        }
    }

    /// Redraws the line when a second has passed; `line` is built only then,
    /// so the loop pays one comparison a period.
    pub fn update(&mut self, now_ns: u64, line: impl FnOnce() -> String) {
        if now_ns < self.next_ns {
            return;
        }
        self.next_ns = now_ns + EVERY_NS;
        self.drawn = true;
        // A failed write to a terminal costs the loop nothing further.
        let _ = write!(std::io::stderr().lock(), "\r\x1b[2K{}", line());
    }

    /// Ends the line so that the summary starts on a fresh one.
    pub fn finish(&mut self) {
        if self.drawn {
            let _ = writeln!(std::io::stderr().lock());
            self.drawn = false;
        }
    }
}

/// The plant's state in a word, from a state's status bits (the worst first).
pub fn plant_state(status: u32) -> &'static str {
    use state_status::*;
    [
        (DIVERGED, "diverged"),
        (WATCHDOG, "watchdog"),
        (SAFE, "safe"),
        (WAITING, "waiting for a command"),
        (MISSED, "missed the last deadline"),
        (SATURATED, "torque clipped"),
    ]
    .into_iter()
    .find(|(bit, _)| status & bit != 0)
    .map_or("running", |(_, word)| word)
}

/// The line itself.
pub fn line(t: f64, periods: u64, misses: u64, worst_wake_us: f64, plant: &str) -> String {
    format!(
        "quadleg-run: t = {t:.1} s, {periods} periods, {misses} missed, worst wake-up {worst_wake_us:.0} µs, plant {plant}"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_worst_state_is_named() {
        use state_status::*;
        assert_eq!(plant_state(0), "running");
        assert_eq!(plant_state(SATURATED | MISSED), "missed the last deadline");
        assert_eq!(plant_state(DIVERGED | WAITING), "diverged");
        assert_eq!(
            line(12.04, 12040, 3, 312.4, "running"),
            "quadleg-run: t = 12.0 s, 12040 periods, 3 missed, worst wake-up 312 µs, plant running"
        );
    }

    #[test]
    fn the_line_is_drawn_once_a_second() {
        let mut s = StatusLine::new(0);
        let mut drawn = 0;
        for now in (0..3 * EVERY_NS + 1).step_by(1_000_000) {
            s.update(now, || {
                drawn += 1;
                String::new()
            });
        }
        assert_eq!(drawn, 3);
        s.finish();
    }
}
