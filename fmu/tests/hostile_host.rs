//! The FMU through its C ABI as a hostile host drives it: handles mixed up, absurd
//! arguments, calls in the wrong order, and seeded random call sequences. Each case
//! runs in a child process under a time limit, so a crash or a hang is seen as one
//! instead of taking the test runner down with it.
//!
//! `QUADLEG_FUZZ_SEQUENCES` sets how many random sequences run (300 by default;
//! `cargo xtask fuzz N` runs more). A failing seed is printed with the command that
//! replays it.

use quadleg_fmi::fmi2::Describe as _;
use std::ffi::{CStr, CString, c_char, c_void};
use std::time::{Duration, Instant};

use quadleg::model::LegController;
use quadleg_fmi::Model;
use quadleg_fmi::fmi2::ffi::{
    CallbackFunctions, Component, FmiString, FmuState, Status, ValueReference,
};

use quadleg_testkit::host::abi::*;

/// Runs one case of this binary in a child process: its exit status and stderr,
/// or `None` when it outlived `limit` and was killed.
fn in_child(case: &str, limit: Duration) -> Option<(std::process::ExitStatus, String)> {
    quadleg_testkit::child::in_child("child", case, limit)
}

/// The child's side: does nothing in the parent's run.
#[test]
fn child() {
    let Some(case) = quadleg_testkit::child::case() else {
        return;
    };
    match case.split_once(':') {
        Some(("mixup", which)) => mixup(which),
        Some(("bounds", which)) => bounds(which),
        Some(("seq", seed)) => sequence(seed.parse().unwrap()),
        _ => panic!("unknown case {case}"),
    }
}

fn callbacks() -> &'static CallbackFunctions {
    Box::leak(Box::new(quadleg_testkit::host::stderr_callbacks()))
}

fn guid() -> CString {
    CString::new(LegController::info().guid()).unwrap()
}

fn vr(name: &str) -> ValueReference {
    quadleg_testkit::host::vr(name)
}

/// An instance in step mode, at t = 0.
fn started(name: &CStr) -> Component {
    let g = guid();
    // SAFETY: valid strings and callbacks that live for the process.
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            1,
            g.as_ptr(),
            std::ptr::null(),
            callbacks(),
            0,
            0,
        )
    };
    assert!(!c.is_null());
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(c), Status::Ok);
    }
    c
}

/// The instance still steps and reads.
fn still_works(c: Component, t: f64) {
    let mut x = f64::NAN;
    // SAFETY: a live instance and one-element arrays.
    unsafe {
        assert_eq!(
            fmi2DoStep(c, t, 1e-3, 1),
            Status::Ok,
            "the instance lives on"
        );
        assert_eq!(fmi2GetReal(c, &vr("rmse_norm"), 1, &mut x), Status::Ok);
    }
    assert!(x.is_finite());
}

fn mixup(which: &str) {
    let c = started(c"mixup");
    let mut state: FmuState = std::ptr::null_mut();
    // SAFETY: every call gets a live instance or state, in the wrong place on
    // purpose; the layer must refuse without touching memory.
    unsafe {
        assert_eq!(fmi2GetFMUstate(c, &mut state), Status::Ok);
        match which {
            "do_step_state" => {
                assert_eq!(fmi2DoStep(state, 0.0, 1e-3, 1), Status::Error);
                still_works(c, 0.0);
            }
            "set_state_c_c" => {
                assert_eq!(fmi2SetFMUstate(c, c), Status::Error);
                assert_eq!(fmi2Reset(c), Status::Ok);
                assert_eq!(
                    fmi2SetFMUstate(c, state),
                    Status::Ok,
                    "the real state still restores"
                );
                still_works(c, 0.0);
            }
            "free_state_c_c" => {
                let mut slot = c;
                assert_eq!(fmi2FreeFMUstate(c, &mut slot), Status::Error);
                assert_eq!(slot, c);
                assert_eq!(fmi2Reset(c), Status::Ok);
                assert_eq!(fmi2SetFMUstate(c, state), Status::Ok);
                still_works(c, 0.0);
            }
            "free_instance_state" => {
                fmi2FreeInstance(state);
                still_works(c, 0.0);
                assert_eq!(
                    fmi2SetFMUstate(c, state),
                    Status::Ok,
                    "the state was not freed"
                );
            }
            _ => panic!("unknown mix-up {which}"),
        }
        fmi2FreeInstance(c);
    }
    eprintln!("CHILD DONE");
}

#[test]
fn mixed_up_instances_and_states_are_errors_and_the_instance_lives_on() {
    for (which, expected) in [
        (
            "do_step_state",
            "fmi2DoStep: the instance argument is an FMU state, not an instance",
        ),
        (
            "set_state_c_c",
            "fmi2SetFMUstate: `FMUstate` is an instance, not an FMU state",
        ),
        (
            "free_state_c_c",
            "fmi2FreeFMUstate: `*FMUstate` is an instance, not an FMU state",
        ),
        (
            "free_instance_state",
            "fmi2FreeInstance (ignored): the instance argument is an FMU state",
        ),
    ] {
        let (status, stderr) = in_child(&format!("mixup:{which}"), Duration::from_secs(60))
            .unwrap_or_else(|| panic!("{which}: the host hung"));
        assert!(
            status.success(),
            "{which}: the host died ({status}):\n{stderr}"
        );
        assert!(stderr.contains("CHILD DONE"), "{which}:\n{stderr}");
        assert!(
            stderr.contains(expected),
            "{which}: no message `{expected}`:\n{stderr}"
        );
    }
}

/// Calls that would run for hours without a bound: each must fail at once and say why.
fn bounds(which: &str) {
    let c = started(c"bounds");
    let step = |h: f64| {
        // SAFETY: a live instance.
        unsafe { fmi2DoStep(c, 0.0, h, 1) }
    };
    let set_real = |name: &str, x: f64| {
        // SAFETY: a live instance and one-element arrays.
        unsafe { fmi2SetReal(c, &vr(name), 1, &x) }
    };
    // SAFETY: a live instance throughout.
    unsafe {
        match which {
            "h_1e300" => assert_eq!(step(1e300), Status::Error),
            "h_max" => assert_eq!(step(f64::MAX), Status::Error),
            "h_much_longer_than_the_path" => assert_eq!(step(1e6), Status::Error),
            "duration_1e15" | "period_1e-300" | "substeps_max" => {
                assert_eq!(fmi2Reset(c), Status::Ok);
                let s = match which {
                    "duration_1e15" => set_real("path.duration", 1e15),
                    "period_1e-300" => set_real("control_period", 1e-300),
                    _ => fmi2SetInteger(c, &vr("plant_substeps"), 1, &i32::MAX),
                };
                assert_eq!(s, Status::Error);
            }
            "run_too_long" => {
                // Each value in range, together more ticks than a run may have.
                assert_eq!(fmi2Reset(c), Status::Ok);
                assert_eq!(set_real("control_period", 1e-5), Status::Ok);
                assert_eq!(set_real("path.duration", 3600.0), Status::Ok);
                assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
                assert_eq!(fmi2ExitInitializationMode(c), Status::Error);
            }
            "nan_tolerance" => {
                assert_eq!(fmi2Reset(c), Status::Ok);
                assert_eq!(
                    fmi2SetupExperiment(c, 1, f64::NAN, 0.0, 0, 0.0),
                    Status::Error
                );
                assert_eq!(fmi2Reset(c), Status::Ok);
                assert_eq!(fmi2SetupExperiment(c, 1, -1e-4, 0.0, 0, 0.0), Status::Error);
            }
            _ => panic!("unknown case {which}"),
        }
        fmi2FreeInstance(c);
    }
    eprintln!("CHILD DONE");
}

#[test]
fn unbounded_calls_fail_at_once_naming_the_limit() {
    for (which, expected) in [
        (
            "h_1e300",
            "one step may take at most max_step_ticks = 100000 control periods",
        ),
        (
            "h_max",
            "one step may take at most max_step_ticks = 100000 control periods",
        ),
        (
            "h_much_longer_than_the_path",
            "one step may take at most max_step_ticks",
        ),
        (
            "duration_1e15",
            "`path.duration` = 1e15 is out of range: it must lie in (0, 3600]",
        ),
        (
            "period_1e-300",
            "`control_period` = 1e-300 is out of range: it must lie in [1e-5, 1]",
        ),
        (
            "substeps_max",
            "`plant_substeps` = 2147483647 is out of range: it must lie in [1, 100]",
        ),
        ("run_too_long", "a run may have at most 4000000"),
        (
            "nan_tolerance",
            "tolerance = -0.0001 must be a finite number not below zero",
        ),
    ] {
        let start = Instant::now();
        let (status, stderr) = in_child(&format!("bounds:{which}"), Duration::from_secs(60))
            .unwrap_or_else(|| panic!("{which}: the call never returned"));
        assert!(status.success(), "{which}: {status}\n{stderr}");
        assert!(
            stderr.contains(expected),
            "{which}: no `{expected}` in\n{stderr}"
        );
        // Not a timing test: a bound that failed would take hours, not seconds.
        assert!(start.elapsed() < Duration::from_secs(60), "{which}");
    }
}

/// A value from a list of the ones hosts get wrong.
fn pick<T: Copy>(rng: &mut fastrand::Rng, from: &[T]) -> T {
    from[rng.usize(..from.len())]
}

const REALS: [f64; 16] = [
    0.0,
    1e-3,
    -1e-3,
    1.0,
    2.5,
    -1.0,
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN_POSITIVE,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e-300,
    3.0,
    1e6,
];
const INTS: [i32; 12] = [0, 1, 2, 3, 4, -1, 10, 100, 101, 100_000, i32::MAX, i32::MIN];
const STEPS: [f64; 14] = [
    1e-3,
    1e-3,
    1e-3,
    2e-3,
    1.5e-3,
    0.05,
    1.0,
    100.0,
    1e300,
    f64::MAX,
    0.0,
    -1e-3,
    f64::NAN,
    f64::INFINITY,
];

/// One random sequence of FMI calls: random functions, random arguments, random
/// handles (live, freed, mixed up, NULL, made up). Array arguments are always valid
/// memory of the stated length or NULL: no host can expect an FMU to survive a
/// wild data pointer.
fn sequence(seed: u64) {
    let mut rng = fastrand::Rng::with_seed(seed);
    let leg = format!("fz{}", std::process::id());
    let leg_c = CString::new(leg.as_str()).unwrap();
    let strings = [leg_c.as_c_str(), c"", c"not a/leg", c"leg0"];
    let g = guid();
    let n_vars = LegController::info().variables.len() as u32;
    let mut instances: Vec<Component> = Vec::new();
    let mut states: Vec<FmuState> = Vec::new();
    let mut dead: Vec<*mut c_void> = vec![std::ptr::null_mut(), 0x1000 as *mut c_void];
    let mut times = vec![0.0f64];
    let mut bytes: Vec<c_char> = Vec::new();
    let mut steps_ok = 0;
    let mut by_status = [0u32; 5];
    if rng.bool() {
        instances.push(started(c"fuzz"));
    }
    for _ in 0..60 {
        // Any handle: a live instance most often, else a state, a dead or a made-up one.
        let handle = |rng: &mut fastrand::Rng,
                      instances: &[Component],
                      states: &[FmuState],
                      dead: &[*mut c_void]| {
            match rng.u8(..10) {
                0..=5 if !instances.is_empty() => pick(rng, instances),
                6 | 7 if !states.is_empty() => pick(rng, states),
                _ => pick(rng, dead),
            }
        };
        let c = handle(&mut rng, &instances, &states, &dead);
        let nvr = rng.usize(0..4);
        let vrs: Vec<ValueReference> = (0..nvr)
            .map(|_| {
                if rng.u8(..8) == 0 {
                    rng.u32(..)
                } else {
                    rng.u32(1..=n_vars)
                }
            })
            .collect();
        let t = pick(&mut rng, &times);
        // SAFETY: every pointer argument is NULL or valid memory of the stated
        // length; handles are anything at all, which the layer must survive.
        let status = unsafe {
            match rng.u8(..32) {
                0 | 1 if instances.len() < 4 => {
                    let kind = pick(&mut rng, &[1, 1, 1, 0, 7]);
                    let name = pick(&mut rng, &[c"fuzz", c"", c"x"]);
                    let guid = if rng.bool() {
                        g.as_ptr()
                    } else {
                        c"{nope}".as_ptr()
                    };
                    let c = fmi2Instantiate(
                        name.as_ptr(),
                        kind,
                        guid,
                        std::ptr::null(),
                        callbacks(),
                        0,
                        rng.i32(0..2),
                    );
                    if !c.is_null() {
                        instances.push(c);
                    }
                    Status::Ok
                }
                2 => {
                    fmi2FreeInstance(c);
                    if let Some(i) = instances.iter().position(|&x| x == c) {
                        instances.remove(i);
                        dead.push(c);
                        // Its states went with it.
                        dead.append(&mut states);
                    }
                    Status::Ok
                }
                3 => fmi2SetupExperiment(
                    c,
                    rng.i32(0..2),
                    pick(&mut rng, &REALS),
                    pick(&mut rng, &REALS),
                    rng.i32(0..2),
                    pick(&mut rng, &REALS),
                ),
                4 => fmi2EnterInitializationMode(c),
                5..=7 => fmi2ExitInitializationMode(c),
                8 => fmi2Terminate(c),
                9 | 10 => fmi2Reset(c),
                11 => {
                    let v: Vec<f64> = (0..nvr).map(|_| pick(&mut rng, &REALS)).collect();
                    fmi2SetReal(
                        c,
                        vrs.as_ptr(),
                        nvr,
                        if rng.u8(..10) == 0 {
                            std::ptr::null()
                        } else {
                            v.as_ptr()
                        },
                    )
                }
                12 => {
                    let v: Vec<i32> = (0..nvr).map(|_| pick(&mut rng, &INTS)).collect();
                    fmi2SetInteger(c, vrs.as_ptr(), nvr, v.as_ptr())
                }
                13 => {
                    let v: Vec<i32> = (0..nvr).map(|_| rng.i32(-1..3)).collect();
                    fmi2SetBoolean(c, vrs.as_ptr(), nvr, v.as_ptr())
                }
                14 => {
                    let v: Vec<FmiString> = (0..nvr)
                        .map(|_| pick(&mut rng, &strings).as_ptr())
                        .collect();
                    fmi2SetString(c, vrs.as_ptr(), nvr, v.as_ptr())
                }
                15 => {
                    let mut out = vec![0.0; nvr];
                    fmi2GetReal(c, vrs.as_ptr(), nvr, out.as_mut_ptr())
                }
                16 => {
                    let mut out = vec![0; nvr];
                    let a = fmi2GetInteger(c, vrs.as_ptr(), nvr, out.as_mut_ptr());
                    let b = fmi2GetBoolean(c, vrs.as_ptr(), nvr, out.as_mut_ptr());
                    a.max(b)
                }
                17 => {
                    let mut out = vec![std::ptr::null(); nvr];
                    let s = fmi2GetString(c, vrs.as_ptr(), nvr, out.as_mut_ptr());
                    if s == Status::Ok {
                        for p in out {
                            assert!(!p.is_null() && CStr::from_ptr(p).to_bytes().len() < 1 << 20);
                        }
                    }
                    s
                }
                18..=25 => {
                    // Most hosts continue from where the instance is; some do not.
                    let mut now = f64::NAN;
                    let t = if rng.u8(..5) > 0 && fmi2GetRealStatus(c, 2, &mut now) == Status::Ok {
                        now
                    } else {
                        t
                    };
                    let h = if rng.bool() {
                        1e-3
                    } else {
                        pick(&mut rng, &STEPS)
                    };
                    let s = fmi2DoStep(c, t, h, 1);
                    steps_ok += usize::from(s == Status::Ok);
                    let mut now = f64::NAN;
                    if fmi2GetRealStatus(c, 2, &mut now) == Status::Ok {
                        times.push(now);
                    }
                    s
                }
                26 => {
                    let mut slot = match rng.u8(..4) {
                        0 if !states.is_empty() => pick(&mut rng, &states),
                        1 => c,
                        _ => std::ptr::null_mut(),
                    };
                    let s = fmi2GetFMUstate(c, &mut slot);
                    if s == Status::Ok && !states.contains(&slot) {
                        states.push(slot);
                    }
                    s
                }
                27 => fmi2SetFMUstate(c, handle(&mut rng, &instances, &states, &dead)),
                28 => {
                    let mut slot = handle(&mut rng, &instances, &states, &dead);
                    let before = slot;
                    let s = fmi2FreeFMUstate(c, &mut slot);
                    if s == Status::Ok
                        && let Some(i) = states.iter().position(|&x| x == before)
                    {
                        states.remove(i);
                        dead.push(before);
                    }
                    s
                }
                _ => match rng.u8(..6) {
                    0 => {
                        let s = handle(&mut rng, &instances, &states, &dead);
                        let mut size = 0usize;
                        let r = fmi2SerializedFMUstateSize(c, s, &mut size);
                        if r == Status::Ok {
                            bytes = vec![0; size];
                            fmi2SerializeFMUstate(c, s, bytes.as_mut_ptr(), size)
                        } else {
                            r
                        }
                    }
                    1 => {
                        let mut junk: Vec<c_char> = bytes.clone();
                        if rng.bool() && !junk.is_empty() {
                            let i = rng.usize(..junk.len());
                            junk[i] = rng.u8(..) as c_char;
                            junk.truncate(rng.usize(..=junk.len()));
                        }
                        let mut s: FmuState = std::ptr::null_mut();
                        let r = fmi2DeSerializeFMUstate(c, junk.as_ptr(), junk.len(), &mut s);
                        if r == Status::Ok {
                            states.push(s);
                        }
                        r
                    }
                    2 => {
                        let mut st = Status::Ok;
                        fmi2GetStatus(c, rng.i32(-1..5), &mut st)
                    }
                    3 => {
                        let mut b = 0;
                        fmi2GetBooleanStatus(c, rng.i32(-1..5), &mut b)
                    }
                    4 => {
                        let cats = [c"logCalls".as_ptr(), c"nope".as_ptr()];
                        fmi2SetDebugLogging(c, rng.i32(0..2), rng.usize(0..=2), cats.as_ptr())
                    }
                    _ => {
                        let mut out = [0.0; 2];
                        let a = fmi2GetDirectionalDerivative(
                            c,
                            std::ptr::null(),
                            0,
                            std::ptr::null(),
                            0,
                            std::ptr::null(),
                            out.as_mut_ptr(),
                        );
                        a.max(fmi2CancelStep(c))
                    }
                },
            }
        };
        assert!(status <= Status::Fatal, "a status FMI 2.0 defines");
        by_status[status as usize] += 1;
    }
    for c in instances {
        // SAFETY: live instances, each freed once.
        unsafe { fmi2FreeInstance(c) };
    }
    eprintln!("CHILD DONE steps_ok={steps_ok} statuses={by_status:?}");
}

/// How deep a sequence got: successful steps, from its child's last line.
fn steps_ok(stderr: &str) -> u64 {
    stderr
        .rsplit("steps_ok=")
        .next()
        .and_then(|s| s.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or(0)
}

#[test]
fn random_call_sequences_never_crash_or_hang() {
    let n: u64 = std::env::var("QUADLEG_FUZZ_SEQUENCES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(300);
    let base: u64 = std::env::var("QUADLEG_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5eed);
    let seeds: Vec<u64> = (0..n).map(|i| base + i).collect();
    let workers = 2;
    let results: Vec<(u64, Result<u64, String>)> = std::thread::scope(|s| {
        let handles: Vec<_> = seeds
            .chunks(seeds.len().div_ceil(workers).max(1))
            .map(|chunk| {
                s.spawn(move || {
                    let mut outcomes = Vec::new();
                    for &seed in chunk {
                        let outcome =
                            match in_child(&format!("seq:{seed}"), Duration::from_secs(60)) {
                                None => Err("hang (killed after 60 s)".to_owned()),
                                Some((status, stderr))
                                    if !status.success() || !stderr.contains("CHILD DONE") =>
                                {
                                    let tail: String =
                                        stderr.lines().rev().take(5).collect::<Vec<_>>().join("\n");
                                    Err(format!("crash ({status}):\n{tail}"))
                                }
                                Some((_, stderr)) => Ok(steps_ok(&stderr)),
                            };
                        outcomes.push((seed, outcome));
                    }
                    outcomes
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    let report: Vec<String> = results
        .iter()
        .filter_map(|(seed, r)| r.as_ref().err().map(|what| (seed, what)))
        .map(|(seed, what)| {
            format!("seed {seed}: {what}\n  replay: {}=seq:{seed} cargo test --release -p quadleg-fmu --test hostile_host -- --exact child --nocapture", quadleg_testkit::child::CASE)
        })
        .collect();
    assert!(
        report.is_empty(),
        "{} of {n} sequences failed:\n{}",
        report.len(),
        report.join("\n")
    );
    // The sequences reach deep: many of them step an initialized instance.
    let stepped = results
        .iter()
        .filter(|(_, r)| matches!(r, Ok(k) if *k > 0))
        .count();
    assert!(
        stepped as u64 * 10 >= n,
        "only {stepped} of {n} sequences ever stepped: the generator does not reach far enough"
    );
    eprintln!("{n} random call sequences: 0 crashes, 0 hangs; {stepped} stepped an instance");
}
