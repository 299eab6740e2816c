//! The project's default rule base (`resources/rulebase.json`).

use fuzzy::{Aggregation, Defuzzifier, Engine, Implication, RuleBase};

const PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../resources/rulebase.json");

fn engine() -> Engine {
    Engine::from_path(std::path::Path::new(PATH)).unwrap()
}

#[test]
fn layout() {
    let e = engine();
    assert_eq!(e.rule_count(), 24);
    assert_eq!(e.implication(), Implication::Min);
    assert_eq!(e.aggregation(), Aggregation::Max);
    assert_eq!(e.defuzzifier(), Defuzzifier::Centroid);
    let inputs: Vec<&str> = e.input_names().collect();
    assert_eq!(
        inputs,
        ["accelerator_rate", "brake_rate", "brake", "accelerator"]
    );
    let outputs: Vec<&str> = e.output_names().collect();
    assert_eq!(outputs, ["acceleration", "deceleration"]);
    let rate = ["zero", "slow", "medium", "fast"];
    assert_eq!(e.input_terms(0).collect::<Vec<_>>(), rate);
    assert_eq!(e.input_terms(1).collect::<Vec<_>>(), rate);
    assert_eq!(
        e.input_terms(2).collect::<Vec<_>>(),
        ["released", "light", "firm", "full"]
    );
    assert_eq!(
        e.input_terms(3).collect::<Vec<_>>(),
        ["released", "light", "half", "full"]
    );
    for o in 0..2 {
        assert_eq!(
            e.output_terms(o).collect::<Vec<_>>(),
            ["zero", "idle", "low", "medium", "high"]
        );
        assert_eq!(e.output_range(o), Some((-0.25, 1.25)));
    }
    assert_eq!(e.input_range(0), Some((0.0, 2.0)));
    assert_eq!(e.input_range(1), Some((0.0, 2.0)));
    assert_eq!(e.input_range(2), Some((0.0, 1.0)));
    assert_eq!(e.input_range(3), Some((0.0, 1.0)));
}

#[test]
fn all_terms_are_equally_spaced_symmetric_triangles() {
    let text = std::fs::read_to_string(PATH).unwrap();
    let rb = RuleBase::from_json_str(&text).unwrap();
    for v in rb.inputs.iter().chain(&rb.outputs) {
        let [lo, hi] = v.range;
        let n = v.terms.len();
        // Inputs: peaks from end to end, end triangles cut by the universe. Outputs: full
        // triangles, the universe one spacing wider than the peaks on each side.
        let is_output = v.no_rule_fired.is_some();
        let (first, h) = if is_output {
            let h = (hi - lo) / (n + 1) as f64;
            (lo + h, h)
        } else {
            (lo, (hi - lo) / (n - 1) as f64)
        };
        for (i, t) in v.terms.iter().enumerate() {
            let [a, b, c] = t.triangle.expect("triangle");
            let centre = first + i as f64 * h;
            assert!((b - centre).abs() < 1e-15, "{} {}", v.name, t.name);
            assert!((a - (centre - h).max(lo)).abs() < 1e-15);
            assert!((c - (centre + h).min(hi)).abs() < 1e-15);
            if is_output {
                assert!(
                    ((b - a) - (c - b)).abs() < 1e-15,
                    "{} {} not symmetric",
                    v.name,
                    t.name
                );
            }
        }
        if let Some(p) = v.no_rule_fired {
            assert_eq!(p.default, Some(0.0));
            assert!(!p.hold);
        }
    }
    assert!(rb.description.is_some());
    assert!(rb
        .rules
        .iter()
        .all(|r| r.weight == 1.0 && r.comment.is_some()));
}

fn run(e: &mut Engine, acc_rate: f64, brake_rate: f64, brake: f64, acc: f64) -> [f64; 2] {
    let mut y = [0.0; 2];
    e.evaluate(&[acc_rate, brake_rate, brake, acc], &mut y)
        .unwrap();
    y
}

#[test]
fn behaviour() {
    let mut e = engine();
    // Faster accelerator press → more acceleration (B3).
    let mut last = -1.0;
    for r in [0.0, 0.3, 0.7, 1.0, 1.4, 2.0] {
        let [a, _] = run(&mut e, r, 0.0, 0.0, 0.5);
        assert!(a > last, "acceleration not increasing at rate {r}");
        last = a;
    }
    // The brake overrides the accelerator: brake full → acceleration "zero".
    let [a, d] = run(&mut e, 2.0, 0.0, 1.0, 1.0);
    assert!(a.abs() < 1e-15, "{a}");
    // Held full brake → deceleration "medium" (centroid .75).
    assert!((d - 0.75).abs() < 1e-15, "{d}");
    // Pressing faster decelerates harder (B5).
    let mut last = -1.0;
    for r in [0.0, 0.5, 1.0, 1.5, 2.0] {
        let [_, d] = run(&mut e, 0.0, r, 0.5, 0.0);
        assert!(d > last, "deceleration not increasing at brake rate {r}");
        last = d;
    }
    // Resting pedals: both outputs "zero", a full symmetric triangle: exactly its peak 0.
    let [a, d] = run(&mut e, 0.0, 0.0, 0.0, 0.0);
    assert!(a.abs() < 1e-15 && d.abs() < 1e-15, "{a} {d}");
}
