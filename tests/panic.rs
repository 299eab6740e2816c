//! A panic inside the model is contained by the front-end: the call returns Fatal, the message
//! (with the panic's text) is logged, the process lives, the instance refuses every further
//! call but fmi2FreeInstance, and other instances of the library go on.
//!
//! The panicking model is the layer's test model `tests/counter_fmu` (never shipped), which
//! panics inside `do_step` at the step its input `panic_at_step` names. Each FMI front-end
//! has one function that drives the panic through its C ABI and returns an [`Outcome`]; the
//! checks on it are shared ([`assert_contained`]).

mod common;
use common::*;

/// What the model's panic message contains (`counter_fmu::PANIC_MESSAGE`: the test model
/// cannot be linked beside HybridTransmission, both export the FMI symbols).
const PANIC_TEXT: &str = "the test-only panic_at_step was reached";
/// The step inside which the model panics.
const PANIC_STEP: i32 = 3;

/// What a front-end did around a panic inside its step function.
struct Outcome {
    /// Status of each step call, the last being the one that panicked.
    steps: Vec<Status>,
    /// The messages the panicking instance logged, and their statuses.
    log: Vec<LogEntry>,
    /// (function, status) of every further call on the panicked instance.
    later: Vec<(&'static str, Status)>,
    /// The counter of a second instance of the same library, stepped after the panic, and
    /// how many steps it took.
    other: (f64, i32),
}

#[track_caller]
fn assert_contained(front_end: &str, o: &Outcome) {
    let n = PANIC_STEP as usize;
    assert_eq!(o.steps.len(), n, "{front_end}: step calls");
    assert!(
        o.steps[..n - 1].iter().all(|&s| s == OK),
        "{front_end}: the steps before the panic: {:?}",
        o.steps
    );
    assert_eq!(
        o.steps[n - 1],
        FATAL,
        "{front_end}: the step that panicked returns Fatal"
    );
    let fatal = o
        .log
        .iter()
        .find(|e| e.status == FATAL && e.message.contains(PANIC_TEXT))
        .unwrap_or_else(|| {
            panic!(
                "{front_end}: no Fatal message with the panic's text; logged: {:#?}",
                o.log
            )
        });
    assert!(
        fatal.message.contains("DoStep"),
        "{front_end}: the message names the function: {}",
        fatal.message
    );
    assert!(
        !o.later.is_empty(),
        "{front_end}: no call was tried after the panic"
    );
    for &(function, status) in &o.later {
        // FMI 2.0 §2.1.3 / FMI 3.0 §2.2.3: after Fatal only freeing the instance is allowed;
        // the layer answers every other call with Fatal (Error would be legal too).
        assert!(
            status == FATAL || status == ERROR,
            "{front_end}: {function} after the panic returned {status}"
        );
    }
    assert!(
        o.later
            .iter()
            .any(|&(f, s)| f.ends_with("DoStep") && s == FATAL),
        "{front_end}: a further step returns Fatal: {:?}",
        o.later
    );
    assert_eq!(
        o.other,
        (2.0 * 5.0, 5),
        "{front_end}: another instance of the library steps on after the panic"
    );
}

const VR_INCREMENT: Vr = 1;
const VR_PANIC_AT_STEP: Vr = 2;
const VR_COUNT: Vr = 100;
const VR_STEPS: Vr = 101;

/// FMI 2.0: the counter panics inside its third fmi2DoStep.
fn fmi2_outcome() -> Outcome {
    let other = Fmu::with(&Options::of(&COUNTER, "other"));
    other.init(0.0, None);
    assert_eq!(other.set_real(VR_INCREMENT, 2.0), OK);

    let fmu = Fmu::with(&Options::of(&COUNTER, "panicking"));
    assert_eq!(fmu.set_integer(VR_PANIC_AT_STEP, PANIC_STEP), OK);
    fmu.init(0.0, None);
    let mut steps = Vec::new();
    for k in 0..PANIC_STEP {
        let s = fmu.do_step(k as f64 * 0.1, 0.1);
        steps.push(s);
        if s != OK {
            break;
        }
    }
    // SAFETY: a live instance of COUNTER's library (Fatal, not freed).
    let later = unsafe { call_every_function_in(fmu.api, fmu.c) };
    let log = fmu.log.entries();
    drop(fmu); // fmi2FreeInstance of the panicked instance

    for k in 0..5 {
        assert_eq!(
            other.do_step(k as f64 * 0.1, 0.1),
            OK,
            "{}",
            other.log.dump()
        );
    }
    let (s, count) = other.get_reals(&[VR_COUNT]);
    assert_eq!(s, OK);
    let (s, n) = other.get_integer(VR_STEPS);
    assert_eq!(s, OK);
    Outcome {
        steps,
        log,
        later,
        other: (count[0], n),
    }
}

#[test]
fn fmi2_a_panic_in_do_step_is_contained() {
    assert_contained("FMI 2.0", &fmi2_outcome());
}

/// FMI 3.0: the counter panics inside its third fmi3DoStep (its `fmi3*` functions, loaded
/// from the same library, with FMI 3.0's logger).
fn fmi3_outcome() -> Outcome {
    use fmu_fmi3::abi::*;
    use std::ffi::{c_void, CStr, CString};
    use std::sync::Mutex;

    unsafe extern "C" fn record(
        env: fmi3InstanceEnvironment,
        status: fmi3Status,
        category: fmi3String,
        message: fmi3String,
    ) {
        let text = |p: fmi3String| {
            if p.is_null() {
                String::new()
            } else {
                // SAFETY: the FMU passes NUL-terminated strings valid for the call.
                unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
            }
        };
        // SAFETY: `env` is the `Mutex` below, which outlives every instance.
        let log = unsafe { &*(env as *const Mutex<Vec<LogEntry>>) };
        log.lock().unwrap().push(LogEntry {
            instance: String::new(),
            status,
            category: text(category),
            message: text(message),
        });
    }

    let loaded = COUNTER.loaded();
    // SAFETY: the counter's cdylib, built by cargo for this test; its fmi3 symbols have the
    // types of fmu_fmi3::abi (export_fmi3! assigns each function to its type).
    let lib = unsafe { libloading::Library::new(&loaded.library) }.expect("load counter_fmu");
    macro_rules! sym {
        ($name:literal, $ty:ty) => {
            // SAFETY: see above.
            *unsafe { lib.get::<$ty>($name.as_bytes()) }.expect($name)
        };
    }
    let instantiate = sym!("fmi3InstantiateCoSimulation", fmi3InstantiateCoSimulationFn);
    let enter_init = sym!("fmi3EnterInitializationMode", fmi3EnterInitializationModeFn);
    let exit_init = sym!("fmi3ExitInitializationMode", fmi3ExitInitializationModeFn);
    let set_f64 = sym!("fmi3SetFloat64", fmi3SetFloat64Fn);
    let get_f64 = sym!("fmi3GetFloat64", fmi3GetFloat64Fn);
    let set_i32 = sym!("fmi3SetInt32", fmi3SetInt32Fn);
    let get_i32 = sym!("fmi3GetInt32", fmi3GetInt32Fn);
    let do_step = sym!("fmi3DoStep", fmi3DoStepFn);
    let terminate = sym!("fmi3Terminate", fmi3TerminateFn);
    let reset = sym!("fmi3Reset", fmi3ResetFn);
    let get_state = sym!("fmi3GetFMUState", fmi3GetFMUStateFn);
    let free = sym!("fmi3FreeInstance", fmi3FreeInstanceFn);

    let log: Mutex<Vec<LogEntry>> = Mutex::new(Vec::new());
    let token = CString::new(loaded.guid.as_str()).unwrap();
    // FMI 3.0 passes the resources folder as a path ending in a separator, not a URI.
    let resources = CString::new(format!(
        "{}/{}/",
        env!("CARGO_MANIFEST_DIR"),
        COUNTER.resources
    ))
    .unwrap();
    let new_instance = |name: &str| {
        let name = CString::new(name).unwrap();
        // SAFETY: valid strings for the call; the environment is `log`, alive until the end.
        let c = unsafe {
            instantiate(
                name.as_ptr(),
                token.as_ptr(),
                resources.as_ptr(),
                fmi3False,
                fmi3True,
                fmi3False,
                fmi3False,
                std::ptr::null(),
                0,
                &log as *const _ as *mut c_void,
                Some(record),
                None,
            )
        };
        assert!(
            !c.is_null(),
            "fmi3InstantiateCoSimulation: {:#?}",
            log.lock().unwrap()
        );
        // SAFETY: a live instance.
        let s = unsafe { enter_init(c, fmi3False, 0.0, 0.0, fmi3False, 0.0) };
        assert_eq!(s, OK);
        c
    };
    let step = |c: fmi3Instance, t: f64| {
        let (mut event, mut terminate, mut early, mut last) = (0u8, 0u8, 0u8, 0.0f64);
        // SAFETY: a live instance and valid out-pointers.
        unsafe {
            do_step(
                c,
                t,
                0.1,
                fmi3True,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        }
    };

    let other = new_instance("other");
    // SAFETY: live instances, one value each.
    unsafe {
        assert_eq!(set_f64(other, &VR_INCREMENT, 1, &2.0, 1), OK);
        assert_eq!(exit_init(other), OK);
    }
    let fmu = new_instance("panicking");
    // SAFETY: as above.
    unsafe {
        assert_eq!(set_i32(fmu, &VR_PANIC_AT_STEP, 1, &PANIC_STEP, 1), OK);
        assert_eq!(exit_init(fmu), OK);
    }
    let mut steps = Vec::new();
    for k in 0..PANIC_STEP {
        let s = step(fmu, k as f64 * 0.1);
        steps.push(s);
        if s != OK {
            break;
        }
    }
    let (mut value, mut state) = (0.0f64, std::ptr::null_mut());
    // SAFETY: the panicked instance is still allocated (not freed) and the pointers are valid.
    let later: Vec<(&'static str, Status)> = unsafe {
        vec![
            ("fmi3DoStep", step(fmu, 0.3)),
            ("fmi3GetFloat64", get_f64(fmu, &VR_COUNT, 1, &mut value, 1)),
            ("fmi3SetFloat64", set_f64(fmu, &VR_INCREMENT, 1, &1.0, 1)),
            ("fmi3GetFMUState", get_state(fmu, &mut state)),
            ("fmi3Terminate", terminate(fmu)),
            ("fmi3Reset", reset(fmu)),
        ]
    };
    let panicked_log: Vec<LogEntry> = log.lock().unwrap().drain(..).collect();
    // SAFETY: the instance is freed once; nothing uses it afterwards.
    unsafe { free(fmu) };

    for k in 0..5 {
        assert_eq!(
            step(other, k as f64 * 0.1),
            OK,
            "{:#?}",
            log.lock().unwrap()
        );
    }
    let (mut count, mut n) = (0.0f64, 0i32);
    // SAFETY: a live instance, one value each; then freed once.
    unsafe {
        assert_eq!(get_f64(other, &VR_COUNT, 1, &mut count, 1), OK);
        assert_eq!(get_i32(other, &VR_STEPS, 1, &mut n, 1), OK);
        free(other);
    }
    Outcome {
        steps,
        log: panicked_log,
        later,
        other: (count, n),
    }
}

#[test]
fn fmi3_a_panic_in_do_step_is_contained() {
    assert_contained("FMI 3.0", &fmi3_outcome());
}

/// Without a panic the counter is an ordinary FMU: it counts, and its state round-trips
/// (the layer gives a model with no FFI of its own the whole API).
#[test]
fn fmi2_the_counter_counts_and_its_state_round_trips() {
    let fmu = Fmu::with(&Options::of(&COUNTER, "counter"));
    fmu.init(0.0, None);
    assert_eq!(fmu.set_real(VR_INCREMENT, 0.5), OK);
    for k in 0..4 {
        assert_eq!(fmu.do_step(k as f64 * 0.1, 0.1), OK, "{}", fmu.log.dump());
    }
    let bytes = fmu.state_bytes();
    assert_eq!(fmu.do_step(0.4, 0.1), OK);
    assert_eq!(
        (fmu.real(VR_COUNT), fmu.get_integer(VR_STEPS)),
        (2.5, (OK, 5))
    );

    let fresh = Fmu::with(&Options::of(&COUNTER, "fresh"));
    fresh.init(0.0, None);
    fresh.restore_bytes(&bytes);
    assert_eq!(fresh.set_real(VR_INCREMENT, 0.5), OK);
    assert_eq!(fresh.do_step(0.4, 0.1), OK, "{}", fresh.log.dump());
    assert_eq!(
        (fresh.real(VR_COUNT), fresh.get_integer(VR_STEPS)),
        (2.5, (OK, 5))
    );
}
