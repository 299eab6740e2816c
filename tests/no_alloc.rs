//! The hot path allocates nothing: `fmi2DoStep`, `fmi2SetReal` and `fmi2GetReal` (and the
//! FLC inside DoStep) are called through the crate's C-ABI functions, linked into this test
//! executable, whose global allocator counts the allocations of the calling thread.
//!
//! Counting per thread keeps the other tests' threads (and the harness) out of the count.

mod common;

use fmu_core::{Causality, VarType};
use fmu_fmi2::abi::{fmi2CallbackFunctions, fmi2Component};
use hybrid_transmission::fmi2 as ffi;
use hybrid_transmission::DESCRIPTION;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::{c_char, c_int, c_void, CString};

struct Counting;

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    // `try_with`: the allocator also runs while thread-locals are being torn down.
    let _ = ALLOCS.try_with(|n| n.set(n.get() + 1));
}

// SAFETY: forwards to the system allocator unchanged; counting touches only a const-initialized
// thread-local Cell, which never allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as ours.
        unsafe { System.alloc(l) }
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as ours.
        unsafe { System.alloc_zeroed(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        // SAFETY: same contract as ours.
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        count();
        // SAFETY: same contract as ours.
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static A: Counting = Counting;

fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCS.with(Cell::get);
    f();
    ALLOCS.with(Cell::get) - before
}

/// A logger that records how often it was called (non-variadic: see tests/common/mod.rs for
/// why this is sound on x86-64 SysV / AArch64 Linux with the FMU's `"%s"` calls).
unsafe extern "C" fn counting_logger(
    env: *mut c_void,
    _instance: *const c_char,
    _status: c_int,
    _category: *const c_char,
    _message: *const c_char,
    _text: *const c_char,
) {
    // SAFETY: env is the `Cell<usize>` the test passed as componentEnvironment.
    let calls = unsafe { &*(env as *const Cell<usize>) };
    calls.set(calls.get() + 1);
}

const VR_ACCELERATOR: u32 = 2;
const VR_BRAKE: u32 = 3;

fn real_outputs() -> Vec<u32> {
    DESCRIPTION
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
        .map(|v| v.vr)
        .collect()
}

/// An initialized instance (start 0, no stop time) logging to `calls`.
fn instance(logging_on: bool, calls: &Cell<usize>) -> fmi2Component {
    let resources = format!("file://{}/resources", env!("CARGO_MANIFEST_DIR"));
    let (name, guid, res) = (
        CString::new("no_alloc").unwrap(),
        CString::new(DESCRIPTION.instantiation_token).unwrap(),
        CString::new(resources).unwrap(),
    );
    type Fixed = unsafe extern "C" fn(
        *mut c_void,
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const c_char,
    );
    // SAFETY: only the type changes (fixed → variadic signature); the FMU calls it with
    // exactly six arguments, which the SysV ABI passes identically either way.
    let logger = unsafe {
        std::mem::transmute::<
            Fixed,
            unsafe extern "C" fn(
                *mut c_void,
                *const c_char,
                c_int,
                *const c_char,
                *const c_char,
                ...
            ),
        >(counting_logger)
    };
    let callbacks = fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: calls as *const Cell<usize> as *mut c_void,
    };
    // SAFETY: valid strings and callbacks for the call; `calls` outlives the instance.
    let c = unsafe {
        ffi::fmi2Instantiate(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            res.as_ptr(),
            &callbacks,
            0,
            logging_on as c_int,
        )
    };
    assert!(!c.is_null(), "fmi2Instantiate failed");
    // SAFETY: live component.
    unsafe {
        assert_eq!(ffi::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(ffi::fmi2EnterInitializationMode(c), 0);
        assert_eq!(ffi::fmi2ExitInitializationMode(c), 0);
    }
    c
}

/// Accelerator and brake over a drive: press, cruise, brake to a stop, press again; pedals
/// change every 0.1 s, so the FLC, the rate filter, the clutch and stick/slip all switch.
fn pedals(k: usize) -> [f64; 2] {
    let t = (k / 100) as f64 * 0.1;
    match (t as usize) % 20 {
        0..=1 => [0.0, 0.0],
        2..=4 => [0.2 * (t % 20.0 - 1.0), 0.0],
        5..=9 => [0.6, 0.0],
        10..=14 => [0.0, 0.8],
        _ => [0.3, 0.0],
    }
}

/// Runs `steps` steps of 1 ms from step `from` (SetReal, DoStep, GetReal of every Real output).
fn drive(c: fmi2Component, from: usize, steps: usize, outs: &[u32], y: &mut [f64]) {
    for k in from..from + steps {
        let u = pedals(k);
        // SAFETY: live component; arrays of the stated lengths.
        unsafe {
            assert_eq!(
                ffi::fmi2SetReal(c, [VR_ACCELERATOR, VR_BRAKE].as_ptr(), 2, u.as_ptr()),
                0
            );
            assert_eq!(ffi::fmi2DoStep(c, k as f64 * 1e-3, 1e-3, 1), 0, "step {k}");
            assert_eq!(
                ffi::fmi2GetReal(c, outs.as_ptr(), outs.len(), y.as_mut_ptr()),
                0
            );
        }
    }
}

/// Runs the drive with logging on and `categories` enabled (`None`: logging off).
fn check(categories: Option<&[&str]>) {
    let logging_on = categories.is_some();
    let calls = Cell::new(0);
    let c = instance(logging_on, &calls);
    if let Some(categories) = categories {
        let names: Vec<CString> = categories
            .iter()
            .map(|s| CString::new(*s).unwrap())
            .collect();
        let ptrs: Vec<*const c_char> = names.iter().map(|s| s.as_ptr()).collect();
        // SAFETY: live component; `ptrs` holds `ptrs.len()` valid strings.
        let s = unsafe { ffi::fmi2SetDebugLogging(c, 1, ptrs.len(), ptrs.as_ptr()) };
        assert_eq!(s, 0);
    }
    let outs = real_outputs();
    let mut y = vec![0.0; outs.len()];
    // Warm-up: the first second fills the rate window; nothing in it is lazily allocated later.
    drive(c, 0, 1000, &outs, &mut y);
    let logged_before = calls.get();
    let n = allocations_during(|| drive(c, 1000, 40_000, &outs, &mut y));
    let logged = calls.get() - logged_before;
    let finite = y.iter().all(|v| v.is_finite());
    // SAFETY: live component, not used afterwards.
    unsafe { ffi::fmi2FreeInstance(c) };
    assert!(finite, "outputs finite");
    assert_eq!(
        n, 0,
        "{n} heap allocations in 40,000 SetReal+DoStep+GetReal (logging on: {logging_on}, {logged} messages)"
    );
    assert_eq!(logged, 0, "a legal drive logs no warning or error");
}

#[test]
fn hot_path_does_not_allocate_with_logging_off() {
    check(None);
}

/// With logging on for the status categories (what an importer shows by default) a legal
/// drive sends nothing, so nothing is allocated: messages are only formatted when sent.
/// (`logCalls` and `logEvents` do format a message per call or event, and allocate.)
#[test]
fn hot_path_does_not_allocate_with_status_logging_on() {
    check(Some(STATUS_CATEGORIES));
}

/// The status categories: what an importer shows by default.
const STATUS_CATEGORIES: &[&str] = &[
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
];

/// The counter sees this thread's allocations (otherwise the tests above prove nothing).
#[test]
fn the_counter_counts() {
    let n = allocations_during(|| drop(std::hint::black_box(vec![1u8; 16])));
    assert_eq!(n, 1);
}

/// Value references of the outputs read with fmi2GetInteger and fmi2GetBoolean.
fn discrete_outputs(ty: &[VarType]) -> Vec<u32> {
    DESCRIPTION
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && ty.contains(&v.ty))
        .map(|v| v.vr)
        .collect()
}

fn vr(name: &str) -> u32 {
    DESCRIPTION
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

/// Every mode of [`common::every_mode_inputs`] (at 1 ms: ten steps per row) through
/// SetReal, SetBoolean, DoStep, GetReal, GetInteger and GetBoolean: the wheels stuck, the
/// clutch locked after an engine failure, reverse, robot mode and a load torque allocate
/// nothing either; each mode is seen in the counted stretch.
#[test]
fn no_mode_allocates() {
    let calls = Cell::new(0);
    let c = instance(true, &calls);
    let status: Vec<CString> = STATUS_CATEGORIES
        .iter()
        .map(|s| CString::new(*s).unwrap())
        .collect();
    let ptrs: Vec<*const c_char> = status.iter().map(|s| s.as_ptr()).collect();
    // SAFETY: live component; `ptrs` holds `ptrs.len()` valid strings.
    assert_eq!(
        unsafe { ffi::fmi2SetDebugLogging(c, 1, ptrs.len(), ptrs.as_ptr()) },
        0
    );
    let (real_in, bool_in): (Vec<usize>, Vec<usize>) =
        (0..8).partition(|&i| !common::INPUT_IS_BOOLEAN[i]);
    let real_vrs: Vec<u32> = real_in.iter().map(|&i| common::INPUT_VRS[i]).collect();
    let bool_vrs: Vec<u32> = bool_in.iter().map(|&i| common::INPUT_VRS[i]).collect();
    let outs = real_outputs();
    let ints = discrete_outputs(&[VarType::Integer, VarType::Enumeration]);
    let bools = discrete_outputs(&[VarType::Boolean]);
    let col = |vrs: &[u32], name: &str| vrs.iter().position(|&v| v == vr(name)).unwrap();
    let (i_w, i_e) = (col(&outs, "wheel_speed"), col(&outs, "engine_speed"));
    let (i_stuck, i_locked, i_enabled, i_rev) = (
        col(&bools, "wheel_stuck"),
        col(&bools, "engine_clutch_locked"),
        col(&bools, "engine_enabled"),
        col(&bools, "reverse_engaged"),
    );
    let i_cond = col(&ints, "driving_condition");
    let decelerating = i32::from(model::DrivingCondition::Decelerating);
    let (mut y, mut n, mut b) = (
        vec![0.0; outs.len()],
        vec![0; ints.len()],
        vec![0; bools.len()],
    );
    let (mut u, mut v) = (vec![0.0; real_vrs.len()], vec![0; bool_vrs.len()]);
    // [stuck, braking, reverse, clutch locked on the ring alone, robot mode, load torque]
    let mut seen = [false; 6];
    let warm_up = 1000;
    let mut step = |k: usize, seen: &mut [bool; 6]| {
        let x = common::every_mode_inputs(k / 10);
        for (j, &i) in real_in.iter().enumerate() {
            u[j] = x[i];
        }
        for (j, &i) in bool_in.iter().enumerate() {
            v[j] = c_int::from(x[i] != 0.0);
        }
        // SAFETY: live component; arrays of the stated lengths.
        unsafe {
            assert_eq!(
                ffi::fmi2SetReal(c, real_vrs.as_ptr(), u.len(), u.as_ptr()),
                0
            );
            assert_eq!(
                ffi::fmi2SetBoolean(c, bool_vrs.as_ptr(), v.len(), v.as_ptr()),
                0
            );
            assert_eq!(ffi::fmi2DoStep(c, k as f64 * 1e-3, 1e-3, 1), 0, "step {k}");
            assert_eq!(
                ffi::fmi2GetReal(c, outs.as_ptr(), outs.len(), y.as_mut_ptr()),
                0
            );
            assert_eq!(
                ffi::fmi2GetInteger(c, ints.as_ptr(), ints.len(), n.as_mut_ptr()),
                0
            );
            assert_eq!(
                ffi::fmi2GetBoolean(c, bools.as_ptr(), bools.len(), b.as_mut_ptr()),
                0
            );
        }
        let rolling = y[i_w].abs() > 0.1;
        seen[0] |= b[i_stuck] != 0;
        seen[1] |= n[i_cond] == decelerating && x[2] > 0.0 && rolling;
        seen[2] |= b[i_rev] != 0 && y[i_w] < -0.1;
        seen[3] |= b[i_locked] != 0 && b[i_enabled] == 0 && y[i_e] == 0.0 && rolling;
        seen[4] |= x[5] != 0.0 && x[2] > 0.0 && y[i_w] > 0.5;
        seen[5] |= x[7] != 0.0 && rolling;
    };
    let mut ignored = [false; 6];
    for k in 0..warm_up {
        step(k, &mut ignored);
    }
    let total = common::EVERY_MODE_STEPS * 10;
    let allocations = allocations_during(|| {
        for k in warm_up..total {
            step(k, &mut seen);
        }
    });
    // SAFETY: live component, not used afterwards.
    unsafe { ffi::fmi2FreeInstance(c) };
    assert_eq!(
        seen, [true; 6],
        "[stuck, braking, reverse, clutch locked, robot mode, load torque] reached"
    );
    assert_eq!(
        allocations,
        0,
        "{allocations} heap allocations in {} steps through every mode",
        total - warm_up
    );
    assert_eq!(calls.get(), 0, "a legal drive logs no warning or error");
}
