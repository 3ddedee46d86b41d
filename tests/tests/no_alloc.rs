//! No heap allocation per control tick, in any plant mode: a counting global
//! allocator watches everything from fmi2SetReal of the inputs to fmi2GetReal of
//! the outputs, through the FMU's C ABI. One test in its own binary, because the
//! allocator is the whole process's.
//!
//! iceoryx2 0.10 itself allocates one small block per sample it sends (the shared
//! state of each loan, `SampleMutUninit::new`), with `send_copy` and the loan API
//! alike. So the test measures a bare iceoryx2 publisher in the same run and
//! requires the FMU to add nothing to it: zero allocations without iceoryx2, and
//! exactly iceoryx2's own per sample it sends (one telemetry sample per tick, and
//! in shm mode one request).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};

use quadleg::model::LegController;
use quadleg_fmi::{Causality, Model, Value};
use quadleg_ipc::node::{Role, node, service_name};
use quadleg_msgs::names::LegName;
use quadleg_testkit::host::{Instance, vr};
use quadleg_testkit::process::{PlantProcess, sibling_binary, unique_leg};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

thread_local! {
    static WATCHING: Cell<bool> = const { Cell::new(false) };
}

// SAFETY: every call is forwarded unchanged to the system allocator; counting
// touches only an atomic and a const-initialised thread-local, neither of which
// allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if WATCHING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: the caller's layout, passed on.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: ptr came from System.alloc with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if WATCHING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: as for dealloc, with the caller's new size.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Allocations made by `f` on this thread.
fn allocations_in(f: impl FnOnce()) -> u64 {
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    WATCHING.with(|w| w.set(true));
    f();
    WATCHING.with(|w| w.set(false));
    ALLOCATIONS.load(Ordering::Relaxed) - before
}

fn real_outputs() -> Vec<u32> {
    LegController::info()
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && matches!(v.value, Value::Real(..)))
        .map(|v| v.value_reference)
        .collect()
}

/// 500 ticks of set inputs → doStep → get every Real output, counted.
fn ticks_allocate(fmu: &Instance) -> u64 {
    let inputs: Vec<u32> = [
        "q_meas[1]",
        "q_meas[2]",
        "q_meas[3]",
        "qd_meas[1]",
        "qd_meas[2]",
        "qd_meas[3]",
    ]
    .iter()
    .map(|n| vr(n))
    .collect();
    let outputs = real_outputs();
    let mut out = vec![0.0; outputs.len()];
    let mut values = [0.05, 1.0, -1.5, 0.0, 0.0, 0.0];
    // Warm up: the first step may build caches; the claim is about the steady state.
    for k in 0..10 {
        fmu.set_reals(&inputs, &values).unwrap();
        fmu.do_step(f64::from(k) * 1e-3, 1e-3).unwrap();
        fmu.get_reals(&outputs, &mut out).unwrap();
    }
    allocations_in(|| {
        for k in 10..510 {
            values[0] = 0.05 + 1e-4 * f64::from(k);
            fmu.set_reals(&inputs, &values).unwrap();
            fmu.do_step(f64::from(k) * 1e-3, 1e-3).unwrap();
            fmu.get_reals(&outputs, &mut out).unwrap();
        }
    })
}

/// What 500 sends of a bare iceoryx2 publisher allocate: the anchor.
fn bare_iceoryx2_sends(tag: &str) -> u64 {
    let node = node::<iceoryx2::service::ipc_threadsafe::Service>(
        &format!("alloc-anchor-{tag}"),
        Role::Guest,
    )
    .unwrap();
    let service = node
        .service_builder(&service_name(&format!("quadleg-test/{tag}/anchor")).unwrap())
        .publish_subscribe::<u64>()
        .open_or_create()
        .unwrap();
    let publisher = service.publisher_builder().create().unwrap();
    let _subscriber = service.subscriber_builder().create().unwrap();
    for k in 0..10 {
        publisher.send_copy(k).unwrap();
    }
    allocations_in(|| {
        for k in 0..500 {
            publisher.send_copy(k).unwrap();
        }
    })
}

#[test]
fn no_mode_allocates_per_tick() {
    // The counter works: a Vec allocates.
    assert!(allocations_in(|| drop(std::hint::black_box(vec![1u8; 64]))) >= 1);
    let tag = format!("alloc{}", std::process::id());
    let per_500_sends = bare_iceoryx2_sends(&tag);
    eprintln!("a bare iceoryx2 publisher: {per_500_sends} allocations in 500 sends");

    let leg = LegName::new(&unique_leg("alloc")).unwrap();
    let _plant = PlantProcess::start(&sibling_binary("quadleg-plant"), &[leg.as_str()]).unwrap();
    // (plant mode, telemetry, iceoryx2 samples sent per tick)
    for (mode, telemetry, sends) in [
        (1, false, 0),
        (1, true, 1),
        (2, false, 0),
        (2, true, 1),
        (3, true, 2),
    ] {
        let fmu = Instance::new(&format!("alloc-{mode}")).unwrap();
        fmu.set_integer("plant", mode).unwrap();
        fmu.set_string("leg", leg.as_str()).unwrap();
        fmu.set_boolean("telemetry", telemetry).unwrap();
        let fmu = fmu.start().unwrap();
        let n = ticks_allocate(&fmu);
        assert_eq!(
            n,
            sends * per_500_sends,
            "plant mode {mode}, telemetry {telemetry}: {n} allocations in 500 ticks, iceoryx2 alone makes {per_500_sends} per 500 sends"
        );
    }
}
