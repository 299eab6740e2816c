//! fmu-pack: builds the FMU library in release mode and packs `target/fmu/HybridTransmission.fmu`.
//!
//! ```text
//! cargo run --release -p fmu-pack [-- --out PATH]
//! ```
//!
//! The archive holds `modelDescription.xml` (the one build.rs generated for this very
//! binary), `binaries/linux64/HybridTransmission.so`, `resources/` (the rule base) and
//! `documentation/index.html`. Before writing, it checks what it packs: the XML parses and
//! names this model, the binary is an ELF shared object exporting every fmi2 function of the
//! Co-Simulation interface, and the binary carries the XML's GUID.

use std::fmt::Write as _;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const MODEL_IDENTIFIER: &str = "HybridTransmission";

/// Every function an FMI 2.0 Co-Simulation FMU must export (one name per line, `#` comments).
const REQUIRED_SYMBOLS: &str = include_str!("fmi2_cs_functions.txt");

/// The names in [`REQUIRED_SYMBOLS`].
fn required_symbols() -> impl Iterator<Item = &'static str> {
    REQUIRED_SYMBOLS
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
}

type Result<T> = std::result::Result<T, String>;

fn main() {
    if let Err(e) = run() {
        eprintln!("fmu-pack: error: {e}");
        std::process::exit(1);
    }
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

fn run() -> Result<()> {
    let root = workspace_root();
    let mut out = root
        .join("target/fmu")
        .join(format!("{MODEL_IDENTIFIER}.fmu"));
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => out = PathBuf::from(args.next().ok_or("--out needs a path")?),
            "-h" | "--help" => {
                println!("usage: cargo run --release -p fmu-pack [-- --out PATH]");
                return Ok(());
            }
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
    }
    let built = build(&root)?;
    let xml = std::fs::read_to_string(built.out_dir.join("modelDescription.xml"))
        .map_err(|e| format!("{}: {e}", built.out_dir.display()))?;
    let so =
        std::fs::read(&built.library).map_err(|e| format!("{}: {e}", built.library.display()))?;
    let guid = check_model_description(&xml)?;
    check_binary(&so, &guid)?;
    let rule_base_path = root.join("resources/rulebase.json");
    let rule_base = std::fs::read_to_string(&rule_base_path)
        .map_err(|e| format!("{}: {e}", rule_base_path.display()))?;
    let parsed = fuzzy::RuleBase::from_json_str(&rule_base)
        .and_then(|rb| fuzzy::Engine::new(&rb).map(|_| rb))
        .map_err(|e| format!("resources/rulebase.json: {e}"))?;
    let doc = documentation(&xml, &parsed, &rule_base)?;

    let files: Vec<(String, Vec<u8>)> = vec![
        ("modelDescription.xml".into(), xml.into_bytes()),
        (format!("binaries/linux64/{MODEL_IDENTIFIER}.so"), so),
        ("resources/rulebase.json".into(), rule_base.into_bytes()),
        ("documentation/index.html".into(), doc.into_bytes()),
    ];
    write_zip(&out, &files)?;
    println!("fmu-pack: wrote {} (GUID {guid})", out.display());
    Ok(())
}

struct Built {
    library: PathBuf,
    out_dir: PathBuf,
}

/// `cargo build --release` of the FMU library; the cdylib and the build script's OUT_DIR are
/// taken from cargo's own JSON messages, so the XML packed is the one this binary embeds.
fn build(root: &Path) -> Result<Built> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    eprintln!("fmu-pack: building the FMU library (release)");
    let mut child = Command::new(cargo)
        .current_dir(root)
        .args([
            "build",
            "--release",
            "-p",
            "hybrid_transmission",
            "--lib",
            "--message-format=json-render-diagnostics",
        ])
        .stdout(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    let stdout = child.stdout.take().ok_or("no cargo stdout")?;
    let (mut library, mut out_dir) = (None, None);
    for line in BufReader::new(stdout).lines() {
        let line = line.map_err(|e| e.to_string())?;
        let Ok(msg) = serde_json::from_str::<serde_json::Value>(&line) else {
            continue;
        };
        let package = msg["package_id"].as_str().unwrap_or("");
        if !package.contains("hybrid_transmission") {
            continue;
        }
        match msg["reason"].as_str() {
            Some("build-script-executed") => {
                out_dir = msg["out_dir"].as_str().map(PathBuf::from);
            }
            Some("compiler-artifact") => {
                if let Some(files) = msg["filenames"].as_array() {
                    for f in files.iter().filter_map(|f| f.as_str()) {
                        if f.ends_with(".so") {
                            library = Some(PathBuf::from(f));
                        }
                    }
                }
            }
            _ => {}
        }
    }
    let status = child.wait().map_err(|e| e.to_string())?;
    if !status.success() {
        return Err(format!("cargo build failed ({status})"));
    }
    Ok(Built {
        library: library.ok_or("cargo reported no .so for hybrid_transmission")?,
        out_dir: out_dir.ok_or("cargo reported no build-script OUT_DIR for hybrid_transmission")?,
    })
}

fn check_model_description(xml: &str) -> Result<String> {
    let doc = roxmltree::Document::parse(xml)
        .map_err(|e| format!("modelDescription.xml does not parse: {e}"))?;
    let root = doc.root_element();
    if root.tag_name().name() != "fmiModelDescription"
        || root.attribute("fmiVersion") != Some("2.0")
    {
        return Err("modelDescription.xml is not an FMI 2.0 model description".into());
    }
    let cs = root
        .children()
        .find(|n| n.has_tag_name("CoSimulation"))
        .ok_or("modelDescription.xml has no <CoSimulation> element")?;
    if cs.attribute("modelIdentifier") != Some(MODEL_IDENTIFIER) {
        return Err(format!("modelIdentifier is not {MODEL_IDENTIFIER}"));
    }
    root.attribute("guid")
        .map(str::to_string)
        .ok_or_else(|| "modelDescription.xml has no guid".into())
}

fn check_binary(so: &[u8], guid: &str) -> Result<()> {
    use object::{Object, ObjectSymbol};
    let file = object::File::parse(so)
        .map_err(|e| format!("the library is not a readable object file: {e}"))?;
    if file.format() != object::BinaryFormat::Elf {
        return Err("the library is not an ELF shared object (linux64)".into());
    }
    let exported: std::collections::HashSet<String> = file
        .dynamic_symbols()
        .filter(|s| s.is_definition() && s.is_global())
        .filter_map(|s| s.name().ok().map(str::to_string))
        .collect();
    let missing: Vec<&str> = required_symbols()
        .filter(|s| !exported.contains(*s))
        .collect();
    if !missing.is_empty() {
        return Err(format!(
            "the library does not export: {}",
            missing.join(", ")
        ));
    }
    if !so.windows(guid.len()).any(|w| w == guid.as_bytes()) {
        return Err(format!(
            "the library does not carry the GUID {guid} of the modelDescription.xml"
        ));
    }
    Ok(())
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// documentation/index.html: what the FMU is, its variables (from the XML), the rule base.
fn documentation(xml: &str, rule_base: &fuzzy::RuleBase, rule_base_text: &str) -> Result<String> {
    let doc = roxmltree::Document::parse(xml).map_err(|e| e.to_string())?;
    let root = doc.root_element();
    let mut h = String::new();
    let _ = writeln!(h, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{MODEL_IDENTIFIER}</title>");
    let _ = writeln!(h, "<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #aaa;padding:2px 6px;text-align:left}}</style></head><body>");
    let _ = writeln!(
        h,
        "<h1>{MODEL_IDENTIFIER}</h1><p>{}</p>",
        esc(root.attribute("description").unwrap_or(""))
    );
    let _ = writeln!(h, "<p>FMI 2.0 Co-Simulation FMU. GUID <code>{}</code>, version {}. The FLC's rule base is <code>resources/rulebase.json</code>; replace it to retune the controller without recompiling.</p>",
        esc(root.attribute("guid").unwrap_or("")), esc(root.attribute("version").unwrap_or("")));
    let _ = writeln!(h, "<h2>Variables</h2><table><tr><th>name</th><th>causality</th><th>variability</th><th>type</th><th>unit</th><th>start</th><th>min</th><th>max</th><th>description</th></tr>");
    for v in root
        .descendants()
        .filter(|n| n.has_tag_name("ScalarVariable"))
    {
        let ty = v.children().find(|n| n.is_element());
        let attr = |k: &str| ty.and_then(|t| t.attribute(k)).unwrap_or("");
        let _ = writeln!(h, "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(v.attribute("name").unwrap_or("")), v.attribute("causality").unwrap_or("local"), v.attribute("variability").unwrap_or("continuous"),
            ty.map(|t| t.tag_name().name()).unwrap_or(""), esc(attr("unit")), esc(attr("start")), esc(attr("min")), esc(attr("max")),
            esc(v.attribute("description").unwrap_or("")));
    }
    let _ = writeln!(h, "</table>");
    let _ = writeln!(
        h,
        "<h2>Rule base</h2><p>{}</p>",
        esc(rule_base.description.as_deref().unwrap_or(""))
    );
    let _ = writeln!(h, "<h3>Variables and terms</h3><table><tr><th>variable</th><th>role</th><th>universe</th><th>terms</th></tr>");
    for (role, vars) in [("input", &rule_base.inputs), ("output", &rule_base.outputs)] {
        for var in vars.iter() {
            let terms: Vec<String> = var.terms.iter().map(|t| esc(&t.name)).collect();
            let _ = writeln!(
                h,
                "<tr><td><code>{}</code></td><td>{role}</td><td>[{}, {}]</td><td>{}</td></tr>",
                esc(&var.name),
                var.range[0],
                var.range[1],
                terms.join(", ")
            );
        }
    }
    let _ = writeln!(
        h,
        "</table><h3>Rules</h3><table><tr><th>#</th><th>rule</th></tr>"
    );
    for (i, rule) in rule_base.rules.iter().enumerate() {
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td><code>{}</code></td></tr>",
            i + 1,
            esc(&rule_text(rule))
        );
    }
    let _ = writeln!(
        h,
        "</table><h3>The file</h3><pre>{}</pre></body></html>",
        esc(rule_base_text)
    );
    Ok(h)
}

fn rule_text(rule: &fuzzy::Rule) -> String {
    let mut s = fuzzy::report::rule_text(rule);
    if rule.weight != 1.0 {
        s += &format!(" (weight {})", rule.weight);
    }
    if let Some(c) = &rule.comment {
        s += &format!("  — {c}");
    }
    s
}

fn write_zip(out: &Path, files: &[(String, Vec<u8>)]) -> Result<()> {
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let tmp = out.with_extension("fmu.part");
    let file = std::fs::File::create(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    for (name, bytes) in files {
        zip.start_file(name.as_str(), options)
            .map_err(|e| format!("{name}: {e}"))?;
        zip.write_all(bytes).map_err(|e| format!("{name}: {e}"))?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    std::fs::rename(&tmp, out).map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(())
}
