//! The value-reference table, generated from `modelDescription/variables.toml`.

/// FMI base type of a variable (Enumerations are accessed as Integer).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
}

/// FMI causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Input,
    Output,
    Parameter,
    CalculatedParameter,
}

/// FMI variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// A start value from the table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    None,
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// One row of the variable table.
#[derive(Clone, Copy, Debug)]
pub struct VarDef {
    pub vr: u32,
    pub name: &'static str,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub start: Start,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// Out-of-range values are clamped with a warning instead of refused (the pedals).
    pub clamp: bool,
}

include!(concat!(env!("OUT_DIR"), "/variables.rs"));

/// Looks a value reference up (the table is sorted by vr).
pub fn lookup(vr: u32) -> Option<&'static VarDef> {
    if VR_INDEX.is_empty() {
        return VARIABLES
            .binary_search_by_key(&vr, |v| v.vr)
            .ok()
            .map(|i| &VARIABLES[i]);
    }
    let row = *VR_INDEX.get(usize::try_from(vr).ok()?)?;
    VARIABLES.get(usize::from(row))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dense_index_agrees_with_the_sorted_table() {
        assert!(
            VARIABLES.windows(2).all(|w| w[0].vr < w[1].vr),
            "sorted, unique"
        );
        let max = VARIABLES.last().unwrap().vr;
        for vr in (0..=max + 10).chain([u32::MAX, u32::MAX - 1, 65535, 65536]) {
            let by_search = VARIABLES.binary_search_by_key(&vr, |v| v.vr).ok();
            assert_eq!(
                lookup(vr).map(|v| v.vr),
                by_search.map(|i| VARIABLES[i].vr),
                "vr {vr}"
            );
        }
    }
}
