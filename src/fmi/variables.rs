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
    VARIABLES
        .binary_search_by_key(&vr, |v| v.vr)
        .ok()
        .map(|i| &VARIABLES[i])
}
