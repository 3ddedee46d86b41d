//! One test case in a child process under a time limit: a crash or a hang in the
//! code under test is seen as one, instead of taking the test runner down.
//!
//! The test binary runs itself again with the case in [`CASE`]; a `#[test]` named
//! by the caller reads it with [`case`] and does nothing in the parent's run.

use std::io::Read;
use std::process::{Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// The environment variable that carries the case to the child.
pub const CASE: &str = "QUADLEG_CHILD_CASE";

/// The command that runs this test binary when it cannot run by itself, such as
/// `qemu-aarch64 -L /usr/aarch64-linux-gnu` for an aarch64 build here: words
/// separated by spaces, put before the binary's path.
pub const RUNNER: &str = "QUADLEG_TEST_RUNNER";

/// In the child, the case to run; `None` in the parent's own run.
pub fn case() -> Option<String> {
    std::env::var(CASE).ok()
}

/// Runs `test` (a `#[test]` of this binary that dispatches on [`case`]) in a child
/// process with `case`: its exit status and stderr, or `None` when it outlived
/// `limit` and was killed.
pub fn in_child(test: &str, case: &str, limit: Duration) -> Option<(ExitStatus, String)> {
    let exe = std::env::current_exe().expect("a test binary");
    let runner = std::env::var(RUNNER).unwrap_or_default();
    let mut words = runner.split_whitespace();
    let mut cmd = match words.next() {
        Some(program) => {
            let mut cmd = Command::new(program);
            cmd.args(words).arg(exe);
            cmd
        }
        None => Command::new(exe),
    };
    let mut child = cmd
        .args(["--exact", test, "--nocapture", "--test-threads=1"])
        .env(CASE, case)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the test binary can run itself");
    let mut stderr = child.stderr.take().expect("piped");
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = stderr.read_to_string(&mut s);
        s
    });
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("a child can be waited for") {
            return Some((status, reader.join().unwrap_or_default()));
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
}
