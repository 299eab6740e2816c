"""The 100 s drive at 1 ms through fmpy: our FMU against a trivial FMU with the same interface.

    python bench/fmpy_bench.py HybridTransmission.fmu WORKDIR OUT.json

The trivial FMU (bench/trivial/trivial.c, compiled here with gcc against fmpy's copy of the
standard headers) carries a copy of our modelDescription.xml under the model identifier
`Trivial`, so fmpy sets the same inputs and reads the same outputs at every step; the difference
between the two wall times is what our FMU costs inside fmpy. Three runs each, alternating;
the medians are reported.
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
    json.dump({"steps": int(round(STOP / STEP)), "outputs": len(outputs), "wall_s": walls,
               "median_s": med, "fmpy": fmpy.__version__}, open(out_path, "w"))


if __name__ == "__main__":
    main()
