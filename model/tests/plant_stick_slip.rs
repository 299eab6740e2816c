//! Static friction: exact stick, breakaway at vehicle.static_torque, re-stick.
mod plant_common;
use model::plant::DriveCommand;
use plant_common::*;

#[test]
fn ramped_load_breaks_away_at_static_torque_and_the_wheel_resticks() {
    let mut p = plant();
    let h = p.params().solver_step;
    let limit = p.params().vehicle.static_torque;
    // 0 → 4 N·m over 4 s, drives open: the load pushes the wheel backwards.
    let mut breakaway = None;
    for k in 1..=4000 {
        let cmd = DriveCommand {
            load_torque: 4.0 * k as f64 * h / 4.0,
            ..Default::default()
        };
        p.advance(&cmd, h);
        let o = p.outputs(&cmd);
        if breakaway.is_none() && !o.wheel_stuck {
            // The (held) load in the step where the wheel broke free.
            breakaway = Some(cmd.load_torque);
        }
        if o.wheel_stuck {
            assert_eq!(o.omega_arm, 0.0);
        }
    }
    let tb = breakaway.expect("the wheel broke away");
    let err = (tb - limit).abs() / limit;
    println!("breakaway torque {tb} N·m, relative error {err:.2e}");
    assert!(err <= 0.01, "breakaway at {tb}");
    assert!(!p.wheel_stuck());
    let rolling = p.outputs(&DriveCommand::default());
    assert!(
        rolling.omega_arm < -0.1,
        "rolling backwards: {}",
        rolling.omega_arm
    );
    assert!(
        p.clutch_locked(),
        "the sun is pushed backwards, the clutch holds it"
    );
    // Load removed: the wheel coasts to a stop without changing sign, sticks,
    // and stays exactly still.
    let free = DriveCommand::default();
    let mut stopped_at = None;
    let mut t = 0.0;
    run(&mut p, &free, 30.0, |o| {
        t += h;
        assert!(
            o.omega_arm <= 0.0,
            "no sign flip at the stop: {}",
            o.omega_arm
        );
        if o.wheel_stuck && stopped_at.is_none() {
            stopped_at = Some((t, o.theta_arm));
        }
    });
    let (ts, theta) = stopped_at.expect("the wheel re-stuck");
    println!("re-stuck after {ts:.3} s of coasting");
    assert!(ts < 20.0);
    let theta_end = p.outputs(&free).theta_arm;
    assert_eq!(theta_end, theta, "no creeping while stuck");
    assert!(p.wheel_stuck());
}

#[test]
fn braking_with_the_motor_stops_the_wheel_exactly_without_reversing() {
    let mut p = plant();
    let k_idle = p.gear().k_idle;
    run(&mut p, &both(2.0, 3.0), 5.0, |_| {});
    assert!(p.outputs(&both(2.0, 3.0)).omega_arm > 2.0);
    // Mixer target 0: ring to the idle balance.
    let stop = both(2.0, k_idle * 2.0);
    let mut stuck_since = None;
    let mut t = 0.0;
    run(&mut p, &stop, 20.0, |o| {
        t += 0.001;
        assert!(o.omega_arm >= 0.0, "never negative: {}", o.omega_arm);
        if o.wheel_stuck {
            stuck_since.get_or_insert(t);
            assert_eq!(o.omega_arm, 0.0);
        } else {
            assert!(stuck_since.is_none(), "stuck once, stays stuck");
        }
    });
    let ts = stuck_since.expect("stopped");
    println!("stopped after {ts:.3} s");
    let o = p.outputs(&stop);
    assert!((o.omega5 - k_idle * o.omega2).abs() <= 1e-9 * o.omega2.abs());
}

#[test]
fn a_driven_wheel_breaks_away_forward_when_the_holding_torque_exceeds_the_limit() {
    // Drives on, wheel held: the ring reference slightly above the idle
    // balance winds the integrators until the holding torque reaches 2 N·m.
    let mut p = plant();
    let k_idle = p.gear().k_idle;
    let cmd = both(2.0, k_idle * 2.0 + 0.05);
    let mut last_hold = 0.0;
    let mut broke = None;
    run(&mut p, &cmd, 10.0, |o| {
        if o.wheel_stuck {
            last_hold = o.wheel_torque; // τ_ext = 0: the holding torque
        } else if broke.is_none() {
            broke = Some(last_hold);
        }
    });
    let hb: f64 = broke.expect("broke away");
    println!("driven breakaway: last holding torque {hb}");
    assert!((hb - 2.0).abs() <= 0.02, "{hb}");
    assert!(p.outputs(&cmd).omega_arm > 0.0, "forward");
}
