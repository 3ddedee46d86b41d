//! The plant's side of the shared-memory contract: request handling, names, and the
//! `quadleg-plant` process's lifecycle.

use std::path::Path;
use std::process::Command;
use std::time::Duration;

use iceoryx2::prelude::*;
use quadleg_ipc::client::{PlantLink, WaitPolicy};
use quadleg_ipc::error::LinkError;
use quadleg_ipc::node::{Role, config};
use quadleg_ipc::params::params_of;
use quadleg_leg::{Leg, Plant, PlantConfig, Vec3};
use quadleg_msgs::names::{LegName, Services};
use quadleg_msgs::{LOCKSTEP_VERSION, PlantRequest, kind, status};
use quadleg_plant::server::LegState;
use quadleg_testkit::process::{PlantProcess, unique_leg};

fn request(kind: u32) -> PlantRequest {
    PlantRequest {
        version: LOCKSTEP_VERSION,
        kind,
        seq: 7,
        ..PlantRequest::default()
    }
}

fn configured() -> LegState {
    let mut state = LegState::default();
    let params = params_of(
        &Leg::default(),
        &PlantConfig {
            substeps: 10,
            mass_uncertainty: 0.2,
        },
    );
    assert_eq!(
        state
            .handle(&PlantRequest {
                params,
                ..request(kind::CONFIGURE)
            })
            .status,
        status::OK
    );
    state
}

#[test]
fn requests_are_checked_and_answered_with_their_sequence_number() {
    let mut state = LegState::default();
    let r = state.handle(&PlantRequest {
        version: 99,
        ..request(kind::STEP)
    });
    assert_eq!(
        (r.status, r.seq, r.version),
        (status::BAD_VERSION, 7, LOCKSTEP_VERSION)
    );
    assert_eq!(state.handle(&request(kind::STEP)).status, status::NOT_READY);
    assert_eq!(
        state.handle(&request(kind::RESET)).status,
        status::NOT_READY
    );
    assert_eq!(state.handle(&request(42)).status, status::BAD_REQUEST);
    let mut params = params_of(&Leg::default(), &PlantConfig::default());
    params.mass[1] = f64::NAN;
    assert_eq!(
        state
            .handle(&PlantRequest {
                params,
                ..request(kind::CONFIGURE)
            })
            .status,
        status::BAD_REQUEST
    );
    params.mass[1] = 0.3;
    params.substeps = 0;
    assert_eq!(
        state
            .handle(&PlantRequest {
                params,
                ..request(kind::CONFIGURE)
            })
            .status,
        status::BAD_REQUEST
    );

    let mut state = configured();
    assert_eq!(
        state.handle(&request(kind::STEP)).status,
        status::NOT_READY,
        "configured but not reset"
    );
    let reset = PlantRequest {
        q: [0.1, -2.9, 0.8],
        t: 0.5,
        ..request(kind::RESET)
    };
    assert_eq!(
        state
            .handle(&PlantRequest {
                qd: [f64::NAN, 0.0, 0.0],
                ..reset
            })
            .status,
        status::BAD_REQUEST
    );
    assert_eq!(state.handle(&reset).status, status::OK);
    for (tau, dt) in [
        ([0.0; 3], 0.0),
        ([0.0; 3], -1e-3),
        ([f64::INFINITY, 0.0, 0.0], 1e-3),
    ] {
        assert_eq!(
            state
                .handle(&PlantRequest {
                    tau,
                    dt,
                    ..request(kind::STEP)
                })
                .status,
            status::BAD_REQUEST
        );
    }
}

#[test]
fn steps_are_the_embedded_plant_bit_for_bit() {
    let mut state = configured();
    let q0 = [0.1, -2.9, 0.8];
    state.handle(&PlantRequest {
        q: q0,
        ..request(kind::RESET)
    });
    let config = PlantConfig {
        substeps: 10,
        mass_uncertainty: 0.2,
    };
    let mut local = Plant::new(&Leg::default(), &config, Vec3::from(q0)).unwrap();
    for k in 0..100 {
        let tau = [0.01 * f64::from(k), -0.3, 0.2];
        let r = state.handle(&PlantRequest {
            tau,
            dt: 1e-3,
            ..request(kind::STEP)
        });
        let s = local.advance(&Vec3::from(tau), 1e-3).unwrap();
        assert_eq!(
            (r.status, r.q, r.qd),
            (status::OK, <[f64; 3]>::from(s.q), <[f64; 3]>::from(s.qd))
        );
        assert!((r.t - f64::from(k + 1) * 1e-3).abs() < 1e-12);
    }
}

#[test]
fn leg_names_and_service_names() {
    for bad in ["", "a/b", "leg 0", "ü", &"x".repeat(33)] {
        assert!(LegName::new(bad).is_err(), "{bad:?}");
    }
    let leg = LegName::new("front_left-1").unwrap();
    let s = Services::of(&leg);
    assert_eq!(s.telemetry, "quadleg/front_left-1/telemetry");
    assert_eq!(s.request, "quadleg/front_left-1/plant/request");
    assert_eq!(Services::leg_of_telemetry(&s.telemetry), Some(leg));
    assert_eq!(Services::leg_of_telemetry("quadleg/x/plant/request"), None);
    assert_eq!(Services::leg_of_telemetry("other/x/telemetry"), None);
}

#[test]
fn connecting_to_a_leg_nobody_serves_fails_at_once() {
    let leg = LegName::new(&unique_leg("nobody")).unwrap();
    let started = std::time::Instant::now();
    let Err(e) = PlantLink::connect(&leg, WaitPolicy::default()) else {
        panic!("connected to nothing")
    };
    assert!(started.elapsed() < Duration::from_millis(500));
    assert!(
        matches!(&e, LinkError::NoPlant { leg: l, .. } if *l == leg),
        "{e}"
    );
    let e = e.to_string();
    assert!(
        e.contains("no plant serves leg") && e.contains(&format!("quadleg-plant --leg {leg}")),
        "{e}"
    );
}

#[test]
fn the_plant_process_serves_and_cleans_up_on_sigterm() {
    let leg = LegName::new(&unique_leg("life")).unwrap();
    let mut plant = PlantProcess::start(
        Path::new(env!("CARGO_BIN_EXE_quadleg-plant")),
        &[leg.as_str()],
    )
    .unwrap();

    let mut link = PlantLink::connect(&leg, WaitPolicy::default()).unwrap();
    link.configure(params_of(&Leg::default(), &PlantConfig::default()))
        .unwrap();
    let r = link.reset([0.0, -2.9, 0.8], [0.0; 3], 0.0).unwrap();
    assert_eq!(r.q, [0.0, -2.9, 0.8]);
    let r = link.step([0.0; 3], 1e-3).unwrap();
    assert!(
        r.q[1] != -2.9 && (r.t - 1e-3).abs() < 1e-15,
        "the leg falls under gravity"
    );
    let err = link.step([0.0; 3], -1.0).unwrap_err();
    assert!(
        matches!(
            err,
            LinkError::Refused {
                status: status::BAD_REQUEST,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("refused") && err.to_string().contains("bad request"));
    drop(link);

    let status = plant.signal(libc::SIGTERM);
    assert!(status.success(), "{status:?}");
    let name: ServiceName = Services::of(&leg).request.as_str().try_into().unwrap();
    let exists = ipc::Service::does_exist(
        &name,
        &config(Role::Guest),
        MessagingPattern::PublishSubscribe,
    )
    .unwrap();
    assert!(!exists, "the plant removed its services on exit");
}

/// Two plants for one leg would both answer it: the second is refused as busy,
/// by variant, before it creates any port.
#[test]
fn a_second_plant_for_a_leg_is_refused_as_busy() {
    use quadleg_plant::PlantError;
    use quadleg_plant::server::LegServer;
    let leg = LegName::new(&quadleg_testkit::process::unique_leg("busy")).unwrap();
    let node = quadleg_ipc::node::node::<iceoryx2::prelude::ipc::Service>(
        "quadleg-test-busy",
        Role::Owner,
    )
    .unwrap();
    let _first = LegServer::new(&node, leg.clone()).unwrap();
    match LegServer::new(&node, leg.clone()) {
        Err(PlantError::Busy {
            leg: busy, what, ..
        }) => assert_eq!((busy, what), (leg, "plant process")),
        Err(other) => panic!("expected Busy, got {other}"),
        Ok(_) => panic!("a second server for one leg was made"),
    }
}

#[test]
fn the_plant_rejects_bad_command_lines() {
    let out = Command::new(env!("CARGO_BIN_EXE_quadleg-plant"))
        .args(["--leg", "a/b"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("invalid leg name `a/b`"));
    let out = Command::new(env!("CARGO_BIN_EXE_quadleg-plant"))
        .args(["--leg", "x", "--leg", "x"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("leg `x` is named twice"));
    let out = Command::new(env!("CARGO_BIN_EXE_quadleg-plant"))
        .output()
        .unwrap();
    assert!(!out.status.success(), "at least one --leg");
}

#[test]
fn message_layouts_are_the_documented_ones() {
    use quadleg_msgs::{PlantParams, PlantResponse, Telemetry};
    use std::mem::{offset_of, size_of};
    // docs/ipc.md gives these offsets to C, C++ and Python peers: keep them.
    assert_eq!(size_of::<PlantParams>(), 136);
    assert_eq!(size_of::<PlantRequest>(), 248);
    assert_eq!(
        [
            offset_of!(PlantRequest, seq),
            offset_of!(PlantRequest, flags),
            offset_of!(PlantRequest, tau),
            offset_of!(PlantRequest, dt),
            offset_of!(PlantRequest, q),
            offset_of!(PlantRequest, qd),
            offset_of!(PlantRequest, t),
            offset_of!(PlantRequest, params)
        ],
        [8, 16, 24, 48, 56, 80, 104, 112]
    );
    assert_eq!(
        [
            offset_of!(PlantParams, length),
            offset_of!(PlantParams, gravity),
            offset_of!(PlantParams, mass_uncertainty),
            offset_of!(PlantParams, substeps)
        ],
        [24, 96, 120, 128]
    );
    assert_eq!(size_of::<PlantResponse>(), 72);
    assert_eq!(
        [
            offset_of!(PlantResponse, status),
            offset_of!(PlantResponse, seq),
            offset_of!(PlantResponse, t),
            offset_of!(PlantResponse, q),
            offset_of!(PlantResponse, qd)
        ],
        [4, 8, 16, 24, 48]
    );
    assert_eq!(size_of::<Telemetry>(), 264);
    assert_eq!(
        [
            offset_of!(Telemetry, seq),
            offset_of!(Telemetry, tick),
            offset_of!(Telemetry, t),
            offset_of!(Telemetry, q),
            offset_of!(Telemetry, tau),
            offset_of!(Telemetry, rmse),
            offset_of!(Telemetry, rmse_norm),
            offset_of!(Telemetry, energy)
        ],
        [8, 16, 24, 32, 152, 224, 248, 256]
    );
    use iceoryx2::prelude::ZeroCopySend;
    assert_eq!(
        // SAFETY: type_name only reads the static name `message!` wrote.
        unsafe { PlantRequest::type_name() },
        "quadleg::PlantRequest.v1"
    );
    assert_eq!(
        // SAFETY: type_name only reads the static name `message!` wrote.
        unsafe { PlantResponse::type_name() },
        "quadleg::PlantResponse.v1"
    );
    // SAFETY: type_name only reads the static name `message!` wrote.
    assert_eq!(unsafe { Telemetry::type_name() }, "quadleg::Telemetry.v1");

    // The name iceoryx2 sees is the layout's, for every message.
    fn same<T: ZeroCopySend + quadleg_msgs::Layout>() {
        // SAFETY: type_name only returns the static name `message!` wrote.
        let name = unsafe { <T as ZeroCopySend>::type_name() };
        assert_eq!(name, T::LAYOUT.type_name);
    }
    same::<PlantParams>();
    same::<PlantRequest>();
    same::<PlantResponse>();
    same::<Telemetry>();
    same::<quadleg_msgs::JointState>();
    same::<quadleg_msgs::JointCommand>();
}
