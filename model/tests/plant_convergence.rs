//! RK4 order: on a smooth segment and across located transitions.
//!
//! Stated bound (see the `plant` module doc): with transitions located to
//! 1e-12 of the step on the RK4 solution, the global error stays O(h⁴)
//! across stick/slip and clutch events; so the error ratio for h → h/2 is
//! ≈ 16 on both kinds of segment. Asserted: ratio > 10.
mod plant_common;
use model::plant::{DriveCommand, Plant, PlantOutputs, PlantParams};
use plant_common::*;

fn vector(o: &PlantOutputs) -> [f64; 6] {
    [
        o.omega2,
        o.omega5,
        o.i2,
        o.i5,
        o.theta_arm,
        o.battery_energy,
    ]
}

fn diff(a: &PlantOutputs, b: &PlantOutputs) -> f64 {
    vector(a)
        .iter()
        .zip(vector(b))
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Advances `p` by `seconds` using calls of `h` each (one RK4 step per call
/// when h ≤ solver_step).
fn go(p: &mut Plant, cmd: &DriveCommand, seconds: f64, h: f64) -> PlantOutputs {
    let n = (seconds / h).round() as usize;
    for _ in 0..n {
        p.advance(cmd, h);
    }
    p.outputs(cmd)
}

#[test]
fn fourth_order_on_a_smooth_segment() {
    // Rolling at (2, 3); then both references step (no saturation, no event).
    let mut base = plant();
    run(&mut base, &both(2.0, 3.0), 5.0, |_| {});
    let cmd = both(2.5, 3.5);
    let hs = [1e-3, 5e-4, 2.5e-4];
    let r: Vec<PlantOutputs> = hs
        .iter()
        .map(|&h| {
            let mut p = base.clone();
            let o = go(&mut p, &cmd, 0.2, h);
            assert!(!o.wheel_stuck && !o.clutch_locked);
            o
        })
        .collect();
    let (e1, e2) = (diff(&r[0], &r[1]), diff(&r[1], &r[2]));
    println!(
        "smooth: |x_h − x_h/2| = {e1:.3e}, |x_h/2 − x_h/4| = {e2:.3e}, ratio {:.2}",
        e1 / e2
    );
    assert!(e1 / e2 > 10.0 && e1 / e2 < 25.0, "ratio {}", e1 / e2);
    assert!(e1 < 1e-6);
}

#[test]
fn fourth_order_across_breakaway_and_clutch_release() {
    // From rest: the engine drive releases the clutch at t = 0, the ring
    // reference above the idle balance winds the holding torque up to the
    // breakaway (located inside a step), then the wheel rolls.
    let cmd = both(2.0, -39.0 / 71.0 * 2.0 + 0.05);
    let hs = [2e-3, 1e-3, 5e-4];
    let r: Vec<PlantOutputs> = hs
        .iter()
        .map(|&h| {
            let pp = PlantParams {
                solver_step: h,
                ..Default::default()
            };
            let mut p = Plant::new(&pp).unwrap();
            // Breakaway happens at ≈ 0.47 s (see plant_stick_slip).
            let o = go(&mut p, &cmd, 1.0, h);
            assert!(!o.wheel_stuck, "rolling after the breakaway");
            o
        })
        .collect();
    let (e1, e2) = (diff(&r[0], &r[1]), diff(&r[1], &r[2]));
    println!(
        "across transitions: {e1:.3e}, {e2:.3e}, ratio {:.2}",
        e1 / e2
    );
    assert!(e1 / e2 > 10.0, "ratio {}", e1 / e2);
}

#[test]
fn fourth_order_across_a_stick() {
    // Rolling, then the ring goes to the idle balance: the wheel stops and
    // sticks at a located instant; compare after the stick.
    let mut base = plant();
    run(&mut base, &both(2.0, 3.0), 5.0, |_| {});
    let cmd = both(2.0, -39.0 / 71.0 * 2.0);
    let hs = [1e-3, 5e-4, 2.5e-4];
    let r: Vec<PlantOutputs> = hs
        .iter()
        .map(|&h| {
            let mut p = base.clone();
            let o = go(&mut p, &cmd, 0.6, h);
            assert!(o.wheel_stuck, "stuck after the stop (≈ 0.47 s)");
            o
        })
        .collect();
    let (e1, e2) = (diff(&r[0], &r[1]), diff(&r[1], &r[2]));
    println!("across a stick: {e1:.3e}, {e2:.3e}, ratio {:.2}", e1 / e2);
    assert!(e1 / e2 > 10.0, "ratio {}", e1 / e2);
}
