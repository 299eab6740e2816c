//! Paper Fig. 5 zone B: engine idling, ring free-wheeling, wheels still.
mod plant_common;
use model::plant::DriveCommand;
use plant_common::*;

#[test]
fn idle_keeps_the_wheel_exactly_still_and_the_ring_at_k_idle() {
    let mut p = plant();
    let cmd = DriveCommand {
        engine_enabled: true,
        engine_speed_ref: 2.0,
        ..Default::default()
    };
    let ratio = -39.0 / 71.0;
    let mut t = 0.0;
    let mut worst: f64 = 0.0;
    let theta0 = p.outputs(&cmd).theta_arm;
    run(&mut p, &cmd, 10.0, |o| {
        t += 0.001;
        assert_eq!(o.omega_arm, 0.0, "wheel exactly still at t = {t}");
        assert_eq!(o.theta_arm, theta0);
        assert!(o.wheel_stuck);
        assert!(o.omega2 >= 0.0);
        assert_eq!(o.i5, 0.0, "open drive carries no current");
        assert_eq!(o.v5, 0.0);
        if t > 1.0 {
            worst = worst.max((o.omega5 - ratio * o.omega2).abs() / o.omega2.abs());
        }
    });
    let o = p.outputs(&cmd);
    println!(
        "idle: ω2 = {}, ω5 = {}, worst ratio error {worst:.2e}",
        o.omega2, o.omega5
    );
    assert!(
        (o.omega2 - 2.0).abs() <= 0.02 * 2.0,
        "engine at idle speed: {}",
        o.omega2
    );
    assert!(worst <= 1e-9, "{worst}");
    assert!(!o.clutch_locked);
    assert!(o.wheel_torque.abs() < p.params().vehicle.static_torque);
}
