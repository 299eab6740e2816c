//! Energy bookkeeping: energy in = Δstored + losses + load work.
mod plant_common;
use model::plant::DriveCommand;
use plant_common::*;

#[test]
fn energy_balances_over_a_60_s_drive_cycle() {
    let mut p = plant();
    let k_idle = p.gear().k_idle;
    let e0 = p.outputs(&DriveCommand::default());
    let with_load = |mut c: DriveCommand, load: f64| {
        c.load_torque = load;
        c
    };
    let open = DriveCommand::default();
    let engine_only = DriveCommand {
        engine_enabled: true,
        engine_speed_ref: 2.0,
        ..Default::default()
    };
    // (duration, command): idle, accelerate, cruise with load, brake to a
    // stop, reverse (ring below the idle balance), load pushing, engine
    // drive opened (inductor dump), all open, coast to a stop.
    let schedule = [
        (2.0, both(2.0, k_idle * 2.0)),
        (8.0, both(3.0, 4.0)),
        (10.0, with_load(both(3.0, 4.0), 0.5)),
        (10.0, both(2.0, k_idle * 2.0)),
        (10.0, both(2.0, -3.0)),
        (5.0, with_load(both(2.0, -3.0), -1.0)),
        (5.0, with_load(engine_only, 0.3)),
        (10.0, open),
    ];
    let (mut throughput, mut min_arm, mut max_arm, mut stuck_seen) = (0.0, 0.0_f64, 0.0_f64, 0);
    let mut worst: f64 = 0.0;
    for (secs, cmd) in schedule {
        run(&mut p, &cmd, secs, |o| {
            throughput = o.throughput_energy;
            min_arm = min_arm.min(o.omega_arm);
            max_arm = max_arm.max(o.omega_arm);
            stuck_seen += usize::from(o.wheel_stuck);
            let e_in = o.engine_energy + o.battery_energy;
            let out = o.stored_energy - e0.stored_energy + o.loss_energy + o.load_energy;
            worst = worst.max((e_in - out).abs());
        });
    }
    let o = p.outputs(&open);
    println!(
        "energy: in {:.6} J, throughput {throughput:.6} J, worst residual {worst:.3e} J ({:.3e} of throughput), loss {:.4}, load {:.4}, stored {:.3e}",
        o.engine_energy + o.battery_energy,
        worst / throughput,
        o.loss_energy,
        o.load_energy,
        o.stored_energy
    );
    assert!(max_arm > 3.0, "accelerated: {max_arm}");
    assert!(min_arm < -1.0, "reversed: {min_arm}");
    assert!(stuck_seen > 1000, "stopped and stuck at some point");
    assert!(
        o.load_energy.abs() > 1.0,
        "load did work: {}",
        o.load_energy
    );
    assert!(throughput > 10.0);
    assert!(
        worst <= 1e-6 * throughput,
        "residual {worst} vs throughput {throughput}"
    );
    assert!(o.wheel_stuck, "coasted to a stop");
}
