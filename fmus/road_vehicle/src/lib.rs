//! RoadVehicle: the FMU of the road load at a vehicle's driven wheel, on the FMI layer.
//!
//! The physics is [`road`] (no FMI); this file is the binding: the fields the variable table
//! (`variables.toml`) names, the profile file, and [`fmu_core::Model`].

pub mod road;

use csv_profile::Profile;
use fmu_core::{Model, ModelError, Report, Restored};
use road::{Road, RoadInputs, RoadOutputs, RoadParams};
use serde::{Deserialize, Serialize};
use std::path::Path;

include!(concat!(env!("OUT_DIR"), "/bindings.rs"));

fmu_fmi2::export_fmi2!(RoadVehicle);

/// Calculated parameters, valid once initialized.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Calculated {
    /// m·r² (kg·m²).
    pub inertia: f64,
    /// The profile's last distance (m).
    pub profile_length: f64,
}

/// One instance: what the variable table binds, and the road once initialized.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RoadVehicle {
    pub params: RoadParams,
    /// `profile`: the road profile file.
    pub profile: String,
    pub inputs: RoadInputs,
    pub calculated: Calculated,
    pub outputs: RoadOutputs,
    road: Option<Road>,
}

/// Reads the road profile `value` names (see [`fmu_core::resources::parameter_file`]).
pub fn read_profile(value: &str, resources: &Path) -> Result<Profile, ModelError> {
    let path = fmu_core::resources::parameter_file(value, resources)
        .map_err(|e| ModelError(format!("profile {e}")))?;
    Profile::read_parameter("profile", value, &path, &road::PROFILE).map_err(ModelError)
}

impl RoadVehicle {
    /// The road, once initialized.
    pub fn road(&self) -> Option<&Road> {
        self.road.as_ref()
    }
}

impl Model for RoadVehicle {
    /// Positions (m) are r·θ; beyond ±1e10 s nothing the road model says still holds.
    const MAX_TIME: f64 = 1e10;

    fn instantiate(_resources: &Path) -> Result<Self, ModelError> {
        Ok(RoadVehicle {
            params: RoadParams::default(),
            profile: String::new(),
            inputs: RoadInputs::default(),
            calculated: Calculated {
                inertia: f64::NAN,
                profile_length: f64::NAN,
            },
            outputs: RoadOutputs::default(),
            road: None,
        })
    }

    fn initialize(
        &mut self,
        _start_time: f64,
        resources: &Path,
        _report: &mut Report<'_>,
    ) -> Result<(), ModelError> {
        let profile = read_profile(&self.profile, resources)?;
        let road =
            Road::new(&self.params, profile, &self.inputs).map_err(ModelError::from_display)?;
        self.calculated = Calculated {
            inertia: self.params.inertia(),
            profile_length: road.profile().last_key(),
        };
        self.outputs = road.outputs();
        self.road = Some(road);
        Ok(())
    }

    fn do_step(&mut self, _t: f64, _h: f64, _report: &mut Report<'_>) -> Result<(), ModelError> {
        let Some(road) = self.road.as_mut() else {
            return Err(ModelError("the model is not initialized".into()));
        };
        self.outputs = road
            .sample(&self.inputs)
            .map_err(ModelError::from_display)?;
        Ok(())
    }
    /// Serialized as it is: its parts check themselves as they are decoded (the profile,
    /// the parameters); what ties them to the instance is checked here.
    type Saved = Self;

    fn save(&self) -> Self {
        self.clone()
    }

    /// A model may be built before initialization mode ends (a getter in initialization
    /// mode computes the initial values), not after it without one; its parameters are those
    /// of the instance once initialized (before, they may have been set again since).
    fn restore(saved: Self, at: &Restored) -> Result<Self, ModelError> {
        let initialized = at.initialized;
        match (&saved.road, initialized) {
            (None, Some(true)) => Err(ModelError(
                "the state is initialized but holds no road".into(),
            )),
            (Some(r), Some(true)) if r.params() != &saved.params => Err(ModelError(
                "the road's parameters differ from the instance's".into(),
            )),
            _ => Ok(()),
        }?;
        Ok(saved)
    }
}
