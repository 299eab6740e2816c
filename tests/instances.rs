//! Several instances in one process: no shared mutable state between them.

mod common;
use common::*;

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
    // Otherwise the tests below would prove nothing.
    let a = solo(0);
    let b = solo(1);
    assert_ne!(a.last(), b.last());
}

#[test]
fn two_instances_stepped_alternately() {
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
