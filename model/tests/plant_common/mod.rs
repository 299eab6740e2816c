//! Helpers shared by the plant tests.
#![allow(dead_code)]

use model::plant::{DriveCommand, Plant, PlantOutputs, PlantParams};

pub fn plant() -> Plant {
    Plant::new(&PlantParams::default()).expect("default parameters are valid")
}

pub fn both(engine_ref: f64, motor_ref: f64) -> DriveCommand {
    DriveCommand {
        engine_enabled: true,
        motor_enabled: true,
        engine_speed_ref: engine_ref,
        motor_speed_ref: motor_ref,
        load_torque: 0.0,
    }
}

/// Runs `seconds` in steps of the solver step, calling `f` after each.
pub fn run(p: &mut Plant, cmd: &DriveCommand, seconds: f64, mut f: impl FnMut(&PlantOutputs)) {
    let h = p.params().solver_step;
    let n = (seconds / h).round() as usize;
    for _ in 0..n {
        p.advance(cmd, h);
        f(&p.outputs(cmd));
    }
}

/// Step-response metrics of `y` (sampled every `dt`) for a step from `y0`
/// to `y1`: (overshoot as a fraction of the step, 2 % settling time,
/// peak-to-peak over the last `tail` seconds).
pub fn step_metrics(y: &[f64], dt: f64, y0: f64, y1: f64, tail: f64) -> (f64, f64, f64) {
    let step = y1 - y0;
    let overshoot = y.iter().map(|v| (v - y1) / step).fold(0.0_f64, f64::max);
    let last_out = y.iter().rposition(|v| ((v - y1) / step).abs() > 0.02);
    let settling = last_out.map_or(0.0, |k| (k + 1) as f64 * dt);
    let n_tail = (tail / dt) as usize;
    let t = &y[y.len().saturating_sub(n_tail)..];
    let ptp =
        t.iter().cloned().fold(f64::MIN, f64::max) - t.iter().cloned().fold(f64::MAX, f64::min);
    (overshoot, settling, ptp)
}
