//! Gear ratios, geometry check, and the gear equation along a long run.
mod plant_common;
use model::plant::{DriveCommand, Gear, GearParams, PlantError};
use plant_common::*;

#[test]
fn paper_teeth_give_the_exact_ratios() {
    let g = Gear::new(&GearParams::default()).unwrap();
    assert_eq!(g.k_ring, 71.0 / 110.0);
    assert_eq!(g.k_sun, 39.0 / 110.0);
    assert_eq!(g.k_idle, -39.0 / 71.0);
    assert_eq!(plant().gear(), g);
    // Paper's Gain1–3 rounded.
    assert!((g.k_sun - 0.35).abs() < 0.01 && (g.k_ring - 0.64).abs() < 0.01);
    assert!((g.k_idle + 0.55).abs() < 0.01);
    // ring_speed_for inverts omega_arm.
    let w5 = g.ring_speed_for(1.5, 2.0);
    assert!((g.omega_arm(2.0, w5) - 1.5).abs() < 1e-15);
    // Carrier held: the ring turns at k_idle·ω2.
    assert!(g.omega_arm(2.0, g.k_idle * 2.0).abs() < 1e-15);
}

#[test]
fn broken_geometry_is_an_error_stating_the_rule() {
    let e = Gear::new(&GearParams {
        n_sun: 39,
        n_planet: 16,
        n_ring: 70,
    })
    .unwrap_err();
    assert!(matches!(e, PlantError::GearGeometry { n_ring: 70, .. }));
    let msg = e.to_string();
    assert!(msg.contains("N_ring = N_sun + 2·N_planet"), "{msg}");
    assert!(
        msg.contains("gear.N_ring = 70") && msg.contains("= 71"),
        "{msg}"
    );
    for (s, p, r) in [(0, 16, 32), (39, -1, 37), (-1, 1, 1)] {
        let e = Gear::new(&GearParams {
            n_sun: s,
            n_planet: p,
            n_ring: r,
        })
        .unwrap_err();
        assert!(e.to_string().contains("must be > 0"), "{e}");
    }
    // Extreme counts do not overflow.
    assert!(Gear::new(&GearParams {
        n_sun: i32::MAX,
        n_planet: i32::MAX,
        n_ring: i32::MAX
    })
    .is_err());
}

#[test]
fn gear_equation_holds_to_rounding_at_every_step_of_a_30_s_run() {
    let mut p = plant();
    let h = p.params().solver_step;
    let g = p.gear();
    let mut worst: f64 = 0.0;
    let mut modes = [0usize; 4];
    for k in 0..30_000 {
        let t = k as f64 * h;
        // References change every 10 ms: accelerate, wander, stop, reverse.
        let tc = (t / 0.01).floor() * 0.01;
        let cmd = DriveCommand {
            engine_enabled: tc < 25.0,
            motor_enabled: !(12.0..14.0).contains(&tc),
            engine_speed_ref: 2.0 + (0.7 * tc).sin(),
            motor_speed_ref: 3.0 * (0.3 * tc).cos() - 1.0,
            load_torque: 0.3 * (0.5 * tc).sin(),
        };
        p.advance(&cmd, h);
        let o = p.outputs(&cmd);
        let scale = o.omega2.abs().max(o.omega5.abs()).max(1e-300);
        let err = (o.omega_arm - (g.k_ring * o.omega5 + g.k_sun * o.omega2)).abs() / scale;
        worst = worst.max(err);
        modes[usize::from(o.wheel_stuck) * 2 + usize::from(o.clutch_locked)] += 1;
    }
    println!("gear equation: worst relative residual {worst:.2e}, modes {modes:?}");
    assert!(worst <= 1e-12, "{worst}");
    assert!(
        modes[0] > 1000,
        "mostly rolling with the clutch free: {modes:?}"
    );
}
