"""ht-sweep runs: serial against independent fmpy runs, a 2-worker LocalCluster and a real
scheduler + workers against the serial run (bit for bit), failed cases (an FMU error, a crashed
case process, a timeout), interrupt and resume, and the plots.

The 16-case sweep: 2 rule bases x 4 vehicle inertias x 2 motor constants on the first 6 s of the
acceleration scenario (idle, then the accelerator ramp), with trajectories.
"""
import json
import pathlib
import shutil
import signal
import subprocess
import sys
import time
import zipfile

import matplotlib.image
import numpy as np
import pyarrow.parquet as pq
import pytest

import sim
from sweep_helpers import GENTLE, STOCK, ht_sweep, table, target, without_run_time, write_spec

STOP = 6.0
SIXTEEN = f"""
[axes]
scenario = ["acceleration"]
rulebase = {{ stock = "{STOCK}", gentle = "{GENTLE}" }}
"vehicle.J" = {{ linspace = [0.5, 2.0, 4] }}
"motor.K" = {{ logspace = [4.0, 16.0, 2] }}

[run]
trajectories = true

[[plot]]
kind = "pareto"
x = "battery_energy"
y = "speed_error_rms"
color = "rulebase"

[[plot]]
kind = "heatmap"
x = "motor.K"
y = "vehicle.J"
metric = "engine_energy"
where = {{ rulebase = "gentle" }}
"""


@pytest.fixture(scope="module")
def sixteen(fmu_path, tmp_path_factory):
    """The spec of the 16-case sweep."""
    return write_spec(tmp_path_factory.mktemp("spec"), "sixteen.toml", target(fmu_path, f"stop_time = {STOP}") + SIXTEEN)


@pytest.fixture(scope="module")
def serial(sixteen, tmp_path_factory):
    """The 16 cases run serially, without Dask: the reference."""
    out = tmp_path_factory.mktemp("serial") / "out"
    r = ht_sweep(sixteen, "--out", out, "--serial")
    assert "16 cases, 0 already in" in r.stdout and "16 ok, 0 failed" in r.stdout, r.stdout
    return out


def with_rulebase(fmu_path, rulebase, folder) -> pathlib.Path:
    """A copy of the FMU whose resources/rulebase.json is ``rulebase`` (made here, not by ht-sweep)."""
    out = folder / "with_rulebase.fmu"
    with zipfile.ZipFile(fmu_path) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            data = rulebase.read_bytes() if item.filename == "resources/rulebase.json" else src.read(item)
            dst.writestr(item, data)
    return out


def test_serial_sweep_equals_independent_fmpy_runs(serial, fmu_path, tmp_path):
    """Each case's trajectory equals the same run through tests/python/sim.py (fmpy in this
    process, the rule-base variant packed into an FMU copy here), bit for bit; the metrics equal
    their definitions evaluated on that run; distance agrees with the integral of |wheel_speed|."""
    gentle_fmu = with_rulebase(fmu_path, GENTLE, tmp_path)
    rows = table(serial).to_pylist()
    assert len(rows) == 16 and {r["status"] for r in rows} == {"ok"}
    assert len({(r["rulebase"], r["vehicle.J"], r["motor.K"]) for r in rows}) == 16
    assert sorted({r["vehicle.J"] for r in rows}) == [0.5, 1.0, 1.5, 2.0]
    assert sorted({r["motor.K"] for r in rows}) == [4.0, 16.0]
    for row in rows:
        fmu = fmu_path if row["rulebase"] == "stock" else gentle_fmu
        ref = sim.simulate(fmu, sim.read_input("acceleration"), stop_time=STOP, output_interval=0.01,
                           start_values={"vehicle.J": row["vehicle.J"], "motor.K": row["motor.K"]})
        traj = pq.read_table(serial / row["trajectory"])
        assert traj.column_names == list(ref.dtype.names)
        for name in ref.dtype.names:
            assert np.array_equal(traj.column(name).to_numpy(), ref[name]), (row["case_id"], name)
        error = ref["wheel_speed"] - ref["speed_target"]
        assert row["engine_energy"] == ref["engine_energy"][-1]
        assert row["battery_energy"] == ref["battery_energy"][-1]
        assert row["speed_error_rms"] == float(np.sqrt(np.mean(error ** 2)))
        assert row["speed_error_max"] == float(np.max(np.abs(error)))
        assert row["motor_current_peak"] == float(np.max(np.abs(ref["motor_current"])))
        assert row["final_driving_condition"] == sim.CONDITIONS[int(ref["driving_condition"][-1])]
        travelled = 0.3 * np.trapezoid(np.abs(ref["wheel_speed"]), ref["time"])
        assert row["distance"] > 0.1 and abs(row["distance"] - travelled) < 1e-3 * row["distance"]
        assert row["battery_energy_per_km"] == row["battery_energy"] / (row["distance"] / 1000)
    gentle = {(r["vehicle.J"], r["motor.K"]): r["distance"] for r in rows if r["rulebase"] == "gentle"}
    stock = {(r["vehicle.J"], r["motor.K"]): r["distance"] for r in rows if r["rulebase"] == "stock"}
    assert all(gentle[k] < stock[k] for k in stock), "the gentle rule base accelerates less on the same pedal"


def test_local_cluster_equals_serial(sixteen, serial, tmp_path):
    r = ht_sweep(sixteen, "--out", tmp_path, "--workers", "2")
    assert "local Dask cluster of 2 worker processes" in r.stdout
    assert without_run_time(tmp_path).equals(without_run_time(serial))
    for row in table(tmp_path).to_pylist():
        assert pq.read_table(tmp_path / row["trajectory"]).equals(pq.read_table(serial / row["trajectory"]))


def start(cmd, log: pathlib.Path) -> subprocess.Popen:
    return subprocess.Popen([str(c) for c in cmd], stdout=log.open("w"), stderr=subprocess.STDOUT)


def stop(procs) -> None:
    for p in reversed(procs):
        p.terminate()
    for p in reversed(procs):
        try:
            p.wait(timeout=30)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


def scheduler_address(info: pathlib.Path):
    """The address in the scheduler file, once it is there and complete."""
    try:
        return json.loads(info.read_text())["address"]
    except (OSError, ValueError, KeyError):
        return None


def test_real_scheduler_and_workers_equal_serial(sixteen, serial, tmp_path):
    """`dask scheduler` and `dask worker` (2 processes) on 127.0.0.1, started and stopped here."""
    dask = pathlib.Path(sys.executable).parent / "dask"
    info = tmp_path / "scheduler.json"
    procs = [start([dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                    "--scheduler-file", info], tmp_path / "scheduler.log")]
    try:
        deadline = time.monotonic() + 60
        while not (address := scheduler_address(info)):
            assert procs[0].poll() is None and time.monotonic() < deadline, (tmp_path / "scheduler.log").read_text()
            time.sleep(0.1)
        assert address.startswith("tcp://127.0.0.1:")
        procs.append(start([dask, "worker", address, "--nworkers", "2", "--nthreads", "1", "--no-dashboard",
                            "--host", "127.0.0.1", "--local-directory", tmp_path / "workers"], tmp_path / "worker.log"))
        from dask.distributed import Client
        with Client(address) as client:
            client.wait_for_workers(2, timeout=60)
        r = ht_sweep(sixteen, "--out", tmp_path / "out", "--scheduler", address)
        assert f"on the Dask cluster at {address} (2 workers now)" in r.stdout
        assert without_run_time(tmp_path / "out").equals(without_run_time(serial))
    finally:
        stop(procs)
    assert all(p.returncode is not None for p in procs)


def test_interrupted_sweep_resumes_to_the_uninterrupted_result(sixteen, serial, tmp_path):
    """SIGINT (Ctrl-C) part-way: exit 130, a readable file holding only finished cases; the same
    command again runs only the missing cases and ends with the uninterrupted run's file."""
    out = tmp_path / "out"
    # One worker: the cases finish one after the other, so the interrupt lands part-way even
    # where a case takes a fraction of a second (with two, Dask may hand back the rest at once).
    proc = subprocess.Popen([sys.executable, "-m", "ht_sweep", str(sixteen), "--out", str(out), "--workers", "1"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not ((out / "results.parquet").exists() and table(out).num_rows >= 1):
        assert proc.poll() is None, f"the sweep ended before the interrupt: {proc.communicate()}"
        assert time.monotonic() < deadline
        time.sleep(0.01)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "interrupted" in err
    part = table(out)
    n = part.num_rows
    assert 0 < n < 16, f"{n} cases done before the interrupt"
    assert set(part.column("status").to_pylist()) == {"ok"}
    reference = without_run_time(serial)
    ids = reference.column("case_id").to_pylist()
    assert part.drop(["run_time"]).equals(reference.take([ids.index(i) for i in part.column("case_id").to_pylist()]))
    assert not list(out.glob(".*.tmp")) and not list((out / "trajectories").glob(".*.tmp"))

    r = ht_sweep(sixteen, "--out", out, "--workers", "2")
    assert f"16 cases, {n} already in {out / 'results.parquet'}, {16 - n} to run" in r.stdout
    final = table(out)
    before = dict(zip(part.column("case_id").to_pylist(), part.column("run_time").to_pylist()))
    after = dict(zip(final.column("case_id").to_pylist(), final.column("run_time").to_pylist()))
    assert all(after[i] == t for i, t in before.items()), "a finished case ran again"
    assert without_run_time(out).equals(reference)


CRASHING_METRIC = '''
import ctypes

from ht_sweep import metric


@metric(unit="kg.m2")
def inertia_or_crash(r):
    """vehicle.J of the case; for vehicle.J = 2 the case process dies of a segmentation fault."""
    j = r.attrs["parameters"]["vehicle.J"]
    if j == 2.0:
        ctypes.string_at(0)   # reads address 0
    return j
'''


def test_failed_cases_are_recorded_and_the_others_finish(fmu_path, tmp_path):
    """Teeth that break N_ring = N_sun + 2·N_planet fail with the FMU's message; a case whose
    process segfaults fails with the signal; the valid case finishes; resuming runs nothing."""
    (tmp_path / "crash.py").write_text(CRASHING_METRIC)
    spec = write_spec(tmp_path, "failing.toml", target(fmu_path, "stop_time = 4.0") + """
[axes]
scenario = ["idle"]
gear = { "gear.N_sun" = [39, 39], "gear.N_planet" = [16, 16], "gear.N_ring" = [71, 70] }
"vehicle.J" = [1.0, 2.0]

[metrics]
names = ["engine_energy", "crash.py:inertia_or_crash"]
""")
    out = tmp_path / "out"
    r = ht_sweep(spec, "--out", out, "--workers", "2")
    assert "1 ok, 3 failed" in r.stdout
    rows = {(x["gear.N_ring"], x["vehicle.J"]): x for x in table(out).to_pylist()}
    ok = rows[(71, 1.0)]
    assert ok["status"] == "ok" and ok["error"] is None and ok["inertia_or_crash"] == 1.0 and ok["engine_energy"] > 0
    for j in (1.0, 2.0):
        bad = rows[(70, j)]
        assert bad["status"] == "failed" and bad["engine_energy"] is None
        assert "fmi2ExitInitializationMode" in bad["error"]
        assert "gear.N_ring = 70: the geometry requires N_ring = N_sun + 2·N_planet" in bad["error"]
    crashed = rows[(71, 2.0)]
    assert crashed["status"] == "failed" and "killed by SIGSEGV" in crashed["error"]
    assert pq.read_schema(out / "results.parquet").field("inertia_or_crash").metadata == {b"unit": b"kg.m2"}

    recorded = table(out)
    again = ht_sweep(spec, "--out", out, "--serial")
    assert "4 cases, 4 already in" in again.stdout and "0 to run" in again.stdout
    assert table(out).equals(recorded)


def test_a_case_over_the_timeout_fails_and_is_killed(fmu_path, tmp_path):
    (tmp_path / "slow.py").write_text("import time\n\n\ndef forever(r):\n    time.sleep(600)\n    return 0.0\n")
    spec = write_spec(tmp_path, "slow.toml", target(fmu_path, "stop_time = 1.0") + """
[axes]
scenario = ["idle"]

[metrics]
names = ["slow.py:forever"]

[run]
timeout = 3
""")
    r = ht_sweep(spec, "--out", tmp_path / "out", "--serial")
    assert "0 ok, 1 failed" in r.stdout
    [row] = table(tmp_path / "out").to_pylist()
    assert row["status"] == "failed" and row["error"].startswith("timed out after 3 s (run.timeout)")


def test_plots_are_pngs_beside_the_results(serial, tmp_path):
    out = tmp_path / "out"
    shutil.copytree(serial, out)
    r = ht_sweep("plot", out)
    paths = [pathlib.Path(p) for p in r.stdout.split()]
    assert [p.name for p in paths] == ["pareto_battery_energy__speed_error_rms.png",
                                       "heatmap_engine_energy__motor.K__vehicle.J.png"]
    for p in paths:
        assert p.parent == out
        image = matplotlib.image.imread(p)
        assert image.shape[0] > 300 and image.shape[1] > 300 and image.std() > 0.05
