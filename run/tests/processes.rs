//! `quadleg-run` against `quadleg-plant --real-time`, as separate processes on the
//! wall clock, with the faults of a robot computer: a runner killed, a plant
//! killed, late commands, an FMU error, signals.
//!
//! These hold on a loaded two-core machine: what is exact (counts, holds, the
//! watchdog's window) is checked in the plant's own period count, never in wall
//! time, and bit-for-bit equality is checked on every tick that met its deadline.
//! The runner's tests need the packaged FMU (`cargo xtask fmu`, which `cargo
//! xtask test` runs first).

use std::path::PathBuf;
use std::process::{Command, Output};
use std::sync::{Arc, Mutex, RwLock, RwLockReadGuard};
use std::time::{Duration, Instant};

use iceoryx2::prelude::*;
use quadleg_core::{ClosedLoop, Config, ControllerKind};
use quadleg_ipc::node::{Role, node};
use quadleg_ipc::realtime::RealTimeServices;
use quadleg_msgs::names::LegName;
use quadleg_msgs::settings::realtime::STATE_BUFFER;
use quadleg_msgs::{JointState, state_status};
use quadleg_plant::realtime::DEFAULT_DAMPING;
use quadleg_testkit::process::{PlantProcess, sibling_binary, unique_leg};

const RUN: &str = env!("CARGO_BIN_EXE_quadleg-run");

/// The nominal run compares ticks that met a 0.5 ms deadline, so it takes the
/// machine's cores for itself; every other test here shares them.
static CORES: RwLock<()> = RwLock::new(());

fn shared_cores() -> RwLockReadGuard<'static, ()> {
    CORES.read().unwrap_or_else(|e| e.into_inner())
}

/// A real-time plant on `legs`, at SCHED_FIFO where allowed (refused and said
/// otherwise), so that a loaded machine delays the runner rather than the clock.
fn plant(legs: &[&str], args: &[&str]) -> PlantProcess {
    let mut all = vec!["--real-time", "--rt-priority", "70"];
    all.extend_from_slice(args);
    PlantProcess::start_with(&sibling_binary("quadleg-plant"), legs, &all).unwrap()
}

/// A runner on `legs`. A VM that stalls for 0.1 s is not what these tests are
/// about, so the plant's timeout is 2 s unless a test sets its own.
fn runner(legs: &[&str], args: &[&str]) -> Command {
    let mut cmd = Command::new(RUN);
    for leg in legs {
        cmd.args(["--leg", leg]);
    }
    if !args.contains(&"--plant-timeout") {
        cmd.args(["--plant-timeout", "2"]);
    }
    cmd.args(args);
    cmd
}

fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("quadleg-run-test-{name}-{}", std::process::id()))
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// One `--trace` row.
#[derive(Clone, Debug)]
struct Row {
    k: u64,
    status: u32,
    applied: [f64; 3],
    tau: [f64; 3],
}

fn trace(path: &PathBuf) -> Vec<Row> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            let f = |i: usize| c[i].parse::<f64>().unwrap();
            Row {
                k: c[1].parse().unwrap(),
                status: c[3].parse().unwrap(),
                applied: [f(10), f(11), f(12)],
                tau: [f(13), f(14), f(15)],
            }
        })
        .collect()
}

/// Every state the plant publishes for `leg`, gathered on a thread.
struct Watch {
    states: Arc<Mutex<Vec<JointState>>>,
    stop: Arc<std::sync::atomic::AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Watch {
    fn new(leg: &str) -> Self {
        let states = Arc::new(Mutex::new(Vec::new()));
        let stop = Arc::new(std::sync::atomic::AtomicBool::new(false));
        let (s, st, leg) = (Arc::clone(&states), Arc::clone(&stop), leg.to_owned());
        let (ready_tx, ready_rx) = std::sync::mpsc::channel();
        let thread = std::thread::spawn(move || {
            let node = node::<ipc::Service>(&format!("watch-{leg}"), Role::Guest).unwrap();
            let sub = RealTimeServices::open(&node, &LegName::new(&leg).unwrap())
                .unwrap()
                .states
                .subscriber_builder()
                .buffer_size(STATE_BUFFER)
                .create()
                .unwrap();
            ready_tx.send(()).unwrap();
            while !st.load(std::sync::atomic::Ordering::Relaxed) {
                while let Some(x) = sub.receive().unwrap() {
                    s.lock().unwrap().push(*x);
                }
                std::thread::sleep(Duration::from_millis(2));
            }
        });
        ready_rx.recv().unwrap();
        Self {
            states,
            stop,
            thread: Some(thread),
        }
    }

    fn snapshot(&self) -> Vec<JointState> {
        self.states.lock().unwrap().clone()
    }

    /// Waits until a state satisfies `f` (or `limit` passes); returns all so far.
    fn until(&self, limit: Duration, f: impl Fn(&JointState) -> bool) -> Vec<JointState> {
        let start = Instant::now();
        loop {
            let all = self.snapshot();
            if all.iter().any(&f) || start.elapsed() > limit {
                return all;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }
}

impl Drop for Watch {
    fn drop(&mut self) {
        self.stop.store(true, std::sync::atomic::Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Attempts at a nominal run before one must have met its first deadline: a
/// loaded CI machine can stall both processes for a whole period, and every
/// attempt's compared ticks must still match bit for bit.
const NOMINAL_ATTEMPTS: usize = 3;

#[test]
fn a_nominal_run_matches_the_embedded_run_on_every_tick_that_met_its_deadline() {
    let _cores = CORES.write().unwrap_or_else(|e| e.into_inner());
    let mut on_time = 0;
    for attempt in 1..=NOMINAL_ATTEMPTS {
        on_time = nominal_run(attempt);
        if on_time > 0 {
            break;
        }
    }
    assert!(
        on_time > 0,
        "at least the first period met its deadline in one of {NOMINAL_ATTEMPTS} runs"
    );
}

/// One nominal run at SCHED_FIFO where allowed (refused otherwise, and the run
/// goes on); returns the periods that met their deadline before the first miss,
/// after checking each of them against the embedded run.
fn nominal_run(attempt: usize) -> usize {
    let leg = unique_leg(&format!("nominal{attempt}"));
    let _plant = plant(&[&leg], &[]);
    let (stats, tr) = (temp("nominal.json"), temp("nominal.csv"));
    let o = runner(
        &[&leg],
        &[
            "--rt-priority",
            "60",
            "--stats",
            stats.to_str().unwrap(),
            "--trace",
            tr.to_str().unwrap(),
        ],
    )
    .output()
    .unwrap();
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("wake-up latency") && err.contains("command latency"),
        "{err}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    for key in ["wake_latency_us", "command_latency_us", "compute_us"] {
        for p in ["p50", "p99", "p999", "max"] {
            assert!(json[key][p].is_number(), "{key}.{p}");
        }
    }
    // A repeated k is the plant waiting for its first command: keep the last one.
    let mut rows = trace(&tr);
    rows.dedup_by(|later, earlier| {
        let same = later.k == earlier.k;
        if same {
            *earlier = later.clone();
        }
        same
    });
    assert_eq!(rows.first().unwrap().k, 0);
    assert!(rows.last().unwrap().k >= 3000, "the run reaches t_f");
    assert_eq!(json["legs"][0]["leg"], leg.as_str());

    // The embedded run's torques, tick by tick, up to the first period the plant
    // did not drive with its own command (a miss under load), or to t_f.
    let mut embedded = ClosedLoop::new(&Config::default(), ControllerKind::ATJ).unwrap();
    let mut on_time = 0;
    for pair in rows.windows(2) {
        let (now, next) = (&pair[0], &pair[1]);
        if next.k != now.k + 1 || next.status & state_status::MISSED != 0 {
            break;
        }
        let want = embedded.tick().unwrap().tau;
        assert_eq!(now.tau, <[f64; 3]>::from(want), "tick {}", now.k);
        assert_eq!(next.applied, now.tau, "the plant applied command {}", now.k);
        on_time += 1;
    }
    eprintln!(
        "attempt {attempt}: {on_time} of 3000 periods met their deadline before the first miss"
    );
    let misses = json["legs"][0]["misses"].as_u64().unwrap();
    if on_time == 3000 {
        // Every command was on time: the metrics at t_f are the embedded ones.
        assert_eq!(misses, 0);
        let e = embedded.metrics.summary();
        assert_eq!(json["legs"][0]["rmse_norm"].as_f64().unwrap(), e.rmse_norm);
        assert_eq!(json["legs"][0]["energy"].as_f64().unwrap(), e.energy);
    } else {
        assert!(
            misses > 0,
            "a tick left the embedded path only through a miss"
        );
    }
    let _ = std::fs::remove_file(stats);
    let _ = std::fs::remove_file(tr);
    on_time
}

#[test]
fn late_commands_are_counted_the_last_command_is_held_and_the_run_goes_on() {
    let _cores = shared_cores();
    let leg = unique_leg("late");
    let _plant = plant(&[&leg], &[]);
    // Every state the plant publishes: the runner's trace may skip some under load.
    let watch = Watch::new(&leg);
    let (stats, tr) = (temp("late.json"), temp("late.csv"));
    let o = runner(
        &[&leg],
        &[
            "--duration",
            "0.5",
            "--test-delay-ticks",
            "100,200,300",
            // Two and a half periods past the deadline: late even when the
            // plant's own wake-up is late under load.
            "--test-delay-us",
            "3000",
            "--stats",
            stats.to_str().unwrap(),
            "--trace",
            tr.to_str().unwrap(),
        ],
    )
    .output()
    .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let rows = trace(&tr);
    assert!(rows.last().unwrap().k >= 500, "the run went on to the end");
    let states = watch.until(Duration::from_secs(5), |s| s.k > 301);
    for k in [100, 200, 300] {
        let after = states
            .iter()
            .find(|s| s.k == k + 1)
            .expect("the plant's state after a delayed tick");
        assert!(
            after.status & state_status::MISSED != 0,
            "tick {k} was late"
        );
    }
    // Every period of the trace: a miss holds the last accepted command, anything
    // else applies the command sent for it.
    // A period the trace does not show (the runner slept through its state)
    // leaves the held command unknown until the next period that applied one.
    let mut accepted = None;
    let mut missed = 0;
    for pair in rows.windows(2) {
        let (now, next) = (&pair[0], &pair[1]);
        if next.k != now.k + 1 || next.status & state_status::WATCHDOG != 0 {
            accepted = None;
            continue;
        }
        if next.status & state_status::MISSED != 0 {
            missed += 1;
            if let Some(held) = accepted {
                assert_eq!(next.applied, held, "period {} held the last command", now.k);
            }
        } else {
            assert_eq!(
                next.applied, now.tau,
                "period {} applied its command",
                now.k
            );
            accepted = Some(now.tau);
        }
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    // The trace may lack the pairs around a delayed tick (the runner skipped a
    // state); the plant's own states have them all.
    let seen = states
        .iter()
        .filter(|s| s.k <= 301 && s.status & state_status::MISSED != 0)
        .count() as u64;
    assert!(seen >= 3, "the three delayed ticks, at least");
    let counted = json["legs"][0]["misses"].as_u64().unwrap();
    assert!(
        counted >= missed,
        "the plant counts every miss the trace shows"
    );
    assert!(
        counted >= seen,
        "and every miss its states show up to tick 301"
    );
    // The table tells a user with misses where to look.
    assert!(
        stderr(&o).contains("`quadleg-run --check` names what this machine lacks"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_file(stats);
    let _ = std::fs::remove_file(tr);
}

/// Every file under `dir`.
fn walk(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}

#[test]
fn a_killed_runner_trips_the_watchdog_within_its_window_and_the_leg_is_damped() {
    let _cores = shared_cores();
    let leg = unique_leg("wd");
    let _plant = plant(&[&leg], &["--watchdog", "10"]);
    let watch = Watch::new(&leg);
    // A SIGKILLed runner cannot remove its unpacked FMU: give it a TMPDIR of ours.
    let tmp = temp("wd-tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    let mut run = runner(&[&leg], &["--duration", "30"])
        .env("TMPDIR", &tmp)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    watch.until(Duration::from_secs(10), |s| s.k > 300);
    run.kill().unwrap(); // SIGKILL, by its PID
    run.wait().unwrap();
    let states = watch.until(Duration::from_secs(10), |s| {
        s.status & state_status::WATCHDOG != 0 && s.k > 400
    });
    // The watchdog streak that lasts to the end: on a loaded machine the runner
    // may have tripped it briefly before it was killed, and resumed.
    let first_wd = (0..states.len())
        .rev()
        .take_while(|&i| states[i].status & state_status::WATCHDOG != 0)
        .last()
        .expect("the watchdog engaged and held");
    // Counted back from the first watchdog state: exactly 9 missed periods before
    // it, each holding the last command, and a period driven by a command before
    // those (the window is 10 periods without a fresh command).
    let window: Vec<&JointState> = states[..first_wd].iter().rev().take(10).collect();
    assert_eq!(window.len(), 10);
    for (i, s) in window.iter().enumerate() {
        assert_eq!(
            s.k,
            states[first_wd].k - 1 - i as u64,
            "no state lost in the window"
        );
        let missed = s.status & state_status::MISSED != 0;
        assert_eq!(
            missed,
            i < 9,
            "state {} of the window (status {})",
            s.k,
            s.status
        );
    }
    // Held safely from then on: τ = −B q̇ of the period's start, every period.
    let after = &states[first_wd..];
    assert!(after.len() > 50);
    for pair in after.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        if b.k != a.k + 1 {
            continue;
        }
        assert!(
            b.status & state_status::WATCHDOG != 0,
            "still held at {}",
            b.k
        );
        for i in 0..3 {
            assert_eq!(b.tau[i], (-DEFAULT_DAMPING * a.qd[i]).clamp(-20.0, 20.0));
        }
    }
    let last = after.last().unwrap();
    assert!(last.q.iter().chain(&last.qd).all(|x| x.is_finite()));
    // What the killed runner left: only the parts of the FMU it uses.
    let [unpacked] = &std::fs::read_dir(&tmp)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect::<Vec<_>>()[..]
    else {
        panic!("one unpacked FMU in {}", tmp.display());
    };
    let mut files: Vec<String> = walk(unpacked)
        .iter()
        .map(|p| p.strip_prefix(unpacked).unwrap().display().to_string())
        .collect();
    files.sort();
    let binary = quadleg_fmi::Platform::current()
        .unwrap()
        .binary(2, "QuadLegController");
    assert_eq!(files, [binary.as_str(), "modelDescription.xml"]);
    let _ = std::fs::remove_dir_all(tmp);
}

#[test]
fn a_killed_plant_stops_the_runner_with_a_clear_error() {
    let _cores = shared_cores();
    let leg = unique_leg("noplant");
    let mut p = plant(&[&leg], &[]);
    let child = runner(&[&leg], &["--duration", "30", "--plant-timeout", "0.1"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(500));
    p.signal(libc::SIGKILL);
    let killed = Instant::now();
    let o = child.wait_with_output().unwrap();
    let err = stderr(&o);
    assert!(!o.status.success(), "{err}");
    assert!(
        err.contains(&format!("no state from the plant of leg `{leg}`"))
            && err.contains("stopped or stalled"),
        "{err}"
    );
    assert!(
        killed.elapsed() < Duration::from_secs(10),
        "reported within its timeout"
    );
}

#[test]
fn an_fmu_error_mid_run_sends_the_safe_command_and_names_the_leg() {
    let _cores = shared_cores();
    let leg = unique_leg("fmuerr");
    let _plant = plant(&[&leg], &["--watchdog", "10"]);
    let watch = Watch::new(&leg);
    let o = runner(&[&leg], &["--duration", "2", "--test-nan-at", "150"])
        .output()
        .unwrap();
    let err = stderr(&o);
    assert!(!o.status.success(), "{err}");
    // At tick 150, or the first tick after it the runner saw on a loaded machine.
    let at = format!("leg `{leg}` at t = ");
    let t: f64 = err
        .split_once(&at)
        .and_then(|(_, rest)| rest.split_once(" s"))
        .and_then(|(t, _)| t.parse().ok())
        .unwrap_or_else(|| panic!("the error names the leg and the time: {err}"));
    assert!((0.15..0.25).contains(&t), "{err}");
    assert!(
        err.contains("fmi2SetReal returned") && err.contains("safe command"),
        "{err}"
    );
    // After the error the plant applies its safe action: on the runner's SAFE
    // command, or at the latest when the watchdog trips.
    let states = watch.until(Duration::from_secs(5), |s| {
        s.k > 150 && s.status & (state_status::SAFE | state_status::WATCHDOG) != 0
    });
    assert!(
        states
            .iter()
            .any(|s| s.k > 150 && s.status & (state_status::SAFE | state_status::WATCHDOG) != 0),
        "the leg was put in its safe action"
    );
    assert!(states.iter().all(|s| s.k <= 162
        || s.status & (state_status::SAFE | state_status::WATCHDOG | state_status::MISSED) != 0));
}

#[test]
fn sigterm_stops_cleanly_and_a_second_signal_exits_at_once() {
    let _cores = shared_cores();
    let leg = unique_leg("sig");
    let _plant = plant(&[&leg], &[]);
    let watch = Watch::new(&leg);
    let child = runner(&[&leg], &["--duration", "30", "--plant-timeout", "0.1"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    watch.until(Duration::from_secs(10), |s| s.k > 100);
    // SAFETY: kill(2) on our own child.
    unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
    let o = child.wait_with_output().unwrap();
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("wake-up latency"),
        "the table is printed: {err}"
    );
    let states = watch.until(Duration::from_secs(5), |s| {
        s.status & state_status::SAFE != 0
    });
    assert!(
        states.iter().any(|s| s.status & state_status::SAFE != 0),
        "the safe command arrived"
    );

    // A plant serves one run: the next runner is refused, and says why.
    let o = runner(&[&leg], &["--duration", "1"]).output().unwrap();
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("a plant serves one run; restart"),
        "{}",
        stderr(&o)
    );

    // A stop that hangs (test option) ends at the second signal, at once.
    let leg = unique_leg("sig2");
    let _plant = plant(&[&leg], &[]);
    // An exit at the second signal skips the runner's cleanup: a TMPDIR of ours.
    let tmp = temp("sig-tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    let child = runner(&[&leg], &["--duration", "30", "--test-hang-on-stop", "60"])
        .env("TMPDIR", &tmp)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(500));
    // SAFETY: kill(2) on our own child.
    unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
    std::thread::sleep(Duration::from_millis(300));
    let second = Instant::now();
    // SAFETY: as above.
    unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(second.elapsed() < Duration::from_secs(5));
    let _ = std::fs::remove_dir_all(tmp);
}

#[test]
fn four_legs_run_in_one_loop_and_the_fmus_telemetry_flows_beside_the_runners_node() {
    let _cores = shared_cores();
    let legs: Vec<String> = (0..4).map(|i| unique_leg(&format!("quad{i}"))).collect();
    let names: Vec<&str> = legs.iter().map(String::as_str).collect();
    let _plant = plant(&names, &[]);
    // A telemetry reader: the FMU's own iceoryx2 node, in the runner's process.
    let node = node::<ipc::Service>("telemetry-reader", Role::Guest).unwrap();
    let telemetry = quadleg_ipc::telemetry::open_service(&node, &LegName::new(&legs[3]).unwrap())
        .unwrap()
        .subscriber_builder()
        .buffer_size(quadleg_msgs::settings::telemetry::SUBSCRIBER_BUFFER)
        .create()
        .unwrap();
    let stats = temp("quad.json");
    let mut child = runner(
        &names,
        &[
            "--duration",
            "0.5",
            "--stats",
            stats.to_str().unwrap(),
            "--set",
            "controller=TJ",
        ],
    )
    .stderr(std::process::Stdio::piped())
    .spawn()
    .unwrap();
    // Read while the runner runs: the samples live in its publisher's memory.
    let (mut samples, mut controller) = (0, 0);
    loop {
        while let Some(s) = telemetry.receive().unwrap() {
            samples += 1;
            controller = s.controller;
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    let got: Vec<&str> = json["legs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["leg"].as_str().unwrap())
        .collect();
    assert_eq!(got, names);
    assert!(json["ticks"].as_u64().unwrap() >= 100);
    assert!(samples >= 100, "{samples} telemetry samples");
    assert_eq!(
        controller,
        ControllerKind::TJ as u32,
        "--set controller=TJ took"
    );
    let _ = std::fs::remove_file(stats);
}

#[test]
fn bad_command_lines_are_clear_errors() {
    let _cores = shared_cores();
    let leg = unique_leg("bad");
    let five: Vec<String> = (0..5).map(|i| format!("l{i}")).collect();
    let mut args: Vec<&str> = Vec::new();
    for l in &five {
        args.extend(["--leg", l]);
    }
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["--leg", &leg, "--set", "nosuch=1"],
            "the FMU has no variable `nosuch`",
        ),
        (
            vec!["--leg", &leg, "--set", "plant=3"],
            "the runner sets `plant` itself",
        ),
        (
            vec!["--leg", &leg, "--set", "telemetry=false"],
            "the runner sets `telemetry` itself",
        ),
        (
            vec!["--leg", &leg, "--set", "controller=PID"],
            "is not a controller",
        ),
        (
            vec!["--leg", &leg, "--set", "tau[1]=1"],
            "is not a parameter",
        ),
        (
            vec!["--leg", &leg, "--set", "control_period=abc"],
            "is not a number",
        ),
        (
            vec!["--leg", &leg, "--fmu", "/nonexistent.fmu"],
            "cannot open the FMU /nonexistent.fmu",
        ),
        (vec!["--leg", "no/slash"], "invalid leg name"),
        (args, "one runner serves up to 4"),
        (vec!["--leg", &leg], "no real-time plant serves leg"),
    ];
    for (args, want) in cases {
        let o = Command::new(RUN).args(&args).output().unwrap();
        let err = stderr(&o);
        assert!(!o.status.success(), "{args:?}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

#[test]
fn a_refused_real_time_option_is_said_once_and_the_run_goes_on() {
    let _cores = shared_cores();
    let leg = unique_leg("refused");
    let _plant = plant(&[&leg], &[]);
    let stats = temp("refused.json");
    // No machine here has a CPU 1000: sched_setaffinity refuses it.
    let o = runner(
        &[&leg],
        &[
            "--duration",
            "0.2",
            "--cpu",
            "1000",
            "--stats",
            stats.to_str().unwrap(),
        ],
    )
    .output()
    .unwrap();
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert_eq!(
        err.matches("CPU affinity 1000 refused: ").count(),
        1,
        "{err}"
    );
    assert!(err.contains("running without it"), "{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    assert_eq!(json["setup"]["refused"].as_array().unwrap().len(), 1);
    assert!(json["ticks"].as_u64().unwrap() >= 50);
    let _ = std::fs::remove_file(stats);
}

#[test]
fn a_second_controller_and_legs_on_two_clocks_are_refused() {
    let _cores = shared_cores();
    // Two plant processes: two clocks, which one runner cannot follow.
    let (a, b) = (unique_leg("clockA"), unique_leg("clockB"));
    let _pa = plant(&[&a], &[]);
    let _pb = plant(&[&b], &[]);
    let o = runner(&[&a, &b], &["--duration", "0.2"]).output().unwrap();
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains(&format!(
            "leg `{b}` is served on another clock than leg `{a}`"
        )),
        "{}",
        stderr(&o)
    );

    // A second runner on a leg that one already drives.
    let watch = Watch::new(&a);
    let tmp = temp("second-tmp"); // the first runner is SIGKILLed: its unpacked FMU goes here
    std::fs::create_dir_all(&tmp).unwrap();
    // Long enough to outlast a loaded machine's start-up; it is killed below.
    let mut first = runner(&[&a], &["--duration", "120"])
        .env("TMPDIR", &tmp)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let driven = watch.until(Duration::from_secs(60), |s| s.k > 10);
    assert!(
        driven.iter().any(|s| s.k > 10),
        "the first runner drives leg `{a}`"
    );
    let o = runner(&[&a], &["--duration", "0.2"]).output().unwrap();
    first.kill().unwrap();
    first.wait().unwrap();
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("another controller already sends commands"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(tmp);
}

/// On a terminal the runner redraws a status line each second; `--quiet`, or
/// output that is not a terminal, has none. `script` (util-linux) gives the run a
/// terminal, as a user's shell does.
#[test]
fn a_terminal_shows_a_status_line_each_second_unless_quiet() {
    let _cores = shared_cores();
    // A plant serves one run, so each run has its own.
    let on_terminal = |extra: &str| {
        let leg = unique_leg("status");
        let _plant = plant(&[&leg], &[]);
        let line = format!("{RUN} --leg {leg} --plant-timeout 2 --duration 2.6 {extra}");
        let o = Command::new("script")
            .args(["-qefc", &line, "/dev/null"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let shown = on_terminal("");
    let lines: Vec<&str> = shown
        .split("\r\x1b[2K")
        .skip(1)
        .filter(|l| l.starts_with("quadleg-run: t = "))
        .collect();
    assert!(
        lines.len() >= 2,
        "two seconds, two lines at least:\n{shown}"
    );
    assert!(
        lines[0].contains(" periods, ")
            && lines[0].contains(" missed, worst wake-up ")
            && lines[0].contains(" µs, plant "),
        "{}",
        lines[0]
    );
    // The summary follows on a line of its own.
    assert!(shown.contains("\nquadleg-run: ") || shown.contains("\r\nquadleg-run: "));
    let quiet = on_terminal("--quiet");
    assert!(!quiet.contains("\x1b[2K"), "{quiet}");
    assert!(
        quiet.contains(" ticks, 1 leg, "),
        "the summary stays: {quiet}"
    );
    let leg = unique_leg("status");
    let _plant = plant(&[&leg], &[]);
    let o = runner(&[&leg], &["--duration", "1.2"]).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("\x1b[2K"), "{}", stderr(&o));
}

/// Installed as a bundle lays it out (`<prefix>/bin/quadleg-run` beside
/// `<prefix>/share/quadleg/`), outside any workspace, the runner finds its FMU
/// with no `--fmu`; with none there it says every place it looked.
#[test]
fn an_installed_runner_finds_its_fmu_under_share_or_says_where_it_looked() {
    let _cores = shared_cores();
    let prefix = temp("prefix");
    let bin = prefix.join("bin");
    let share = prefix.join("share/quadleg");
    std::fs::create_dir_all(&bin).unwrap();
    std::fs::create_dir_all(&share).unwrap();
    let exe = bin.join("quadleg-run");
    std::fs::copy(RUN, &exe).unwrap();
    let leg = unique_leg("prefix");
    let run = |args: &[&str]| {
        Command::new(&exe)
            .args(["--leg", &leg, "--plant-timeout", "2"])
            .args(args)
            .current_dir(&prefix)
            .output()
            .unwrap()
    };
    let o = run(&["--duration", "0.2"]);
    let err = stderr(&o);
    assert!(!o.status.success(), "{err}");
    assert!(
        err.contains("no FMU")
            && err.contains(&share.join("QuadLegController.fmu").display().to_string()),
        "{err}"
    );
    let packaged = PathBuf::from(RUN)
        .parent()
        .unwrap()
        .parent()
        .unwrap()
        .join("fmu/QuadLegController.fmu");
    std::fs::copy(&packaged, share.join("QuadLegController.fmu")).unwrap();
    let _plant = plant(&[&leg], &[]);
    let o = run(&["--duration", "0.2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::remove_dir_all(&prefix).unwrap();
}
