//! One FMU instance over a front-end's state machine: everything FMI 2.0 and 3.0,
//! Co-Simulation and Model Exchange do alike (state checks against the front-end's table,
//! Get/Set with the value policy, the experiment clock, Co-Simulation steps, reset, FMU
//! states and their serialization). Every operation logs why whenever it does not return
//! `Ok`; an error enters the front-end's error state.

use crate::log::{Category, Logger};
use crate::rules::{self, Phase, Verdict};
use crate::snapshot::{self, Frame};
use crate::variables::{Causality, Description, VarDef, VarType};
use crate::{EventUpdate, MeShape, Model, ModelError, Severity, Status};
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use std::fmt;
use std::path::PathBuf;

/// A front-end's state machine: its states, its calls, and the one table of which call is
/// legal in which state.
pub trait StateMachine:
    Copy + Eq + fmt::Debug + Serialize + DeserializeOwned + Send + 'static
{
    /// The front-end's functions (one variant per row of its table).
    type Call: Copy + fmt::Debug;
    const INITIAL: Self;
    const ERROR: Self;
    const FATAL: Self;
    /// Names the interface in serialized states ("fmi2-cs", "fmi3-cs", …).
    const INTERFACE: &'static str;
    /// Model Exchange: the standard's names of the state vector's length, of the indicator
    /// vector's length and of the state vector (for messages).
    /// Whether this is a Model Exchange state machine.
    const MODEL_EXCHANGE: bool = false;
    const STATE_COUNT: &'static str = "nx";
    const INDICATOR_COUNT: &'static str = "ni";
    const STATES: &'static str = "x";
    /// The table: the states in which `call` is legal.
    fn allowed(call: Self::Call) -> &'static [Self];
    /// The C name of `call` ("fmi2DoStep").
    fn function(call: Self::Call) -> &'static str;
    /// The state's name as the standard writes it.
    fn name(self) -> &'static str;
    /// Where the state is as far as the Set rules care.
    fn phase(self) -> Phase;
    /// Whether initialization mode has ended in this state (`None`: the state does not
    /// tell, e.g. Error).
    fn initialized(self) -> Option<bool>;
}

/// The experiment's clock (s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    pub start: f64,
    pub stop: Option<f64>,
    pub time: f64,
}

impl Clock {
    const RESET: Clock = Clock {
        start: 0.0,
        stop: None,
        time: 0.0,
    };
}

/// Everything an FMU state holds: the complete state of one instance. In memory `M` is the
/// model; serialized, its [`Model::Saved`] form.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Snapshot<M, S> {
    pub state: S,
    pub clock: Clock,
    pub dirty: bool,
    pub model: M,
}

impl<T, S: Copy> Snapshot<T, S> {
    /// The same instance with `model` in place of this one's.
    pub fn with_model<U>(&self, model: U) -> Snapshot<U, S> {
        Snapshot {
            state: self.state,
            clock: self.clock,
            dirty: self.dirty,
            model,
        }
    }
}

/// What a serialized FMU state says of its instance, for [`Model::restore`]; the layer has
/// checked it against its own rules before.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Restored {
    /// Where the state is in its life (its front-end state's phase).
    pub phase: Phase,
    /// Whether initialization mode had ended (`None`: the state does not tell, e.g. Error).
    pub initialized: Option<bool>,
    /// The instance's time and start time (s).
    pub time: f64,
    pub start_time: f64,
    /// Parameters or inputs were set since the model last initialized.
    pub dirty: bool,
    /// The state is of a Model Exchange instance (its time may lead the model's last event,
    /// and pass the stop time).
    pub model_exchange: bool,
}

/// Communication points may differ from the FMU's time by accumulated rounding only.
pub fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// One instance.
pub struct Instance<M: Model, S: StateMachine> {
    name: String,
    pub logger: Logger,
    logging_on_at_instantiation: bool,
    state: S,
    clock: Clock,
    /// Parameters or inputs changed since the model last initialized.
    dirty: bool,
    /// The model as instantiated (start values applied): reset goes back to a copy.
    pristine: M,
    model: M,
    /// The unpacked resources folder (not part of an FMU state: it belongs to this process).
    resources: PathBuf,
    /// Model Exchange: the earliest time continuous time may be set back to (the last event,
    /// or the time of a restored FMU state, after which the importer's solver restarts).
    /// Not part of an FMU state.
    earliest: f64,
}

impl<M: Model, S: StateMachine> fmt::Debug for Instance<M, S> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Instance")
            .field("name", &self.name)
            .field("state", &self.state)
            .field("clock", &self.clock)
            .finish()
    }
}

fn report_to(logger: &Logger, severity: Severity, args: fmt::Arguments<'_>) {
    match severity {
        Severity::Event => logger.log(Status::Ok, Category::Events, args),
        Severity::Warning => logger.status(Status::Warning, args),
    }
}

impl<M: Model, S: StateMachine> Instance<M, S> {
    /// A fresh instance in the front-end's initial state; applies the table's start values.
    pub fn new(
        name: String,
        mut model: M,
        resources: PathBuf,
        logger: Logger,
        logging_on: bool,
    ) -> Instance<M, S> {
        model.set_start_values();
        Instance {
            name,
            logger,
            logging_on_at_instantiation: logging_on,
            state: S::INITIAL,
            clock: Clock::RESET,
            dirty: true,
            pristine: model.clone(),
            model,
            resources,
            earliest: f64::NEG_INFINITY,
        }
    }

    fn description() -> &'static Description {
        M::description()
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn state(&self) -> S {
        self.state
    }

    /// Enters a state (the front-end's transitions).
    pub fn set_state(&mut self, state: S) {
        if self.state != S::FATAL {
            self.state = state;
        }
    }

    pub fn clock(&self) -> Clock {
        self.clock
    }

    pub fn model(&self) -> &M {
        &self.model
    }

    /// Logs an error and enters the error state (Fatal stays Fatal).
    pub fn fail(&mut self, args: fmt::Arguments<'_>) -> Status {
        self.logger.status(Status::Error, args);
        self.set_state(S::ERROR);
        Status::Error
    }

    /// Marks the instance as corrupted (a caught panic) and says why.
    pub fn fatal(&mut self, function: &str, what: &str) -> Status {
        self.state = S::FATAL;
        self.logger.status(
            Status::Fatal,
            format_args!("{function}: internal error, the instance is unusable: {what}"),
        );
        Status::Fatal
    }

    /// The per-call trace (category logCalls).
    pub fn trace(&self, args: fmt::Arguments<'_>) {
        self.logger.log(Status::Ok, Category::Calls, args);
    }

    /// Checks `call` against the front-end's table.
    pub fn begin(&mut self, call: S::Call) -> Result<(), Status> {
        if self.state == S::FATAL {
            let function = S::function(call);
            self.logger.status(
                Status::Fatal,
                format_args!("{function}: the instance is in state Fatal; no call is allowed"),
            );
            return Err(Status::Fatal);
        }
        let allowed = S::allowed(call);
        if allowed.contains(&self.state) {
            return Ok(());
        }
        let function = S::function(call);
        let state = self.state.name();
        let interface = S::INTERFACE;
        if allowed.is_empty() {
            return Err(self.fail(format_args!(
                "{function} is not a function of the {interface} interface of this instance"
            )));
        }
        let names: Vec<&str> = allowed.iter().map(|s| s.name()).collect();
        let names = names.join(", ");
        Err(self.fail(format_args!(
            "{function} is not allowed in state {state} (allowed in: {names})"
        )))
    }

    /// Logs an argument error (a NULL pointer and the like) and enters the error state.
    pub fn bad_argument(&mut self, call: S::Call, what: fmt::Arguments<'_>) -> Status {
        if self.state == S::FATAL {
            return Status::Fatal;
        }
        let function = S::function(call);
        self.fail(format_args!("{function}: {what}"))
    }

    /// A function the FMU does not support (its capability flag is false).
    pub fn unsupported(&mut self, call: S::Call, why: &str) -> Status {
        if self.state == S::FATAL {
            return Status::Fatal;
        }
        let function = S::function(call);
        self.fail(format_args!("{function} is not supported: {why}"))
    }

    // ------------------------------------------------------------------ logging

    pub fn set_debug_logging(&mut self, call: S::Call, on: bool, names: &[&str]) -> Status {
        if let Err(s) = self.begin(call) {
            return s;
        }
        match self.logger.configure(on, names) {
            Ok(()) => Status::Ok,
            Err(e) => {
                let function = S::function(call);
                let declared = self.logger.declared().join(", ");
                self.fail(format_args!(
                    "{function}: unknown log category {:?} (declared: {declared})",
                    e.0
                ))
            }
        }
    }

    // ------------------------------------------------------------------ experiment

    /// Checks and stores the experiment's start and stop time (FMI 2.0
    /// `fmi2SetupExperiment`, FMI 3.0 `fmi3EnterInitializationMode`).
    pub fn set_experiment(&mut self, call: S::Call, start: f64, stop: Option<f64>) -> Status {
        let function = S::function(call);
        if !start.is_finite() {
            return self.fail(format_args!(
                "{function}: startTime = {start} is not finite"
            ));
        }
        if start.abs() > M::MAX_TIME {
            let max = M::MAX_TIME;
            return self.fail(format_args!(
                "{function}: startTime = {start:e} s is outside [-{max:e}, {max:e}] s (the fixed-step grids cannot be resolved there)"
            ));
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return self.fail(format_args!(
                    "{function}: stopTime = {stop} must be finite and >= startTime = {start}"
                ));
            }
        }
        self.clock = Clock {
            start,
            stop,
            time: start,
        };
        self.dirty = true;
        Status::Ok
    }

    /// Initialization mode begins: the clock is at the start time.
    pub fn enter_initialization(&mut self, next: S) {
        self.clock.time = self.clock.start;
        self.dirty = true;
        self.set_state(next);
    }

    fn initialize_model(&mut self) -> Result<(), ModelError> {
        let (logger, model) = (&self.logger, &mut self.model);
        let mut report = |sev: Severity, args: fmt::Arguments<'_>| report_to(logger, sev, args);
        model.initialize(self.clock.start, &self.resources, &mut report)?;
        self.dirty = false;
        Ok(())
    }

    /// Initialization mode ends: the model computes its initial values; then `next`.
    pub fn exit_initialization(&mut self, call: S::Call, next: S) -> Status {
        if self.dirty {
            if let Err(e) = self.initialize_model() {
                let function = S::function(call);
                return self.fail(format_args!("{function}: {e}"));
            }
        }
        self.set_state(next);
        Status::Ok
    }

    /// Back to the freshly instantiated instance, logging configuration included.
    pub fn reset(&mut self) {
        self.model = self.pristine.clone();
        self.state = S::INITIAL;
        self.clock = Clock::RESET;
        self.dirty = true;
        self.logger
            .restore_initial(self.logging_on_at_instantiation);
    }

    // ------------------------------------------------------------------ variables

    /// The variable `vr`, if it is of one of the types `accepts`. The found case is inlined
    /// into the Get/Set loops (it runs once per value); the failing one is out of line.
    #[inline(always)]
    fn variable(
        &mut self,
        call: S::Call,
        vr: u32,
        accepts: &[VarType],
        type_name: &str,
    ) -> Result<&'static VarDef, Status> {
        match Self::description().lookup(vr) {
            Some(v) if accepts.contains(&v.ty) => Ok(v),
            _ => Err(self.bad_variable(call, vr, type_name)),
        }
    }

    /// The failure of [`Self::variable`]: logged, with the status it returns.
    #[cold]
    #[inline(never)]
    fn bad_variable(&mut self, call: S::Call, vr: u32, type_name: &str) -> Status {
        let function = S::function(call);
        match Self::description().lookup(vr) {
            None => self.fail(format_args!("{function}: unknown value reference {vr}")),
            // Found, so not of an accepted type.
            Some(v) => self.fail(format_args!(
                "{function}: value reference {vr} is {} of type {:?}, not {type_name}",
                v.name, v.ty
            )),
        }
    }

    /// State check, and the values a getter must see: in initialization mode the model's
    /// initial values brought up to date with what was set, in Model Exchange's modes the
    /// outputs of the current time, states and inputs.
    fn before_get(&mut self, call: S::Call) -> Result<(), Status> {
        self.begin(call)?;
        let refreshed = match self.state.phase() {
            Phase::Initialization if self.dirty => self.initialize_model(),
            // Model Exchange: the values of the current time, states and inputs.
            Phase::Event | Phase::ContinuousTime => self.model.update_outputs(),
            _ => Ok(()),
        };
        refreshed.map_err(|e| {
            let function = S::function(call);
            self.fail(format_args!("{function}: {e}"))
        })
    }

    /// Reads `vrs` of the types `accepts` (`type_name` for messages) with the bindings'
    /// getter `bound`, handing each value to `write(index, value)`; the independent variable
    /// is read with `independent` from the clock's time.
    ///
    /// `exact`: `bound` answers for variables of the accepted types only (the bindings'
    /// getter of a type serves every bound variable of it), so a value it gives needs no
    /// lookup in the table. The lookup is what a miss needs: to tell an unknown reference,
    /// one of another type, the independent variable and a missing binding apart.
    pub fn get<T>(
        &mut self,
        call: S::Call,
        types: (&[VarType], &str),
        vrs: &[u32],
        bound: (bool, impl Fn(&M, u32) -> Option<T>),
        independent: impl Fn(f64) -> Option<T>,
        write: impl FnMut(usize, T),
    ) -> Status {
        match self.before_get(call) {
            Ok(()) => self.read(call, types, vrs, bound, independent, write),
            Err(s) => s,
        }
    }

    /// [`Self::get`] once the call has passed [`Self::before_get`].
    fn read<T>(
        &mut self,
        call: S::Call,
        (accepts, type_name): (&[VarType], &str),
        vrs: &[u32],
        (exact, bound): (bool, impl Fn(&M, u32) -> Option<T>),
        independent: impl Fn(f64) -> Option<T>,
        mut write: impl FnMut(usize, T),
    ) -> Status {
        for (i, &vr) in vrs.iter().enumerate() {
            if exact {
                if let Some(x) = bound(&self.model, vr) {
                    write(i, x);
                    continue;
                }
            }
            let v = match self.variable(call, vr, accepts, type_name) {
                Ok(v) => v,
                Err(s) => return s,
            };
            let value = match v.causality {
                Causality::Independent => independent(self.clock.time),
                _ if exact => None,
                _ => bound(&self.model, vr),
            };
            match value {
                Some(x) => write(i, x),
                None => {
                    let function = S::function(call);
                    return self.fail(format_args!(
                        "{function}: {} (value reference {vr}) has no value binding",
                        v.name
                    ));
                }
            }
        }
        Status::Ok
    }

    /// Reads Real variables into `out` (as long as `vrs`; the independent variable from
    /// the clock).
    pub fn get_real(&mut self, call: S::Call, vrs: &[u32], out: &mut [f64]) -> Status {
        if let Err(s) = self.before_get(call) {
            return s;
        }
        // The bindings serve every bound Real variable, in one loop; `read` the rest (the
        // clock's time, or an error to report) from where they stopped.
        let done = self.model.get_reals(vrs, out);
        if done == vrs.len() {
            return Status::Ok;
        }
        let types: (&[VarType], &str) = (&[VarType::Real], "Real");
        let bound = (true, M::get_real);
        let rest = &mut out[done..];
        self.read(call, types, &vrs[done..], bound, Some, |i, x| rest[i] = x)
    }

    /// Reads Integer (and, if `accepts` says so, Enumeration) variables.
    pub fn get_integer(
        &mut self,
        call: S::Call,
        types: (&[VarType], &str),
        vrs: &[u32],
        write: impl FnMut(usize, i32),
    ) -> Status {
        // The bindings' integer getter serves Integer and Enumeration variables alike.
        let exact = [VarType::Integer, VarType::Enumeration]
            .iter()
            .all(|t| types.0.contains(t));
        let bound = (exact, M::get_integer);
        self.get(call, types, vrs, bound, |_| None, write)
    }

    pub fn get_boolean(
        &mut self,
        call: S::Call,
        vrs: &[u32],
        write: impl FnMut(usize, bool),
    ) -> Status {
        let types: (&[VarType], &str) = (&[VarType::Boolean], "Boolean");
        let bound = (true, M::get_boolean);
        self.get(call, types, vrs, bound, |_| None, write)
    }

    /// Reads String variables; `write` gets each value while it is borrowed from the model.
    pub fn get_string(
        &mut self,
        call: S::Call,
        vrs: &[u32],
        mut write: impl FnMut(usize, &str),
    ) -> Status {
        if let Err(s) = self.before_get(call) {
            return s;
        }
        for (i, &vr) in vrs.iter().enumerate() {
            let v = match self.variable(call, vr, &[VarType::String], "String") {
                Ok(v) => v,
                Err(s) => return s,
            };
            match self.model.get_string(vr) {
                Some(x) => write(i, x),
                None => {
                    let function = S::function(call);
                    return self.fail(format_args!(
                        "{function}: {} (value reference {vr}) has no value binding",
                        v.name
                    ));
                }
            }
        }
        Status::Ok
    }

    /// Whether `v` may be set now; logs why not.
    fn check_settable(&mut self, call: S::Call, v: &VarDef) -> Result<(), Status> {
        match rules::settable(v, self.state.phase()) {
            Ok(()) => Ok(()),
            Err(why) => {
                let function = S::function(call);
                let state = self.state.name();
                Err(self.fail(format_args!(
                    "{function}: cannot set {}: {} (state is {state})",
                    v.name,
                    why.reason()
                )))
            }
        }
    }

    /// The value policy for one number; `Some(value to take)` or `None` (refused), with the
    /// status folded into `worst`.
    fn admit(&self, call: S::Call, v: &VarDef, value: f64, worst: &mut Status) -> Option<f64> {
        let function = S::function(call);
        let name = v.name;
        let (lo, hi) = rules::bounds(v);
        let (status, taken) = match rules::check_value(v, value) {
            Verdict::Take => return Some(value),
            Verdict::Clamp(c) => {
                self.logger.status(
                    Status::Warning,
                    format_args!(
                        "{function}: {name} = {value} is outside [{lo}, {hi}]; clamped to {c}"
                    ),
                );
                (Status::Warning, Some(c))
            }
            Verdict::OutOfRange => {
                self.logger.status(
                    Status::Discard,
                    format_args!(
                        "{function}: {name} = {value} is outside [{lo}, {hi}]; value not taken"
                    ),
                );
                (Status::Discard, None)
            }
            Verdict::NotFinite => {
                self.logger.status(
                    Status::Discard,
                    format_args!("{function}: {name} = {value} is not finite; value not taken"),
                );
                (Status::Discard, None)
            }
        };
        *worst = (*worst).max(status);
        taken
    }

    /// Sets `vrs` of the types `accepts`. `value(i)` is the i-th value; `number` gives the
    /// number the value policy checks (None for Boolean and String); `store` writes an
    /// admitted value (the policy's result, for numbers) into the model.
    fn set<T: Copy>(
        &mut self,
        call: S::Call,
        (accepts, type_name): (&[VarType], &str),
        vrs: &[u32],
        value: impl Fn(usize) -> T,
        number: impl Fn(T) -> Option<f64>,
        store: impl Fn(&mut M, u32, T, f64) -> bool,
    ) -> Status {
        if let Err(s) = self.begin(call) {
            return s;
        }
        let mut worst = Status::Ok;
        for (i, &vr) in vrs.iter().enumerate() {
            let v = match self.variable(call, vr, accepts, type_name) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(s) = self.check_settable(call, v) {
                return s;
            }
            let raw = value(i);
            let admitted = match number(raw) {
                Some(x) => match self.admit(call, v, x, &mut worst) {
                    Some(taken) => taken,
                    None => continue,
                },
                None => f64::NAN,
            };
            if !store(&mut self.model, vr, raw, admitted) {
                let function = S::function(call);
                return self.fail(format_args!("{function}: {} has no value binding", v.name));
            }
            self.dirty = true;
        }
        worst
    }

    pub fn set_real(&mut self, call: S::Call, vrs: &[u32], value: impl Fn(usize) -> f64) -> Status {
        let types: (&[VarType], &str) = (&[VarType::Real], "Real");
        self.set(call, types, vrs, value, Some, |m, vr, _, x| {
            m.set_real(vr, x)
        })
    }

    /// Integer (and Enumeration, per `types`) values; never clamped. Their range is at most
    /// that of an `i32` ([`rules::bounds`]), so an admitted value always fits.
    pub fn set_integer(
        &mut self,
        call: S::Call,
        types: (&[VarType], &str),
        vrs: &[u32],
        value: impl Fn(usize) -> i64,
    ) -> Status {
        let store = |m: &mut M, vr, _, x: f64| m.set_integer(vr, x as i32);
        self.set(call, types, vrs, value, |x| Some(x as f64), store)
    }

    pub fn set_boolean(
        &mut self,
        call: S::Call,
        vrs: &[u32],
        value: impl Fn(usize) -> bool,
    ) -> Status {
        let types: (&[VarType], &str) = (&[VarType::Boolean], "Boolean");
        self.set(
            call,
            types,
            vrs,
            value,
            |_| None,
            |m, vr, x, _| m.set_boolean(vr, x),
        )
    }

    /// String values: `value(i)` is `None` for a NULL string (an error).
    pub fn set_string<'s>(
        &mut self,
        call: S::Call,
        vrs: &[u32],
        value: impl Fn(usize) -> Option<&'s str>,
    ) -> Status {
        if let Some(i) = (0..vrs.len()).find(|&i| value(i).is_none()) {
            if let Err(s) = self.begin(call) {
                return s;
            }
            return self.bad_argument(call, format_args!("value[{i}] is NULL or not UTF-8"));
        }
        let types: (&[VarType], &str) = (&[VarType::String], "String");
        let value = |i| value(i).unwrap_or_default();
        self.set(
            call,
            types,
            vrs,
            value,
            |_| None,
            |m, vr, x, _| m.set_string(vr, x),
        )
    }

    // ------------------------------------------------------------------ Co-Simulation

    /// A Co-Simulation step from `t` by `h`: `t` must be the instance's time (to rounding),
    /// `h` positive, the end within the model's time range and the declared stop time.
    pub fn do_step(&mut self, call: S::Call, t: f64, h: f64) -> Status {
        let function = S::function(call);
        let now = self.clock.time;
        if !t.is_finite() || (t - now).abs() > time_tolerance(now) {
            return self.fail(format_args!(
                "{function}: currentCommunicationPoint = {t} does not match the FMU's time {now}"
            ));
        }
        if !(h.is_finite() && h > 0.0) {
            return self.fail(format_args!(
                "{function}: communicationStepSize = {h} must be finite and > 0"
            ));
        }
        let end = t + h;
        if end.abs() > M::MAX_TIME {
            let max = M::MAX_TIME;
            return self.fail(format_args!(
                "{function}: the step to {end:e} s leaves the time range [-{max:e}, {max:e}] s"
            ));
        }
        if let Some(stop) = self.clock.stop {
            if end > stop + time_tolerance(stop) {
                return self.fail(format_args!(
                    "{function}: the step to {end} goes past the declared stopTime {stop}"
                ));
            }
        }
        let (logger, model) = (&self.logger, &mut self.model);
        let mut report = |sev: Severity, args: fmt::Arguments<'_>| report_to(logger, sev, args);
        // The model's time is ours: advance from our clock, not the master's rounding of it.
        match model.do_step(now, end - now, &mut report) {
            Ok(()) => {
                self.clock.time = end;
                Status::Ok
            }
            Err(e) => self.fail(format_args!("{function}: step from t = {now} failed: {e}")),
        }
    }

    // ------------------------------------------------------------------ Model Exchange

    /// The model's Model Exchange vectors (`None`: it offers no Model Exchange).
    pub fn me_shape() -> Option<MeShape> {
        Self::description().model_exchange
    }

    fn shape(&self) -> MeShape {
        Self::me_shape().unwrap_or(MeShape {
            continuous_states: 0,
            event_indicators: 0,
        })
    }

    /// Checks a vector length against the model's (`what`: the front-end's argument name).
    fn check_len(
        &mut self,
        call: S::Call,
        what: &str,
        n: usize,
        want: usize,
    ) -> Result<(), Status> {
        if n == want {
            return Ok(());
        }
        let function = S::function(call);
        Err(self.fail(format_args!(
            "{function}: {what} = {n}, but the model has {want} (see the model description)"
        )))
    }

    /// `fmi2SetTime` / `fmi3SetTime`: finite, within the model's range, not before the last
    /// event (continuous time may go back within an integrator step for root finding, never
    /// past an event).
    pub fn set_time(&mut self, call: S::Call, t: f64) -> Status {
        if let Err(s) = self.begin(call) {
            return s;
        }
        let function = S::function(call);
        if !(t.is_finite() && t.abs() <= M::MAX_TIME) {
            let max = M::MAX_TIME;
            return self.fail(format_args!(
                "{function}: time = {t} s must be finite and within [-{max:e}, {max:e}] s"
            ));
        }
        let earliest = self.earliest.max(self.clock.start);
        if t < earliest - time_tolerance(earliest) {
            return self.fail(format_args!(
                "{function}: time = {t} s is before the last event at {earliest} s (time may not go back past an event)"
            ));
        }
        // Past the stop time is taken: a variable-step solver steps beyond its output time and
        // interpolates back (CVODE does), so it evaluates the model there.
        self.clock.time = t;
        self.model.set_time(t);
        Status::Ok
    }

    /// `fmi*SetContinuousStates`: exactly nx finite values. A NaN or infinite state (a
    /// diverging solver) is refused with Discard and the states are left as they were, so
    /// the solver may retry with a shorter step; so is a state the model cannot be in.
    pub fn set_continuous_states(&mut self, call: S::Call, x: &[f64]) -> Status {
        if let Err(s) = self.begin(call) {
            return s;
        }
        let nx = self.shape().continuous_states;
        if let Err(s) = self.check_len(call, S::STATE_COUNT, x.len(), nx) {
            return s;
        }
        let function = S::function(call);
        if let Some((i, v)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            self.logger.status(
                Status::Discard,
                format_args!(
                    "{function}: {}[{i}] = {v} is not finite; the states are not taken",
                    S::STATES
                ),
            );
            return Status::Discard;
        }
        match self.model.set_continuous_states(x) {
            Ok(()) => Status::Ok,
            Err(e) => {
                self.logger.status(
                    Status::Discard,
                    format_args!("{function}: {e}; the states are not taken"),
                );
                Status::Discard
            }
        }
    }

    /// Reads one of the model's vectors into `out` (length checked against `want`).
    fn me_read(
        &mut self,
        call: S::Call,
        (what, want): (&str, usize),
        out: &mut [f64],
        read: impl FnOnce(&mut M, &mut [f64]) -> Result<(), ModelError>,
    ) -> Status {
        if let Err(s) = self.begin(call) {
            return s;
        }
        // In initialization mode: the initial values brought up to date with what was set
        // (as a getter sees them).
        if self.state.phase() == Phase::Initialization && self.dirty {
            if let Err(e) = self.initialize_model() {
                let function = S::function(call);
                return self.fail(format_args!("{function}: {e}"));
            }
        }
        if let Err(s) = self.check_len(call, what, out.len(), want) {
            return s;
        }
        if let Err(e) = read(&mut self.model, out) {
            let function = S::function(call);
            let t = self.clock.time;
            return self.fail(format_args!("{function}: at t = {t} s: {e}"));
        }
        match out.iter().position(|v| !v.is_finite()) {
            None => Status::Ok,
            Some(i) => {
                let function = S::function(call);
                let (t, v) = (self.clock.time, out[i]);
                self.fail(format_args!(
                    "{function}: element {i} = {v} is not finite at t = {t} s (the states or inputs are outside what the model can integrate)"
                ))
            }
        }
    }

    pub fn get_continuous_states(&mut self, call: S::Call, out: &mut [f64]) -> Status {
        let nx = self.shape().continuous_states;
        self.me_read(call, (S::STATE_COUNT, nx), out, |m, x| {
            m.continuous_states(x);
            Ok(())
        })
    }

    pub fn get_nominals(&mut self, call: S::Call, out: &mut [f64]) -> Status {
        let nx = self.shape().continuous_states;
        self.me_read(call, (S::STATE_COUNT, nx), out, |m, x| {
            m.nominals(x);
            Ok(())
        })
    }

    pub fn get_derivatives(&mut self, call: S::Call, out: &mut [f64]) -> Status {
        let nx = self.shape().continuous_states;
        self.me_read(call, (S::STATE_COUNT, nx), out, |m, dx| m.derivatives(dx))
    }

    pub fn get_event_indicators(&mut self, call: S::Call, out: &mut [f64]) -> Status {
        let nz = self.shape().event_indicators;
        self.me_read(call, (S::INDICATOR_COUNT, nz), out, |m, z| {
            m.event_indicators(z)
        })
    }

    /// Initialization mode ends into Model Exchange's event mode at the start time.
    pub fn exit_initialization_me(&mut self, call: S::Call, next: S) -> Status {
        let status = self.exit_initialization(call, next);
        self.earliest = self.clock.time;
        status
    }

    /// Event mode begins at the current time (`next`: the front-end's event mode).
    pub fn enter_event_mode(&mut self, call: S::Call, next: S) -> Status {
        if let Err(s) = self.begin(call) {
            return s;
        }
        self.earliest = self.clock.time;
        self.set_state(next);
        Status::Ok
    }

    /// One round of the event iteration at the current time. The next time event, if any,
    /// lies after it.
    pub fn update_discrete_states(&mut self, call: S::Call) -> Result<EventUpdate, Status> {
        self.begin(call)?;
        let t = self.clock.time;
        let (logger, model) = (&self.logger, &mut self.model);
        let mut report = |sev: Severity, args: fmt::Arguments<'_>| report_to(logger, sev, args);
        let function = S::function(call);
        match model.update_discrete_states(t, &mut report) {
            Ok(u) => match u.next_time {
                Some(next) if !(next.is_finite() && next > t) => Err(self.fail(format_args!(
                    "{function}: the model's next time event {next} s does not follow t = {t} s"
                ))),
                _ => Ok(u),
            },
            Err(e) => Err(self.fail(format_args!("{function}: at t = {t} s: {e}"))),
        }
    }

    /// Continuous-time mode begins (`next`); time may not go back before now.
    pub fn enter_continuous_time_mode(&mut self, call: S::Call, next: S) -> Status {
        if let Err(s) = self.begin(call) {
            return s;
        }
        self.earliest = self.clock.time;
        self.set_state(next);
        Status::Ok
    }

    /// The importer completed an integrator step: whether event mode is needed now.
    pub fn completed_integrator_step(&mut self, call: S::Call) -> Result<bool, Status> {
        self.begin(call)?;
        let t = self.clock.time;
        self.model.completed_integrator_step(t).map_err(|e| {
            let function = S::function(call);
            self.fail(format_args!("{function}: at t = {t} s: {e}"))
        })
    }

    // ------------------------------------------------------------------ FMU state

    pub fn snapshot(&self) -> Snapshot<M, S> {
        Snapshot {
            state: self.state,
            clock: self.clock,
            dirty: self.dirty,
            model: self.model.clone(),
        }
    }

    /// Copies the instance into an existing snapshot (GetFMUState may reuse its argument).
    pub fn snapshot_into(&self, target: &mut Snapshot<M, S>) {
        target.state = self.state;
        target.clock = self.clock;
        target.dirty = self.dirty;
        target.model.clone_from(&self.model);
    }

    pub fn restore(&mut self, snap: &Snapshot<M, S>) {
        self.state = snap.state;
        self.clock = snap.clock;
        self.earliest = snap.clock.time;
        self.dirty = snap.dirty;
        self.model.clone_from(&snap.model);
    }

    fn frame() -> Frame<'static> {
        let d = Self::description();
        Frame {
            magic: &d.state_magic,
            interface: S::INTERFACE,
            token: d.instantiation_token,
        }
    }

    pub fn serialize(&mut self, call: S::Call, snap: &Snapshot<M, S>) -> Result<Vec<u8>, Status> {
        snapshot::encode(Self::frame(), &snap.with_model(snap.model.save())).map_err(|e| {
            let function = S::function(call);
            self.fail(format_args!("{function}: {e}"))
        })
    }

    /// Decodes and checks serialized bytes. Refused bytes leave the instance as it was (it
    /// logs the error but keeps its state).
    pub fn deserialize(&mut self, call: S::Call, bytes: &[u8]) -> Result<Snapshot<M, S>, Status> {
        let d = Self::description();
        let decoded =
            snapshot::decode::<Snapshot<M::Saved, S>>(Self::frame(), d.model_identifier, bytes)
                .map_err(|e| e.to_string())
                .and_then(|s| {
                    Self::restore_snapshot(s).map_err(|e| {
                        format!("serialized state is not a state this FMU can be in: {e}")
                    })
                });
        decoded.map_err(|why| {
            let function = S::function(call);
            self.logger
                .status(Status::Error, format_args!("{function}: {why}"));
            Status::Error
        })
    }

    /// A decoded snapshot, checked like an instance the FMU could be in: the layer's fields
    /// (state, clock, dirty), then the model ([`Model::restore`]), then every input and
    /// parameter within its declared range.
    fn restore_snapshot(saved: Snapshot<M::Saved, S>) -> Result<Snapshot<M, S>, String> {
        // Only a forged state can be Fatal (GetFMUState refuses that state).
        if saved.state == S::FATAL {
            return Err("state = Fatal: no FMU state may hold it".into());
        }
        let at = Restored {
            phase: saved.state.phase(),
            initialized: saved.state.initialized(),
            time: saved.clock.time,
            start_time: saved.clock.start,
            dirty: saved.dirty,
            model_exchange: S::MODEL_EXCHANGE,
        };
        check_clock(&at, saved.clock.stop, M::MAX_TIME, saved.state.name())?;
        let instance = saved.with_model(());
        let model = M::restore(saved.model, &at).map_err(|e| e.0)?;
        check_settable_values(&model)?;
        Ok(instance.with_model(model))
    }
}

/// The clock of a serialized state: times finite and within ±`max_time`, the stop time (if
/// any) not before the start, the time at the start before initialization ends and between
/// start and stop after (to the tolerance of a communication point), and an instantiated FMU
/// still to compute its initial values (dirty).
fn check_clock(at: &Restored, stop: Option<f64>, max_time: f64, state: &str) -> Result<(), String> {
    let (t0, t) = (at.start_time, at.time);
    let in_range = |x: f64| x.is_finite() && x.abs() <= max_time;
    if !in_range(t0) {
        return Err(format!(
            "start_time = {t0:e} s: must be finite and within ±{max_time:e} s"
        ));
    }
    if let Some(stop) = stop {
        if !(stop.is_finite() && stop >= t0) {
            return Err(format!(
                "stop_time = {stop:e} s: must be finite and >= start_time = {t0} s"
            ));
        }
    }
    let before_init = matches!(at.phase, Phase::Instantiated | Phase::Initialization);
    // Model Exchange takes times past the stop time (a variable-step solver evaluates there).
    let after_stop = !at.model_exchange && stop.is_some_and(|stop| t > stop + time_tolerance(stop));
    let ok = if before_init {
        t == t0
    } else {
        in_range(t) && t >= t0 - time_tolerance(t0) && !after_stop
    };
    if !ok {
        let rule = if before_init {
            format!("must be start_time = {t0} s in state {state}")
        } else {
            let stop = stop.map_or("none".to_string(), |s| format!("{s} s"));
            format!("must be finite and between start_time = {t0} s and stop_time = {stop}")
        };
        return Err(format!("time = {t} s: {rule}"));
    }
    if at.phase == Phase::Instantiated && !at.dirty {
        return Err(
            "dirty = false: an instantiated FMU has not computed its initial values yet".into(),
        );
    }
    Ok(())
}

/// Every input and parameter of a restored model holds a value a setter could have stored:
/// finite and within the declared [min, max].
fn check_settable_values<M: Model>(model: &M) -> Result<(), String> {
    let settable = M::description()
        .variables
        .iter()
        .filter(|v| matches!(v.causality, Causality::Input | Causality::Parameter));
    for v in settable {
        let value = match v.ty {
            VarType::Real => model.get_real(v.vr),
            VarType::Integer | VarType::Enumeration => model.get_integer(v.vr).map(f64::from),
            VarType::Boolean | VarType::String => continue,
        };
        let Some(value) = value else {
            return Err(format!("{} has no value binding", v.name));
        };
        if rules::check_value(v, value) != Verdict::Take {
            let (lo, hi) = rules::bounds(v);
            return Err(format!(
                "{} = {value}: must be finite and within [{lo}, {hi}]",
                v.name
            ));
        }
    }
    Ok(())
}
