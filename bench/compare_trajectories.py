"""Compares two HybridTransmission FMUs output for output on every scenario of scenarios/.

    .venv/bin/python bench/compare_trajectories.py NEW.fmu OLD.fmu [OUT.json]

Runs each scenario of scenarios/scenarios.json through both FMUs with fmpy (as
tests/python/sim.py runs them) and compares every output the two have in common, at every
communication point: bit for bit, and otherwise by the largest difference relative to the
column's largest magnitude over the run. Exits 1 when a column differs by more than 1e-12
relative. scripts/bench.sh runs it against the FMU of commit 7abee4e, which it builds; the
test suite cannot (building an old commit takes minutes), so this check lives here.
"""
import json
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests" / "python"))
import sim  # noqa: E402

TOLERANCE = 1e-12


def compare(new, old):
    report = {}
    worst_all = 0.0
    for name in sim.load_scenarios():
        a, b = sim.run_scenario(new, name), sim.run_scenario(old, name)
        assert len(a) == len(b), f"{name}: {len(a)} vs {len(b)} rows"
        common = [c for c in a.dtype.names if c in b.dtype.names]
        differing, worst = {}, 0.0
        for c in common:
            x, y = np.asarray(a[c], dtype=np.float64), np.asarray(b[c], dtype=np.float64)
            if np.array_equal(x.view(np.uint64), y.view(np.uint64)):
                continue
            scale = max(np.max(np.abs(x)), np.max(np.abs(y)), np.finfo(float).tiny)
            rel = float(np.max(np.abs(x - y)) / scale)
            differing[c] = rel
            worst = max(worst, rel)
        worst_all = max(worst_all, worst)
        report[name] = {"rows": len(a), "columns": len(common), "differing": differing,
                        "worst_relative": worst}
        state = "bit-identical" if not differing else \
            f"{len(differing)} of {len(common)} columns differ, worst {worst:.2e} relative"
        print(f"{name}: {len(a)} rows, {state}")
    return report, worst_all


def main():
    new, old = sys.argv[1], sys.argv[2]
    report, worst = compare(new, old)
    out = {"scenarios": report, "worst_relative": worst,
           "bit_identical": all(not r["differing"] for r in report.values())}
    if len(sys.argv) > 3:
        pathlib.Path(sys.argv[3]).write_text(json.dumps(out, indent=1) + "\n")
    if worst > TOLERANCE:
        print(f"trajectories differ by {worst:.2e} relative (> {TOLERANCE})", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
