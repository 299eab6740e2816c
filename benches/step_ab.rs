//! One communication step of two builds side by side: `fmi2DoStep(h = 1 ms)` and
//! `fmi2GetReal` of every Real output (inputs of scenarios/drive_cycle.csv set when they change,
//! as `step/1ms` of benches/fmu.rs), through the packed `.so` of each FMU, loaded with `dlopen`
//! and instantiated with the GUID of its own modelDescription.xml.
//!
//! An FMU whose modelDescription says FMI 3.0 is driven through its `fmi3*` functions instead
//! (`fmi3DoStep`, `fmi3GetFloat64`, `fmi3SetFloat64`/`fmi3SetBoolean`), so the same program
//! compares the FMI 3.0 front-end with the FMI 2.0 one (`scripts/bench.sh` does both).
//!
//! `HT_AB_FMUS=new.fmu:old.fmu` names the two FMUs; each runs one instance on its own running
//! drive, and rounds alternate A B A B (each round a timed batch of steps per FMU), so that
//! both see the same machine load. Prints per FMU the median time per step over the rounds and
//! the median of the per-round ratios A/B, also written as JSON to `HT_AB_OUT` when set.
//! `scripts/bench.sh` builds the old commit and runs this.

#[path = "../tests/common/mod.rs"]
mod common;

use common::{percent_encode_path, record_logger, Api, CallbackFunctions, Vr, CO_SIMULATION, OK};
use fmu_fmi3::abi::{
    fmi3DoStepFn, fmi3EnterInitializationModeFn, fmi3ExitInitializationModeFn, fmi3False,
    fmi3FreeInstanceFn, fmi3GetFloat64Fn, fmi3InstantiateCoSimulationFn, fmi3SetBooleanFn,
    fmi3SetFloat64Fn, fmi3True,
};
use std::ffi::{c_int, CString};
use std::path::{Path, PathBuf};
use std::time::Instant;

const DRIVE_MS: usize = 100_000;
const ROUNDS: usize = 20;
const STEPS_PER_ROUND: usize = 50_000;

/// One unpacked FMU: its library, GUID, Real outputs and input value references by name.
struct Unpacked {
    api: Library,
    guid: String,
    resources: String,
    outputs: Vec<Vr>,
    inputs: Vec<(String, Vr, bool)>,
}

fn unpack(fmu: &Path, dir: &Path) -> Unpacked {
    let _ = std::fs::remove_dir_all(dir);
    let file = std::fs::File::open(fmu).unwrap_or_else(|e| panic!("{}: {e}", fmu.display()));
    zip::ZipArchive::new(file)
        .and_then(|mut z| z.extract(dir))
        .unwrap_or_else(|e| panic!("cannot extract {}: {e}", fmu.display()));
    let xml = std::fs::read_to_string(dir.join("modelDescription.xml")).expect("XML");
    let doc = roxmltree::Document::parse(&xml).expect("well-formed XML");
    let root = doc.root_element();
    let fmi3 = root.attribute("fmiVersion") == Some("3.0");
    let guid = root
        .attribute(if fmi3 { "instantiationToken" } else { "guid" })
        .expect("guid / instantiationToken")
        .to_string();
    let id = root
        .children()
        .find(|n| n.has_tag_name("CoSimulation"))
        .and_then(|n| n.attribute("modelIdentifier"))
        .expect("CoSimulation modelIdentifier");
    let (mut outputs, mut inputs) = (Vec::new(), Vec::new());
    let variables = root
        .children()
        .find(|n| n.has_tag_name("ModelVariables"))
        .expect("ModelVariables");
    for v in variables.children().filter(|n| n.is_element()) {
        let vr: Vr = v
            .attribute("valueReference")
            .expect("vr")
            .parse()
            .expect("vr");
        // FMI 2.0: <ScalarVariable><Real/>; FMI 3.0: <Float64/>, <Boolean/>, ...
        let ty = match v.tag_name().name() {
            "ScalarVariable" => v.first_element_child().map(|c| c.tag_name().name()),
            "Float64" => Some("Real"),
            other => Some(other),
        };
        match v.attribute("causality") {
            Some("output") if ty == Some("Real") => outputs.push(vr),
            Some("input") => inputs.push((
                v.attribute("name").expect("name").to_string(),
                vr,
                ty == Some("Boolean"),
            )),
            _ => {}
        }
    }
    let platform = if fmi3 { "x86_64-linux" } else { "linux64" };
    let library = dir.join(format!("binaries/{platform}/{id}.so"));
    Unpacked {
        api: if fmi3 {
            Library::Fmi3(Fmi3::load(&library))
        } else {
            Library::Fmi2(Box::new(Api::load(&library)))
        },
        guid,
        resources: if fmi3 {
            format!("{}/", dir.join("resources").display())
        } else {
            format!("file://{}", percent_encode_path(&dir.join("resources")))
        },
        outputs,
        inputs,
    }
}

/// A loaded FMU library, by the FMI version its archive declares.
enum Library {
    Fmi2(Box<Api>),
    Fmi3(Fmi3),
}

/// The `fmi3*` functions the step needs.
struct Fmi3 {
    _lib: libloading::Library,
    instantiate: fmi3InstantiateCoSimulationFn,
    enter_initialization_mode: fmi3EnterInitializationModeFn,
    exit_initialization_mode: fmi3ExitInitializationModeFn,
    set_float64: fmi3SetFloat64Fn,
    set_boolean: fmi3SetBooleanFn,
    get_float64: fmi3GetFloat64Fn,
    do_step: fmi3DoStepFn,
    free_instance: fmi3FreeInstanceFn,
}

impl Fmi3 {
    fn load(path: &Path) -> Fmi3 {
        // SAFETY: loading our own cdylib; its initializers are Rust's and harmless.
        let lib = unsafe { libloading::Library::new(path) }
            .unwrap_or_else(|e| panic!("cannot load {}: {e}", path.display()));
        macro_rules! sym {
            ($name:literal) => {
                // SAFETY: export_fmi3! gives each fmi3 function the type of fmu_fmi3::abi.
                *unsafe { lib.get($name.as_bytes()) }.expect($name)
            };
        }
        Fmi3 {
            instantiate: sym!("fmi3InstantiateCoSimulation"),
            enter_initialization_mode: sym!("fmi3EnterInitializationMode"),
            exit_initialization_mode: sym!("fmi3ExitInitializationMode"),
            set_float64: sym!("fmi3SetFloat64"),
            set_boolean: sym!("fmi3SetBoolean"),
            get_float64: sym!("fmi3GetFloat64"),
            do_step: sym!("fmi3DoStep"),
            free_instance: sym!("fmi3FreeInstance"),
            _lib: lib,
        }
    }
}

/// The drive's inputs per millisecond, as the columns of scenarios/drive_cycle.csv.
struct Drive {
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
}

fn drive() -> Drive {
    let path = common::repo_root().join("scenarios/drive_cycle.csv");
    let text = std::fs::read_to_string(&path).expect("drive_cycle.csv");
    let mut lines = text.lines();
    let names: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .skip(1)
        .map(|s| s.trim_matches('"').to_string())
        .collect();
    let table: Vec<(f64, Vec<f64>)> = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let c: Vec<f64> = l.split(',').map(|x| x.parse().expect("number")).collect();
            (c[0], c[1..].to_vec())
        })
        .collect();
    // Staircase: at t the last row with time ≤ t (a repeated time stamp: the later row).
    let mut rows = Vec::with_capacity(DRIVE_MS);
    let mut k = 0;
    for ms in 0..DRIVE_MS {
        let t = ms as f64 * 1e-3 + 1e-9;
        while k + 1 < table.len() && table[k + 1].0 <= t {
            k += 1;
        }
        rows.push(table[k].1.clone());
    }
    Drive { names, rows }
}

/// One instance on the drive.
struct Run<'a> {
    fmu: &'a Unpacked,
    c: common::Component,
    real: (Vec<Vr>, Vec<usize>),
    boolean: (Vec<Vr>, Vec<usize>),
    /// Real inputs, FMI 2.0 Booleans, FMI 3.0 Booleans.
    values: (Vec<f64>, Vec<c_int>, Vec<u8>),
    y: Vec<f64>,
    ms: usize,
    _callbacks: Box<CallbackFunctions>,
}

impl<'a> Run<'a> {
    fn new(fmu: &'a Unpacked, d: &Drive) -> Run<'a> {
        let callbacks = Box::new(CallbackFunctions {
            logger: Some(record_logger),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        });
        let name = CString::new("ab").unwrap();
        let guid = CString::new(fmu.guid.as_str()).unwrap();
        let res = CString::new(fmu.resources.as_str()).unwrap();
        let c = match &fmu.api {
            // SAFETY: valid strings and callbacks (boxed, kept alive by the run) for the call;
            // then a live component.
            Library::Fmi2(api) => unsafe {
                let c = (api.instantiate)(
                    name.as_ptr(),
                    CO_SIMULATION,
                    guid.as_ptr(),
                    res.as_ptr(),
                    &*callbacks,
                    0,
                    0,
                );
                assert!(!c.is_null(), "fmi2Instantiate of {}", fmu.guid);
                assert_eq!((api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
                assert_eq!((api.enter_initialization_mode)(c), OK);
                assert_eq!((api.exit_initialization_mode)(c), OK);
                c
            },
            // SAFETY: valid strings, no callbacks; then a live instance.
            Library::Fmi3(api) => unsafe {
                let c = (api.instantiate)(
                    name.as_ptr(),
                    guid.as_ptr(),
                    res.as_ptr(),
                    fmi3False,
                    fmi3False,
                    fmi3False,
                    fmi3False,
                    std::ptr::null(),
                    0,
                    std::ptr::null_mut(),
                    None,
                    None,
                );
                assert!(!c.is_null(), "fmi3InstantiateCoSimulation of {}", fmu.guid);
                assert_eq!(
                    (api.enter_initialization_mode)(c, fmi3False, 0.0, 0.0, fmi3False, 0.0),
                    OK
                );
                assert_eq!((api.exit_initialization_mode)(c), OK);
                c
            },
        };
        let (mut real, mut boolean) = ((vec![], vec![]), (vec![], vec![]));
        for (name, vr, is_bool) in &fmu.inputs {
            let col = d
                .names
                .iter()
                .position(|n| n == name)
                .expect("input column");
            let side = if *is_bool { &mut boolean } else { &mut real };
            side.0.push(*vr);
            side.1.push(col);
        }
        Run {
            values: (
                vec![0.0; real.0.len()],
                vec![0; boolean.0.len()],
                vec![0; boolean.0.len()],
            ),
            real,
            boolean,
            y: vec![0.0; fmu.outputs.len()],
            fmu,
            c,
            ms: 0,
            _callbacks: callbacks,
        }
    }

    #[inline]
    fn step(&mut self, d: &Drive) {
        let k = self.ms % DRIVE_MS;
        let api = match &self.fmu.api {
            Library::Fmi2(api) => api,
            Library::Fmi3(api) => return self.step3(api, d),
        };
        let (row, changed) = (&d.rows[k], k == 0 || d.rows[k] != d.rows[k - 1]);
        // SAFETY: live component; every array has the length passed with it.
        unsafe {
            if changed {
                for (v, &col) in self.values.0.iter_mut().zip(&self.real.1) {
                    *v = row[col];
                }
                for (v, &col) in self.values.1.iter_mut().zip(&self.boolean.1) {
                    *v = c_int::from(row[col] != 0.0);
                }
                (api.set_boolean)(
                    self.c,
                    self.boolean.0.as_ptr(),
                    self.boolean.0.len(),
                    self.values.1.as_ptr(),
                );
                (api.set_real)(
                    self.c,
                    self.real.0.as_ptr(),
                    self.real.0.len(),
                    self.values.0.as_ptr(),
                );
            }
            let s = (api.do_step)(self.c, self.ms as f64 * 1e-3, 1e-3, 1);
            debug_assert_eq!(s, OK);
            (api.get_real)(
                self.c,
                self.fmu.outputs.as_ptr(),
                self.fmu.outputs.len(),
                self.y.as_mut_ptr(),
            );
        }
        self.ms += 1;
    }
}

impl Run<'_> {
    /// [`Run::step`] through the FMI 3.0 functions: the same calls, FMI 3.0's signatures.
    #[inline]
    fn step3(&mut self, api: &Fmi3, d: &Drive) {
        let k = self.ms % DRIVE_MS;
        let (row, changed) = (&d.rows[k], k == 0 || d.rows[k] != d.rows[k - 1]);
        let (mut event, mut terminate, mut early, mut last) = (0u8, 0u8, 0u8, 0.0f64);
        // SAFETY: live instance; every array has the length passed with it.
        unsafe {
            if changed {
                for (v, &col) in self.values.0.iter_mut().zip(&self.real.1) {
                    *v = row[col];
                }
                for (v, &col) in self.values.2.iter_mut().zip(&self.boolean.1) {
                    *v = u8::from(row[col] != 0.0);
                }
                let (nb, nr) = (self.boolean.0.len(), self.real.0.len());
                (api.set_boolean)(
                    self.c,
                    self.boolean.0.as_ptr(),
                    nb,
                    self.values.2.as_ptr(),
                    nb,
                );
                (api.set_float64)(self.c, self.real.0.as_ptr(), nr, self.values.0.as_ptr(), nr);
            }
            let s = (api.do_step)(
                self.c,
                self.ms as f64 * 1e-3,
                1e-3,
                fmi3True,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            );
            debug_assert_eq!(s, OK);
            let n = self.fmu.outputs.len();
            (api.get_float64)(self.c, self.fmu.outputs.as_ptr(), n, self.y.as_mut_ptr(), n);
        }
        self.ms += 1;
    }
}

impl Drop for Run<'_> {
    fn drop(&mut self) {
        // SAFETY: live component, freed once.
        unsafe {
            match &self.fmu.api {
                Library::Fmi2(api) => (api.free_instance)(self.c),
                Library::Fmi3(api) => (api.free_instance)(self.c),
            }
        }
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() {
    let Some(pair) = std::env::var_os("HT_AB_FMUS") else {
        eprintln!("step_ab: set HT_AB_FMUS=a.fmu:b.fmu (scripts/bench.sh does); nothing to do");
        return;
    };
    let pair = pair.into_string().expect("UTF-8 paths");
    let paths: Vec<PathBuf> = pair.split(':').map(PathBuf::from).collect();
    assert_eq!(paths.len(), 2, "HT_AB_FMUS=a.fmu:b.fmu");
    let root = common::repo_root().join("target/bench/ab");
    let fmus: Vec<Unpacked> = paths
        .iter()
        .enumerate()
        .map(|(i, p)| unpack(p, &root.join(i.to_string())))
        .collect();
    let d = drive();
    let mut runs: Vec<Run> = fmus.iter().map(|f| Run::new(f, &d)).collect();
    // Warm-up: one batch each.
    for r in runs.iter_mut() {
        for _ in 0..STEPS_PER_ROUND {
            r.step(&d);
        }
    }
    // Fewer rounds under callgrind (scripts/bench.sh counts instructions per step with it).
    let rounds = std::env::var("HT_AB_ROUNDS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(ROUNDS);
    let mut ns: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    for _ in 0..rounds {
        for (i, r) in runs.iter_mut().enumerate() {
            let t = Instant::now();
            for _ in 0..STEPS_PER_ROUND {
                r.step(&d);
            }
            ns[i].push(t.elapsed().as_secs_f64() * 1e9 / STEPS_PER_ROUND as f64);
        }
    }
    for r in &runs {
        assert!(r.y.iter().all(|y| y.is_finite()), "outputs finite");
    }
    let ratios: Vec<f64> = ns[0].iter().zip(&ns[1]).map(|(a, b)| a / b).collect();
    let (a, b, ratio) = (median(ns[0].clone()), median(ns[1].clone()), median(ratios));
    let json = format!(
        "{{\"a\": \"{}\", \"b\": \"{}\", \"a_ns\": {a:.1}, \"b_ns\": {b:.1}, \"ratio\": {ratio:.4}, \
         \"rounds\": {rounds}, \"steps_per_round\": {STEPS_PER_ROUND}, \"steps_each\": {}, \
         \"a_outputs\": {}, \"b_outputs\": {}}}",
        paths[0].display(),
        paths[1].display(),
        (rounds + 1) * STEPS_PER_ROUND,
        fmus[0].outputs.len(),
        fmus[1].outputs.len()
    );
    println!("{json}");
    if let Some(out) = std::env::var_os("HT_AB_OUT") {
        std::fs::write(out, format!("{json}\n")).expect("write HT_AB_OUT");
    }
}
