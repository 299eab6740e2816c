//! The whole model: plant + controller on one clock (MODEL.md §5).
//!
//! Time is sliced on two global grids anchored at the start time: the solver grid
//! t0 + n·`solver.step` and the controller grid t0 + k·`controller.period`. Whatever the
//! communication points, the plant is advanced between consecutive points of the union of
//! both grids (and the communication points themselves), so communication points that lie on
//! the solver grid leave the trajectory bit for bit unchanged.

use crate::controller::{
    Controller, ControllerError, ControllerEvent, ControllerParams, DrivingCondition, Inputs,
};
use crate::plant::{
    DriveCommand, Gear, Plant, PlantError, PlantOutputs, PlantParams, ME_INDICATORS, ME_STATES,
};
use crate::state_error::{ensure, part, Real, StateError};
use fuzzy::{Engine, RuleBase};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Largest |time| (s) the model's clock accepts. Beyond it the spacing of doubles
/// (ulp(1e10) ≈ 2e-6 s) nears the finest grid (solver.step ≥ 1e-7 s): the grid points
/// t0 + n·h would stop advancing and a step would never end.
pub const MAX_TIME: f64 = 1e10;

/// Most solver and controller intervals one [`System::advance_to`] may take (at about 1 µs
/// each, minutes of CPU): a longer step is refused up front rather than seeming to hang the
/// importer. Split such a step into several.
pub const MAX_INTERVALS_PER_ADVANCE: f64 = 1e8;

/// Every model parameter.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    pub plant: PlantParams,
    pub controller: ControllerParams,
}

/// Why the model cannot be built or cannot go on.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    Plant(PlantError),
    Controller(ControllerError),
    /// The integration produced a non-finite value (a parameter set far outside its design).
    NotFinite {
        variable: &'static str,
        time: f64,
    },
    /// A start or end time outside ±[`MAX_TIME`].
    TimeOutOfRange {
        time: f64,
    },
    /// A step longer than [`MAX_INTERVALS_PER_ADVANCE`] grid intervals.
    StepTooLong {
        from: f64,
        to: f64,
        intervals: f64,
        interval: f64,
    },
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::Plant(e) => e.fmt(f),
            ModelError::Controller(e) => e.fmt(f),
            ModelError::NotFinite { variable, time } => write!(
                f,
                "{variable} became non-finite at t = {time} s (the inputs or the parameter set make the dynamics unstable for solver.step)"
            ),
            ModelError::TimeOutOfRange { time } => write!(
                f,
                "time {time} s is outside [-{MAX_TIME:e}, {MAX_TIME:e}] s, where the fixed-step grids can no longer be resolved"
            ),
            ModelError::StepTooLong {
                from,
                to,
                intervals,
                interval,
            } => write!(
                f,
                "the step from t = {from} s to {to} s spans {intervals:.3e} grid intervals of {interval} s; at most {MAX_INTERVALS_PER_ADVANCE:e} per step (split it into shorter steps)"
            ),
        }
    }
}

impl std::error::Error for ModelError {}

impl From<PlantError> for ModelError {
    fn from(e: PlantError) -> Self {
        ModelError::Plant(e)
    }
}

impl From<ControllerError> for ModelError {
    fn from(e: ControllerError) -> Self {
        ModelError::Controller(e)
    }
}

/// The model's outputs at the current instant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    pub engine_speed: f64,
    pub motor_speed: f64,
    pub wheel_speed: f64,
    pub wheel_angle: f64,
    pub engine_voltage: f64,
    pub motor_voltage: f64,
    pub engine_current: f64,
    pub motor_current: f64,
    pub engine_torque: f64,
    pub motor_torque: f64,
    pub wheel_torque: f64,
    pub battery_power: f64,
    pub battery_energy: f64,
    pub engine_power: f64,
    pub engine_energy: f64,
    pub driving_condition: DrivingCondition,
    pub speed_target: f64,
    pub stored_energy: f64,
    pub loss_energy: f64,
    pub load_energy: f64,
    pub wheel_stuck: bool,
    pub clutch_locked: bool,
    pub engine_enabled: bool,
    pub motor_enabled: bool,
    pub reverse_engaged: bool,
    pub engine_speed_ref: f64,
    pub motor_speed_ref: f64,
    pub flc_accelerator: f64,
    pub flc_accelerator_rate: f64,
    pub flc_brake: f64,
    pub flc_brake_rate: f64,
    pub flc_acceleration: f64,
    pub flc_deceleration: f64,
}

impl Outputs {
    /// Before the model runs: at rest, the wheel stuck and the clutch locked (a standing
    /// vehicle), both drives open, everything else 0.
    pub fn at_rest() -> Outputs {
        Outputs {
            wheel_stuck: true,
            clutch_locked: true,
            ..Outputs::default()
        }
    }
}

/// The state document: the serialized form of a [`System`], plain data that anything can
/// read and write (an FMU state file, JSON). The FLC is stored as its rule base plus its
/// memory. A document becomes a [`System`] only through `System::try_from`, which checks
/// it like a fresh model; the only way to build one that passes is from a `System`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SystemData {
    #[serde(with = "fuzzy::as_json")]
    pub rule_base: RuleBase,
    /// The FLC's hold memory, one value per output of the rule base.
    pub held_outputs: Vec<f64>,
    pub plant: Plant,
    pub controller: Controller,
    /// t0 (s).
    pub start_time: f64,
    /// t (s).
    pub time: f64,
    /// Index n of the next solver grid point t0 + n·`solver.step`.
    pub next_grid: u64,
    /// Index k of the next controller sample t0 + k·`controller.period`.
    pub next_sample: u64,
}

/// Plant, controller and FLC on the shared clock.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(into = "SystemData", try_from = "SystemData")]
pub struct System {
    rule_base: RuleBase,
    engine: Engine,
    plant: Plant,
    controller: Controller,
    start_time: f64,
    time: f64,
    /// Index n of the next solver grid point t0 + n·step.
    next_grid: u64,
    /// Index k of the next controller sample t0 + k·period.
    next_sample: u64,
}

impl From<System> for SystemData {
    fn from(s: System) -> SystemData {
        SystemData {
            held_outputs: s.engine.held_outputs().to_vec(),
            rule_base: s.rule_base,
            plant: s.plant,
            controller: s.controller,
            start_time: s.start_time,
            time: s.time,
            next_grid: s.next_grid,
            next_sample: s.next_sample,
        }
    }
}

impl TryFrom<SystemData> for System {
    type Error = StateError;
    /// A document from elsewhere is checked like a fresh model, every component against the
    /// parameters it carries (see each `validate`): the rule base and the FLC memory, the
    /// plant, the controller, and the clock (grid indices that do not belong to the time
    /// would replay or skip intervals, a zero step or period would never end a step).
    fn try_from(d: SystemData) -> Result<System, StateError> {
        let mut engine = Engine::new(&d.rule_base).map_err(|e| part("rule_base", e))?;
        let n = engine.output_count();
        ensure(
            d.held_outputs.len() == n,
            "held_outputs",
            format_args!("{} values", d.held_outputs.len()),
            format_args!("must hold one value per output of the rule base ({n})"),
        )?;
        for (i, &y) in d.held_outputs.iter().enumerate() {
            ensure(
                y.is_finite(),
                format_args!("held_outputs[{i}]"),
                Real(y),
                "must be finite",
            )?;
        }
        engine
            .set_held_outputs(&d.held_outputs)
            .map_err(|e| part("held_outputs", e))?;
        d.plant.validate().map_err(|e| e.within("plant"))?;
        let motor = &d.plant.params().motor;
        d.controller
            .validate(d.plant.gear(), &engine, motor.v_max, motor.k)
            .map_err(|e| e.within("controller"))?;
        let system = System {
            rule_base: d.rule_base,
            engine,
            plant: d.plant,
            controller: d.controller,
            start_time: d.start_time,
            time: d.time,
            next_grid: d.next_grid,
            next_sample: d.next_sample,
        };
        system.check_clock()?;
        Ok(system)
    }
}

/// A communication point within this of a grid point (s) is that grid point: the master's
/// clock (often a running sum of step sizes) drifts by rounding, and the model's own clock
/// stays exactly on the grid.
fn snap_tolerance(solver_step: f64, t: f64) -> f64 {
    1e-7 * solver_step + 8.0 * f64::EPSILON * t.abs()
}

impl System {
    /// Validates everything and starts at rest at `start_time`.
    pub fn new(
        params: &Parameters,
        rule_base: &RuleBase,
        start_time: f64,
    ) -> Result<System, ModelError> {
        if !start_time.is_finite() || start_time.abs() > MAX_TIME {
            return Err(ModelError::TimeOutOfRange { time: start_time });
        }
        let plant = Plant::new(&params.plant)?;
        let engine = Engine::new(rule_base).map_err(|e| {
            ModelError::Controller(ControllerError::RuleBase {
                missing: e.to_string(),
            })
        })?;
        let controller = Controller::new(
            &params.controller,
            plant.gear(),
            &engine,
            params.plant.motor.v_max,
            params.plant.motor.k,
        )?;
        Ok(System {
            rule_base: rule_base.clone(),
            engine,
            plant,
            controller,
            start_time,
            time: start_time,
            next_grid: 1,
            next_sample: 0,
        })
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn gear(&self) -> Gear {
        self.plant.gear()
    }

    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// t0 (s), the start time the clock's grids are anchored at.
    pub fn start_time(&self) -> f64 {
        self.start_time
    }

    /// The rule base the FLC was built from.
    pub fn rule_base(&self) -> &RuleBase {
        &self.rule_base
    }

    /// Whether `t` (s) is this system's time, to the tolerance with which
    /// [`Self::advance_to`] snaps a communication point onto the grid.
    pub fn is_at(&self, t: f64) -> bool {
        let tol = 2.0 * snap_tolerance(self.plant.params().solver_step, self.time);
        (t - self.time).abs() <= tol
    }

    /// The clock invariants `advance` keeps: times finite, in order and within ±MAX_TIME;
    /// the next solver grid point lies in (t, t + step] and the next controller sample in
    /// [t, t + period] (to the tolerance of a communication point).
    fn check_clock(&self) -> Result<(), StateError> {
        let (t0, t) = (self.start_time, self.time);
        let in_range = |x: f64| x.is_finite() && x.abs() <= MAX_TIME;
        let range = format_args!("must be finite and within ±{MAX_TIME:e} s");
        ensure(in_range(t0), "start_time", Real(t0), range)?;
        ensure(
            in_range(t) && t >= t0,
            "time",
            Real(t),
            format_args!(
                "must be finite, within ±{MAX_TIME:e} s and >= start_time = {}",
                Real(t0)
            ),
        )?;
        let (h, period) = (
            self.plant.params().solver_step,
            self.controller.params().period,
        );
        let eps = 2.0 * (1e-7 * h.min(period) + 8.0 * f64::EPSILON * t.abs());
        let grid = self.grid_time(self.next_grid);
        ensure(
            grid > t - eps && grid <= t + h + eps,
            "next_grid",
            self.next_grid,
            format_args!(
                "solver grid point {} ({} s) does not follow time {} s (solver.step = {} s)",
                self.next_grid,
                Real(grid),
                Real(t),
                Real(h)
            ),
        )?;
        let sample = self.sample_time(self.next_sample);
        ensure(
            sample >= t - eps && sample <= t + period + eps,
            "next_sample",
            self.next_sample,
            format_args!(
                "controller sample {} ({} s) does not follow time {} s (controller.period = {} s)",
                self.next_sample,
                Real(sample),
                Real(t),
                Real(period)
            ),
        )
    }

    fn grid_time(&self, n: u64) -> f64 {
        self.start_time + n as f64 * self.plant.params().solver_step
    }

    fn sample_time(&self, k: u64) -> f64 {
        self.start_time + k as f64 * self.controller.params().period
    }

    /// Integrates to `t_end` with `inputs` held; controller events go to `events`.
    pub fn advance_to(
        &mut self,
        t_end: f64,
        inputs: &Inputs,
        events: &mut dyn FnMut(ControllerEvent),
    ) -> Result<(), ModelError> {
        self.advance(t_end, inputs, events).map(drop)
    }

    /// [`Self::advance_to`], writing [`Self::outputs`] at `t_end` into `out` (computed once:
    /// the plant's outputs are the dearest part of a step after the integration itself;
    /// written in place, not copied). On an error `out` is left as it was.
    pub fn advance_to_outputs(
        &mut self,
        t_end: f64,
        inputs: &Inputs,
        events: &mut dyn FnMut(ControllerEvent),
        out: &mut Outputs,
    ) -> Result<(), ModelError> {
        let p = self.advance(t_end, inputs, events)?;
        *out = self.outputs_of(p);
        Ok(())
    }

    fn advance(
        &mut self,
        t_end: f64,
        inputs: &Inputs,
        events: &mut dyn FnMut(ControllerEvent),
    ) -> Result<PlantOutputs, ModelError> {
        let h = self.plant.params().solver_step;
        if !t_end.is_finite() || t_end.abs() > MAX_TIME {
            return Err(ModelError::TimeOutOfRange { time: t_end });
        }
        let interval = h.min(self.controller.params().period);
        let intervals = (t_end - self.time) / interval;
        if intervals > MAX_INTERVALS_PER_ADVANCE {
            return Err(ModelError::StepTooLong {
                from: self.time,
                to: t_end,
                intervals,
                interval,
            });
        }
        // Snapping onto the grid, the plant always advances by the same grid intervals
        // however the master slices time.
        let eps = snap_tolerance(h, t_end);
        loop {
            if self.sample_time(self.next_sample) <= self.time + eps {
                let now = self.plant.outputs(self.controller.command());
                self.controller
                    .sample(inputs, &now, &mut self.engine, events);
                self.next_sample += 1;
                continue;
            }
            if self.time >= t_end - eps {
                break;
            }
            let grid = self.grid_time(self.next_grid);
            let sample = self.sample_time(self.next_sample);
            let mut t_next = grid.min(sample).min(t_end);
            // Snap to the grid point when the master's time is a rounding away from it.
            let on_grid = (t_next - grid).abs() <= eps;
            if on_grid {
                t_next = grid;
            }
            let dt = t_next - self.time;
            if dt > 0.0 {
                let report = &mut |change, time| events(ControllerEvent::Plant { change, time });
                self.plant
                    .advance_reporting(self.controller.command(), dt, self.time, report);
            }
            self.time = t_next;
            if on_grid {
                self.next_grid += 1;
            }
        }
        let o = self.plant.outputs(self.controller.command());
        check_finite(&o, self.time)?;
        Ok(o)
    }

    pub fn outputs(&self) -> Outputs {
        self.outputs_of(self.plant.outputs(self.controller.command()))
    }

    /// The outputs, given the plant's at the current instant.
    fn outputs_of(&self, p: PlantOutputs) -> Outputs {
        let c = &self.controller;
        let cmd = c.command();
        let flc = c.flc();
        Outputs {
            engine_speed: p.omega2,
            motor_speed: p.omega5,
            wheel_speed: p.omega_arm,
            wheel_angle: p.theta_arm,
            engine_voltage: p.v2,
            motor_voltage: p.v5,
            engine_current: p.i2,
            motor_current: p.i5,
            engine_torque: p.tau2,
            motor_torque: p.tau5,
            wheel_torque: p.wheel_torque,
            battery_power: p.battery_power,
            battery_energy: p.battery_energy,
            engine_power: p.engine_power,
            engine_energy: p.engine_energy,
            driving_condition: c.condition(),
            speed_target: c.target(),
            stored_energy: p.stored_energy,
            loss_energy: p.loss_energy,
            load_energy: p.load_energy,
            wheel_stuck: p.wheel_stuck,
            clutch_locked: p.clutch_locked,
            engine_enabled: cmd.engine_enabled,
            motor_enabled: cmd.motor_enabled,
            reverse_engaged: c.reverse_engaged(),
            engine_speed_ref: cmd.engine_speed_ref,
            motor_speed_ref: cmd.motor_speed_ref,
            flc_accelerator: flc.accelerator,
            flc_accelerator_rate: flc.accelerator_rate,
            flc_brake: flc.brake,
            flc_brake_rate: flc.brake_rate,
            flc_acceleration: flc.acceleration,
            flc_deceleration: flc.deceleration,
        }
    }
}

/// The integration went non-finite (the inputs or parameters make it unstable): the
/// quantities that show it first.
fn check_finite(o: &PlantOutputs, time: f64) -> Result<(), ModelError> {
    for (variable, value) in [
        ("engine_speed", o.omega2),
        ("motor_speed", o.omega5),
        ("engine_current", o.i2),
        ("motor_current", o.i5),
        ("loss_energy", o.loss_energy),
    ] {
        if !value.is_finite() {
            return Err(ModelError::NotFinite { variable, time });
        }
    }
    Ok(())
}

/// What an event of Model Exchange did ([`System::me_event`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeEvent {
    /// The continuous states jumped (a mode change's projection, a drive switching).
    pub states_changed: bool,
    /// The next controller sample (s): the next time event.
    pub next_sample: f64,
}

/// Model Exchange: the importer's solver integrates the plant's state vector; the
/// controller samples at the time events t0 + k·`controller.period` (its command is held in
/// between, as in Co-Simulation); the plant's mode changes are state events
/// ([`Plant::me_indicators`]). `time` is then the time of the last event, and the solver
/// grid is not used. The external load is a continuous input: it acts on the plant at once,
/// where Co-Simulation holds it from one controller sample to the next with the command.
impl System {
    /// The plant's command in Model Exchange: the controller's, with the load of `inputs`.
    fn me_command(&self, inputs: &Inputs) -> DriveCommand {
        DriveCommand {
            load_torque: inputs.load_torque,
            ..*self.controller.command()
        }
    }

    pub fn me_states(&self) -> [f64; ME_STATES] {
        self.plant.me_states()
    }

    pub fn me_set_states(&mut self, x: &[f64; ME_STATES]) {
        self.plant.me_set_states(x);
    }

    pub fn me_nominals(&self) -> [f64; ME_STATES] {
        self.plant.me_nominals()
    }

    pub fn me_derivatives(&self, inputs: &Inputs) -> [f64; ME_STATES] {
        self.plant.me_derivatives(&self.me_command(inputs))
    }

    pub fn me_indicators(&self, inputs: &Inputs) -> [f64; ME_INDICATORS] {
        self.plant.me_indicators(&self.me_command(inputs))
    }

    /// Whether event mode is due after an integrator step ([`Plant::me_step_event`]).
    pub fn me_step_event(&self, inputs: &Inputs) -> bool {
        self.plant.me_step_event(&self.me_command(inputs))
    }

    /// The outputs at the current states and inputs, in the current modes.
    pub fn me_outputs(&self, inputs: &Inputs) -> Outputs {
        self.outputs_of(self.plant.outputs_now(&self.me_command(inputs)))
    }

    /// Event mode at `t` (s, not before the last event): the controller samples that are
    /// due, then the plant's drive switching and mode changes ([`Plant::me_event`]). An
    /// event with nothing due changes nothing.
    pub fn me_event(
        &mut self,
        t: f64,
        inputs: &Inputs,
        events: &mut dyn FnMut(ControllerEvent),
    ) -> Result<MeEvent, ModelError> {
        if !t.is_finite() || t.abs() > MAX_TIME {
            return Err(ModelError::TimeOutOfRange { time: t });
        }
        let period = self.controller.params().period;
        let samples = (t - self.sample_time(self.next_sample)) / period;
        if samples > MAX_INTERVALS_PER_ADVANCE {
            return Err(ModelError::StepTooLong {
                from: self.time,
                to: t,
                intervals: samples,
                interval: period,
            });
        }
        let x0 = self.plant.me_states();
        let eps = snap_tolerance(self.plant.params().solver_step.min(period), t);
        while self.sample_time(self.next_sample) <= t + eps {
            let now = self.plant.outputs(&self.me_command(inputs));
            self.controller
                .sample(inputs, &now, &mut self.engine, events);
            self.next_sample += 1;
        }
        let cmd = self.me_command(inputs);
        let report = &mut |change, time| events(ControllerEvent::Plant { change, time });
        self.plant.me_event(&cmd, t, report);
        self.time = t.max(self.time);
        // The solver grid's next point after `time`, so that the clock's invariants hold.
        let h = self.plant.params().solver_step;
        self.next_grid = ((self.time - self.start_time) / h).floor().max(0.0) as u64 + 1;
        check_finite(&self.plant.outputs_now(&self.me_command(inputs)), t)?;
        Ok(MeEvent {
            states_changed: self.plant.me_states() != x0,
            next_sample: self.sample_time(self.next_sample),
        })
    }
}
