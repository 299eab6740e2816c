"""Helpers to run the HybridTransmission FMU with fmpy (tests, scripts/run_scenarios.py).

* ``load_scenarios()``     the scenario catalogue ``scenarios/scenarios.json``
* ``read_input(name)``     a scenario's input CSV as fmpy's structured input array
* ``run_scenario(...)``    one scenario through the FMU -> numpy structured array (all outputs)
* ``simulate(...)``        arbitrary inputs (structured array or ``Profile``) through the FMU
* ``Profile``              builds input signals from steps, holds and staircase ramps, with every
                           change on the 0.1 s grid (see scenarios/README.md for why)
* ``Stepper``              a low-level fmpy FMU2Slave wrapper: set inputs, doStep, read outputs

The FMU is a Co-Simulation FMU: fmpy's communication step is its ``output_interval``
(``step_size`` only matters for Model Exchange), inputs are applied at the start of each
communication step and the FMU holds them over the step.
"""
from __future__ import annotations

import json
import pathlib
from typing import Callable, Dict, List, Optional, Sequence

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"
DEFAULT_FMU = ROOT / "target" / "fmu" / "HybridTransmission.fmu"

INPUTS = ["ignition", "accelerator", "brake", "reverse", "engine_failed",
          "autonomous", "speed_command", "load_torque"]
BOOLEAN_INPUTS = {"ignition", "reverse", "engine_failed", "autonomous"}
INPUT_START = {"ignition": 1.0, "accelerator": 0.0, "brake": 0.0, "reverse": 0.0,
               "engine_failed": 0.0, "autonomous": 0.0, "speed_command": 0.0,
               "load_torque": 0.0}

CONDITIONS = {1: "off", 2: "idling", 3: "accelerating", 4: "cruising",
              5: "decelerating", 6: "stopped", 7: "reversing"}
CONDITION_CODES = {v: k for k, v in CONDITIONS.items()}

# Grid on which every input change lies (communication-step independence, docs/MODEL.md §5.2).
GRID = 0.1


# ---------------------------------------------------------------------------- FMU metadata
_md_cache: Dict[str, object] = {}


def model_description(fmu_path):
    from fmpy import read_model_description
    key = str(fmu_path)
    if key not in _md_cache:
        _md_cache[key] = read_model_description(key)
    return _md_cache[key]


def output_names(fmu_path) -> List[str]:
    md = model_description(fmu_path)
    return [v.name for v in md.modelVariables if v.causality == "output"]


def parameter(fmu_path, name: str) -> float:
    """Start value of a parameter, or the value of a calculatedParameter (read from the FMU)."""
    md = model_description(fmu_path)
    for v in md.modelVariables:
        if v.name == name:
            if v.start is not None:
                return float(v.start)
            break
    else:
        raise KeyError(name)
    with Stepper(fmu_path) as s:
        return s.get(name)


# ---------------------------------------------------------------------------- inputs
def _unzip_cache() -> Dict[str, str]:
    if not hasattr(_unzip_cache, "d"):
        _unzip_cache.d = {}
    return _unzip_cache.d


def load_scenarios() -> Dict[str, dict]:
    with open(SCENARIOS / "scenarios.json") as f:
        data = json.load(f)
    return data["scenarios"]


def read_input(name_or_path) -> np.ndarray:
    """A scenario input CSV (by scenario name or path) as fmpy's structured input array."""
    from fmpy.util import read_csv
    p = pathlib.Path(name_or_path)
    if not p.suffix:
        p = SCENARIOS / load_scenarios()[str(name_or_path)]["file"]
    return read_csv(str(p))


class Profile:
    """Builds piecewise-constant input signals whose changes all lie on the GRID.

    ``hold(duration)`` keeps the current values, ``set(**values)`` steps values now,
    ``ramp(duration, **targets)`` moves values linearly as a staircase (one step per GRID,
    the last step reaching the target at the end of the ramp).
    """

    def __init__(self, **start):
        self.values = dict(INPUT_START)
        self.values.update({k: float(v) for k, v in start.items()})
        self.t = 0.0
        self.rows = [(0.0, dict(self.values))]

    def _check(self, duration):
        n = duration / GRID
        if abs(n - round(n)) > 1e-9:
            raise ValueError(f"duration {duration} is not a multiple of {GRID} s")
        return int(round(n))

    def set(self, **values) -> "Profile":
        for k in values:
            if k not in INPUTS:
                raise KeyError(k)
        self.rows.append((self.t, dict(self.values)))  # value before the step
        self.values.update({k: float(v) for k, v in values.items()})
        self.rows.append((self.t, dict(self.values)))
        return self

    def hold(self, duration) -> "Profile":
        n = self._check(duration)
        self.t = round(self.t + n * GRID, 10)
        self.rows.append((self.t, dict(self.values)))
        return self

    def ramp(self, duration, **targets) -> "Profile":
        n = self._check(duration)
        start = {k: self.values[k] for k in targets}
        for i in range(1, n + 1):
            # step at the start of each GRID slot: value for slot i is reached at its start
            self.set(**{k: start[k] + (float(v) - start[k]) * i / n for k, v in targets.items()})
            self.hold(GRID)
        return self

    def array(self) -> np.ndarray:
        rows = []
        for t, vals in self.rows:
            row = (t,) + tuple(vals[k] for k in INPUTS)
            if rows and rows[-1] == row:
                continue
            rows.append(row)
        # drop interior rows that carry no information (same values as both neighbours
        # at distinct times) to keep the files short
        out = [rows[0]]
        for i in range(1, len(rows) - 1):
            prev, cur, nxt = out[-1], rows[i], rows[i + 1]
            if cur[1:] == prev[1:] == nxt[1:] and prev[0] != cur[0] != nxt[0]:
                continue
            out.append(cur)
        out.append(rows[-1])
        dtype = [("time", np.float64)] + [(k, np.float64) for k in INPUTS]
        return np.array(out, dtype=dtype)

    @property
    def duration(self) -> float:
        return self.t


def write_input_csv(path, signals: np.ndarray) -> None:
    names = signals.dtype.names
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        for row in signals:
            cells = []
            for n in names:
                v = float(row[n])
                if n in BOOLEAN_INPUTS:
                    cells.append(str(int(v)))
                else:
                    cells.append(repr(round(v, 12)).rstrip("0").rstrip(".") if v != int(v) else str(int(v)))
            f.write(",".join(cells) + "\n")


# ---------------------------------------------------------------------------- simulation
class LogCapture:
    """An fmpy logger callback that keeps the FMU's messages (status, category, text)."""

    LABELS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]

    def __init__(self):
        self.messages = []

    def __call__(self, component, instance_name, status, category, message):
        self.messages.append((self.LABELS[status] if 0 <= status < 6 else str(status),
                              (category or b"").decode("utf-8", "replace"),
                              (message or b"").decode("utf-8", "replace")))

    def warnings(self):
        return [m for m in self.messages if m[0] == "WARNING"]

    def matching(self, text: str):
        return [m for m in self.messages if text.lower() in m[2].lower()]


def _unzipped(fmu_path) -> str:
    """Extracts the FMU once per process (speeds up repeated runs)."""
    from fmpy import extract
    cache = _unzip_cache()
    key = str(fmu_path)
    if key not in cache:
        cache[key] = extract(key)
    return cache[key]


def simulate(fmu_path, signals, stop_time: float, output_interval: float = 0.01,
             start_values: Optional[dict] = None, outputs: Optional[Sequence[str]] = None,
             logger: Optional[Callable] = None) -> np.ndarray:
    """Runs the FMU with fmpy.simulate_fmu; ``signals`` is a structured array or a Profile.

    ``output_interval`` is the communication step (fmpy Co-Simulation)."""
    from fmpy import simulate_fmu
    if isinstance(signals, Profile):
        signals = signals.array()
    md = model_description(fmu_path)
    kwargs = {}
    if logger is not None:
        kwargs.update(logger=logger, debug_logging=True)
    return simulate_fmu(
        _unzipped(fmu_path), model_description=md, start_time=0.0, stop_time=stop_time,
        output_interval=output_interval, input=signals,
        output=list(outputs) if outputs else output_names(fmu_path),
        start_values=dict(start_values or {}), **kwargs)


def run_scenario(fmu_path, name: str, output_interval: Optional[float] = None,
                 logger: Optional[Callable] = None) -> np.ndarray:
    sc = load_scenarios()[name]
    return simulate(fmu_path, read_input(name), stop_time=float(sc["stop_time"]),
                    output_interval=float(output_interval or sc["output_interval"]),
                    start_values=sc.get("start_values"), logger=logger)


class Stepper:
    """Low-level stepping through fmpy's FMU2Slave (inputs by name, outputs by name)."""

    def __init__(self, fmu_path, start_values: Optional[dict] = None, logger=None):
        from fmpy.fmi2 import FMU2Slave
        md = model_description(fmu_path)
        self.vars = {v.name: v for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=_unzipped(fmu_path),
                             modelIdentifier=md.coSimulation.modelIdentifier,
                             instanceName="stepper")
        self.fmu.instantiate(loggingOn=logger is not None)
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        for k, v in (start_values or {}).items():
            self.set(k, v)
        self.fmu.exitInitializationMode()
        self.time = 0.0

    def set(self, name, value):
        v = self.vars[name]
        if v.type == "Boolean":
            self.fmu.setBoolean([v.valueReference], [bool(value)])
        elif v.type in ("Integer", "Enumeration"):
            self.fmu.setInteger([v.valueReference], [int(value)])
        else:
            self.fmu.setReal([v.valueReference], [float(value)])

    def get(self, name):
        v = self.vars[name]
        if v.type == "Boolean":
            return self.fmu.getBoolean([v.valueReference])[0]
        if v.type in ("Integer", "Enumeration"):
            return self.fmu.getInteger([v.valueReference])[0]
        return self.fmu.getReal([v.valueReference])[0]

    def step(self, h):
        self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time = round(self.time + h, 12)

    def close(self):
        try:
            self.fmu.terminate()
        finally:
            self.fmu.freeInstance()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


# ---------------------------------------------------------------------------- result helpers
def at(res: np.ndarray, t: float, name: str) -> float:
    """Value of an output at the output point nearest to t."""
    i = int(np.argmin(np.abs(res["time"] - t)))
    return float(res[name][i])


def window(res: np.ndarray, t0: float, t1: float) -> np.ndarray:
    m = (res["time"] >= t0 - 1e-9) & (res["time"] <= t1 + 1e-9)
    return res[m]


def gear_residual(res: np.ndarray, k_ring=71 / 110, k_sun=39 / 110):
    """max |wheel − (k_ring·motor + k_sun·engine)| and max |speed| over the result."""
    r = np.abs(res["wheel_speed"] - (k_ring * res["motor_speed"] + k_sun * res["engine_speed"]))
    scale = max(np.max(np.abs(res["wheel_speed"])), np.max(np.abs(res["motor_speed"])),
                np.max(np.abs(res["engine_speed"])), 1e-300)
    return float(np.max(r)), float(scale)


def assert_step_independent(name: str, runs: Dict[float, np.ndarray]) -> None:
    """The runs of one scenario with communication steps ``runs`` (h -> result, 0.1 among
    them) agree with the 0.1 s run at its points to 1e-9 (relative to max(1, |x|))."""
    ref = runs[0.1]
    worst, mismatches = (0.0, ""), []
    for h, r in runs.items():
        if h == 0.1:
            continue
        k = np.round(r["time"] * 10, 6)
        sub = r[np.abs(k - np.round(k)) < 1e-6]
        assert len(sub) == len(ref), f"{name}: h={h}: {len(sub)} common points, expected {len(ref)}"
        assert np.allclose(sub["time"], ref["time"], rtol=0, atol=1e-9)
        for n in ref.dtype.names[1:]:
            a, b = ref[n].astype(float), sub[n].astype(float)
            d = np.abs(a - b) / max(1.0, float(np.max(np.abs(a))))
            if d.max() > worst[0]:
                worst = (float(d.max()), f"{n} (h={h} vs 0.1, t={ref['time'][int(np.argmax(d))]:.1f})")
            if d.max() > 1e-9:
                bad = np.flatnonzero(d > 1e-9)
                mismatches.append(f"{n} h={h}: {bad.size} points, first t={ref['time'][bad[0]]:.1f} "
                                  f"({a[bad[0]]:g} at 0.1 s vs {b[bad[0]]:g})")
    assert not mismatches, (f"{name}: outputs differ beyond 1e-9 (relative to max(1,|x|)): "
                            + "; ".join(mismatches[:6]) + f"; worst {worst[0]:.3e} in {worst[1]}")
