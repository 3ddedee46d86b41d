//! The real-time plant's logic (protocol 2) on a simulated clock: deadlines, holds,
//! the watchdog, limits and rejected commands, with no wall-clock time involved.

use quadleg_leg::leg::nominal_initial_joints;
use quadleg_leg::{Leg, Plant, PlantConfig, Vec3};
use quadleg_msgs::{JointCommand, JointState, REALTIME_VERSION, command_flags, state_status};
use quadleg_plant::PlantError;
use quadleg_plant::realtime::{DEFAULT_DAMPING, Driver, Settings};

const T: f64 = 1e-3;
const T_NS: u64 = 1_000_000;

fn driver(settings: Settings) -> Driver {
    let leg = Leg::default();
    Driver::new(
        &leg,
        &PlantConfig::default(),
        nominal_initial_joints(&leg).unwrap(),
        settings,
    )
    .unwrap()
}

fn command(k: u64, tau: [f64; 3]) -> JointCommand {
    JointCommand {
        version: REALTIME_VERSION,
        k,
        tau,
        ..JointCommand::default()
    }
}

/// A command that reaches the plant at `arrival_ns` after its period started.
struct Sent {
    command: JointCommand,
    arrival_ns: u64,
}

/// One simulated period: the plant publishes its state at t_k, latches at t_k + D
/// the newest accepted command that arrived by then, and integrates.
fn period(d: &mut Driver, sent: &[Sent]) -> JointState {
    let state = d.state(d.k() * T_NS, d.k() * T_NS);
    let deadline = d.settings().deadline_ns();
    let mut newest = None;
    for s in sent.iter().filter(|s| s.arrival_ns <= deadline) {
        if d.accepts(&s.command) {
            newest = Some(s.command);
        } else {
            d.reject();
        }
    }
    d.close_period(newest.as_ref()).unwrap();
    state
}

fn on_time(k: u64, tau: [f64; 3]) -> Sent {
    Sent {
        command: command(k, tau),
        arrival_ns: 100_000,
    }
}

#[test]
fn the_clock_waits_for_the_first_command_and_misses_nothing_meanwhile() {
    let mut d = driver(Settings::with_period(T));
    for _ in 0..50 {
        let s = period(&mut d, &[]);
        assert_eq!((s.k, s.status, s.misses), (0, state_status::WAITING, 0));
    }
    period(&mut d, &[on_time(0, [0.1, 0.2, 0.3])]);
    let s = d.state(0, 0);
    assert_eq!((s.k, s.status, s.tau), (1, 0, [0.1, 0.2, 0.3]));
}

#[test]
fn period_k_is_integrated_with_command_k_exactly_as_the_embedded_plant() {
    let leg = Leg::default();
    let q0 = nominal_initial_joints(&leg).unwrap();
    let mut embedded = Plant::new(&leg, &PlantConfig::default(), q0).unwrap();
    let mut d = driver(Settings::with_period(T));
    for k in 0..500u64 {
        let tau = [0.5 * (k as f64 * 0.01).sin(), -1.0, 0.25];
        let s = period(&mut d, &[on_time(k, tau)]);
        assert_eq!(s.q, <[f64; 3]>::from(embedded.state.q), "period {k}");
        assert_eq!(s.qd, <[f64; 3]>::from(embedded.state.qd), "period {k}");
        assert_eq!(s.t, k as f64 * T);
        embedded.advance(&Vec3::from(tau), T).unwrap();
    }
    assert_eq!(d.counts().misses, 0);
}

#[test]
fn a_late_command_is_a_miss_and_the_last_command_is_held() {
    let mut d = driver(Settings::with_period(T));
    period(&mut d, &[on_time(0, [1.0, 2.0, 3.0])]);
    // Period 1's command arrives 1 ns after the deadline; period 2's never comes.
    let late = Sent {
        command: command(1, [9.0, 9.0, 9.0]),
        arrival_ns: d.settings().deadline_ns() + 1,
    };
    period(&mut d, &[late]);
    period(&mut d, &[]);
    let s = d.state(0, 0);
    assert_eq!(s.k, 3);
    assert_eq!(
        s.misses, 2,
        "exactly the two periods without a timely command"
    );
    assert_eq!(s.status, state_status::MISSED);
    assert_eq!(s.tau, [1.0, 2.0, 3.0], "the last command was held");
    // A command exactly at the deadline counts.
    let edge = Sent {
        command: command(3, [4.0, 5.0, 6.0]),
        arrival_ns: d.settings().deadline_ns(),
    };
    period(&mut d, &[edge]);
    let s = d.state(0, 0);
    assert_eq!((s.status, s.tau, s.misses), (0, [4.0, 5.0, 6.0], 2));
}

#[test]
fn the_watchdog_engages_after_exactly_its_window_and_releases_on_a_fresh_command() {
    let mut settings = Settings::with_period(T);
    assert_eq!(settings.watchdog, 10, "10 ms' worth at 1 kHz");
    settings.watchdog = 5;
    let mut d = driver(settings);
    period(&mut d, &[on_time(0, [0.0, 3.0, 0.0])]);
    for missing in 1..=8u32 {
        period(&mut d, &[]);
        let s = d.state(0, 0);
        let engaged = s.status & state_status::WATCHDOG != 0;
        assert_eq!(engaged, missing >= 5, "after {missing} missing commands");
        if engaged {
            // τ = −B q̇ with the rates at the start of the period just applied.
            assert!(s.tau.iter().all(|t| t.abs() < 20.0));
        } else {
            assert_eq!(s.tau, [0.0, 3.0, 0.0]);
        }
    }
    let s = d.state(0, 0);
    period(&mut d, &[on_time(s.k, [0.0, 1.0, 0.0])]);
    let s = d.state(0, 0);
    assert_eq!((s.status, s.tau), (0, [0.0, 1.0, 0.0]));
    assert_eq!(d.counts().watchdog_periods, 4);
}

#[test]
fn the_safe_action_is_damping_within_the_limits() {
    let mut d = driver(Settings::with_period(T));
    // Swing the leg, then ask for the safe action.
    for k in 0..50 {
        period(&mut d, &[on_time(k, [0.0, 0.5, -0.5])]);
    }
    let before = d.state(0, 0);
    let mut safe = command(before.k, [100.0; 3]);
    safe.flags = command_flags::SAFE;
    period(
        &mut d,
        &[Sent {
            command: safe,
            arrival_ns: 0,
        }],
    );
    let s = d.state(0, 0);
    assert_eq!(
        s.status,
        state_status::SAFE,
        "damping within the limits, no clipping"
    );
    assert!(
        before.qd.iter().any(|w| w.abs() > 0.1),
        "the leg was moving"
    );
    for i in 0..3 {
        assert_eq!(
            s.tau[i],
            (-DEFAULT_DAMPING * before.qd[i]).clamp(-20.0, 20.0)
        );
    }
}

#[test]
fn a_late_safe_command_is_still_honoured() {
    let mut d = driver(Settings::with_period(T));
    for k in 0..10 {
        period(&mut d, &[on_time(k, [0.0, 0.5, -0.5])]);
    }
    // A SAFE command for period 3, long closed, arrives now: the leg goes safe.
    let mut safe = command(3, [0.0; 3]);
    safe.flags = command_flags::SAFE;
    let late_normal = command(4, [1.0; 3]);
    period(
        &mut d,
        &[Sent {
            command: late_normal,
            arrival_ns: 0,
        }],
    );
    assert_eq!(
        d.state(0, 0).status,
        state_status::MISSED,
        "a late ordinary command is a miss"
    );
    period(
        &mut d,
        &[Sent {
            command: safe,
            arrival_ns: 0,
        }],
    );
    assert_eq!(d.state(0, 0).status, state_status::SAFE);
}

#[test]
fn torques_beyond_the_limits_are_clipped_and_reported() {
    let mut settings = Settings::with_period(T);
    settings.torque_limit = [1.0, 2.0, 3.0];
    let mut d = driver(settings);
    period(&mut d, &[on_time(0, [5.0, -5.0, 0.5])]);
    let s = d.state(0, 0);
    assert_eq!(s.tau, [1.0, -2.0, 0.5]);
    assert_eq!((s.status, s.saturations), (state_status::SATURATED, 1));
    // A held command stays clipped.
    period(&mut d, &[]);
    assert_eq!(d.state(0, 0).tau, [1.0, -2.0, 0.5]);
}

#[test]
fn malformed_commands_are_rejected_and_count_as_missing() {
    let mut d = driver(Settings::with_period(T));
    period(&mut d, &[on_time(0, [1.0; 3])]);
    let mut wrong_version = command(1, [7.0; 3]);
    wrong_version.version = 1;
    let bad = [
        wrong_version,
        command(1, [f64::NAN, 0.0, 0.0]),
        command(1, [0.0, f64::INFINITY, 0.0]),
        command(5, [7.0; 3]),
    ];
    let sent: Vec<Sent> = bad
        .iter()
        .map(|c| Sent {
            command: *c,
            arrival_ns: 0,
        })
        .collect();
    period(&mut d, &sent);
    let s = d.state(0, 0);
    assert_eq!(
        (s.status, s.tau, s.misses),
        (state_status::MISSED, [1.0; 3], 1)
    );
    assert_eq!(d.counts().rejected, 4);
}

#[test]
fn settings_are_checked() {
    let ok = Settings::with_period(T);
    assert!(ok.validate().is_ok());
    for (bad, what) in [
        (Settings { deadline: T, ..ok }, "deadline"),
        (
            Settings {
                deadline: 0.0,
                ..ok
            },
            "deadline",
        ),
        (
            Settings {
                period: f64::NAN,
                ..ok
            },
            "period",
        ),
        (Settings { watchdog: 0, ..ok }, "watchdog"),
        (
            Settings {
                torque_limit: [1.0, -1.0, 1.0],
                ..ok
            },
            "torque limits",
        ),
        (
            Settings {
                damping: f64::INFINITY,
                ..ok
            },
            "damping",
        ),
    ] {
        let PlantError::Settings(e) = bad.validate().unwrap_err() else {
            panic!("{what}: not a settings error");
        };
        assert!(e.contains(what), "{e}");
    }
}

/// A leg whose dynamics blow up says so once, as its own variant, and then holds
/// its state: later periods close without an error and without moving.
#[test]
fn a_diverged_leg_is_an_error_of_its_own_and_then_holds() {
    let mut d = driver(Settings {
        torque_limit: [1e300; 3],
        ..Settings::with_period(0.001)
    });
    match d.close_period(Some(&command(0, [1e300; 3]))) {
        Err(PlantError::Diverged { k: 0, .. }) => {}
        other => panic!("expected Diverged at k = 0, got {other:?}"),
    }
    let k = d.k();
    assert_eq!(d.close_period(Some(&command(k, [0.0; 3]))), Ok(()));
    assert_eq!(d.k(), k, "a diverged leg does not advance");
}
