//! The precomputed max-min centroid against the general piecewise algorithm
//! ([`Engine::general_algorithm`]) on random rule bases and random inputs: within 1e-12 of the
//! output range where it applies, and the general algorithm itself for every other
//! implication/aggregation/defuzzifier combination.

use fuzzy::Engine;
use serde_json::{json, Value};

struct Lcg(u64);

impl Lcg {
    fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn below(&mut self, n: usize) -> usize {
        ((self.unit() * n as f64) as usize).min(n - 1)
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
}

/// Output terms forming a chain (in order, falling edge on rising edge, sometimes apart,
/// vertical edges and plateaus now and then), scaled into `[lo, hi]`; or, with `tangle`,
/// terms anywhere in the universe (the general algorithm then runs).
fn output_terms(g: &mut Lcg, lo: f64, hi: f64, tangle: bool) -> Vec<Value> {
    let n = 2 + g.below(5);
    let mut pts: Vec<[f64; 4]> = Vec::new();
    let (mut a, mut b_min) = (0.0, 0.0_f64);
    for _ in 0..n {
        let b = (a + if g.chance(0.15) { 0.0 } else { g.unit() }).max(b_min);
        let c = b + if g.chance(0.6) { 0.0 } else { g.unit() };
        let d = c + if g.chance(0.15) && c > a {
            0.0
        } else {
            0.1 + g.unit()
        };
        pts.push([a, b, c, d]);
        // The next term rises from within this one's falling edge (or after it), to its end.
        a = c + (d - c) * 1.3 * g.unit();
        b_min = d;
    }
    let top = pts.last().map_or(1.0, |p| p[3]);
    let start = if g.chance(0.5) {
        0.0
    } else {
        -0.2 * g.unit() * top
    };
    let end = if g.chance(0.5) {
        top
    } else {
        top * (1.0 + 0.2 * g.unit())
    };
    let map = |x: f64| lo + (hi - lo) * (x - start) / (end - start);
    pts.iter()
        .enumerate()
        .map(|(j, p)| {
            let mut q = p.map(map);
            if tangle {
                let mut r: Vec<f64> = (0..4).map(|_| lo + 0.9 * (hi - lo) * g.unit()).collect();
                r.sort_by(f64::total_cmp);
                q = [r[0], r[1], r[2], r[3] + 0.1 * (hi - lo)];
            }
            json!({"name": format!("t{j}"), "trapezoid": q})
        })
        .collect()
}

fn condition(g: &mut Lcg, depth: usize) -> Value {
    let clause = |g: &mut Lcg| json!({ format!("x{}", g.below(3)): format!("s{}", g.below(4)) });
    if depth > 1 || g.chance(0.6) {
        let n = 1 + g.below(3);
        return json!({"all": (0..n).map(|_| clause(g)).collect::<Vec<_>>()});
    }
    match g.below(3) {
        0 => json!({"any": [condition(g, depth + 1), condition(g, depth + 1)]}),
        1 => json!({"not": condition(g, depth + 1)}),
        _ => clause(g),
    }
}

fn rule_base(g: &mut Lcg, imp: &str, agg: &str, dfz: &str) -> (Value, Vec<[f64; 2]>) {
    let inputs: Vec<Value> = (0..3)
        .map(|i| {
            json!({"name": format!("x{i}"), "range": [0.0, 1.0], "terms": [
                {"name": "s0", "triangle": [0.0, 0.0, 0.4]},
                {"name": "s1", "triangle": [0.1, 0.35, 0.7]},
                {"name": "s2", "triangle": [0.3, 0.65, 0.9]},
                {"name": "s3", "trapezoid": [0.6, 0.9, 1.0, 1.0]}
            ]})
        })
        .collect();
    let mut ranges = Vec::new();
    let mut term_counts = Vec::new();
    let outputs: Vec<Value> = (0..2)
        .map(|o| {
            let lo = -5.0 + 10.0 * g.unit();
            let hi = lo + 0.1 + 20.0 * g.unit();
            ranges.push([lo, hi]);
            let tangle = g.chance(0.2);
            let terms = output_terms(g, lo, hi, tangle);
            term_counts.push(terms.len());
            json!({"name": format!("y{o}"), "range": [lo, hi], "terms": terms})
        })
        .collect();
    let rules: Vec<Value> = (0..4 + g.below(20))
        .map(|_| {
            let o = g.below(2);
            let mut then = serde_json::Map::new();
            then.insert(
                format!("y{o}"),
                json!(format!("t{}", g.below(term_counts[o]))),
            );
            if g.chance(0.3) {
                let p = 1 - o;
                then.insert(
                    format!("y{p}"),
                    json!(format!("t{}", g.below(term_counts[p]))),
                );
            }
            let weight = if g.chance(0.7) { 1.0 } else { g.unit() };
            json!({"if": condition(g, 0), "then": then, "weight": weight})
        })
        .collect();
    let rb = json!({"implication": imp, "aggregation": agg, "defuzzifier": dfz,
        "inputs": inputs, "outputs": outputs, "rules": rules});
    (rb, ranges)
}

#[test]
fn precomputed_centroid_matches_the_general_algorithm() {
    let mut g = Lcg(14);
    let (mut chains, mut worst) = (0, 0.0_f64);
    for imp in ["min", "product"] {
        for agg in ["max", "bounded_sum", "probabilistic_sum"] {
            for dfz in ["centroid", "bisector", "mean_of_maximum"] {
                for _ in 0..40 {
                    let (rb, ranges) = rule_base(&mut g, imp, agg, dfz);
                    let text = rb.to_string();
                    let mut fast = Engine::from_json_str(&text).expect("valid rule base");
                    let mut general = Engine::from_json_str(&text).unwrap().general_algorithm();
                    let applies = (imp, agg, dfz) == ("min", "max", "centroid");
                    for o in 0..2 {
                        assert!(!general.precomputed_centroid(o));
                        if fast.precomputed_centroid(o) {
                            assert!(applies, "{imp}/{agg}/{dfz} has no precomputed path");
                            chains += 1;
                        }
                    }
                    for _ in 0..200 {
                        let x: Vec<f64> = (0..3).map(|_| 1.1 * g.unit() - 0.05).collect();
                        let (mut y1, mut y2) = ([0.0; 2], [0.0; 2]);
                        let e1 = fast.evaluate(&x, &mut y1).unwrap();
                        let e2 = general.evaluate(&x, &mut y2).unwrap();
                        assert_eq!(e1, e2, "same rules fired: {text}\n{x:?}");
                        for o in 0..2 {
                            let range = ranges[o][1] - ranges[o][0];
                            let d = (y1[o] - y2[o]).abs() / range;
                            if fast.precomputed_centroid(o) {
                                worst = worst.max(d);
                                assert!(
                                    d <= 1e-12,
                                    "y{o}: {} vs {} ({d:e}): {text}\n{x:?}",
                                    y1[o],
                                    y2[o]
                                );
                            } else {
                                assert_eq!(y1[o].to_bits(), y2[o].to_bits(), "{text}\n{x:?}");
                            }
                        }
                    }
                }
            }
        }
    }
    println!("{chains} precomputed outputs, worst difference {worst:e} of the range");
    assert!(
        chains > 40,
        "the random chains take the precomputed path: {chains}"
    );
}

#[test]
fn the_default_rule_base_takes_the_precomputed_path_and_keeps_exact_peaks() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../resources/rulebase.json");
    let mut e = Engine::from_path(std::path::Path::new(path)).unwrap();
    assert!(e.precomputed_centroid(0) && e.precomputed_centroid(1));
    // Resting pedals: one symmetric term fires, the output is exactly its peak.
    let mut y = [f64::NAN; 2];
    e.evaluate(&[0.0, 0.0, 0.0, 0.0], &mut y).unwrap();
    assert_eq!(y, [0.0, 0.0]);
}
