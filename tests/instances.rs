//! Several instances in one process: no shared mutable state between them, and no memory
//! kept after an instance is freed.

mod common;
use common::*;
use std::sync::Mutex;

/// The tests of this file run one at a time: the heap measurement is process-wide.
static SERIAL: Mutex<()> = Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

const STEPS: usize = 500; // 0 → 5 s

/// Eight different pedal profiles (accelerator, brake) for step k.
fn profile(i: usize) -> Profile {
    const PROFILES: [Profile; 8] = [
        |k| reference_profile(k),
        |k| (if k >= 50 { 1.0 } else { 0.0 }, 0.0),
        |k| ((k / 10) as f64 * 0.02, 0.0), // slow ramp 0 … 0.98 over 5 s
        |k| {
            (
                if k < 300 { 0.8 } else { 0.0 },
                if k >= 300 { 1.0 } else { 0.0 },
            )
        },
        |k| (0.3 + 0.3 * ((k / 50) % 2) as f64, 0.0),
        |_| (0.0, 0.0),
        |k| (0.5, if (200..250).contains(&k) { 0.4 } else { 0.0 }),
        |k| (if k % 100 < 50 { 0.9 } else { 0.1 }, 0.0),
    ];
    PROFILES[i]
}

fn solo(i: usize) -> Vec<Vec<u64>> {
    let fmu = Fmu::initialized(&format!("solo{i}"), None);
    run(&fmu, profile(i), 0, STEPS)
}

#[test]
fn profiles_differ() {
    let _serial = serial();
    // Otherwise the tests below would prove nothing.
    let a = solo(0);
    let b = solo(1);
    assert_ne!(a.last(), b.last());
}

#[test]
fn two_instances_stepped_alternately() {
    let _serial = serial();
    let (pa, pb) = (profile(0), profile(3));
    let expected_a = solo(0);
    let expected_b = solo(3);
    let a = Fmu::initialized("A", None);
    let b = Fmu::initialized("B", None);
    let mut got_a = Vec::new();
    let mut got_b = Vec::new();
    for k in 0..STEPS {
        // Interleave at the finest grain: each call of one instance between the other's.
        got_a.extend(run(&a, pa, k, k + 1));
        got_b.extend(run(&b, pb, k, k + 1));
    }
    assert_same_run("instance A (alternating)", &expected_a, &got_a, 0);
    assert_same_run("instance B (alternating)", &expected_b, &got_b, 0);
    // Each instance's messages carry its own name.
    for e in a.log.entries() {
        assert_eq!(e.instance, "A");
    }
    for e in b.log.entries() {
        assert_eq!(e.instance, "B");
    }
}

#[test]
fn eight_instances_in_eight_threads() {
    let _serial = serial();
    let expected: Vec<_> = (0..8).map(solo).collect();
    let barrier = std::sync::Barrier::new(8);
    let got: Vec<Vec<Vec<u64>>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..8)
            .map(|i| {
                let barrier = &barrier;
                s.spawn(move || {
                    let fmu = Fmu::initialized(&format!("thread{i}"), None);
                    barrier.wait(); // all instances exist before anyone steps
                    run(&fmu, profile(i), 0, STEPS)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("thread panicked"))
            .collect()
    });
    for i in 0..8 {
        assert_same_run(&format!("thread {i}"), &expected[i], &got[i], 0);
    }
}

/// What one thread of `eight_scenarios_in_eight_threads` drives: a scenario file, or the
/// reference pedal profile.
enum Drive {
    Scenario(Scenario),
    Reference,
}

/// Communication step of the scenario runs (fmpy's default output interval of the demos).
const SCENARIO_H: f64 = 0.01;

impl Drive {
    fn name(&self) -> &str {
        match self {
            Drive::Scenario(s) => &s.name,
            Drive::Reference => "reference_profile",
        }
    }

    fn run(&self, fmu: &Fmu) -> Vec<Vec<u64>> {
        match self {
            Drive::Scenario(s) => run_scenario(fmu, s, SCENARIO_H),
            Drive::Reference => run_inputs(fmu, H, STEPS, |k| {
                let (accelerator, brake) = reference_profile(k);
                let mut inputs = START_INPUTS;
                (inputs[1], inputs[2]) = (accelerator, brake);
                inputs
            }),
        }
    }
}

#[test]
fn eight_scenarios_in_eight_threads() {
    let _serial = serial();
    let mut drives: Vec<Drive> = Scenario::names()
        .iter()
        .map(|n| Drive::Scenario(Scenario::load(n)))
        .collect();
    assert_eq!(
        drives.len(),
        7,
        "scenarios/*.csv: the demo's seven scenarios"
    );
    drives.push(Drive::Reference);

    let serial_runs: Vec<Vec<Vec<u64>>> = drives
        .iter()
        .map(|d| d.run(&Fmu::initialized(&format!("serial-{}", d.name()), None)))
        .collect();
    // The runs differ from each other, so a mixed-up instance could not pass unnoticed.
    for (i, a) in serial_runs.iter().enumerate() {
        for b in &serial_runs[i + 1..] {
            assert_ne!(a[..a.len().min(b.len())], b[..a.len().min(b.len())]);
        }
    }

    let barrier = std::sync::Barrier::new(drives.len());
    let threaded: Vec<Vec<Vec<u64>>> = std::thread::scope(|s| {
        let handles: Vec<_> = drives
            .iter()
            .map(|d| {
                let barrier = &barrier;
                s.spawn(move || {
                    let fmu = Fmu::initialized(&format!("thread-{}", d.name()), None);
                    barrier.wait(); // all instances exist before anyone steps
                    d.run(&fmu)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("thread panicked"))
            .collect()
    });
    for ((d, expected), got) in drives.iter().zip(&serial_runs).zip(&threaded) {
        let h = match d {
            Drive::Scenario(_) => SCENARIO_H,
            Drive::Reference => H,
        };
        assert_same_outputs(d.name(), expected, got, h);
    }
}

#[test]
fn instantiate_free_cycles_leave_the_heap_flat() {
    let _serial = serial();
    // glibc's mallinfo2 counts chunks parked in its bins and per-thread caches as in use;
    // each initialization parses the rule base (many small allocations of varied sizes), so
    // the bins keep settling for a while: after 1,500 cycles the heap still grows by a few
    // KiB per 1,000 cycles, less the longer it runs (a leak grows by the same amount every
    // cycle; valgrind's leak check in scripts/valgrind.sh sees none). The bound fails a leak
    // of 33 bytes per cycle.
    const WARM_UP: usize = 1500;
    const CYCLES: usize = 1000;
    const BOUND: usize = 32 * 1024;
    // A fixed-length name: the only thing that differs between cycles is the instance.
    let cycle = |i: usize| {
        let fmu = Fmu::initialized(&format!("cycle{:04}", i % 10_000), None);
        let rows = run(&fmu, reference_profile, 0, 5);
        assert_eq!(rows.len(), 5);
        assert_eq!(fmu.terminate(), OK, "{}", fmu.log.dump());
        heap_in_use()
    };
    for i in 0..WARM_UP {
        cycle(i);
    }
    let (heap_before, rss_before) = (heap_in_use(), rss_kib());
    let mut heap_with_instance = 0;
    for i in 0..CYCLES {
        heap_with_instance = heap_with_instance.max(cycle(i));
    }
    let (heap_after, rss_after) = (heap_in_use(), rss_kib());
    println!(
        "{CYCLES} instantiate/free cycles: heap in use {heap_before} -> {heap_after} bytes \
         ({:+} bytes; {heap_with_instance} bytes with an instance alive), \
         RSS {rss_before:?} -> {rss_after:?} KiB",
        heap_after as i64 - heap_before as i64
    );
    if under_valgrind() {
        println!("heap not measured: under valgrind, whose leak check covers these cycles");
        return;
    }
    // The measurement sees an instance at all (else the bound below would prove nothing).
    assert!(
        heap_with_instance > heap_before + 1024,
        "mallinfo2 does not see the instances: {heap_before} -> {heap_with_instance} bytes"
    );
    assert!(
        heap_after <= heap_before + BOUND,
        "heap grew by {} bytes over {CYCLES} instantiate/free cycles (bound {BOUND})",
        heap_after - heap_before
    );
}
