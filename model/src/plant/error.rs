//! Typed plant errors: every failure is a value, never a panic.

use std::fmt;

/// Why a plant could not be built or a command was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum PlantError {
    /// A scalar parameter breaks its rule. `name` is the FMI variable name
    /// (e.g. `engine.J`).
    InvalidParameter {
        /// FMI name of the parameter.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// The rule it breaks, e.g. "must be finite and > 0".
        rule: &'static str,
    },
    /// The teeth counts do not describe a buildable epicyclic train.
    GearGeometry {
        /// `gear.N_sun`
        n_sun: i32,
        /// `gear.N_planet`
        n_planet: i32,
        /// `gear.N_ring`
        n_ring: i32,
        /// The rule that is broken.
        rule: &'static str,
    },
    /// An input to [`crate::plant::Plant::advance`] is unusable (non-finite
    /// reference or load, or a non-positive / non-finite step).
    InvalidInput {
        /// Name of the input (`engine_speed_ref`, `dt`, ...).
        name: &'static str,
        /// The offending value.
        value: f64,
    },
}

impl fmt::Display for PlantError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlantError::InvalidParameter { name, value, rule } => {
                write!(f, "{name} = {value}: {rule}")
            }
            PlantError::GearGeometry {
                n_sun,
                n_planet,
                n_ring,
                rule,
            } => write!(
                f,
                "gear geometry: gear.N_sun = {n_sun}, gear.N_planet = {n_planet}, \
                 gear.N_ring = {n_ring}: {rule} (N_sun + 2·N_planet = {})",
                i64::from(*n_sun) + 2 * i64::from(*n_planet)
            ),
            PlantError::InvalidInput { name, value } => {
                write!(
                    f,
                    "input {name} = {value}: must be finite (dt: finite and > 0)"
                )
            }
        }
    }
}

impl std::error::Error for PlantError {}
