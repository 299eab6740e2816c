//! Rough timing of `Engine::evaluate` on the default rule base:
//! `cargo run --release -p fuzzy --example bench [RULEBASE.json]`.

use std::hint::black_box;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(env!("CARGO_MANIFEST_DIR"), "/../resources/rulebase.json").to_owned()
    });
    let mut e = fuzzy::Engine::from_path(std::path::Path::new(&path))?;
    let n_in = e.input_count();
    // 4096 pseudo-random input vectors spread over the universes.
    let mut seed = 1u64;
    let mut xs = Vec::with_capacity(4096 * n_in);
    for _ in 0..4096 {
        for i in 0..n_in {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
            let (lo, hi) = e.input_range(i).unwrap_or((0.0, 1.0));
            xs.push(lo + (hi - lo) * u);
        }
    }
    let mut y = vec![0.0; e.output_count()];
    let iters = 2_000_000usize;
    let mut acc = 0.0;
    for k in 0..100_000 {
        let x = &xs[(k % 4096) * n_in..][..n_in];
        e.evaluate(x, &mut y)?;
        acc += y[0];
    }
    let t = Instant::now();
    for k in 0..iters {
        let x = &xs[(k % 4096) * n_in..][..n_in];
        e.evaluate(black_box(x), &mut y)?;
        acc += y[0];
    }
    let dt = t.elapsed();
    black_box(acc);
    println!(
        "{:.1} ns per evaluation ({iters} evaluations)",
        dt.as_nanos() as f64 / iters as f64
    );
    Ok(())
}
