//! Cost of the packed FMU through its C ABI, the way an importer calls it: the shared library
//! and the resources are extracted from `target/fmu/HybridTransmission.fmu` (or `HT_FMU`) and
//! loaded with `dlopen` (tests/common/mod.rs does the loading).
//!
//! - `step/1ms`: one communication step of 1 ms on a running drive — DoStep(h = 1 ms) and
//!   GetReal of every Real output, with SetReal/SetBoolean of the inputs when they change (the
//!   pedal profile of scenarios/drive_cycle.csv, repeating every 100 s, changes them at most
//!   every 100 steps) — continued over all criterion iterations (well over 10^6 steps).
//!   `step/1ms_set_every_step` also sets the four Real inputs at every step, as masters
//!   without change detection do.
//! - `scenario_100s/native_1ms`: instantiate, initialize, 100 s of that drive at 1 ms, free.
//! - `scaling/*`: the same 100 s drive with one setting changed (communication step, internal
//!   step, controller period — at least 3.125 ms, since the 0.2 s pedal-rate window may span
//!   at most 64 periods), and 1, 2, 8, 64 instances stepped in turn in one thread.
//!
//! `scripts/bench.sh` runs this with the other benchmarks and prints the table of
//! docs/PERFORMANCE.md.

#[path = "../tests/common/mod.rs"]
mod common;

use common::*;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::ffi::c_int;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

const VR_CONTROLLER_PERIOD: Vr = 232;
const VR_SOLVER_STEP: Vr = 237;
const DRIVE_MS: u64 = 100_000;

/// Extracts the packed FMU into target/bench/fmu and points the loader at its library.
fn unpack() -> PathBuf {
    let fmu = std::env::var_os("HT_FMU")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo_root().join("target/fmu/HybridTransmission.fmu"));
    let file = std::fs::File::open(&fmu).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (run scripts/pack.sh first, or set HT_FMU)",
            fmu.display()
        )
    });
    let dir = repo_root().join("target/bench/fmu");
    let _ = std::fs::remove_dir_all(&dir);
    zip::ZipArchive::new(file)
        .and_then(|mut z| z.extract(&dir))
        .unwrap_or_else(|e| panic!("cannot extract {}: {e}", fmu.display()));
    let lib = dir.join("binaries/linux64/HybridTransmission.so");
    assert!(lib.is_file(), "{} has no linux64 binary", fmu.display());
    std::env::set_var("HT_FMU_LIB", &lib);
    dir.join("resources")
}

/// The drive's inputs as the two SetReal/SetBoolean arrays, one entry per millisecond.
struct Drive {
    real_vrs: Vec<Vr>,
    bool_vrs: Vec<Vr>,
    reals: Vec<[f64; 4]>,
    booleans: Vec<[c_int; 4]>,
    /// Set the inputs at every step, not only when they change.
    set_always: bool,
}

impl Drive {
    fn load() -> Drive {
        let s = Scenario::load("drive_cycle");
        assert!(s.stop_ms() >= DRIVE_MS, "drive_cycle lasts at least 100 s");
        let pick = |boolean: bool| -> Vec<usize> {
            (0..8).filter(|&i| INPUT_IS_BOOLEAN[i] == boolean).collect()
        };
        let (ri, bi) = (pick(false), pick(true));
        let mut d = Drive {
            real_vrs: ri.iter().map(|&i| INPUT_VRS[i]).collect(),
            bool_vrs: bi.iter().map(|&i| INPUT_VRS[i]).collect(),
            reals: Vec::new(),
            booleans: Vec::new(),
            set_always: false,
        };
        for ms in 0..DRIVE_MS {
            let u = s.inputs_at(ms);
            d.reals.push(std::array::from_fn(|j| u[ri[j]]));
            d.booleans
                .push(std::array::from_fn(|j| c_int::from(u[bi[j]] != 0.0)));
        }
        d
    }
}

/// One instance on the drive, with preallocated output buffer.
struct Run<'a> {
    fmu: Fmu,
    drive: &'a Drive,
    outputs: &'a [Vr],
    y: Vec<f64>,
    ms: u64,
}

impl<'a> Run<'a> {
    fn new(resources: &str, drive: &'a Drive, outputs: &'a [Vr], params: &[(Vr, f64)]) -> Run<'a> {
        let fmu = Fmu::with(&Options {
            name: Some("bench".into()),
            resources: Some(resources.into()),
            logging_on: false,
            ..Options::default()
        });
        for &(vr, x) in params {
            assert_eq!(fmu.set_real(vr, x), OK, "parameter {vr} = {x}");
        }
        fmu.init(0.0, None);
        Run {
            fmu,
            drive,
            outputs,
            y: vec![0.0; outputs.len()],
            ms: 0,
        }
    }

    /// One communication step of `h_ms` milliseconds.
    #[inline]
    fn step(&mut self, h_ms: u64) {
        let k = (self.ms % DRIVE_MS) as usize;
        let d = self.drive;
        let api = self.fmu.api;
        let c = self.fmu.c;
        // SAFETY: live component; every array has the length passed with it.
        unsafe {
            if k == 0 || d.booleans[k] != d.booleans[k - 1] {
                (api.set_boolean)(c, d.bool_vrs.as_ptr(), 4, d.booleans[k].as_ptr());
            }
            if d.set_always || k == 0 || d.reals[k] != d.reals[k - 1] {
                (api.set_real)(c, d.real_vrs.as_ptr(), 4, d.reals[k].as_ptr());
            }
            let s = (api.do_step)(c, self.ms as f64 * 1e-3, h_ms as f64 * 1e-3, 1);
            debug_assert_eq!(s, OK);
            (api.get_real)(
                c,
                self.outputs.as_ptr(),
                self.outputs.len(),
                self.y.as_mut_ptr(),
            );
        }
        self.ms += h_ms;
    }
}

fn resources_of(dir: &std::path::Path) -> String {
    format!("file://{}", percent_encode_path(dir))
}

fn benches(c: &mut Criterion) {
    let resources = resources_of(&unpack());
    let drive = Drive::load();
    let set_always = Drive {
        set_always: true,
        ..Drive::load()
    };
    let outputs = real_outputs();

    // --- one step, continued across iterations
    let mut g = c.benchmark_group("step");
    g.sample_size(100).measurement_time(Duration::from_secs(10));
    g.throughput(Throughput::Elements(1));
    for (id, d) in [("1ms", &drive), ("1ms_set_every_step", &set_always)] {
        let steps = AtomicU64::new(0);
        let mut run = Run::new(&resources, d, &outputs, &[]);
        g.bench_function(id, |b| {
            b.iter_custom(|iters| {
                let t = Instant::now();
                for _ in 0..iters {
                    run.step(1);
                }
                steps.fetch_add(iters, Ordering::Relaxed);
                t.elapsed()
            })
        });
        assert!(run.y.iter().all(|y| y.is_finite()), "outputs finite");
        eprintln!(
            "step/{id}: {} steps in all (simulated {:.0} s)",
            steps.load(Ordering::Relaxed),
            run.ms as f64 * 1e-3
        );
    }
    g.finish();

    // --- whole 100 s scenarios
    let scenario = |h_ms: u64, params: &[(Vr, f64)]| {
        let mut r = Run::new(&resources, &drive, &outputs, params);
        while r.ms < DRIVE_MS {
            r.step(h_ms);
        }
        std::hint::black_box(r.y[0]);
    };
    let mut g = c.benchmark_group("scenario_100s");
    g.sample_size(10).measurement_time(Duration::from_secs(6));
    g.bench_function("native_1ms", |b| b.iter(|| scenario(1, &[])));
    g.finish();

    let mut g = c.benchmark_group("scaling");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for h_ms in [1u64, 10, 100] {
        g.bench_with_input(BenchmarkId::new("comm_step_ms", h_ms), &h_ms, |b, &h| {
            b.iter(|| scenario(h, &[]))
        });
    }
    for step in [0.25e-3, 0.5e-3, 1e-3, 2e-3] {
        let id = BenchmarkId::new("solver_step_ms", step * 1e3);
        g.bench_with_input(id, &step, |b, &s| {
            b.iter(|| scenario(10, &[(VR_SOLVER_STEP, s)]))
        });
    }
    for period in [5e-3, 10e-3, 100e-3] {
        let id = BenchmarkId::new("controller_period_ms", period * 1e3);
        g.bench_with_input(id, &period, |b, &p| {
            b.iter(|| scenario(1, &[(VR_CONTROLLER_PERIOD, p)]))
        });
    }
    // n instances stepped in turn, each on its own running drive: one iteration is one round
    // (each instance one 1 ms step), so time per element = time per instance-step.
    for n in [1usize, 2, 8, 64] {
        let mut runs: Vec<Run> = (0..n)
            .map(|_| Run::new(&resources, &drive, &outputs, &[]))
            .collect();
        g.throughput(Throughput::Elements(n as u64));
        g.bench_function(BenchmarkId::new("instances", n), |b| {
            b.iter(|| {
                for r in runs.iter_mut() {
                    r.step(1);
                }
            })
        });
    }
    g.finish();
}

criterion_group!(fmu, benches);
criterion_main!(fmu);
