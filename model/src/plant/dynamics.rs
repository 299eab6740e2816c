//! State vector, vector field, RK4 and event location.

use super::machine::{loop_law, sat_scaled, DriveCoefficients, LoopGains};
use super::{DriveCommand, Gear, Plant, PlantOutputs, PlantParams};
use crate::state_error::{ensure, Real, StateError};
use nalgebra::{Matrix2, SVector, Vector2};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::fmt;

/// Number of continuous states.
const N: usize = 12;
/// Continuous state: see the index constants.
pub(crate) type State = SVector<f64, N>;

const W2: usize = 0; // ω2, engine/sun speed (rad/s)
const W5: usize = 1; // ω5, motor/ring speed (rad/s)
const I2: usize = 2; // i2 (A)
const I5: usize = 3; // i5 (A)
const TH: usize = 4; // θ_arm (rad)
const Z2: usize = 5; // engine loop integrator (A)
const Z5: usize = 6; // motor loop integrator (A)
const E_ENG: usize = 7; // ∫V2·i2 (J)
const E_BAT: usize = 8; // ∫V5·i5 (J)
const E_LOSS: usize = 9; // dissipated (J)
const E_LOAD: usize = 10; // ∫τ_ext·ω_arm (J)
const E_THRU: usize = 11; // ∫|V2 i2| + |V5 i5| (J)

/// What each entry of the state vector is, for messages.
const STATE_NAMES: [&str; N] = [
    "ω2 (engine speed)",
    "ω5 (DC motor speed)",
    "i2 (engine current)",
    "i5 (DC motor current)",
    "θ_arm (wheel angle)",
    "the engine loop integrator",
    "the DC motor loop integrator",
    "the engine energy",
    "the battery energy",
    "the loss energy",
    "the load energy",
    "the throughput energy",
];

/// Event function slots (value ≥ 0: no event; crossing below 0: event).
const STICK: usize = 0;
const BREAK: usize = 1;
const LOCK: usize = 2;
const UNLOCK: usize = 3;

/// Shaft speeds below this are exactly 0 (rad/s), and currents and loop integrators below
/// [`CURRENT_FLOOR`] (A). Physically anything below 1e-12 is 0 already; the floor sits much
/// lower so that it acts only on decays that would go on for ever (trajectories that only
/// pass near 0 keep every bit), and far enough above the subnormals that squares and
/// products with the parameters stay normal. Far below `solver.friction_band` (≥ 1e-12) and
/// `vehicle.stick_speed` (≥ 1e-15), so it never acts where friction or sticking does.
/// See docs/MODEL.md §5.1.
const SPEED_FLOOR: f64 = 1e-30;
const CURRENT_FLOOR: f64 = 1e-30;

/// Upper bound on transitions handled inside one step (guards against
/// pathological ping-pong; never reached in practice).
const MAX_EVENTS: usize = 8;

/// Discrete modes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct Modes {
    /// Wheel held by static friction.
    pub stuck: bool,
    /// Engine one-way clutch holding ω2 = 0.
    pub locked: bool,
    /// Engine drive enabled.
    pub engine_on: bool,
    /// Motor drive enabled.
    pub motor_on: bool,
    /// While rolling: direction of motion since the last breakaway / zero
    /// crossing (±1).
    pub roll_dir: f64,
    /// While rolling: the wheel has left the stick band since then, so
    /// re-entering it is a stick event.
    pub armed: bool,
}

impl Modes {
    fn validate(&self) -> Result<(), StateError> {
        ensure(
            self.roll_dir == 1.0 || self.roll_dir == -1.0,
            "roll_dir",
            Real(self.roll_dir),
            "must be +1 or -1 (the direction of motion)",
        )
    }

    pub fn initial() -> Modes {
        Modes {
            stuck: true,
            locked: true,
            engine_on: false,
            motor_on: false,
            roll_dir: 1.0,
            armed: false,
        }
    }
}

/// A change of the wheel's or the clutch's mode, for the log.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModeChange {
    WheelStuck,
    WheelBrokeAway,
    ClutchLocked,
    ClutchReleased,
}

/// Hears of each mode change with its time (s).
pub type Report<'a> = dyn FnMut(ModeChange, f64) + 'a;

impl ModeChange {
    /// Reports what differs between two modes (time `t`).
    pub(crate) fn between(before: &Modes, after: &Modes, t: f64, report: &mut Report<'_>) {
        if before.stuck != after.stuck {
            let c = if after.stuck {
                ModeChange::WheelStuck
            } else {
                ModeChange::WheelBrokeAway
            };
            report(c, t);
        }
        if before.locked != after.locked {
            let c = if after.locked {
                ModeChange::ClutchLocked
            } else {
                ModeChange::ClutchReleased
            };
            report(c, t);
        }
    }
}

impl fmt::Display for ModeChange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ModeChange::WheelStuck => "the wheel sticks",
            ModeChange::WheelBrokeAway => "the wheel breaks away",
            ModeChange::ClutchLocked => "the engine's one-way clutch locks",
            ModeChange::ClutchReleased => "the engine's one-way clutch releases",
        })
    }
}

/// sat(ω) of the engine shaft, the ring shaft and the carrier at one state. Each is a tanh,
/// the dearest operation of the vector field, so an evaluation computes each once.
struct Sats {
    w2: f64,
    w5: f64,
    arm: f64,
}

/// The constants of the vector field: functions of the parameters only, computed with the
/// plant (and for a deserialized one, from the parameters it carries; never serialized), so
/// that an evaluation multiplies by reciprocals where the equations divide. The results
/// differ from dividing at rounding level (docs/PERFORMANCE.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Coefficients {
    /// 1/ω_ε (s/rad), the scale of sat(ω).
    inv_band: f64,
    /// The mass matrix of the free gear and its determinant (kg·m², (kg·m²)²), which the
    /// mode changes' projections solve by Cramer's rule.
    mass: Matrix2<f64>,
    det: f64,
    engine: DriveCoefficients,
    motor: DriveCoefficients,
    /// M⁻¹ of the free gear (wheel rolling, clutch free; M is symmetric): entries
    /// (0,0), (0,1) = (1,0), (1,1) (1/(kg·m²)).
    m_inv: [f64; 3],
    /// Wheel stuck, clutch free: τ_c = stuck_q2·q2 + stuck_q5·q5 (the constraint torque).
    stuck_q2: f64,
    stuck_q5: f64,
    /// 1/J2 (1/(kg·m²)).
    inv_j2: f64,
    /// Clutch locked, wheel rolling: 1/(J5 + k_ring²·J_v) (1/(kg·m²)).
    inv_j_ring: f64,
    /// Wheel stuck, clutch locked: 1/k_ring.
    inv_k_ring: f64,
}

impl Coefficients {
    pub(super) fn new(p: &PlantParams, g: &Gear, engine: &LoopGains, motor: &LoopGains) -> Self {
        let (j2, j5, jv) = (p.engine.j, p.motor.j, p.vehicle.j);
        let m = mass(p, g);
        let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
        let stuck = g.k_sun * g.k_sun / j2 + g.k_ring * g.k_ring / j5;
        Coefficients {
            inv_band: 1.0 / p.friction_band,
            mass: m,
            det,
            engine: DriveCoefficients::new(&p.engine, engine),
            motor: DriveCoefficients::new(&p.motor, motor),
            m_inv: [m[(1, 1)] / det, -m[(0, 1)] / det, m[(0, 0)] / det],
            stuck_q2: g.k_sun / j2 / stuck,
            stuck_q5: g.k_ring / j5 / stuck,
            inv_j2: 1.0 / j2,
            inv_j_ring: 1.0 / (j5 + g.k_ring * g.k_ring * jv),
            inv_k_ring: 1.0 / g.k_ring,
        }
    }
}

/// The mass matrix of the free gear: both shafts and the vehicle through the carrier.
fn mass(p: &PlantParams, g: &Gear) -> Matrix2<f64> {
    let jv = p.vehicle.j;
    let c = g.k_sun * g.k_ring * jv;
    Matrix2::new(
        p.engine.j + g.k_sun * g.k_sun * jv,
        c,
        c,
        p.motor.j + g.k_ring * g.k_ring * jv,
    )
}

/// Vector field value plus the algebraic quantities it used.
#[derive(Clone, Copy)]
struct Eval {
    dx: State,
    v2: f64,
    v5: f64,
    /// Torque the carrier delivers to the vehicle (N·m).
    tau_c: f64,
    /// Carrier acceleration (rad/s²).
    a_arm: f64,
}

/// The last evaluation of the vector field at the plant's own state: the outputs after a
/// step and the next step's first RK4 stage evaluate the same state in the same modes, with
/// the same command until the controller samples, so one evaluation serves both. The key is
/// compared bit for bit, so a hit gives exactly what evaluating again would. A copy of the
/// plant may carry it (a hit needs the same state anyway); it is not part of the state
/// document or of equality.
#[derive(Clone, Default)]
pub(super) struct LastEval(RefCell<Option<Memo>>);

/// An evaluation and what it was made at.
#[derive(Clone)]
struct Memo {
    x: State,
    modes: Modes,
    cmd: DriveCommand,
    eval: Eval,
}

impl Memo {
    fn holds(&self, x: &State, m: &Modes, cmd: &DriveCommand) -> bool {
        let reals = |c: &DriveCommand| [c.engine_speed_ref, c.motor_speed_ref, c.load_torque];
        self.modes == *m
            && same_bits(&self.x.data.0[0], &x.data.0[0])
            && same_bits(&reals(&self.cmd), &reals(cmd))
            && (self.cmd.engine_enabled, self.cmd.motor_enabled)
                == (cmd.engine_enabled, cmd.motor_enabled)
    }
}

/// Equal to the bit (0.0 and −0.0 differ, as they may in what follows from them). Without
/// an early exit: a hit compares every element anyway, and this way the compiler vectorizes.
fn same_bits<const K: usize>(a: &[f64; K], b: &[f64; K]) -> bool {
    a.iter()
        .zip(b)
        .fold(0, |d, (a, b)| d | (a.to_bits() ^ b.to_bits()))
        == 0
}

impl PartialEq for LastEval {
    /// A memo, not state: two plants are equal whatever they remember.
    fn eq(&self, _: &LastEval) -> bool {
        true
    }
}

impl fmt::Debug for LastEval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("LastEval")
    }
}

/// Where a wheel reaching the stick band is asked whether static friction can hold it.
#[derive(Clone, Copy)]
enum Held {
    /// At the located event state (Co-Simulation).
    AtTheEvent,
    /// At the state the stick would make (Model Exchange): the breakaway check that follows
    /// asks there too, so the two agree; at the event state a wheel right at the breakaway
    /// torque could stick and break away again at once, without end.
    OnceStuck,
}

fn fired(g0: &[f64; 4], g1: &[f64; 4]) -> bool {
    g0.iter().zip(g1).any(|(a, b)| *a >= 0.0 && *b < 0.0)
}

impl Plant {
    /// The state of a plant from a state document: finite, and as its modes constrain it.
    /// [`Self::finish`] and [`Self::settle`] keep these exactly: a locked clutch holds
    /// ω2 = 0, a stuck wheel ω5 = k_idle·ω2 (ω_arm = 0), an open drive carries i = 0.
    pub(super) fn validate_state(&self) -> Result<(), StateError> {
        let (x, m) = (&self.x, &self.modes);
        for (i, name) in STATE_NAMES.iter().enumerate() {
            ensure(
                x[i].is_finite(),
                format_args!("x[{i}]"),
                Real(x[i]),
                format_args!("{name} must be finite"),
            )?;
        }
        m.validate().map_err(|e| e.within("modes"))?;
        ensure(
            !m.locked || x[W2] == 0.0,
            format_args!("x[{W2}]"),
            Real(x[W2]),
            "ω2 must be 0 while the one-way clutch is locked (modes.locked = true)",
        )?;
        let idle_balance = self.gear.k_idle * x[W2];
        ensure(
            !m.stuck || x[W5] == idle_balance,
            format_args!("x[{W5}]"),
            Real(x[W5]),
            format_args!(
                "ω5 must be k_idle·ω2 = {} while the wheel is stuck (modes.stuck = true)",
                Real(idle_balance)
            ),
        )?;
        for (i, on, drive) in [(I2, m.engine_on, "engine_on"), (I5, m.motor_on, "motor_on")] {
            ensure(
                on || x[i] == 0.0,
                format_args!("x[{i}]"),
                Real(x[i]),
                format_args!(
                    "{} must be 0 while the drive is open (modes.{drive} = false)",
                    STATE_NAMES[i]
                ),
            )?;
        }
        Ok(())
    }

    fn sat(&self, omega: f64) -> f64 {
        sat_scaled(omega * self.coef.inv_band)
    }

    /// The three sat(ω) of state `x` (a stuck carrier has sat = 0).
    fn sats(&self, x: &State, stuck: bool) -> Sats {
        Sats {
            w2: self.sat(x[W2]),
            w5: self.sat(x[W5]),
            arm: if stuck {
                0.0
            } else {
                self.sat(self.gear.omega_arm(x[W2], x[W5]))
            },
        }
    }

    /// Shaft torques without the carrier: K·i − b·ω − load·sat(ω) (N·m).
    fn shaft_torques(&self, x: &State, s: &Sats) -> (f64, f64) {
        let (e, m) = (&self.params.engine, &self.params.motor);
        let q2 = e.k * x[I2] - e.b * x[W2] - e.load * s.w2;
        let q5 = m.k * x[I5] - m.b * x[W5] - m.load * s.w5;
        (q2, q5)
    }

    /// Road load τ_L at carrier speed `w_arm` with `sat_arm` = sat(w_arm) (N·m).
    fn road_load(&self, w_arm: f64, sat_arm: f64, cmd: &DriveCommand) -> f64 {
        let v = &self.params.vehicle;
        v.rolling_torque * sat_arm + v.viscous * w_arm + cmd.load_torque
    }

    /// M⁻¹·q by Cramer's rule: M is a 2×2 SPD matrix for validated parameters
    /// (det ≥ J_e·J_m > 0), for which that is exact to rounding. The mode changes' projections
    /// use it; the vector field multiplies by [`Coefficients::m_inv`].
    fn solve_mass(&self, q: Vector2<f64>) -> Vector2<f64> {
        let (m, det) = (&self.coef.mass, self.coef.det);
        Vector2::new(
            (m[(1, 1)] * q[0] - m[(0, 1)] * q[1]) / det,
            (m[(0, 0)] * q[1] - m[(1, 0)] * q[0]) / det,
        )
    }

    /// Shaft accelerations (rad/s²) and carrier torque τ_c (N·m) in a mode.
    fn accel(&self, x: &State, stuck: bool, locked: bool, cmd: &DriveCommand) -> (f64, f64, f64) {
        self.accel_with(x, &self.sats(x, stuck), stuck, locked, cmd)
    }

    /// [`Self::accel`] with the sat(ω) of `x` already computed.
    #[inline]
    fn accel_with(
        &self,
        x: &State,
        s: &Sats,
        stuck: bool,
        locked: bool,
        cmd: &DriveCommand,
    ) -> (f64, f64, f64) {
        let (q2, q5) = self.shaft_torques(x, s);
        let (g, c) = (&self.gear, &self.coef);
        let jv = self.params.vehicle.j;
        match (stuck, locked) {
            // 0 DOF: the ring balances the carrier reaction.
            (true, true) => (0.0, 0.0, q5 * c.inv_k_ring),
            // 1 DOF along ω5 = k_idle·ω2; τ_c is the constraint torque.
            (true, false) => {
                let tau_c = c.stuck_q2 * q2 + c.stuck_q5 * q5;
                let a2 = (q2 - g.k_sun * tau_c) * c.inv_j2;
                (a2, g.k_idle * a2, tau_c)
            }
            // 1 DOF: the ring drives the carrier alone.
            (false, true) => {
                let w_arm = g.k_ring * x[W5];
                // The engine is held at 0, so this is the carrier speed of `s.arm` unless
                // rounding left a residue in ω2.
                let sat_arm = if x[W2] == 0.0 { s.arm } else { self.sat(w_arm) };
                let tl = self.road_load(w_arm, sat_arm, cmd);
                let a5 = (q5 - g.k_ring * tl) * c.inv_j_ring;
                (0.0, a5, jv * g.k_ring * a5 + tl)
            }
            (false, false) => {
                let tl = self.road_load(g.omega_arm(x[W2], x[W5]), s.arm, cmd);
                let (r2, r5) = (q2 - g.k_sun * tl, q5 - g.k_ring * tl);
                let [m00, m01, m11] = c.m_inv;
                let (a2, a5) = (m00 * r2 + m01 * r5, m01 * r2 + m11 * r5);
                (a2, a5, jv * (g.k_sun * a2 + g.k_ring * a5) + tl)
            }
        }
    }

    /// Net torque that static friction must hold, were the wheel stuck now
    /// (N·m, positive = tends to move the wheel forward): τ_c − τ_ext.
    fn holding_torque(&self, x: &State, locked: bool, cmd: &DriveCommand) -> f64 {
        self.accel(x, true, locked, cmd).2 - cmd.load_torque
    }

    /// Engine acceleration if the clutch were free (rad/s²).
    fn a2_free(&self, x: &State, stuck: bool, cmd: &DriveCommand) -> f64 {
        self.accel(x, stuck, false, cmd).0
    }

    fn omega_arm_of(&self, x: &State, stuck: bool) -> f64 {
        if stuck {
            0.0
        } else {
            self.gear.omega_arm(x[W2], x[W5])
        }
    }

    fn eval(&self, x: &State, m: &Modes, cmd: &DriveCommand) -> Eval {
        let (e, mo) = (&self.params.engine, &self.params.motor);
        let mut dx = State::zeros();
        let (w2, w5, i2, i5) = (x[W2], x[W5], x[I2], x[I5]);
        let mut v2 = 0.0;
        let mut v5 = 0.0;
        if m.engine_on {
            let c = &self.coef.engine;
            let (v, dz) = loop_law(
                e,
                &self.engine_gains,
                c,
                cmd.engine_speed_ref,
                w2,
                i2,
                x[Z2],
            );
            v2 = v;
            dx[Z2] = dz;
            dx[I2] = (v - e.r * i2 - e.k * w2) * c.inv_l;
        }
        if m.motor_on {
            let c = &self.coef.motor;
            let (v, dz) = loop_law(mo, &self.motor_gains, c, cmd.motor_speed_ref, w5, i5, x[Z5]);
            v5 = v;
            dx[Z5] = dz;
            dx[I5] = (v - mo.r * i5 - mo.k * w5) * c.inv_l;
        }
        let s = self.sats(x, m.stuck);
        let (a2, a5, tau_c) = self.accel_with(x, &s, m.stuck, m.locked, cmd);
        dx[W2] = a2;
        dx[W5] = a5;
        let w_arm = self.omega_arm_of(x, m.stuck);
        dx[TH] = w_arm;
        let veh = &self.params.vehicle;
        let p2 = v2 * i2;
        let p5 = v5 * i5;
        dx[E_ENG] = p2;
        dx[E_BAT] = p5;
        dx[E_LOSS] = e.r * i2 * i2
            + mo.r * i5 * i5
            + e.b * w2 * w2
            + mo.b * w5 * w5
            + e.load * s.w2 * w2
            + mo.load * s.w5 * w5
            + veh.rolling_torque * s.arm * w_arm
            + veh.viscous * w_arm * w_arm;
        dx[E_LOAD] = cmd.load_torque * w_arm;
        dx[E_THRU] = p2.abs() + p5.abs();
        let a_arm = if m.stuck {
            0.0
        } else {
            self.gear.omega_arm(a2, a5)
        };
        Eval {
            dx,
            v2,
            v5,
            tau_c,
            a_arm,
        }
    }

    /// What `f` reads of [`Self::eval`] at the plant's own state in its modes (see
    /// [`LastEval`]). The memo's borrow cannot fail: nothing borrows it but this function,
    /// and neither `eval` nor `f` (plain reads) calls back into it.
    fn with_eval_here<R>(&self, cmd: &DriveCommand, f: impl FnOnce(&Eval) -> R) -> R {
        let (x, m) = (&self.x, &self.modes);
        let mut last = self.last_eval.0.borrow_mut();
        let memo = last.get_or_insert_with(|| Memo {
            x: *x,
            modes: *m,
            cmd: *cmd,
            eval: self.eval(x, m, cmd),
        });
        if !memo.holds(x, m, cmd) {
            // Field by field, so that the evaluation is written in place.
            memo.eval = self.eval(x, m, cmd);
            memo.x = *x;
            memo.modes = *m;
            memo.cmd = *cmd;
        }
        f(&memo.eval)
    }

    /// One classic RK4 step of length `h` from the plant's state in its modes.
    fn rk4(&self, cmd: &DriveCommand, h: f64) -> State {
        let (x, m) = (&self.x, &self.modes);
        let k1 = self.with_eval_here(cmd, |e| e.dx);
        let k2 = self.eval(&(x + k1 * (0.5 * h)), m, cmd).dx;
        let k3 = self.eval(&(x + k2 * (0.5 * h)), m, cmd).dx;
        let k4 = self.eval(&(x + k3 * h), m, cmd).dx;
        x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
    }

    /// Event functions of the active mode (∞ for inactive ones).
    fn events(&self, x: &State, cmd: &DriveCommand) -> [f64; 4] {
        let m = &self.modes;
        let mut g = [f64::INFINITY; 4];
        if m.stuck {
            g[BREAK] =
                self.params.vehicle.static_torque - self.holding_torque(x, m.locked, cmd).abs();
        } else {
            let band = if m.armed {
                self.params.stick_speed
            } else {
                0.0
            };
            g[STICK] = m.roll_dir * self.gear.omega_arm(x[W2], x[W5]) - band;
        }
        if m.locked {
            g[UNLOCK] = -self.a2_free(x, m.stuck, cmd);
        } else {
            g[LOCK] = x[W2];
        }
        g
    }

    fn kinetic(&self, x: &State, stuck: bool) -> f64 {
        let w_arm = self.omega_arm_of(x, stuck);
        0.5 * (self.params.engine.j * x[W2] * x[W2]
            + self.params.motor.j * x[W5] * x[W5]
            + self.params.vehicle.j * w_arm * w_arm)
    }

    fn magnetic(&self, x: &State) -> f64 {
        0.5 * (self.params.engine.l * x[I2] * x[I2] + self.params.motor.l * x[I5] * x[I5])
    }

    /// Drive switching for `cmd`, then any release the state calls for.
    pub(crate) fn settle(&mut self, cmd: &DriveCommand) {
        if self.modes.engine_on != cmd.engine_enabled {
            if cmd.engine_enabled {
                self.x[Z2] = self.engine_gains.bumpless_state(self.x[W2], self.x[I2]);
            } else {
                // An open drive carries no current: the inductor energy is dissipated.
                self.x[E_LOSS] += 0.5 * self.params.engine.l * self.x[I2] * self.x[I2];
                self.x[I2] = 0.0;
            }
            self.modes.engine_on = cmd.engine_enabled;
        }
        if self.modes.motor_on != cmd.motor_enabled {
            if cmd.motor_enabled {
                self.x[Z5] = self.motor_gains.bumpless_state(self.x[W5], self.x[I5]);
            } else {
                self.x[E_LOSS] += 0.5 * self.params.motor.l * self.x[I5] * self.x[I5];
                self.x[I5] = 0.0;
            }
            self.modes.motor_on = cmd.motor_enabled;
        }
        self.release(cmd);
    }

    /// Whether [`Self::settle`] with `cmd` would change nothing: no drive to switch, and no
    /// release due (the first round of [`Self::release`] would find none).
    pub(crate) fn settled_for(&self, cmd: &DriveCommand) -> bool {
        let m = &self.modes;
        m.engine_on == cmd.engine_enabled
            && m.motor_on == cmd.motor_enabled
            && !(m.locked && self.a2_free(&self.x, m.stuck, cmd) > 0.0)
            && !(m.stuck
                && self.holding_torque(&self.x, m.locked, cmd).abs()
                    > self.params.vehicle.static_torque)
    }

    /// Releases (clutch unlock, wheel breakaway) the current state calls for.
    /// Only releases happen here, so this terminates after ≤ 2 changes.
    fn release(&mut self, cmd: &DriveCommand) {
        for _ in 0..3 {
            let mut changed = false;
            if self.modes.locked && self.a2_free(&self.x, self.modes.stuck, cmd) > 0.0 {
                self.modes.locked = false;
                changed = true;
            }
            if self.modes.stuck {
                let h = self.holding_torque(&self.x, self.modes.locked, cmd);
                if h.abs() > self.params.vehicle.static_torque {
                    self.break_away(h);
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
    }

    fn break_away(&mut self, hold: f64) {
        self.modes.stuck = false;
        self.modes.roll_dir = if hold < 0.0 { -1.0 } else { 1.0 };
        self.modes.armed = false;
    }

    /// Sticks the wheel: inelastic projection onto ω_arm = 0 (minimum kinetic
    /// energy change in the mass metric), the removed energy booked as loss.
    fn stick(&mut self) {
        let ke0 = self.kinetic(&self.x, false);
        if self.modes.locked {
            self.x[W5] = 0.0;
        } else {
            let g = Vector2::new(self.gear.k_sun, self.gear.k_ring);
            let v = Vector2::new(self.x[W2], self.x[W5]);
            let u = self.solve_mass(g);
            let v = v - u * (g.dot(&v) / g.dot(&u));
            self.x[W2] = v[0];
            self.x[W5] = self.gear.k_idle * v[0];
        }
        self.modes.stuck = true;
        self.x[E_LOSS] += ke0 - self.kinetic(&self.x, true);
    }

    /// Locks the clutch: projection onto ω2 = 0, energy booked as loss.
    fn lock(&mut self) {
        let ke0 = self.kinetic(&self.x, self.modes.stuck);
        if self.modes.stuck {
            self.x[W5] = 0.0;
        } else {
            let u = self.solve_mass(Vector2::new(1.0, 0.0));
            self.x[W5] -= u[1] * self.x[W2] / u[0];
        }
        self.x[W2] = 0.0;
        self.modes.locked = true;
        self.x[E_LOSS] += ke0 - self.kinetic(&self.x, self.modes.stuck);
    }

    /// Applies the transitions whose event function is negative at the
    /// located event state. `held`: whether static friction can hold the wheel when it
    /// reaches the stick band (Co-Simulation asks at the located state; Model Exchange at the
    /// state the stick would make, see [`Plant::me_event`]).
    fn transitions(&mut self, g0: &[f64; 4], g: &[f64; 4], cmd: &DriveCommand, held: Held) {
        let hit = |k: usize| g0[k] >= 0.0 && g[k] < 0.0;
        let limit = self.params.vehicle.static_torque;
        if hit(STICK) {
            let holdable = match held {
                Held::AtTheEvent => {
                    self.holding_torque(&self.x, self.modes.locked, cmd).abs() <= limit
                }
                Held::OnceStuck => {
                    let mut stuck = self.clone();
                    stuck.stick();
                    stuck
                        .holding_torque(&stuck.x, stuck.modes.locked, cmd)
                        .abs()
                        <= limit
                }
            };
            if holdable {
                self.stick();
            } else if self.modes.armed {
                // Entered the band but driven through: watch the zero crossing.
                self.modes.armed = false;
            } else {
                // Crossed zero and driven on: a reversal.
                self.modes.roll_dir = -self.modes.roll_dir;
            }
        }
        if hit(BREAK) && self.modes.stuck {
            let h = self.holding_torque(&self.x, self.modes.locked, cmd);
            self.break_away(h);
        }
        if hit(LOCK) && !self.modes.locked {
            self.lock();
        }
        if hit(UNLOCK) && self.modes.locked {
            self.modes.locked = false;
        }
    }

    /// Speeds below `SPEED_FLOOR` and currents below `CURRENT_FLOOR` become exactly 0, their
    /// kinetic and magnetic energy booked as loss. A coasting shaft decays exponentially and
    /// never reaches 0 by itself: without the floor it ends in the subnormal numbers, where
    /// every operation is slow and rounding is absolute.
    fn floor_small(&mut self) {
        let x = &self.x;
        let tiny = |v: f64, floor: f64| v != 0.0 && v.abs() < floor;
        if !(tiny(x[W2], SPEED_FLOOR)
            || tiny(x[W5], SPEED_FLOOR)
            || tiny(x[I2], CURRENT_FLOOR)
            || tiny(x[I5], CURRENT_FLOOR)
            || tiny(x[Z2], CURRENT_FLOOR)
            || tiny(x[Z5], CURRENT_FLOOR))
        {
            return;
        }
        let stuck = self.modes.stuck;
        let e0 = self.kinetic(&self.x, stuck) + self.magnetic(&self.x);
        for (i, floor) in [
            (W2, SPEED_FLOOR),
            (W5, SPEED_FLOOR),
            (I2, CURRENT_FLOOR),
            (I5, CURRENT_FLOOR),
            (Z2, CURRENT_FLOOR),
            (Z5, CURRENT_FLOOR),
        ] {
            if self.x[i].abs() < floor {
                self.x[i] = 0.0;
            }
        }
        if stuck {
            // The gear identity of a stuck wheel, which `finish` would restore anyway.
            self.x[W5] = self.gear.k_idle * self.x[W2];
        }
        self.x[E_LOSS] += e0 - (self.kinetic(&self.x, stuck) + self.magnetic(&self.x));
    }

    /// End-of-substep bookkeeping: the floor, exact constraints, arming.
    fn finish(&mut self, cmd: &DriveCommand) {
        self.floor_small();
        if self.modes.locked {
            self.x[W2] = 0.0;
        }
        if self.modes.stuck {
            // Remove rounding drift: the constraint holds exactly.
            self.x[W5] = self.gear.k_idle * self.x[W2];
            return;
        }
        if !self.modes.armed {
            let w = self.modes.roll_dir * self.gear.omega_arm(self.x[W2], self.x[W5]);
            if w > self.params.stick_speed {
                self.modes.armed = true;
            } else if w >= 0.0 {
                // Degenerate case: never left the band, now decelerating
                // towards 0 (asymptotically, sat being smooth).
                let m = self.modes;
                let decel = m.roll_dir * self.eval(&self.x, &m, cmd).a_arm < 0.0;
                if decel
                    && self.holding_torque(&self.x, m.locked, cmd).abs()
                        <= self.params.vehicle.static_torque
                {
                    self.stick();
                }
            }
        }
    }

    /// One internal step of length `h` from time `t` (s) with transitions located inside;
    /// `report` hears of each mode change with its time.
    pub(crate) fn step(&mut self, cmd: &DriveCommand, h: f64, t: f64, report: &mut Report<'_>) {
        let tol = 1e-12 * self.params.solver_step;
        let mut left = h;
        let mut t = t;
        for _ in 0..MAX_EVENTS {
            let g0 = self.events(&self.x, cmd);
            let x1 = self.rk4(cmd, left);
            let g1 = self.events(&x1, cmd);
            if !fired(&g0, &g1) {
                self.x = x1;
                let before = self.modes;
                self.finish(cmd);
                ModeChange::between(&before, &self.modes, t + left, report);
                return;
            }
            // Bisection on the sub-step length: `lo` has no event, `hi` has.
            let (mut lo, mut hi, mut xh, mut gh) = (0.0, left, x1, g1);
            while hi - lo > tol {
                let mid = 0.5 * (lo + hi);
                let xm = self.rk4(cmd, mid);
                let gm = self.events(&xm, cmd);
                if fired(&g0, &gm) {
                    (hi, xh, gh) = (mid, xm, gm);
                } else {
                    lo = mid;
                }
            }
            self.x = xh;
            let before = self.modes;
            self.transitions(&g0, &gh, cmd, Held::AtTheEvent);
            self.finish(cmd);
            self.release(cmd);
            ModeChange::between(&before, &self.modes, t + hi, report);
            t += hi;
            left -= hi;
            if left <= tol {
                return;
            }
        }
        self.x = self.rk4(cmd, left);
        let before = self.modes;
        self.finish(cmd);
        ModeChange::between(&before, &self.modes, t + left, report);
    }

    pub fn outputs_now(&self, cmd: &DriveCommand) -> PlantOutputs {
        let x = &self.x;
        let (v2, v5, tau_c) = self.with_eval_here(cmd, |e| (e.v2, e.v5, e.tau_c));
        let (e, m) = (&self.params.engine, &self.params.motor);
        PlantOutputs {
            omega2: x[W2],
            omega5: x[W5],
            omega_arm: self.omega_arm_of(x, self.modes.stuck),
            theta_arm: x[TH],
            v2,
            v5,
            i2: x[I2],
            i5: x[I5],
            tau2: e.k * x[I2],
            tau5: m.k * x[I5],
            wheel_torque: tau_c,
            engine_power: v2 * x[I2],
            battery_power: v5 * x[I5],
            engine_energy: x[E_ENG],
            battery_energy: x[E_BAT],
            stored_energy: self.kinetic(x, self.modes.stuck) + self.magnetic(x),
            loss_energy: x[E_LOSS],
            load_energy: x[E_LOAD],
            throughput_energy: x[E_THRU],
            wheel_stuck: self.modes.stuck,
            clutch_locked: self.modes.locked,
        }
    }
}

/// Model Exchange: the number of continuous states (the state vector) and of event
/// indicators (the four event functions, and the arming of a rolling wheel).
pub const ME_STATES: usize = N;
pub const ME_INDICATORS: usize = 7;
/// The event-indicator slots of a rolling wheel that has not left the stick band since it
/// broke away: arming (it leaves the band), and the two conditions of its asymptotic
/// re-stick (it decelerates, and static friction can hold it), which `Plant::step` checks
/// at the end of every RK4 step.
const ARM: usize = 4;
/// Model Exchange locks the clutch when ω2 goes below minus this (rad/s), not below 0: an
/// engine coasting to rest with its drive open approaches 0 asymptotically (Co-Simulation's
/// floor ends the decay at exactly 0), and an importer's solver error of that size must not
/// lock the clutch. An engine that really turns back crosses it within a tiny fraction of
/// a second more.
const LOCK_MARGIN: f64 = 1e-9;
const SLOWING: usize = 5;
const HOLDABLE: usize = 6;

/// What each state is, for the nominal values and for messages.
pub const ME_STATE_NAMES: [&str; N] = STATE_NAMES;

/// Model Exchange: the importer's solver integrates the vector field of `Plant::step`'s RK4
/// in the current modes; every mode change `Plant::step` locates by bisection is an event
/// indicator crossing zero instead (value > 0: no event; an inactive one is 1), and event mode
/// applies the same transitions. A crossing of an indicator is the event's condition met
/// strictly (as in the bisection), so a state right at a boundary does not switch and the
/// indicators after an event are ≥ 0: the root finder of an importer sees no chattering.
impl Plant {
    /// The continuous states, in the order of the state vector.
    pub fn me_states(&self) -> [f64; N] {
        let mut x = [0.0; N];
        x.copy_from_slice(self.x.as_slice());
        x
    }

    /// New continuous states (finite: the layer checked them), projected onto the current
    /// modes' constraints: the importer integrates within the modes, whose vector field keeps
    /// a locked clutch's ω2 = 0, a stuck wheel's ω5 = k_idle·ω2 and an open drive's i = 0,
    /// but only to the solver's rounding (or not at all, from a careless importer); the
    /// plant's state is always one its modes allow.
    pub fn me_set_states(&mut self, x: &[f64; N]) {
        self.x.copy_from_slice(x);
        let m = self.modes;
        if m.locked {
            self.x[W2] = 0.0;
        }
        if m.stuck {
            self.x[W5] = self.gear.k_idle * self.x[W2];
        }
        if !m.engine_on {
            self.x[I2] = 0.0;
        }
        if !m.motor_on {
            self.x[I5] = 0.0;
        }
    }

    /// Nominal magnitudes for the solver's error weights (its absolute tolerance is its
    /// relative tolerance times these): 1 for the speeds, the angle, the currents and the
    /// loop integrators, so that the error on a speed stays far inside the stick band
    /// (`vehicle.stick_speed`) a wheel creeps into before it sticks; the energy of the
    /// vehicle at the motor's no-load wheel speed (at least 1 J) for the accumulators.
    pub fn me_nominals(&self) -> [f64; N] {
        let (m, g) = (&self.params.motor, &self.gear);
        let w_arm = g.k_ring * m.v_max / m.k;
        let energy = (0.5 * self.params.vehicle.j * w_arm * w_arm).max(1.0);
        let mut n = [1.0; N];
        for i in [E_ENG, E_BAT, E_LOSS, E_LOAD, E_THRU] {
            n[i] = energy;
        }
        n
    }

    /// dx/dt at the current state in the current modes (the RK4's vector field). Evaluated
    /// once per state, command and modes (the plant remembers its last evaluation): an
    /// importer reading the derivatives one by one, and the outputs at the same state, pay
    /// for one evaluation.
    pub fn me_derivatives(&self, cmd: &DriveCommand) -> [f64; N] {
        let mut dx = [0.0; N];
        self.with_eval_here(cmd, |e| dx.copy_from_slice(e.dx.as_slice()));
        dx
    }

    /// The event indicators: stick, breakaway, clutch lock, clutch release (the event
    /// functions of the bisection), and for a wheel still in the stick band since it broke
    /// away, arming and the two conditions of its asymptotic re-stick; 1 where the mode makes
    /// one inactive. An event is due where one changes sign; event mode then applies what
    /// the state calls for (the re-stick needs both of its conditions).
    ///
    /// An event function is often exactly 0 when its mode begins (an engine at rest has no
    /// acceleration to release its clutch with, a wheel breaks away at speed 0), and a root
    /// finder that starts at 0 cannot tell a later negative value from its start (CVODE and
    /// fmpy's Euler both ignore it). The smallest positive normal number added to each
    /// makes that 0 positive: the indicator crosses when its event function goes below 0,
    /// as `Plant::step`'s bisection sees it, and nowhere else.
    pub fn me_indicators(&self, cmd: &DriveCommand) -> [f64; ME_INDICATORS] {
        let g = self.events(&self.x, cmd);
        let mut z = [1.0; ME_INDICATORS];
        let m = &self.modes;
        let active = [!m.stuck, m.stuck, !m.locked, m.locked];
        for k in 0..4 {
            if active[k] {
                z[k] = g[k] + f64::MIN_POSITIVE;
            }
        }
        if active[LOCK] {
            z[LOCK] = g[LOCK] + LOCK_MARGIN;
        }
        if !m.stuck && !m.armed {
            let w = m.roll_dir * self.gear.omega_arm(self.x[W2], self.x[W5]);
            z[ARM] = self.params.stick_speed - w;
            let (a2, a5, _) = self.accel(&self.x, false, m.locked, cmd);
            z[SLOWING] = m.roll_dir * self.gear.omega_arm(a2, a5) + f64::MIN_POSITIVE;
            let hold = self.holding_torque(&self.x, m.locked, cmd).abs();
            z[HOLDABLE] = self.params.vehicle.static_torque - hold + f64::MIN_POSITIVE;
        }
        z
    }

    /// Event mode: the drive switching `cmd` asks for, then every transition the state calls
    /// for (an indicator below 0), with the end-of-step bookkeeping of `Plant::step` (exact
    /// constraints, arming, the floor, an asymptotic re-stick), until nothing changes.
    /// Whether the continuous states changed.
    pub fn me_event(&mut self, cmd: &DriveCommand, t: f64, report: &mut Report<'_>) -> bool {
        let (x0, modes0) = (self.x, self.modes);
        self.settle(cmd);
        for _ in 0..MAX_EVENTS {
            let before = (self.x, self.modes);
            let z = self.me_indicators(cmd);
            let g = [z[STICK], z[BREAK], z[LOCK], z[UNLOCK]];
            // From a state with no event (0 ≥ 0), so a negative indicator is a crossing.
            self.transitions(&[0.0; 4], &g, cmd, Held::OnceStuck);
            self.finish(cmd);
            self.release(cmd);
            if (self.x, self.modes) == before {
                break;
            }
        }
        ModeChange::between(&modes0, &self.modes, t, report);
        self.x != x0
    }

    /// After an integrator step: whether event mode is due although no indicator crossed —
    /// the asymptotic re-stick of a wheel that never left the stick band, which
    /// `Plant::step` checks at the end of every RK4 step (a step event).
    pub fn me_step_event(&self, cmd: &DriveCommand) -> bool {
        let m = self.modes;
        if m.stuck || m.armed {
            return false;
        }
        let w = m.roll_dir * self.gear.omega_arm(self.x[W2], self.x[W5]);
        (0.0..=self.params.stick_speed).contains(&w)
            && m.roll_dir * self.eval(&self.x, &m, cmd).a_arm < 0.0
            && self.holding_torque(&self.x, m.locked, cmd).abs()
                <= self.params.vehicle.static_torque
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::PlantParams;

    fn drive(engine: bool, motor: bool, engine_ref: f64, motor_ref: f64) -> DriveCommand {
        DriveCommand {
            engine_enabled: engine,
            motor_enabled: motor,
            engine_speed_ref: engine_ref,
            motor_speed_ref: motor_ref,
            load_torque: 0.0,
        }
    }

    /// Coasting with the engine failed (open engine drive) decays the speeds towards 0 for
    /// ever (the wheel sticks, the unlocked engine shaft decays exponentially): the floor makes
    /// them exactly 0 instead of subnormal, and energy still closes.
    #[test]
    fn a_long_coast_with_the_engine_failed_never_goes_subnormal() {
        let mut p = Plant::new(&PlantParams::default()).expect("default parameters");
        let h = p.params.solver_step;
        let stored = |p: &Plant| p.kinetic(&p.x, p.modes.stuck) + p.magnetic(&p.x);
        let e0 = stored(&p);
        let mut worst: f64 = 0.0;
        // Drive off, then the engine fails: once with the motor open too (free coast), once
        // with the motor holding 0 rad/s; each long enough for every speed to die out.
        let phases = [
            (5.0, drive(true, true, 3.0, 4.0), false),
            (60.0, drive(false, false, 0.0, 0.0), true),
            (5.0, drive(true, true, 3.0, 4.0), false),
            (60.0, drive(false, true, 0.0, 0.0), true),
        ];
        for (secs, cmd, coast) in phases {
            let mut smallest = f64::INFINITY;
            for _ in 0..(secs / h).round() as usize {
                p.advance(&cmd, h);
                for (i, v) in p.x.iter().enumerate() {
                    assert!(!v.is_subnormal(), "x[{i}] = {v:e} ({})", STATE_NAMES[i]);
                }
                if p.x[W2] != 0.0 {
                    smallest = smallest.min(p.x[W2].abs());
                }
                let e_in = p.x[E_ENG] + p.x[E_BAT];
                let out = stored(&p) - e0 + p.x[E_LOSS] + p.x[E_LOAD];
                worst = worst.max((e_in - out).abs() / p.x[E_THRU].max(1.0));
                if p.modes.stuck {
                    assert_eq!(p.x[W5], p.gear.k_idle * p.x[W2], "gear identity when stuck");
                }
            }
            if coast {
                assert!(p.modes.stuck && !p.modes.locked, "{:?}", p.modes);
                // Approached 0 asymptotically (no lock event), then the floor ended it.
                assert!(smallest < 1e-25, "ω2 decayed to {smallest:e}");
                assert_eq!((p.x[W2], p.x[W5]), (0.0, 0.0), "exactly at rest: {:?}", p.x);
            }
        }
        assert!(
            worst < 1e-6,
            "energy closes: worst residual {worst:e} of throughput"
        );
    }

    /// The remembered evaluation changes nothing: a plant that remembers steps and reports
    /// exactly as one that must evaluate afresh, and along a drive through every mode, an
    /// evaluation remembered for one command, state or mode is never taken for another
    /// (each part of the key, changed alone, must give the fresh result).
    #[test]
    fn the_remembered_evaluation_is_the_evaluation() {
        let mut p = Plant::new(&PlantParams::default()).expect("default parameters");
        let h = p.params.solver_step;
        let forget = |p: &Plant| Plant {
            last_eval: LastEval::default(),
            ..p.clone()
        };
        let mut fresh = forget(&p);
        let bits = |dx: [f64; N]| dx.map(f64::to_bits);
        let mut seen = (false, false);
        for k in 0..6000 {
            let t = k as f64 * h;
            let cmd = match (k / 500) % 6 {
                0 | 5 => drive(false, false, 0.0, 0.0),
                1 => drive(true, false, 3.0, 0.0),
                2 => drive(true, true, 3.0, 4.0),
                3 => drive(false, true, 0.0, -2.0),
                _ => drive(true, true, 0.0, 0.0),
            };
            // Remember the evaluation for `cmd` at this state, then ask for others.
            let _ = p.outputs_now(&cmd);
            let mut other_ref = cmd;
            other_ref.motor_speed_ref = f64::from_bits(cmd.motor_speed_ref.to_bits() + 1);
            let mut other_zero = cmd;
            other_zero.load_torque = -0.0;
            let mut other_drive = cmd;
            other_drive.engine_enabled = !cmd.engine_enabled;
            for c in [cmd, other_ref, other_zero, other_drive] {
                let want = bits(forget(&p).me_derivatives(&c));
                assert_eq!(bits(p.me_derivatives(&c)), want, "t = {t}, {c:?}");
                let _ = p.outputs_now(&cmd);
            }
            for change in 0..4 {
                let mut q = p.clone();
                match change {
                    0 => q.modes.stuck = !q.modes.stuck,
                    1 => q.modes.locked = !q.modes.locked,
                    2 => q.modes.motor_on = !q.modes.motor_on,
                    _ => q.x[I5] = f64::from_bits(q.x[I5].to_bits() ^ 1),
                }
                let want = bits(forget(&q).me_derivatives(&cmd));
                assert_eq!(
                    bits(q.me_derivatives(&cmd)),
                    want,
                    "t = {t}, change {change}"
                );
            }
            p.advance(&cmd, h);
            fresh.advance(&cmd, h);
            fresh = forget(&fresh);
            assert!(
                same_bits(&p.x.data.0[0], &fresh.x.data.0[0]) && p.modes == fresh.modes,
                "state at t = {t}: {:?} against {:?}",
                p.x,
                fresh.x
            );
            seen = (seen.0 || p.modes.stuck, seen.1 || p.modes.locked);
        }
        assert_eq!(
            seen,
            (true, true),
            "the drive met a stuck wheel and a locked clutch"
        );
    }

    /// Multiplying by the precomputed reciprocals is the same dynamics as dividing: in every
    /// mode, over states across the friction band and far outside it, the accelerations and
    /// the carrier torque agree with the quotient form of the equations (the mass matrix
    /// solved by LU) to rounding.
    #[test]
    fn the_reciprocals_agree_with_the_quotients() {
        // Parameters that differ from each other, so that a coefficient built from the
        // wrong one shows.
        let mut params = PlantParams::default();
        (params.engine.j, params.motor.j, params.vehicle.j) = (0.013, 0.021, 0.7);
        (params.engine.b, params.motor.b) = (0.07, 0.11);
        params.friction_band = 0.02;
        params.vehicle.rolling_torque = 0.4;
        (
            params.engine.l,
            params.motor.l,
            params.engine.r,
            params.motor.r,
        ) = (0.4, 0.3, 1.3, 0.8);
        let p = Plant::new(&params).expect("valid parameters");
        let (g, e, m, v) = (
            &p.gear,
            &p.params.engine,
            &p.params.motor,
            &p.params.vehicle,
        );
        let cmd = DriveCommand {
            load_torque: 3.0,
            ..drive(true, true, 0.0, 0.0)
        };
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = |scale: f64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            scale * ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
        };
        let mut worst: f64 = 0.0;
        for k in 0..4000 {
            let mut x = State::zeros();
            let speed = if k % 2 == 0 { 0.2 } else { 200.0 };
            (x[W2], x[W5], x[I2], x[I5]) = (next(speed), next(speed), next(40.0), next(40.0));
            (x[Z2], x[Z5]) = (next(40.0), next(40.0));
            // The drives: the loop law and the armature equation (the voltage saturates
            // for part of the samples, so the anti-windup term acts).
            let modes = Modes {
                engine_on: true,
                motor_on: true,
                ..Modes::initial()
            };
            let dx = p.eval(&x, &modes, &drive(true, true, 2.0, -3.0)).dx;
            for (mp, gains, (w, i, z, r), (di, dz)) in [
                (
                    e,
                    &p.engine_gains,
                    (x[W2], x[I2], x[Z2], 2.0),
                    (dx[I2], dx[Z2]),
                ),
                (
                    m,
                    &p.motor_gains,
                    (x[W5], x[I5], x[Z5], -3.0),
                    (dx[I5], dx[Z5]),
                ),
            ] {
                let i_cmd = z - gains.kp * w;
                let v_unsat = mp.k * w + mp.r * i_cmd + gains.kc * (i_cmd - i);
                let v = v_unsat.clamp(-mp.v_max, mp.v_max);
                let want_dz = gains.ki * (r - w) + gains.kaw * (v - v_unsat) / (mp.r + gains.kc);
                let want_di = (v - mp.r * i - mp.k * w) / mp.l;
                let volts = v_unsat.abs() + mp.k * w.abs() + mp.r * i.abs();
                worst = worst.max((di - want_di).abs() / (volts / mp.l));
                worst = worst.max((dz - want_dz).abs() / (gains.ki * (r.abs() + w.abs()) + volts));
            }
            let sat = |w: f64| (w / p.params.friction_band).tanh();
            let q2 = e.k * x[I2] - e.b * x[W2] - e.load * sat(x[W2]);
            let q5 = m.k * x[I5] - m.b * x[W5] - m.load * sat(x[W5]);
            for (stuck, locked) in [(false, false), (true, false), (false, true), (true, true)] {
                let got = p.accel(&x, stuck, locked, &cmd);
                let want = match (stuck, locked) {
                    (true, true) => (0.0, 0.0, q5 / g.k_ring),
                    (true, false) => {
                        let tau = (g.k_sun * q2 / e.j + g.k_ring * q5 / m.j)
                            / (g.k_sun * g.k_sun / e.j + g.k_ring * g.k_ring / m.j);
                        let a2 = (q2 - g.k_sun * tau) / e.j;
                        (a2, g.k_idle * a2, tau)
                    }
                    (false, true) => {
                        let w = g.k_ring * x[W5];
                        let tl = v.rolling_torque * sat(w) + v.viscous * w + cmd.load_torque;
                        let a5 = (q5 - g.k_ring * tl) / (m.j + g.k_ring * g.k_ring * v.j);
                        (0.0, a5, v.j * g.k_ring * a5 + tl)
                    }
                    (false, false) => {
                        let w = g.omega_arm(x[W2], x[W5]);
                        let tl = v.rolling_torque * sat(w) + v.viscous * w + cmd.load_torque;
                        let r = Vector2::new(q2 - g.k_sun * tl, q5 - g.k_ring * tl);
                        let a = mass(&p.params, g).lu().solve(&r).expect("M is SPD");
                        (a[0], a[1], v.j * (g.k_sun * a[0] + g.k_ring * a[1]) + tl)
                    }
                };
                // Relative to the torques that enter (an acceleration near 0 is a difference
                // of large terms, and rounding is relative to those).
                let torque = q2.abs() + q5.abs() + cmd.load_torque.abs();
                let accel = torque / e.j.min(m.j);
                for (a, b, scale) in [
                    (got.0, want.0, accel),
                    (got.1, want.1, accel),
                    (got.2, want.2, torque),
                ] {
                    worst = worst.max((a - b).abs() / scale);
                }
            }
        }
        assert!(
            worst < 1e-13,
            "largest difference {worst:e} of the torques' scale"
        );
    }

    /// The floor books what it drops as loss, to the last bit of the stored energy.
    #[test]
    fn the_floor_books_the_dropped_energy() {
        let mut p = Plant::new(&PlantParams::default()).expect("default parameters");
        p.modes.stuck = false;
        p.modes.locked = false;
        p.modes.engine_on = true;
        p.x[W2] = 0.5 * SPEED_FLOOR;
        p.x[W5] = 4.0 * SPEED_FLOOR;
        p.x[I2] = -0.5 * CURRENT_FLOOR;
        let before = p.kinetic(&p.x, false) + p.magnetic(&p.x);
        p.floor_small();
        assert_eq!((p.x[W2], p.x[I2], p.x[W5]), (0.0, 0.0, 4.0 * SPEED_FLOOR));
        let after = p.kinetic(&p.x, false) + p.magnetic(&p.x);
        // The cross term of the carrier's kinetic energy changes too: booked exactly.
        assert_eq!(p.x[E_LOSS], before - after);
        assert!(
            p.x[E_LOSS] != 0.0 && p.x[E_LOSS].abs() < 1e-9,
            "{:e}",
            p.x[E_LOSS]
        );
        // Nothing below the floor: nothing changes, to the bit.
        let q = p.clone();
        p.floor_small();
        assert_eq!(p, q);
    }
}
