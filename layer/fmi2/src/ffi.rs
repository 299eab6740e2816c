//! The C boundary of the FMI 2.0 front-end: every `unsafe` of it is in this module.
//!
//! Each function here is the body of one exported `fmi2*` function, generic over the model;
//! [`export_fmi2!`](crate::export_fmi2) stamps out the `#[no_mangle]` wrappers for one
//! model type. Every entry point turns raw pointers into checked Rust values (NULL and
//! length checks first), calls the safe [`fmu_core::Instance`], and catches any panic so that
//! none unwinds into the importer: a caught panic is logged, marks the instance Fatal and
//! returns `fmi2Fatal`.
//!
//! An `fmi2Component` holds a Co-Simulation or a Model Exchange instance ([`AnyInstance`]);
//! the functions common to both interfaces are written once for either (`on_instance!`),
//! and each interface's table refuses the other's functions.
//!
//! `fmi2Component` and `fmi2FMUstate` point to tagged boxes (the tag is derived from the
//! model's instantiation token), so a freed or foreign pointer — another model's included —
//! is refused rather than dereferenced as ours.
#![deny(unsafe_op_in_unsafe_fn)]
#![deny(clippy::undocumented_unsafe_blocks)]

use crate::abi::*;
use crate::call::{Call, Fmi2State};
use crate::cs::CsState;
use crate::me::MeState;
use fmu_core::log::{List, LogSink, Logger};
use fmu_core::{resources, Instance, Model, Status, VarType};
use std::ffi::{c_char, c_int, CStr, CString};
use std::fmt;
use std::panic::{catch_unwind, AssertUnwindSafe};

type CsInst<M> = Instance<M, CsState>;
type MeInst<M> = Instance<M, MeState>;

const ERROR: fmi2Status = Status::Error as fmi2Status;
const FATAL: fmi2Status = Status::Fatal as fmi2Status;

const COMPONENT_TAG: u64 = 0x4649_4d32_434f_4d50; // "FIM2COMP"

/// The instance of an `fmi2Component`: the interface `fmi2Instantiate`'s fmuType chose.
pub enum AnyInstance<M: Model> {
    Cs(CsInst<M>),
    Me(MeInst<M>),
}

/// Binds `$inst` to the instance in `$any` (an `AnyInstance`), whichever interface it is,
/// and evaluates `$body`: written once, compiled for each (the `Instance` operations are
/// generic over the state machine, and each table refuses the other interface's calls).
macro_rules! on_instance {
    ($any:expr, |$inst:ident| $body:expr) => {
        match $any {
            AnyInstance::Cs($inst) => $body,
            AnyInstance::Me($inst) => $body,
        }
    };
}

/// What an `fmi2Component` points to. `repr(C)` puts the tag first, so checking a foreign
/// pointer reads only its first 8 bytes.
#[repr(C)]
pub struct Component<M: Model> {
    tag: u64,
    inst: AnyInstance<M>,
    /// The strings the last `fmi2GetString` returned (valid until the next call).
    strings: Vec<CString>,
}

fn component_tag<M: Model>() -> u64 {
    M::description().tag ^ COMPONENT_TAG
}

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
        // '#' introduces a variable reference (#r12#) on the importer's side.
        let text = CString::new(text.replace('\0', "\\0").replace('#', "##")).unwrap_or_default();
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

/// The text of a caught panic's payload (also used by the FMI 3.0 front-end).
pub fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

/// Runs `f` on the component behind `c`, catching panics.
///
/// # Safety
/// `c` must be NULL or a pointer returned by `fmi2Instantiate` of this library and not yet
/// freed, and must not be in use by another thread (the standard's contract).
unsafe fn with_component<M: Model>(
    c: fmi2Component,
    function: &str,
    f: impl FnOnce(&mut Component<M>) -> Status,
) -> fmi2Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: by the contract `c` points to at least the 8-byte tag of a box we allocated
    // (or a foreign object the tag check refuses before anything else is read).
    if unsafe { *(c as *const u64) } != component_tag::<M>() {
        return ERROR;
    }
    // SAFETY: the tag says this is a live `Component<M>` of ours, used by this thread alone.
    let comp = unsafe { &mut *(c as *mut Component<M>) };
    match catch_unwind(AssertUnwindSafe(|| f(comp))) {
        Ok(status) => status as fmi2Status,
        Err(payload) => {
            let text = panic_text(payload.as_ref());
            let _ = catch_unwind(AssertUnwindSafe(|| {
                on_instance!(&mut comp.inst, |inst| inst.fatal(function, &text))
            }));
            FATAL
        }
    }
}

/// [`with_component`] for the functions that only need the instance.
///
/// # Safety
/// As [`with_component`].
unsafe fn with_instance<M: Model>(
    c: fmi2Component,
    call: Call,
    f: impl FnOnce(&mut AnyInstance<M>) -> Status,
) -> fmi2Status {
    // SAFETY: forwarded contract of `c`.
    unsafe { with_component::<M>(c, call.name(), |comp| f(&mut comp.inst)) }
}

/// [`with_instance`] for a Model Exchange function: `f` on a Model Exchange instance; a
/// Co-Simulation instance refuses the call.
///
/// # Safety
/// As [`with_component`].
unsafe fn with_me<M: Model>(
    c: fmi2Component,
    call: Call,
    f: impl FnOnce(&mut MeInst<M>) -> Status,
) -> fmi2Status {
    let body = |any: &mut AnyInstance<M>| match any {
        AnyInstance::Me(inst) => f(inst),
        AnyInstance::Cs(inst) => other_interface(inst, call),
    };
    // SAFETY: forwarded contract of `c`.
    unsafe { with_instance::<M>(c, call, body) }
}

/// [`with_instance`] for a Co-Simulation function: `f` on a Co-Simulation instance; a
/// Model Exchange instance refuses the call.
///
/// # Safety
/// As [`with_component`].
unsafe fn with_cs<M: Model>(
    c: fmi2Component,
    call: Call,
    f: impl FnOnce(&mut CsInst<M>) -> Status,
) -> fmi2Status {
    let body = |any: &mut AnyInstance<M>| match any {
        AnyInstance::Cs(inst) => f(inst),
        AnyInstance::Me(inst) => other_interface(inst, call),
    };
    // SAFETY: forwarded contract of `c`.
    unsafe { with_instance::<M>(c, call, body) }
}

/// A function of the other interface: traced, then refused by the instance's table (which
/// has no row for it: "not a function of the fmi2-… interface").
fn other_interface<M: Model, S: Fmi2State>(inst: &mut Instance<M, S>, call: Call) -> Status {
    inst.trace(format_args!("{}(…)", call.name()));
    match inst.begin(call) {
        Err(s) => s,
        // Only if a table gave a row to the other interface's function.
        Ok(()) => inst.fail(format_args!(
            "{}: no implementation for the {} interface",
            call.name(),
            S::INTERFACE
        )),
    }
}

/// A C array as a slice; `None` if it is NULL while `n > 0` or too long to address. (The
/// FMI 3.0 front-end uses these helpers too: a C array's ABI does not depend on the
/// FMI version.)
///
/// # Safety
/// If non-NULL, `ptr` must point to `n` readable, initialized elements valid for `'a`.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    if ptr.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return None;
    }
    // SAFETY: non-NULL, length bounded, and the caller guarantees n valid elements.
    Some(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// A mutable C array as a slice; same rules as [`slice()`], for writing.
///
/// # Safety
/// If non-NULL, `ptr` must point to `n` writable elements valid for `'a`, aliased by nothing else.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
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
pub unsafe fn c_str<'a>(s: fmi2String) -> Option<&'a str> {
    if s.is_null() {
        return None;
    }
    // SAFETY: non-NULL and NUL-terminated by the caller's guarantee.
    unsafe { CStr::from_ptr(s) }.to_str().ok()
}

/// The category names of a SetDebugLogging call (FMI 2.0 and 3.0 pass them alike), or what
/// is wrong with them.
///
/// # Safety
/// As [`slice()`] for `categories` (`n` elements), and each element NULL or a NUL-terminated
/// string valid for `'a`.
pub unsafe fn category_names<'a>(
    categories: *const *const c_char,
    n: usize,
) -> Result<Vec<&'a str>, String> {
    // SAFETY: forwarded contract.
    let Some(raw) = (unsafe { slice(categories, n) }) else {
        return Err("categories is NULL but nCategories > 0".into());
    };
    raw.iter()
        .enumerate()
        .map(|(i, &p)| {
            // SAFETY: each element is a NUL-terminated string or NULL (checked).
            unsafe { c_str(p) }.ok_or_else(|| format!("categories[{i}] is NULL or not UTF-8"))
        })
        .collect()
}

/// The value-reference and value arrays of a Get/Set call, or the error for a NULL one.
///
/// # Safety
/// As [`slice()`] for `vr` and `value` (each `nvr` elements).
unsafe fn arrays<'a, T>(
    inst: &mut Instance<impl Model, impl Fmi2State>,
    call: Call,
    vr: *const fmi2ValueReference,
    value: *const T,
    nvr: usize,
) -> Result<(&'a [u32], &'a [T]), Status> {
    // SAFETY: forwarded contract (NULL checked inside).
    match unsafe { (slice(vr, nvr), slice(value, nvr)) } {
        (Some(v), Some(x)) => Ok((v, x)),
        _ => Err(inst.bad_argument(call, format_args!("vr or value is NULL with nvr = {nvr}"))),
    }
}

/// As [`arrays`], with a writable value array.
///
/// # Safety
/// As [`slice()`] for `vr`, [`slice_mut()`] for `value` (each `nvr` elements).
unsafe fn arrays_mut<'a, T>(
    inst: &mut Instance<impl Model, impl Fmi2State>,
    call: Call,
    vr: *const fmi2ValueReference,
    value: *mut T,
    nvr: usize,
) -> Result<(&'a [u32], &'a mut [T]), Status> {
    // SAFETY: forwarded contract (NULL checked inside).
    match unsafe { (slice(vr, nvr), slice_mut(value, nvr)) } {
        (Some(v), Some(x)) => Ok((v, x)),
        _ => Err(inst.bad_argument(call, format_args!("vr or value is NULL with nvr = {nvr}"))),
    }
}

/// FMI 2.0 reads Enumerations with `fmi2GetInteger`.
const INTEGER: (&[VarType], &str) = (&[VarType::Integer, VarType::Enumeration], "Integer");

// ------------------------------------------------------------------ common functions

pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `categories` holds `n` C strings.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const C: Call = Call::SetDebugLogging;
    let body = |any: &mut AnyInstance<M>| {
        on_instance!(any, |inst| {
            inst.trace(format_args!(
                "fmi2SetDebugLogging(loggingOn={on}, nCategories={n})"
            ));
            // SAFETY: the importer passes n valid string pointers.
            match unsafe { category_names(categories, n) } {
                Ok(names) => inst.set_debug_logging(C, on != 0, &names),
                Err(why) => inst.bad_argument(C, format_args!("{why}")),
            }
        })
    };
    // SAFETY: `c` per the FMI contract; the closure only reads the importer's arrays.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: the strings are NUL-terminated or NULL; `functions` points to a valid
/// callbacks struct for the duration of the call (what is needed is copied).
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-NULL and valid during this call per the FMI contract; we copy the fields.
    let callbacks = unsafe { &*functions };
    let (logger, environment) = (callbacks.logger, callbacks.componentEnvironment);
    // SAFETY: NUL-terminated or NULL per the FMI contract.
    let name = unsafe { c_str(instance_name) }.unwrap_or("").to_string();
    let make_logger = || {
        logger.map(|logger| CLogger {
            logger,
            environment,
            instance_name: CString::new(name.clone()).unwrap_or_default(),
        })
    };
    let refuse = |text: fmt::Arguments<'_>| -> fmi2Component {
        if let Some(l) = make_logger() {
            l.send(
                Status::Error,
                fmu_core::log::Category::StatusError.name(),
                &format!("fmi2Instantiate: {text}"),
            );
        }
        std::ptr::null_mut()
    };
    let d = M::description();
    let id = d.model_identifier;
    let result = catch_unwind(AssertUnwindSafe(|| {
        if name.is_empty() {
            return refuse(format_args!("instanceName is NULL, empty or not UTF-8"));
        }
        let model_exchange = match fmu_type {
            t if t == fmi2CoSimulation => false,
            t if t == fmi2ModelExchange && d.model_exchange.is_some() => true,
            _ if d.model_exchange.is_none() => {
                return refuse(format_args!(
                    "fmuType = {fmu_type}: {id} is a Co-Simulation FMU (fmi2CoSimulation = 1) and provides no Model Exchange interface"
                ))
            }
            _ => {
                return refuse(format_args!(
                    "fmuType = {fmu_type} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"
                ))
            }
        };
        // SAFETY: NUL-terminated or NULL per the FMI contract.
        let given = unsafe { c_str(guid) };
        if given != Some(d.instantiation_token) {
            return refuse(format_args!(
                "fmuGUID {:?} does not match this binary's GUID {:?} (modelDescription.xml and binary differ)",
                given.unwrap_or("(NULL)"),
                d.instantiation_token
            ));
        }
        // SAFETY: NUL-terminated or NULL per the FMI contract.
        let location = unsafe { c_str(resource_location) }.unwrap_or("");
        let dir = match resources::from_uri(location) {
            Ok(d) => d,
            Err(e) => return refuse(format_args!("fmuResourceLocation {e}")),
        };
        let model = match M::instantiate(&dir) {
            Ok(m) => m,
            Err(e) => return refuse(format_args!("{e}")),
        };
        let sink = make_logger().map(|l| -> LogSink {
            Box::new(move |status, category, text| l.send(status, category, text))
        });
        let on = logging_on == fmi2True;
        let logger = Logger::new(sink, d.log_categories, on);
        let inst = if model_exchange {
            AnyInstance::Me(MeInst::<M>::new(name.clone(), model, dir, logger, on))
        } else {
            AnyInstance::Cs(CsInst::<M>::new(name.clone(), model, dir, logger, on))
        };
        on_instance!(&inst, |i| {
            i.trace(format_args!(
            "fmi2Instantiate(instanceName={name:?}, fmuType={fmu_type}, fmuGUID={:?}, fmuResourceLocation={location:?}, loggingOn={logging_on})",
            d.instantiation_token
        ))
        });
        Box::into_raw(Box::new(Component {
            tag: component_tag::<M>(),
            inst,
            strings: Vec::new(),
        })) as fmi2Component
    }));
    result.unwrap_or_else(|payload| {
        refuse(format_args!(
            "internal error: {}",
            panic_text(payload.as_ref())
        ))
    })
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`, not used afterwards.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: by the contract `c` points to at least the 8-byte tag of a box we allocated.
    if unsafe { *(c as *const u64) } != component_tag::<M>() {
        return;
    }
    // SAFETY: the tag says this is a live `Component<M>` we allocated with Box::into_raw;
    // the tag is cleared first so a second free of the same pointer is refused.
    let boxed = unsafe {
        (*(c as *mut Component<M>)).tag = 0;
        Box::from_raw(c as *mut Component<M>)
    };
    let _ = catch_unwind(AssertUnwindSafe(move || {
        on_instance!(&boxed.inst, |inst| inst
            .trace(format_args!("fmi2FreeInstance()")));
        drop(boxed)
    }));
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start: fmi2Real,
    stop_defined: fmi2Boolean,
    stop: fmi2Real,
) -> fmi2Status {
    const C: Call = Call::SetupExperiment;
    let body = |any: &mut AnyInstance<M>| {
        on_instance!(any, |inst| {
            inst.trace(format_args!(
            "fmi2SetupExperiment(toleranceDefined={tolerance_defined}, tolerance={tolerance}, startTime={start}, stopTimeDefined={stop_defined}, stopTime={stop})"
        ));
            if let Err(s) = inst.begin(C) {
                return s;
            }
            inst.set_experiment(C, start, (stop_defined != 0).then_some(stop))
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// The argument-less calls: trace, state check against the table, then `f`.
///
/// # Safety
/// As [`with_component`].
unsafe fn simple<M: Model>(
    c: fmi2Component,
    call: Call,
    f: impl FnOnce(&mut AnyInstance<M>) -> Status,
) -> fmi2Status {
    let body = |any: &mut AnyInstance<M>| {
        let begun = on_instance!(&mut *any, |inst| {
            inst.trace(format_args!("{}()", call.name()));
            inst.begin(call)
        });
        match begun {
            Ok(()) => f(any),
            Err(s) => s,
        }
    };
    // SAFETY: forwarded contract of `c`.
    unsafe { with_instance::<M>(c, call, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    let f = |any: &mut AnyInstance<M>| {
        match any {
            AnyInstance::Cs(inst) => inst.enter_initialization(CsState::InitializationMode),
            AnyInstance::Me(inst) => inst.enter_initialization(MeState::InitializationMode),
        }
        Status::Ok
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { simple::<M>(c, Call::EnterInitializationMode, f) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    const C: Call = Call::ExitInitializationMode;
    // Co-Simulation steps from here; Model Exchange begins with the event iteration at the
    // start time.
    let f = |any: &mut AnyInstance<M>| match any {
        AnyInstance::Cs(inst) => inst.exit_initialization(C, CsState::StepComplete),
        AnyInstance::Me(inst) => inst.exit_initialization_me(C, MeState::EventMode),
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { simple::<M>(c, C, f) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    let f = |any: &mut AnyInstance<M>| {
        match any {
            AnyInstance::Cs(inst) => inst.set_state(CsState::Terminated),
            AnyInstance::Me(inst) => inst.set_state(MeState::Terminated),
        }
        Status::Ok
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { simple::<M>(c, Call::Terminate, f) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    let f = |any: &mut AnyInstance<M>| {
        on_instance!(any, |inst| inst.reset());
        Status::Ok
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { simple::<M>(c, Call::Reset, f) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    let f = |inst: &mut CsInst<M>| {
        inst.trace(format_args!("fmi2CancelStep()"));
        if inst.state() == CsState::Fatal {
            return Status::Fatal;
        }
        let state = fmu_core::StateMachine::name(inst.state());
        inst.fail(format_args!(
            "fmi2CancelStep is only allowed while a step is in progress (stepInProgress); this FMU completes every fmi2DoStep synchronously (state is {state})"
        ))
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_cs::<M>(c, Call::CancelStep, f) }
}

// ------------------------------------------------------------------ getters and setters

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `vr` and `value` hold `nvr` elements.
pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    const C: Call = Call::GetReal;
    let body = |any: &mut AnyInstance<M>| {
        on_instance!(any, |inst| {
            // SAFETY: the importer passes arrays of nvr elements (NULL checked).
            let (vrs, out) = match unsafe { arrays_mut(inst, C, vr, value, nvr) } {
                Ok(a) => a,
                Err(s) => return s,
            };
            inst.trace(format_args!("fmi2GetReal(vr={})", List(vrs)));
            inst.get_real(C, vrs, out)
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `vr` and `value` hold `nvr` elements.
pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    const C: Call = Call::GetInteger;
    let body = |any: &mut AnyInstance<M>| {
        on_instance!(any, |inst| {
            // SAFETY: the importer passes arrays of nvr elements (NULL checked).
            let (vrs, out) = match unsafe { arrays_mut(inst, C, vr, value, nvr) } {
                Ok(a) => a,
                Err(s) => return s,
            };
            inst.trace(format_args!("fmi2GetInteger(vr={})", List(vrs)));
            inst.get_integer(C, INTEGER, vrs, |i, x| out[i] = x)
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `vr` and `value` hold `nvr` elements.
pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    const C: Call = Call::GetBoolean;
    let body = |any: &mut AnyInstance<M>| {
        on_instance!(any, |inst| {
            // SAFETY: the importer passes arrays of nvr elements (NULL checked).
            let (vrs, out) = match unsafe { arrays_mut(inst, C, vr, value, nvr) } {
                Ok(a) => a,
                Err(s) => return s,
            };
            inst.trace(format_args!("fmi2GetBoolean(vr={})", List(vrs)));
            inst.get_boolean(C, vrs, |i, x| out[i] = fmi2Boolean::from(x))
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `vr` and `value` hold `nvr` elements. The
/// strings written stay valid until the next call on this instance.
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    const C: Call = Call::GetString;
    let body = |comp: &mut Component<M>| {
        let strings = &mut comp.strings;
        on_instance!(&mut comp.inst, |inst| {
            // SAFETY: the importer passes arrays of nvr elements (NULL checked).
            let (vrs, out) = match unsafe { arrays_mut(inst, C, vr, value, nvr) } {
                Ok(a) => a,
                Err(s) => return s,
            };
            inst.trace(format_args!("fmi2GetString(vr={})", List(vrs)));
            strings.clear();
            let status = inst.get_string(C, vrs, |_, s| {
                strings.push(CString::new(s).unwrap_or_default());
            });
            for (slot, s) in out.iter_mut().zip(strings.iter()) {
                *slot = s.as_ptr();
            }
            status
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_component::<M>(c, "fmi2GetString", body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `vr` and `value` hold `nvr` elements.
pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    const C: Call = Call::SetReal;
    let body = |any: &mut AnyInstance<M>| {
        on_instance!(any, |inst| {
            // SAFETY: the importer passes arrays of nvr elements (NULL checked).
            let (vrs, values) = match unsafe { arrays(inst, C, vr, value, nvr) } {
                Ok(a) => a,
                Err(s) => return s,
            };
            inst.trace(format_args!(
                "fmi2SetReal(vr={}, value={})",
                List(vrs),
                List(values)
            ));
            inst.set_real(C, vrs, |i| values[i])
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `vr` and `value` hold `nvr` elements.
pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    const C: Call = Call::SetInteger;
    let body = |any: &mut AnyInstance<M>| {
        on_instance!(any, |inst| {
            // SAFETY: the importer passes arrays of nvr elements (NULL checked).
            let (vrs, values) = match unsafe { arrays(inst, C, vr, value, nvr) } {
                Ok(a) => a,
                Err(s) => return s,
            };
            inst.trace(format_args!(
                "fmi2SetInteger(vr={}, value={})",
                List(vrs),
                List(values)
            ));
            inst.set_integer(C, INTEGER, vrs, |i| i64::from(values[i]))
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `vr` and `value` hold `nvr` elements.
pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    const C: Call = Call::SetBoolean;
    let body = |any: &mut AnyInstance<M>| {
        on_instance!(any, |inst| {
            // SAFETY: the importer passes arrays of nvr elements (NULL checked).
            let (vrs, values) = match unsafe { arrays(inst, C, vr, value, nvr) } {
                Ok(a) => a,
                Err(s) => return s,
            };
            inst.trace(format_args!(
                "fmi2SetBoolean(vr={}, value={})",
                List(vrs),
                List(values)
            ));
            inst.set_boolean(C, vrs, |i| values[i] != fmi2False)
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `vr` and `value` hold `nvr` elements, each
/// value a NUL-terminated string.
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    const C: Call = Call::SetString;
    let body = |any: &mut AnyInstance<M>| {
        on_instance!(any, |inst| {
            // SAFETY: the importer passes arrays of nvr elements (NULL checked).
            let (vrs, values) = match unsafe { arrays(inst, C, vr, value, nvr) } {
                Ok(a) => a,
                Err(s) => return s,
            };
            // SAFETY: each element is a NUL-terminated string or NULL (checked by set_string).
            let strings: Vec<Option<&str>> = values.iter().map(|&p| unsafe { c_str(p) }).collect();
            inst.trace(format_args!(
                "fmi2SetString(vr={}, value={:?})",
                List(vrs),
                strings
            ));
            inst.set_string(C, vrs, |i| strings[i])
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

// ------------------------------------------------------------------ FMU state

/// The FMU-state functions of both front-ends, generic over the state machine: FMI 2.0 and
/// FMI 3.0 differ only in names (`FMUstate`/`FMUState`) and in the tag of their boxes. Each
/// front-end's entry point traces the call and runs one of these on its instance.
pub mod fmu_states {
    use super::{slice, slice_mut};
    use fmu_core::{Instance, Model, Snapshot, StateMachine, Status};
    use std::ffi::c_void;

    /// How a front-end names things in its messages, and the tag of its state boxes.
    #[derive(Clone, Copy, Debug)]
    pub struct Names {
        /// The state argument ("FMUstate", "FMUState").
        pub arg: &'static str,
        /// The size query ("fmi2SerializedFMUstateSize").
        pub size_function: &'static str,
        /// The tag of this front-end's state boxes (model tag ^ front-end constant).
        pub tag: u64,
    }

    /// What an FMU-state pointer points to. `repr(C)` puts the tag first, so checking a
    /// foreign pointer reads only its first 8 bytes.
    #[repr(C)]
    struct BoxedState<M, S> {
        tag: u64,
        snapshot: Snapshot<M, S>,
    }

    /// The snapshot behind `state`, if it is one of ours.
    ///
    /// # Safety
    /// `state` must be NULL or a pointer returned by this library's GetFMUState or
    /// DeserializeFMUState and not yet freed (or a foreign object the tag check refuses).
    unsafe fn boxed<'a, M, S>(n: &Names, state: *mut c_void) -> Option<&'a mut BoxedState<M, S>> {
        if state.is_null() {
            return None;
        }
        // SAFETY: by the contract `state` points to at least an 8-byte tag.
        if unsafe { *(state as *const u64) } != n.tag {
            return None;
        }
        // SAFETY: the tag says this is a live BoxedState<M, S> of ours.
        Some(unsafe { &mut *(state as *mut BoxedState<M, S>) })
    }

    /// Stores `snapshot` through the importer's slot: a new box for a NULL slot, else into
    /// the box of ours it holds (`fill` updates that box in place, or gives a replacement).
    ///
    /// # Safety
    /// `slot` non-NULL, pointing to NULL or a pointer of this FMU (tag-checked).
    unsafe fn store<M: Model, S: StateMachine>(
        inst: &mut Instance<M, S>,
        call: S::Call,
        n: &Names,
        slot: *mut *mut c_void,
        fill: impl FnOnce(&Instance<M, S>, Option<&mut Snapshot<M, S>>) -> Option<Snapshot<M, S>>,
    ) -> Status {
        // SAFETY: non-NULL pointer to the importer's state slot.
        let slot = unsafe { &mut *slot };
        if slot.is_null() {
            if let Some(snapshot) = fill(inst, None) {
                *slot = Box::into_raw(Box::new(BoxedState {
                    tag: n.tag,
                    snapshot,
                })) as *mut c_void;
            }
            return Status::Ok;
        }
        // SAFETY: a non-NULL slot holds a state we returned earlier (FMI contract), tag-checked.
        match unsafe { boxed::<M, S>(n, *slot) } {
            Some(b) => {
                if let Some(s) = fill(inst, Some(&mut b.snapshot)) {
                    b.snapshot = s;
                }
                Status::Ok
            }
            None => inst.bad_argument(call, format_args!("*{} is not a state of this FMU", n.arg)),
        }
    }

    /// GetFMUState: a new state, or the instance copied into the state the slot holds.
    ///
    /// # Safety
    /// `state` NULL or pointing to a slot holding NULL or a state of this FMU.
    pub unsafe fn get<M: Model, S: StateMachine>(
        inst: &mut Instance<M, S>,
        call: S::Call,
        n: &Names,
        state: *mut *mut c_void,
    ) -> Status {
        if let Err(s) = inst.begin(call) {
            return s;
        }
        if state.is_null() {
            return inst.bad_argument(call, format_args!("{} is NULL", n.arg));
        }
        let fill = |inst: &Instance<M, S>, existing: Option<&mut Snapshot<M, S>>| match existing {
            Some(s) => {
                inst.snapshot_into(s);
                None
            }
            None => Some(inst.snapshot()),
        };
        // SAFETY: non-NULL slot per the FMI contract.
        unsafe { store(inst, call, n, state, fill) }
    }

    /// SetFMUState.
    ///
    /// # Safety
    /// `state` NULL or a state of this FMU (or a foreign pointer the tag refuses).
    pub unsafe fn set<M: Model, S: StateMachine>(
        inst: &mut Instance<M, S>,
        call: S::Call,
        n: &Names,
        state: *mut c_void,
    ) -> Status {
        if let Err(s) = inst.begin(call) {
            return s;
        }
        // SAFETY: a state we returned earlier, or NULL (checked).
        match unsafe { boxed::<M, S>(n, state) } {
            Some(b) => {
                inst.restore(&b.snapshot);
                Status::Ok
            }
            None => inst.bad_argument(
                call,
                format_args!("{} is NULL or not a state of this FMU", n.arg),
            ),
        }
    }

    /// FreeFMUState: frees the state the slot holds and clears the slot.
    ///
    /// # Safety
    /// `state` NULL or pointing to a slot holding NULL or a state of this FMU.
    pub unsafe fn free<M: Model, S: StateMachine>(
        inst: &mut Instance<M, S>,
        call: S::Call,
        n: &Names,
        state: *mut *mut c_void,
    ) -> Status {
        if let Err(s) = inst.begin(call) {
            return s;
        }
        if state.is_null() {
            return inst.bad_argument(call, format_args!("{} is NULL", n.arg));
        }
        // SAFETY: non-NULL pointer to the importer's state slot.
        let slot = unsafe { &mut *state };
        if slot.is_null() {
            return Status::Ok;
        }
        // SAFETY: a state we returned earlier (FMI contract), tag-checked.
        match unsafe { boxed::<M, S>(n, *slot) } {
            Some(b) => {
                b.tag = 0;
                // SAFETY: allocated by Box::into_raw in `store`, freed once here.
                drop(unsafe { Box::from_raw(*slot as *mut BoxedState<M, S>) });
                *slot = std::ptr::null_mut();
                Status::Ok
            }
            None => inst.bad_argument(call, format_args!("*{} is not a state of this FMU", n.arg)),
        }
    }

    /// The serialized bytes of a state of ours, or the error.
    ///
    /// # Safety
    /// As [`set`] for `state`.
    unsafe fn bytes<M: Model, S: StateMachine>(
        inst: &mut Instance<M, S>,
        call: S::Call,
        n: &Names,
        state: *mut c_void,
    ) -> Result<Vec<u8>, Status> {
        inst.begin(call)?;
        // SAFETY: forwarded contract (NULL and tag checked).
        let Some(b) = (unsafe { boxed::<M, S>(n, state) }) else {
            return Err(inst.bad_argument(
                call,
                format_args!("{} is NULL or not a state of this FMU", n.arg),
            ));
        };
        inst.serialize(call, &b.snapshot)
    }

    /// SerializedFMUStateSize.
    ///
    /// # Safety
    /// As [`set`] for `state`; `size` NULL or writable.
    pub unsafe fn size<M: Model, S: StateMachine>(
        inst: &mut Instance<M, S>,
        call: S::Call,
        n: &Names,
        state: *mut c_void,
        size: *mut usize,
    ) -> Status {
        // SAFETY: forwarded contract of `state`.
        let bytes = match unsafe { bytes(inst, call, n, state) } {
            Ok(b) => b,
            Err(s) => return s,
        };
        if size.is_null() {
            return inst.bad_argument(call, format_args!("size is NULL"));
        }
        // SAFETY: non-NULL pointer to the importer's size_t.
        unsafe { *size = bytes.len() };
        Status::Ok
    }

    /// SerializeFMUState into the importer's `size` bytes at `out`.
    ///
    /// # Safety
    /// As [`set`] for `state`; `out` NULL or `size` writable bytes.
    pub unsafe fn serialize<M: Model, S: StateMachine>(
        inst: &mut Instance<M, S>,
        call: S::Call,
        n: &Names,
        state: *mut c_void,
        out: *mut u8,
        size: usize,
    ) -> Status {
        // SAFETY: forwarded contract of `state`.
        let bytes = match unsafe { bytes(inst, call, n, state) } {
            Ok(b) => b,
            Err(s) => return s,
        };
        if size < bytes.len() {
            let (len, f) = (bytes.len(), n.size_function);
            return inst.bad_argument(
                call,
                format_args!(
                    "size = {size} is smaller than the serialized state ({len} bytes, see {f})"
                ),
            );
        }
        // SAFETY: the importer provides `size` writable bytes (NULL checked).
        let Some(dest) = (unsafe { slice_mut(out, bytes.len()) }) else {
            return inst.bad_argument(call, format_args!("serializedState is NULL"));
        };
        dest.copy_from_slice(&bytes);
        Status::Ok
    }

    /// DeserializeFMUState: checked bytes into a new state or the one the slot holds.
    ///
    /// # Safety
    /// `bytes` NULL or `size` readable bytes; `state` as for [`get`].
    pub unsafe fn deserialize<M: Model, S: StateMachine>(
        inst: &mut Instance<M, S>,
        call: S::Call,
        n: &Names,
        bytes: *const u8,
        size: usize,
        state: *mut *mut c_void,
    ) -> Status {
        if let Err(s) = inst.begin(call) {
            return s;
        }
        // SAFETY: the importer provides `size` readable bytes (NULL checked).
        let Some(bytes) = (unsafe { slice(bytes, size) }) else {
            return inst.bad_argument(call, format_args!("serializedState is NULL"));
        };
        if state.is_null() {
            return inst.bad_argument(call, format_args!("{} is NULL", n.arg));
        }
        let snapshot = match inst.deserialize(call, bytes) {
            Ok(s) => s,
            Err(s) => return s,
        };
        // SAFETY: non-NULL slot per the FMI contract.
        unsafe { store(inst, call, n, state, |_, _| Some(snapshot)) }
    }
}

/// The FMU-state names and box tag of `inst`'s interface.
fn state_names<M: Model, S: Fmi2State>(_inst: &Instance<M, S>) -> fmu_states::Names {
    fmu_states::Names {
        arg: "FMUstate",
        size_function: "fmi2SerializedFMUstateSize",
        tag: M::description().tag ^ S::STATE_TAG,
    }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `state` points to a state slot (NULL or ours).
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const C: Call = Call::GetFMUstate;
    let body = |any: &mut AnyInstance<M>| {
        on_instance!(any, |inst| {
            inst.trace(format_args!("fmi2GetFMUstate({state:?})"));
            let names = state_names(inst);
            // SAFETY: forwarded FMI contract of `state`.
            unsafe { fmu_states::get(inst, C, &names, state) }
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `state` from this FMU.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    const C: Call = Call::SetFMUstate;
    let body = |any: &mut AnyInstance<M>| {
        on_instance!(any, |inst| {
            inst.trace(format_args!("fmi2SetFMUstate({state:?})"));
            let names = state_names(inst);
            // SAFETY: forwarded FMI contract of `state`.
            unsafe { fmu_states::set(inst, C, &names, state) }
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `state` points to a slot holding NULL or ours.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const C: Call = Call::FreeFMUstate;
    let body = |any: &mut AnyInstance<M>| {
        on_instance!(any, |inst| {
            inst.trace(format_args!("fmi2FreeFMUstate({state:?})"));
            let names = state_names(inst);
            // SAFETY: forwarded FMI contract of `state`.
            unsafe { fmu_states::free(inst, C, &names, state) }
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `state` from this FMU; `size` writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const C: Call = Call::SerializedFMUstateSize;
    let body = |any: &mut AnyInstance<M>| {
        on_instance!(any, |inst| {
            inst.trace(format_args!("fmi2SerializedFMUstateSize({state:?})"));
            let names = state_names(inst);
            // SAFETY: forwarded FMI contract of `state` and `size`.
            unsafe { fmu_states::size(inst, C, &names, state, size) }
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `state` from this FMU; `out` holds `size`
/// writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    out: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const C: Call = Call::SerializeFMUstate;
    let body = |any: &mut AnyInstance<M>| {
        on_instance!(any, |inst| {
            inst.trace(format_args!(
                "fmi2SerializeFMUstate({state:?}, size={size})"
            ));
            let names = state_names(inst);
            // SAFETY: forwarded FMI contract of `state` and `out`.
            unsafe { fmu_states::serialize(inst, C, &names, state, out as *mut u8, size) }
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `bytes` holds `size` readable bytes; `state`
/// points to a slot holding NULL or a state of this FMU.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const C: Call = Call::DeSerializeFMUstate;
    let body = |any: &mut AnyInstance<M>| {
        on_instance!(any, |inst| {
            inst.trace(format_args!(
                "fmi2DeSerializeFMUstate(size={size}, {state:?})"
            ));
            let names = state_names(inst);
            // SAFETY: forwarded FMI contract of `bytes` and `state`.
            unsafe { fmu_states::deserialize(inst, C, &names, bytes as *const u8, size, state) }
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

// ------------------------------------------------------------------ unsupported optional functions

/// The optional functions whose capability flag is false.
///
/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
pub unsafe fn unsupported<M: Model>(c: fmi2Component, call: Call, why: &'static str) -> fmi2Status {
    let body = |any: &mut AnyInstance<M>| on_instance!(any, |inst| unsupported_on(inst, call, why));
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, call, body) }
}

/// An unsupported function on one instance: refused as not part of the interface if it is
/// not (a Co-Simulation one on a Model Exchange instance), else as not supported.
fn unsupported_on<M: Model, S: Fmi2State>(
    inst: &mut Instance<M, S>,
    call: Call,
    why: &str,
) -> Status {
    if S::allowed(call).is_empty() {
        return other_interface(inst, call);
    }
    inst.trace(format_args!("{}(…)", call.name()));
    inst.unsupported(call, why)
}

// ------------------------------------------------------------------ co-simulation

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    no_set_prior: fmi2Boolean,
) -> fmi2Status {
    const C: Call = Call::DoStep;
    let body = |inst: &mut CsInst<M>| {
        inst.trace(format_args!(
            "fmi2DoStep(currentCommunicationPoint={t}, communicationStepSize={h}, noSetFMUStatePriorToCurrentPoint={no_set_prior})"
        ));
        if let Err(s) = inst.begin(C) {
            return s;
        }
        inst.do_step(C, t, h)
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_cs::<M>(c, C, body) }
}

/// The four `fmi2StatusKind` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum StatusKind {
    DoStepStatus,
    PendingStatus,
    LastSuccessfulTime,
    Terminated,
}

impl StatusKind {
    fn from_raw(kind: c_int) -> Option<StatusKind> {
        match kind {
            0 => Some(StatusKind::DoStepStatus),
            1 => Some(StatusKind::PendingStatus),
            2 => Some(StatusKind::LastSuccessfulTime),
            3 => Some(StatusKind::Terminated),
            _ => None,
        }
    }
}

/// The status queries: `answer` is the one kind this query provides (None: it provides
/// none), `write` stores the answer.
///
/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `value` NULL-checked by the caller's closure.
unsafe fn status_query<M: Model>(
    c: fmi2Component,
    call: Call,
    kind: fmi2StatusKind,
    value_is_null: bool,
    answer: Option<StatusKind>,
    write: impl FnOnce(&CsInst<M>),
) -> fmi2Status {
    let function = call.name();
    let body = |inst: &mut CsInst<M>| {
        inst.trace(format_args!("{function}(s={kind})"));
        if let Err(s) = inst.begin(call) {
            return s;
        }
        if value_is_null {
            return inst.bad_argument(call, format_args!("value is NULL"));
        }
        match StatusKind::from_raw(kind) {
            None => inst.fail(format_args!("{function}: unknown fmi2StatusKind {kind}")),
            Some(k) if Some(k) == answer => {
                write(inst);
                Status::Ok
            }
            Some(k) => {
                let what = match answer {
                    Some(_) => format!("status kind {k:?} is not provided by {function} (this FMU never returns fmi2Pending)"),
                    None => format!("status kind {k:?} is not provided (this FMU is synchronous and never returns fmi2Pending)"),
                };
                inst.logger
                    .status(Status::Discard, format_args!("{function}: {what}"));
                Status::Discard
            }
        }
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_cs::<M>(c, call, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `value` writable.
pub unsafe fn get_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: `c` per the FMI contract; nothing is written.
    unsafe { status_query::<M>(c, Call::GetStatus, kind, value.is_null(), None, |_| {}) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `value` writable.
pub unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    let write = |inst: &CsInst<M>| {
        // SAFETY: non-NULL (checked) pointer to the importer's fmi2Real.
        unsafe { *value = inst.clock().time }
    };
    let answer = Some(StatusKind::LastSuccessfulTime);
    // SAFETY: `c` per the FMI contract.
    unsafe { status_query::<M>(c, Call::GetRealStatus, kind, value.is_null(), answer, write) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `value` writable.
pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: `c` per the FMI contract; nothing is written.
    unsafe {
        status_query::<M>(
            c,
            Call::GetIntegerStatus,
            kind,
            value.is_null(),
            None,
            |_| {},
        )
    }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `value` writable.
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    let write = |_: &CsInst<M>| {
        // SAFETY: non-NULL (checked) pointer to the importer's fmi2Boolean. The FMU never
        // asks the master to end the simulation.
        unsafe { *value = fmi2False }
    };
    let answer = Some(StatusKind::Terminated);
    // SAFETY: `c` per the FMI contract.
    unsafe {
        status_query::<M>(
            c,
            Call::GetBooleanStatus,
            kind,
            value.is_null(),
            answer,
            write,
        )
    }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `value` writable.
pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: `c` per the FMI contract; nothing is written.
    unsafe {
        status_query::<M>(
            c,
            Call::GetStringStatus,
            kind,
            value.is_null(),
            None,
            |_| {},
        )
    }
}

// ------------------------------------------------------------------ model exchange

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
pub unsafe fn set_time<M: Model>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    const C: Call = Call::SetTime;
    let body = |inst: &mut MeInst<M>| {
        inst.trace(format_args!("fmi2SetTime(time={time})"));
        inst.set_time(C, time)
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_me::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `x` holds `nx` values.
pub unsafe fn set_continuous_states<M: Model>(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    const C: Call = Call::SetContinuousStates;
    let body = |inst: &mut MeInst<M>| {
        // SAFETY: the importer passes nx values (NULL checked).
        let Some(x) = (unsafe { slice(x, nx) }) else {
            return inst.bad_argument(C, format_args!("x is NULL with nx = {nx}"));
        };
        inst.trace(format_args!(
            "fmi2SetContinuousStates(x={}, nx={nx})",
            List(x)
        ));
        inst.set_continuous_states(C, x)
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_me::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
pub unsafe fn enter_event_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    const C: Call = Call::EnterEventMode;
    let body = |inst: &mut MeInst<M>| {
        inst.trace(format_args!("fmi2EnterEventMode()"));
        inst.enter_event_mode(C, MeState::EventMode)
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_me::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `info` writable.
pub unsafe fn new_discrete_states<M: Model>(
    c: fmi2Component,
    info: *mut fmi2EventInfo,
) -> fmi2Status {
    const C: Call = Call::NewDiscreteStates;
    let body = |inst: &mut MeInst<M>| {
        inst.trace(format_args!("fmi2NewDiscreteStates()"));
        if info.is_null() {
            return inst.bad_argument(C, format_args!("fmi2eventInfo is NULL"));
        }
        let update = match inst.update_discrete_states(C) {
            Ok(u) => u,
            Err(s) => return s,
        };
        let flag = fmi2Boolean::from;
        let found = fmi2EventInfo {
            newDiscreteStatesNeeded: flag(update.again),
            terminateSimulation: flag(update.terminate),
            nominalsOfContinuousStatesChanged: flag(update.nominals_changed),
            valuesOfContinuousStatesChanged: flag(update.states_changed),
            nextEventTimeDefined: flag(update.next_time.is_some()),
            nextEventTime: update.next_time.unwrap_or(0.0),
        };
        // SAFETY: non-NULL (checked) pointer to the importer's fmi2EventInfo.
        unsafe { info.write(found) };
        Status::Ok
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_me::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`.
pub unsafe fn enter_continuous_time_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    const C: Call = Call::EnterContinuousTimeMode;
    let body = |inst: &mut MeInst<M>| {
        inst.trace(format_args!("fmi2EnterContinuousTimeMode()"));
        inst.enter_continuous_time_mode(C, MeState::ContinuousTimeMode)
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_me::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `enter_event_mode` and `terminate` writable.
pub unsafe fn completed_integrator_step<M: Model>(
    c: fmi2Component,
    no_set_prior: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate: *mut fmi2Boolean,
) -> fmi2Status {
    const C: Call = Call::CompletedIntegratorStep;
    let body = |inst: &mut MeInst<M>| {
        inst.trace(format_args!(
            "fmi2CompletedIntegratorStep(noSetFMUStatePriorToCurrentPoint={no_set_prior})"
        ));
        if enter_event_mode.is_null() || terminate.is_null() {
            return inst.bad_argument(
                C,
                format_args!("enterEventMode or terminateSimulation is NULL"),
            );
        }
        let event = match inst.completed_integrator_step(C) {
            Ok(e) => e,
            Err(s) => return s,
        };
        // SAFETY: non-NULL (checked) pointers to the importer's fmi2Booleans. The model
        // never asks to end the simulation at a step (only at an event).
        unsafe {
            enter_event_mode.write(fmi2Boolean::from(event));
            terminate.write(fmi2False);
        }
        Status::Ok
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_me::<M>(c, C, body) }
}

/// The Model Exchange vector getters: `n` values at `out` (`what`: the length's name in
/// the standard, "nx" or "ni"), filled by `read`.
///
/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `out` holds `n` writable values.
unsafe fn me_vector<M: Model>(
    c: fmi2Component,
    call: Call,
    (what, out, n): (&str, *mut fmi2Real, usize),
    read: fn(&mut MeInst<M>, Call, &mut [f64]) -> Status,
) -> fmi2Status {
    let body = |inst: &mut MeInst<M>| {
        inst.trace(format_args!("{}({what}={n})", call.name()));
        // SAFETY: the importer passes n writable values (NULL checked).
        match unsafe { slice_mut(out, n) } {
            Some(out) => read(inst, call, out),
            None => inst.bad_argument(call, format_args!("the array is NULL with {what} = {n}")),
        }
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_me::<M>(c, call, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `dx` holds `nx` writable values.
pub unsafe fn get_derivatives<M: Model>(
    c: fmi2Component,
    dx: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    let (call, read) = (Call::GetDerivatives, MeInst::<M>::get_derivatives);
    // SAFETY: forwarded FMI contract.
    unsafe { me_vector::<M>(c, call, ("nx", dx, nx), read) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `z` holds `ni` writable values.
pub unsafe fn get_event_indicators<M: Model>(
    c: fmi2Component,
    z: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    let (call, read) = (Call::GetEventIndicators, MeInst::<M>::get_event_indicators);
    // SAFETY: forwarded FMI contract.
    unsafe { me_vector::<M>(c, call, ("ni", z, ni), read) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `x` holds `nx` writable values.
pub unsafe fn get_continuous_states<M: Model>(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    let (call, read) = (
        Call::GetContinuousStates,
        MeInst::<M>::get_continuous_states,
    );
    // SAFETY: forwarded FMI contract.
    unsafe { me_vector::<M>(c, call, ("nx", x, nx), read) }
}

/// # Safety
/// FMI contract: `c` from `fmi2Instantiate`; `nominal` holds `nx` writable values.
pub unsafe fn get_nominals_of_continuous_states<M: Model>(
    c: fmi2Component,
    nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    let (call, read) = (
        Call::GetNominalsOfContinuousStates,
        MeInst::<M>::get_nominals,
    );
    // SAFETY: forwarded FMI contract.
    unsafe { me_vector::<M>(c, call, ("nx", nominal, nx), read) }
}

/// Exports every FMI 2.0 function (common, Model Exchange and Co-Simulation) for one model
/// type (a model without Model Exchange refuses to instantiate it, and each interface's
/// table refuses the other's functions): `#[no_mangle]`
/// wrappers around this module's functions (in a module `fmi2`, re-exported), each
/// assigned to its type in [`abi`](crate::abi) so the compiler checks its signature. The
/// model type is resolved in the invoking module.
///
/// ```ignore
/// fmu_fmi2::export_fmi2!(MyModel);
/// ```
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        /// The exported FMI 2.0 functions of this model.
        #[allow(non_snake_case, unused_imports)]
        pub mod fmi2 {
            use super::*;
            use $crate::abi::*;
            use $crate::call::Call;
            type M = $model;

            /// `fmi2GetTypesPlatform`: "default".
            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
                $crate::ffi::get_types_platform()
            }
            const _: fmi2GetTypesPlatformFn = fmi2GetTypesPlatform;

            /// `fmi2GetVersion`: "2.0".
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
                $crate::ffi::get_version()
            }
            const _: fmi2GetVersionFn = fmi2GetVersion;

            /// `fmi2SetDebugLogging`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                loggingOn: fmi2Boolean,
                nCategories: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::set_debug_logging::<M>(c, loggingOn, nCategories, categories)
                }
            }
            const _: fmi2SetDebugLoggingFn = fmi2SetDebugLogging;

            /// `fmi2Instantiate`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                instanceName: fmi2String,
                fmuType: fmi2Type,
                fmuGUID: fmi2String,
                fmuResourceLocation: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                loggingOn: fmi2Boolean,
            ) -> fmi2Component {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::instantiate::<M>(
                        instanceName,
                        fmuType,
                        fmuGUID,
                        fmuResourceLocation,
                        functions,
                        visible,
                        loggingOn,
                    )
                }
            }
            const _: fmi2InstantiateFn = fmi2Instantiate;

            /// `fmi2FreeInstance`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) -> () {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::free_instance::<M>(c) }
            }
            const _: fmi2FreeInstanceFn = fmi2FreeInstance;

            /// `fmi2SetupExperiment`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                toleranceDefined: fmi2Boolean,
                tolerance: fmi2Real,
                startTime: fmi2Real,
                stopTimeDefined: fmi2Boolean,
                stopTime: fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::setup_experiment::<M>(
                        c,
                        toleranceDefined,
                        tolerance,
                        startTime,
                        stopTimeDefined,
                        stopTime,
                    )
                }
            }
            const _: fmi2SetupExperimentFn = fmi2SetupExperiment;

            /// `fmi2EnterInitializationMode`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::enter_initialization_mode::<M>(c) }
            }
            const _: fmi2EnterInitializationModeFn = fmi2EnterInitializationMode;

            /// `fmi2ExitInitializationMode`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::exit_initialization_mode::<M>(c) }
            }
            const _: fmi2ExitInitializationModeFn = fmi2ExitInitializationMode;

            /// `fmi2Terminate`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::terminate::<M>(c) }
            }
            const _: fmi2TerminateFn = fmi2Terminate;

            /// `fmi2Reset`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::reset::<M>(c) }
            }
            const _: fmi2ResetFn = fmi2Reset;

            /// `fmi2GetReal`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::get_real::<M>(c, vr, nvr, value) }
            }
            const _: fmi2GetRealFn = fmi2GetReal;

            /// `fmi2GetInteger`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::get_integer::<M>(c, vr, nvr, value) }
            }
            const _: fmi2GetIntegerFn = fmi2GetInteger;

            /// `fmi2GetBoolean`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::get_boolean::<M>(c, vr, nvr, value) }
            }
            const _: fmi2GetBooleanFn = fmi2GetBoolean;

            /// `fmi2GetString`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::get_string::<M>(c, vr, nvr, value) }
            }
            const _: fmi2GetStringFn = fmi2GetString;

            /// `fmi2SetReal`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::set_real::<M>(c, vr, nvr, value) }
            }
            const _: fmi2SetRealFn = fmi2SetReal;

            /// `fmi2SetInteger`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::set_integer::<M>(c, vr, nvr, value) }
            }
            const _: fmi2SetIntegerFn = fmi2SetInteger;

            /// `fmi2SetBoolean`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::set_boolean::<M>(c, vr, nvr, value) }
            }
            const _: fmi2SetBooleanFn = fmi2SetBoolean;

            /// `fmi2SetString`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::set_string::<M>(c, vr, nvr, value) }
            }
            const _: fmi2SetStringFn = fmi2SetString;

            /// `fmi2GetFMUstate`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::get_fmu_state::<M>(c, FMUstate) }
            }
            const _: fmi2GetFMUstateFn = fmi2GetFMUstate;

            /// `fmi2SetFMUstate`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::set_fmu_state::<M>(c, FMUstate) }
            }
            const _: fmi2SetFMUstateFn = fmi2SetFMUstate;

            /// `fmi2FreeFMUstate`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::free_fmu_state::<M>(c, FMUstate) }
            }
            const _: fmi2FreeFMUstateFn = fmi2FreeFMUstate;

            /// `fmi2SerializedFMUstateSize`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::serialized_fmu_state_size::<M>(c, FMUstate, size) }
            }
            const _: fmi2SerializedFMUstateSizeFn = fmi2SerializedFMUstateSize;

            /// `fmi2SerializeFMUstate`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
                serializedState: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::serialize_fmu_state::<M>(c, FMUstate, serializedState, size) }
            }
            const _: fmi2SerializeFMUstateFn = fmi2SerializeFMUstate;

            /// `fmi2DeSerializeFMUstate`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                serializedState: *const fmi2Byte,
                size: usize,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::deserialize_fmu_state::<M>(c, serializedState, size, FMUstate)
                }
            }
            const _: fmi2DeSerializeFMUstateFn = fmi2DeSerializeFMUstate;

            /// `fmi2GetDirectionalDerivative`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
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
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::unsupported::<M>(
                        c,
                        Call::GetDirectionalDerivative,
                        "providesDirectionalDerivative is false",
                    )
                }
            }
            const _: fmi2GetDirectionalDerivativeFn = fmi2GetDirectionalDerivative;

            /// `fmi2EnterEventMode`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::enter_event_mode::<M>(c) }
            }
            const _: fmi2EnterEventModeFn = fmi2EnterEventMode;

            /// `fmi2NewDiscreteStates`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(
                c: fmi2Component,
                fmi2eventInfo: *mut fmi2EventInfo,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::new_discrete_states::<M>(c, fmi2eventInfo) }
            }
            const _: fmi2NewDiscreteStatesFn = fmi2NewDiscreteStates;

            /// `fmi2EnterContinuousTimeMode`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::enter_continuous_time_mode::<M>(c) }
            }
            const _: fmi2EnterContinuousTimeModeFn = fmi2EnterContinuousTimeMode;

            /// `fmi2CompletedIntegratorStep`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: fmi2Component,
                noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
                enterEventMode: *mut fmi2Boolean,
                terminateSimulation: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::completed_integrator_step::<M>(
                        c,
                        noSetFMUStatePriorToCurrentPoint,
                        enterEventMode,
                        terminateSimulation,
                    )
                }
            }
            const _: fmi2CompletedIntegratorStepFn = fmi2CompletedIntegratorStep;

            /// `fmi2SetTime`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::set_time::<M>(c, time) }
            }
            const _: fmi2SetTimeFn = fmi2SetTime;

            /// `fmi2SetContinuousStates`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetContinuousStates(
                c: fmi2Component,
                x: *const fmi2Real,
                nx: usize,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::set_continuous_states::<M>(c, x, nx) }
            }
            const _: fmi2SetContinuousStatesFn = fmi2SetContinuousStates;

            /// `fmi2GetDerivatives`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDerivatives(
                c: fmi2Component,
                derivatives: *mut fmi2Real,
                nx: usize,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::get_derivatives::<M>(c, derivatives, nx) }
            }
            const _: fmi2GetDerivativesFn = fmi2GetDerivatives;

            /// `fmi2GetEventIndicators`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetEventIndicators(
                c: fmi2Component,
                eventIndicators: *mut fmi2Real,
                ni: usize,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::get_event_indicators::<M>(c, eventIndicators, ni) }
            }
            const _: fmi2GetEventIndicatorsFn = fmi2GetEventIndicators;

            /// `fmi2GetContinuousStates`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetContinuousStates(
                c: fmi2Component,
                x: *mut fmi2Real,
                nx: usize,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::get_continuous_states::<M>(c, x, nx) }
            }
            const _: fmi2GetContinuousStatesFn = fmi2GetContinuousStates;

            /// `fmi2GetNominalsOfContinuousStates`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: fmi2Component,
                x_nominal: *mut fmi2Real,
                nx: usize,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::get_nominals_of_continuous_states::<M>(c, x_nominal, nx) }
            }
            const _: fmi2GetNominalsOfContinuousStatesFn = fmi2GetNominalsOfContinuousStates;

            /// `fmi2SetRealInputDerivatives`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _nvr: usize,
                _order: *const fmi2Integer,
                _value: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::unsupported::<M>(
                        c,
                        Call::SetRealInputDerivatives,
                        "canInterpolateInputs is false: inputs are held over each step",
                    )
                }
            }
            const _: fmi2SetRealInputDerivativesFn = fmi2SetRealInputDerivatives;

            /// `fmi2GetRealOutputDerivatives`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _nvr: usize,
                _order: *const fmi2Integer,
                _value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::unsupported::<M>(
                        c,
                        Call::GetRealOutputDerivatives,
                        "maxOutputDerivativeOrder is 0",
                    )
                }
            }
            const _: fmi2GetRealOutputDerivativesFn = fmi2GetRealOutputDerivatives;

            /// `fmi2DoStep`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                currentCommunicationPoint: fmi2Real,
                communicationStepSize: fmi2Real,
                noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::do_step::<M>(
                        c,
                        currentCommunicationPoint,
                        communicationStepSize,
                        noSetFMUStatePriorToCurrentPoint,
                    )
                }
            }
            const _: fmi2DoStepFn = fmi2DoStep;

            /// `fmi2CancelStep`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::cancel_step::<M>(c) }
            }
            const _: fmi2CancelStepFn = fmi2CancelStep;

            /// `fmi2GetStatus`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Status,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::get_status::<M>(c, s, value) }
            }
            const _: fmi2GetStatusFn = fmi2GetStatus;

            /// `fmi2GetRealStatus`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::get_real_status::<M>(c, s, value) }
            }
            const _: fmi2GetRealStatusFn = fmi2GetRealStatus;

            /// `fmi2GetIntegerStatus`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::get_integer_status::<M>(c, s, value) }
            }
            const _: fmi2GetIntegerStatusFn = fmi2GetIntegerStatus;

            /// `fmi2GetBooleanStatus`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::get_boolean_status::<M>(c, s, value) }
            }
            const _: fmi2GetBooleanStatusFn = fmi2GetBooleanStatus;

            /// `fmi2GetStringStatus`.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::get_string_status::<M>(c, s, value) }
            }
            const _: fmi2GetStringStatusFn = fmi2GetStringStatus;
        }
        pub use fmi2::*;
    };
}
