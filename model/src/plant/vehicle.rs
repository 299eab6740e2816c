//! The vehicle as seen at the planet carrier.

use serde::{Deserialize, Serialize};

/// Vehicle at the carrier (FMI prefix `vehicle.`).
///
/// Road load τ_L = rolling_torque·sat(ω_arm) + viscous·ω_arm + τ_ext; at
/// standstill the wheels stick until the holding torque exceeds
/// `static_torque`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VehicleParams {
    /// Inertia `vehicle.J` at the carrier (kg·m²), > 0.
    pub j: f64,
    /// Static (breakaway) friction `vehicle.static_torque` (N·m), ≥ 0.
    pub static_torque: f64,
    /// Rolling resistance `vehicle.rolling_torque` (N·m), ≥ 0.
    pub rolling_torque: f64,
    /// Viscous road load `vehicle.viscous` (N·m·s/rad), ≥ 0.
    pub viscous: f64,
}

impl Default for VehicleParams {
    fn default() -> Self {
        VehicleParams {
            j: 1.0,
            static_torque: 2.0,
            rolling_torque: 0.2,
            viscous: 0.05,
        }
    }
}
