//! Faults the runner's own tests inject: commands sent late, a NaN measurement,
//! a hang while stopping. The options exist only with the `fault-injection`
//! feature, which only the runner's tests turn on (its dev-dependency on
//! itself), so the shipped `quadleg-run` has none of them; without it every hook
//! is a no-op the compiler removes.

#[cfg(feature = "fault-injection")]
mod injected {
    use std::time::Duration;

    use quadleg_ipc::scheduling::{monotonic_ns, sleep_until};

    /// The hidden `--test-*` options.
    #[derive(clap::Args, Clone, Debug, Default)]
    pub struct Faults {
        /// Test only: the ticks whose command is sent late (comma-separated).
        #[arg(long, hide = true, value_delimiter = ',')]
        test_delay_ticks: Vec<u64>,
        /// Test only: how late, µs.
        #[arg(long, hide = true, default_value_t = 0)]
        test_delay_us: u64,
        /// Test only: feed the FMU a NaN measurement at this tick (or the first
        /// one after it that the runner sees, when it slept through this one).
        #[arg(long, hide = true)]
        test_nan_at: Option<u64>,
        /// Test only: hang for this many seconds while stopping (to test a
        /// second signal).
        #[arg(long, hide = true)]
        test_hang_on_stop: Option<u64>,
    }

    impl Faults {
        /// Whether the measurement of tick `k` is replaced by NaN.
        pub fn nan_at(&self, k: u64) -> bool {
            self.test_nan_at.is_some_and(|at| k >= at)
        }

        /// Holds back the command of tick `k` if it is one to send late.
        pub fn delay(&self, k: u64) {
            if self.test_delay_ticks.contains(&k) {
                sleep_until(monotonic_ns() + self.test_delay_us.saturating_mul(1000));
            }
        }

        /// Hangs while stopping, if asked.
        pub fn hang_on_stop(&self) {
            if let Some(s) = self.test_hang_on_stop {
                std::thread::sleep(Duration::from_secs(s));
            }
        }
    }
}

#[cfg(not(feature = "fault-injection"))]
mod injected {
    /// No options: the shipped runner injects nothing.
    #[derive(clap::Args, Clone, Debug, Default)]
    pub struct Faults {}

    impl Faults {
        #[inline(always)]
        pub fn nan_at(&self, _k: u64) -> bool {
            false
        }
        #[inline(always)]
        pub fn delay(&self, _k: u64) {}
        #[inline(always)]
        pub fn hang_on_stop(&self) {}
    }
}

pub use injected::Faults;
