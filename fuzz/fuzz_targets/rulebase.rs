//! `fuzzy::Engine::from_json_str` on arbitrary UTF-8 text. An accepted rule base is then
//! evaluated on its universes' corners, midpoints and non-finite values: no panic, and
//! every output finite and inside its universe.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(mut engine) = fuzzy::Engine::from_json_str(text) else {
        return;
    };
    let (n_in, n_out) = (engine.input_count(), engine.output_count());
    let ranges: Vec<(f64, f64)> = (0..n_in)
        .map(|i| engine.input_range(i).expect("input range"))
        .collect();
    let universes: Vec<(f64, f64)> = (0..n_out)
        .map(|i| engine.output_range(i).expect("output range"))
        .collect();
    let mut outputs = vec![0.0; n_out];
    // Wrong slice lengths are an error, never a panic.
    assert!(engine.evaluate(&vec![0.0; n_in + 1], &mut outputs).is_err());
    let picks: [fn(f64, f64) -> f64; 8] = [
        |lo, _| lo,
        |_, hi| hi,
        |lo, hi| lo + 0.5 * (hi - lo),
        |lo, hi| lo + 0.25 * (hi - lo),
        |lo, hi| hi - 0.1 * (hi - lo),
        |_, _| f64::NAN,
        |_, _| f64::INFINITY,
        |_, _| f64::NEG_INFINITY,
    ];
    let mut inputs = vec![0.0; n_in];
    for round in 0..12 {
        for (i, (x, &(lo, hi))) in inputs.iter_mut().zip(&ranges).enumerate() {
            // A different pick per input and round, so combinations vary.
            *x = picks[(round * 3 + i * 5 + round * i) % picks.len()](lo, hi);
        }
        engine
            .evaluate(&inputs, &mut outputs)
            .expect("matching lengths");
        for (j, (&y, &(lo, hi))) in outputs.iter().zip(&universes).enumerate() {
            let slack = 1e-9 * lo.abs().max(hi.abs()).max(1.0);
            assert!(
                y.is_finite() && y >= lo - slack && y <= hi + slack,
                "output {j} = {y} outside its universe [{lo}, {hi}] for inputs {inputs:?}"
            );
        }
    }
});
