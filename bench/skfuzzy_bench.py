"""Evaluates a rule base (our JSON) with scikit-fuzzy's control API and times it.

    python bench/skfuzzy_bench.py RULEBASE.json INPUTS.csv EXACT.csv N POINTS OUT.json

INPUTS.csv holds the benchmark's inputs (header = input names); EXACT.csv our exact outputs for
the same rows (flc-eval's CSV). The first N rows are evaluated with universes of POINTS samples
(scikit-fuzzy samples every membership function on its universe and takes the centroid of the
sampled aggregate). Writes the median time per evaluation over 3 passes and the max deviation
from the exact centroid, as a fraction of each output's range.
"""
import csv
import json
import sys
import time

import numpy as np
import skfuzzy as fuzz
from skfuzzy import control as ctrl


def shape(term, universe, lo, hi):
    if "triangle" in term:
        return fuzz.trimf(universe, term["triangle"])
    if "trapezoid" in term:
        return fuzz.trapmf(universe, term["trapezoid"])
    if "left_shoulder" in term:
        a, b = term["left_shoulder"]
        return fuzz.trapmf(universe, [lo, lo, a, b])
    if "right_shoulder" in term:
        a, b = term["right_shoulder"]
        return fuzz.trapmf(universe, [a, b, hi, hi])
    raise ValueError(f"term {term['name']}: no shape scikit-fuzzy can take")


def build(rb, points):
    if (rb.get("implication", "min"), rb.get("aggregation", "max"), rb.get("defuzzifier", "centroid")) != (
        "min", "max", "centroid"):
        raise ValueError("this comparison covers min/max/centroid rule bases only")
    variables = {}
    for kind, cls in (("inputs", ctrl.Antecedent), ("outputs", ctrl.Consequent)):
        for v in rb[kind]:
            lo, hi = v["range"]
            universe = np.linspace(lo, hi, points)
            var = cls(universe, v["name"])
            for t in v["terms"]:
                var[t["name"]] = shape(t, universe, lo, hi)
            variables[v["name"]] = var

    def antecedent(cond):
        parts = []
        for key, value in cond.items():
            if key == "any":
                sub = [antecedent(c) for c in value]
                term = sub[0]
                for s in sub[1:]:
                    term = term | s
                parts.append(term)
            elif key == "not":
                parts.append(~antecedent(value))
            elif isinstance(value, str):
                parts.append(variables[key][value])
            else:
                raise ValueError(f"condition {key}: {value!r}")
        term = parts[0]
        for p in parts[1:]:
            term = term & p
        return term

    rules = []
    for r in rb["rules"]:
        if "weight" in r:
            raise ValueError("rule weights are not compared here")
        consequents = [variables[o][t] for o, t in r["then"].items()]
        rules.append(ctrl.Rule(antecedent(r["if"]), consequents))
    return ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules), cache=False)


def main():
    rb_path, inputs_path, exact_path, n, points, out_path = sys.argv[1:7]
    n, points = int(n), int(points)
    rb = json.load(open(rb_path))
    rows = list(csv.DictReader(open(inputs_path)))[:n]
    exact = list(csv.DictReader(open(exact_path)))[:n]
    sim = build(rb, points)
    in_names = [v["name"] for v in rb["inputs"]]
    outs = [(v["name"], v["range"], v.get("no_rule_fired", {}).get("default", 0.0)) for v in rb["outputs"]]
    times = []
    results = []
    for _ in range(3):
        results = []
        t0 = time.perf_counter()
        for row in rows:
            for name in in_names:
                sim.input[name] = float(row[name])
            sim.compute()
            # No rule fired: scikit-fuzzy leaves the output unset; the rule base says `default`.
            results.append([sim.output.get(name, default) for name, _, default in outs])
        times.append((time.perf_counter() - t0) / len(rows) * 1e9)
    worst = 0.0
    for got, want in zip(results, exact):
        for (name, (lo, hi), _), g in zip(outs, got):
            worst = max(worst, abs(g - float(want[name])) / (hi - lo))
    times.sort()
    json.dump({"evaluations": len(rows), "points": points, "ns_per_eval_median": times[len(times) // 2],
               "ns_per_eval": times, "max_dev_of_range": worst}, open(out_path, "w"))


if __name__ == "__main__":
    main()
