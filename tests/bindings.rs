//! The generated bindings against themselves: `get_reals`, GetReal's loop (the Real outputs
//! read from one array through a table of slots), reads what `get_real`, the match, reads,
//! for every Real variable, in any order, and stops where a reference is not a bound Real.
use fmu_core::{Bindings, Causality, Model, VarType};
use hybrid_transmission::HybridTransmission;
use std::path::Path;

#[test]
fn get_reals_reads_what_get_real_reads() {
    let resources = Path::new(env!("CARGO_MANIFEST_DIR")).join("resources");
    let mut m = HybridTransmission::instantiate(&resources).unwrap();
    m.set_start_values();
    m.initialize(0.0, &resources, &mut |_, _| {}).unwrap();
    let vars = HybridTransmission::description().variables;
    let accelerator = vars.iter().find(|v| v.name == "accelerator").unwrap().vr;
    assert!(m.set_real(accelerator, 0.6));
    for k in 0..300 {
        m.do_step(k as f64 * 0.01, 0.01, &mut |_, _| {}).unwrap();
    }
    let reals: Vec<u32> = vars
        .iter()
        .filter(|v| v.ty == VarType::Real && v.causality != Causality::Independent)
        .map(|v| v.vr)
        .collect();
    let outputs = vars
        .iter()
        .filter(|v| v.ty == VarType::Real && v.causality == Causality::Output)
        .count();
    assert!(
        outputs > 20 && reals.len() > outputs,
        "{outputs} outputs of {}",
        reals.len()
    );
    let bits = |x: f64| x.to_bits();
    let mut orders = vec![reals.clone(), reals.iter().rev().copied().collect()];
    // Interleaved: every third from the end, then the rest.
    let first: Vec<u32> = reals.iter().rev().step_by(3).copied().collect();
    let mut mixed = first.clone();
    mixed.extend(reals.iter().filter(|vr| !first.contains(vr)));
    orders.push(mixed);
    for vrs in &orders {
        let mut out = vec![f64::NAN; vrs.len()];
        assert_eq!(m.get_reals(vrs, &mut out), vrs.len());
        for (vr, x) in vrs.iter().zip(&out) {
            assert_eq!(bits(*x), bits(m.get_real(*vr).unwrap()), "vr {vr}");
        }
    }
    let nonzero = reals
        .iter()
        .filter(|&&vr| m.get_real(vr) != Some(0.0))
        .count();
    assert!(
        nonzero > outputs / 2,
        "the drive moved the outputs ({nonzero} nonzero)"
    );
    // Stops at the first reference that is no bound Real: the time, another type, unknown.
    let time = vars
        .iter()
        .find(|v| v.causality == Causality::Independent)
        .unwrap()
        .vr;
    let boolean = vars.iter().find(|v| v.ty == VarType::Boolean).unwrap().vr;
    for stop in [time, boolean, 9999, u32::MAX] {
        let vrs = [reals[3], reals[reals.len() - 1], stop, reals[0]];
        let mut out = [f64::NAN; 4];
        assert_eq!(m.get_reals(&vrs, &mut out), 2, "stops at {stop}");
        assert_eq!(bits(out[0]), bits(m.get_real(reals[3]).unwrap()));
        assert!(
            out[2].is_nan() && out[3].is_nan(),
            "nothing written from {stop} on"
        );
    }
}
