//! Starting and stopping a `quadleg-plant` process from another program: tests,
//! benchmarks and tools that need a plant to talk to.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};

use super::names::LegName;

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

/// A `quadleg-plant` this program started; stopped with SIGTERM, by its PID, on drop.
pub struct PlantProcess {
    child: Child,
}

impl PlantProcess {
    /// Starts `binary --leg … --leg …` and waits until it serves every leg.
    pub fn start(binary: &Path, legs: &[&LegName]) -> Result<Self, String> {
        let mut cmd = Command::new(binary);
        for leg in legs {
            cmd.args(["--leg", leg.as_str()]);
        }
        let mut child = cmd
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start {}: {e}", binary.display()))?;
        let mut line = String::new();
        let stderr = child.stderr.as_mut().expect("piped");
        BufReader::new(stderr)
            .read_line(&mut line)
            .map_err(|e| e.to_string())?;
        if !line.contains("serving") {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!(
                "{} did not start: {}",
                binary.display(),
                line.trim()
            ));
        }
        Ok(Self { child })
    }

    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Sends `signal` and waits for the process to end.
    pub fn signal(&mut self, signal: i32) -> ExitStatus {
        // SAFETY: kill(2) on our own child's PID.
        unsafe { libc::kill(self.child.id() as i32, signal) };
        self.child
            .wait()
            .expect("the plant process can be waited for")
    }
}

impl Drop for PlantProcess {
    fn drop(&mut self) {
        if matches!(self.child.try_wait(), Ok(None)) {
            self.signal(libc::SIGTERM);
        }
    }
}
