"""The 100 s drive at 1 ms through fmpy: our FMU against a trivial FMU with the same interface.

    python bench/fmpy_bench.py HybridTransmission.fmu WORKDIR OUT.json

The trivial FMU (bench/trivial/trivial.c, compiled here with gcc against fmpy's copy of the
standard headers) carries a copy of our modelDescription.xml under the model identifier
`Trivial`, so fmpy sets the same inputs and reads the same outputs at every step; the difference
between the two wall times is what our FMU costs inside fmpy. Three runs each, alternating;
the medians are reported. Because whole runs vary by more than that difference, the time
inside the FMI calls is also measured call by call (`timed_calls`), for both FMUs.
"""
import json
import os
import shutil
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import fmpy
from fmpy.util import read_csv

ROOT = Path(__file__).resolve().parent.parent
STOP = 100.0
STEP = 1e-3


def trivial_fmu(ours, work):
    headers = Path(fmpy.__file__).parent / "c-code"
    so = work / "Trivial.so"
    subprocess.run(["gcc", "-shared", "-fPIC", "-O2", "-Wall", "-Wextra", "-Werror", f"-I{headers}",
                    "-o", str(so), str(ROOT / "bench/trivial/trivial.c")], check=True)
    with zipfile.ZipFile(ours) as z:
        xml = z.read("modelDescription.xml").decode()
    xml = xml.replace('modelName="HybridTransmission"', 'modelName="Trivial"')
    xml = xml.replace('modelIdentifier="HybridTransmission"', 'modelIdentifier="Trivial"')
    assert 'modelIdentifier="Trivial"' in xml, "model identifier not found in the modelDescription"
    out = work / "Trivial.fmu"
    with zipfile.ZipFile(out, "w") as z:
        z.writestr("modelDescription.xml", xml)
        z.write(so, "binaries/linux64/Trivial.so")
    return out


def run(fmu, signals, outputs):
    t0 = time.perf_counter()
    result = fmpy.simulate_fmu(str(fmu), start_time=0.0, stop_time=STOP, step_size=STEP,
                               output_interval=STEP, input=signals, output=outputs, validate=False)
    wall = time.perf_counter() - t0
    assert abs(result["time"][-1] - STOP) < 1e-9 and len(result) >= STOP / STEP
    return wall, result


class TimedCall:
    """A ctypes function of the FMU with the time spent in its calls added up. fmpy calls
    every FMI function through `_FMU._functions[name]`, reading `argnames`, `argtypes` and
    `restype` from it, which this keeps."""

    def __init__(self, c_fun, total):
        self.c_fun, self.total = c_fun, total
        self.argnames, self.argtypes, self.restype = c_fun.argnames, c_fun.argtypes, c_fun.restype

    def __call__(self, *args):
        t0 = time.perf_counter_ns()
        res = self.c_fun(*args)
        self.total[0] += time.perf_counter_ns() - t0
        return res


def timed_calls(fmu, signals, outputs):
    """The same run with the time inside the FMU's functions measured, call by call (the
    ctypes call and what the FMU does in it): seconds in the FMI calls, and the run's wall
    time (which the timing itself makes longer)."""
    md = fmpy.read_model_description(str(fmu))
    unzipdir = fmpy.extract(str(fmu))
    inst = fmpy.instantiate_fmu(unzipdir, md, fmi_type="CoSimulation")
    total = [0]
    for name, c_fun in list(inst._functions.items()):
        inst._functions[name] = TimedCall(c_fun, total)
    t0 = time.perf_counter()
    fmpy.simulate_fmu(unzipdir, start_time=0.0, stop_time=STOP, step_size=STEP,
                      output_interval=STEP, input=signals, output=outputs, validate=False,
                      model_description=md, fmu_instance=inst)
    wall = time.perf_counter() - t0
    inst.freeInstance()
    shutil.rmtree(unzipdir, ignore_errors=True)
    return total[0] * 1e-9, wall


def main():
    ours, work, out_path = Path(sys.argv[1]), Path(sys.argv[2]), sys.argv[3]
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    trivial = trivial_fmu(ours, work)
    signals = read_csv(str(ROOT / "scenarios/drive_cycle.csv"))
    signals = signals[signals["time"] <= STOP]
    md = fmpy.read_model_description(str(ours))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    walls = {"ours": [], "trivial": []}
    for _ in range(3):
        for name, fmu in (("ours", ours), ("trivial", trivial)):
            wall, result = run(fmu, signals, outputs)
            walls[name].append(wall)
            if name == "ours":
                assert result["wheel_speed"].max() > 1.0, "the drive really drove"
    med = {k: sorted(v)[len(v) // 2] for k, v in walls.items()}
    # The wall times of whole runs differ from run to run by more than our FMU's share, so the
    # share is measured inside the calls as well: the time in the FMI calls with our FMU less
    # that with the trivial one (the ctypes call itself, which fmpy pays for any FMU), over
    # the median wall time of the untimed runs with ours. Three runs each, alternating.
    calls = {"ours": [], "trivial": []}
    for _ in range(3):
        for name, fmu in (("ours", ours), ("trivial", trivial)):
            calls[name].append(timed_calls(fmu, signals, outputs)[0])
    calls_med = {k: sorted(v)[len(v) // 2] for k, v in calls.items()}
    share = max(0.0, calls_med["ours"] - calls_med["trivial"]) / med["ours"]
    json.dump({"steps": int(round(STOP / STEP)), "outputs": len(outputs), "wall_s": walls,
               "median_s": med, "calls_s": calls, "calls_median_s": calls_med,
               "share_in_calls": share, "fmpy": fmpy.__version__}, open(out_path, "w"))


if __name__ == "__main__":
    main()
