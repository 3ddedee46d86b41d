//! The project's binaries started from tests and benchmarks, and stopped by their
//! PID: a process a test started is always stopped, even when the test fails.

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStderr, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::{Duration, Instant};

/// A binary built into the same target directory as the running executable
/// (`target/<profile>/NAME`, seen from `target/<profile>/deps/…` or `…/examples/…`).
pub fn sibling_binary(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("the running executable has a path");
    let dir = exe.parent().expect("a directory");
    let dir = if dir.ends_with("deps") || dir.ends_with("examples") {
        dir.parent().expect("target/<profile>")
    } else {
        dir
    };
    dir.join(name)
}

/// A leg name that no other test, nor another run of the same test, uses: every
/// iceoryx2 service name derives from it.
pub fn unique_leg(tag: &str) -> String {
    static N: AtomicU32 = AtomicU32::new(0);
    format!(
        "{tag}{}x{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    )
}

/// A process this program started, ready once its first stderr line holds a
/// marker; stopped with SIGTERM, by its PID, on drop.
///
/// The rest of its stderr is read on a thread as it comes, so a chatty process
/// never blocks on a full pipe.
/// Lines a process may log before its ready line.
pub const MAX_EARLY_LINES: usize = 16;

pub struct Spawned {
    child: Child,
    stderr: Option<std::thread::JoinHandle<String>>,
    what: String,
}

impl Spawned {
    /// Starts `cmd` with stderr piped and waits for the line that holds `ready`.
    /// Log lines before it are kept for the error: iceoryx2 warns once when it
    /// first reads its global config, which a node's start-up does only when it
    /// cleans up after a dead process (another test's killed one). If the
    /// process ends, or says [`MAX_EARLY_LINES`] other lines, it is killed and
    /// what it said is the error.
    pub fn start(mut cmd: Command, ready: &str) -> Result<Self, String> {
        let what = Path::new(cmd.get_program())
            .file_name()
            .map_or("process".into(), |n| n.to_string_lossy().into_owned());
        let mut child = cmd
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start {what}: {e}"))?;
        let mut stderr = BufReader::new(child.stderr.take().expect("piped"));
        let mut said = String::new();
        let started = (0..=MAX_EARLY_LINES).any(|_| {
            let mut line = String::new();
            let read = stderr.read_line(&mut line).unwrap_or(0);
            said.push_str(&line);
            read > 0 && line.contains(ready)
        });
        if !started {
            let _ = child.kill();
            let _ = child.wait();
            let mut rest = String::new();
            let _ = stderr.read_to_string(&mut rest);
            return Err(format!(
                "{what} did not start: {}{}",
                said.trim(),
                rest.trim()
            ));
        }
        let stderr = std::thread::spawn(move || drain(stderr));
        Ok(Self {
            child,
            stderr: Some(stderr),
            what,
        })
    }

    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Sends `signal` (if the process still runs) and waits for it to end.
    pub fn signal(&mut self, signal: i32) -> ExitStatus {
        if matches!(self.child.try_wait(), Ok(None)) {
            // SAFETY: kill(2) on our own child's PID, which it still holds: the
            // child is not reaped until `wait` below.
            unsafe { libc::kill(self.child.id() as i32, signal) };
        }
        self.child.wait().expect("a child can be waited for")
    }

    /// Waits up to `limit` for the process to exit by itself; `None` if it still runs.
    pub fn wait_for(&mut self, limit: Duration) -> Option<ExitStatus> {
        let start = Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().expect("a child can be waited for") {
                return Some(status);
            }
            if start.elapsed() > limit {
                return None;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    /// Everything the process wrote to stderr after its first line, up to its end.
    /// Call after it has exited (or it blocks until it does).
    pub fn rest_of_stderr(&mut self) -> String {
        self.stderr
            .take()
            .map(|t| t.join().unwrap_or_default())
            .unwrap_or_default()
    }

    pub fn name(&self) -> &str {
        &self.what
    }
}

fn drain(mut stderr: BufReader<ChildStderr>) -> String {
    let mut rest = String::new();
    let _ = stderr.read_to_string(&mut rest);
    rest
}

impl Drop for Spawned {
    fn drop(&mut self) {
        self.signal(libc::SIGTERM);
    }
}

/// A `quadleg-plant` serving some legs, in lock-step mode unless `args` say otherwise.
pub struct PlantProcess(pub Spawned);

impl PlantProcess {
    /// Starts `binary --leg … --leg …` and waits until it serves every leg.
    pub fn start(binary: &Path, legs: &[&str]) -> Result<Self, String> {
        Self::start_with(binary, legs, &[])
    }

    /// [`PlantProcess::start`] with more arguments (`--real-time`, `--period` …).
    pub fn start_with(binary: &Path, legs: &[&str], args: &[&str]) -> Result<Self, String> {
        let mut cmd = Command::new(binary);
        for leg in legs {
            cmd.args(["--leg", leg]);
        }
        cmd.args(args);
        Spawned::start(cmd, "serving").map(Self)
    }

    pub fn pid(&self) -> u32 {
        self.0.pid()
    }

    /// Sends `signal` and waits for the process to end.
    pub fn signal(&mut self, signal: i32) -> ExitStatus {
        self.0.signal(signal)
    }
}
