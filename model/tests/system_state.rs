//! A serialized `System` from elsewhere (an FMU state file) is checked like a fresh model:
//! bytes that decode but carry a clock or parameters the model could never have produced are
//! refused, instead of hanging the next step (found by fuzz/deserialize_state).

use model::{Inputs, Parameters, System, MAX_INTERVALS_PER_ADVANCE, MAX_TIME};
use serde_json::Value;

fn driven_system() -> System {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../resources/rulebase.json");
    let rb = fuzzy::RuleBase::from_path(std::path::Path::new(path)).unwrap();
    let mut s = System::new(&Parameters::default(), &rb, 0.0).unwrap();
    let inputs = Inputs {
        ignition: true,
        accelerator: 0.5,
        ..Inputs::default()
    };
    s.advance_to(2.345, &inputs, &mut |_| {}).unwrap();
    s
}

/// Round trip through JSON with one field changed; the error text if refused.
fn with(s: &System, edit: impl FnOnce(&mut Value)) -> Result<System, String> {
    let mut v = serde_json::to_value(s).unwrap();
    edit(&mut v);
    serde_json::from_value::<System>(v).map_err(|e| e.to_string())
}

#[test]
fn an_untouched_state_is_accepted() {
    let s = driven_system();
    let back = with(&s, |_| {}).expect("accepted");
    assert_eq!(back.time(), s.time());
}

#[test]
fn a_clock_that_does_not_belong_to_the_time_is_refused() {
    let s = driven_system();
    for (field, value, why) in [
        ("next_sample", Value::from(0), "controller sample 0"),
        (
            "next_sample",
            Value::from(1_000_000),
            "controller sample 1000000",
        ),
        ("next_grid", Value::from(0), "solver grid point 0"),
        ("next_grid", Value::from(u64::MAX), "solver grid point"),
        ("time", Value::from(1e300), "must be finite, in order"),
        ("time", Value::from(-1.0), "must be finite, in order"),
        ("start_time", Value::from(-1e11), "must be finite, in order"),
    ] {
        let e = with(&s, |v| v[field] = value.clone()).expect_err(field);
        assert!(e.contains(why), "{field} = {value}: {e}");
    }
}

#[test]
fn parameters_that_would_never_end_a_step_are_refused() {
    let s = driven_system();
    let e = with(&s, |v| v["plant"]["params"]["solver_step"] = 0.0.into()).unwrap_err();
    assert!(e.contains("solver.step"), "{e}");
    let e = with(&s, |v| v["controller"]["params"]["period"] = 0.0.into()).unwrap_err();
    assert!(e.contains("controller.period"), "{e}");
}

#[test]
fn steps_beyond_the_limits_are_refused_before_any_work() {
    let mut s = driven_system();
    let t = s.time();
    let inputs = Inputs::default();
    // 1e9 s at solver.step = 1 ms: 1e12 intervals.
    let e = s.advance_to(t + 1e9, &inputs, &mut |_| {}).unwrap_err();
    let limit = format!("at most {MAX_INTERVALS_PER_ADVANCE:e} per step");
    assert!(e.to_string().contains(&limit), "{e}");
    let e = s
        .advance_to(2.0 * MAX_TIME, &inputs, &mut |_| {})
        .unwrap_err();
    assert!(e.to_string().contains("outside"), "{e}");
    assert_eq!(s.time(), t, "nothing advanced");
    let rb = fuzzy::RuleBase::from_path(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../resources/rulebase.json"
    )))
    .unwrap();
    assert!(System::new(&Parameters::default(), &rb, -1e300).is_err());
}
