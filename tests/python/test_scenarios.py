"""The driving scenarios of scenarios/scenarios.json through the packed FMU.

* each scenario's outcomes of B1–B9 that it exercises (the checks of test_behaviour.py);
* the gear equation at every output point;
* communication-step independence: 1 ms, 10 ms and 100 ms communication steps give the
  same outputs at the common 0.1 s points to 1e-9 (all inputs change on the 0.1 s grid);
* the main command scripts/run_scenarios.py writes every CSV and a decodable PNG.
"""
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import sim
import test_behaviour as tb

NAMES = list(sim.load_scenarios())


@pytest.fixture(scope="module")
def idle_speed(fmu_path):
    return sim.parameter(fmu_path, "engine.idle_speed")


class Results:
    """Scenario results per communication step, computed once per module."""

    def __init__(self, fmu_path):
        self.fmu = fmu_path
        self.cache = {}

    def get(self, name, h=None):
        key = (name, h)
        if key not in self.cache:
            self.cache[key] = sim.run_scenario(self.fmu, name, output_interval=h)
        return self.cache[key]


@pytest.fixture(scope="module")
def results(fmu_path):
    return Results(fmu_path)


def test_scenario_files_on_the_grid():
    """Every input change lies on the 0.1 s grid; the zones lie inside the run."""
    for name, sc in sim.load_scenarios().items():
        inp = sim.read_input(name)
        t = inp["time"]
        assert t[0] == 0.0 and np.all(np.diff(t) >= 0), name
        assert np.allclose(t * 10, np.round(t * 10), atol=1e-9), f"{name}: a row off the 0.1 s grid"
        for k in range(1, len(t)):
            if t[k] != t[k - 1]:
                changed = [n for n in sim.INPUTS if inp[n][k] != inp[n][k - 1]]
                assert not changed, f"{name}: {changed} change between rows at {t[k-1]} and {t[k]} (a ramp)"
        assert abs(t[-1] - sc["stop_time"]) < 1e-9, f"{name}: CSV ends at {t[-1]}, stop_time {sc['stop_time']}"
        for t0, t1, label in sc["zones"]:
            assert 0 <= t0 < t1 <= sc["stop_time"], (name, label)


@pytest.mark.parametrize("name", NAMES)
def test_gear_equation(results, name):
    tb.check_gear(results.get(name), name)


# ---------------------------------------------------------------------------- outcomes
def test_idle_fig5(results, idle_speed):
    res = results.get("idle")
    tb.check_off(res, 0.0, 2.0, speed_tol=0.0)                      # zone A
    assert sim.at(res, 2.5, "engine_speed") > 0.5                     # zone B: engine picks up
    assert sim.at(res, 2.5, "motor_speed") < -0.2                     # ring turns backwards
    assert not np.any(sim.window(res, 2.0, 3.5)["motor_enabled"])     # DC motor still off
    tb.check_idle(res, 3.5, 10.0, idle_speed)                         # zone C


def test_acceleration_fig6(results, idle_speed):
    res = results.get("acceleration")
    tb.check_idle(res, 1.5, 3.0, idle_speed)                          # zone A
    tb.check_rises(res, 3.0, 6.0, min_rise=0.5)                       # zone B
    tb.check_constant(res, 9.0, 15.0)                                 # zone C
    tb.check_battery_share(res, 9.0, 15.0)


def test_deceleration_fig7(results, idle_speed):
    res = results.get("deceleration")
    tb.check_falls(res, 9.0, 9.6, min_drop=0.02, what="zone A")
    tb.check_falls(res, 12.0, 12.6, min_drop=0.02, what="zone B")
    # between the presses (no pedal moves) the speed must be held (B5/B4)
    for t0, t1, zone in ((11.0, 12.0, "A"), (14.0, 15.0, "B")):
        s, mean = tb.spread(res, t0, t1)
        assert mean > 1e-3 and s <= 0.005, (
            f"Fig. 7 zone {zone}: after the brake release the wheel speed varies {100*s:.2f} % "
            f"around {mean:.4f} rad/s on [{t0}, {t1}] (should be held, ±0.5 %)")
    tb.check_stop(res, 19.0, 22.0, idle_speed)                        # zone C
    tb.check_idle(res, 23.0, 27.0, idle_speed)                        # zone D


def test_reverse_fig8(results, fmu_path):
    res = results.get("reverse")
    assert np.all(sim.window(res, 2.1, 15.0)["reverse_engaged"])
    reverse_top = sim.parameter(fmu_path, "vehicle.reverse_top_speed")
    tb.check_reverse_speed(res, 9.0, 0.4, reverse_top, what="Fig. 8, zone C")
    tb.check_reverse_speed(res, 15.0, 0.8, reverse_top, what="Fig. 8, zone D")
    m = sim.window(res, 3.0, 15.0)
    m = m[m["wheel_speed"] < -1e-3]
    assert np.all(m["motor_speed"] < tb.K_IDLE * m["engine_speed"])


def test_engine_failure(results):
    res = results.get("engine_failure")
    assert sim.at(res, 13.0, "wheel_speed") > 0.5
    tb.check_rises(res, 14.0, 17.5, min_rise=0.2, what="B8/B3")
    tb.check_constant(res, 19.0, 25.0, what="B8/B4")
    tb.check_stop(res, 31.0, 34.0, idle_speed=0.0, what="B8/B6")
    tb.check_engine_failed(res, 9.0, 37.0, drive_until=25.0)


def test_autonomous(results):
    res = results.get("autonomous")
    for t, cmd in ((8.0, 1.0), (16.0, 2.5), (22.0, 0.5), (31.0, -0.8), (37.0, -1.2)):
        tb.check_tracking(res, t, cmd)
    assert sim.at(res, 25.0, "wheel_speed") == 0.0 and sim.at(res, 41.0, "wheel_speed") == 0.0


def test_drive_cycle(results):
    res = results.get("drive_cycle")
    assert float(np.min(sim.window(res, 0.0, 95.0)["wheel_speed"])) >= -1e-9
    assert float(np.max(sim.window(res, 95.0, 109.0)["wheel_speed"])) <= 1e-9
    tb.check_off(res, 114.0, 120.0)
    # energy balance: engine + battery = stored + losses + load (to 1e-6 of the throughput)
    e_in = res["engine_energy"][-1] + res["battery_energy"][-1]
    e_out = res["kinetic_energy"][-1] + res["loss_energy"][-1] + res["load_energy"][-1]
    assert abs(e_in - e_out) <= 1e-6 * max(abs(e_in), 1.0), f"energy balance {e_in} vs {e_out}"


# ---------------------------------------------------------------------------- step independence
@pytest.mark.parametrize("name", NAMES)
def test_communication_step_independence(results, name):
    """1 ms, 10 ms and 100 ms communication steps (fmpy: output_interval is the CS step)
    give the same outputs at the common 0.1 s points to 1e-9."""
    runs = {h: results.get(name, h) for h in (0.001, 0.01, 0.1)}
    sim.assert_step_independent(name, runs)


# ---------------------------------------------------------------------------- main command
def test_run_scenarios_main_command(fmu_path, results, tmp_path):
    """The main command writes, for every scenario, the FMU's run (the CSV holds exactly the
    outputs of the same run made here) and a plot of it."""
    root = pathlib.Path(__file__).resolve().parents[2]
    p = subprocess.run([sys.executable, str(root / "scripts" / "run_scenarios.py"),
                        "--fmu", fmu_path, "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-3000:]
    assert "battery energy" in p.stdout
    import matplotlib.image as mpimg
    for name in NAMES:
        csv = tmp_path / f"{name}.csv"
        png = tmp_path / f"{name}.png"
        assert csv.exists() and png.exists(), name
        assert name in p.stdout
        written = np.genfromtxt(csv, delimiter=",", names=True)
        ref = results.get(name)
        for col in ("time", "wheel_speed", "engine_speed", "motor_speed", "battery_energy"):
            assert np.array_equal(written[col], ref[col]), f"{csv}: {col} is not the FMU's run"
        img = mpimg.imread(str(png))
        assert img.shape[1] > 400 and img.shape[0] > 300, f"{png}: {img.shape}"
        # A plot, not a blank canvas: many distinct colours.
        assert len(np.unique(img.reshape(-1, img.shape[2]), axis=0)) > 50, f"{png} looks blank"
