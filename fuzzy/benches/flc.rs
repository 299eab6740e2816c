//! FLC evaluation cost: the default rule base, both outputs, exact centroid, over one fixed set
//! of 10,000 inputs, by the precomputed max-min centroid and by the general algorithm. One criterion iteration evaluates the whole set; the per-evaluation time is
//! the iteration time / 10,000 (criterion prints it as throughput).
//!
//! The set is read from `HT_FLC_INPUTS` (CSV with a header of input names, as for `flc-eval`) so
//! that `scripts/bench.sh` can give fuzzylite and scikit-fuzzy the very same inputs; without it,
//! 10,000 inputs uniform over each universe come from a fixed LCG.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use std::path::Path;

const N: usize = 10_000;

fn rulebase() -> fuzzy::Engine {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../resources/rulebase.json");
    fuzzy::Engine::from_path(Path::new(path)).expect("default rule base")
}

/// Row-major inputs in the engine's input order.
fn inputs(e: &fuzzy::Engine) -> Vec<f64> {
    let n_in = e.input_count();
    if let Some(path) = std::env::var_os("HT_FLC_INPUTS") {
        let text = std::fs::read_to_string(&path).expect("HT_FLC_INPUTS readable");
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().expect("header").split(',').collect();
        let column: Vec<usize> = e
            .input_names()
            .map(|n| {
                header
                    .iter()
                    .position(|h| *h == n)
                    .expect("column per input")
            })
            .collect();
        let mut xs = Vec::new();
        for line in lines {
            let cells: Vec<f64> = line
                .split(',')
                .map(|c| c.parse().expect("number"))
                .collect();
            xs.extend(column.iter().map(|&c| cells[c]));
        }
        assert_eq!(xs.len(), N * n_in, "HT_FLC_INPUTS holds {N} rows");
        return xs;
    }
    let mut seed = 2026u64;
    let mut xs = Vec::with_capacity(N * n_in);
    for _ in 0..N {
        for i in 0..n_in {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
            let (lo, hi) = e.input_range(i).expect("input");
            xs.push(lo + (hi - lo) * u);
        }
    }
    xs
}

fn flc(c: &mut Criterion) {
    let xs = inputs(&rulebase());
    let mut g = c.benchmark_group("flc");
    g.throughput(Throughput::Elements(N as u64));
    // `default_centroid_10k`: as the FMU runs it (the precomputed max-min centroid);
    // `general_10k`: the general piecewise algorithm on the same inputs, for comparison.
    for (id, mut e) in [
        ("default_centroid_10k", rulebase()),
        ("general_10k", rulebase().general_algorithm()),
    ] {
        let n_in = e.input_count();
        let mut y = vec![0.0; e.output_count()];
        g.bench_function(id, |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for x in xs.chunks_exact(n_in) {
                    e.evaluate(black_box(x), &mut y).expect("evaluates");
                    acc += y[0] + y[1];
                }
                black_box(acc)
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(50).measurement_time(std::time::Duration::from_secs(8));
    targets = flc
}
criterion_main!(benches);
