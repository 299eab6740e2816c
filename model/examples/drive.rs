//! Prints a trajectory of the model (no FMU around it) for a pedal profile given as
//! `t:accelerator:brake[:reverse[:engine_failed]]` breakpoints (steps), e.g.
//! `cargo run -p model --example drive -- 20 1:0:0 1.5:0.6:0 10:0.6:0.5`.
use model::{Inputs, Parameters, System};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let stop: f64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(20.0);
    let mut points: Vec<(f64, Inputs)> = Vec::new();
    for a in args.iter().skip(1) {
        let f: Vec<f64> = a.split(':').map(|x| x.parse().unwrap_or(0.0)).collect();
        let i = Inputs {
            accelerator: f.get(1).copied().unwrap_or(0.0),
            brake: f.get(2).copied().unwrap_or(0.0),
            reverse: f.get(3).copied().unwrap_or(0.0) != 0.0,
            engine_failed: f.get(4).copied().unwrap_or(0.0) != 0.0,
            ..Inputs::default()
        };
        points.push((f[0], i));
    }
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../resources/rulebase.json");
    let rb = fuzzy::RuleBase::from_path(std::path::Path::new(root)).expect("rule base");
    let mut s = System::new(&Parameters::default(), &rb, 0.0).expect("system");
    let h = 0.01;
    let n = (stop / h).round() as usize;
    println!("t\tacc\tbrk\tw2\tw5\twarm\ttarget\tcond\tPbat\tPeng\tflc_a\tflc_d");
    for k in 0..n {
        let t = k as f64 * h;
        let inp = points
            .iter()
            .rev()
            .find(|(t0, _)| *t0 <= t + 1e-9)
            .map(|p| p.1)
            .unwrap_or_default();
        s.advance_to(t + h, &inp, &mut |e| eprintln!("{:.2} {e}", t))
            .expect("step");
        if (k + 1) % 25 == 0 {
            let o = s.outputs();
            println!(
                "{:.2}\t{:.2}\t{:.2}\t{:.4}\t{:.4}\t{:.4}\t{:.4}\t{}\t{:.3}\t{:.3}\t{:.3}\t{:.3}",
                t + h,
                inp.accelerator,
                inp.brake,
                o.engine_speed,
                o.motor_speed,
                o.wheel_speed,
                o.speed_target,
                o.driving_condition,
                o.battery_power,
                o.engine_power,
                o.flc_acceleration,
                o.flc_deceleration
            );
        }
    }
}
