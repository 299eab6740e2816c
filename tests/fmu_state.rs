//! FMU state: Get/Set, Serialize/DeSerialize (into a fresh instance), Reset, Free — the
//! continued run must equal the uninterrupted one bit for bit.

mod common;
use common::*;
use model::DrivingCondition;

const STEPS: usize = 1000; // 0 → 10 s
const SNAP: usize = 500; // snapshot at 5 s (after 500 steps)

/// The uninterrupted reference run 0 → 10 s, plus the outputs at 5 s.
fn reference() -> Vec<Vec<u64>> {
    let fmu = Fmu::initialized("reference", Some(10.0));
    let rows = run(&fmu, reference_profile, 0, STEPS);
    // Sanity: the profile makes the vehicle move and the brake slows it down.
    let w = |k: usize| {
        f64::from_bits(
            rows[k][real_outputs()
                .iter()
                .position(|&v| v == VR_WHEEL_SPEED)
                .unwrap()],
        )
    };
    assert!(
        w(650) > 0.1,
        "the vehicle should move at 6.5 s, wheel_speed = {}",
        w(650)
    );
    assert!(
        w(999) < w(699),
        "braking from 7 s should slow the vehicle: {} vs {}",
        w(999),
        w(699)
    );
    rows
}

/// Right after SetFMUstate of the state taken at step SNAP, `fmu` reads the outputs of that
/// step and replays the rest of the reference run, bit for bit.
#[track_caller]
fn assert_resumes_at_snap(fmu: &Fmu, expected: &[Vec<u64>], from: &str) {
    let at_snap = bits(&fmu.get_reals(&real_outputs()));
    assert_same_run(
        &format!("outputs right after SetFMUstate ({from})"),
        &expected[SNAP - 1..SNAP],
        &[at_snap],
        SNAP - 1,
    );
    let replay = run(fmu, reference_profile, SNAP, STEPS);
    assert_same_run(
        &format!("replay from {from}"),
        &expected[SNAP..],
        &replay,
        SNAP,
    );
}

#[test]
fn get_set_fmu_state_replays_bit_for_bit() {
    let expected = reference();
    let fmu = Fmu::initialized("getset", Some(10.0));
    let first = run(&fmu, reference_profile, 0, SNAP);
    assert_same_run("first half", &expected[..SNAP], &first, 0);

    let mut state: FmuState = std::ptr::null_mut();
    assert_eq!(fmu.get_state(&mut state), OK, "{}", fmu.log.dump());
    assert!(!state.is_null());
    // Go on to the end, then roll back to 5 s and replay.
    let rest = run(&fmu, reference_profile, SNAP, STEPS);
    assert_same_run("second half (first pass)", &expected[SNAP..], &rest, SNAP);

    assert_eq!(fmu.set_state(state), OK, "{}", fmu.log.dump());
    assert_resumes_at_snap(&fmu, &expected, "GetFMUstate at 5 s");

    // A second replay from the same state gives the same again (the state was not consumed).
    assert_eq!(fmu.set_state(state), OK);
    let replay2 = run(&fmu, reference_profile, SNAP, STEPS);
    assert_same_run("second replay", &expected[SNAP..], &replay2, SNAP);

    assert_eq!(fmu.free_state(&mut state), OK);
    assert!(
        state.is_null(),
        "fmi2FreeFMUstate must set the pointer to NULL"
    );
    // Freeing a NULL state is harmless.
    assert_eq!(fmu.free_state(&mut state), OK);
}

#[test]
fn get_fmu_state_reuses_the_given_state() {
    let expected = reference();
    let fmu = Fmu::initialized("reuse", Some(10.0));
    run(&fmu, reference_profile, 0, 100);
    let mut state: FmuState = std::ptr::null_mut();
    assert_eq!(fmu.get_state(&mut state), OK);
    let first_ptr = state;
    run(&fmu, reference_profile, 100, SNAP);
    // Reuse: the same allocation now holds the 5 s state.
    assert_eq!(fmu.get_state(&mut state), OK, "{}", fmu.log.dump());
    assert_eq!(
        state, first_ptr,
        "fmi2GetFMUstate should reuse the state it is given"
    );
    run(&fmu, reference_profile, SNAP, STEPS);
    assert_eq!(fmu.set_state(state), OK);
    assert_resumes_at_snap(&fmu, &expected, "a reused state");
    assert_eq!(fmu.free_state(&mut state), OK);
    assert!(state.is_null());
}

#[test]
fn serialized_state_continues_in_a_fresh_instance() {
    let expected = reference();
    let bytes = {
        let fmu = Fmu::initialized("source", Some(10.0));
        run(&fmu, reference_profile, 0, SNAP);
        let mut state: FmuState = std::ptr::null_mut();
        assert_eq!(fmu.get_state(&mut state), OK);
        let bytes = fmu.serialize(state);
        assert!(
            bytes.starts_with(b"HTFMUST\0"),
            "serialized state has the documented magic"
        );
        // Serializing twice gives the same bytes.
        assert_eq!(fmu.serialize(state), bytes);
        assert_eq!(fmu.free_state(&mut state), OK);
        bytes
        // the source instance is freed here: nothing of it survives but the bytes
    };

    let fresh = Fmu::new("fresh");
    assert_eq!(fresh.setup(0.0, Some(10.0)), OK);
    assert_eq!(fresh.enter_init(), OK);
    assert_eq!(fresh.exit_init(), OK);
    let mut state: FmuState = std::ptr::null_mut();
    assert_eq!(
        fresh.deserialize(&bytes, &mut state),
        OK,
        "{}",
        fresh.log.dump()
    );
    assert!(!state.is_null());
    assert_eq!(fresh.set_state(state), OK, "{}", fresh.log.dump());
    assert_eq!(
        fresh.real_status(LAST_SUCCESSFUL_TIME),
        (OK, 5.0),
        "the restored instance is at t = 5 s"
    );
    assert_resumes_at_snap(&fresh, &expected, "serialized bytes in a fresh instance");

    // The deserialized state re-serializes to the same bytes.
    assert_eq!(fresh.serialize(state), bytes);
    assert_eq!(fresh.free_state(&mut state), OK);
    assert!(state.is_null());
}

#[test]
fn deserialized_state_without_output_readback_continues_identically() {
    // Same as above but only compares after stepping (separates "outputs are not part of the
    // serialized state" from "the continuation differs").
    let expected = reference();
    let src = Fmu::initialized("source2", Some(10.0));
    run(&src, reference_profile, 0, SNAP);
    let mut state: FmuState = std::ptr::null_mut();
    assert_eq!(src.get_state(&mut state), OK);
    let bytes = src.serialize(state);
    assert_eq!(src.free_state(&mut state), OK);
    drop(src);

    let fresh = Fmu::initialized("fresh2", Some(10.0));
    let mut state: FmuState = std::ptr::null_mut();
    assert_eq!(
        fresh.deserialize(&bytes, &mut state),
        OK,
        "{}",
        fresh.log.dump()
    );
    assert_eq!(fresh.set_state(state), OK, "{}", fresh.log.dump());
    let replay = run(&fresh, reference_profile, SNAP, STEPS);
    assert_same_run(
        "replay after deserialization",
        &expected[SNAP..],
        &replay,
        SNAP,
    );
    assert_eq!(fresh.free_state(&mut state), OK);
}

#[test]
fn reset_then_rerun_gives_the_first_run_again() {
    let expected = reference();
    let fmu = Fmu::initialized("reset", Some(10.0));
    let first = run(&fmu, reference_profile, 0, STEPS);
    assert_same_run("first run", &expected, &first, 0);
    assert_eq!(fmu.terminate(), OK);
    assert_eq!(fmu.reset(), OK, "{}", fmu.log.dump());
    fmu.init(0.0, Some(10.0));
    let second = run(&fmu, reference_profile, 0, STEPS);
    assert_same_run("run after fmi2Reset", &expected, &second, 0);

    // Reset in the middle of a run that used a different parameter: parameters go back to
    // their start values, the model to t = 0.
    assert_eq!(fmu.reset(), OK);
    assert_eq!(fmu.setup(0.0, Some(10.0)), OK);
    assert_eq!(fmu.set_real(VR_VEHICLE_J, 2.0), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(fmu.exit_init(), OK);
    let heavy = run(&fmu, reference_profile, 0, 400);
    assert_ne!(
        heavy[399], expected[399],
        "vehicle.J = 2 should change the run"
    );
    assert_eq!(fmu.reset(), OK, "{}", fmu.log.dump());
    fmu.init(0.0, Some(10.0));
    let third = run(&fmu, reference_profile, 0, STEPS);
    assert_same_run("run after a mid-run fmi2Reset", &expected, &third, 0);
}

#[test]
fn a_state_at_a_summed_time_deserializes() {
    // The importer's sum 0.1 + 0.1 + 0.5 + 0.1 is 0.7999999999999999 s; the model's clock,
    // on its grids, is at 0.8 s: the state must still be accepted (found by fuzzing).
    let fmu = Fmu::initialized("summed", Some(10.0));
    assert_eq!(fmu.set_real(VR_ACCELERATOR, 0.4), OK);
    let mut t = 0.0;
    for h in [0.1, 0.1, 0.5, 0.1] {
        assert_eq!(fmu.do_step(t, h), OK, "{}", fmu.log.dump());
        t += h;
    }
    assert_ne!(t, 0.8);
    let bytes = fmu.state_bytes();
    let other = Fmu::initialized("other", Some(10.0));
    other.restore_bytes(&bytes);
    assert_eq!(other.do_step(t, 0.1), OK, "{}", other.log.dump());
}

#[test]
fn a_state_taken_in_initialization_mode_after_a_getter_deserializes() {
    // A getter in initialization mode builds the model: the state holds it before
    // initialization mode ends (found by fuzzing RoadVehicle).
    let fmu = Fmu::new("init-mode");
    assert_eq!(fmu.setup(0.0, None), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert!(fmu.real(VR_K_SUN) > 0.0);
    let bytes = fmu.state_bytes();
    let other = Fmu::new("other");
    other.restore_bytes(&bytes);
    assert_eq!(other.exit_init(), OK, "{}", other.log.dump());
    assert_eq!(other.do_step(0.0, 0.1), OK, "{}", other.log.dump());
}

// ---------------------------------------------------------------- snapshots in every mode

use common::every_mode_inputs as drive;

/// Steps of [`H`] of the drive through every mode ([`drive`]).
const DRIVE_STEPS: usize = EVERY_MODE_STEPS;
/// Steps compared after each restore.
const REPLAY: usize = 400;

/// The drive's inputs `shift` steps later (a different history to roll back from).
fn shifted(shift: usize) -> impl Fn(usize) -> [f64; 8] {
    move |k| drive((k + shift) % DRIVE_STEPS)
}

/// Runs steps `from..to` with `inputs`, returning every output (all types) after each step,
/// the String parameter's value appended as bytes (the only String variable).
#[track_caller]
fn run_all(
    fmu: &Fmu,
    from: usize,
    to: usize,
    inputs: &impl Fn(usize) -> [f64; 8],
) -> Vec<Vec<u64>> {
    (from..to)
        .map(|k| {
            fmu.set_inputs(&inputs(k));
            let s = fmu.do_step(time_of(k), H);
            assert_eq!(s, OK, "DoStep at step {k}:\n{}", fmu.log.dump());
            row(fmu)
        })
        .collect()
}

/// Every output now ([`Fmu::all_outputs`]) and the String variable's bytes.
#[track_caller]
fn row(fmu: &Fmu) -> Vec<u64> {
    let mut r = fmu.all_outputs();
    let (s, text) = fmu.get_string(VR_RULEBASE);
    assert_eq!(s, OK, "fmi2GetString:\n{}", fmu.log.dump());
    r.extend(text.expect("a string").bytes().map(u64::from));
    r
}

/// The value of output `name` in a row of [`row`] (Booleans and Integers as numbers).
fn value(r: &[u64], name: &str) -> f64 {
    let vr = HYBRID_TRANSMISSION.vr(name);
    let j = output_vrs()
        .iter()
        .position(|&v| v == vr)
        .expect("an output");
    if j < output_groups().0.len() {
        f64::from_bits(r[j])
    } else {
        r[j] as u32 as i32 as f64
    }
}

/// The value of a DrivingCondition (the model's enumeration, as fmi2GetInteger reads it).
fn condition(c: model::DrivingCondition) -> f64 {
    f64::from(i32::from(c))
}

/// A mode to snapshot in: the step after which the state is taken, and what shows that the
/// model is in that mode there (checked on the uninterrupted run).
struct Mode {
    name: &'static str,
    step: usize,
    holds: fn(&[u64]) -> bool,
}

const MODES: &[Mode] = &[
    Mode {
        name: "wheels stuck at idle",
        step: 60,
        holds: |r| {
            value(r, "wheel_stuck") == 1.0
                && value(r, "driving_condition") == condition(DrivingCondition::Idling)
        },
    },
    Mode {
        name: "mid pedal-rate window",
        step: 106,
        holds: |r| value(r, "flc.accelerator_rate") > 0.0 && value(r, "flc.accelerator") > 0.0,
    },
    Mode {
        name: "mid brake",
        step: 410,
        holds: |r| {
            value(r, "driving_condition") == condition(DrivingCondition::Decelerating)
                && value(r, "flc.brake") > 0.0
                && value(r, "wheel_speed") > 0.1
        },
    },
    Mode {
        name: "reverse",
        step: 1000,
        holds: |r| {
            value(r, "reverse_engaged") == 1.0
                && value(r, "driving_condition") == condition(DrivingCondition::Reversing)
                && value(r, "wheel_speed") < -0.1
        },
    },
    Mode {
        name: "clutch locked after an engine failure",
        step: 1700,
        holds: |r| {
            value(r, "engine_clutch_locked") == 1.0
                && value(r, "engine_enabled") == 0.0
                && value(r, "engine_speed") == 0.0
                && value(r, "wheel_speed") > 0.1
        },
    },
    Mode {
        name: "robot mode, brake pedal ignored",
        step: 2000,
        // The brake pedal is pressed: only robot mode holds the command's target.
        holds: |r| value(r, "speed_target") > 2.5 && value(r, "wheel_speed") > 2.5,
    },
];

/// Every output of a row by name, for messages.
fn named(r: &[u64]) -> Vec<(&'static str, f64)> {
    output_vrs()
        .iter()
        .map(|&vr| {
            let name = VARIABLES.iter().find(|v| v.vr == vr).expect("vr").name;
            (name, value(r, name))
        })
        .collect()
}

/// The uninterrupted drive, checked to reach each mode at its step.
fn drive_reference() -> Vec<Vec<u64>> {
    let fmu = Fmu::initialized("drive", None);
    let rows = run_all(&fmu, 0, DRIVE_STEPS, &drive);
    for m in MODES {
        let r = &rows[m.step - 1];
        assert!(
            (m.holds)(r),
            "the drive is not in mode '{}' after step {}: {:?}",
            m.name,
            m.step,
            named(r)
        );
    }
    rows
}

/// After restoring the state taken at `m.step`, `fmu` reads that step's outputs and replays
/// [`REPLAY`] steps of the drive bit for bit, every type.
#[track_caller]
fn assert_resumes(fmu: &Fmu, expected: &[Vec<u64>], m: &Mode, how: &str) {
    let what = format!("{how} in mode '{}'", m.name);
    assert_same_outputs(
        &format!("{what}: outputs right after the restore"),
        &expected[m.step - 1..m.step],
        &[row(fmu)],
        H,
    );
    let to = (m.step + REPLAY).min(DRIVE_STEPS);
    let replay = run_all(fmu, m.step, to, &drive);
    assert_same_outputs(&what, &expected[m.step..to], &replay, H);
}

#[test]
fn get_set_state_in_every_mode_replays_bit_for_bit() {
    let expected = drive_reference();
    for m in MODES {
        let fmu = Fmu::initialized(m.name, None);
        run_all(&fmu, 0, m.step, &drive);
        let mut state: FmuState = std::ptr::null_mut();
        assert_eq!(fmu.get_state(&mut state), OK, "{}", fmu.log.dump());
        // Leave the mode: drive on with other inputs, then roll back.
        run_all(&fmu, m.step, m.step + 300, &shifted(700));
        assert_eq!(fmu.set_state(state), OK, "{}", fmu.log.dump());
        assert_resumes(&fmu, &expected, m, "GetFMUstate/SetFMUstate");
        assert_eq!(fmu.free_state(&mut state), OK);
    }
}

#[test]
fn serialized_state_in_every_mode_continues_in_another_instance() {
    let expected = drive_reference();
    for m in MODES {
        let bytes = {
            let src = Fmu::initialized(m.name, None);
            run_all(&src, 0, m.step, &drive);
            src.state_bytes()
        };
        // An instance with another history: the restore must replace all of it.
        let other = Fmu::initialized("other", None);
        run_all(&other, 0, 500, &shifted(1500));
        other.restore_bytes(&bytes);
        assert_resumes(
            &other,
            &expected,
            m,
            "SerializeFMUstate/DeSerializeFMUstate",
        );
    }
}
