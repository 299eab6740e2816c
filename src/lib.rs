//! HybridTransmission: the FMU of the intelligent hybrid transmission, on the FMI layer.
//!
//! This crate is the model's FMU and nothing FMI-specific: the type [`HybridTransmission`]
//! holds the parameters, inputs and outputs the variable table binds
//! (`modelDescription/variables.toml`), implements [`fmu_core::Model`] on the `model`
//! crate's [`System`], and the layer's macros export the FMI functions for it. The
//! bindings (value reference ↔ field) are generated from the table by `fmu_build`.

use fmu_core::instance::time_tolerance;
use fmu_core::rules::Phase;
use fmu_core::{
    Bindings, Causality, EventUpdate, Model, ModelError, Report, Restored, Severity, VarType,
};
use model::controller::ControllerEvent;
use model::plant::{Gear, ME_STATES};
use model::{Inputs, Outputs, Parameters, System, SystemData};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

include!(concat!(env!("OUT_DIR"), "/bindings.rs"));

fmu_fmi2::export_fmi2!(HybridTransmission);
fmu_fmi3::export_fmi3!(HybridTransmission);

/// Calculated parameters (the gear's Gain1–3), valid once initialized.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Calculated {
    pub k_sun: f64,
    pub k_ring: f64,
    pub k_idle: f64,
}

impl Calculated {
    const UNKNOWN: Calculated = Calculated {
        k_sun: f64::NAN,
        k_ring: f64::NAN,
        k_idle: f64::NAN,
    };

    fn of(gear: Gear) -> Calculated {
        let Gear {
            k_sun,
            k_ring,
            k_idle,
        } = gear;
        Calculated {
            k_sun,
            k_ring,
            k_idle,
        }
    }

    fn unknown(&self) -> bool {
        self.k_sun.is_nan() && self.k_ring.is_nan() && self.k_idle.is_nan()
    }
}

/// One instance of the FMU: what the variable table binds, and the model once initialized.
#[derive(Clone, Debug)]
pub struct HybridTransmission {
    pub params: Parameters,
    /// `controller.rulebase`: the rule base file (see [`rule_base_path`]).
    pub rulebase: String,
    pub inputs: Inputs,
    pub calculated: Calculated,
    pub outputs: Outputs,
    system: Option<System>,
}

/// A [`HybridTransmission`] in a serialized FMU state: the same fields, the model as its
/// state document, checked by [`Model::restore`].
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct HybridTransmissionData {
    pub params: Parameters,
    pub rulebase: String,
    pub inputs: Inputs,
    pub calculated: Calculated,
    pub outputs: Outputs,
    pub system: Option<SystemData>,
}

/// Where `controller.rulebase` points: a `file:` URI, an absolute path, or a path inside the
/// FMU's resources folder.
pub fn rule_base_path(value: &str, resources: &Path) -> Result<PathBuf, ModelError> {
    fmu_core::resources::parameter_file(value, resources)
        .map_err(|e| ModelError(format!("controller.rulebase {e}")))
}

/// Reads and checks the rule base `controller.rulebase` names.
fn load_rule_base(value: &str, resources: &Path) -> Result<fuzzy::RuleBase, ModelError> {
    let path = rule_base_path(value, resources)?;
    fuzzy::RuleBase::from_path(&path)
        .and_then(|rb| fuzzy::Engine::new(&rb).map(|_| rb))
        .map_err(|e| match e.kind() {
            // The I/O error names the path already.
            fuzzy::ErrorKind::Io => ModelError(format!("controller.rulebase = {value:?}: {e}")),
            _ => ModelError(format!(
                "controller.rulebase = {value:?} ({}): {e}",
                path.display()
            )),
        })
}

fn report_event(report: &mut Report<'_>, e: ControllerEvent) {
    let severity = if e.is_warning() {
        Severity::Warning
    } else {
        Severity::Event
    };
    report(severity, format_args!("{e}"));
}

impl HybridTransmission {
    /// The model, once initialized.
    pub fn system(&self) -> Option<&System> {
        self.system.as_ref()
    }

    /// The model, or the error of a Model Exchange call before it exists.
    fn built(&mut self) -> Result<&mut System, ModelError> {
        self.system
            .as_mut()
            .ok_or_else(|| ModelError("the model is not initialized".into()))
    }

    /// Model Exchange variable: continuous state `i` (NaN without a model).
    pub fn me_state(&self, i: usize) -> f64 {
        self.system.as_ref().map_or(f64::NAN, |s| s.me_states()[i])
    }

    /// Model Exchange variable: the derivative of state `i` at the current states and inputs.
    pub fn me_derivative(&self, i: usize) -> f64 {
        let inputs = &self.inputs;
        self.system
            .as_ref()
            .map_or(f64::NAN, |s| s.me_derivatives(inputs)[i])
    }

    /// Model Exchange variable: event indicator `i` at the current states and inputs.
    pub fn me_indicator(&self, i: usize) -> f64 {
        let inputs = &self.inputs;
        self.system
            .as_ref()
            .map_or(f64::NAN, |s| s.me_indicators(inputs)[i])
    }

    /// What a restored instance must agree with, given what its FMU state says (`at`).
    fn check_restored(&self, at: &Restored) -> Result<(), String> {
        match &self.system {
            Some(system) => self.check_with_model(system, at),
            None => self.check_without_model(at),
        }
    }

    /// No model: not yet built (the first getter in initialization mode builds it and clears
    /// dirty), or dropped by a failed step (state Error).
    fn check_without_model(&self, at: &Restored) -> Result<(), String> {
        match (at.phase, at.initialized) {
            (Phase::Instantiated, _) => self.check_never_built(),
            (Phase::Initialization, _) if at.dirty => self.check_never_built(),
            (_, None) => {
                let of_params = Gear::new(&self.params.plant.gear)
                    .is_ok_and(|g| Calculated::of(g) == self.calculated);
                if !(self.never_built() || of_params) {
                    return Err("calculated: the gear ratios must be NaN (no model was built) or those of the parameters".into());
                }
                self.check_outputs_finite()
            }
            _ => Err(format!(
                "system is absent, but in this state (initialized: {:?}, dirty = {}) the model is built",
                at.initialized, at.dirty
            )),
        }
    }

    fn check_with_model(&self, system: &System, at: &Restored) -> Result<(), String> {
        if at.phase == Phase::Instantiated {
            return Err("system is present: an instantiated FMU has no model yet".into());
        }
        if system.start_time() != at.start_time {
            return Err(format!(
                "system.start_time = {}: must be the FMU's start_time = {}",
                system.start_time(),
                at.start_time
            ));
        }
        // The model snaps a step's end onto its grid; a step that ends before the FMU's time
        // (a master's clock a rounding behind it) leaves the model where it was. In Model
        // Exchange the model's time is that of the last event, at or before the FMU's.
        let behind =
            at.time <= system.time() && system.time() - at.time <= time_tolerance(system.time());
        let since_event = exchange(at) && system.time() <= at.time + time_tolerance(at.time);
        if !(system.is_at(at.time) || behind || since_event) {
            return Err(format!(
                "system.time = {}: must be the FMU's time = {} s",
                system.time(),
                at.time
            ));
        }
        // Parameters change only before initialization ends; the model then catches up on
        // its next initialization (dirty).
        let may_lag = at.dirty && at.initialized != Some(true);
        let model = HybridTransmission {
            params: Parameters {
                plant: system.plant().params().clone(),
                controller: *system.controller().params(),
            },
            outputs: if exchange(at) {
                system.me_outputs(&self.inputs)
            } else {
                system.outputs()
            },
            ..self.clone()
        };
        if !may_lag && self.params != model.params {
            let name = first_difference(self, &model, Causality::Parameter);
            return Err(format!(
                "params: {} differs from the value the model was built with",
                name.unwrap_or("a parameter")
            ));
        }
        if self.calculated != Calculated::of(system.gear()) {
            return Err(format!(
                "calculated: {:?} must be the model's gear ratios {:?}",
                self.calculated,
                Calculated::of(system.gear())
            ));
        }
        if let Some(name) = first_difference(self, &model, Causality::Output) {
            return Err(format!("outputs: {name} differs from the model's"));
        }
        // Outputs no variable binds would otherwise slip through.
        if self.outputs != model.outputs {
            return Err("outputs: differ from the model's".into());
        }
        // Finite parts can still make a product that overflows (a power of V·i).
        self.check_outputs_finite()
    }

    /// Calculated parameters and outputs as instantiated: no model was ever built.
    fn never_built(&self) -> bool {
        self.calculated.unknown() && self.outputs == Outputs::at_rest()
    }

    fn check_never_built(&self) -> Result<(), String> {
        if self.never_built() {
            Ok(())
        } else {
            Err("calculated, outputs: before the model is built the gear ratios are NaN and the outputs their initial values".into())
        }
    }

    fn check_outputs_finite(&self) -> Result<(), String> {
        let bad = DESCRIPTION.variables.iter().find(|v| {
            v.causality == Causality::Output
                && v.ty == VarType::Real
                && !self.get_real(v.vr).is_some_and(f64::is_finite)
        });
        match bad {
            Some(v) => Err(format!("outputs: {} must be finite", v.name)),
            None => Ok(()),
        }
    }
}

/// Whether an FMU state is of a Model Exchange instance: its model's time is that of the
/// last event, and its outputs are computed from the states when a getter reads them.
fn exchange(at: &Restored) -> bool {
    at.model_exchange
}

/// The first variable of `causality` whose value differs between `a` and `b`, by name.
fn first_difference(
    a: &HybridTransmission,
    b: &HybridTransmission,
    causality: Causality,
) -> Option<&'static str> {
    DESCRIPTION
        .variables
        .iter()
        .filter(|v| v.causality == causality)
        .find(|v| match v.ty {
            VarType::Real => {
                a.get_real(v.vr).map(f64::to_bits) != b.get_real(v.vr).map(f64::to_bits)
            }
            VarType::Integer | VarType::Enumeration => a.get_integer(v.vr) != b.get_integer(v.vr),
            VarType::Boolean => a.get_boolean(v.vr) != b.get_boolean(v.vr),
            VarType::String => a.get_string(v.vr) != b.get_string(v.vr),
        })
        .map(|v| v.name)
}

impl Model for HybridTransmission {
    const MAX_TIME: f64 = model::MAX_TIME;
    type Saved = HybridTransmissionData;

    fn save(&self) -> HybridTransmissionData {
        HybridTransmissionData {
            params: self.params.clone(),
            rulebase: self.rulebase.clone(),
            inputs: self.inputs,
            calculated: self.calculated,
            outputs: self.outputs,
            system: self.system.clone().map(SystemData::from),
        }
    }

    /// The model is checked by `System::try_from` (every component, see the model crate);
    /// the instance's own fields against the model and what the FMU state says.
    fn restore(saved: HybridTransmissionData, at: &Restored) -> Result<Self, ModelError> {
        let system = saved
            .system
            .map(System::try_from)
            .transpose()
            .map_err(|e| ModelError(e.within("system").to_string()))?;
        let restored = HybridTransmission {
            params: saved.params,
            rulebase: saved.rulebase,
            inputs: saved.inputs,
            calculated: saved.calculated,
            outputs: saved.outputs,
            system,
        };
        let mut restored = restored;
        if exchange(at) {
            // Model Exchange computes the outputs when a getter reads them: a state taken
            // after new states or inputs holds older ones, which are not part of the state.
            if let Some(system) = &restored.system {
                restored.outputs = system.me_outputs(&restored.inputs);
            }
        }
        restored.check_restored(at).map_err(ModelError)?;
        Ok(restored)
    }

    /// Parameters and inputs get the table's start values from the layer; the rule base is
    /// read at initialization, once `controller.rulebase` is final.
    fn instantiate(_resources: &Path) -> Result<Self, ModelError> {
        Ok(HybridTransmission {
            params: Parameters::default(),
            rulebase: String::new(),
            inputs: Inputs::default(),
            calculated: Calculated::UNKNOWN,
            outputs: Outputs::at_rest(),
            system: None,
        })
    }

    fn initialize(
        &mut self,
        start_time: f64,
        resources: &Path,
        _report: &mut Report<'_>,
    ) -> Result<(), ModelError> {
        let rule_base = load_rule_base(&self.rulebase, resources)?;
        let system =
            System::new(&self.params, &rule_base, start_time).map_err(ModelError::from_display)?;
        self.calculated = Calculated::of(system.gear());
        self.outputs = system.outputs();
        self.system = Some(system);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, report: &mut Report<'_>) -> Result<(), ModelError> {
        let Some(system) = self.system.as_mut() else {
            return Err(ModelError("the model is not initialized".into()));
        };
        let inputs = self.inputs;
        let events = &mut |e| report_event(report, e);
        match system.advance_to_outputs(t + h, &inputs, events, &mut self.outputs) {
            Ok(()) => Ok(()),
            Err(e) => {
                // The model may be part-way and non-finite now. The FMU is in its error state,
                // which never steps again, so the model is dropped: a serialized error state
                // then holds the last good outputs, never a model no state could resume.
                self.system = None;
                Err(ModelError::from_display(e))
            }
        }
    }

    // ---------------------------------------------------------------- Model Exchange

    fn continuous_states(&self, x: &mut [f64]) {
        match &self.system {
            Some(s) => x.copy_from_slice(&s.me_states()),
            None => x.fill(0.0),
        }
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        let x: &[f64; ME_STATES] = x
            .try_into()
            .map_err(|_| ModelError(format!("{} states, not {ME_STATES}", x.len())))?;
        self.built()?.me_set_states(x);
        Ok(())
    }

    fn nominals(&self, nominal: &mut [f64]) {
        match &self.system {
            Some(s) => nominal.copy_from_slice(&s.me_nominals()),
            None => nominal.fill(1.0),
        }
    }

    fn derivatives(&mut self, dx: &mut [f64]) -> Result<(), ModelError> {
        let inputs = self.inputs;
        dx.copy_from_slice(&self.built()?.me_derivatives(&inputs));
        Ok(())
    }

    fn event_indicators(&mut self, z: &mut [f64]) -> Result<(), ModelError> {
        let inputs = self.inputs;
        z.copy_from_slice(&self.built()?.me_indicators(&inputs));
        Ok(())
    }

    fn update_discrete_states(
        &mut self,
        t: f64,
        report: &mut Report<'_>,
    ) -> Result<EventUpdate, ModelError> {
        let inputs = self.inputs;
        let system = self.built()?;
        match system.me_event(t, &inputs, &mut |e| report_event(report, e)) {
            Ok(event) => {
                let outputs = system.me_outputs(&inputs);
                self.outputs = outputs;
                Ok(EventUpdate {
                    states_changed: event.states_changed,
                    next_time: Some(event.next_sample),
                    ..EventUpdate::default()
                })
            }
            Err(e) => {
                // As after a failed step: the error state never goes on.
                self.system = None;
                Err(ModelError::from_display(e))
            }
        }
    }

    fn completed_integrator_step(&mut self, _t: f64) -> Result<bool, ModelError> {
        let inputs = self.inputs;
        Ok(self.built()?.me_step_event(&inputs))
    }

    fn update_outputs(&mut self) -> Result<(), ModelError> {
        if let Some(s) = &self.system {
            self.outputs = s.me_outputs(&self.inputs);
        }
        Ok(())
    }
}
