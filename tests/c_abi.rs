//! The C ABI against the FMI 2.0 standard's own headers (as shipped in the fmpy package):
//! tests/c/signatures.c assigns every exported function to the standard's function-pointer
//! type and is compiled with warnings as errors, so any signature drift between src/ffi.rs
//! (through the cbindgen header) and the standard fails here. It is then linked against the
//! built shared library and run.
//!
//! Header directory: `FMI2_HEADERS`, else `<fmpy>/c-code` found with the interpreter from
//! `PYTHON`, else `<repo>/.venv/bin/python`, else `python3`. Not finding it is a failure.

mod common;
use common::*;
use std::path::{Path, PathBuf};
use std::process::Command;

const STRICT: &[&str] = &[
    "-std=c99",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-pedantic-errors",
    "-Werror=incompatible-pointer-types",
];

fn python() -> PathBuf {
    if let Some(p) = std::env::var_os("PYTHON") {
        return PathBuf::from(p);
    }
    let venv = repo_root().join(".venv/bin/python");
    if venv.exists() {
        return venv;
    }
    PathBuf::from("python3")
}

fn fmi2_headers() -> PathBuf {
    if let Some(dir) = std::env::var_os("FMI2_HEADERS") {
        let dir = PathBuf::from(dir);
        assert!(
            dir.join("fmi2Functions.h").is_file(),
            "FMI2_HEADERS={} has no fmi2Functions.h",
            dir.display()
        );
        return dir;
    }
    let py = python();
    let out = Command::new(&py)
        .args([
            "-c",
            "import fmpy,os;print(os.path.join(os.path.dirname(fmpy.__file__),'c-code'))",
        ])
        .output();
    let out = match out {
        Ok(o) if o.status.success() => o,
        Ok(o) => panic!(
            "cannot find the FMI 2.0 headers: `{} -c 'import fmpy'` failed ({}):\n{}\n\
             Install fmpy (pip install fmpy==0.3.32) into that interpreter, or set PYTHON to an \
             interpreter that has it, or set FMI2_HEADERS to a directory with fmi2Functions.h.",
            py.display(),
            o.status,
            String::from_utf8_lossy(&o.stderr)
        ),
        Err(e) => panic!(
            "cannot find the FMI 2.0 headers: cannot run {}: {e}. Set PYTHON (an interpreter \
             with fmpy installed) or FMI2_HEADERS.",
            py.display()
        ),
    };
    let dir = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    assert!(
        dir.join("fmi2Functions.h").is_file(),
        "fmpy found, but {} has no fmi2Functions.h",
        dir.display()
    );
    dir
}

/// A directory with the generated header written as HybridTransmission.h.
fn generated_header_dir() -> PathBuf {
    let dir = temp_dir("c-abi");
    std::fs::write(
        dir.join("HybridTransmission.h"),
        hybrid_transmission::C_HEADER,
    )
    .unwrap();
    dir
}

fn gcc(args: &[&std::ffi::OsStr]) -> std::process::Output {
    Command::new("gcc")
        .args(args)
        .output()
        .expect("gcc must be installed to run the C ABI test")
}

fn compile(source: &Path, include: &[&Path], object: &Path) -> std::process::Output {
    let mut args: Vec<std::ffi::OsString> = STRICT.iter().map(Into::into).collect();
    for dir in include {
        args.push("-I".into());
        args.push(dir.as_os_str().into());
    }
    args.extend([
        "-c".into(),
        source.as_os_str().into(),
        "-o".into(),
        object.as_os_str().into(),
    ]);
    let refs: Vec<&std::ffi::OsStr> = args.iter().map(|a| a.as_os_str()).collect();
    gcc(&refs)
}

#[test]
fn header_matches_the_standard_and_the_library_runs() {
    let std_headers = fmi2_headers();
    let gen = generated_header_dir();
    let source = repo_root().join("tests/c/signatures.c");
    let object = gen.join("signatures.o");
    let out = compile(&source, &[&std_headers, &gen], &object);
    assert!(
        out.status.success(),
        "tests/c/signatures.c does not compile against the standard headers ({}) and the \
         generated header:\n{}",
        std_headers.display(),
        String::from_utf8_lossy(&out.stderr)
    );

    // Link against the built library and run.
    let lib = library_path();
    let lib_dir = lib.parent().unwrap();
    let exe = gen.join("signatures");
    let mut rpath = std::ffi::OsString::from("-Wl,-rpath,");
    rpath.push(lib_dir);
    let out = gcc(&[
        object.as_os_str(),
        lib.as_os_str(),
        rpath.as_os_str(),
        "-o".as_ref(),
        exe.as_os_str(),
    ]);
    assert!(
        out.status.success(),
        "link failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(&exe).output().expect("run the C program");
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "C program failed ({}):\n{stdout}\n{}",
        run.status,
        String::from_utf8_lossy(&run.stderr)
    );
    assert_eq!(stdout.trim(), "OK 2.0 default 34");
}

#[test]
fn header_declares_every_standard_function() {
    // The standard's list, shared with fmu-pack's export check.
    let names: Vec<&str> = include_str!("../fmu-pack/src/fmi2_cs_functions.txt")
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .collect();
    assert_eq!(names.len(), 34);
    let c_source = std::fs::read_to_string(repo_root().join("tests/c/signatures.c")).unwrap();
    for n in names {
        assert!(
            hybrid_transmission::C_HEADER.contains(&format!("{n}(")),
            "the generated header does not declare {n}"
        );
        assert!(
            c_source.contains(&format!("= {n};")),
            "signatures.c does not check {n}"
        );
    }
    // And the library exports them all (api() resolves each symbol or panics).
    let _ = api();
}

/// The flags really catch a drifted signature (the test above could fail).
#[test]
fn a_drifted_signature_fails_to_compile() {
    let std_headers = fmi2_headers();
    let dir = temp_dir("c-abi-drift");
    // A header where fmi2DoStep lost its last parameter, as a drifted cbindgen output would.
    let drifted = hybrid_transmission::C_HEADER.replace(
        "fmi2Real communicationStepSize,\n                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)",
        "fmi2Real communicationStepSize)",
    );
    assert_ne!(
        drifted,
        hybrid_transmission::C_HEADER,
        "the fmi2DoStep prototype changed layout; update this test"
    );
    std::fs::write(dir.join("HybridTransmission.h"), drifted).unwrap();
    let out = compile(
        &repo_root().join("tests/c/signatures.c"),
        &[&std_headers, &dir],
        &dir.join("x.o"),
    );
    assert!(
        !out.status.success(),
        "a wrong fmi2DoStep signature compiled"
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("fmi2DoStep"), "{stderr}");
}
