//! Inner speed loops: step responses and bumpless enabling.
mod plant_common;
use model::plant::DriveCommand;
use plant_common::*;

/// Rolling at ω2 = 2, ω5 = 3 (ω_arm ≈ 2.65 rad/s), then one reference steps.
#[test]
fn speed_reference_steps_overshoot_at_most_10_percent_and_settle_within_1_s() {
    let mut p = plant();
    let c0 = both(2.0, 3.0);
    run(&mut p, &c0, 5.0, |_| {});
    assert!(!p.wheel_stuck());
    let cases = [
        ("engine +0.5", both(2.5, 3.0), true, 2.0, 2.5),
        ("engine +2 (saturating)", both(4.0, 3.0), true, 2.0, 4.0),
        ("engine -1", both(1.0, 3.0), true, 2.0, 1.0),
        ("motor +0.5", both(2.0, 3.5), false, 3.0, 3.5),
        ("motor +2", both(2.0, 5.0), false, 3.0, 5.0),
        ("motor -2", both(2.0, 1.0), false, 3.0, 1.0),
    ];
    for (name, cmd, engine, y0, y1) in cases {
        let mut q = p.clone();
        let mut y = vec![];
        let mut vmax: f64 = 0.0;
        let mut rolling = true;
        run(&mut q, &cmd, 3.0, |o| {
            y.push(if engine { o.omega2 } else { o.omega5 });
            vmax = vmax.max(o.v2.abs()).max(o.v5.abs());
            rolling &= !o.wheel_stuck;
        });
        let (os, ts, ptp) = step_metrics(&y, 0.001, y0, y1, 1.0);
        println!(
            "{name}: overshoot {:.2} %, 2 % settling {ts:.3} s, last-1-s peak-to-peak {ptp:.1e} rad/s, max |V| {vmax:.1} V",
            100.0 * os
        );
        assert!(rolling, "{name}: vehicle kept rolling");
        assert!(os <= 0.10, "{name}: overshoot {os}");
        assert!(ts <= 1.0, "{name}: settling {ts}");
        assert!(
            ptp <= 1e-3 * (y1 - y0).abs(),
            "{name}: sustained oscillation {ptp}"
        );
    }
}

#[test]
fn engine_step_at_idle_is_well_damped_too() {
    // Wheel stuck, motor open: the engine sees ~10× less inertia than it
    // was tuned for; the current loop still keeps it well damped.
    let mut p = plant();
    let idle = |w| DriveCommand {
        engine_enabled: true,
        engine_speed_ref: w,
        ..Default::default()
    };
    run(&mut p, &idle(2.0), 3.0, |_| {});
    let mut y = vec![];
    run(&mut p, &idle(3.0), 3.0, |o| y.push(o.omega2));
    let (os, ts, ptp) = step_metrics(&y, 0.001, 2.0, 3.0, 1.0);
    println!(
        "idle engine step: overshoot {:.2} %, settling {ts:.3} s, ptp {ptp:.1e}",
        100.0 * os
    );
    assert!(os <= 0.10 && ts <= 1.0 && ptp <= 1e-3);
}

#[test]
fn enabling_the_motor_drive_while_the_ring_free_wheels_is_bumpless() {
    let mut p = plant();
    run(&mut p, &both(2.0, 3.0), 5.0, |_| {});
    // Motor drive opens: the ring free-wheels, the vehicle coasts.
    let coast = DriveCommand {
        engine_enabled: true,
        engine_speed_ref: 2.0,
        ..Default::default()
    };
    run(&mut p, &coast, 0.5, |_| {});
    let before = p.outputs(&coast);
    let h = 0.001;
    // Acceleration just before enabling.
    let mut q = p.clone();
    q.advance(&coast, h);
    let a_before = (q.outputs(&coast).omega_arm - before.omega_arm) / h;
    // Enable with the reference the mixer gives to hold the present wheel
    // speed: the ring's present speed.
    let on = both(2.0, before.omega5);
    let first = p.outputs(&on);
    let k5 = p.params().motor.k;
    assert!(
        (first.v5 - k5 * first.omega5).abs() <= 1e-9 * (k5 * first.omega5).abs(),
        "first voltage is the back-EMF: {} vs {}",
        first.v5,
        k5 * first.omega5
    );
    assert_eq!(first.i5, 0.0);
    // No step in the wheel acceleration at the switch, and only a gentle
    // change afterwards (the integrator takes over smoothly): bound the
    // acceleration change in the first step and the jerk.
    let mut w_prev = first.omega_arm;
    let mut a_prev = a_before;
    let (mut first_change, mut jerk, mut k) = (0.0_f64, 0.0_f64, 0);
    run(&mut p, &on, 0.5, |o| {
        let a = (o.omega_arm - w_prev) / h;
        w_prev = o.omega_arm;
        if k == 0 {
            first_change = (a - a_before).abs();
        }
        jerk = jerk.max((a - a_prev).abs() / h);
        a_prev = a;
        k += 1;
    });
    println!(
        "bumpless: wheel acceleration before {a_before:.4} rad/s², change in the first step {first_change:.2e} rad/s², max jerk {jerk:.3} rad/s³"
    );
    assert!(first_change <= 0.01, "step in acceleration {first_change}");
    // A cold start (integrator at 0) would step the current by k_p·ω5 ≈ 3 A: jerk ~10⁴.
    assert!(jerk <= 20.0, "jerk {jerk}");
    assert!(!p.wheel_stuck());
}
