//! One hour of simulated time at 1 ms (3.6e6 fmi2DoStep calls) through the C ABI, with random
//! but legal inputs from a seeded generator: no NaN/Inf, no growth of the gear-equation
//! residual (the gains from the teeth this test writes, not read from the FMU), no drift of a
//! stuck wheel, the energy balance within 1e-8 of the throughput, and a heap that does not
//! grow.
//!
//! Too slow for a debug build (minutes): CI runs it with
//! `cargo test --release --test long_run` (scripts/test.sh).

mod common;
use common::*;

const STEP: f64 = 1e-3;
const STEPS: usize = 3_600_000; // 1 h
const WINDOW: usize = 600_000; // 10 min: the first and the last are compared
const HEAP_SAMPLE: usize = 60_000; // every simulated minute

const VR_WHEEL_ANGLE: Vr = 103;
const VR_BATTERY_POWER: Vr = 111;
const VR_BATTERY_ENERGY: Vr = 112;
const VR_ENGINE_POWER: Vr = 113;
const VR_ENGINE_ENERGY: Vr = 114;
const VR_KINETIC_ENERGY: Vr = 118;
const VR_LOSS_ENERGY: Vr = 119;
const VR_LOAD_ENERGY: Vr = 120;
const VR_WHEEL_STUCK: Vr = 121;

/// The teeth this test gives the gear (sun N2, planet N4, ring N5 = N2 + 2·N4), and the gains
/// they imply (docs/MODEL.md §2.1): ω_arm = k_ring·ω5 + k_sun·ω2.
const TEETH: (i32, i32, i32) = (39, 16, 71);
const K_SUN: f64 = TEETH.0 as f64 / (TEETH.0 + TEETH.2) as f64;
const K_RING: f64 = TEETH.2 as f64 / (TEETH.0 + TEETH.2) as f64;
const VR_N_PLANET: Vr = 201;

/// The energy residual allowed, relative to the throughput. The balance of docs/MODEL.md
/// §2.8 holds to the integration error, which the fixed step keeps far below this; the slack
/// above it covers rounding summed over 3.6e6 steps on another libm or CPU.
const ENERGY_RELATIVE: f64 = 1e-8;

/// SplitMix64: a small, seeded, well-mixed generator (the run must be reproducible).
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [a, b).
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn chance(&mut self, p: f64) -> bool {
        self.uniform(0.0, 1.0) < p
    }

    /// Uniform integer in [a, b].
    fn steps(&mut self, a: usize, b: usize) -> usize {
        a + (self.next_u64() % (b - a + 1) as u64) as usize
    }
}

/// The next piecewise-constant segment: its length in steps and the inputs held over it.
/// Legal by construction: pedals in [0, 1], the brake never with the accelerator, the
/// reverse switch flipped only while the wheels stand still (stuck), a load below the
/// static friction torque.
fn next_segment(rng: &mut Rng, previous: &[f64; 8], stuck: bool) -> (usize, [f64; 8]) {
    let mut x = *previous;
    let (accelerator, brake, length) = match rng.uniform(0.0, 1.0) {
        p if p < 0.40 => (rng.uniform(0.05, 1.0), 0.0, rng.steps(500, 20_000)),
        p if p < 0.65 => (0.0, rng.uniform(0.1, 1.0), rng.steps(200, 8_000)),
        p if p < 0.85 => (0.0, 0.0, rng.steps(100, 10_000)),
        // Brake hard and long: the vehicle stops and the wheels stick.
        _ => (0.0, rng.uniform(0.5, 1.0), rng.steps(5_000, 30_000)),
    };
    (x[1], x[2]) = (accelerator, brake);
    if stuck && rng.chance(0.3) {
        x[3] = 1.0 - x[3]; // reverse
    }
    if rng.chance(0.08) {
        x[4] = 1.0 - x[4]; // engine_failed
    }
    if rng.chance(0.3) {
        x[7] = rng.uniform(-0.5, 1.0); // load_torque, N.m
    }
    (length, x)
}

/// Position of `vr` in `real_outputs()`.
fn column(vrs: &[Vr], vr: Vr) -> usize {
    vrs.iter()
        .position(|&v| v == vr)
        .unwrap_or_else(|| panic!("vr {vr} is not a Real output"))
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "one hour at 1 ms takes minutes in debug: run with --release (scripts/test.sh)"
)]
fn one_hour_at_1_ms_with_random_legal_inputs() {
    let fmu = Fmu::with(&Options {
        name: Some("long_run".into()),
        // Every call would be logged otherwise; errors are logged regardless.
        logging_on: false,
        ..Options::default()
    });
    assert_eq!(fmu.setup(0.0, Some(STEPS as f64 * STEP)), OK);
    for (vr, n) in [
        (VR_N_SUN, TEETH.0),
        (VR_N_PLANET, TEETH.1),
        (VR_N_RING, TEETH.2),
    ] {
        assert_eq!(fmu.set_integer(vr, n), OK, "{}", fmu.log.dump());
    }
    assert_eq!(fmu.enter_init(), OK, "{}", fmu.log.dump());
    assert_eq!(fmu.exit_init(), OK, "{}", fmu.log.dump());
    let (k_sun, k_ring) = (K_SUN, K_RING);
    let outs = real_outputs();
    let col = |vr| column(&outs, vr);
    let (i_e, i_m, i_w, i_angle) = (
        col(VR_ENGINE_SPEED),
        col(VR_MOTOR_SPEED),
        col(VR_WHEEL_SPEED),
        col(VR_WHEEL_ANGLE),
    );
    let (i_pe, i_pb) = (col(VR_ENGINE_POWER), col(VR_BATTERY_POWER));
    let (i_ee, i_eb) = (col(VR_ENGINE_ENERGY), col(VR_BATTERY_ENERGY));
    let (i_kin, i_loss, i_load) = (
        col(VR_KINETIC_ENERGY),
        col(VR_LOSS_ENERGY),
        col(VR_LOAD_ENERGY),
    );
    let kinetic0 = fmu.real(VR_KINETIC_ENERGY);

    let mut rng = Rng(0x4854_2d6c_6f6e_6731); // "HT-long1"
    let mut inputs = START_INPUTS;
    let mut segment_end = 0;
    let mut segments = 0usize;
    let mut stuck = fmu.booleans(&[VR_WHEEL_STUCK])[0] != 0;

    let (mut gear_first, mut gear_last, mut gear_max) = (0.0_f64, 0.0_f64, 0.0_f64);
    let (mut throughput, mut energy_worst) = (0.0_f64, 0.0_f64);
    // Stuck stretches: angle at the start, worst drift, longest stretch, count, steps stuck.
    let mut stuck_angle: Option<f64> = None;
    let (mut drift, mut stuck_speed) = (0.0_f64, 0.0_f64);
    let (mut stretch, mut longest, mut stretches, mut stuck_steps) = (0usize, 0, 0, 0);
    let (mut reverse_steps, mut failed_steps, mut wheel_min, mut wheel_max) =
        (0usize, 0usize, 0.0_f64, 0.0_f64);
    let (mut heap_first, mut heap_last) = (0usize, 0usize);

    let wall = std::time::Instant::now();
    for k in 0..STEPS {
        if k == segment_end {
            let (length, next) = next_segment(&mut rng, &inputs, stuck);
            fmu.set_inputs(&next);
            inputs = next;
            segment_end = k + length;
            segments += 1;
        }
        let s = fmu.do_step(k as f64 * STEP, STEP);
        assert_eq!(
            s,
            OK,
            "DoStep at t = {} s:\n{}",
            k as f64 * STEP,
            fmu.log.dump()
        );
        let (s, y) = fmu.get_reals(&outs);
        assert_eq!(s, OK, "GetReal at t = {} s", (k + 1) as f64 * STEP);
        if let Some(j) = y.iter().position(|v| !v.is_finite()) {
            panic!(
                "output vr {} = {} at t = {} s",
                outs[j],
                y[j],
                (k + 1) as f64 * STEP
            );
        }

        // Gear equation, relative to the largest of its terms. Coasting speeds decay into
        // the subnormals (seen: 1e-312 rad/s), where rounding is absolute (one ulp is
        // 4.9e-324), so the scale is at least the smallest normal number.
        let (w, ring, sun) = (y[i_w], k_ring * y[i_m], k_sun * y[i_e]);
        let scale = w
            .abs()
            .max(ring.abs())
            .max(sun.abs())
            .max(f64::MIN_POSITIVE);
        let gear = (w - (ring + sun)).abs() / scale;
        gear_max = gear_max.max(gear);
        if k < WINDOW {
            gear_first = gear_first.max(gear);
        }
        if k >= STEPS - WINDOW {
            gear_last = gear_last.max(gear);
        }

        // Energy balance against the throughput ∫(|P_engine| + |P_battery|) dt.
        throughput += (y[i_pe].abs() + y[i_pb].abs()) * STEP;
        let energy_in = y[i_ee] + y[i_eb];
        let energy_out = y[i_kin] - kinetic0 + y[i_loss] + y[i_load];
        energy_worst = energy_worst.max((energy_in - energy_out).abs());

        // A stuck wheel stands exactly still and does not creep.
        stuck = fmu.booleans(&[VR_WHEEL_STUCK])[0] != 0;
        if stuck {
            let angle0 = *stuck_angle.get_or_insert(y[i_angle]);
            drift = drift.max((y[i_angle] - angle0).abs());
            stuck_speed = stuck_speed.max(w.abs());
            stretch += 1;
            stuck_steps += 1;
        } else if stuck_angle.take().is_some() {
            longest = longest.max(stretch);
            stretches += 1;
            stretch = 0;
        }
        wheel_min = wheel_min.min(w);
        wheel_max = wheel_max.max(w);
        reverse_steps += usize::from(inputs[3] != 0.0);
        failed_steps += usize::from(inputs[4] != 0.0);

        if (k + 1) % HEAP_SAMPLE == 0 {
            let heap = heap_in_use();
            if k < WINDOW {
                heap_first = heap_first.max(heap);
            }
            if k >= STEPS - WINDOW {
                heap_last = heap_last.max(heap);
            }
        }
    }
    longest = longest.max(stretch);
    let elapsed = wall.elapsed();
    let energy_in = fmu.real(VR_ENGINE_ENERGY) + fmu.real(VR_BATTERY_ENERGY);
    println!(
        "long run: {STEPS} steps of {STEP} s in {:.1} s wall, {segments} input segments\n\
         gear residual (relative): first 10 min {gear_first:.3e}, last 10 min {gear_last:.3e}, \
         max {gear_max:.3e}\n\
         energy: in {energy_in:.3} J, throughput {throughput:.3} J, worst residual \
         {energy_worst:.3e} J ({:.3e} of throughput)\n\
         stuck: {stretches} stretches, longest {:.1} s, {:.1} s in all; angle drift \
         {drift:.3e} rad, max |wheel_speed| {stuck_speed:e}\n\
         wheel speed {wheel_min:.3} … {wheel_max:.3} rad/s; reverse {:.0} s, engine failed {:.0} s\n\
         heap in use: first 10 min {heap_first} bytes, last 10 min {heap_last} bytes ({:+}); \
         RSS {:?} KiB",
        elapsed.as_secs_f64(),
        energy_worst / throughput,
        longest as f64 * STEP,
        stuck_steps as f64 * STEP,
        reverse_steps as f64 * STEP,
        failed_steps as f64 * STEP,
        heap_last as i64 - heap_first as i64,
        rss_kib(),
    );

    // The inputs did what they are for (else the checks below could pass vacuously).
    assert!(
        wheel_max > 1.0 && wheel_min < -0.3,
        "drove forward and backward"
    );
    assert!(
        stretches >= 10 && longest as f64 * STEP >= 5.0,
        "stopped and stuck often and long"
    );
    assert!(failed_steps > STEPS / 20, "drove with the engine failed");
    assert!(throughput > 1e3, "throughput {throughput} J");

    assert!(
        gear_max < 1e-12,
        "gear residual {gear_max:e} (relative) above rounding"
    );
    assert!(
        gear_last <= gear_first + 4.0 * f64::EPSILON,
        "gear residual grew: first 10 min {gear_first:e}, last 10 min {gear_last:e}"
    );
    assert!(drift <= 1e-12, "a stuck wheel drifted by {drift:e} rad");
    assert_eq!(stuck_speed, 0.0, "a stuck wheel reported a nonzero speed");
    assert!(
        energy_worst <= ENERGY_RELATIVE * throughput,
        "energy residual {energy_worst:e} J vs throughput {throughput} J"
    );
    assert!(heap_first > 0, "mallinfo2 reports no heap");
    // Nothing on the step path allocates (tests/no_alloc.rs) and every buffer this loop
    // takes is freed before the next sample, so the heap in use must not grow at all.
    assert!(
        heap_last <= heap_first,
        "heap grew from {heap_first} to {heap_last} bytes"
    );
}
