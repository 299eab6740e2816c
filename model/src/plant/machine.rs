//! Armature-controlled DC machines (engine j = 2, DC motor j = 5) and their
//! inner speed loops (paper Fig. 4, MODEL.md §3).

use crate::state_error::{derived_reals, StateError};
use serde::{Deserialize, Serialize};

/// One DC machine (FMI prefix `engine.` or `motor.`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MachineParams {
    /// Rotor inertia `J` (kg·m²), > 0.
    pub j: f64,
    /// Viscous friction `b` (N·m·s/rad), ≥ 0.
    pub b: f64,
    /// Torque / back-EMF constant `K` (N·m/A = V·s/rad), > 0.
    pub k: f64,
    /// Armature resistance `R` (Ω), > 0.
    pub r: f64,
    /// Armature inductance `L` (H), > 0.
    pub l: f64,
    /// Table 1 shaft load `load` (N·m), applied as load·sat(ω), ≥ 0.
    pub load: f64,
    /// Drive voltage limit `V_max` (V), > 0: the drive outputs V ∈ [−V_max, V_max].
    pub v_max: f64,
}

impl MachineParams {
    /// Paper Table 1, engine modelled as a DC motor.
    pub fn engine_default() -> Self {
        MachineParams {
            j: 0.01,
            b: 0.1,
            k: 10.0,
            r: 1.0,
            l: 0.5,
            load: 0.001,
            v_max: 48.0,
        }
    }

    /// Paper Table 1, DC motor.
    pub fn motor_default() -> Self {
        MachineParams {
            k: 8.0,
            ..Self::engine_default()
        }
    }
}

/// Tuning of one inner speed loop (FMI prefix `engine.loop.` / `motor.loop.`).
///
/// The gains are *computed* from these by pole placement on the design
/// inertia J_d = J_j + k_j²·J_v (the machine plus its share of the vehicle,
/// i.e. the inertia it sees when the other shaft is held by its own loop):
///
/// * current loop: V = K·ω + R·i* + k_c·(i* − i) cancels the back-EMF and
///   the resistance exactly, so L·di/dt = (R + k_c)(i* − i): a first-order
///   lag with pole −`current_bandwidth`, k_c = L·ω_c − R. This is the
///   current feedback that damps the ζ ≈ 0.04 electromechanical mode.
/// * speed loop, I-P form (proportional on the measurement only, so a
///   reference step excites no zero and gives no overshoot):
///   i* = z − k_p·ω, dz/dt = k_i·(ω_ref − ω). With an ideal current loop the
///   closed loop is J_d·s² + (K·k_p + b)·s + K·k_i, hence
///   k_p = (2ζω_n·J_d − b)/K, k_i = ω_n²·J_d/K.
/// * anti-windup by back-calculation: dz/dt gets + k_aw·(V − V_unsat)/(R + k_c),
///   the current the saturated voltage can actually command.
///
/// Defaults ω_n = 12 rad/s, ζ = 1.1, ω_c = 200 rad/s, k_aw = 40 1/s. With
/// the other shaft held stiffly by its own loop, each machine sees exactly
/// J_d, so the coupled closed loop (gear coupled, vehicle rolling) follows
/// the design: measured 0 % overshoot and 2 % settling in 0.53 s for steps
/// of 0.5–2 rad/s of either machine, including steps that saturate V
/// (`plant_loops`). At idle (wheel stuck, ring free) the engine sees only
/// J2 + k_idle²·J5 ≈ 0.013 kg·m², ~10× less than J_d; the fast current loop
/// keeps it over-damped (0 % overshoot, 0.71 s). The fastest closed-loop
/// pole is the current loop, |λ|·h = 0.2 at h = 1 ms (RK4-stable, accurate).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpeedLoopParams {
    /// Speed-loop natural frequency ω_n (rad/s), > 0.
    pub bandwidth: f64,
    /// Speed-loop damping ratio ζ, > 0.
    pub damping: f64,
    /// Current-loop bandwidth ω_c (rad/s), > 0.
    pub current_bandwidth: f64,
    /// Anti-windup back-calculation gain k_aw (1/s), > 0.
    pub anti_windup: f64,
}

impl Default for SpeedLoopParams {
    fn default() -> Self {
        SpeedLoopParams {
            bandwidth: 12.0,
            damping: 1.1,
            current_bandwidth: 200.0,
            anti_windup: 40.0,
        }
    }
}

/// Gains derived from [`SpeedLoopParams`] (see there for the design).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LoopGains {
    /// Design inertia J_d (kg·m²).
    pub j_design: f64,
    /// Speed proportional gain k_p (A·s/rad), on the measurement.
    pub kp: f64,
    /// Speed integral gain k_i (A/rad).
    pub ki: f64,
    /// Current feedback gain k_c (V/A).
    pub kc: f64,
    /// Anti-windup gain k_aw (1/s).
    pub kaw: f64,
}

impl LoopGains {
    /// Pole placement on `j_design` (kg·m²).
    pub fn design(m: &MachineParams, lp: &SpeedLoopParams, j_design: f64) -> LoopGains {
        let wn = lp.bandwidth;
        LoopGains {
            j_design,
            kp: ((2.0 * lp.damping * wn * j_design - m.b) / m.k).max(0.0),
            ki: wn * wn * j_design / m.k,
            kc: (m.l * lp.current_bandwidth - m.r).max(0.0),
            kaw: lp.anti_windup,
        }
    }

    /// Gains from a state document must be `design`, those of the tuning, bit for bit.
    pub fn validate(&self, design: &LoopGains) -> Result<(), StateError> {
        derived_reals([
            ("j_design", self.j_design, design.j_design),
            ("kp", self.kp, design.kp),
            ("ki", self.ki, design.ki),
            ("kc", self.kc, design.kc),
            ("kaw", self.kaw, design.kaw),
        ])
    }

    /// Integrator value that makes the commanded current equal `i` (A) at
    /// shaft speed `omega` (rad/s): bumpless enabling (first V = K·ω + R·i).
    pub fn bumpless_state(&self, omega: f64, i: f64) -> f64 {
        i + self.kp * omega
    }
}

/// The divisions of one machine's loop law and armature equation, done once per plant
/// (they depend on the parameters only): an evaluation of the vector field multiplies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriveCoefficients {
    /// 1/L (1/H).
    pub inv_l: f64,
    /// k_aw/(R + k_c) (1/(s·Ω)): the anti-windup rate per volt of saturation.
    pub anti_windup_per_volt: f64,
}

impl DriveCoefficients {
    pub fn new(m: &MachineParams, g: &LoopGains) -> DriveCoefficients {
        DriveCoefficients {
            inv_l: 1.0 / m.l,
            anti_windup_per_volt: g.kaw / (m.r + g.kc),
        }
    }
}

/// Drive output of an enabled loop: `(v, dz/dt)` — armature voltage (V,
/// limited) and integrator rate (A/s) for reference `omega_ref`, speed
/// `omega` (rad/s), current `i` (A), integrator `z` (A).
pub fn loop_law(
    m: &MachineParams,
    g: &LoopGains,
    c: &DriveCoefficients,
    omega_ref: f64,
    omega: f64,
    i: f64,
    z: f64,
) -> (f64, f64) {
    let i_cmd = z - g.kp * omega;
    let v_unsat = m.k * omega + m.r * i_cmd + g.kc * (i_cmd - i);
    let v = v_unsat.clamp(-m.v_max, m.v_max);
    let dz = g.ki * (omega_ref - omega) + c.anti_windup_per_volt * (v - v_unsat);
    (v, dz)
}

/// Smoothed sign used for every Coulomb-type torque: sat(ω) = tanh(ω/ω_ε), given
/// x = ω/ω_ε (the plant multiplies by 1/ω_ε, computed once).
/// Odd, continuous and smooth (so RK4 keeps its order and the friction power
/// τ·sat(ω)·ω is ≥ 0); |sat| → 1 for |ω| ≫ ω_ε.
pub fn sat_scaled(x: f64) -> f64 {
    // In f64, tanh(x) rounds to exactly ±1 once 2·e^(−2|x|) is below half an ulp of 1 (from
    // |x| ≈ 19.06 on), and most steps run far outside the friction band: answering ±1 there
    // skips libm's tanh and gives the same bits (pinned by a test). NaN falls through to tanh.
    if x >= SAT_SATURATED {
        1.0
    } else if x <= -SAT_SATURATED {
        -1.0
    } else {
        x.tanh()
    }
}

/// |x| from which `tanh(x)` is exactly ±1 in f64, with a margin (the exact edge is ≈ 19.06).
const SAT_SATURATED: f64 = 20.0;

#[cfg(test)]
mod tests {
    use super::*;

    /// The shortcut is exact: tanh is ±1 at and above the threshold, and sat equals
    /// tanh(ω/ω_ε) bit for bit on both sides of it.
    #[test]
    fn sat_shortcut_is_bit_identical_to_tanh() {
        let mut x = 19.0_f64;
        let mut n = 0;
        while x < 1e6 {
            if x >= SAT_SATURATED {
                assert_eq!(x.tanh().to_bits(), 1.0_f64.to_bits(), "tanh({x})");
                assert_eq!((-x).tanh().to_bits(), (-1.0_f64).to_bits(), "tanh(-{x})");
                n += 1;
            }
            x = x * 1.0001 + 1e-3;
        }
        assert!(n > 1000, "the sweep covers the saturated side");
        assert_eq!(SAT_SATURATED.tanh(), 1.0);
        // Both sides of the threshold, and around zero, for several bands.
        for band in [1e-3, 0.1, 0.5, 1.0, 7.3] {
            let mut u = -40.0_f64;
            while u <= 40.0 {
                for w in [u * band, f64::from_bits((u * band).to_bits() + 1)] {
                    let want = (w / band).tanh();
                    assert_eq!(
                        sat_scaled(w / band).to_bits(),
                        want.to_bits(),
                        "sat({w}, {band})"
                    );
                }
                u += 0.0137;
            }
        }
        for w in [0.0, -0.0, 1e-300, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(
                sat_scaled(w / 0.5).to_bits(),
                (w / 0.5).tanh().to_bits(),
                "sat({w})"
            );
        }
        assert!(sat_scaled(f64::NAN).is_nan());
    }
}
