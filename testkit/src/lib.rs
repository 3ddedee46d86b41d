//! The test kit: helpers that tests and benchmarks of several crates share, kept
//! out of the crates that ship.
//!
//! - [`host`]: the FMU driven through its exported C functions, as a C master does;
//!   [`host3`] the same through its FMI 3.0 functions;
//! - [`child`]: a test case run in a child process under a time limit, so a crash
//!   or a hang is seen as one instead of taking the test runner down;
//! - [`process`]: the project's binaries started and stopped by PID, with unique
//!   names per test so that runs never collide.

pub mod child;
pub mod host;
pub mod host3;
#[cfg(unix)]
pub mod process;
