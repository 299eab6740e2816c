//! The FMI 3.0 front-end through its exported C functions: the same model as FMI 2.0 bit for
//! bit, the life cycle and `fmi3DoStep`'s out-flags, `time`, Enumerations as Int64, the
//! refusals (every unsupported function names itself), FMU states bit for bit (and an FMI
//! 2.0 state refused), threads, and the per-call trace of logCalls.

mod fmi3_harness;
use fmi3_harness::*;
use fmu_core::{Causality, VarType};
use fmu_fmi2::abi::{fmi2CallbackFunctions, fmi2Component};
use fmu_fmi3::abi::*;
use hybrid_transmission::{fmi2 as f2, fmi3 as f3, DESCRIPTION};
use std::ffi::CString;
use std::ptr::{null, null_mut};

/// One FMI 2.0 instance in step mode (no logger), for comparisons.
fn fmi2_stepping() -> fmi2Component {
    let name = CString::new("fmi2-ref").unwrap();
    let guid = CString::new(token()).unwrap();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("resources");
    let uri = CString::new(format!("file://{}", dir.display())).unwrap();
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    // SAFETY: valid strings and callbacks for the duration of the call.
    let c =
        unsafe { f2::fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), uri.as_ptr(), &cb, 0, 0) };
    assert!(!c.is_null());
    // SAFETY: the live instance just created.
    unsafe {
        assert_eq!(f2::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(f2::fmi2EnterInitializationMode(c), OK);
        assert_eq!(f2::fmi2ExitInitializationMode(c), OK);
    }
    c
}

fn set_pedals3(f: &Fmu3, k: usize) {
    let (a, b) = pedals(k);
    assert_eq!(
        f.set_f64(&[vr("accelerator"), vr("brake")], &[a, b]),
        OK,
        "{}",
        f.log.dump()
    );
}

/// Steps `from..to` (h = 10 ms) with the pedal profile; the Float64 outputs after each step
/// as bit patterns.
fn run3(f: &Fmu3, from: usize, to: usize) -> Vec<Vec<u64>> {
    let outs = float_outputs();
    (from..to)
        .map(|k| {
            set_pedals3(f, k);
            let (s, fl) = f.step(k as f64 * 0.01, 0.01);
            assert_eq!(s, OK, "{}", f.log.dump());
            assert_eq!(fl.last_successful_time, k as f64 * 0.01 + 0.01);
            let (s, y) = f.get_f64(&outs);
            assert_eq!(s, OK);
            y.iter().map(|x| x.to_bits()).collect()
        })
        .collect()
}

#[test]
fn fmi3_outputs_equal_fmi2_bit_for_bit() {
    let f = Fmu3::stepping(0.0, None);
    assert_eq!(f.set_bool(vr("ignition"), true), OK);
    let c2 = fmi2_stepping();
    let outs = float_outputs();
    let ign = [vr("ignition")];
    // SAFETY: the live FMI 2.0 instance; one-element arrays.
    assert_eq!(
        unsafe { f2::fmi2SetBoolean(c2, ign.as_ptr(), 1, [1].as_ptr()) },
        OK
    );
    let got = run3(&f, 0, 800);
    let mut y2 = vec![0.0; outs.len()];
    for (k, row) in got.iter().enumerate() {
        let (a, b) = pedals(k);
        let pedal_vrs = [vr("accelerator"), vr("brake")];
        // SAFETY: the live FMI 2.0 instance and arrays of the lengths passed.
        unsafe {
            assert_eq!(
                f2::fmi2SetReal(c2, pedal_vrs.as_ptr(), 2, [a, b].as_ptr()),
                OK
            );
            assert_eq!(f2::fmi2DoStep(c2, k as f64 * 0.01, 0.01, 1), OK);
            assert_eq!(
                f2::fmi2GetReal(c2, outs.as_ptr(), outs.len(), y2.as_mut_ptr()),
                OK
            );
        }
        let want: Vec<u64> = y2.iter().map(|x| x.to_bits()).collect();
        assert_eq!(row, &want, "step {k}: FMI 3.0 and FMI 2.0 outputs differ");
    }
    let speed = f.get_f64(&[vr("engine_speed")]).1[0];
    assert!(speed.abs() > 1.0, "the engine never ran ({speed})");
    // SAFETY: the live FMI 2.0 instance, freed once.
    unsafe { f2::fmi2FreeInstance(c2) };
}

#[test]
fn life_cycle_out_flags_and_time() {
    let f = Fmu3::new();
    assert_eq!(f.enter_init(1.5, Some(2.0)), OK);
    assert_eq!(
        f.get_f64(&[0]),
        (OK, vec![1.5]),
        "time in initialization mode"
    );
    assert_eq!(f.exit_init(), OK);
    let (s, fl) = f.step(1.5, 0.25);
    assert_eq!(s, OK, "{}", f.log.dump());
    assert_eq!(
        fl,
        Flags {
            event_handling_needed: 0,
            terminate_simulation: 0,
            early_return: 0,
            last_successful_time: 1.75
        }
    );
    assert_eq!(f.get_f64(&[0]), (OK, vec![1.75]));
    // The time among outputs: the bindings serve the outputs in one loop up to the time, the
    // layer the time and the rest, each value in its place.
    let (speed, torque) = (vr("engine_speed"), vr("wheel_torque"));
    let (s, alone) = f.get_f64(&[speed, torque]);
    assert_eq!(s, OK);
    let (s, mixed) = f.get_f64(&[speed, 0, torque, 0, speed]);
    assert_eq!(s, OK);
    assert_eq!(mixed, vec![alone[0], 1.75, alone[1], 1.75, alone[0]]);
    // An unknown reference after good ones is refused by its own value.
    assert_eq!(f.get_f64(&[speed, 0, 9999]).0, ERROR);
    f.log.expect(ERROR, &["fmi3GetFloat64", "9999"]);
    assert_eq!(f.reset(), OK);
    assert_eq!(f.enter_init(1.5, Some(2.0)), OK);
    assert_eq!(f.exit_init(), OK);
    assert_eq!(f.step(1.5, 0.25).0, OK);
    // A step past the stop time is refused; the time stays where it was.
    let (s, fl) = f.step(1.75, 0.5);
    assert_eq!(s, ERROR);
    assert_eq!(fl.last_successful_time, 1.75);
    f.log.expect(ERROR, &["fmi3DoStep", "stopTime"]);
    assert_eq!(f.reset(), OK);
    assert_eq!(f.enter_init(0.0, None), OK);
    assert_eq!(f.exit_init(), OK);
    assert_eq!(f.step(0.0, 0.1).0, OK);
    assert_eq!(f.terminate(), OK);
    assert_eq!(
        f.get_f64(&[0]),
        (OK, vec![0.1]),
        "getters after fmi3Terminate"
    );
    assert_eq!(f.step(0.1, 0.1).0, ERROR);
    f.log.expect(
        ERROR,
        &["fmi3DoStep is not allowed in state Terminated", "StepMode"],
    );
    // The time is not settable.
    let f = Fmu3::new();
    assert_eq!(f.set_f64(&[0], &[3.0]), ERROR);
    f.log.expect(ERROR, &["fmi3SetFloat64", "cannot set time"]);
}

#[test]
fn enumerations_are_int64_and_integers_int32() {
    let f = Fmu3::stepping(0.0, None);
    let enums = vrs(Causality::Output, VarType::Enumeration);
    let ints = vrs(Causality::Output, VarType::Integer);
    assert!(!enums.is_empty() && !ints.is_empty());
    let mut v64 = vec![-1i64; enums.len()];
    // SAFETY: arrays of the lengths passed.
    let s = unsafe {
        f3::fmi3GetInt64(
            f.c,
            enums.as_ptr(),
            enums.len(),
            v64.as_mut_ptr(),
            v64.len(),
        )
    };
    assert_eq!(s, OK, "{}", f.log.dump());
    let mut v32 = vec![-1i32; ints.len()];
    // SAFETY: arrays of the lengths passed.
    let s =
        unsafe { f3::fmi3GetInt32(f.c, ints.as_ptr(), ints.len(), v32.as_mut_ptr(), v32.len()) };
    assert_eq!(s, OK, "{}", f.log.dump());
    // driving_condition_code is the Integer copy of the Enumeration driving_condition.
    let e = enums
        .iter()
        .position(|&v| v == vr("driving_condition"))
        .unwrap();
    let i = ints
        .iter()
        .position(|&v| v == vr("driving_condition_code"))
        .unwrap();
    assert_eq!(v64[e], i64::from(v32[i]));
    // An Enumeration is not an Int32 in FMI 3.0.
    let mut one = 0i32;
    // SAFETY: one-element arrays.
    let s = unsafe { f3::fmi3GetInt32(f.c, &enums[0], 1, &mut one, 1) };
    assert_eq!(s, ERROR);
    f.log
        .expect(ERROR, &["fmi3GetInt32", "Enumeration", "not Int32"]);
}

#[test]
fn values_must_match_value_references() {
    let f = Fmu3::stepping(0.0, None);
    let vrs = [vr("engine_speed")];
    let mut out = [0.0; 2];
    // SAFETY: arrays at least as long as passed.
    let s = unsafe { f3::fmi3GetFloat64(f.c, vrs.as_ptr(), 1, out.as_mut_ptr(), 2) };
    assert_eq!(s, ERROR);
    f.log.expect(
        ERROR,
        &["fmi3GetFloat64", "nValues = 2", "1 value references"],
    );
}

#[test]
fn absent_types_refuse_every_value_reference() {
    let f = Fmu3::stepping(0.0, None);
    let mut x = 0f32;
    // SAFETY: nvr = 0: nothing is read or written.
    assert_eq!(unsafe { f3::fmi3GetFloat32(f.c, null(), 0, &mut x, 0) }, OK);
    let v = vr("engine_speed");
    // SAFETY: one-element arrays.
    assert_eq!(unsafe { f3::fmi3GetFloat32(f.c, &v, 1, &mut x, 1) }, ERROR);
    f.log.expect(
        ERROR,
        &["fmi3GetFloat32", "engine_speed", "Real, not Float32"],
    );
    assert_eq!(f.reset(), OK);
    let w = [7u64];
    // SAFETY: one-element arrays.
    assert_eq!(
        unsafe { f3::fmi3SetUInt64(f.c, &vr("accelerator"), 1, w.as_ptr(), 1) },
        ERROR
    );
    f.log
        .expect(ERROR, &["fmi3SetUInt64", "accelerator", "not UInt64"]);
}

/// Calls every function the Co-Simulation table gives no state, with a live instance and
/// empty arguments; each must return fmi3Error and log a message naming it.
#[test]
fn every_unsupported_function_is_an_error_naming_itself() {
    let f = Fmu3::stepping(0.0, None);
    let c = f.c;
    let (mut b, mut d, mut n, mut u, mut k) = (0u8, 0f64, 0usize, 0u64, 0i32);
    let (bp, dp, np, up, kp) = (
        &mut b as *mut u8,
        &mut d as *mut f64,
        &mut n as *mut usize,
        &mut u as *mut u64,
        &mut k as *mut i32,
    );
    let vr0: *const u32 = null();
    // SAFETY: a live instance; every array is empty or a single valid element; the FMU
    // reads none of them for an unsupported function.
    let calls: Vec<(&str, fmi3Status)> = unsafe {
        vec![
            ("fmi3EnterEventMode", f3::fmi3EnterEventMode(c)),
            ("fmi3GetClock", f3::fmi3GetClock(c, vr0, 0, bp)),
            ("fmi3SetClock", f3::fmi3SetClock(c, vr0, 0, bp)),
            (
                "fmi3GetNumberOfVariableDependencies",
                f3::fmi3GetNumberOfVariableDependencies(c, 1, np),
            ),
            (
                "fmi3GetVariableDependencies",
                f3::fmi3GetVariableDependencies(c, 1, np, null_mut(), np, kp, 0),
            ),
            (
                "fmi3GetDirectionalDerivative",
                f3::fmi3GetDirectionalDerivative(c, vr0, 0, vr0, 0, dp, 0, dp, 0),
            ),
            (
                "fmi3GetAdjointDerivative",
                f3::fmi3GetAdjointDerivative(c, vr0, 0, vr0, 0, dp, 0, dp, 0),
            ),
            (
                "fmi3EnterConfigurationMode",
                f3::fmi3EnterConfigurationMode(c),
            ),
            (
                "fmi3ExitConfigurationMode",
                f3::fmi3ExitConfigurationMode(c),
            ),
            (
                "fmi3GetIntervalDecimal",
                f3::fmi3GetIntervalDecimal(c, vr0, 0, dp, kp),
            ),
            (
                "fmi3GetIntervalFraction",
                f3::fmi3GetIntervalFraction(c, vr0, 0, up, up, kp),
            ),
            (
                "fmi3GetShiftDecimal",
                f3::fmi3GetShiftDecimal(c, vr0, 0, dp),
            ),
            (
                "fmi3GetShiftFraction",
                f3::fmi3GetShiftFraction(c, vr0, 0, up, up),
            ),
            (
                "fmi3SetIntervalDecimal",
                f3::fmi3SetIntervalDecimal(c, vr0, 0, dp),
            ),
            (
                "fmi3SetIntervalFraction",
                f3::fmi3SetIntervalFraction(c, vr0, 0, up, up),
            ),
            (
                "fmi3SetShiftDecimal",
                f3::fmi3SetShiftDecimal(c, vr0, 0, dp),
            ),
            (
                "fmi3SetShiftFraction",
                f3::fmi3SetShiftFraction(c, vr0, 0, up, up),
            ),
            (
                "fmi3EvaluateDiscreteStates",
                f3::fmi3EvaluateDiscreteStates(c),
            ),
            (
                "fmi3UpdateDiscreteStates",
                f3::fmi3UpdateDiscreteStates(c, bp, bp, bp, bp, bp, dp),
            ),
            (
                "fmi3EnterContinuousTimeMode",
                f3::fmi3EnterContinuousTimeMode(c),
            ),
            (
                "fmi3CompletedIntegratorStep",
                f3::fmi3CompletedIntegratorStep(c, 1, bp, bp),
            ),
            ("fmi3SetTime", f3::fmi3SetTime(c, 0.0)),
            (
                "fmi3SetContinuousStates",
                f3::fmi3SetContinuousStates(c, dp, 0),
            ),
            (
                "fmi3GetContinuousStateDerivatives",
                f3::fmi3GetContinuousStateDerivatives(c, dp, 0),
            ),
            (
                "fmi3GetEventIndicators",
                f3::fmi3GetEventIndicators(c, dp, 0),
            ),
            (
                "fmi3GetContinuousStates",
                f3::fmi3GetContinuousStates(c, dp, 0),
            ),
            (
                "fmi3GetNominalsOfContinuousStates",
                f3::fmi3GetNominalsOfContinuousStates(c, dp, 0),
            ),
            (
                "fmi3GetNumberOfEventIndicators",
                f3::fmi3GetNumberOfEventIndicators(c, np),
            ),
            (
                "fmi3GetNumberOfContinuousStates",
                f3::fmi3GetNumberOfContinuousStates(c, np),
            ),
            ("fmi3EnterStepMode", f3::fmi3EnterStepMode(c)),
            (
                "fmi3GetOutputDerivatives",
                f3::fmi3GetOutputDerivatives(c, vr0, 0, kp, dp, 0),
            ),
            (
                "fmi3ActivateModelPartition",
                f3::fmi3ActivateModelPartition(c, 1, 0.0),
            ),
        ]
    };
    let listed: Vec<&str> = FUNCTIONS
        .iter()
        .copied()
        .filter(|name| {
            let call = calls.iter().find(|(n, _)| n == name);
            call.is_some()
        })
        .collect();
    assert_eq!(
        listed.len(),
        calls.len(),
        "a name above is not a standard function"
    );
    // Model Exchange's functions are not of this interface; the rest are capabilities the
    // FMU lacks.
    let model_exchange = [
        "fmi3EnterContinuousTimeMode",
        "fmi3CompletedIntegratorStep",
        "fmi3SetTime",
        "fmi3SetContinuousStates",
        "fmi3GetContinuousStateDerivatives",
        "fmi3GetEventIndicators",
        "fmi3GetContinuousStates",
        "fmi3GetNominalsOfContinuousStates",
        "fmi3GetNumberOfEventIndicators",
        "fmi3GetNumberOfContinuousStates",
    ];
    for (name, status) in &calls {
        assert_eq!(*status, ERROR, "{name}");
        let text = if model_exchange.contains(name) {
            format!("{name} is not a function of the fmi3-cs interface")
        } else {
            format!("{name} is not supported: ")
        };
        f.log.expect(ERROR, &[&text]);
    }
    // Unsupported calls leave the instance in the error state; reset recovers it.
    assert_eq!(f.step(0.0, 0.1).0, ERROR);
    assert_eq!(f.reset(), OK);
}

#[test]
fn other_interfaces_and_options_are_refused_with_a_message() {
    for (args, text) in [
        (
            Args {
                event_mode_used: true,
                ..Args::default()
            },
            "eventModeUsed = true",
        ),
        (
            Args {
                early_return_allowed: true,
                ..Args::default()
            },
            "earlyReturnAllowed = true",
        ),
        (
            Args {
                token: CString::new("{wrong}").unwrap(),
                ..Args::default()
            },
            "instantiationToken \"{wrong}\"",
        ),
        (
            Args {
                resources: CString::new("relative/").unwrap(),
                ..Args::default()
            },
            "resourcePath \"relative/\" is not an absolute path",
        ),
    ] {
        let (c, log) = instantiate(&args);
        assert!(c.is_null(), "{text}");
        log.expect(ERROR, &["fmi3InstantiateCoSimulation: ", text]);
    }
    let log = Box::<Recorder>::default();
    let env = &*log as *const Recorder as *mut std::ffi::c_void;
    let a = Args::default();
    let wrong = CString::new("{wrong}").unwrap();
    // SAFETY: valid strings, a live recorder as environment.
    let (me, se) = unsafe {
        (
            f3::fmi3InstantiateModelExchange(
                a.name.as_ptr(),
                wrong.as_ptr(),
                a.resources.as_ptr(),
                0,
                1,
                env,
                Some(record),
            ),
            f3::fmi3InstantiateScheduledExecution(
                a.name.as_ptr(),
                a.token.as_ptr(),
                a.resources.as_ptr(),
                0,
                1,
                env,
                Some(record),
                None,
                None,
                None,
            ),
        )
    };
    assert!(me.is_null() && se.is_null());
    log.expect(
        ERROR,
        &[
            "fmi3InstantiateModelExchange: ",
            "instantiationToken \"{wrong}\"",
        ],
    );
    log.expect(
        ERROR,
        &[
            "fmi3InstantiateScheduledExecution",
            "no Scheduled Execution interface",
        ],
    );
}

/// HybridTransmission's Model Exchange through the FMI 3.0 front-end: instantiated,
/// initialized into event mode, the event iteration, continuous-time mode; the vectors have
/// the sizes the FMU reports and finite values (the interface in depth: tests/fmi3_me.rs).
#[test]
fn model_exchange_instantiates_and_reaches_continuous_time_mode() {
    let log = Box::<Recorder>::default();
    let env = &*log as *const Recorder as *mut std::ffi::c_void;
    let a = Args::default();
    // SAFETY: valid strings, a live recorder as environment.
    let c = unsafe {
        f3::fmi3InstantiateModelExchange(
            a.name.as_ptr(),
            a.token.as_ptr(),
            a.resources.as_ptr(),
            0,
            0,
            env,
            Some(record),
        )
    };
    assert!(!c.is_null(), "{}", log.dump());
    let (mut nx, mut nz) = (usize::MAX, usize::MAX);
    let (mut b, mut next) = ([7u8; 5], f64::NAN);
    // SAFETY: a live instance; every array has the length passed.
    unsafe {
        assert_eq!(f3::fmi3GetNumberOfContinuousStates(c, &mut nx), OK);
        assert_eq!(f3::fmi3GetNumberOfEventIndicators(c, &mut nz), OK);
        assert_eq!(f3::fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(f3::fmi3ExitInitializationMode(c), OK, "{}", log.dump());
        let [b0, b1, b2, b3, b4] = &mut b;
        let s = f3::fmi3UpdateDiscreteStates(c, b0, b1, b2, b3, b4, &mut next);
        assert_eq!(s, OK, "{}", log.dump());
        assert_eq!(b[1], fmi3False, "terminateSimulation");
        assert_eq!(f3::fmi3EnterContinuousTimeMode(c), OK, "{}", log.dump());
        let mut x = vec![f64::NAN; nx];
        let mut dx = vec![f64::NAN; nx];
        let mut z = vec![f64::NAN; nz];
        assert_eq!(f3::fmi3GetContinuousStates(c, x.as_mut_ptr(), nx), OK);
        assert_eq!(f3::fmi3SetTime(c, 0.001), OK, "{}", log.dump());
        assert_eq!(f3::fmi3SetContinuousStates(c, x.as_ptr(), nx), OK);
        let s = f3::fmi3GetContinuousStateDerivatives(c, dx.as_mut_ptr(), nx);
        assert_eq!(s, OK, "{}", log.dump());
        assert_eq!(f3::fmi3GetEventIndicators(c, z.as_mut_ptr(), nz), OK);
        assert!(x.iter().chain(&dx).chain(&z).all(|v| v.is_finite()));
        assert_eq!(f3::fmi3Terminate(c), OK);
        f3::fmi3FreeInstance(c);
    }
    assert!(nx > 0, "HybridTransmission declares its continuous states");
}

#[test]
fn fmu_state_round_trip_is_bit_for_bit() {
    let f = Fmu3::stepping(0.0, None);
    assert_eq!(f.set_bool(vr("ignition"), true), OK);
    run3(&f, 0, 300);
    let mut state: fmi3FMUState = null_mut();
    assert_eq!(f.get_state(&mut state), OK);
    let bytes = f.serialize(state);
    let first = run3(&f, 300, 600);
    // In-memory state on the same instance.
    assert_eq!(f.set_state(state), OK);
    assert_eq!(run3(&f, 300, 600), first, "SetFMUState");
    // Serialized state into a fresh instance.
    let g = Fmu3::new();
    let mut restored: fmi3FMUState = null_mut();
    assert_eq!(g.deserialize(&bytes, &mut restored), OK, "{}", g.log.dump());
    assert_eq!(g.set_state(restored), OK);
    assert_eq!(run3(&g, 300, 600), first, "DeserializeFMUState");
    // GetFMUState into an existing state overwrites it.
    assert_eq!(g.get_state(&mut restored), OK);
    assert_eq!(g.serialize(restored).len(), bytes.len());
    assert_eq!(f.free_state(&mut state), OK);
    assert!(state.is_null());
    assert_eq!(g.free_state(&mut restored), OK);
}

#[test]
fn states_of_the_other_interface_are_refused() {
    // FMI 2.0 bytes into FMI 3.0: the frame names the interface.
    let c2 = fmi2_stepping();
    let mut s2: *mut std::ffi::c_void = null_mut();
    let mut n = 0usize;
    // SAFETY: the live FMI 2.0 instance and its state.
    let bytes2 = unsafe {
        assert_eq!(f2::fmi2GetFMUstate(c2, &mut s2), OK);
        assert_eq!(f2::fmi2SerializedFMUstateSize(c2, s2, &mut n), OK);
        let mut b = vec![0u8; n];
        assert_eq!(
            f2::fmi2SerializeFMUstate(c2, s2, b.as_mut_ptr() as *mut _, n),
            OK
        );
        b
    };
    let f = Fmu3::stepping(0.0, None);
    let mut s3: fmi3FMUState = null_mut();
    assert_eq!(f.deserialize(&bytes2, &mut s3), ERROR);
    assert!(s3.is_null());
    f.log.expect(
        ERROR,
        &["fmi3DeserializeFMUState", "\"fmi2-cs\"", "\"fmi3-cs\""],
    );
    // In-memory states and instances of one interface are not the other's.
    assert_eq!(f.set_state(s2), ERROR);
    f.log
        .expect(ERROR, &["fmi3SetFMUState", "not a state of this FMU"]);
    let mut fl = (0u8, 0u8, 0u8, 0.0);
    // SAFETY: a foreign (FMI 2.0) instance is refused by its tag before anything else.
    let s = unsafe { f3::fmi3DoStep(c2, 0.0, 0.1, 1, &mut fl.0, &mut fl.1, &mut fl.2, &mut fl.3) };
    assert_eq!(s, ERROR);
    // SAFETY: likewise the other way round.
    assert_eq!(unsafe { f2::fmi2DoStep(f.c, 0.0, 0.1, 1) }, ERROR);
    // SAFETY: the live FMI 2.0 instance and its state, freed once.
    unsafe {
        assert_eq!(f2::fmi2FreeFMUstate(c2, &mut s2), OK);
        f2::fmi2FreeInstance(c2);
    }
}

#[test]
fn instances_on_threads_are_independent() {
    let reference = {
        let f = Fmu3::stepping(0.0, None);
        assert_eq!(f.set_bool(vr("ignition"), true), OK);
        run3(&f, 0, 400)
    };
    let handles: Vec<_> = (0..4)
        .map(|_| {
            std::thread::spawn(|| {
                let f = Fmu3::stepping(0.0, None);
                assert_eq!(f.set_bool(vr("ignition"), true), OK);
                run3(&f, 0, 400)
            })
        })
        .collect();
    for h in handles {
        assert_eq!(h.join().unwrap(), reference);
    }
}

#[test]
fn log_calls_traces_every_call_with_its_arguments() {
    let f = Fmu3::new();
    let cat = CString::new("logCalls").unwrap();
    let cats = [cat.as_ptr()];
    // SAFETY: one valid category string.
    assert_eq!(
        unsafe { f3::fmi3SetDebugLogging(f.c, 1, 1, cats.as_ptr()) },
        OK
    );
    assert_eq!(f.enter_init(0.0, Some(1.0)), OK);
    assert_eq!(f.exit_init(), OK);
    assert_eq!(f.set_f64(&[vr("accelerator")], &[0.25]), OK);
    assert_eq!(f.step(0.0, 0.5).0, OK);
    let _ = f.get_f64(&[0]);
    for text in [
        "fmi3EnterInitializationMode(toleranceDefined=0, tolerance=0, startTime=0, stopTimeDefined=1, stopTime=1)",
        "fmi3ExitInitializationMode()",
        &format!("fmi3SetFloat64(vr=[{}], values=[0.25])", vr("accelerator")),
        "fmi3DoStep(currentCommunicationPoint=0, communicationStepSize=0.5",
        "fmi3GetFloat64(vr=[0])",
    ] {
        let e = f.log.expect(OK, &[text]);
        assert_eq!(e.category, "logCalls");
    }
    // Off again: nothing more is traced.
    // SAFETY: no categories.
    assert_eq!(unsafe { f3::fmi3SetDebugLogging(f.c, 0, 0, null()) }, OK);
    f.log.clear();
    assert_eq!(f.step(0.5, 0.5).0, OK);
    assert!(f.log.entries().is_empty(), "{}", f.log.dump());
    let _ = DESCRIPTION;
}
