//! Build script: the variable table in `modelDescription/variables.toml` is the one source of
//! truth. From it we generate, into `OUT_DIR`:
//!
//! * `modelDescription.xml`, with a GUID hashed from its own content (date excluded),
//! * `variables.rs`: the value-reference table the FMI layer validates every call against,
//! * `binding.rs`: the match arms that map each value reference to a field of the model adapter,
//!
//! and, with cbindgen, the C header of the exported functions (`HybridTransmission.h`).
//! Any inconsistency in the table (duplicate vr or name, illegal causality/variability/initial
//! combination, missing start value, unknown unit) fails the build with a message naming the row.

use serde::Deserialize;
use sha2::{Digest, Sha256};
use std::collections::{BTreeMap, HashSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Table {
    model: ModelInfo,
    variable: Vec<Variable>,
    enumeration: Vec<Enumeration>,
    unit: Vec<Unit>,
    log_category: Vec<Category>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelInfo {
    name: String,
    description: String,
    version: String,
    author: String,
    license: String,
    start_time: f64,
    stop_time: f64,
    tolerance: f64,
    step_size: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Variable {
    vr: u32,
    name: String,
    #[serde(rename = "type")]
    ty: String,
    declared_type: Option<String>,
    causality: String,
    variability: String,
    start: Option<toml::Value>,
    unit: Option<String>,
    display_unit: Option<String>,
    min: Option<toml::Value>,
    max: Option<toml::Value>,
    #[serde(default)]
    clamp: bool,
    description: String,
    field: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Enumeration {
    name: String,
    description: String,
    items: Vec<Item>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Item {
    name: String,
    value: i32,
    description: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Unit {
    name: String,
    base: BTreeMap<String, i32>,
    #[serde(default)]
    display: Vec<DisplayUnit>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DisplayUnit {
    name: String,
    factor: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Category {
    name: String,
    description: String,
}

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap());
    let out = PathBuf::from(std::env::var("OUT_DIR").unwrap());
    let table_path = manifest.join("modelDescription/variables.toml");
    println!("cargo:rerun-if-changed={}", table_path.display());
    println!("cargo:rerun-if-changed=src/ffi.rs");
    println!("cargo:rerun-if-changed=cbindgen.toml");
    println!("cargo:rerun-if-env-changed=SOURCE_DATE_EPOCH");

    let text = std::fs::read_to_string(&table_path).expect("read modelDescription/variables.toml");
    let table: Table = match toml::from_str(&text) {
        Ok(t) => t,
        Err(e) => fail(&format!("modelDescription/variables.toml: {e}")),
    };
    check(&table);

    let body = model_description_body(&table);
    let guid = guid_of(&body);
    let xml = body
        .replace("@GUID@", &guid)
        .replace("@DATE@", &generation_date());
    write(&out.join("modelDescription.xml"), &xml);
    write(&out.join("variables.rs"), &variables_rs(&table, &guid));
    write(&out.join("binding.rs"), &binding_rs(&table));
    header(&manifest, &out);
}

fn fail(msg: &str) -> ! {
    eprintln!("error: {msg}");
    panic!("{msg}");
}

fn write(path: &Path, text: &str) {
    // Only rewrite on change, so dependants are not rebuilt for nothing.
    if std::fs::read_to_string(path).ok().as_deref() != Some(text) {
        std::fs::write(path, text).unwrap_or_else(|e| fail(&format!("{}: {e}", path.display())));
    }
}

/// The legality rules of FMI 2.0 (section 2.2.7, table of causality × variability and the
/// `initial` defaults) restricted to the combinations this table may use.
fn check(t: &Table) {
    let mut vrs = HashSet::new();
    let mut names = HashSet::new();
    let units: HashSet<&str> = t.unit.iter().map(|u| u.name.as_str()).collect();
    let enums: HashSet<&str> = t.enumeration.iter().map(|e| e.name.as_str()).collect();
    for v in &t.variable {
        let row = format!("variable {} (vr {})", v.name, v.vr);
        if !vrs.insert(v.vr) {
            fail(&format!("{row}: duplicate value reference"));
        }
        if !names.insert(v.name.as_str()) {
            fail(&format!("{row}: duplicate name"));
        }
        if !matches!(
            v.ty.as_str(),
            "Real" | "Integer" | "Boolean" | "Enumeration"
        ) {
            fail(&format!("{row}: unknown type {}", v.ty));
        }
        if (v.ty == "Enumeration") != v.declared_type.is_some() {
            fail(&format!(
                "{row}: declared_type is required for (and only for) Enumeration"
            ));
        }
        if let Some(d) = &v.declared_type {
            if !enums.contains(d.as_str()) {
                fail(&format!("{row}: unknown enumeration {d}"));
            }
        }
        let legal = match v.causality.as_str() {
            "parameter" => matches!(v.variability.as_str(), "fixed" | "tunable"),
            "calculatedParameter" => matches!(v.variability.as_str(), "fixed" | "tunable"),
            "input" | "output" => matches!(v.variability.as_str(), "discrete" | "continuous"),
            _ => false,
        };
        if !legal {
            fail(&format!(
                "{row}: causality {} with variability {} is not allowed",
                v.causality, v.variability
            ));
        }
        if v.ty != "Real" && v.variability == "continuous" {
            fail(&format!("{row}: only Real variables can be continuous"));
        }
        let needs_start = matches!(v.causality.as_str(), "parameter" | "input");
        if needs_start != v.start.is_some() {
            fail(&format!(
                "{row}: parameters and inputs need a start value; other variables must not have one"
            ));
        }
        for (what, u) in [("unit", &v.unit), ("display_unit", &v.display_unit)] {
            if let Some(u) = u {
                let known = if what == "unit" {
                    units.contains(u.as_str())
                } else {
                    t.unit.iter().any(|x| {
                        Some(&x.name) == v.unit.as_ref() && x.display.iter().any(|d| &d.name == u)
                    })
                };
                if !known {
                    fail(&format!("{row}: unknown {what} {u}"));
                }
            }
        }
        if v.clamp && (v.causality != "input" || v.min.is_none() || v.max.is_none()) {
            fail(&format!("{row}: clamp needs an input with min and max"));
        }
        if v.field.is_empty() {
            fail(&format!("{row}: empty field"));
        }
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn value_str(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(f) => format!("{f:?}"),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::String(s) => s.clone(),
        other => fail(&format!("unsupported value {other}")),
    }
}

fn model_description_body(t: &Table) -> String {
    let m = &t.model;
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="@GUID@" description="{}" author="{}" version="{}" license="{}" generationTool="hybrid_transmission build.rs" generationDateAndTime="@DATE@" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        esc(&m.name),
        esc(&m.description),
        esc(&m.author),
        esc(&m.version),
        esc(&m.license)
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#,
        esc(&m.name)
    );
    let _ = writeln!(x, "  <UnitDefinitions>");
    for u in &t.unit {
        let _ = writeln!(x, r#"    <Unit name="{}">"#, esc(&u.name));
        let attrs: String = u
            .base
            .iter()
            .map(|(k, e)| format!(r#" {k}="{e}""#))
            .collect();
        let _ = writeln!(x, "      <BaseUnit{attrs}/>");
        for d in &u.display {
            let _ = writeln!(
                x,
                r#"      <DisplayUnit name="{}" factor="{:?}"/>"#,
                esc(&d.name),
                d.factor
            );
        }
        let _ = writeln!(x, "    </Unit>");
    }
    let _ = writeln!(x, "  </UnitDefinitions>");
    let _ = writeln!(x, "  <TypeDefinitions>");
    for e in &t.enumeration {
        let _ = writeln!(
            x,
            r#"    <SimpleType name="{}" description="{}">"#,
            esc(&e.name),
            esc(&e.description)
        );
        let _ = writeln!(x, "      <Enumeration>");
        for i in &e.items {
            let _ = writeln!(
                x,
                r#"        <Item name="{}" value="{}" description="{}"/>"#,
                esc(&i.name),
                i.value,
                esc(&i.description)
            );
        }
        let _ = writeln!(x, "      </Enumeration>");
        let _ = writeln!(x, "    </SimpleType>");
    }
    let _ = writeln!(x, "  </TypeDefinitions>");
    let _ = writeln!(x, "  <LogCategories>");
    for c in &t.log_category {
        let _ = writeln!(
            x,
            r#"    <Category name="{}" description="{}"/>"#,
            esc(&c.name),
            esc(&c.description)
        );
    }
    let _ = writeln!(x, "  </LogCategories>");
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="{:?}" stopTime="{:?}" tolerance="{:?}" stepSize="{:?}"/>"#,
        m.start_time, m.stop_time, m.tolerance, m.step_size
    );
    let _ = writeln!(x, "  <ModelVariables>");
    for (i, v) in t.variable.iter().enumerate() {
        let _ = writeln!(x, "    <!-- index {} -->", i + 1);
        let _ = writeln!(
            x,
            r#"    <ScalarVariable name="{}" valueReference="{}" description="{}" causality="{}" variability="{}">"#,
            esc(&v.name),
            v.vr,
            esc(&v.description),
            v.causality,
            v.variability
        );
        let mut attrs = String::new();
        if let Some(d) = &v.declared_type {
            let _ = write!(attrs, r#" declaredType="{}""#, esc(d));
        }
        if let Some(u) = &v.unit {
            let _ = write!(attrs, r#" unit="{}""#, esc(u));
        }
        if let Some(u) = &v.display_unit {
            let _ = write!(attrs, r#" displayUnit="{}""#, esc(u));
        }
        if let Some(mn) = &v.min {
            let _ = write!(attrs, r#" min="{}""#, value_str(mn));
        }
        if let Some(mx) = &v.max {
            let _ = write!(attrs, r#" max="{}""#, value_str(mx));
        }
        if let Some(s) = &v.start {
            let _ = write!(attrs, r#" start="{}""#, value_str(s));
        }
        let _ = writeln!(x, "      <{}{attrs}/>", v.ty);
        let _ = writeln!(x, "    </ScalarVariable>");
    }
    let _ = writeln!(x, "  </ModelVariables>");
    // Outputs are computed at the end of each step from the state, never from inputs set
    // after it: no direct feedthrough, hence dependencies="".
    let _ = writeln!(x, "  <ModelStructure>");
    let _ = writeln!(x, "    <Outputs>");
    for (i, v) in t.variable.iter().enumerate() {
        if v.causality == "output" {
            let _ = writeln!(x, r#"      <Unknown index="{}" dependencies=""/>"#, i + 1);
        }
    }
    let _ = writeln!(x, "    </Outputs>");
    // Outputs (initial = calculated, the default) and calculated parameters; no dependency
    // list means "depends on all knowns", which is always true at initialization.
    let _ = writeln!(x, "    <InitialUnknowns>");
    for (i, v) in t.variable.iter().enumerate() {
        if v.causality == "output" || v.causality == "calculatedParameter" {
            let _ = writeln!(x, r#"      <Unknown index="{}"/>"#, i + 1);
        }
    }
    let _ = writeln!(x, "    </InitialUnknowns>");
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

/// A GUID in the registry format, hashed from the model description without its date.
fn guid_of(body: &str) -> String {
    let h = Sha256::digest(body.as_bytes());
    let hex: String = h.iter().map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// xs:dateTime in UTC: SOURCE_DATE_EPOCH for reproducible builds, else now.
fn generation_date() -> String {
    let secs = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.parse::<i64>().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_secs() as i64)
                .unwrap_or(0)
        });
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil-from-days (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

fn rust_value(ty: &str, v: &Option<toml::Value>) -> String {
    match (ty, v) {
        (_, None) => "Start::None".into(),
        ("Real", Some(toml::Value::Float(f))) => format!("Start::Real({f:?})"),
        ("Real", Some(toml::Value::Integer(i))) => format!("Start::Real({i}.0)"),
        ("Integer" | "Enumeration", Some(toml::Value::Integer(i))) => {
            format!("Start::Integer({i})")
        }
        ("Boolean", Some(toml::Value::Boolean(b))) => format!("Start::Boolean({b})"),
        (t, Some(v)) => fail(&format!("start {v} does not fit type {t}")),
    }
}

fn rust_bound(v: &Option<toml::Value>) -> String {
    match v {
        None => "None".into(),
        Some(toml::Value::Float(f)) => format!("Some({f:?})"),
        Some(toml::Value::Integer(i)) => format!("Some({i}.0)"),
        Some(toml::Value::String(s)) => match s.parse::<f64>() {
            Ok(f) => format!("Some({f:?})"),
            Err(_) => fail(&format!("bound {s} is not a number")),
        },
        Some(other) => fail(&format!("bound {other} is not a number")),
    }
}

fn camel(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
        .unwrap_or_default()
}

fn variables_rs(t: &Table, guid: &str) -> String {
    let mut sorted: Vec<&Variable> = t.variable.iter().collect();
    sorted.sort_by_key(|v| v.vr);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "// @generated by build.rs from modelDescription/variables.toml"
    );
    let _ = writeln!(
        s,
        "/// The modelDescription's GUID; `fmi2Instantiate` requires exactly this."
    );
    let _ = writeln!(s, "pub const GUID: &str = {guid:?};");
    let _ = writeln!(
        s,
        "/// The model identifier (name of the shared library and of the FMU)."
    );
    let _ = writeln!(s, "pub const MODEL_IDENTIFIER: &str = {:?};", t.model.name);
    let _ = writeln!(s, "/// Log categories declared in the modelDescription.");
    let cats: Vec<String> = t
        .log_category
        .iter()
        .map(|c| format!("{:?}", c.name))
        .collect();
    let _ = writeln!(
        s,
        "pub const LOG_CATEGORIES: &[&str] = &[{}];",
        cats.join(", ")
    );
    // Dense vr → row index, so a getter finds each variable with one load; value references
    // are small here. Sparse tables (some vr above DENSE_VR_LIMIT) get an empty index and
    // `lookup` falls back to binary search.
    const DENSE_VR_LIMIT: u32 = 4096;
    let max_vr = sorted.last().map_or(0, |v| v.vr);
    let index: Vec<String> = if max_vr < DENSE_VR_LIMIT {
        let mut index = vec![u16::MAX; max_vr as usize + 1];
        for (row, v) in sorted.iter().enumerate() {
            index[v.vr as usize] = row as u16;
        }
        index.iter().map(u16::to_string).collect()
    } else {
        Vec::new()
    };
    let _ = writeln!(
        s,
        "/// Row of `VARIABLES` for each value reference (u16::MAX: none); empty if sparse."
    );
    let _ = writeln!(
        s,
        "pub static VR_INDEX: [u16; {}] = [{}];",
        index.len(),
        index.join(", ")
    );
    let _ = writeln!(s, "/// Every variable, sorted by value reference.");
    let _ = writeln!(s, "pub static VARIABLES: &[VarDef] = &[");
    for v in &sorted {
        let ty = if v.ty == "Enumeration" {
            "Integer"
        } else {
            &v.ty
        };
        let _ = writeln!(
            s,
            "    VarDef {{ vr: {}, name: {:?}, ty: VarType::{}, causality: Causality::{}, variability: Variability::{}, start: {}, min: {}, max: {}, clamp: {} }},",
            v.vr,
            v.name,
            ty,
            camel(&v.causality),
            camel(&v.variability),
            rust_value(&v.ty, &v.start),
            rust_bound(&v.min),
            rust_bound(&v.max),
            v.clamp
        );
    }
    let _ = writeln!(s, "];");
    s
}

/// The adapter's accessors: one match arm per variable, on the field the table names.
fn binding_rs(t: &Table) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "// @generated by build.rs from modelDescription/variables.toml"
    );
    for (ty, rust_ty, conv_get, conv_set) in [
        ("Real", "f64", "{}", "{}"),
        ("Integer", "i32", "i32::from({})", "{}"),
        ("Boolean", "bool", "{}", "{}"),
    ] {
        let lower = ty.to_ascii_lowercase();
        let vars: Vec<&Variable> = t
            .variable
            .iter()
            .filter(|v| v.ty == ty || (ty == "Integer" && v.ty == "Enumeration"))
            .collect();
        let _ = writeln!(
            s,
            "/// Reads a {ty} variable; `None` for an unknown value reference."
        );
        // Integer fields are i32 or an enumeration convertible into it: one form for both.
        let _ = writeln!(s, "#[allow(clippy::useless_conversion)]");
        let _ = writeln!(
            s,
            "pub(crate) fn get_{lower}(a: &Adapter, vr: u32) -> Option<{rust_ty}> {{"
        );
        let _ = writeln!(s, "    match vr {{");
        for v in &vars {
            let expr = conv_get.replace("{}", &format!("a.{}", v.field));
            let _ = writeln!(s, "        {} => Some({expr}),", v.vr);
        }
        let _ = writeln!(s, "        _ => None,\n    }}\n}}");
        let _ = writeln!(
            s,
            "/// Writes a settable {ty} variable (input or parameter); false if it is not one."
        );
        let _ = writeln!(
            s,
            "pub(crate) fn set_{lower}(a: &mut Adapter, vr: u32, value: {rust_ty}) -> bool {{"
        );
        let _ = writeln!(s, "    match vr {{");
        for v in &vars {
            if matches!(v.causality.as_str(), "input" | "parameter") {
                let expr = conv_set.replace("{}", "value");
                let _ = writeln!(s, "        {} => a.{} = {expr},", v.vr, v.field);
            }
        }
        let _ = writeln!(s, "        _ => return false,\n    }}\n    true\n}}");
    }
    s
}

fn header(manifest: &Path, out: &Path) {
    let config = match cbindgen::Config::from_file(manifest.join("cbindgen.toml")) {
        Ok(c) => c,
        Err(e) => fail(&format!("cbindgen.toml: {e}")),
    };
    match cbindgen::Builder::new()
        .with_config(config)
        .with_src(manifest.join("src/ffi.rs"))
        .generate()
    {
        Ok(b) => {
            b.write_to_file(out.join("HybridTransmission.h"));
        }
        Err(e) => fail(&format!("cbindgen: {e}")),
    }
}
