//! Model Exchange: the system driven as an importer's solver drives it (its own RK4, events
//! located by the sign changes of the indicators, time events from the next sample) against
//! Co-Simulation with a fine internal step.
use model::controller::ControllerEvent;
use model::plant::{ModeChange, ME_INDICATORS, ME_STATES};
use model::{Inputs, Outputs, Parameters, System};

fn rule_base() -> fuzzy::RuleBase {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../resources/rulebase.json");
    fuzzy::RuleBase::from_path(std::path::Path::new(path)).unwrap()
}

fn system(solver_step: f64) -> System {
    let mut p = Parameters::default();
    p.plant.solver_step = solver_step;
    System::new(&p, &rule_base(), 0.0).unwrap()
}

/// The pedals of a drive: idle, accelerate, cruise, brake to a stop, stand, reverse.
fn inputs_at(t: f64) -> Inputs {
    let mut i = Inputs::default();
    match t {
        t if t < 1.0 => {}
        t if t < 4.0 => i.accelerator = 0.6,
        t if t < 6.0 => i.accelerator = 0.2,
        t if t < 9.0 => i.brake = 0.5,
        t if t < 10.0 => {}
        _ => {
            i.reverse = true;
            i.accelerator = 0.3;
        }
    }
    i
}

const END: f64 = 12.0;

fn ignore(_: ControllerEvent) {}

/// The plant's mode changes among a run's events.
fn record(into: &mut Vec<(ModeChange, f64)>) -> impl FnMut(ControllerEvent) + '_ {
    |e| {
        if let ControllerEvent::Plant { change, time } = e {
            into.push((change, time));
        }
    }
}

/// Outputs on a time grid.
type Trajectory = Vec<(f64, Outputs)>;

/// Co-Simulation in steps of 10 ms with the inputs of each step's start.
fn run_cs(solver_step: f64) -> (Trajectory, Vec<(ModeChange, f64)>) {
    let mut s = system(solver_step);
    let mut out = vec![(0.0, s.outputs())];
    let mut changes = Vec::new();
    for k in 1..=(END / 0.01).round() as usize {
        let t0 = (k - 1) as f64 * 0.01;
        let mut o = Outputs::at_rest();
        s.advance_to_outputs(
            k as f64 * 0.01,
            &inputs_at(t0),
            &mut record(&mut changes),
            &mut o,
        )
        .unwrap();
        out.push((k as f64 * 0.01, o));
    }
    (out, changes)
}

/// Events an ME run met, by kind.
#[derive(Default, Debug)]
struct Counts {
    time: usize,
    state: usize,
    step: usize,
    /// When the state and step events happened (s).
    at: Vec<f64>,
    /// The plant's mode changes the events made.
    changes: Vec<(ModeChange, f64)>,
}

/// The importer: classic RK4 of step `h` on the ME interface, a state event located by
/// bisection on the step length to `1e-12` s when an indicator changes sign, time events at
/// the model's next sample, step events after every step; inputs held over 10 ms as in
/// [`run_cs`] (the pedals change on that grid). Outputs every 10 ms, and the energy residual.
fn run_me(h: f64, end: f64, inputs_at: impl Fn(f64) -> Inputs) -> (Trajectory, Counts, f64) {
    let mut s = system(1e-3);
    let mut counts = Counts::default();
    let mut t = 0.0;
    let mut inputs = inputs_at(0.0);
    let mut next = s
        .me_event(0.0, &inputs, &mut record(&mut counts.changes))
        .unwrap()
        .next_sample;
    assert_eq!(next, 0.01, "the first sample after t0 = 0 is one period on");
    let e0 = s.me_outputs(&inputs).stored_energy;
    let mut worst: f64 = 0.0;
    let mut out = vec![(0.0, s.me_outputs(&inputs))];
    let rk4 = |s: &mut System, x0: &[f64; ME_STATES], inputs: &Inputs, dt: f64| {
        let f = |s: &mut System, x: &[f64; ME_STATES]| {
            s.me_set_states(x);
            s.me_derivatives(inputs)
        };
        let add = |x: &[f64; ME_STATES], k: &[f64; ME_STATES], c: f64| {
            std::array::from_fn::<f64, ME_STATES, _>(|i| x[i] + c * k[i])
        };
        let k1 = f(s, x0);
        let k2 = f(s, &add(x0, &k1, 0.5 * dt));
        let k3 = f(s, &add(x0, &k2, 0.5 * dt));
        let k4 = f(s, &add(x0, &k3, dt));
        let x1 =
            std::array::from_fn(|i| x0[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        s.me_set_states(&x1);
    };
    let crossed = |z0: &[f64; ME_INDICATORS], z1: &[f64; ME_INDICATORS]| {
        z0.iter()
            .zip(z1)
            .any(|(a, b)| (*a > 0.0) != (*b > 0.0) && *a != 0.0)
    };
    let mut output_k = 1;
    while t < end - 1e-12 {
        let t_out = output_k as f64 * 0.01;
        let t_end = (t + h).min(next).min(t_out);
        let x0 = s.me_states();
        let z0 = s.me_indicators(&inputs);
        rk4(&mut s, &x0, &inputs, t_end - t);
        let mut t_new = t_end;
        let mut state_event = false;
        if crossed(&z0, &s.me_indicators(&inputs)) {
            let (mut lo, mut hi) = (t, t_end);
            while hi - lo > 1e-12 {
                let mid = 0.5 * (lo + hi);
                rk4(&mut s, &x0, &inputs, mid - t);
                if crossed(&z0, &s.me_indicators(&inputs)) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            rk4(&mut s, &x0, &inputs, hi - t);
            t_new = hi;
            state_event = true;
        }
        t = t_new;
        let time_event = (t - next).abs() < 1e-12;
        let step_event = s.me_step_event(&inputs);
        let on_output = (t - t_out).abs() < 1e-12;
        if on_output {
            // The importer's next input values (CS applies them from this point on).
            inputs = inputs_at(t);
        }
        if state_event || time_event || step_event || on_output {
            counts.state += usize::from(state_event);
            counts.time += usize::from(time_event);
            counts.step += usize::from(step_event && !state_event && !time_event);
            if state_event || step_event {
                counts.at.push(t);
            }
            let e = s
                .me_event(t, &inputs, &mut record(&mut counts.changes))
                .unwrap();
            next = e.next_sample;
            assert!(next > t, "the next time event follows t = {t}: {next}");
            // An event with nothing due changes nothing.
            let again = s.me_event(t, &inputs, &mut ignore).unwrap();
            assert!(
                !again.states_changed,
                "at t = {t}: a second round changed the states"
            );
        }
        let o = s.me_outputs(&inputs);
        let e_in = o.engine_energy + o.battery_energy;
        let e_out = o.stored_energy - e0 + o.loss_energy + o.load_energy;
        let throughput = s.me_states()[11].max(1.0);
        worst = worst.max((e_in - e_out).abs() / throughput);
        if on_output {
            out.push((t, o));
            output_k += 1;
        }
    }
    (out, counts, worst)
}

/// Reads one output.
type Column = fn(&Outputs) -> f64;

/// The largest difference of a few outputs between two runs on the same 10 ms grid, each
/// relative to the output's range over the reference run.
fn worst_difference(a: &[(f64, Outputs)], b: &[(f64, Outputs)]) -> (f64, &'static str) {
    let columns: [(&str, Column); 6] = [
        ("engine_speed", |o| o.engine_speed),
        ("motor_speed", |o| o.motor_speed),
        ("wheel_speed", |o| o.wheel_speed),
        ("wheel_angle", |o| o.wheel_angle),
        ("battery_energy", |o| o.battery_energy),
        ("loss_energy", |o| o.loss_energy),
    ];
    assert_eq!(a.len(), b.len());
    let mut worst = (0.0, "");
    for (name, f) in columns {
        let (lo, hi) = a.iter().fold((f64::MAX, f64::MIN), |(lo, hi), (_, o)| {
            (lo.min(f(o)), hi.max(f(o)))
        });
        let range = (hi - lo).max(1e-9);
        for ((ta, oa), (tb, ob)) in a.iter().zip(b) {
            assert!((ta - tb).abs() < 1e-9, "{ta} vs {tb}");
            let d = (f(oa) - f(ob)).abs() / range;
            if d > worst.0 {
                worst = (d, name);
            }
        }
    }
    worst
}

#[test]
fn model_exchange_with_its_own_solver_reproduces_co_simulation() {
    let (cs, cs_changes) = run_cs(1e-4);
    let (me, counts, energy) = run_me(1e-4, END, inputs_at);
    // The same mode changes at the same times.
    let kinds = |c: &[(ModeChange, f64)]| c.iter().map(|(k, _)| *k).collect::<Vec<_>>();
    assert_eq!(kinds(&cs_changes), kinds(&counts.changes));
    let dt = cs_changes
        .iter()
        .zip(&counts.changes)
        .map(|((_, a), (_, b))| (a - b).abs())
        .fold(0.0, f64::max);
    println!("mode changes {cs_changes:?}: times differ by {dt:e} s at most");
    assert!(dt <= 1e-6, "{cs_changes:?} vs {:?}", counts.changes);
    let (d, column) = worst_difference(&cs, &me);
    println!("ME (RK4 1e-4) vs CS (solver.step 1e-4): {d:.3e} of the range ({column}); events {counts:?}; energy residual {energy:.3e}");
    assert!(d < 1e-4, "{d:e} of the range of {column}");
    assert!(
        counts.state >= 3,
        "breakaway, stick, ... located: {counts:?}"
    );
    assert_eq!(
        counts.time, 1200,
        "a controller sample every 10 ms: {counts:?}"
    );
    assert!(
        energy < 1e-6,
        "energy closes along the ME trajectory: {energy:e}"
    );
    // The drive went somewhere, stopped and reversed.
    let speeds: Vec<f64> = me.iter().map(|(_, o)| o.wheel_speed).collect();
    assert!(speeds.iter().any(|&w| w > 0.5) && speeds.iter().any(|&w| w < -0.1));
    assert!(me
        .iter()
        .any(|(t, o)| *t > 9.0 && *t < 10.0 && o.wheel_stuck));
}

/// A wheel held right at the breakaway torque by the external load (the engine idling, the
/// motor drive open) does not chatter: a few state events per second, never eight within a
/// millisecond.
#[test]
fn a_wheel_held_at_the_breakaway_torque_does_not_chatter() {
    let static_torque = Parameters::default().plant.vehicle.static_torque;
    for factor in [1.0 - 1e-9, 1.0 - 1e-15, 1.0, 1.0 + 1e-15, 1.0 + 1e-9] {
        for sign in [1.0, -1.0] {
            let load = sign * factor * static_torque;
            let held = move |_t: f64| Inputs {
                load_torque: load,
                ..Inputs::default()
            };
            let (out, counts, energy) = run_me(1e-4, 5.0, held);
            println!(
                "load {load:e} N·m: {counts:?}, stuck at the end: {}",
                out.last().unwrap().1.wheel_stuck
            );
            // Events do not pile up: a short cascade where the wheel cannot decide (break
            // away, reverse, re-stick), then it sticks or rolls; a few per second at most.
            let cascade = counts
                .at
                .windows(8)
                .map(|w| w[7] - w[0])
                .fold(f64::MAX, f64::min);
            assert!(cascade > 1e-3, "load {load:e}: events {:?}", counts.at);
            assert!(
                counts.at.len() <= 25,
                "load {load:e}: events {:?}",
                counts.at
            );
            assert!(energy < 1e-6, "{energy:e}");
        }
    }
}
