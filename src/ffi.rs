//! The C boundary: every exported `fmi2*` function of an FMI 2.0 Co-Simulation FMU.
//!
//! All of the crate's `unsafe` is here. Each entry point turns raw pointers into checked
//! Rust values (NULL and length checks first), calls the safe [`crate::fmi::Instance`], and
//! catches any panic so that none ever unwinds into the importer: a caught panic is logged,
//! marks the instance Fatal and returns `fmi2Fatal`.
//!
//! The type names mirror `fmi2TypesPlatform.h`/`fmi2FunctionTypes.h` so that cbindgen's header
//! can be compiled against the standard's headers (see `tests/c_abi.rs`).
#![allow(non_camel_case_types, non_snake_case)]
#![deny(unsafe_op_in_unsafe_fn)]
#![deny(clippy::undocumented_unsafe_blocks)]

use crate::binding::Adapter;
use crate::fmi::log::{LogSink, Logger};
use crate::fmi::variables::{GUID, MODEL_IDENTIFIER};
use crate::fmi::{resources, Instance, Snapshot, Status};
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = c_char;
/// Enums arrive as plain ints: an out-of-range value from C must not be a Rust enum (UB).
pub type fmi2Status = c_int;
pub type fmi2Type = c_int;
pub type fmi2StatusKind = c_int;

pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
>;
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

#[repr(C)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocateMemory: fmi2CallbackAllocateMemory,
    pub freeMemory: fmi2CallbackFreeMemory,
    pub stepFinished: fmi2StepFinished,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

const FMI2_TRUE: fmi2Boolean = 1;
const FMI2_CO_SIMULATION: fmi2Type = 1;
const OK: fmi2Status = Status::Ok as fmi2Status;
const ERROR: fmi2Status = Status::Error as fmi2Status;
const FATAL: fmi2Status = Status::Fatal as fmi2Status;

/// What an `fmi2Component` points to. `repr(C)` puts the tag first, so checking a foreign
/// pointer reads only its first 8 bytes (Rust's layout may move the tag anywhere).
#[repr(C)]
struct Component {
    /// Guards against a pointer that is not (or no longer) one of ours.
    tag: u64,
    instance: Instance<Adapter>,
}

/// What an `fmi2FMUstate` points to (`repr(C)`: tag first, as for [`Component`]).
#[repr(C)]
struct BoxedState {
    tag: u64,
    snapshot: Snapshot<Adapter>,
}

const COMPONENT_TAG: u64 = 0x4854_434f_4d50_4f4e; // "HTCOMPON"
const STATE_TAG: u64 = 0x4854_5354_4154_4521; // "HTSTATE!"

/// The importer's logger and environment, copied out of the callbacks struct (which is only
/// valid during `fmi2Instantiate`).
struct CLogger {
    logger: unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
}

// SAFETY: the environment pointer is opaque to us and only handed back to the importer's own
// logger; FMI lets an instance be used from any thread (one at a time), so moving it is fine.
unsafe impl Send for CLogger {}

impl CLogger {
    fn send(&self, status: Status, category: &str, text: &str) {
        let category = CString::new(category).unwrap_or_default();
        let text = CString::new(text.replace('\0', "\\0")).unwrap_or_default();
        // SAFETY: `logger` is the importer's callback with the standard's signature; every
        // pointer passed is a valid NUL-terminated string that outlives the call, and the
        // message is passed as data behind a "%s" format, so '%' in it is never interpreted.
        unsafe {
            (self.logger)(
                self.environment,
                self.instance_name.as_ptr(),
                status as fmi2Status,
                category.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            )
        }
    }
}

fn sink_of(logger: Option<CLogger>) -> Option<LogSink> {
    logger.map(|l| -> LogSink {
        Box::new(move |status, category, text| l.send(status, category, text))
    })
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

/// Runs `f` on the instance behind `c`, catching panics.
///
/// # Safety
/// `c` must be NULL or a pointer returned by `fmi2Instantiate` and not yet freed, and must
/// not be in use by another thread (the FMI standard's contract with the importer).
unsafe fn with_instance(
    c: fmi2Component,
    function: &str,
    f: impl FnOnce(&mut Instance<Adapter>) -> fmi2Status,
) -> fmi2Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: per this function's contract `c` is a live `Component` we allocated, used by
    // this thread alone; the tag check below catches most foreign or freed pointers.
    let comp = unsafe { &mut *(c as *mut Component) };
    if comp.tag != COMPONENT_TAG {
        return ERROR;
    }
    match catch_unwind(AssertUnwindSafe(|| f(&mut comp.instance))) {
        Ok(status) => status,
        Err(payload) => {
            comp.instance.set_fatal();
            let text = panic_text(payload.as_ref());
            let _ = catch_unwind(AssertUnwindSafe(|| {
                comp.instance.logger.status(
                    Status::Fatal,
                    format_args!("{function}: internal error, the instance is unusable: {text}"),
                )
            }));
            FATAL
        }
    }
}

/// A C array as a slice; `None` if it is NULL while `n > 0` or too long to address.
///
/// # Safety
/// If non-NULL, `ptr` must point to `n` readable, initialized elements valid for `'a`.
unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    if ptr.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return None;
    }
    // SAFETY: non-NULL, length bounded, and the caller guarantees n valid elements.
    Some(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// A mutable C array as a slice; same rules as [`slice`], for writing.
///
/// # Safety
/// If non-NULL, `ptr` must point to `n` writable elements valid for `'a`, aliased by nothing else.
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        return Some(&mut []);
    }
    if ptr.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return None;
    }
    // SAFETY: non-NULL, length bounded, and the caller guarantees n writable elements.
    Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// A C string, `None` if NULL or not UTF-8.
///
/// # Safety
/// If non-NULL, `s` must be a NUL-terminated string valid for `'a`.
unsafe fn c_str<'a>(s: fmi2String) -> Option<&'a str> {
    if s.is_null() {
        return None;
    }
    // SAFETY: non-NULL and NUL-terminated by the caller's guarantee.
    unsafe { CStr::from_ptr(s) }.to_str().ok()
}

// ------------------------------------------------------------------ common functions

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `categories` holds `nCategories` C strings.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
    let body = |inst: &mut Instance<Adapter>| {
        // SAFETY: the importer passes nCategories valid string pointers.
        let Some(raw) = (unsafe { slice(categories, nCategories) }) else {
            return inst.bad_argument(F, "categories is NULL but nCategories > 0") as fmi2Status;
        };
        let mut names = Vec::with_capacity(raw.len());
        for (i, &p) in raw.iter().enumerate() {
            // SAFETY: each element is a NUL-terminated string or NULL (checked).
            match unsafe { c_str(p) } {
                Some(s) => names.push(s),
                None => {
                    return inst.bad_argument(F, &format!("categories[{i}] is NULL or not UTF-8"))
                        as fmi2Status
                }
            }
        }
        inst.set_debug_logging(loggingOn != 0, &names) as fmi2Status
    };
    // SAFETY: `c` per the FMI contract; the closure only reads the importer's arrays.
    unsafe { with_instance(c, F, body) }
}

/// # Safety
/// FMI contract: the strings are NUL-terminated or NULL; `functions` points to a valid
/// callbacks struct for the duration of the call (we copy what we need).
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-NULL and valid during this call per the FMI contract; we copy the fields.
    let callbacks = unsafe { &*functions };
    let (logger, environment) = (callbacks.logger, callbacks.componentEnvironment);
    // SAFETY: NUL-terminated or NULL per the FMI contract.
    let name = unsafe { c_str(instanceName) }.unwrap_or("").to_string();
    let make_logger = || {
        logger.map(|logger| CLogger {
            logger,
            environment,
            instance_name: CString::new(name.clone()).unwrap_or_default(),
        })
    };
    let refuse = |text: String| -> fmi2Component {
        if let Some(l) = make_logger() {
            l.send(
                Status::Error,
                "logStatusError",
                &format!("fmi2Instantiate: {text}"),
            );
        }
        std::ptr::null_mut()
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        if name.is_empty() {
            return refuse("instanceName is NULL, empty or not UTF-8".into());
        }
        if fmuType != FMI2_CO_SIMULATION {
            return refuse(format!(
                "fmuType = {fmuType}: {MODEL_IDENTIFIER} is a Co-Simulation FMU (fmi2CoSimulation = 1) and provides no Model Exchange interface"
            ));
        }
        // SAFETY: NUL-terminated or NULL per the FMI contract.
        let guid = unsafe { c_str(fmuGUID) };
        if guid != Some(GUID) {
            return refuse(format!(
                "fmuGUID {:?} does not match this binary's GUID {GUID:?} (modelDescription.xml and binary differ)",
                guid.unwrap_or("(NULL)")
            ));
        }
        // SAFETY: NUL-terminated or NULL per the FMI contract.
        let location = unsafe { c_str(fmuResourceLocation) }.unwrap_or("");
        let dir = match resources::resource_dir(location) {
            Ok(d) => d,
            Err(e) => return refuse(e.to_string()),
        };
        let slave = match Adapter::instantiate(&dir) {
            Ok(s) => s,
            Err(e) => return refuse(e.to_string()),
        };
        let log = Logger::new(sink_of(make_logger()), loggingOn == FMI2_TRUE);
        let instance = Instance::new(name.clone(), slave, log, loggingOn == FMI2_TRUE);
        Box::into_raw(Box::new(Component {
            tag: COMPONENT_TAG,
            instance,
        })) as fmi2Component
    }));
    result.unwrap_or_else(|payload| {
        refuse(format!("internal error: {}", panic_text(payload.as_ref())))
    })
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: `c` is a live Component we allocated (FMI contract); checked by tag first.
    let comp = unsafe { &mut *(c as *mut Component) };
    if comp.tag != COMPONENT_TAG {
        return;
    }
    comp.tag = 0;
    // SAFETY: allocated by Box::into_raw in fmi2Instantiate, freed exactly once here.
    let boxed = unsafe { Box::from_raw(c as *mut Component) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    let body = |inst: &mut Instance<Adapter>| {
        inst.trace(format_args!(
            "fmi2SetupExperiment(toleranceDefined={toleranceDefined}, tolerance={tolerance}, startTime={startTime}, stopTimeDefined={stopTimeDefined}, stopTime={stopTime})"
        ));
        inst.setup_experiment(
            (toleranceDefined != 0).then_some(tolerance),
            startTime,
            (stopTimeDefined != 0).then_some(stopTime),
        ) as fmi2Status
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, "fmi2SetupExperiment", body) }
}

/// Shared body of the argument-less calls.
///
/// # Safety
/// As [`with_instance`].
unsafe fn simple_call(
    c: fmi2Component,
    function: &'static str,
    call: fn(&mut Instance<Adapter>) -> Status,
) -> fmi2Status {
    let body = |inst: &mut Instance<Adapter>| {
        inst.trace(format_args!("{function}()"));
        call(inst) as fmi2Status
    };
    // SAFETY: forwarded contract of `c`.
    unsafe { with_instance(c, function, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` per the FMI contract.
    unsafe {
        simple_call(
            c,
            "fmi2EnterInitializationMode",
            Instance::enter_initialization_mode,
        )
    }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` per the FMI contract.
    unsafe {
        simple_call(
            c,
            "fmi2ExitInitializationMode",
            Instance::exit_initialization_mode,
        )
    }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` per the FMI contract.
    unsafe { simple_call(c, "fmi2Terminate", Instance::terminate) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` per the FMI contract.
    unsafe { simple_call(c, "fmi2Reset", Instance::reset) }
}

/// Always `fmi2Error`: this FMU is synchronous, a step is never in progress.
///
/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` per the FMI contract.
    unsafe { simple_call(c, "fmi2CancelStep", Instance::cancel_step) }
}

/// Shared body of the getters and setters: checks the arrays, then calls `f` on them.
///
/// # Safety
/// As [`with_instance`]; `vr` and `value` must be NULL or hold `nvr` elements.
unsafe fn with_arrays<V>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut V,
    f: impl FnOnce(&mut Instance<Adapter>, &[u32], &mut [V]) -> Status,
) -> fmi2Status {
    let body = |inst: &mut Instance<Adapter>| {
        // SAFETY: the importer passes arrays of nvr elements (NULL checked).
        let (Some(vrs), Some(vals)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(value, nvr) })
        else {
            return inst.bad_argument(function, &format!("vr or value is NULL with nvr = {nvr}"))
                as fmi2Status;
        };
        f(inst, vrs, vals) as fmi2Status
    };
    // SAFETY: forwarded contract of `c`.
    unsafe { with_instance(c, function, body) }
}

/// As [`with_arrays`], for the setters' read-only value arrays.
///
/// # Safety
/// As [`with_instance`]; `vr` and `value` must be NULL or hold `nvr` elements.
unsafe fn with_input_arrays<V>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const V,
    f: impl FnOnce(&mut Instance<Adapter>, &[u32], &[V]) -> Status,
) -> fmi2Status {
    let body = |inst: &mut Instance<Adapter>| {
        // SAFETY: the importer passes arrays of nvr elements (NULL checked).
        let (Some(vrs), Some(vals)) = (unsafe { slice(vr, nvr) }, unsafe { slice(value, nvr) })
        else {
            return inst.bad_argument(function, &format!("vr or value is NULL with nvr = {nvr}"))
                as fmi2Status;
        };
        f(inst, vrs, vals) as fmi2Status
    };
    // SAFETY: forwarded contract of `c`.
    unsafe { with_instance(c, function, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe {
        with_arrays(c, "fmi2GetReal", vr, nvr, value, |i, v, out| {
            i.get_real(v, out)
        })
    }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe {
        with_arrays(c, "fmi2GetInteger", vr, nvr, value, |i, v, out| {
            i.get_integer(v, out)
        })
    }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe {
        with_arrays(c, "fmi2GetBoolean", vr, nvr, value, |i, v, out| {
            let mut tmp = vec![false; v.len()];
            let status = i.get_boolean(v, &mut tmp);
            if status <= Status::Warning {
                for (o, b) in out.iter_mut().zip(tmp) {
                    *o = fmi2Boolean::from(b);
                }
            }
            status
        })
    }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe { with_input_arrays(c, "fmi2SetReal", vr, nvr, value, |i, v, x| i.set_real(v, x)) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe {
        with_input_arrays(c, "fmi2SetInteger", vr, nvr, value, |i, v, x| {
            i.set_integer(v, x)
        })
    }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded FMI contract.
    unsafe {
        with_input_arrays(c, "fmi2SetBoolean", vr, nvr, value, |i, v, x| {
            let b: Vec<bool> = x.iter().map(|&x| x != 0).collect();
            i.set_boolean(v, &b)
        })
    }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2GetString";
    let body = |inst: &mut Instance<Adapter>| {
        // SAFETY: the importer passes arrays of nvr elements (NULL checked).
        let (Some(vrs), Some(_)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(value, nvr) })
        else {
            return inst.bad_argument(F, &format!("vr or value is NULL with nvr = {nvr}"))
                as fmi2Status;
        };
        inst.string_access(F, vrs, false) as fmi2Status
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, F, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetString";
    let body = |inst: &mut Instance<Adapter>| {
        // SAFETY: the importer passes arrays of nvr elements (NULL checked).
        let (Some(vrs), Some(_)) = (unsafe { slice(vr, nvr) }, unsafe { slice(value, nvr) }) else {
            return inst.bad_argument(F, &format!("vr or value is NULL with nvr = {nvr}"))
                as fmi2Status;
        };
        inst.string_access(F, vrs, true) as fmi2Status
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, F, body) }
}

// ------------------------------------------------------------------ FMU state

/// The snapshot behind an `fmi2FMUstate`, if it is one of ours.
///
/// # Safety
/// `state` must be NULL or a pointer returned by this FMU's GetFMUstate/DeSerializeFMUstate
/// and not yet freed.
unsafe fn boxed_state<'a>(state: fmi2FMUstate) -> Option<&'a mut BoxedState> {
    if state.is_null() {
        return None;
    }
    // SAFETY: per the contract a live BoxedState; the tag check catches freed/foreign pointers.
    let b = unsafe { &mut *(state as *mut BoxedState) };
    (b.tag == STATE_TAG).then_some(b)
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `FMUstate` points to a state slot (NULL or ours).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    let body = |inst: &mut Instance<Adapter>| {
        if FMUstate.is_null() {
            return inst.bad_argument(F, "FMUstate is NULL") as fmi2Status;
        }
        // SAFETY: non-NULL pointer to the importer's state slot.
        let slot = unsafe { &mut *FMUstate };
        if slot.is_null() {
            match inst.get_fmu_state() {
                Ok(snapshot) => {
                    *slot = Box::into_raw(Box::new(BoxedState {
                        tag: STATE_TAG,
                        snapshot,
                    })) as fmi2FMUstate;
                    OK
                }
                Err(s) => s as fmi2Status,
            }
        } else {
            // SAFETY: a non-NULL slot holds a state we returned earlier (FMI contract).
            match unsafe { boxed_state(*slot) } {
                Some(b) => inst.get_fmu_state_into(&mut b.snapshot) as fmi2Status,
                None => inst.bad_argument(F, "*FMUstate is not a state of this FMU") as fmi2Status,
            }
        }
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, F, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `FMUstate` from this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    let body = |inst: &mut Instance<Adapter>| {
        // SAFETY: a state we returned earlier, or NULL (checked).
        match unsafe { boxed_state(FMUstate) } {
            Some(b) => inst.set_fmu_state(&b.snapshot) as fmi2Status,
            None => {
                inst.bad_argument(F, "FMUstate is NULL or not a state of this FMU") as fmi2Status
            }
        }
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, F, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `FMUstate` points to a slot holding NULL or ours.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    let body = |inst: &mut Instance<Adapter>| {
        if FMUstate.is_null() {
            return inst.bad_argument(F, "FMUstate is NULL") as fmi2Status;
        }
        // SAFETY: non-NULL pointer to the importer's state slot.
        let slot = unsafe { &mut *FMUstate };
        if slot.is_null() {
            return OK;
        }
        // SAFETY: a state we returned earlier (FMI contract), tag-checked.
        match unsafe { boxed_state(*slot) } {
            Some(b) => {
                b.tag = 0;
                // SAFETY: allocated by Box::into_raw in this module, freed once here.
                drop(unsafe { Box::from_raw(*slot as *mut BoxedState) });
                *slot = std::ptr::null_mut();
                OK
            }
            None => inst.bad_argument(F, "*FMUstate is not a state of this FMU") as fmi2Status,
        }
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, F, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `FMUstate` from this FMU; `size` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    let body = |inst: &mut Instance<Adapter>| {
        // SAFETY: a state we returned earlier, or NULL (checked).
        let Some(b) = (unsafe { boxed_state(FMUstate) }) else {
            return inst.bad_argument(F, "FMUstate is NULL or not a state of this FMU")
                as fmi2Status;
        };
        if size.is_null() {
            return inst.bad_argument(F, "size is NULL") as fmi2Status;
        }
        match inst.serialize_fmu_state(F, &b.snapshot) {
            Ok(bytes) => {
                // SAFETY: non-NULL pointer to the importer's size_t.
                unsafe { *size = bytes.len() };
                OK
            }
            Err(s) => s as fmi2Status,
        }
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, F, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `FMUstate` from this FMU; `serializedState`
/// holds `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    let body = |inst: &mut Instance<Adapter>| {
        // SAFETY: a state we returned earlier, or NULL (checked).
        let Some(b) = (unsafe { boxed_state(FMUstate) }) else {
            return inst.bad_argument(F, "FMUstate is NULL or not a state of this FMU")
                as fmi2Status;
        };
        let bytes = match inst.serialize_fmu_state(F, &b.snapshot) {
            Ok(bytes) => bytes,
            Err(s) => return s as fmi2Status,
        };
        if size < bytes.len() {
            return inst.bad_argument(F, &format!("size = {size} is smaller than the serialized state ({} bytes, see fmi2SerializedFMUstateSize)", bytes.len())) as fmi2Status;
        }
        // SAFETY: the importer provides `size` writable bytes (NULL checked).
        let Some(out) = (unsafe { slice_mut(serializedState as *mut u8, bytes.len()) }) else {
            return inst.bad_argument(F, "serializedState is NULL") as fmi2Status;
        };
        out.copy_from_slice(&bytes);
        OK
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, F, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `serializedState` holds `size` readable bytes;
/// `FMUstate` points to a slot holding NULL or a state of this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    let body = |inst: &mut Instance<Adapter>| {
        // SAFETY: the importer provides `size` readable bytes (NULL checked).
        let Some(bytes) = (unsafe { slice(serializedState as *const u8, size) }) else {
            return inst.bad_argument(F, "serializedState is NULL") as fmi2Status;
        };
        if FMUstate.is_null() {
            return inst.bad_argument(F, "FMUstate is NULL") as fmi2Status;
        }
        let snapshot = match inst.deserialize_fmu_state(bytes) {
            Ok(s) => s,
            Err(s) => return s as fmi2Status,
        };
        // SAFETY: non-NULL pointer to the importer's state slot.
        let slot = unsafe { &mut *FMUstate };
        if slot.is_null() {
            *slot = Box::into_raw(Box::new(BoxedState {
                tag: STATE_TAG,
                snapshot,
            })) as fmi2FMUstate;
            return OK;
        }
        // SAFETY: a non-NULL slot holds a state we returned earlier (FMI contract).
        match unsafe { boxed_state(*slot) } {
            Some(b) => {
                b.snapshot = snapshot;
                OK
            }
            None => inst.bad_argument(F, "*FMUstate is not a state of this FMU") as fmi2Status,
        }
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, F, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    let body = |inst: &mut Instance<Adapter>| {
        inst.unsupported(F, "providesDirectionalDerivative is false") as fmi2Status
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, F, body) }
}

// ------------------------------------------------------------------ co-simulation

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetRealInputDerivatives";
    let body = |inst: &mut Instance<Adapter>| {
        inst.unsupported(
            F,
            "canInterpolateInputs is false: inputs are held over each step",
        ) as fmi2Status
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, F, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetRealOutputDerivatives";
    let body = |inst: &mut Instance<Adapter>| {
        inst.unsupported(F, "maxOutputDerivativeOrder is 0") as fmi2Status
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, F, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    let body = |inst: &mut Instance<Adapter>| {
        inst.trace(format_args!(
            "fmi2DoStep(currentCommunicationPoint={currentCommunicationPoint}, communicationStepSize={communicationStepSize}, noSetFMUStatePriorToCurrentPoint={noSetFMUStatePriorToCurrentPoint})"
        ));
        inst.do_step(currentCommunicationPoint, communicationStepSize) as fmi2Status
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, "fmi2DoStep", body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    const F: &str = "fmi2GetStatus";
    let body = |inst: &mut Instance<Adapter>| {
        if value.is_null() {
            return inst.bad_argument(F, "value is NULL") as fmi2Status;
        }
        inst.unprovided_status(F, s) as fmi2Status
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, F, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetRealStatus";
    let body = |inst: &mut Instance<Adapter>| {
        if value.is_null() {
            return inst.bad_argument(F, "value is NULL") as fmi2Status;
        }
        match inst.get_real_status(s) {
            Ok(t) => {
                // SAFETY: non-NULL pointer to the importer's fmi2Real.
                unsafe { *value = t };
                OK
            }
            Err(st) => st as fmi2Status,
        }
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, F, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    const F: &str = "fmi2GetIntegerStatus";
    let body = |inst: &mut Instance<Adapter>| {
        if value.is_null() {
            return inst.bad_argument(F, "value is NULL") as fmi2Status;
        }
        inst.unprovided_status(F, s) as fmi2Status
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, F, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2GetBooleanStatus";
    let body = |inst: &mut Instance<Adapter>| {
        if value.is_null() {
            return inst.bad_argument(F, "value is NULL") as fmi2Status;
        }
        match inst.get_boolean_status(s) {
            Ok(b) => {
                // SAFETY: non-NULL pointer to the importer's fmi2Boolean.
                unsafe { *value = b as fmi2Boolean };
                OK
            }
            Err(st) => st as fmi2Status,
        }
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, F, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2GetStringStatus";
    let body = |inst: &mut Instance<Adapter>| {
        if value.is_null() {
            return inst.bad_argument(F, "value is NULL") as fmi2Status;
        }
        inst.unprovided_status(F, s) as fmi2Status
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance(c, F, body) }
}
