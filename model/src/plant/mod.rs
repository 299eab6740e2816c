//! Plant of the hybrid transmission (MODEL.md §2, §3, §5): epicyclic gear,
//! engine-as-DC-motor on the sun, DC motor on the ring, vehicle at the
//! carrier with stick/slip, one-way clutch on the engine shaft, the two inner
//! speed loops, and energy bookkeeping.
//!
//! # Modelling decisions
//! * Coulomb-type torques use sat(ω) = tanh(ω/ω_ε) with ω_ε =
//!   [`PlantParams::friction_band`] (default 1e-2 rad/s): odd, smooth, so RK4
//!   keeps its order and friction power is never negative.
//! * Because sat is smooth, a coasting wheel approaches 0 only
//!   asymptotically. It re-sticks when its speed first enters the band
//!   |ω_arm| ≤ [`PlantParams::stick_speed`] (default 1e-6 rad/s) or crosses
//!   zero, provided the holding torque is within `vehicle.static_torque`;
//!   the residual kinetic energy (≤ ½·J·1e-12 J) is removed by an inelastic
//!   (mass-matrix) projection and booked as loss.
//! * Start: at rest, wheel stuck, engine clutch locked (ω2 = 0 with no
//!   forward torque is a locked state), drives open.
//! * An open drive outputs V = 0 and carries i = 0; on opening, ½·L·i² is
//!   booked as loss.
//!
//! # Numerics and the transition error bound
//! Classic RK4 with step `solver_step` on the full state (speeds, currents,
//! θ_arm, loop integrators, energy accumulators). Mode changes are located by
//! bisection on the RK4 sub-step length to 1e-12 of the step, the step is
//! redone to the event, the mode switched, and the remainder integrated.
//!
//! **Bound:** between events the vector field is smooth, and each event
//! time is the root of a transversal, smooth event function evaluated on the
//! O(h⁴)-accurate numerical solution, so the located time, the post-event
//! state and the global error all stay O(h⁴) across transitions (plus the
//! 1e-12·h location tolerance). "Asymptotic" needs h small against the time
//! the wheel takes to cross the friction band, ω_ε/|dω_arm/dt| (≈ 5 ms at the
//! defaults after a breakaway): that is why ω_ε defaults to 1e-2 rad/s — with
//! 1e-3 the h → h/2 error ratio across a breakaway at h = 1 ms drops to ≈ 3.
//! `plant_convergence` measures ratios ≈ 16.9 (smooth), 14.4 (clutch release
//! + breakaway), 16.5 (stick) and asserts > 10.

mod dynamics;
mod error;
mod gear;
mod machine;
mod vehicle;

pub use error::PlantError;
pub use gear::{Gear, GearParams};
pub use machine::{
    loop_law, sat_scaled, DriveCoefficients, LoopGains, MachineParams, SpeedLoopParams,
};
pub use vehicle::VehicleParams;

use crate::state_error::{part, StateError};
use dynamics::{Coefficients, LastEval, Modes, State};
pub use dynamics::{ModeChange, Report, ME_INDICATORS, ME_STATES, ME_STATE_NAMES};
use serde::{Deserialize, Serialize};

/// Every plant parameter, with MODEL.md §6 defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    /// `gear.*` teeth counts.
    pub gear: GearParams,
    /// `engine.*` (sun, gear 2).
    pub engine: MachineParams,
    /// `motor.*` (ring, gear 5).
    pub motor: MachineParams,
    /// `vehicle.*`.
    pub vehicle: VehicleParams,
    /// `solver.step`: internal RK4 step (s), > 0.
    pub solver_step: f64,
    /// `engine.loop.*`: engine speed-loop tuning.
    pub engine_loop: SpeedLoopParams,
    /// `motor.loop.*`: DC motor speed-loop tuning.
    pub motor_loop: SpeedLoopParams,
    /// `solver.friction_band`: ω_ε of sat(ω) = tanh(ω/ω_ε) (rad/s), > 0.
    /// Keep load/(ω_ε·J)·step ≲ 1 for accuracy.
    pub friction_band: f64,
    /// `vehicle.stick_speed`: wheel speed band in which a decelerating wheel
    /// re-sticks (rad/s), > 0.
    pub stick_speed: f64,
}

impl Default for PlantParams {
    fn default() -> Self {
        PlantParams {
            gear: GearParams::default(),
            engine: MachineParams::engine_default(),
            motor: MachineParams::motor_default(),
            vehicle: VehicleParams::default(),
            solver_step: 0.001,
            engine_loop: SpeedLoopParams::default(),
            motor_loop: SpeedLoopParams::default(),
            friction_band: 1e-2,
            stick_speed: 1e-4,
        }
    }
}

const POS: &str = "must be finite and > 0";
const NONNEG: &str = "must be finite and >= 0";

fn positive(name: &'static str, value: f64) -> Result<(), PlantError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(PlantError::InvalidParameter {
            name,
            value,
            rule: POS,
        })
    }
}

fn non_negative(name: &'static str, value: f64) -> Result<(), PlantError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(PlantError::InvalidParameter {
            name,
            value,
            rule: NONNEG,
        })
    }
}

/// FMI names of one machine's parameters.
struct MachineNames {
    j: &'static str,
    b: &'static str,
    k: &'static str,
    r: &'static str,
    l: &'static str,
    load: &'static str,
    v_max: &'static str,
    bandwidth: &'static str,
    damping: &'static str,
    current_bandwidth: &'static str,
    anti_windup: &'static str,
}

const ENGINE_NAMES: MachineNames = MachineNames {
    j: "engine.J",
    b: "engine.b",
    k: "engine.K",
    r: "engine.R",
    l: "engine.L",
    load: "engine.load",
    v_max: "engine.V_max",
    bandwidth: "engine.loop.bandwidth",
    damping: "engine.loop.damping",
    current_bandwidth: "engine.loop.current_bandwidth",
    anti_windup: "engine.loop.anti_windup",
};

const MOTOR_NAMES: MachineNames = MachineNames {
    j: "motor.J",
    b: "motor.b",
    k: "motor.K",
    r: "motor.R",
    l: "motor.L",
    load: "motor.load",
    v_max: "motor.V_max",
    bandwidth: "motor.loop.bandwidth",
    damping: "motor.loop.damping",
    current_bandwidth: "motor.loop.current_bandwidth",
    anti_windup: "motor.loop.anti_windup",
};

fn validate_machine(
    m: &MachineParams,
    lp: &SpeedLoopParams,
    n: &MachineNames,
) -> Result<(), PlantError> {
    positive(n.j, m.j)?;
    non_negative(n.b, m.b)?;
    positive(n.k, m.k)?;
    positive(n.r, m.r)?;
    positive(n.l, m.l)?;
    non_negative(n.load, m.load)?;
    positive(n.v_max, m.v_max)?;
    positive(n.bandwidth, lp.bandwidth)?;
    positive(n.damping, lp.damping)?;
    positive(n.current_bandwidth, lp.current_bandwidth)?;
    positive(n.anti_windup, lp.anti_windup)
}

impl PlantParams {
    /// Checks every parameter; the error names it by its FMI name, with the
    /// value and the rule.
    pub fn validate(&self) -> Result<(), PlantError> {
        Gear::new(&self.gear)?;
        validate_machine(&self.engine, &self.engine_loop, &ENGINE_NAMES)?;
        validate_machine(&self.motor, &self.motor_loop, &MOTOR_NAMES)?;
        positive("vehicle.J", self.vehicle.j)?;
        non_negative("vehicle.static_torque", self.vehicle.static_torque)?;
        non_negative("vehicle.rolling_torque", self.vehicle.rolling_torque)?;
        non_negative("vehicle.viscous", self.vehicle.viscous)?;
        positive("vehicle.stick_speed", self.stick_speed)?;
        positive("solver.step", self.solver_step)?;
        positive("solver.friction_band", self.friction_band)
    }
}

/// Inputs held constant over one [`Plant::advance`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DriveCommand {
    /// Engine drive enabled (else open: i2 = 0).
    pub engine_enabled: bool,
    /// DC motor drive enabled (else open: i5 = 0).
    pub motor_enabled: bool,
    /// Engine speed reference ω2* (rad/s).
    pub engine_speed_ref: f64,
    /// DC motor speed reference ω5* (rad/s).
    pub motor_speed_ref: f64,
    /// External load τ_ext at the carrier (N·m), positive opposes forward motion.
    pub load_torque: f64,
}

impl DriveCommand {
    /// `Err` if a reference or the load is not finite.
    pub fn check(&self) -> Result<(), PlantError> {
        let fields = [
            ("engine_speed_ref", self.engine_speed_ref),
            ("motor_speed_ref", self.motor_speed_ref),
            ("load_torque", self.load_torque),
        ];
        for (name, value) in fields {
            if !value.is_finite() {
                return Err(PlantError::InvalidInput { name, value });
            }
        }
        Ok(())
    }
}

/// Algebraic outputs at the current instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlantOutputs {
    /// Engine (sun) speed ω2 (rad/s).
    pub omega2: f64,
    /// DC motor (ring) speed ω5 (rad/s).
    pub omega5: f64,
    /// Wheel (carrier) speed ω_arm (rad/s); exactly 0.0 while stuck.
    pub omega_arm: f64,
    /// Wheel angle θ_arm (rad).
    pub theta_arm: f64,
    /// Engine armature voltage (V); 0 when the drive is open.
    pub v2: f64,
    /// DC motor armature voltage (V); 0 when the drive is open.
    pub v5: f64,
    /// Engine armature current (A).
    pub i2: f64,
    /// DC motor armature current (A).
    pub i5: f64,
    /// Engine electromagnetic torque K2·i2 (N·m).
    pub tau2: f64,
    /// DC motor electromagnetic torque K5·i5 (N·m).
    pub tau5: f64,
    /// Torque the carrier delivers to the vehicle (N·m).
    pub wheel_torque: f64,
    /// Engine electrical power V2·i2 (W).
    pub engine_power: f64,
    /// Battery power V5·i5 (W), positive = discharging.
    pub battery_power: f64,
    /// ∫V2·i2 dt (J).
    pub engine_energy: f64,
    /// ∫V5·i5 dt (J).
    pub battery_energy: f64,
    /// Kinetic (shafts + vehicle) plus magnetic (inductors) energy (J).
    pub stored_energy: f64,
    /// Energy dissipated: resistances, friction, dumped inductor energy,
    /// inelastic projections at mode changes (J).
    pub loss_energy: f64,
    /// ∫τ_ext·ω_arm dt (J).
    pub load_energy: f64,
    /// ∫(|V2·i2| + |V5·i5|) dt (J): scale for the energy-balance residual.
    pub throughput_energy: f64,
    /// Wheel stuck (static friction holds it).
    pub wheel_stuck: bool,
    /// Engine one-way clutch locked (ω2 held at 0).
    pub clutch_locked: bool,
}

/// Complete plant state: continuous states, modes, loop memory, energies.
/// `Clone + serde` for bit-exact FMU snapshots.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "PlantDocument")]
pub struct Plant {
    params: PlantParams,
    gear: Gear,
    engine_gains: LoopGains,
    motor_gains: LoopGains,
    x: State,
    modes: Modes,
    /// Derived from the fields above; not part of the state document.
    #[serde(skip_serializing)]
    coef: Coefficients,
    #[serde(skip_serializing)]
    last_eval: LastEval,
}

/// A plant as a state document has it: [`Plant`] without what is derived from its
/// parameters (checked by [`Plant::validate`] afterwards, like everything in it).
#[derive(Deserialize)]
struct PlantDocument {
    params: PlantParams,
    gear: Gear,
    engine_gains: LoopGains,
    motor_gains: LoopGains,
    x: State,
    modes: Modes,
}

impl From<PlantDocument> for Plant {
    fn from(d: PlantDocument) -> Plant {
        let coef = Coefficients::new(&d.params, &d.gear, &d.engine_gains, &d.motor_gains);
        Plant {
            params: d.params,
            gear: d.gear,
            engine_gains: d.engine_gains,
            motor_gains: d.motor_gains,
            x: d.x,
            modes: d.modes,
            coef,
            last_eval: LastEval::default(),
        }
    }
}

impl Plant {
    /// Validates `p`; starts at rest, wheel stuck, clutch locked, drives open.
    pub fn new(p: &PlantParams) -> Result<Plant, PlantError> {
        let (gear, engine_gains, motor_gains) = Self::design(p)?;
        Ok(Plant {
            params: p.clone(),
            gear,
            engine_gains,
            motor_gains,
            x: State::zeros(),
            modes: Modes::initial(),
            coef: Coefficients::new(p, &gear, &engine_gains, &motor_gains),
            last_eval: LastEval::default(),
        })
    }

    /// What the parameters give: the gear ratios and the (engine, motor) loop gains.
    fn design(p: &PlantParams) -> Result<(Gear, LoopGains, LoopGains), PlantError> {
        p.validate()?;
        let gear = Gear::new(&p.gear)?;
        let jv = p.vehicle.j;
        let engine_gains = LoopGains::design(
            &p.engine,
            &p.engine_loop,
            p.engine.j + gear.k_sun * gear.k_sun * jv,
        );
        let motor_gains = LoopGains::design(
            &p.motor,
            &p.motor_loop,
            p.motor.j + gear.k_ring * gear.k_ring * jv,
        );
        Ok((gear, engine_gains, motor_gains))
    }

    /// A plant from a state document must be one [`Plant::new`] and [`Plant::advance`] could
    /// have made: valid parameters, the gear and loop gains they give (bit for bit), a finite
    /// state and modes the state agrees with (see `validate_state`).
    pub fn validate(&self) -> Result<(), StateError> {
        let (gear, engine_gains, motor_gains) =
            Self::design(&self.params).map_err(|e| part("params", e))?;
        self.gear.validate(&gear).map_err(|e| e.within("gear"))?;
        self.engine_gains
            .validate(&engine_gains)
            .map_err(|e| e.within("engine_gains"))?;
        self.motor_gains
            .validate(&motor_gains)
            .map_err(|e| e.within("motor_gains"))?;
        self.validate_state()
    }

    /// Gear ratios.
    pub fn gear(&self) -> Gear {
        self.gear
    }

    /// Parameters the plant was built with.
    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    /// The computed loop gains `(engine, motor)`.
    pub fn loop_gains(&self) -> (LoopGains, LoopGains) {
        (self.engine_gains, self.motor_gains)
    }

    /// Wheel held by static friction (ω_arm = 0 exactly).
    pub fn wheel_stuck(&self) -> bool {
        self.modes.stuck
    }

    /// Engine one-way clutch locked (ω2 = 0 exactly).
    pub fn clutch_locked(&self) -> bool {
        self.modes.locked
    }

    /// Checks the inputs of an [`advance`](Self::advance).
    pub fn check_advance(cmd: &DriveCommand, dt: f64) -> Result<(), PlantError> {
        cmd.check()?;
        if dt.is_finite() && dt > 0.0 {
            Ok(())
        } else {
            Err(PlantError::InvalidInput {
                name: "dt",
                value: dt,
            })
        }
    }

    /// Advances by `dt` (s) with `cmd` held. Drive switching happens at the
    /// start; then RK4 steps of exactly `solver_step` (the last one shorter if
    /// `dt` is not a multiple), stick/slip and clutch transitions located
    /// inside. A pure function of (state, cmd, dt). Invalid inputs (see
    /// [`check_advance`](Self::check_advance)) leave the state unchanged.
    pub fn advance(&mut self, cmd: &DriveCommand, dt: f64) {
        self.advance_reporting(cmd, dt, 0.0, &mut |_, _| {});
    }

    /// [`Self::advance`] from time `t` (s); `report` hears of every change of the wheel's
    /// and the clutch's modes with its time.
    pub fn advance_reporting(
        &mut self,
        cmd: &DriveCommand,
        dt: f64,
        t: f64,
        report: &mut Report<'_>,
    ) {
        if Self::check_advance(cmd, dt).is_err() {
            return;
        }
        let before = self.modes;
        self.settle(cmd);
        ModeChange::between(&before, &self.modes, t, report);
        let h = self.params.solver_step;
        let ratio = dt / h;
        let multiple_of = |n: f64| (ratio - n).abs() <= 1e-9 * ratio.max(1.0);
        // One step, the usual case, is found without `round` (a libm call on baseline
        // x86-64): within the tolerance, `ratio` rounds to 1.
        let n = if multiple_of(1.0) { 1.0 } else { ratio.round() };
        if n >= 1.0 && multiple_of(n) {
            // A multiple of the step: exactly n steps of `h`, so slicing on
            // the global grid gives bit-identical results.
            for k in 0..(n as u64) {
                self.step(cmd, h, t + k as f64 * h, report);
            }
        } else {
            let mut left = dt;
            while left > h {
                self.step(cmd, h, t + (dt - left), report);
                left -= h;
            }
            self.step(cmd, left, t + (dt - left), report);
        }
    }

    /// Outputs at the current instant, as they are once `cmd` is applied
    /// (drive switching and any immediate release accounted for).
    pub fn outputs(&self, cmd: &DriveCommand) -> PlantOutputs {
        // Mostly `cmd` changes nothing (the plant advanced with it): then no copy to settle.
        if cmd.check().is_err() || self.settled_for(cmd) {
            return self.outputs_now(cmd);
        }
        let mut s = self.clone();
        s.settle(cmd);
        s.outputs_now(cmd)
    }
}
