//! The C boundary of the FMI 3.0 front-end: every `unsafe` of it is in this module.
//!
//! Each function here is the body of one exported `fmi3*` function, generic over the model;
//! [`export_fmi3!`](crate::export_fmi3) stamps out the `#[no_mangle]` wrappers for one
//! model type. Every entry point turns raw pointers into checked Rust values (NULL, length
//! and `nValues` checks first), calls the safe [`fmu_core::Instance`], and catches any panic
//! so that none unwinds into the importer: a caught panic is logged, marks the instance
//! Fatal and returns `fmi3Fatal`.
//!
//! `fmi3Instance` and `fmi3FMUState` point to tagged boxes (the tag is derived from the
//! model's instantiation token and differs from the FMI 2.0 front-end's), so a freed or
//! foreign pointer — another model's or the FMI 2.0 interface's included — is refused
//! rather than dereferenced as ours; the FMU states of Co-Simulation and Model Exchange
//! carry different tags too. An instance is one of either interface ([`Inst`]): the
//! functions both have run on either (`each!`), each interface's own refuse the other's
//! instance through its table. The C-pointer helpers (`slice`, `c_str`) and the
//! FMU-state functions (`fmu_states`) are the FMI 2.0 front-end's, generic over the state
//! machine: they differ between the versions in names only.
#![deny(unsafe_op_in_unsafe_fn)]
#![deny(clippy::undocumented_unsafe_blocks)]

use crate::abi::*;
use crate::call::{Call, Fmi3State};
use crate::cs::CsState;
use crate::me::MeState;
use fmu_core::log::{Category, List, LogSink, Logger};
use fmu_core::{resources, Instance, Model, StateMachine, Status, VarType};
use fmu_fmi2::ffi::{c_str, category_names, fmu_states, panic_text, slice, slice_mut};
use std::ffi::{c_char, CString};
use std::fmt;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The instance behind an `fmi3Instance`: Co-Simulation or Model Exchange, each over its own
/// table. Every function common to both interfaces runs on either (`each!`).
pub enum Inst<M: Model> {
    Cs(Instance<M, CsState>),
    Me(Instance<M, MeState>),
}

/// Runs `$body` with `$i` bound to the instance of whichever interface `$inst` holds (the
/// body is compiled once per interface: the operations are generic over the table).
macro_rules! each {
    ($inst:expr, |$i:ident| $body:expr) => {
        match $inst {
            Inst::Cs($i) => $body,
            Inst::Me($i) => $body,
        }
    };
}

const ERROR: fmi3Status = Status::Error as fmi3Status;
const FATAL: fmi3Status = Status::Fatal as fmi3Status;

const COMPONENT_TAG: u64 = 0x4649_4d33_434f_4d50; // "FIM3COMP"

/// What an `fmi3Instance` points to. `repr(C)` puts the tag first, so checking a foreign
/// pointer reads only its first 8 bytes.
#[repr(C)]
pub struct Component<M: Model> {
    tag: u64,
    inst: Inst<M>,
    /// The strings the last `fmi3GetString` returned (valid until the next call).
    strings: Vec<CString>,
}

fn component_tag<M: Model>() -> u64 {
    M::description().tag ^ COMPONENT_TAG
}

/// The importer's `logMessage` callback and its environment.
struct CLogger {
    logger: unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String),
    environment: fmi3InstanceEnvironment,
}

// SAFETY: the environment pointer is opaque to us and only handed back to the importer's own
// callback; FMI lets an instance be used from any thread (one at a time), so moving it is fine.
unsafe impl Send for CLogger {}

impl CLogger {
    fn new(logger: fmi3LogMessageCallback, environment: fmi3InstanceEnvironment) -> Option<Self> {
        logger.map(|logger| CLogger {
            logger,
            environment,
        })
    }

    fn send(&self, status: Status, category: &str, text: &str) {
        let category = CString::new(category).unwrap_or_default();
        let text = CString::new(text.replace('\0', "\\0")).unwrap_or_default();
        // SAFETY: `logger` is the importer's callback with the standard's signature; both
        // strings are valid and NUL-terminated for the duration of the call. FMI 3.0 passes
        // the message as plain text (no format string), so nothing in it is interpreted.
        unsafe {
            (self.logger)(
                self.environment,
                status as fmi3Status,
                category.as_ptr(),
                text.as_ptr(),
            )
        }
    }

    /// Logs why an instantiation function refuses (the message names it).
    fn refuse(&self, function: &str, text: fmt::Arguments<'_>) {
        self.send(
            Status::Error,
            Category::StatusError.name(),
            &format!("{function}: {text}"),
        );
    }
}

/// Runs `f` on the component behind `c`, catching panics.
///
/// # Safety
/// `c` must be NULL or a pointer returned by `fmi3InstantiateCoSimulation` or
/// `fmi3InstantiateModelExchange` of this library and not yet freed, and must not be in use
/// by another thread (the standard's contract).
unsafe fn with_component<M: Model>(
    c: fmi3Instance,
    call: Call,
    f: impl FnOnce(&mut Component<M>) -> Status,
) -> fmi3Status {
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
        Ok(status) => status as fmi3Status,
        Err(payload) => {
            let text = panic_text(payload.as_ref());
            let function = call.function();
            let _ = catch_unwind(AssertUnwindSafe(|| {
                each!(&mut comp.inst, |i| i.fatal(function, &text))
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
    c: fmi3Instance,
    call: Call,
    f: impl FnOnce(&mut Inst<M>) -> Status,
) -> fmi3Status {
    // SAFETY: forwarded contract of `c`.
    unsafe { with_component::<M>(c, call, |comp| f(&mut comp.inst)) }
}

/// The value-reference array of a Get/Set call and the check of its `nValues`: every
/// variable of this front-end is a scalar, so `nValues` must equal `nValueReferences`.
/// `values_null`: the values array is NULL.
///
/// # Safety
/// As [`slice()`] for `vr` (`nvr` elements).
unsafe fn value_references<'a>(
    inst: &mut Instance<impl Model, impl StateMachine<Call = Call>>,
    call: Call,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values_null: bool,
    n_values: usize,
) -> Result<&'a [u32], Status> {
    // SAFETY: forwarded contract (NULL checked inside).
    let Some(vrs) = (unsafe { slice(vr, nvr) }) else {
        return Err(inst.bad_argument(
            call,
            format_args!("valueReferences is NULL with nValueReferences = {nvr}"),
        ));
    };
    if n_values != nvr {
        return Err(inst.bad_argument(call, format_args!("nValues = {n_values} but the {nvr} value references name {nvr} scalar values (nValues must be the sum of the variables' sizes; every variable of this FMU is a scalar)")));
    }
    if values_null && nvr > 0 {
        return Err(inst.bad_argument(
            call,
            format_args!("values is NULL with nValues = {n_values}"),
        ));
    }
    Ok(vrs)
}

/// Reads the values array of a setter after [`value_references`] checked it.
///
/// # Safety
/// As [`slice()`] for `values` (`n` elements).
unsafe fn values<'a, T>(values: *const T, n: usize) -> &'a [T] {
    // SAFETY: forwarded contract; NULL with n > 0 was refused by `value_references`.
    unsafe { slice(values, n) }.unwrap_or(&[])
}

/// Writable values array of a getter after [`value_references`] checked it.
///
/// # Safety
/// As [`slice_mut()`] for `values` (`n` elements).
unsafe fn values_mut<'a, T>(values: *mut T, n: usize) -> &'a mut [T] {
    // SAFETY: forwarded contract; NULL with n > 0 was refused by `value_references`.
    unsafe { slice_mut(values, n) }.unwrap_or(&mut [])
}

/// FMI 3.0 reads and writes Enumerations with `fmi3GetInt64`/`fmi3SetInt64`.
const INT64: (&[VarType], &str) = (&[VarType::Enumeration], "Int64 (Enumeration)");
const INT32: (&[VarType], &str) = (&[VarType::Integer], "Int32");

// ------------------------------------------------------------------ common functions

pub fn get_version() -> *const c_char {
    c"3.0".as_ptr()
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; `categories` holds `n` C strings.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi3Instance,
    on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    const C: Call = Call::SetDebugLogging;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            inst.trace(format_args!(
                "fmi3SetDebugLogging(loggingOn={on}, nCategories={n})"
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

/// What an instantiation function was asked for, as Rust values (the arguments both
/// interfaces' functions have).
pub struct Request<'a> {
    pub instance_name: Option<&'a str>,
    pub token: Option<&'a str>,
    pub resource_path: Option<&'a str>,
    pub logging_on: bool,
}

impl Request<'_> {
    /// Reads the arguments.
    ///
    /// # Safety
    /// The strings are NUL-terminated or NULL, valid for the call.
    unsafe fn read(
        instance_name: fmi3String,
        token: fmi3String,
        resource_path: fmi3String,
        logging_on: fmi3Boolean,
    ) -> Self {
        // SAFETY: NUL-terminated or NULL per the contract.
        unsafe {
            Request {
                instance_name: c_str(instance_name),
                token: c_str(token),
                resource_path: c_str(resource_path),
                logging_on: logging_on != 0,
            }
        }
    }
}

/// The instantiation both interfaces share: checks the name, token and resources, creates
/// the model and the instance (`wrap` picks the interface), traces the call (`args`: the
/// interface's own arguments) and boxes it; on any refusal logs why and returns NULL.
/// `options`: the interface's own checks (an error text refuses).
fn instantiate<M: Model, S: Fmi3State>(
    function: &'static str,
    r: &Request<'_>,
    logger: impl Fn() -> Option<CLogger>,
    options: impl FnOnce(&'static str) -> Result<(), String>,
    wrap: impl FnOnce(Instance<M, S>) -> Inst<M>,
    args: fmt::Arguments<'_>,
) -> fmi3Instance {
    let refuse = |text: fmt::Arguments<'_>| -> fmi3Instance {
        if let Some(l) = logger() {
            l.refuse(function, text);
        }
        std::ptr::null_mut()
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        let d = M::description();
        let name = match r.instance_name {
            Some(n) if !n.is_empty() => n,
            _ => return refuse(format_args!("instanceName is NULL, empty or not UTF-8")),
        };
        if let Err(e) = options(d.model_identifier) {
            return refuse(format_args!("{e}"));
        }
        if r.token != Some(d.instantiation_token) {
            return refuse(format_args!(
                "instantiationToken {:?} does not match this binary's {:?} (modelDescription.xml and binary differ)",
                r.token.unwrap_or("(NULL)"),
                d.instantiation_token
            ));
        }
        let location = r.resource_path.unwrap_or("");
        let dir = match resources::from_path(location) {
            Ok(d) => d,
            Err(e) => return refuse(format_args!("resourcePath {e}")),
        };
        let model = match M::instantiate(&dir) {
            Ok(m) => m,
            Err(e) => return refuse(format_args!("{e}")),
        };
        let sink = logger().map(|l| -> LogSink {
            Box::new(move |status, category, text| l.send(status, category, text))
        });
        let log = Logger::new(sink, d.log_categories, r.logging_on);
        let inst = Instance::<M, S>::new(name.to_string(), model, dir, log, r.logging_on);
        inst.trace(format_args!(
            "{function}(instanceName={name:?}, instantiationToken={:?}, resourcePath={location:?}, loggingOn={}{args})",
            d.instantiation_token, r.logging_on
        ));
        Box::into_raw(Box::new(Component {
            tag: component_tag::<M>(),
            inst: wrap(inst),
            strings: Vec::new(),
        })) as fmi3Instance
    }));
    result.unwrap_or_else(|payload| {
        refuse(format_args!(
            "internal error: {}",
            panic_text(payload.as_ref())
        ))
    })
}

/// # Safety
/// FMI contract: the strings are NUL-terminated or NULL; `log_message` is the importer's
/// callback (or NULL) and stays valid for the instance's life; `intermediate_update` is
/// never called (`providesIntermediateUpdate = false`).
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    early_return_allowed: fmi3Boolean,
    _required_intermediate: *const fmi3ValueReference,
    n_required_intermediate: usize,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    // SAFETY: NUL-terminated or NULL per the FMI contract.
    let request = unsafe { Request::read(instance_name, token, resource_path, logging_on) };
    let options = |id: &str| {
        if event_mode_used != 0 {
            return Err(format!("eventModeUsed = true: {id} has no event mode (hasEventMode = false); instantiate it with eventModeUsed = false"));
        }
        if early_return_allowed != 0 {
            return Err(format!("earlyReturnAllowed = true: {id} never returns early from fmi3DoStep (mightReturnEarlyFromDoStep = false); instantiate it with earlyReturnAllowed = false"));
        }
        Ok(())
    };
    instantiate::<M, CsState>(
        "fmi3InstantiateCoSimulation",
        &request,
        || CLogger::new(log_message, environment),
        options,
        Inst::Cs,
        format_args!(", eventModeUsed=false, earlyReturnAllowed=false, nRequiredIntermediateVariables={n_required_intermediate}"),
    )
}

/// # Safety
/// FMI contract: the strings are NUL-terminated or NULL; `log_message` is the importer's
/// callback (or NULL) and stays valid for the instance's life.
pub unsafe fn instantiate_model_exchange<M: Model>(
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    // SAFETY: NUL-terminated or NULL per the FMI contract.
    let request = unsafe { Request::read(instance_name, token, resource_path, logging_on) };
    let options = |id: &str| {
        match M::description().model_exchange {
        Some(_) => Ok(()),
        None => Err(format!("{id} is a Co-Simulation FMU and provides no Model Exchange interface (use fmi3InstantiateCoSimulation)")),
    }
    };
    instantiate::<M, MeState>(
        "fmi3InstantiateModelExchange",
        &request,
        || CLogger::new(log_message, environment),
        options,
        Inst::Me,
        format_args!(""),
    )
}

/// `fmi3InstantiateScheduledExecution`: logged, NULL.
pub fn instantiate_other_interface<M: Model>(
    function: &str,
    interface: &str,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        if let Some(l) = CLogger::new(log_message, environment) {
            let id = M::description().model_identifier;
            l.refuse(
                function,
                format_args!("{id} provides no {interface} interface (use fmi3InstantiateCoSimulation or fmi3InstantiateModelExchange)"),
            );
        }
    }));
    std::ptr::null_mut()
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`, not used afterwards.
pub unsafe fn free_instance<M: Model>(c: fmi3Instance) {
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
        each!(&boxed.inst, |i| i.trace(format_args!("fmi3FreeInstance()")));
        drop(boxed)
    }));
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start: fmi3Float64,
    stop_defined: fmi3Boolean,
    stop: fmi3Float64,
) -> fmi3Status {
    const C: Call = Call::EnterInitializationMode;
    let body = |inst: &mut Inst<M>| {
        each!(&*inst, |i| {
            i.trace(format_args!(
            "fmi3EnterInitializationMode(toleranceDefined={tolerance_defined}, tolerance={tolerance}, startTime={start}, stopTimeDefined={stop_defined}, stopTime={stop})"
        ))
        });
        let status = each!(&mut *inst, |i| match i.begin(C) {
            Ok(()) => i.set_experiment(C, start, (stop_defined != 0).then_some(stop)),
            Err(s) => s,
        });
        if status == Status::Ok {
            match inst {
                Inst::Cs(i) => i.enter_initialization(CsState::InitializationMode),
                Inst::Me(i) => i.enter_initialization(MeState::InitializationMode),
            }
        }
        status
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// The argument-less calls: trace, state check against the table, then `f`.
///
/// # Safety
/// As [`with_component`].
unsafe fn simple<M: Model>(
    c: fmi3Instance,
    call: Call,
    f: impl FnOnce(&mut Inst<M>) -> Status,
) -> fmi3Status {
    let body = |inst: &mut Inst<M>| {
        let ready = each!(&mut *inst, |i| {
            i.trace(format_args!("{}()", call.function()));
            i.begin(call)
        });
        match ready {
            Ok(()) => f(inst),
            Err(s) => s,
        }
    };
    // SAFETY: forwarded contract of `c`.
    unsafe { with_instance::<M>(c, call, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    const C: Call = Call::ExitInitializationMode;
    // Co-Simulation without event mode goes straight to step mode (FMI 3.0 §4.3); Model
    // Exchange to event mode (§3.2).
    let f = |inst: &mut Inst<M>| match inst {
        Inst::Cs(i) => i.exit_initialization(C, CsState::StepMode),
        Inst::Me(i) => i.exit_initialization_me(C, MeState::EventMode),
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { simple::<M>(c, C, f) }
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`.
pub unsafe fn terminate<M: Model>(c: fmi3Instance) -> fmi3Status {
    let f = |inst: &mut Inst<M>| {
        match inst {
            Inst::Cs(i) => i.set_state(CsState::Terminated),
            Inst::Me(i) => i.set_state(MeState::Terminated),
        }
        Status::Ok
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { simple::<M>(c, Call::Terminate, f) }
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`.
pub unsafe fn reset<M: Model>(c: fmi3Instance) -> fmi3Status {
    let f = |inst: &mut Inst<M>| {
        each!(inst, |i| i.reset());
        Status::Ok
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { simple::<M>(c, Call::Reset, f) }
}

/// Refuses `call`, which `inst`'s table gives no state: with the reason for a capability
/// the FMU lacks, else as a function of another interface (the table's message).
fn refuse<M: Model, S: Fmi3State>(inst: &mut Instance<M, S>, call: Call) -> Status {
    match S::refusal(call) {
        Some(why) => inst.unsupported(call, why),
        None => match inst.begin(call) {
            Err(s) => s,
            Ok(()) => inst.unsupported(call, "the function has no state in which it is legal"),
        },
    }
}

/// Every function no table gives a state: logged and refused with its reason.
///
/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*` (or NULL).
pub unsafe fn unsupported<M: Model>(c: fmi3Instance, call: Call) -> fmi3Status {
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            inst.trace(format_args!("{}(…)", call.function()));
            refuse(inst, call)
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, call, body) }
}

// ------------------------------------------------------------------ getters and setters

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; `vr` holds `nvr` elements,
/// `value` `n_values`.
pub unsafe fn get_float64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    const C: Call = Call::GetFloat64;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            // SAFETY: the importer passes arrays of nvr and nValues elements (checked).
            let vrs = match unsafe { value_references(inst, C, vr, nvr, value.is_null(), n_values) }
            {
                Ok(v) => v,
                Err(s) => return s,
            };
            // SAFETY: checked above: nvr = nValues writable elements.
            let out = unsafe { values_mut(value, nvr) };
            inst.trace(format_args!("fmi3GetFloat64(vr={})", List(vrs)));
            inst.get_real(C, vrs, out)
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// As [`get_float64`].
pub unsafe fn get_int32<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *mut fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    const C: Call = Call::GetInt32;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            // SAFETY: the importer passes arrays of nvr and nValues elements (checked).
            let vrs = match unsafe { value_references(inst, C, vr, nvr, value.is_null(), n_values) }
            {
                Ok(v) => v,
                Err(s) => return s,
            };
            // SAFETY: checked above: nvr = nValues writable elements.
            let out = unsafe { values_mut(value, nvr) };
            inst.trace(format_args!("fmi3GetInt32(vr={})", List(vrs)));
            inst.get_integer(C, INT32, vrs, |i, x| out[i] = x)
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// As [`get_float64`].
pub unsafe fn get_int64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *mut fmi3Int64,
    n_values: usize,
) -> fmi3Status {
    const C: Call = Call::GetInt64;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            // SAFETY: the importer passes arrays of nvr and nValues elements (checked).
            let vrs = match unsafe { value_references(inst, C, vr, nvr, value.is_null(), n_values) }
            {
                Ok(v) => v,
                Err(s) => return s,
            };
            // SAFETY: checked above: nvr = nValues writable elements.
            let out = unsafe { values_mut(value, nvr) };
            inst.trace(format_args!("fmi3GetInt64(vr={})", List(vrs)));
            inst.get_integer(C, INT64, vrs, |i, x| out[i] = i64::from(x))
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// As [`get_float64`].
pub unsafe fn get_boolean<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *mut fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    const C: Call = Call::GetBoolean;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            // SAFETY: the importer passes arrays of nvr and nValues elements (checked).
            let vrs = match unsafe { value_references(inst, C, vr, nvr, value.is_null(), n_values) }
            {
                Ok(v) => v,
                Err(s) => return s,
            };
            // SAFETY: checked above: nvr = nValues writable elements.
            let out = unsafe { values_mut(value, nvr) };
            inst.trace(format_args!("fmi3GetBoolean(vr={})", List(vrs)));
            inst.get_boolean(C, vrs, |i, x| out[i] = fmi3Boolean::from(x))
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// As [`get_float64`]. The strings written stay valid until the next call on this
/// instance.
pub unsafe fn get_string<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *mut fmi3String,
    n_values: usize,
) -> fmi3Status {
    const C: Call = Call::GetString;
    let body = |comp: &mut Component<M>| {
        let Component { inst, strings, .. } = comp;
        each!(inst, |inst| {
            // SAFETY: the importer passes arrays of nvr and nValues elements (checked).
            let vrs = match unsafe { value_references(inst, C, vr, nvr, value.is_null(), n_values) }
            {
                Ok(v) => v,
                Err(s) => return s,
            };
            // SAFETY: checked above: nvr = nValues writable elements.
            let out = unsafe { values_mut(value, nvr) };
            inst.trace(format_args!("fmi3GetString(vr={})", List(vrs)));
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
    unsafe { with_component::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; `vr` holds `nvr` elements,
/// `value` `n_values`.
pub unsafe fn set_float64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    const C: Call = Call::SetFloat64;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            // SAFETY: the importer passes arrays of nvr and nValues elements (checked).
            let vrs = match unsafe { value_references(inst, C, vr, nvr, value.is_null(), n_values) }
            {
                Ok(v) => v,
                Err(s) => return s,
            };
            // SAFETY: checked above: nvr = nValues readable elements.
            let values = unsafe { values(value, nvr) };
            inst.trace(format_args!(
                "fmi3SetFloat64(vr={}, values={})",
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
/// As [`set_float64`].
pub unsafe fn set_int32<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *const fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    const C: Call = Call::SetInt32;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            // SAFETY: the importer passes arrays of nvr and nValues elements (checked).
            let vrs = match unsafe { value_references(inst, C, vr, nvr, value.is_null(), n_values) }
            {
                Ok(v) => v,
                Err(s) => return s,
            };
            // SAFETY: checked above: nvr = nValues readable elements.
            let values = unsafe { values(value, nvr) };
            inst.trace(format_args!(
                "fmi3SetInt32(vr={}, values={})",
                List(vrs),
                List(values)
            ));
            inst.set_integer(C, INT32, vrs, |i| i64::from(values[i]))
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// As [`set_float64`].
pub unsafe fn set_int64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *const fmi3Int64,
    n_values: usize,
) -> fmi3Status {
    const C: Call = Call::SetInt64;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            // SAFETY: the importer passes arrays of nvr and nValues elements (checked).
            let vrs = match unsafe { value_references(inst, C, vr, nvr, value.is_null(), n_values) }
            {
                Ok(v) => v,
                Err(s) => return s,
            };
            // SAFETY: checked above: nvr = nValues readable elements.
            let values = unsafe { values(value, nvr) };
            inst.trace(format_args!(
                "fmi3SetInt64(vr={}, values={})",
                List(vrs),
                List(values)
            ));
            // The value policy compares with the declared range (within i32) before anything
            // is stored, so an Int64 outside it is refused, never truncated.
            inst.set_integer(C, INT64, vrs, |i| values[i])
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// As [`set_float64`].
pub unsafe fn set_boolean<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *const fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    const C: Call = Call::SetBoolean;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            // SAFETY: the importer passes arrays of nvr and nValues elements (checked).
            let vrs = match unsafe { value_references(inst, C, vr, nvr, value.is_null(), n_values) }
            {
                Ok(v) => v,
                Err(s) => return s,
            };
            // SAFETY: checked above: nvr = nValues readable elements (bytes, see abi).
            let values = unsafe { values(value, nvr) };
            inst.trace(format_args!(
                "fmi3SetBoolean(vr={}, values={})",
                List(vrs),
                List(values)
            ));
            inst.set_boolean(C, vrs, |i| values[i] != fmi3False)
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// As [`set_float64`]; each value a NUL-terminated string.
pub unsafe fn set_string<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *const fmi3String,
    n_values: usize,
) -> fmi3Status {
    const C: Call = Call::SetString;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            // SAFETY: the importer passes arrays of nvr and nValues elements (checked).
            let vrs = match unsafe { value_references(inst, C, vr, nvr, value.is_null(), n_values) }
            {
                Ok(v) => v,
                Err(s) => return s,
            };
            // SAFETY: checked above: nvr = nValues readable elements.
            let raw = unsafe { values(value, nvr) };
            // SAFETY: each element is a NUL-terminated string or NULL (checked by set_string).
            let strings: Vec<Option<&str>> = raw.iter().map(|&p| unsafe { c_str(p) }).collect();
            inst.trace(format_args!(
                "fmi3SetString(vr={}, values={:?})",
                List(vrs),
                strings
            ));
            inst.set_string(C, vrs, |i| strings[i])
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// The getters of types the FMU has no variable of (Float32, Int8, …, UInt64, Binary):
/// `nValueReferences = 0` is a legal no-op; any value reference is refused with the type
/// it really has. Nothing is written.
///
/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; `vr` holds `nvr` elements.
pub unsafe fn get_absent<M: Model>(
    c: fmi3Instance,
    call: Call,
    type_name: &'static str,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values_null: bool,
    n_values: usize,
) -> fmi3Status {
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            // SAFETY: the importer passes nvr value references (checked).
            let vrs = match unsafe { value_references(inst, call, vr, nvr, values_null, n_values) }
            {
                Ok(v) => v,
                Err(s) => return s,
            };
            inst.trace(format_args!("{}(vr={})", call.function(), List(vrs)));
            let none = (false, |_: &M, _| None);
            inst.get::<()>(call, (&[], type_name), vrs, none, |_| None, |_, _| {})
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, call, body) }
}

/// The setters of types the FMU has no variable of; as [`get_absent`], nothing is read
/// from the values.
///
/// # Safety
/// As [`get_absent`].
pub unsafe fn set_absent<M: Model>(
    c: fmi3Instance,
    call: Call,
    type_name: &'static str,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values_null: bool,
    n_values: usize,
) -> fmi3Status {
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            // SAFETY: the importer passes nvr value references (checked).
            let vrs = match unsafe { value_references(inst, call, vr, nvr, values_null, n_values) }
            {
                Ok(v) => v,
                Err(s) => return s,
            };
            inst.trace(format_args!("{}(vr={})", call.function(), List(vrs)));
            inst.set_integer(call, (&[], type_name), vrs, |_| 0)
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, call, body) }
}

// ------------------------------------------------------------------ FMU state

/// The FMU-state names and box tag of `inst`'s interface.
fn state_names<M: Model, S: Fmi3State>(_inst: &Instance<M, S>) -> fmu_states::Names {
    fmu_states::Names {
        arg: "FMUState",
        size_function: "fmi3SerializedFMUStateSize",
        tag: M::description().tag ^ S::STATE_TAG,
    }
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; `state` points to a state slot
/// (NULL or ours).
pub unsafe fn get_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    const C: Call = Call::GetFMUState;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            inst.trace(format_args!("fmi3GetFMUState({state:?})"));
            // SAFETY: forwarded FMI contract of `state`.
            let names = state_names(inst);
            // SAFETY: forwarded FMI contract (see above).
            unsafe { fmu_states::get(inst, C, &names, state) }
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; `state` from this FMU.
pub unsafe fn set_fmu_state<M: Model>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    const C: Call = Call::SetFMUState;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            inst.trace(format_args!("fmi3SetFMUState({state:?})"));
            // SAFETY: forwarded FMI contract of `state`.
            let names = state_names(inst);
            // SAFETY: forwarded FMI contract (see above).
            unsafe { fmu_states::set(inst, C, &names, state) }
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; `state` points to a slot holding
/// NULL or ours.
pub unsafe fn free_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    const C: Call = Call::FreeFMUState;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            inst.trace(format_args!("fmi3FreeFMUState({state:?})"));
            // SAFETY: forwarded FMI contract of `state`.
            let names = state_names(inst);
            // SAFETY: forwarded FMI contract (see above).
            unsafe { fmu_states::free(inst, C, &names, state) }
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; `state` from this FMU; `size`
/// writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    const C: Call = Call::SerializedFMUStateSize;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            inst.trace(format_args!("fmi3SerializedFMUStateSize({state:?})"));
            // SAFETY: forwarded FMI contract of `state` and `size`.
            let names = state_names(inst);
            // SAFETY: forwarded FMI contract (see above).
            unsafe { fmu_states::size(inst, C, &names, state, size) }
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; `state` from this FMU; `out`
/// holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    out: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    const C: Call = Call::SerializeFMUState;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            inst.trace(format_args!(
                "fmi3SerializeFMUState({state:?}, size={size})"
            ));
            // SAFETY: forwarded FMI contract of `state` and `out`.
            let names = state_names(inst);
            // SAFETY: forwarded FMI contract (see above).
            unsafe { fmu_states::serialize(inst, C, &names, state, out, size) }
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; `bytes` holds `size` readable
/// bytes; `state` points to a slot holding NULL or a state of this FMU.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    const C: Call = Call::DeserializeFMUState;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            inst.trace(format_args!(
                "fmi3DeserializeFMUState(size={size}, {state:?})"
            ));
            let names = state_names(inst);
            // SAFETY: forwarded FMI contract of `bytes` and `state`.
            unsafe { fmu_states::deserialize(inst, C, &names, bytes, size, state) }
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

// ------------------------------------------------------------------ co-simulation

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; the four out-pointers writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: fmi3Instance,
    t: fmi3Float64,
    h: fmi3Float64,
    no_set_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    const C: Call = Call::DoStep;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            inst.trace(format_args!(
                "fmi3DoStep(currentCommunicationPoint={t}, communicationStepSize={h}, noSetFMUStatePriorToCurrentPoint={no_set_prior})"
            ));
            if let Err(s) = inst.begin(C) {
                return s;
            }
            if event_handling_needed.is_null()
                || terminate_simulation.is_null()
                || early_return.is_null()
                || last_successful_time.is_null()
            {
                return inst.bad_argument(C, format_args!("eventHandlingNeeded, terminateSimulation, earlyReturn and lastSuccessfulTime must not be NULL"));
            }
            let status = inst.do_step(C, t, h);
            // No event mode, no early return, and the FMU never asks to end the simulation (a
            // step it cannot take is fmi3Error). After a refused step the time is unchanged.
            // SAFETY: non-NULL (checked) pointers to the importer's variables.
            unsafe {
                *event_handling_needed = fmi3False;
                *terminate_simulation = fmi3False;
                *early_return = fmi3False;
                *last_successful_time = inst.clock().time;
            }
            status
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

// ------------------------------------------------------------------ events (both interfaces)

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`.
pub unsafe fn enter_event_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    const C: Call = Call::EnterEventMode;
    let body = |inst: &mut Inst<M>| {
        each!(&*inst, |i| i.trace(format_args!("fmi3EnterEventMode()")));
        match inst {
            Inst::Me(i) => i.enter_event_mode(C, MeState::EventMode),
            // eventModeUsed = false: refused with the reason.
            Inst::Cs(i) => refuse(i, C),
        }
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; the six out-pointers writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn update_discrete_states<M: Model>(
    c: fmi3Instance,
    discrete_states_need_update: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    nominals_changed: *mut fmi3Boolean,
    values_changed: *mut fmi3Boolean,
    next_event_time_defined: *mut fmi3Boolean,
    next_event_time: *mut fmi3Float64,
) -> fmi3Status {
    const C: Call = Call::UpdateDiscreteStates;
    let body = |inst: &mut Inst<M>| {
        let inst = match inst {
            Inst::Me(i) => i,
            Inst::Cs(i) => {
                i.trace(format_args!("fmi3UpdateDiscreteStates(…)"));
                return refuse(i, C);
            }
        };
        inst.trace(format_args!("fmi3UpdateDiscreteStates()"));
        if let Err(s) = inst.begin(C) {
            return s;
        }
        if discrete_states_need_update.is_null()
            || terminate_simulation.is_null()
            || nominals_changed.is_null()
            || values_changed.is_null()
            || next_event_time_defined.is_null()
            || next_event_time.is_null()
        {
            return inst.bad_argument(C, format_args!("discreteStatesNeedUpdate, terminateSimulation, nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged, nextEventTimeDefined and nextEventTime must not be NULL"));
        }
        match inst.update_discrete_states(C) {
            Ok(u) => {
                // SAFETY: non-NULL (checked) pointers to the importer's variables.
                unsafe {
                    *discrete_states_need_update = fmi3Boolean::from(u.again);
                    *terminate_simulation = fmi3Boolean::from(u.terminate);
                    *nominals_changed = fmi3Boolean::from(u.nominals_changed);
                    *values_changed = fmi3Boolean::from(u.states_changed);
                    *next_event_time_defined = fmi3Boolean::from(u.next_time.is_some());
                    // The standard leaves nextEventTime unspecified when not defined; 0
                    // rather than a stale value.
                    *next_event_time = u.next_time.unwrap_or(0.0);
                }
                inst.trace(format_args!(
                    "fmi3UpdateDiscreteStates: discreteStatesNeedUpdate={}, terminateSimulation={}, nominalsOfContinuousStatesChanged={}, valuesOfContinuousStatesChanged={}, nextEventTime={:?}",
                    u.again, u.terminate, u.nominals_changed, u.states_changed, u.next_time
                ));
                Status::Ok
            }
            Err(s) => s,
        }
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

// ------------------------------------------------------------------ model exchange

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`.
pub unsafe fn enter_continuous_time_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    const C: Call = Call::EnterContinuousTimeMode;
    let body = |inst: &mut Inst<M>| {
        each!(&*inst, |i| i
            .trace(format_args!("fmi3EnterContinuousTimeMode()")));
        match inst {
            Inst::Me(i) => i.enter_continuous_time_mode(C, MeState::ContinuousTimeMode),
            // Not of the Co-Simulation interface.
            Inst::Cs(i) => refuse(i, C),
        }
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; both out-pointers writable.
pub unsafe fn completed_integrator_step<M: Model>(
    c: fmi3Instance,
    no_set_prior: fmi3Boolean,
    enter_event_mode: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
) -> fmi3Status {
    const C: Call = Call::CompletedIntegratorStep;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            inst.trace(format_args!(
                "fmi3CompletedIntegratorStep(noSetFMUStatePriorToCurrentPoint={no_set_prior})"
            ));
            if let Err(s) = inst.begin(C) {
                return s;
            }
            if enter_event_mode.is_null() || terminate_simulation.is_null() {
                return inst.bad_argument(
                    C,
                    format_args!("enterEventMode and terminateSimulation must not be NULL"),
                );
            }
            match inst.completed_integrator_step(C) {
                Ok(event) => {
                    // SAFETY: non-NULL (checked) pointers to the importer's variables. The
                    // model never asks to end the simulation here (an error is fmi3Error).
                    unsafe {
                        *enter_event_mode = fmi3Boolean::from(event);
                        *terminate_simulation = fmi3False;
                    }
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`.
pub unsafe fn set_time<M: Model>(c: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    const C: Call = Call::SetTime;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            inst.trace(format_args!("fmi3SetTime(time={time})"));
            inst.set_time(C, time)
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; `x` holds `nx` elements.
pub unsafe fn set_continuous_states<M: Model>(
    c: fmi3Instance,
    x: *const fmi3Float64,
    nx: usize,
) -> fmi3Status {
    const C: Call = Call::SetContinuousStates;
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            // SAFETY: the importer passes nx elements (NULL checked).
            let Some(states) = (unsafe { slice(x, nx) }) else {
                inst.trace(format_args!(
                    "fmi3SetContinuousStates(nContinuousStates={nx})"
                ));
                return inst.bad_argument(
                    C,
                    format_args!("continuousStates is NULL with nContinuousStates = {nx}"),
                );
            };
            inst.trace(format_args!(
                "fmi3SetContinuousStates(continuousStates={}, nContinuousStates={nx})",
                List(states)
            ));
            inst.set_continuous_states(C, states)
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, C, body) }
}

/// Which of the model's vectors a getter reads.
#[derive(Clone, Copy)]
enum Vector {
    States,
    Nominals,
    Derivatives,
    Indicators,
}

/// The four vector getters: trace, NULL check, then the instance's read (state and length
/// checks, values).
///
/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; `out` holds `n` writable elements.
unsafe fn get_vector<M: Model>(
    c: fmi3Instance,
    call: Call,
    (vector, arg, count): (Vector, &str, &str),
    out: *mut fmi3Float64,
    n: usize,
) -> fmi3Status {
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            inst.trace(format_args!("{}({count}={n})", call.function()));
            // SAFETY: the importer passes n writable elements (NULL checked).
            let Some(out) = (unsafe { slice_mut(out, n) }) else {
                return inst.bad_argument(call, format_args!("{arg} is NULL with {count} = {n}"));
            };
            let status = match vector {
                Vector::States => inst.get_continuous_states(call, out),
                Vector::Nominals => inst.get_nominals(call, out),
                Vector::Derivatives => inst.get_derivatives(call, out),
                Vector::Indicators => inst.get_event_indicators(call, out),
            };
            if status == Status::Ok {
                inst.trace(format_args!("{}: {arg}={}", call.function(), List(out)));
            }
            status
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, call, body) }
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; `x` holds `nx` writable elements.
pub unsafe fn get_continuous_states<M: Model>(
    c: fmi3Instance,
    x: *mut fmi3Float64,
    nx: usize,
) -> fmi3Status {
    const C: Call = Call::GetContinuousStates;
    let what = (Vector::States, "continuousStates", "nContinuousStates");
    // SAFETY: forwarded FMI contract.
    unsafe { get_vector::<M>(c, C, what, x, nx) }
}

/// # Safety
/// As [`get_continuous_states`].
pub unsafe fn get_nominals_of_continuous_states<M: Model>(
    c: fmi3Instance,
    x: *mut fmi3Float64,
    nx: usize,
) -> fmi3Status {
    const C: Call = Call::GetNominalsOfContinuousStates;
    let what = (Vector::Nominals, "nominals", "nContinuousStates");
    // SAFETY: forwarded FMI contract.
    unsafe { get_vector::<M>(c, C, what, x, nx) }
}

/// # Safety
/// As [`get_continuous_states`].
pub unsafe fn get_continuous_state_derivatives<M: Model>(
    c: fmi3Instance,
    dx: *mut fmi3Float64,
    nx: usize,
) -> fmi3Status {
    const C: Call = Call::GetContinuousStateDerivatives;
    let what = (Vector::Derivatives, "derivatives", "nContinuousStates");
    // SAFETY: forwarded FMI contract.
    unsafe { get_vector::<M>(c, C, what, dx, nx) }
}

/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; `z` holds `nz` writable elements.
pub unsafe fn get_event_indicators<M: Model>(
    c: fmi3Instance,
    z: *mut fmi3Float64,
    nz: usize,
) -> fmi3Status {
    const C: Call = Call::GetEventIndicators;
    let what = (Vector::Indicators, "eventIndicators", "nEventIndicators");
    // SAFETY: forwarded FMI contract.
    unsafe { get_vector::<M>(c, C, what, z, nz) }
}

/// `fmi3GetNumberOfContinuousStates` (`states`) and `fmi3GetNumberOfEventIndicators`: the
/// model's sizes (`MeShape`).
///
/// # Safety
/// FMI contract: `c` from `fmi3Instantiate*`; `n` writable.
pub unsafe fn get_number_of<M: Model>(c: fmi3Instance, call: Call, n: *mut usize) -> fmi3Status {
    let states = matches!(call, Call::GetNumberOfContinuousStates);
    let arg = if states {
        "nContinuousStates"
    } else {
        "nEventIndicators"
    };
    let body = |inst: &mut Inst<M>| {
        each!(inst, |inst| {
            inst.trace(format_args!("{}()", call.function()));
            if let Err(s) = inst.begin(call) {
                return s;
            }
            if n.is_null() {
                return inst.bad_argument(call, format_args!("{arg} must not be NULL"));
            }
            // An ME instance exists only for a model with a shape (instantiation checks it).
            let shape = M::description()
                .model_exchange
                .unwrap_or(fmu_core::MeShape {
                    continuous_states: 0,
                    event_indicators: 0,
                });
            let value = if states {
                shape.continuous_states
            } else {
                shape.event_indicators
            };
            // SAFETY: non-NULL (checked) pointer to the importer's variable.
            unsafe { *n = value };
            inst.trace(format_args!("{}: {arg}={value}", call.function()));
            Status::Ok
        })
    };
    // SAFETY: `c` per the FMI contract.
    unsafe { with_instance::<M>(c, call, body) }
}

/// Exports every FMI 3.0 function for one model type: `#[no_mangle]` wrappers around this
/// module's functions (in a module `fmi3`, re-exported), each assigned to its type in
/// [`abi`](crate::abi) so the compiler checks its signature. The functions of interfaces
/// and capabilities the FMU does not provide are exported too and refuse with the reason
/// (`Fmi3State::refusal`). The model type is resolved in the invoking module.
///
/// ```ignore
/// fmu_fmi3::export_fmi3!(MyModel);
/// ```
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        /// The exported FMI 3.0 functions of this model.
        #[allow(non_snake_case, unused_imports, clippy::too_many_arguments)]
        pub mod fmi3 {
            use super::*;
            use $crate::abi::*;
            use $crate::call::Call;
            type M = $model;

            /// `fmi3GetVersion`: "3.0".
            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const ::std::ffi::c_char {
                $crate::ffi::get_version()
            }
            const _: fmi3GetVersionFn = fmi3GetVersion;

            /// `fmi3SetDebugLogging`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                instance: fmi3Instance,
                loggingOn: fmi3Boolean,
                nCategories: usize,
                categories: *const fmi3String,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::set_debug_logging::<M>(
                        instance,
                        loggingOn,
                        nCategories,
                        categories,
                    )
                }
            }
            const _: fmi3SetDebugLoggingFn = fmi3SetDebugLogging;

            /// `fmi3InstantiateModelExchange`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
            ) -> fmi3Instance {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::instantiate_model_exchange::<M>(
                        instanceName,
                        instantiationToken,
                        resourcePath,
                        visible,
                        loggingOn,
                        instanceEnvironment,
                        logMessage,
                    )
                }
            }
            const _: fmi3InstantiateModelExchangeFn = fmi3InstantiateModelExchange;

            /// `fmi3InstantiateCoSimulation`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                eventModeUsed: fmi3Boolean,
                earlyReturnAllowed: fmi3Boolean,
                requiredIntermediateVariables: *const fmi3ValueReference,
                nRequiredIntermediateVariables: usize,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
                intermediateUpdate: fmi3IntermediateUpdateCallback,
            ) -> fmi3Instance {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::instantiate_co_simulation::<M>(
                        instanceName,
                        instantiationToken,
                        resourcePath,
                        visible,
                        loggingOn,
                        eventModeUsed,
                        earlyReturnAllowed,
                        requiredIntermediateVariables,
                        nRequiredIntermediateVariables,
                        instanceEnvironment,
                        logMessage,
                        intermediateUpdate,
                    )
                }
            }
            const _: fmi3InstantiateCoSimulationFn = fmi3InstantiateCoSimulation;

            /// `fmi3InstantiateScheduledExecution`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                _instanceName: fmi3String,
                _instantiationToken: fmi3String,
                _resourcePath: fmi3String,
                _visible: fmi3Boolean,
                _loggingOn: fmi3Boolean,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
                _clockUpdate: fmi3ClockUpdateCallback,
                _lockPreemption: fmi3LockPreemptionCallback,
                _unlockPreemption: fmi3UnlockPreemptionCallback,
            ) -> fmi3Instance {
                $crate::ffi::instantiate_other_interface::<M>(
                    "fmi3InstantiateScheduledExecution",
                    "Scheduled Execution",
                    instanceEnvironment,
                    logMessage,
                )
            }
            const _: fmi3InstantiateScheduledExecutionFn = fmi3InstantiateScheduledExecution;

            /// `fmi3FreeInstance`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::free_instance::<M>(instance) }
            }
            const _: fmi3FreeInstanceFn = fmi3FreeInstance;

            /// `fmi3EnterInitializationMode`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                instance: fmi3Instance,
                toleranceDefined: fmi3Boolean,
                tolerance: fmi3Float64,
                startTime: fmi3Float64,
                stopTimeDefined: fmi3Boolean,
                stopTime: fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::enter_initialization_mode::<M>(
                        instance,
                        toleranceDefined,
                        tolerance,
                        startTime,
                        stopTimeDefined,
                        stopTime,
                    )
                }
            }
            const _: fmi3EnterInitializationModeFn = fmi3EnterInitializationMode;

            /// `fmi3ExitInitializationMode`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::exit_initialization_mode::<M>(instance) }
            }
            const _: fmi3ExitInitializationModeFn = fmi3ExitInitializationMode;

            /// `fmi3EnterEventMode`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::enter_event_mode::<M>(instance) }
            }
            const _: fmi3EnterEventModeFn = fmi3EnterEventMode;

            /// `fmi3Terminate`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::terminate::<M>(instance) }
            }
            const _: fmi3TerminateFn = fmi3Terminate;

            /// `fmi3Reset`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::reset::<M>(instance) }
            }
            const _: fmi3ResetFn = fmi3Reset;

            /// `fmi3GetFloat32`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Float32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_absent::<M>(
                        instance,
                        Call::GetFloat32,
                        "Float32",
                        valueReferences,
                        nValueReferences,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            const _: fmi3GetFloat32Fn = fmi3GetFloat32;

            /// `fmi3GetFloat64`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Float64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_float64::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            const _: fmi3GetFloat64Fn = fmi3GetFloat64;

            /// `fmi3GetInt8`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int8,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_absent::<M>(
                        instance,
                        Call::GetInt8,
                        "Int8",
                        valueReferences,
                        nValueReferences,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            const _: fmi3GetInt8Fn = fmi3GetInt8;

            /// `fmi3GetUInt8`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt8,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_absent::<M>(
                        instance,
                        Call::GetUInt8,
                        "UInt8",
                        valueReferences,
                        nValueReferences,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            const _: fmi3GetUInt8Fn = fmi3GetUInt8;

            /// `fmi3GetInt16`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int16,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_absent::<M>(
                        instance,
                        Call::GetInt16,
                        "Int16",
                        valueReferences,
                        nValueReferences,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            const _: fmi3GetInt16Fn = fmi3GetInt16;

            /// `fmi3GetUInt16`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt16,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_absent::<M>(
                        instance,
                        Call::GetUInt16,
                        "UInt16",
                        valueReferences,
                        nValueReferences,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            const _: fmi3GetUInt16Fn = fmi3GetUInt16;

            /// `fmi3GetInt32`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_int32::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            const _: fmi3GetInt32Fn = fmi3GetInt32;

            /// `fmi3GetUInt32`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_absent::<M>(
                        instance,
                        Call::GetUInt32,
                        "UInt32",
                        valueReferences,
                        nValueReferences,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            const _: fmi3GetUInt32Fn = fmi3GetUInt32;

            /// `fmi3GetInt64`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_int64::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            const _: fmi3GetInt64Fn = fmi3GetInt64;

            /// `fmi3GetUInt64`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_absent::<M>(
                        instance,
                        Call::GetUInt64,
                        "UInt64",
                        valueReferences,
                        nValueReferences,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            const _: fmi3GetUInt64Fn = fmi3GetUInt64;

            /// `fmi3GetBoolean`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Boolean,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_boolean::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            const _: fmi3GetBooleanFn = fmi3GetBoolean;

            /// `fmi3GetString`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetString(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3String,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_string::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            const _: fmi3GetStringFn = fmi3GetString;

            /// `fmi3GetBinary`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                valueSizes: *mut usize,
                values: *mut fmi3Binary,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_absent::<M>(
                        instance,
                        Call::GetBinary,
                        "Binary",
                        valueReferences,
                        nValueReferences,
                        values.is_null() || valueSizes.is_null(),
                        nValues,
                    )
                }
            }
            const _: fmi3GetBinaryFn = fmi3GetBinary;

            /// `fmi3GetClock`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(
                instance: fmi3Instance,
                _valueReferences: *const fmi3ValueReference,
                _nValueReferences: usize,
                _values: *mut fmi3Clock,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::GetClock) }
            }
            const _: fmi3GetClockFn = fmi3GetClock;

            /// `fmi3SetFloat32`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Float32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::set_absent::<M>(
                        instance,
                        Call::SetFloat32,
                        "Float32",
                        valueReferences,
                        nValueReferences,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            const _: fmi3SetFloat32Fn = fmi3SetFloat32;

            /// `fmi3SetFloat64`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Float64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::set_float64::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            const _: fmi3SetFloat64Fn = fmi3SetFloat64;

            /// `fmi3SetInt8`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int8,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::set_absent::<M>(
                        instance,
                        Call::SetInt8,
                        "Int8",
                        valueReferences,
                        nValueReferences,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            const _: fmi3SetInt8Fn = fmi3SetInt8;

            /// `fmi3SetUInt8`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt8,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::set_absent::<M>(
                        instance,
                        Call::SetUInt8,
                        "UInt8",
                        valueReferences,
                        nValueReferences,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            const _: fmi3SetUInt8Fn = fmi3SetUInt8;

            /// `fmi3SetInt16`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int16,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::set_absent::<M>(
                        instance,
                        Call::SetInt16,
                        "Int16",
                        valueReferences,
                        nValueReferences,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            const _: fmi3SetInt16Fn = fmi3SetInt16;

            /// `fmi3SetUInt16`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt16,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::set_absent::<M>(
                        instance,
                        Call::SetUInt16,
                        "UInt16",
                        valueReferences,
                        nValueReferences,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            const _: fmi3SetUInt16Fn = fmi3SetUInt16;

            /// `fmi3SetInt32`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::set_int32::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            const _: fmi3SetInt32Fn = fmi3SetInt32;

            /// `fmi3SetUInt32`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt32,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::set_absent::<M>(
                        instance,
                        Call::SetUInt32,
                        "UInt32",
                        valueReferences,
                        nValueReferences,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            const _: fmi3SetUInt32Fn = fmi3SetUInt32;

            /// `fmi3SetInt64`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::set_int64::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            const _: fmi3SetInt64Fn = fmi3SetInt64;

            /// `fmi3SetUInt64`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt64,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::set_absent::<M>(
                        instance,
                        Call::SetUInt64,
                        "UInt64",
                        valueReferences,
                        nValueReferences,
                        values.is_null(),
                        nValues,
                    )
                }
            }
            const _: fmi3SetUInt64Fn = fmi3SetUInt64;

            /// `fmi3SetBoolean`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Boolean,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::set_boolean::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            const _: fmi3SetBooleanFn = fmi3SetBoolean;

            /// `fmi3SetString`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetString(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3String,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::set_string::<M>(
                        instance,
                        valueReferences,
                        nValueReferences,
                        values,
                        nValues,
                    )
                }
            }
            const _: fmi3SetStringFn = fmi3SetString;

            /// `fmi3SetBinary`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                valueSizes: *const usize,
                values: *const fmi3Binary,
                nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::set_absent::<M>(
                        instance,
                        Call::SetBinary,
                        "Binary",
                        valueReferences,
                        nValueReferences,
                        values.is_null() || valueSizes.is_null(),
                        nValues,
                    )
                }
            }
            const _: fmi3SetBinaryFn = fmi3SetBinary;

            /// `fmi3SetClock`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(
                instance: fmi3Instance,
                _valueReferences: *const fmi3ValueReference,
                _nValueReferences: usize,
                _values: *const fmi3Clock,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::SetClock) }
            }
            const _: fmi3SetClockFn = fmi3SetClock;

            /// `fmi3GetNumberOfVariableDependencies`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                instance: fmi3Instance,
                _valueReference: fmi3ValueReference,
                _nDependencies: *mut usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::unsupported::<M>(instance, Call::GetNumberOfVariableDependencies)
                }
            }
            const _: fmi3GetNumberOfVariableDependenciesFn = fmi3GetNumberOfVariableDependencies;

            /// `fmi3GetVariableDependencies`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                instance: fmi3Instance,
                _dependent: fmi3ValueReference,
                _elementIndicesOfDependent: *mut usize,
                _independents: *mut fmi3ValueReference,
                _elementIndicesOfIndependents: *mut usize,
                _dependencyKinds: *mut fmi3DependencyKind,
                _nDependencies: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::GetVariableDependencies) }
            }
            const _: fmi3GetVariableDependenciesFn = fmi3GetVariableDependencies;

            /// `fmi3GetFMUState`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(
                instance: fmi3Instance,
                FMUState: *mut fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::get_fmu_state::<M>(instance, FMUState) }
            }
            const _: fmi3GetFMUStateFn = fmi3GetFMUState;

            /// `fmi3SetFMUState`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::set_fmu_state::<M>(instance, FMUState) }
            }
            const _: fmi3SetFMUStateFn = fmi3SetFMUState;

            /// `fmi3FreeFMUState`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(
                instance: fmi3Instance,
                FMUState: *mut fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::free_fmu_state::<M>(instance, FMUState) }
            }
            const _: fmi3FreeFMUStateFn = fmi3FreeFMUState;

            /// `fmi3SerializedFMUStateSize`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
                size: *mut usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::serialized_fmu_state_size::<M>(instance, FMUState, size) }
            }
            const _: fmi3SerializedFMUStateSizeFn = fmi3SerializedFMUStateSize;

            /// `fmi3SerializeFMUState`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
                serializedState: *mut fmi3Byte,
                size: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::serialize_fmu_state::<M>(instance, FMUState, serializedState, size)
                }
            }
            const _: fmi3SerializeFMUStateFn = fmi3SerializeFMUState;

            /// `fmi3DeserializeFMUState`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                instance: fmi3Instance,
                serializedState: *const fmi3Byte,
                size: usize,
                FMUState: *mut fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::deserialize_fmu_state::<M>(
                        instance,
                        serializedState,
                        size,
                        FMUState,
                    )
                }
            }
            const _: fmi3DeserializeFMUStateFn = fmi3DeserializeFMUState;

            /// `fmi3GetDirectionalDerivative`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                instance: fmi3Instance,
                _unknowns: *const fmi3ValueReference,
                _nUnknowns: usize,
                _knowns: *const fmi3ValueReference,
                _nKnowns: usize,
                _seed: *const fmi3Float64,
                _nSeed: usize,
                _sensitivity: *mut fmi3Float64,
                _nSensitivity: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::GetDirectionalDerivative) }
            }
            const _: fmi3GetDirectionalDerivativeFn = fmi3GetDirectionalDerivative;

            /// `fmi3GetAdjointDerivative`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                instance: fmi3Instance,
                _unknowns: *const fmi3ValueReference,
                _nUnknowns: usize,
                _knowns: *const fmi3ValueReference,
                _nKnowns: usize,
                _seed: *const fmi3Float64,
                _nSeed: usize,
                _sensitivity: *mut fmi3Float64,
                _nSensitivity: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::GetAdjointDerivative) }
            }
            const _: fmi3GetAdjointDerivativeFn = fmi3GetAdjointDerivative;

            /// `fmi3EnterConfigurationMode`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::EnterConfigurationMode) }
            }
            const _: fmi3EnterConfigurationModeFn = fmi3EnterConfigurationMode;

            /// `fmi3ExitConfigurationMode`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::ExitConfigurationMode) }
            }
            const _: fmi3ExitConfigurationModeFn = fmi3ExitConfigurationMode;

            /// `fmi3GetIntervalDecimal`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(
                instance: fmi3Instance,
                _valueReferences: *const fmi3ValueReference,
                _nValueReferences: usize,
                _intervals: *mut fmi3Float64,
                _qualifiers: *mut fmi3IntervalQualifier,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::GetIntervalDecimal) }
            }
            const _: fmi3GetIntervalDecimalFn = fmi3GetIntervalDecimal;

            /// `fmi3GetIntervalFraction`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(
                instance: fmi3Instance,
                _valueReferences: *const fmi3ValueReference,
                _nValueReferences: usize,
                _counters: *mut fmi3UInt64,
                _resolutions: *mut fmi3UInt64,
                _qualifiers: *mut fmi3IntervalQualifier,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::GetIntervalFraction) }
            }
            const _: fmi3GetIntervalFractionFn = fmi3GetIntervalFraction;

            /// `fmi3GetShiftDecimal`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(
                instance: fmi3Instance,
                _valueReferences: *const fmi3ValueReference,
                _nValueReferences: usize,
                _shifts: *mut fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::GetShiftDecimal) }
            }
            const _: fmi3GetShiftDecimalFn = fmi3GetShiftDecimal;

            /// `fmi3GetShiftFraction`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftFraction(
                instance: fmi3Instance,
                _valueReferences: *const fmi3ValueReference,
                _nValueReferences: usize,
                _counters: *mut fmi3UInt64,
                _resolutions: *mut fmi3UInt64,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::GetShiftFraction) }
            }
            const _: fmi3GetShiftFractionFn = fmi3GetShiftFraction;

            /// `fmi3SetIntervalDecimal`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(
                instance: fmi3Instance,
                _valueReferences: *const fmi3ValueReference,
                _nValueReferences: usize,
                _intervals: *const fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::SetIntervalDecimal) }
            }
            const _: fmi3SetIntervalDecimalFn = fmi3SetIntervalDecimal;

            /// `fmi3SetIntervalFraction`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(
                instance: fmi3Instance,
                _valueReferences: *const fmi3ValueReference,
                _nValueReferences: usize,
                _counters: *const fmi3UInt64,
                _resolutions: *const fmi3UInt64,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::SetIntervalFraction) }
            }
            const _: fmi3SetIntervalFractionFn = fmi3SetIntervalFraction;

            /// `fmi3SetShiftDecimal`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(
                instance: fmi3Instance,
                _valueReferences: *const fmi3ValueReference,
                _nValueReferences: usize,
                _shifts: *const fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::SetShiftDecimal) }
            }
            const _: fmi3SetShiftDecimalFn = fmi3SetShiftDecimal;

            /// `fmi3SetShiftFraction`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftFraction(
                instance: fmi3Instance,
                _valueReferences: *const fmi3ValueReference,
                _nValueReferences: usize,
                _counters: *const fmi3UInt64,
                _resolutions: *const fmi3UInt64,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::SetShiftFraction) }
            }
            const _: fmi3SetShiftFractionFn = fmi3SetShiftFraction;

            /// `fmi3EvaluateDiscreteStates`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::EvaluateDiscreteStates) }
            }
            const _: fmi3EvaluateDiscreteStatesFn = fmi3EvaluateDiscreteStates;

            /// `fmi3UpdateDiscreteStates`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                instance: fmi3Instance,
                discreteStatesNeedUpdate: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
                nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
                valuesOfContinuousStatesChanged: *mut fmi3Boolean,
                nextEventTimeDefined: *mut fmi3Boolean,
                nextEventTime: *mut fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::update_discrete_states::<M>(
                        instance,
                        discreteStatesNeedUpdate,
                        terminateSimulation,
                        nominalsOfContinuousStatesChanged,
                        valuesOfContinuousStatesChanged,
                        nextEventTimeDefined,
                        nextEventTime,
                    )
                }
            }
            const _: fmi3UpdateDiscreteStatesFn = fmi3UpdateDiscreteStates;

            /// `fmi3EnterContinuousTimeMode`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(
                instance: fmi3Instance,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::enter_continuous_time_mode::<M>(instance) }
            }
            const _: fmi3EnterContinuousTimeModeFn = fmi3EnterContinuousTimeMode;

            /// `fmi3CompletedIntegratorStep`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                instance: fmi3Instance,
                noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                enterEventMode: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::completed_integrator_step::<M>(
                        instance,
                        noSetFMUStatePriorToCurrentPoint,
                        enterEventMode,
                        terminateSimulation,
                    )
                }
            }
            const _: fmi3CompletedIntegratorStepFn = fmi3CompletedIntegratorStep;

            /// `fmi3SetTime`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetTime(
                instance: fmi3Instance,
                time: fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::set_time::<M>(instance, time) }
            }
            const _: fmi3SetTimeFn = fmi3SetTime;

            /// `fmi3SetContinuousStates`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetContinuousStates(
                instance: fmi3Instance,
                continuousStates: *const fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::set_continuous_states::<M>(
                        instance,
                        continuousStates,
                        nContinuousStates,
                    )
                }
            }
            const _: fmi3SetContinuousStatesFn = fmi3SetContinuousStates;

            /// `fmi3GetContinuousStateDerivatives`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
                instance: fmi3Instance,
                derivatives: *mut fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_continuous_state_derivatives::<M>(
                        instance,
                        derivatives,
                        nContinuousStates,
                    )
                }
            }
            const _: fmi3GetContinuousStateDerivativesFn = fmi3GetContinuousStateDerivatives;

            /// `fmi3GetEventIndicators`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetEventIndicators(
                instance: fmi3Instance,
                eventIndicators: *mut fmi3Float64,
                nEventIndicators: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_event_indicators::<M>(
                        instance,
                        eventIndicators,
                        nEventIndicators,
                    )
                }
            }
            const _: fmi3GetEventIndicatorsFn = fmi3GetEventIndicators;

            /// `fmi3GetContinuousStates`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStates(
                instance: fmi3Instance,
                continuousStates: *mut fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_continuous_states::<M>(
                        instance,
                        continuousStates,
                        nContinuousStates,
                    )
                }
            }
            const _: fmi3GetContinuousStatesFn = fmi3GetContinuousStates;

            /// `fmi3GetNominalsOfContinuousStates`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
                instance: fmi3Instance,
                nominals: *mut fmi3Float64,
                nContinuousStates: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_nominals_of_continuous_states::<M>(
                        instance,
                        nominals,
                        nContinuousStates,
                    )
                }
            }
            const _: fmi3GetNominalsOfContinuousStatesFn = fmi3GetNominalsOfContinuousStates;

            /// `fmi3GetNumberOfEventIndicators`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
                instance: fmi3Instance,
                nEventIndicators: *mut usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_number_of::<M>(
                        instance,
                        Call::GetNumberOfEventIndicators,
                        nEventIndicators,
                    )
                }
            }
            const _: fmi3GetNumberOfEventIndicatorsFn = fmi3GetNumberOfEventIndicators;

            /// `fmi3GetNumberOfContinuousStates`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
                instance: fmi3Instance,
                nContinuousStates: *mut usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::get_number_of::<M>(
                        instance,
                        Call::GetNumberOfContinuousStates,
                        nContinuousStates,
                    )
                }
            }
            const _: fmi3GetNumberOfContinuousStatesFn = fmi3GetNumberOfContinuousStates;

            /// `fmi3EnterStepMode`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::EnterStepMode) }
            }
            const _: fmi3EnterStepModeFn = fmi3EnterStepMode;

            /// `fmi3GetOutputDerivatives`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                instance: fmi3Instance,
                _valueReferences: *const fmi3ValueReference,
                _nValueReferences: usize,
                _orders: *const fmi3Int32,
                _values: *mut fmi3Float64,
                _nValues: usize,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::GetOutputDerivatives) }
            }
            const _: fmi3GetOutputDerivativesFn = fmi3GetOutputDerivatives;

            /// `fmi3DoStep`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                instance: fmi3Instance,
                currentCommunicationPoint: fmi3Float64,
                communicationStepSize: fmi3Float64,
                noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                eventHandlingNeeded: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
                earlyReturn: *mut fmi3Boolean,
                lastSuccessfulTime: *mut fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe {
                    $crate::ffi::do_step::<M>(
                        instance,
                        currentCommunicationPoint,
                        communicationStepSize,
                        noSetFMUStatePriorToCurrentPoint,
                        eventHandlingNeeded,
                        terminateSimulation,
                        earlyReturn,
                        lastSuccessfulTime,
                    )
                }
            }
            const _: fmi3DoStepFn = fmi3DoStep;

            /// `fmi3ActivateModelPartition`.
            ///
            /// # Safety
            /// The FMI 3.0 contract of this function.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(
                instance: fmi3Instance,
                _clockReference: fmi3ValueReference,
                _activationTime: fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: the importer's FMI contract, forwarded unchanged.
                unsafe { $crate::ffi::unsupported::<M>(instance, Call::ActivateModelPartition) }
            }
            const _: fmi3ActivateModelPartitionFn = fmi3ActivateModelPartition;
        }
        pub use fmi3::*;
    };
}
