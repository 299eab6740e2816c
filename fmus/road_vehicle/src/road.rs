//! The road load of a vehicle at its driven wheel (docs/VEHICLE.md §1). Plain Rust, no FMI.
//!
//! From the wheel's speed ω and angle θ: speed v = r·ω, position s = r·θ along the road. The
//! road profile gives the elevation z(s), linear between its rows, so on each segment the
//! grade g = dz/ds = sin α is constant. The forces opposing forward motion:
//!
//! * grade   F_g = m·g₀·sin α,
//! * rolling F_r = c_r·m·g₀·cos α·tanh(v/v_r) (a smoothed sign: smooth through standstill),
//! * aero    F_a = ½·ρ·C_dA·v·|v|,
//!
//! and the load torque at the wheel τ = r·(F_g + F_r + F_a). The vehicle's inertia m·r² is not
//! here: it belongs to the drivetrain that drives this wheel, so the load is a smooth function
//! of (ω, θ) and a co-simulation that hands it over one step late stays stable.
//!
//! The work is accumulated over the positions the inputs report: gravity exactly
//! (m·g₀·Δz, the potential), rolling and aero with the trapezoidal rule in distance.
#![forbid(unsafe_code)]

use csv_profile::{Column, Key, Profile, Schema, Slope};
use serde::{Deserialize, Serialize};
use std::fmt;

/// The road profile file: distance along the road → elevation.
pub const PROFILE: Schema = Schema {
    keys: &[Key {
        column: Column {
            name: "distance",
            unit: "m",
            min: 0.0,
            max: 1e7,
        },
        max_slope: Some(Slope {
            limit: MAX_GRADE,
            name: "grade",
            unit: "m/m",
        }),
    }],
    value: Column {
        name: "elevation",
        unit: "m",
        min: -1000.0,
        max: 10000.0,
    },
};

/// Steepest grade a profile may have (rise per metre driven): beyond it the model's small
/// set of forces (no wheel slip, no load transfer) no longer describes a vehicle.
pub const MAX_GRADE: f64 = 0.3;

/// The vehicle and the air (FMI names in the field docs).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RoadParams {
    /// `mass` (kg), > 0.
    pub mass: f64,
    /// `wheel_radius` (m), > 0.
    pub wheel_radius: f64,
    /// `rolling_coefficient` c_r, in [0, 1].
    pub rolling_coefficient: f64,
    /// `drag_area` C_d·A (m²), ≥ 0.
    pub drag_area: f64,
    /// `air_density` ρ (kg/m³), ≥ 0.
    pub air_density: f64,
    /// `gravity` g₀ (m/s²), ≥ 0.
    pub gravity: f64,
    /// `rolling_speed` v_r (m/s), > 0: speed band of the rolling force's smoothed sign.
    pub rolling_speed: f64,
}

impl Default for RoadParams {
    fn default() -> Self {
        RoadParams {
            mass: 100.0,
            wheel_radius: 0.3,
            rolling_coefficient: 0.015,
            drag_area: 0.5,
            air_density: 1.2,
            gravity: 9.81,
            rolling_speed: 0.01,
        }
    }
}

/// Why the road cannot be built or cannot go on.
#[derive(Clone, Debug, PartialEq)]
pub enum RoadError {
    InvalidParameter {
        name: &'static str,
        value: f64,
        rule: &'static str,
    },
    /// The profile (read or restored) breaks a rule of [`PROFILE`].
    Profile(String),
    /// The inputs give a load that is not a finite number.
    NotFinite { wheel_speed: f64, wheel_angle: f64 },
}

impl fmt::Display for RoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RoadError::InvalidParameter { name, value, rule } => {
                write!(f, "{name} = {value}: {rule}")
            }
            RoadError::Profile(e) => write!(f, "profile: {e}"),
            RoadError::NotFinite {
                wheel_speed,
                wheel_angle,
            } => write!(
                f,
                "the road load is not finite at wheel_speed = {wheel_speed:?} rad/s, wheel_angle = {wheel_angle:?} rad"
            ),
        }
    }
}

impl std::error::Error for RoadError {}

impl RoadParams {
    pub fn validate(&self) -> Result<(), RoadError> {
        let checks: [(&'static str, f64, bool, &'static str); 7] = [
            ("mass", self.mass, self.mass > 0.0, "must be finite and > 0"),
            (
                "wheel_radius",
                self.wheel_radius,
                self.wheel_radius > 0.0,
                "must be finite and > 0",
            ),
            (
                "rolling_coefficient",
                self.rolling_coefficient,
                (0.0..=1.0).contains(&self.rolling_coefficient),
                "must be in [0, 1]",
            ),
            (
                "drag_area",
                self.drag_area,
                self.drag_area >= 0.0,
                "must be finite and >= 0",
            ),
            (
                "air_density",
                self.air_density,
                self.air_density >= 0.0,
                "must be finite and >= 0",
            ),
            (
                "gravity",
                self.gravity,
                self.gravity >= 0.0,
                "must be finite and >= 0",
            ),
            (
                "rolling_speed",
                self.rolling_speed,
                self.rolling_speed > 0.0,
                "must be finite and > 0",
            ),
        ];
        for (name, value, ok, rule) in checks {
            if !value.is_finite() || !ok {
                return Err(RoadError::InvalidParameter { name, value, rule });
            }
        }
        Ok(())
    }

    /// The vehicle's translational inertia seen at the wheel, m·r² (kg·m²).
    pub fn inertia(&self) -> f64 {
        self.mass * self.wheel_radius * self.wheel_radius
    }
}

/// What the road reads: the driven wheel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RoadInputs {
    /// ω (rad/s).
    pub wheel_speed: f64,
    /// θ (rad).
    pub wheel_angle: f64,
}

/// Everything the road reports (units as in variables.toml).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RoadOutputs {
    pub load_torque: f64,
    pub speed: f64,
    pub position: f64,
    pub grade: f64,
    pub elevation: f64,
    pub grade_power: f64,
    pub rolling_power: f64,
    pub aero_power: f64,
    pub road_power: f64,
    pub grade_work: f64,
    pub rolling_work: f64,
    pub aero_work: f64,
    pub road_work: f64,
}

impl RoadOutputs {
    /// Every output, for checks that treat them alike.
    fn values(&self) -> [f64; 13] {
        [
            self.load_torque,
            self.speed,
            self.position,
            self.grade,
            self.elevation,
            self.grade_power,
            self.rolling_power,
            self.aero_power,
            self.road_power,
            self.grade_work,
            self.rolling_work,
            self.aero_work,
            self.road_work,
        ]
    }
}

/// The road at one input sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Sample {
    speed: f64,
    position: f64,
    grade: f64,
    elevation: f64,
    grade_force: f64,
    rolling_force: f64,
    aero_force: f64,
}

/// Work since the start (J).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
struct Work {
    grade: f64,
    rolling: f64,
    aero: f64,
}

/// The road with its profile and the work done so far.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RoadData")]
pub struct Road {
    params: RoadParams,
    profile: Profile,
    start_elevation: f64,
    last: Sample,
    work: Work,
}

/// The serialized form, checked like a fresh road when read back.
#[derive(Deserialize)]
struct RoadData {
    params: RoadParams,
    profile: Profile,
    start_elevation: f64,
    last: Sample,
    work: Work,
}

impl TryFrom<RoadData> for Road {
    type Error = String;
    fn try_from(d: RoadData) -> Result<Road, String> {
        d.params.validate().map_err(|e| e.to_string())?;
        d.profile.check(&PROFILE)?;
        let s = d.last;
        let w = d.work;
        let numbers = [
            d.start_elevation,
            s.speed,
            s.position,
            s.grade,
            s.elevation,
            s.grade_force,
            s.rolling_force,
            s.aero_force,
            w.grade,
            w.rolling,
            w.aero,
        ];
        if numbers.iter().any(|x| !x.is_finite()) {
            return Err("road: a stored sample or work is not finite".into());
        }
        Ok(Road {
            params: d.params,
            profile: d.profile,
            start_elevation: d.start_elevation,
            last: d.last,
            work: d.work,
        })
    }
}

impl Road {
    /// The road with `params` over `profile`, at the first sample `inputs`.
    pub fn new(
        params: &RoadParams,
        profile: Profile,
        inputs: &RoadInputs,
    ) -> Result<Road, RoadError> {
        params.validate()?;
        profile.check(&PROFILE).map_err(RoadError::Profile)?;
        let last = sample(params, &profile, inputs)?;
        checked_outputs(params, &last, &Work::default(), inputs)?;
        Ok(Road {
            params: *params,
            start_elevation: last.elevation,
            profile,
            last,
            work: Work::default(),
        })
    }

    pub fn params(&self) -> &RoadParams {
        &self.params
    }

    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// A new input sample: the work over the distance since the last one, then the load here;
    /// returns the outputs (checked finite). On an error the road is unchanged.
    pub fn sample(&mut self, inputs: &RoadInputs) -> Result<RoadOutputs, RoadError> {
        let new = sample(&self.params, &self.profile, inputs)?;
        let old = self.last;
        let ds = new.position - old.position;
        let p = &self.params;
        let work = Work {
            grade: p.mass * p.gravity * (new.elevation - self.start_elevation),
            rolling: self.work.rolling + 0.5 * (old.rolling_force + new.rolling_force) * ds,
            aero: self.work.aero + 0.5 * (old.aero_force + new.aero_force) * ds,
        };
        let outputs = checked_outputs(p, &new, &work, inputs)?;
        self.work = work;
        self.last = new;
        Ok(outputs)
    }

    pub fn outputs(&self) -> RoadOutputs {
        outputs_of(&self.params, &self.last, &self.work)
    }
}

/// The outputs of a sample and the work so far, refused unless every one is finite: finite
/// forces may still overflow in a power (force times a huge speed) or a sum of works, so
/// the check is on what is reported.
fn checked_outputs(
    p: &RoadParams,
    s: &Sample,
    w: &Work,
    inputs: &RoadInputs,
) -> Result<RoadOutputs, RoadError> {
    let out = outputs_of(p, s, w);
    if out.values().iter().all(|x| x.is_finite()) {
        Ok(out)
    } else {
        Err(RoadError::NotFinite {
            wheel_speed: inputs.wheel_speed,
            wheel_angle: inputs.wheel_angle,
        })
    }
}

fn outputs_of(p: &RoadParams, s: &Sample, w: &Work) -> RoadOutputs {
    let force = s.grade_force + s.rolling_force + s.aero_force;
    RoadOutputs {
        load_torque: p.wheel_radius * force,
        speed: s.speed,
        position: s.position,
        grade: s.grade,
        elevation: s.elevation,
        grade_power: s.grade_force * s.speed,
        rolling_power: s.rolling_force * s.speed,
        aero_power: s.aero_force * s.speed,
        road_power: force * s.speed,
        grade_work: w.grade,
        rolling_work: w.rolling,
        aero_work: w.aero,
        road_work: w.grade + w.rolling + w.aero,
    }
}

/// The forces at the wheel's speed and angle.
fn sample(p: &RoadParams, profile: &Profile, inputs: &RoadInputs) -> Result<Sample, RoadError> {
    let speed = p.wheel_radius * inputs.wheel_speed;
    let position = p.wheel_radius * inputs.wheel_angle;
    let grade = profile.slope_at(position);
    let cos = (1.0 - grade * grade).sqrt();
    let weight = p.mass * p.gravity;
    let s = Sample {
        speed,
        position,
        grade,
        elevation: profile.value_at(position),
        grade_force: weight * grade,
        rolling_force: p.rolling_coefficient * weight * cos * (speed / p.rolling_speed).tanh(),
        aero_force: 0.5 * p.air_density * p.drag_area * speed * speed.abs(),
    };
    let all = [
        speed,
        position,
        s.grade_force,
        s.rolling_force,
        s.aero_force,
    ];
    if all.iter().any(|x| !x.is_finite()) {
        return Err(RoadError::NotFinite {
            wheel_speed: inputs.wheel_speed,
            wheel_angle: inputs.wheel_angle,
        });
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hill() -> Profile {
        let text = "distance [m], elevation [m]\n0,0\n10,0\n20,1\n30,1\n40,0\n";
        Profile::parse(text, "hill.csv", &PROFILE).unwrap()
    }

    fn at(road: &mut Road, speed: f64, position: f64) -> RoadOutputs {
        let r = road.params().wheel_radius;
        road.sample(&RoadInputs {
            wheel_speed: speed / r,
            wheel_angle: position / r,
        })
        .unwrap();
        road.outputs()
    }

    /// Found by fuzzing a deserialized state: a speed whose aerodynamic force is finite but
    /// whose aerodynamic power (force times speed) overflows is refused, the road unchanged.
    #[test]
    fn a_power_that_overflows_is_refused_and_the_road_is_unchanged() {
        let mut road = Road::new(&RoadParams::default(), hill(), &RoadInputs::default()).unwrap();
        let before = road.outputs();
        let r = road.params().wheel_radius;
        let huge = RoadInputs {
            wheel_speed: 1e154 / r,
            wheel_angle: 0.0,
        };
        let s = sample(road.params(), road.profile(), &huge).unwrap();
        assert!(s.aero_force.is_finite(), "the force alone is finite");
        let e = road.sample(&huge).unwrap_err();
        assert!(matches!(e, RoadError::NotFinite { .. }), "{e}");
        assert_eq!(road.outputs(), before);
        assert!(Road::new(&RoadParams::default(), hill(), &huge).is_err());
    }

    #[test]
    fn at_rest_on_the_flat_there_is_no_load() {
        let road = Road::new(&RoadParams::default(), hill(), &RoadInputs::default()).unwrap();
        let o = road.outputs();
        assert_eq!(o.load_torque, 0.0);
        assert_eq!((o.road_power, o.road_work), (0.0, 0.0));
    }

    #[test]
    fn forces_on_a_grade() {
        let p = RoadParams::default();
        let mut road = Road::new(&p, hill(), &RoadInputs::default()).unwrap();
        let o = at(&mut road, 0.8, 15.0);
        let g: f64 = 0.1;
        let weight = p.mass * p.gravity;
        let rolling =
            p.rolling_coefficient * weight * (1.0 - g * g).sqrt() * (0.8 / p.rolling_speed).tanh();
        let aero = 0.5 * p.air_density * p.drag_area * 0.64;
        assert_eq!(o.grade, g);
        assert!((o.elevation - 0.5).abs() < 1e-15);
        let want = p.wheel_radius * (weight * g + rolling + aero);
        assert!((o.load_torque - want).abs() < 1e-12 * want, "{o:?}");
        assert!((o.road_power - (o.grade_power + o.rolling_power + o.aero_power)).abs() < 1e-12);
        // Backwards, rolling and aero change sign with the speed; gravity does not.
        let back = at(&mut road, -0.8, 15.0);
        assert!((back.rolling_power - o.rolling_power).abs() < 1e-12);
        assert!((back.grade_power + o.grade_power).abs() < 1e-12);
    }

    #[test]
    fn gravity_work_is_the_potential_whatever_the_path() {
        let p = RoadParams::default();
        let mut road = Road::new(&p, hill(), &RoadInputs::default()).unwrap();
        let mut x = 0.0;
        while x < 35.0 {
            x += 0.37;
            at(&mut road, 0.5, x);
        }
        let o = at(&mut road, 0.5, 25.0);
        assert!(
            (o.grade_work - p.mass * p.gravity * 1.0).abs() < 1e-9,
            "{o:?}"
        );
        let o = at(&mut road, 0.5, 50.0);
        assert!(
            o.grade_work.abs() < 1e-9,
            "back at the start elevation: {o:?}"
        );
        assert_eq!(o.grade, 0.0, "beyond the profile the road is flat");
    }

    #[test]
    fn rolling_work_at_constant_speed_is_force_times_distance() {
        let p = RoadParams::default();
        let flat = Profile::parse(
            "distance [m],elevation [m]\n0,0\n100,0\n",
            "flat.csv",
            &PROFILE,
        )
        .unwrap();
        let mut road = Road::new(
            &p,
            flat,
            &RoadInputs {
                wheel_speed: 2.0,
                wheel_angle: 0.0,
            },
        )
        .unwrap();
        for k in 1..=100 {
            at(&mut road, 0.6, 0.5 * k as f64);
        }
        let o = road.outputs();
        let force = o.rolling_power / o.speed;
        assert!(
            (o.rolling_work - force * 50.0).abs() < 1e-9 * o.rolling_work,
            "{o:?}"
        );
        let aero = 0.5 * p.air_density * p.drag_area * 0.36;
        assert!((o.aero_work - aero * 50.0).abs() < 1e-9, "{o:?}");
    }

    #[test]
    fn the_load_is_smooth_through_standstill() {
        let p = RoadParams::default();
        let flat = Profile::parse(
            "distance [m],elevation [m]\n0,0\n1,0\n",
            "flat.csv",
            &PROFILE,
        )
        .unwrap();
        let mut road = Road::new(&p, flat, &RoadInputs::default()).unwrap();
        let slope_at_zero =
            p.wheel_radius * p.rolling_coefficient * p.mass * p.gravity / p.rolling_speed;
        for v in [-1e-6, 1e-6] {
            let o = at(&mut road, v, 0.5);
            let slope = o.load_torque / v;
            assert!(
                (slope - slope_at_zero).abs() < 1e-6 * slope_at_zero,
                "{slope}"
            );
        }
    }

    #[test]
    fn bad_parameters_and_inputs_are_refused_and_leave_the_road_unchanged() {
        let bad = RoadParams {
            wheel_radius: 0.0,
            ..RoadParams::default()
        };
        let e = Road::new(&bad, hill(), &RoadInputs::default()).unwrap_err();
        assert_eq!(e.to_string(), "wheel_radius = 0: must be finite and > 0");
        let mut road = Road::new(&RoadParams::default(), hill(), &RoadInputs::default()).unwrap();
        let before = road.clone();
        let e = road
            .sample(&RoadInputs {
                wheel_speed: 1e300,
                wheel_angle: 0.0,
            })
            .unwrap_err();
        assert!(e.to_string().contains("not finite"), "{e}");
        assert_eq!(road, before);
    }
}
