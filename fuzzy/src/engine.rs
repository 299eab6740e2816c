//! The compiled, allocation-free inference engine.

use std::path::Path;

use crate::error::{DimensionError, RuleBaseError};
use crate::model::{Aggregation, Clause, Condition, Defuzzifier, Implication, RuleBase};
use crate::validate::{term_points, validate};

/// Maximum number of output variables of one engine (size of the
/// [`Evaluation`] bit mask).
pub const MAX_OUTPUTS: usize = 64;

/// Relative tolerance used by mean-of-maximum to decide that a value equals
/// the maximum of the aggregate.
pub const MOM_TOLERANCE: f64 = 1e-12;

/// A piecewise-linear membership function in canonical trapezoid form
/// `p0 ≤ p1 ≤ p2 ≤ p3` (triangle: `p1 = p2`; shoulders: the outer points at the
/// universe bound, or further out). Points may lie outside the universe.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Mf {
    p: [f64; 4],
    /// 1/(p1 − p0) and 1/(p3 − p2) (0 for vertical edges).
    k_rise: f64,
    k_fall: f64,
}

impl Mf {
    fn new(p: [f64; 4]) -> Mf {
        let inv = |d: f64| if d > 0.0 { 1.0 / d } else { 0.0 };
        Mf {
            p,
            k_rise: inv(p[1] - p[0]),
            k_fall: inv(p[3] - p[2]),
        }
    }

    /// Membership at `x` (vertical edges take the value 1 at the edge).
    #[inline]
    fn eval(&self, x: f64) -> f64 {
        let [a, b, c, d] = self.p;
        if x < a || x > d {
            0.0
        } else if x >= b && x <= c {
            1.0
        } else if x < b {
            (x - a) * self.k_rise
        } else {
            (d - x) * self.k_fall
        }
    }

    /// Values at `x0` and `x1` of the linear segment of the function that
    /// contains the open interval `(x0, x1)` (no breakpoint of the function
    /// lies strictly inside it). One-sided limits at vertical edges.
    #[inline]
    fn segment(&self, x0: f64, x1: f64) -> (f64, f64) {
        let [a, b, c, d] = self.p;
        let m = 0.5 * (x0 + x1);
        if m <= a || m >= d {
            (0.0, 0.0)
        } else if m >= b && m <= c {
            (1.0, 1.0)
        } else if m < b {
            ((x0 - a) * self.k_rise, (x1 - a) * self.k_rise)
        } else {
            ((d - x0) * self.k_fall, (d - x1) * self.k_fall)
        }
    }
}

#[derive(Debug, Clone)]
struct Var {
    name: String,
    lo: f64,
    hi: f64,
    term_names: Vec<String>,
    mfs: Vec<Mf>,
    /// Offset of this variable's terms in the flat term arrays.
    offset: usize,
}

/// What an exact max-min centroid needs of one output term, computed once from the rule base
/// (see [`Chain`]). Widths of the rising edge ρ, the falling edge φ and half the plateau γ;
/// `r` the middle of the plateau, about which the term's moment is taken.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ChainTerm {
    r: f64,
    rho: f64,
    phi: f64,
    gamma: f64,
    /// Overlap with the next term, when their supports overlap: min(μ_j, μ_j+1) there is a
    /// triangle of apex `x` and height `height`, `left`/`right` wide below its apex.
    overlap: Option<Overlap>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Overlap {
    x: f64,
    height: f64,
    left: f64,
    right: f64,
}

/// An output whose terms lie inside its universe, in order, each overlapping at most its
/// neighbours, and only falling edge on rising edge. Then the max-min aggregate is
/// Σ_j min(w_j, μ_j) − Σ_j min(w_j, w_j+1, μ_j, μ_j+1): its area and moment are sums of
/// clipped trapezoids and clipped overlap triangles, in closed form in the levels w, and an
/// evaluation does only that arithmetic (no breakpoints, no sorting, no envelope).
#[derive(Debug, Clone, PartialEq)]
struct Chain {
    terms: Vec<ChainTerm>,
}

/// Half of a term clipped at level `w` ∈ (0, 1], on the side of edge width `sigma`, with half
/// plateau `gamma`, measured from the plateau's middle: (area, moment about the middle).
/// Written so that the two halves of a symmetric term give equal values (the moment of a
/// symmetric term is exactly 0, and one symmetric term gives exactly its middle).
#[inline(always)]
fn half_clipped(w: f64, sigma: f64, gamma: f64) -> (f64, f64) {
    // Plateau at height w from 0 to e, then the edge from (e, w) down to (e + wσ, 0).
    let ws = w * sigma;
    let e = gamma + (sigma - ws);
    let ramp = 0.5 * w * ws;
    (
        w * e + ramp,
        0.5 * w * e * e + ramp * (e + ws * (1.0 / 3.0)),
    )
}

impl Chain {
    /// The chain of output `v`, when its terms form one (see [`Chain`]).
    fn of(v: &Var) -> Option<Chain> {
        let inside = |x: f64| x >= v.lo && x <= v.hi;
        if !v.mfs.iter().all(|m| m.p.iter().all(|&x| inside(x))) {
            return None;
        }
        let mut terms = Vec::with_capacity(v.mfs.len());
        for (j, m) in v.mfs.iter().enumerate() {
            let [a, b, c, d] = m.p;
            // Only the next term may overlap this one, and not beyond its rising edge.
            if v.mfs[j + 1..].iter().skip(1).any(|n| n.p[0] < d) {
                return None;
            }
            let overlap = match v.mfs.get(j + 1) {
                Some(n) if n.p[0] < d => {
                    let [a2, b2, ..] = n.p;
                    if c > a2 || d > b2 {
                        return None;
                    }
                    // Falling edge (d − x)/φ meets rising edge (x − a2)/ρ2.
                    let (phi, rho2) = (d - c, b2 - a2);
                    let x = (d * rho2 + a2 * phi) / (rho2 + phi);
                    Some(Overlap {
                        x,
                        height: (d - a2) / (rho2 + phi),
                        left: x - a2,
                        right: d - x,
                    })
                }
                _ => None,
            };
            terms.push(ChainTerm {
                r: 0.5 * (b + c),
                rho: b - a,
                phi: d - c,
                gamma: 0.5 * (c - b),
                overlap,
            });
        }
        Some(Chain { terms })
    }

    /// Centroid of max_j min(`levels[j]`, μ_j); `None` when no level is > 0 or the area is 0.
    #[inline]
    fn centroid(&self, levels: &[f64]) -> Option<f64> {
        let (mut area, mut moment) = (0.0, 0.0);
        let mut active = 0usize;
        let mut single = 0.0;
        for (t, &w) in self.terms.iter().zip(levels) {
            if w > 0.0 {
                let w = w.min(1.0);
                let (al, ml) = half_clipped(w, t.rho, t.gamma);
                let (ar, mr) = half_clipped(w, t.phi, t.gamma);
                let a = al + ar;
                let m = mr - ml;
                area += a;
                moment += a * t.r + m;
                active += 1;
                single = t.r + m / a;
            }
        }
        // Overlaps of neighbours that are both active.
        for (j, t) in self.terms.iter().enumerate() {
            if let Some(o) = &t.overlap {
                let u = levels[j].min(levels[j + 1]);
                if u > 0.0 {
                    let u = (u / o.height).min(1.0);
                    let (al, ml) = half_clipped(u, o.left, 0.0);
                    let (ar, mr) = half_clipped(u, o.right, 0.0);
                    let a = o.height * (al + ar);
                    area -= a;
                    moment -= a * o.x + o.height * (mr - ml);
                }
            }
        }
        if active == 0 || area.is_nan() || area <= 0.0 {
            return None;
        }
        Some(if active == 1 { single } else { moment / area })
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Policy {
    Hold,
    Default(f64),
}

#[derive(Debug, Clone, Copy)]
enum Op {
    /// Push the membership of flat input term `i`.
    Load(u32),
    /// Replace top by `1 - top`.
    Not,
    /// Pop `n` values, push their minimum.
    Min(u32),
    /// Pop `n` values, push their maximum.
    Max(u32),
}

#[derive(Debug, Clone, Copy)]
struct CRule {
    ops: (u32, u32),
    cons: (u32, u32),
    weight: f64,
    /// The condition is a plain AND of clauses (`Load`… then at most one `Min`): its strength
    /// is the smallest membership, found without the stack and ending at the first 0.
    and_of_loads: bool,
}

/// One aggregated piece: a polynomial in `t = x - x0` on `[x0, x1]`.
#[derive(Debug, Clone, Copy, Default)]
struct Piece {
    x0: f64,
    x1: f64,
    off: u32,
    n: u32,
}

/// Pre-sized scratch memory; nothing in here grows during evaluation.
#[derive(Debug, Clone)]
struct Scratch {
    mu: Vec<f64>,
    stack: Vec<f64>,
    strengths: Vec<f64>,
    /// Max aggregation: level per flat output term.
    levels: Vec<f64>,
    /// Active implied terms of the output being processed: (term, level).
    acts: Vec<(u32, f64)>,
    /// Sum aggregations: activations per output (flat, `act_off` offsets).
    rule_acts: Vec<(u32, f64)>,
    rule_act_len: Vec<u32>,
    bps: Vec<f64>,
    lines: Vec<(f64, f64)>,
    pieces: Vec<Piece>,
    coef: Vec<f64>,
    areas: Vec<f64>,
}

/// The result of one [`Engine::evaluate`] call.
///
/// Bit `i` of the mask is set when no rule fired for output `i` (its
/// aggregate was identically zero), so that the output was produced by its
/// `no_rule_fired` policy. Callers typically log a warning.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Evaluation {
    mask: u64,
}

impl Evaluation {
    /// Whether no rule fired for output `idx` (`false` for out-of-range `idx`).
    pub fn no_rule_fired(&self, idx: usize) -> bool {
        idx < 64 && self.mask & (1u64 << idx) != 0
    }
    /// Bit mask: bit `i` set ⇔ no rule fired for output `i`.
    pub fn no_rule_fired_mask(&self) -> u64 {
        self.mask
    }
    /// Whether at least one rule fired for every output.
    pub fn all_fired(&self) -> bool {
        self.mask == 0
    }
}

/// A validated, compiled Mamdani engine, ready to evaluate.
///
/// All scratch memory is allocated by [`Engine::new`]; [`Engine::evaluate`]
/// allocates nothing. The only state carried between evaluations is the
/// per-output "held" value (see [`Engine::held_outputs`]).
#[derive(Debug, Clone)]
pub struct Engine {
    implication: Implication,
    aggregation: Aggregation,
    defuzzifier: Defuzzifier,
    inputs: Vec<Var>,
    outputs: Vec<Var>,
    policies: Vec<Policy>,
    initial: Vec<f64>,
    held: Vec<f64>,
    ops: Vec<Op>,
    rules: Vec<CRule>,
    /// Consequents: (output index, flat output term index).
    cons: Vec<(u32, u32)>,
    /// Sum aggregations: offset of each output's activation slots in `rule_acts`.
    act_off: Vec<u32>,
    /// Per output, its [`Chain`] when the engine is min/max/centroid and the output's terms
    /// form one (empty otherwise, or after [`Engine::general_algorithm`]).
    chains: Vec<Option<Chain>>,
    s: Scratch,
}

fn compile_condition(
    c: &Condition,
    inputs: &[Var],
    ops: &mut Vec<Op>,
    depth: usize,
    max_depth: &mut usize,
) {
    // Each clause leaves exactly one value on the stack.
    for (k, cl) in c.0.iter().enumerate() {
        let d = depth + k;
        match cl {
            Clause::Is { variable, term } => {
                // Validated beforehand: both lookups succeed.
                let v = inputs.iter().find(|v| &v.name == variable);
                let idx = v.and_then(|v| {
                    v.term_names
                        .iter()
                        .position(|t| t == term)
                        .map(|j| v.offset + j)
                });
                ops.push(Op::Load(idx.unwrap_or(0) as u32));
                *max_depth = (*max_depth).max(d + 1);
            }
            Clause::All(list) | Clause::Any(list) => {
                for (j, sub) in list.iter().enumerate() {
                    compile_condition(sub, inputs, ops, d + j, max_depth);
                }
                if list.len() > 1 {
                    let n = list.len() as u32;
                    ops.push(if matches!(cl, Clause::All(_)) {
                        Op::Min(n)
                    } else {
                        Op::Max(n)
                    });
                }
            }
            Clause::Not(sub) => {
                compile_condition(sub, inputs, ops, d, max_depth);
                ops.push(Op::Not);
            }
        }
    }
    if c.0.len() > 1 {
        ops.push(Op::Min(c.0.len() as u32));
    }
}

fn build_vars(list: &[crate::model::Variable]) -> Vec<Var> {
    let mut offset = 0;
    list.iter()
        .map(|v| {
            let [lo, hi] = v.range;
            let mfs: Vec<Mf> = v
                .terms
                .iter()
                .map(|t| {
                    Mf::new(
                        term_points(t, lo, hi)
                            .map(|(_, _, p)| p)
                            .unwrap_or([lo, lo, hi, hi]),
                    )
                })
                .collect();
            let var = Var {
                name: v.name.clone(),
                lo,
                hi,
                term_names: v.terms.iter().map(|t| t.name.clone()).collect(),
                mfs,
                offset,
            };
            offset += v.terms.len();
            var
        })
        .collect()
}

impl Engine {
    /// Validate and compile a rule base. Returns the first error in file
    /// order (use [`RuleBase::validate`] to get all of them).
    pub fn new(rb: &RuleBase) -> Result<Engine, RuleBaseError> {
        if let Some(e) = validate(rb).into_iter().next() {
            return Err(e);
        }
        let inputs = build_vars(&rb.inputs);
        let outputs = build_vars(&rb.outputs);
        let n_in_terms: usize = inputs.iter().map(|v| v.mfs.len()).sum();
        let n_out_terms: usize = outputs.iter().map(|v| v.mfs.len()).sum();

        let mut ops = Vec::new();
        let mut cons = Vec::new();
        let mut rules = Vec::with_capacity(rb.rules.len());
        let mut max_depth = 1;
        let mut per_output_cons = vec![0u32; outputs.len()];
        for r in &rb.rules {
            let o0 = ops.len() as u32;
            compile_condition(&r.condition, &inputs, &mut ops, 0, &mut max_depth);
            let c0 = cons.len() as u32;
            for (out, term) in &r.then.0 {
                let oi = outputs.iter().position(|v| &v.name == out).unwrap_or(0);
                let v = &outputs[oi];
                let tj = v.term_names.iter().position(|t| t == term).unwrap_or(0);
                cons.push((oi as u32, (v.offset + tj) as u32));
                per_output_cons[oi] += 1;
            }
            let body = &ops[o0 as usize..];
            let loads = body.iter().filter(|op| matches!(op, Op::Load(_))).count();
            let and_of_loads = match body {
                [Op::Load(_)] => true,
                [.., Op::Min(n)] => *n as usize == loads && loads + 1 == body.len(),
                _ => false,
            };
            rules.push(CRule {
                ops: (o0, ops.len() as u32),
                cons: (c0, cons.len() as u32),
                weight: r.weight,
                and_of_loads,
            });
        }

        let mut act_off = Vec::with_capacity(outputs.len() + 1);
        let mut acc = 0u32;
        for &n in &per_output_cons {
            act_off.push(acc);
            acc += n;
        }
        act_off.push(acc);

        // Maximum number of simultaneous activations of one output.
        let max_acts = outputs
            .iter()
            .enumerate()
            .map(|(i, v)| match rb.aggregation {
                Aggregation::Max => v.mfs.len(),
                _ => per_output_cons[i] as usize,
            })
            .max()
            .unwrap_or(0)
            .max(1);
        // Breakpoints: 4 points per activation.
        let bp_cap = 4 * max_acts;
        // Pieces per interval: max envelope ≤ #lines, bounded sum ≤ 2, other 1.
        let pieces_cap = bp_cap * (max_acts + 2);
        let coef_cap = (pieces_cap * 2).max(bp_cap * (max_acts + 1));

        let policies: Vec<Policy> = rb
            .outputs
            .iter()
            .map(|v| match v.no_rule_fired {
                Some(n) if n.hold => Policy::Hold,
                Some(n) => Policy::Default(n.default.unwrap_or(v.range[0])),
                None => Policy::Default(v.range[0]),
            })
            .collect();
        let initial: Vec<f64> = rb
            .outputs
            .iter()
            .map(|v| {
                v.no_rule_fired
                    .and_then(|n| n.default)
                    .unwrap_or(v.range[0])
            })
            .collect();

        let s = Scratch {
            mu: vec![0.0; n_in_terms],
            stack: vec![0.0; max_depth + 1],
            strengths: vec![0.0; rules.len()],
            levels: vec![0.0; n_out_terms],
            acts: Vec::with_capacity(max_acts),
            rule_acts: vec![(0, 0.0); acc as usize],
            rule_act_len: vec![0; outputs.len()],
            bps: Vec::with_capacity(bp_cap),
            lines: Vec::with_capacity(max_acts),
            pieces: Vec::with_capacity(pieces_cap),
            coef: Vec::with_capacity(coef_cap),
            areas: Vec::with_capacity(pieces_cap),
        };
        let chains = if (rb.implication, rb.aggregation, rb.defuzzifier)
            == (Implication::Min, Aggregation::Max, Defuzzifier::Centroid)
        {
            outputs.iter().map(Chain::of).collect()
        } else {
            Vec::new()
        };
        Ok(Engine {
            chains,
            implication: rb.implication,
            aggregation: rb.aggregation,
            defuzzifier: rb.defuzzifier,
            inputs,
            outputs,
            policies,
            held: initial.clone(),
            initial,
            ops,
            rules,
            cons,
            act_off,
            s,
        })
    }

    /// Parse, validate and compile a rule base from JSON text.
    pub fn from_json_str(text: &str) -> Result<Engine, RuleBaseError> {
        Engine::new(&RuleBase::from_json_str(text)?)
    }

    /// Read, validate and compile a rule-base file.
    pub fn from_path(path: &Path) -> Result<Engine, RuleBaseError> {
        Engine::new(&RuleBase::from_path(path)?)
    }

    /// Input names, in evaluation order.
    pub fn input_names(&self) -> impl Iterator<Item = &str> {
        self.inputs.iter().map(|v| v.name.as_str())
    }
    /// Output names, in evaluation order.
    pub fn output_names(&self) -> impl Iterator<Item = &str> {
        self.outputs.iter().map(|v| v.name.as_str())
    }
    /// Number of inputs.
    pub fn input_count(&self) -> usize {
        self.inputs.len()
    }
    /// Number of outputs.
    pub fn output_count(&self) -> usize {
        self.outputs.len()
    }
    /// Number of rules.
    pub fn rule_count(&self) -> usize {
        self.rules.len()
    }
    /// Index of the input called `name`.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|v| v.name == name)
    }
    /// Index of the output called `name`.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|v| v.name == name)
    }
    /// Universe `(min, max)` of input `idx` (`None` if out of range).
    pub fn input_range(&self, idx: usize) -> Option<(f64, f64)> {
        self.inputs.get(idx).map(|v| (v.lo, v.hi))
    }
    /// Universe `(min, max)` of output `idx` (`None` if out of range).
    pub fn output_range(&self, idx: usize) -> Option<(f64, f64)> {
        self.outputs.get(idx).map(|v| (v.lo, v.hi))
    }
    /// Term names of input `idx`.
    pub fn input_terms(&self, idx: usize) -> impl Iterator<Item = &str> {
        self.inputs
            .get(idx)
            .into_iter()
            .flat_map(|v| v.term_names.iter().map(String::as_str))
    }
    /// Term names of output `idx`.
    pub fn output_terms(&self, idx: usize) -> impl Iterator<Item = &str> {
        self.outputs
            .get(idx)
            .into_iter()
            .flat_map(|v| v.term_names.iter().map(String::as_str))
    }
    /// The implication operator.
    pub fn implication(&self) -> Implication {
        self.implication
    }
    /// The aggregation operator.
    pub fn aggregation(&self) -> Aggregation {
        self.aggregation
    }
    /// The defuzzifier.
    pub fn defuzzifier(&self) -> Defuzzifier {
        self.defuzzifier
    }
    /// Whether output `idx` is defuzzified by the precomputed max-min centroid (terms inside
    /// the universe, in order, overlapping only their neighbours), rather than by the general
    /// piecewise algorithm. Both are exact; they differ by rounding only.
    pub fn precomputed_centroid(&self, idx: usize) -> bool {
        matches!(self.chains.get(idx), Some(Some(_)))
    }

    /// The same engine, defuzzifying every output by the general piecewise algorithm (for
    /// tests and benchmarks that compare the two).
    pub fn general_algorithm(mut self) -> Engine {
        self.chains.clear();
        self
    }

    /// Firing strengths (weight × antecedent) of every rule in the last
    /// evaluation (all 0 before the first one).
    pub fn firing_strengths(&self) -> &[f64] {
        &self.s.strengths
    }

    /// The "held" memory: the last value produced for each output (the
    /// initial value before the first evaluation or after [`Engine::reset`]).
    /// Outputs with the `hold` policy repeat this value when no rule fires.
    pub fn held_outputs(&self) -> &[f64] {
        &self.held
    }

    /// Restore the held memory (e.g. from an FMU state snapshot). Values are
    /// stored bit-exactly as given.
    pub fn set_held_outputs(&mut self, values: &[f64]) -> Result<(), DimensionError> {
        if values.len() != self.held.len() {
            return Err(DimensionError {
                what: "held outputs",
                expected: self.held.len(),
                got: values.len(),
            });
        }
        self.held.copy_from_slice(values);
        Ok(())
    }

    /// Reset the held memory to the initial values.
    pub fn reset(&mut self) {
        self.held.copy_from_slice(&self.initial);
        self.s.strengths.iter_mut().for_each(|s| *s = 0.0);
    }

    /// Runs a compiled condition on the value stack; its strength ends up in `stack[0]`.
    fn run_stack(ops: &[Op], s: &mut Scratch) {
        let mut sp = 0usize;
        for op in ops {
            match *op {
                Op::Load(i) => {
                    s.stack[sp] = s.mu[i as usize];
                    sp += 1;
                }
                Op::Not => s.stack[sp - 1] = 1.0 - s.stack[sp - 1],
                Op::Min(n) => {
                    let b = sp - n as usize;
                    // Memberships are never NaN: plain comparisons suffice.
                    let mut m = s.stack[b];
                    for &x in &s.stack[b + 1..sp] {
                        if x < m {
                            m = x;
                        }
                    }
                    s.stack[b] = m;
                    sp = b + 1;
                }
                Op::Max(n) => {
                    let b = sp - n as usize;
                    let mut m = s.stack[b];
                    for &x in &s.stack[b + 1..sp] {
                        if x > m {
                            m = x;
                        }
                    }
                    s.stack[b] = m;
                    sp = b + 1;
                }
            }
        }
    }

    /// Evaluate the rule base for crisp `inputs` (in [`Engine::input_names`]
    /// order), writing the crisp outputs to `outputs`.
    ///
    /// * Inputs outside their universe are clamped to it (±∞ included).
    /// * A NaN input carries no information: its membership in every term is
    ///   0 (so `is` gives 0 and `not is` gives 1).
    /// * An output for which no rule fired gets its `no_rule_fired` value and
    ///   its bit is set in the returned [`Evaluation`].
    ///
    /// Never allocates and never panics; fails only if a slice has the wrong
    /// length.
    pub fn evaluate(
        &mut self,
        inputs: &[f64],
        outputs: &mut [f64],
    ) -> Result<Evaluation, DimensionError> {
        if inputs.len() != self.inputs.len() {
            return Err(DimensionError {
                what: "inputs",
                expected: self.inputs.len(),
                got: inputs.len(),
            });
        }
        if outputs.len() != self.outputs.len() {
            return Err(DimensionError {
                what: "outputs",
                expected: self.outputs.len(),
                got: outputs.len(),
            });
        }
        let s = &mut self.s;
        // 1. Fuzzify.
        for (v, &x) in self.inputs.iter().zip(inputs) {
            let mu = &mut s.mu[v.offset..v.offset + v.mfs.len()];
            if x.is_nan() {
                mu.iter_mut().for_each(|m| *m = 0.0);
            } else {
                let x = x.clamp(v.lo, v.hi);
                for (m, f) in mu.iter_mut().zip(&v.mfs) {
                    *m = f.eval(x);
                }
            }
        }
        // 2. Fire the rules.
        let max_agg = self.aggregation == Aggregation::Max;
        if max_agg {
            s.levels.iter_mut().for_each(|l| *l = 0.0);
        } else {
            s.rule_act_len.iter_mut().for_each(|l| *l = 0);
        }
        for (ri, r) in self.rules.iter().enumerate() {
            let ops = &self.ops[r.ops.0 as usize..r.ops.1 as usize];
            if r.and_of_loads {
                // Memberships are never NaN, and min stops falling at 0.
                let mut m = f64::INFINITY;
                for op in ops {
                    if let Op::Load(i) = *op {
                        let x = s.mu[i as usize];
                        if x < m {
                            m = x;
                            if m <= 0.0 {
                                break;
                            }
                        }
                    }
                }
                s.stack[0] = m;
            } else {
                Self::run_stack(ops, s);
            }
            let w = r.weight * s.stack[0];
            s.strengths[ri] = w;
            if w <= 0.0 {
                continue;
            }
            for &(o, t) in &self.cons[r.cons.0 as usize..r.cons.1 as usize] {
                if max_agg {
                    let l = &mut s.levels[t as usize];
                    if w > *l {
                        *l = w;
                    }
                } else {
                    let o = o as usize;
                    let k = (self.act_off[o] + s.rule_act_len[o]) as usize;
                    s.rule_acts[k] = (t, w);
                    s.rule_act_len[o] += 1;
                }
            }
        }
        // 3. Aggregate and defuzzify each output.
        let mut mask = 0u64;
        for (oi, v) in self.outputs.iter().enumerate() {
            let value = if let Some(Some(chain)) = self.chains.get(oi) {
                let levels = &s.levels[v.offset..v.offset + v.mfs.len()];
                chain.centroid(levels).map(|y| y.clamp(v.lo, v.hi))
            } else {
                s.acts.clear();
                if max_agg {
                    for j in 0..v.mfs.len() {
                        let l = s.levels[v.offset + j];
                        if l > 0.0 {
                            s.acts.push(((v.offset + j) as u32, l));
                        }
                    }
                } else {
                    let k0 = self.act_off[oi] as usize;
                    let n = s.rule_act_len[oi] as usize;
                    s.acts.extend_from_slice(&s.rule_acts[k0..k0 + n]);
                }
                defuzzify(s, v, self.implication, self.aggregation, self.defuzzifier)
            };
            let y = match value {
                Some(y) => y,
                None => {
                    mask |= 1u64 << oi;
                    match self.policies[oi] {
                        Policy::Hold => self.held[oi],
                        Policy::Default(d) => d,
                    }
                }
            };
            outputs[oi] = y;
            self.held[oi] = y;
        }
        Ok(Evaluation { mask })
    }
}

impl RuleBase {
    /// All semantic errors of this rule base, in file order (empty if valid).
    pub fn validate(&self) -> Vec<RuleBaseError> {
        validate(self)
    }
}

#[inline]
fn poly_eval(c: &[f64], t: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * t + k)
}

/// ∫₀ʰ Σ c_j t^j dt and ∫₀ʰ t Σ c_j t^j dt.
#[inline]
fn poly_moments(c: &[f64], h: f64) -> (f64, f64) {
    if c.len() == 2 {
        // Linear piece (y0 = c0, y1 = c0 + c1 h), written for accuracy.
        let y0 = c[0];
        let y1 = c[0] + c[1] * h;
        return (0.5 * h * (y0 + y1), h * h * (y0 + 2.0 * y1) / 6.0);
    }
    let mut a = 0.0;
    let mut m = 0.0;
    let mut hp = h; // h^(j+1)
    for (j, &k) in c.iter().enumerate() {
        a += k * hp / (j as f64 + 1.0);
        m += k * hp * h / (j as f64 + 2.0);
        hp *= h;
    }
    (a, m)
}

/// Smallest `t ∈ [0, h]` with `∫₀ᵗ p = r` (p ≥ 0, `0 ≤ r ≤ ∫₀ʰ p`).
fn solve_partial_area(c: &[f64], h: f64, r: f64) -> f64 {
    if r <= 0.0 {
        return 0.0;
    }
    if c.len() == 2 {
        // c0 t + c1 t²/2 = r, numerically stable root.
        let (c0, c1) = (c[0], c[1]);
        let disc = (c0 * c0 + 2.0 * c1 * r).max(0.0);
        let den = c0 + disc.sqrt();
        let t = if den > 0.0 { 2.0 * r / den } else { h };
        return t.clamp(0.0, h);
    }
    // Safeguarded Newton on the monotone cumulative integral.
    let (mut lo, mut hi) = (0.0, h);
    let mut t = 0.5 * h;
    for _ in 0..200 {
        let f = poly_moments(c, t).0 - r;
        if f > 0.0 {
            hi = t;
        } else {
            lo = t;
        }
        let g = poly_eval(c, t);
        let mut next = if g > 0.0 { t - f / g } else { f64::NAN };
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if next == t || hi - lo <= f64::EPSILON * h {
            break;
        }
        t = next;
    }
    t
}

/// Accumulates area and first moment (about the universe minimum) of the
/// aggregate, piece by piece.
struct Acc {
    lo: f64,
    store: bool,
    area: f64,
    moment: f64,
}

impl Acc {
    #[inline(always)]
    fn linear(&mut self, s: &mut Scratch, x0: f64, x1: f64, c0: f64, c1: f64) {
        let h = x1 - x0;
        let y1 = c0 + c1 * h;
        let a = 0.5 * h * (c0 + y1);
        self.area += a;
        self.moment += (x0 - self.lo) * a + h * h * (c0 + 2.0 * y1) * (1.0 / 6.0);
        if self.store {
            let off = s.coef.len() as u32;
            s.coef.push(c0);
            s.coef.push(c1);
            s.pieces.push(Piece { x0, x1, off, n: 2 });
            s.areas.push(a);
        }
    }

    /// Polynomial piece whose coefficients are `s.coef[off..off + n]`.
    #[inline]
    fn poly(&mut self, s: &mut Scratch, x0: f64, x1: f64, off: usize, n: usize) {
        let (a, m) = poly_moments(&s.coef[off..off + n], x1 - x0);
        self.area += a;
        self.moment += (x0 - self.lo) * a + m;
        if self.store {
            s.pieces.push(Piece {
                x0,
                x1,
                off: off as u32,
                n: n as u32,
            });
            s.areas.push(a);
        } else {
            s.coef.truncate(off);
        }
    }
}

/// Build the exact piecewise aggregate of the active implied terms in
/// `s.acts` and defuzzify it. `None` when its area is zero.
fn defuzzify(
    s: &mut Scratch,
    v: &Var,
    imp: Implication,
    agg: Aggregation,
    dfz: Defuzzifier,
) -> Option<f64> {
    if s.acts.is_empty() {
        return None;
    }
    let out_off = v.offset;
    // Breakpoints.
    s.bps.clear();
    for &(t, w) in &s.acts {
        let mf = &v.mfs[t as usize - out_off];
        let [a, b, c, d] = mf.p;
        if imp == Implication::Min && w < 1.0 {
            // Kinks of min(w, μ): the support ends and the clip points
            // (b and c lie inside the plateau at height w).
            s.bps
                .extend_from_slice(&[a, a + w * (b - a), d - w * (d - c), d]);
        } else {
            s.bps.extend_from_slice(&mf.p);
        }
    }
    // Only the part of the aggregate inside the universe counts: breakpoints past an end move
    // onto it, which makes that end a breakpoint exactly when a support reaches past it.
    for b in s.bps.iter_mut() {
        *b = b.clamp(v.lo, v.hi);
    }
    s.bps.sort_unstable_by(f64::total_cmp);
    // In-place dedup (Vec::dedup does not allocate).
    s.bps.dedup();

    // Pieces (stored only when the defuzzifier needs them).
    s.pieces.clear();
    s.coef.clear();
    s.areas.clear();
    let mut acc = Acc {
        lo: v.lo,
        store: dfz != Defuzzifier::Centroid,
        area: 0.0,
        moment: 0.0,
    };
    for k in 0..s.bps.len().saturating_sub(1) {
        let (x0, x1) = (s.bps[k], s.bps[k + 1]);
        let h = x1 - x0;
        if h <= 0.0 {
            continue;
        }
        s.lines.clear();
        for &(t, w) in &s.acts {
            let (m0, m1) = v.mfs[t as usize - out_off].segment(x0, x1);
            if m0 == 0.0 && m1 == 0.0 {
                continue;
            }
            let (y0, y1) = match imp {
                Implication::Min => (m0.min(w), m1.min(w)),
                Implication::Product => (m0 * w, m1 * w),
            };
            s.lines.push((y0, (y1 - y0) / h));
        }
        if s.lines.is_empty() {
            continue;
        }
        match agg {
            Aggregation::Max => {
                // Upper envelope of the lines on [0, h] (convex, so each
                // line appears at most once, with increasing slopes).
                let pick = |lines: &[(f64, f64)], t: f64| {
                    let mut best = 0;
                    for (i, &(c0, c1)) in lines.iter().enumerate() {
                        let (b0, b1) = lines[best];
                        let (yi, yb) = (c0 + c1 * t, b0 + b1 * t);
                        if yi > yb || (yi == yb && c1 > b1) {
                            best = i;
                        }
                    }
                    best
                };
                let mut cur = pick(&s.lines, 0.0);
                let mut t = 0.0;
                loop {
                    let (c0, c1) = s.lines[cur];
                    let yc = c0 + c1 * t;
                    let mut next: Option<(f64, usize)> = None;
                    for (j, &(d0, d1)) in s.lines.iter().enumerate() {
                        if d1 <= c1 {
                            continue;
                        }
                        let gap = (yc - (d0 + d1 * t)).max(0.0);
                        let tj = t + gap / (d1 - c1);
                        let better = match next {
                            None => true,
                            Some((tb, jb)) => tj < tb || (tj == tb && d1 > s.lines[jb].1),
                        };
                        if tj < h && better {
                            next = Some((tj, j));
                        }
                    }
                    let t_end = next.map_or(h, |n| n.0);
                    if t_end > t {
                        let px0 = x0 + t;
                        let px1 = if next.is_some() { x0 + t_end } else { x1 };
                        if px1 > px0 {
                            acc.linear(s, px0, px1, yc, c1);
                        }
                    }
                    match next {
                        Some((tn, j)) => {
                            t = tn.max(t);
                            cur = j;
                        }
                        None => break,
                    }
                }
            }
            Aggregation::BoundedSum => {
                let (mut c0, mut c1) = (0.0, 0.0);
                for &(a, b) in &s.lines {
                    c0 += a;
                    c1 += b;
                }
                let y1 = c0 + c1 * h;
                let mut push = |xa: f64, xb: f64, k0: f64, k1: f64, s: &mut Scratch| {
                    if xb > xa {
                        acc.linear(s, xa, xb, k0, k1);
                    }
                };
                if c0 <= 1.0 && y1 <= 1.0 {
                    push(x0, x1, c0, c1, s);
                } else if c0 >= 1.0 && y1 >= 1.0 {
                    push(x0, x1, 1.0, 0.0, s);
                } else {
                    let tc = ((1.0 - c0) / c1).clamp(0.0, h);
                    let xc = x0 + tc;
                    if c0 < 1.0 {
                        push(x0, xc, c0, c1, s);
                        push(xc, x1, 1.0, 0.0, s);
                    } else {
                        push(x0, xc, 1.0, 0.0, s);
                        push(xc, x1, 1.0, c1, s);
                    }
                }
            }
            Aggregation::ProbabilisticSum => {
                // 1 - Π (1 - line_i): expand the product exactly.
                let off = s.coef.len();
                s.coef.push(1.0);
                for &(a, b) in &s.lines {
                    let (p, q) = (1.0 - a, -b);
                    let n = s.coef.len() - off;
                    s.coef.push(0.0);
                    for j in (0..=n).rev() {
                        let lower = if j > 0 { s.coef[off + j - 1] } else { 0.0 };
                        let cur = if j < n { s.coef[off + j] } else { 0.0 };
                        s.coef[off + j] = cur * p + lower * q;
                    }
                }
                let n = s.coef.len() - off;
                for j in 0..n {
                    s.coef[off + j] = -s.coef[off + j];
                }
                s.coef[off] += 1.0;
                acc.poly(s, x0, x1, off, n);
            }
        }
    }

    let (area, moment) = (acc.area, acc.moment);
    if area.is_nan() || area <= 0.0 {
        return None;
    }
    let y = match dfz {
        Defuzzifier::Centroid => v.lo + moment / area,
        Defuzzifier::Bisector => {
            let half = 0.5 * area;
            let mut first = v.lo;
            let mut cum = 0.0;
            for (p, &a) in s.pieces.iter().zip(&s.areas) {
                if a > 0.0 && cum + a >= half {
                    let c = &s.coef[p.off as usize..(p.off + p.n) as usize];
                    first = p.x0 + solve_partial_area(c, p.x1 - p.x0, half - cum);
                    break;
                }
                cum += a;
            }
            let mut last = v.hi;
            let mut cum = 0.0;
            for (p, &a) in s.pieces.iter().zip(&s.areas).rev() {
                if a > 0.0 && cum + a >= half {
                    let c = &s.coef[p.off as usize..(p.off + p.n) as usize];
                    last = p.x0 + solve_partial_area(c, p.x1 - p.x0, a - (half - cum));
                    break;
                }
                cum += a;
            }
            0.5 * (first + last)
        }
        Defuzzifier::MeanOfMaximum => {
            // The maximum is attained at piece ends: linear pieces trivially;
            // probabilistic-sum pieces are 1 − (log-concave product), whose
            // minimum on an interval lies at an end.
            let mut ymax: f64 = 0.0;
            for p in &s.pieces {
                let c = &s.coef[p.off as usize..(p.off + p.n) as usize];
                ymax = ymax.max(c[0]).max(poly_eval(c, p.x1 - p.x0));
            }
            let thr = ymax * (1.0 - MOM_TOLERANCE);
            let (mut len, mut lsum) = (0.0, 0.0);
            let (mut npts, mut psum) = (0usize, 0.0);
            let mut last_pt = f64::NAN;
            for p in &s.pieces {
                let c = &s.coef[p.off as usize..(p.off + p.n) as usize];
                let h = p.x1 - p.x0;
                let (ya, yb) = (c[0], poly_eval(c, h));
                if ya >= thr && yb >= thr && poly_eval(c, 0.5 * h) >= thr {
                    len += h;
                    lsum += h * (0.5 * (p.x0 + p.x1));
                } else {
                    for (ok, x) in [(ya >= thr, p.x0), (yb >= thr, p.x1)] {
                        if ok && x != last_pt {
                            npts += 1;
                            psum += x;
                            last_pt = x;
                        }
                    }
                }
            }
            if len > 0.0 {
                lsum / len
            } else if npts > 0 {
                psum / npts as f64
            } else {
                v.lo + moment / area
            }
        }
    };
    Some(y.clamp(v.lo, v.hi))
}
