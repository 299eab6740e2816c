//! The Rust side: the `Description` static (the value-reference table the layer checks every
//! call against) and `impl fmu_core::Bindings` for the model type (one match arm per
//! variable, on the field the table names).

use crate::table::{bound, Table, Variable};
use std::fmt::Write as _;

type Result<T> = std::result::Result<T, String>;

fn camel(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
        .unwrap_or_default()
}

fn opt(v: Option<f64>) -> String {
    match v {
        None => "None".into(),
        Some(f) => format!("Some({f:?})"),
    }
}

/// Row of the sorted table for each value reference, if the references are small enough
/// for a dense index (one load per lookup); else empty (binary search).
fn vr_index(sorted: &[&Variable]) -> Vec<u16> {
    const DENSE_VR_LIMIT: u32 = 4096;
    let max_vr = sorted.last().map_or(0, |v| v.vr);
    if max_vr >= DENSE_VR_LIMIT {
        return Vec::new();
    }
    let mut index = vec![u16::MAX; max_vr as usize + 1];
    for (row, v) in sorted.iter().enumerate() {
        index[v.vr as usize] = row as u16;
    }
    index
}

pub fn description(t: &Table, token: &str, tag: u64) -> Result<String> {
    let mut sorted: Vec<&Variable> = t.variable.iter().collect();
    sorted.sort_by_key(|v| v.vr);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "/// The model's variable table, generated from its variables.toml."
    );
    let _ = writeln!(
        s,
        "pub static DESCRIPTION: ::fmu_core::Description = ::fmu_core::Description {{"
    );
    let _ = writeln!(s, "    model_identifier: {:?},", t.model.name);
    let _ = writeln!(s, "    instantiation_token: {token:?},");
    let mut magic = [0u8; 8];
    magic[..t.model.state_magic.len()].copy_from_slice(t.model.state_magic.as_bytes());
    let _ = writeln!(s, "    state_magic: {magic:?},");
    let _ = writeln!(s, "    tag: {tag:#018x},");
    let _ = writeln!(s, "    variables: &[");
    for v in &sorted {
        let _ = writeln!(
            s,
            "        ::fmu_core::VarDef {{ vr: {}, name: {:?}, ty: ::fmu_core::VarType::{}, causality: ::fmu_core::Causality::{}, variability: ::fmu_core::Variability::{}, min: {}, max: {}, clamp: {} }},",
            v.vr,
            v.name,
            v.ty,
            camel(&v.causality),
            camel(&v.variability),
            opt(bound(&v.min)?),
            opt(bound(&v.max)?),
            v.clamp
        );
    }
    let _ = writeln!(s, "    ],");
    let index: Vec<String> = vr_index(&sorted).iter().map(u16::to_string).collect();
    let _ = writeln!(s, "    vr_index: &[{}],", index.join(", "));
    let cats: Vec<String> = t
        .log_category
        .iter()
        .map(|c| format!("{:?}", c.name))
        .collect();
    let _ = writeln!(s, "    log_categories: &[{}],", cats.join(", "));
    let me = match &t.model_exchange {
        None => "None".to_string(),
        Some(_) => format!(
            "Some(::fmu_core::MeShape {{ continuous_states: {}, event_indicators: {} }})",
            t.states().len(),
            t.event_indicators().len()
        ),
    };
    let _ = writeln!(s, "    model_exchange: {me},");
    let _ = writeln!(s, "}};");
    Ok(s)
}

/// A start value as a Rust expression for the field's type.
fn start_expr(v: &Variable) -> Result<String> {
    let row = || format!("variable {} (vr {})", v.name, v.vr);
    match (v.ty.as_str(), &v.start) {
        ("Real", Some(toml::Value::Float(f))) => Ok(format!("{f:?}")),
        ("Real", Some(toml::Value::Integer(i))) => Ok(format!("{i}.0")),
        ("Integer", Some(toml::Value::Integer(i))) => {
            i32::try_from(*i)
                .map_err(|_| format!("{}: start {i} does not fit an Integer", row()))?;
            Ok(i.to_string())
        }
        ("Boolean", Some(toml::Value::Boolean(b))) => Ok(b.to_string()),
        ("String", Some(toml::Value::String(s))) => Ok(format!("{s:?}")),
        (ty, Some(s)) => Err(format!("{}: start {s} does not fit type {ty}", row())),
        (_, None) => Err(format!("{}: no start value", row())),
    }
}

pub fn bindings(t: &Table, model_type: &str) -> Result<String> {
    let mut s = String::new();
    let _ = writeln!(s, "impl ::fmu_core::Bindings for {model_type} {{");
    let _ = writeln!(
        s,
        "    fn description() -> &'static ::fmu_core::Description {{ &DESCRIPTION }}"
    );
    let bound_vars = |types: &[&str]| -> Vec<&Variable> {
        t.variable
            .iter()
            .filter(|v| types.contains(&v.ty.as_str()) && !v.is("independent"))
            .collect()
    };
    let settable = |v: &&&Variable| v.is("input") || v.is("parameter");
    for (types, lower, rust_ty, get, set) in [
        (&["Real"][..], "real", "f64", "{}", "{} = value"),
        (
            &["Integer", "Enumeration"][..],
            "integer",
            "i32",
            "i32::from({})",
            "{} = value",
        ),
        (&["Boolean"][..], "boolean", "bool", "{}", "{} = value"),
        (
            &["String"][..],
            "string",
            "&str",
            "{}.as_str()",
            "{{ {0}.clear(); {0}.push_str(value) }}",
        ),
    ] {
        let vars = bound_vars(types);
        let ret = if lower == "string" {
            "Option<&str>".to_string()
        } else {
            format!("Option<{rust_ty}>")
        };
        // Integer fields are i32 or an enumeration convertible into it: one form for both.
        if vars.is_empty() {
            // No variable of this type: nothing to match on.
            let _ = writeln!(
                s,
                "    fn get_{lower}(&self, _vr: u32) -> {ret} {{\n        None\n    }}"
            );
        } else {
            // Inlined into the layer's Get loop (a call per value was a third of GetReal);
            // `#[inline]` alone left the large match out of line.
            let _ = writeln!(
                s,
                "    #[allow(clippy::useless_conversion)]\n    #[inline(always)]"
            );
            let _ = writeln!(s, "    fn get_{lower}(&self, vr: u32) -> {ret} {{");
            let _ = writeln!(s, "        match vr {{");
            for v in &vars {
                let field = v.field.as_deref().unwrap_or_default();
                let expr = get.replace("{}", &format!("self.{field}"));
                let _ = writeln!(s, "            {} => Some({expr}),", v.vr);
            }
            let _ = writeln!(s, "            _ => None,\n        }}\n    }}");
            if lower == "real" {
                real_outputs_in_one_array(&mut s, &vars);
            }
        }
        let setters: Vec<&&Variable> = vars.iter().filter(settable).collect();
        if setters.is_empty() {
            // No settable variable of this type: nothing to match on.
            let _ = writeln!(
                s,
                "    fn set_{lower}(&mut self, _vr: u32, _value: {rust_ty}) -> bool {{\n        false\n    }}"
            );
            continue;
        }
        let _ = writeln!(
            s,
            "    fn set_{lower}(&mut self, vr: u32, value: {rust_ty}) -> bool {{"
        );
        let _ = writeln!(s, "        match vr {{");
        for v in setters {
            let field = format!("self.{}", v.field.as_deref().unwrap_or_default());
            let stmt = set.replace("{0}", &field).replace("{}", &field);
            let _ = writeln!(s, "            {} => {stmt},", v.vr);
        }
        let _ = writeln!(
            s,
            "            _ => return false,\n        }}\n        true\n    }}"
        );
    }
    let _ = writeln!(s, "    fn set_start_values(&mut self) {{");
    for v in t
        .variable
        .iter()
        .filter(|v| v.is("input") || v.is("parameter"))
    {
        let field = v.field.as_deref().unwrap_or_default();
        let value = start_expr(v)?;
        if v.ty == "String" {
            let _ = writeln!(s, "        self.{field} = String::from({value});");
        } else {
            let _ = writeln!(s, "        self.{field} = {value};");
        }
    }
    let _ = writeln!(s, "    }}");
    let _ = writeln!(s, "}}");
    Ok(s)
}

/// `get_reals` for the Real outputs that are plain fields: they are copied into one array,
/// and a value reference that names one is read from it through a table of slots, with no
/// branch per value (the match of `get_real` is a jump per value, which a GetReal of every
/// output mispredicts). Other value references go through `get_real`. Nothing is written
/// when fewer than two outputs are plain fields (the trait's loop serves).
fn real_outputs_in_one_array(s: &mut String, vars: &[&Variable]) {
    let plain = |f: &str| {
        f.split('.').all(|part| {
            let mut c = part.chars();
            c.next()
                .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
                && c.all(|c| c.is_ascii_alphanumeric() || c == '_')
        })
    };
    let outputs: Vec<(u32, &str)> = vars
        .iter()
        .filter(|v| v.is("output"))
        .filter_map(|v| v.field.as_deref().filter(|f| plain(f)).map(|f| (v.vr, f)))
        .collect();
    if outputs.len() < 2 || outputs.len() >= usize::from(u16::MAX) {
        return;
    }
    let max_vr = outputs.iter().map(|(vr, _)| *vr).max().unwrap_or(0);
    let mut slot = vec![u16::MAX; max_vr as usize + 1];
    for (i, (vr, _)) in outputs.iter().enumerate() {
        slot[*vr as usize] = i as u16;
    }
    let slots: Vec<String> = slot.iter().map(u16::to_string).collect();
    let fields: Vec<String> = outputs.iter().map(|(_, f)| format!("self.{f}")).collect();
    let _ = writeln!(s, "    #[inline(always)]");
    let _ = writeln!(
        s,
        "    fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> usize {{"
    );
    let _ = writeln!(
        s,
        "        const SLOT: [u16; {}] = [{}];",
        slot.len(),
        slots.join(", ")
    );
    let _ = writeln!(s, "        let outputs = [{}];", fields.join(", "));
    let _ = writeln!(
        s,
        "        for (i, (&vr, o)) in vrs.iter().zip(out.iter_mut()).enumerate() {{"
    );
    let _ = writeln!(
        s,
        "            let slot = SLOT.get(vr as usize).map_or(usize::MAX, |&s| usize::from(s));"
    );
    let _ = writeln!(s, "            match outputs.get(slot) {{");
    let _ = writeln!(s, "                Some(&x) => *o = x,");
    let _ = writeln!(
        s,
        "                None => match self.get_real(vr) {{\n                    Some(x) => *o = x,\n                    None => return i,\n                }},"
    );
    let _ = writeln!(s, "            }}\n        }}");
    let _ = writeln!(s, "        vrs.len().min(out.len())\n    }}");
}
