//! The FMI 3.0 hot path allocates nothing: `fmi3SetFloat64`, `fmi3DoStep` and
//! `fmi3GetFloat64` through the crate's exported functions (linked into this executable),
//! whose global allocator counts the calling thread's allocations (tests/no_alloc.rs does
//! the same for FMI 2.0).

mod fmi3_harness;
use fmi3_harness::*;
use hybrid_transmission::fmi3 as f3;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::{c_char, CString};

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

/// `steps` steps of 1 ms from step `from`: SetFloat64 of the pedals, DoStep, GetFloat64 of
/// every Float64 output (and `time`).
fn drive(f: &Fmu3, from: usize, steps: usize, outs: &[u32], y: &mut [f64]) {
    let pedal_vrs = [vr("accelerator"), vr("brake")];
    let (mut a, mut b, mut c, mut t) = (0u8, 0u8, 0u8, 0.0);
    for k in from..from + steps {
        let (acc, brake) = pedals(k / 10);
        let u = [acc, brake];
        // SAFETY: live instance; arrays of the stated lengths; writable flags.
        unsafe {
            assert_eq!(
                f3::fmi3SetFloat64(f.c, pedal_vrs.as_ptr(), 2, u.as_ptr(), 2),
                OK
            );
            let s = f3::fmi3DoStep(
                f.c,
                k as f64 * 1e-3,
                1e-3,
                1,
                &mut a,
                &mut b,
                &mut c,
                &mut t,
            );
            assert_eq!(s, OK, "step {k}");
            let n = outs.len();
            assert_eq!(
                f3::fmi3GetFloat64(f.c, outs.as_ptr(), n, y.as_mut_ptr(), n),
                OK
            );
        }
    }
}

/// The drive with logging on and `categories` enabled (`None`: logging off).
fn check(categories: Option<&[&str]>) {
    let f = Fmu3::with(&Args {
        logging_on: categories.is_some(),
        ..Args::default()
    });
    if let Some(categories) = categories {
        let names: Vec<CString> = categories
            .iter()
            .map(|s| CString::new(*s).unwrap())
            .collect();
        let ptrs: Vec<*const c_char> = names.iter().map(|s| s.as_ptr()).collect();
        // SAFETY: live instance; `ptrs` holds `ptrs.len()` valid strings.
        assert_eq!(
            unsafe { f3::fmi3SetDebugLogging(f.c, 1, ptrs.len(), ptrs.as_ptr()) },
            OK
        );
    }
    assert_eq!(f.enter_init(0.0, None), OK);
    assert_eq!(f.exit_init(), OK);
    assert_eq!(f.set_bool(vr("ignition"), true), OK);
    let mut outs = float_outputs();
    outs.push(0);
    let mut y = vec![0.0; outs.len()];
    // Warm-up: the first second fills the controller's rate window.
    drive(&f, 0, 1000, &outs, &mut y);
    f.log.clear();
    let n = allocations_during(|| drive(&f, 1000, 20_000, &outs, &mut y));
    assert!(y.iter().all(|v| v.is_finite()), "outputs finite");
    assert_eq!(y[outs.len() - 1], 21.0, "time after 21,000 steps of 1 ms");
    assert_eq!(
        n, 0,
        "{n} heap allocations in 20,000 SetFloat64+DoStep+GetFloat64 (categories {categories:?})"
    );
    assert!(f.log.entries().is_empty(), "{}", f.log.dump());
}

#[test]
fn fmi3_hot_path_does_not_allocate_with_logging_off() {
    check(None);
}

#[test]
fn fmi3_hot_path_does_not_allocate_with_status_logging_on() {
    check(Some(&[
        "logStatusWarning",
        "logStatusDiscard",
        "logStatusError",
        "logStatusFatal",
    ]));
}

/// The counter sees this thread's allocations (otherwise the tests above prove nothing).
#[test]
fn the_counter_counts() {
    let n = allocations_during(|| drop(std::hint::black_box(vec![1u8; 16])));
    assert_eq!(n, 1);
}
