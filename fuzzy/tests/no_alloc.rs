//! `Engine::evaluate` performs no heap allocation (counted with a global
//! allocator wrapper). This file holds a single test so that no other test
//! thread allocates concurrently.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        System.alloc(l)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        System.dealloc(p, l)
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        System.realloc(p, l, n)
    }
}

#[global_allocator]
static A: Counting = Counting;

fn lcg(s: &mut u64) -> f64 {
    *s = s
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*s >> 11) as f64 / (1u64 << 53) as f64
}

#[test]
fn evaluate_does_not_allocate() {
    let default = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../resources/rulebase.json"
    ))
    .unwrap();
    let mixed = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/rulebase_mixed.json"
    ))
    .unwrap();
    let mut engines = Vec::new();
    for text in [&default, &mixed] {
        for imp in ["min", "product"] {
            for agg in ["max", "bounded_sum", "probabilistic_sum"] {
                for dfz in ["centroid", "bisector", "mean_of_maximum"] {
                    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
                    v["implication"] = imp.into();
                    v["aggregation"] = agg.into();
                    v["defuzzifier"] = dfz.into();
                    engines.push(fuzzy::Engine::from_json_str(&v.to_string()).unwrap());
                }
            }
        }
    }
    let mut seed = 42u64;
    let mut x = [0.0; 4];
    let mut y = [0.0; 2];
    // Positive control: the counter sees allocations.
    let probe = ALLOCS.load(Ordering::SeqCst);
    let v = std::hint::black_box(vec![1u8; 16]);
    assert!(ALLOCS.load(Ordering::SeqCst) > probe);
    drop(v);
    let before = ALLOCS.load(Ordering::SeqCst);
    for e in &mut engines {
        let n = e.input_count();
        for k in 0..2000 {
            for (i, xi) in x[..n].iter_mut().enumerate() {
                let (lo, hi) = e.input_range(i).unwrap();
                *xi = match k % 10 {
                    0 => f64::NAN,
                    1 => lo - 1.0,
                    2 => hi,
                    _ => lo + (hi - lo) * lcg(&mut seed),
                };
            }
            let _ = e.evaluate(&x[..n], &mut y).unwrap();
        }
        let held = e.held_outputs().len();
        let h = [0.0; 2];
        e.set_held_outputs(&h[..held]).unwrap();
        e.reset();
    }
    let after = ALLOCS.load(Ordering::SeqCst);
    assert_eq!(
        after - before,
        0,
        "evaluate allocated {} times",
        after - before
    );
}
