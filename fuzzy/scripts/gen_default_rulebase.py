#!/usr/bin/env python3
"""Generate resources/rulebase.json (the project's default FLC rule base).

Run from the repository root:  python3 fuzzy/scripts/gen_default_rulebase.py
"""
import json
import re
import pathlib


def tri_terms(lo, hi, names):
    n = len(names)
    c = [lo + i * (hi - lo) / (n - 1) for i in range(n)]
    c[-1] = hi
    terms = []
    for i, name in enumerate(names):
        a = c[i - 1] if i > 0 else lo
        b = c[i]
        d = c[i + 1] if i < n - 1 else hi
        terms.append({"name": name, "triangle": [a, b, d]})
    return terms


def full_tri_terms(lo, hi, names):
    """Full symmetric triangles with peaks equally spaced over [lo, hi]; the universe is
    widened by one spacing each side so that no output term is cut in half. A single fired
    rule then defuzzifies to exactly its term's peak (a resting pedal gives exactly 0)."""
    n = len(names)
    h = (hi - lo) / (n - 1)
    return [{"name": name, "triangle": [lo + (i - 1) * h, lo + i * h, lo + (i + 1) * h]}
            for i, name in enumerate(names)]


def var(name, lo, hi, names, unit, desc, out=False):
    v = {"name": name, "description": desc, "unit": unit, "range": [lo, hi],
         "terms": tri_terms(lo, hi, names)}
    if out:
        h = (hi - lo) / (len(names) - 1)
        v["range"] = [lo - h, hi + h]
        v["terms"] = full_tri_terms(lo, hi, names)
        v["no_rule_fired"] = {"default": 0.0}
    return v


RATE = ["zero", "slow", "medium", "fast"]
OUT = ["zero", "idle", "low", "medium", "high"]
rules = []
for r, a in zip(RATE, ["zero", "low", "medium", "high"]):
    rules.append({"if": {"brake": "released", "accelerator_rate": r}, "then": {"acceleration": a},
                  "comment": "A: accelerating with the brake released; a faster press accelerates harder"})
for b in ["light", "firm", "full"]:
    rules.append({"if": {"brake": b}, "then": {"acceleration": "zero"},
                  "comment": "B: the brake overrides the accelerator"})
for b, d in zip(["released", "light", "firm", "full"], ["zero", "idle", "low", "medium"]):
    rules.append({"if": {"brake_rate": "zero", "brake": b}, "then": {"deceleration": d},
                  "comment": "C: a held brake pedal decelerates by its amount"})
table = {"slow": ["idle", "low", "medium", "medium"],
         "medium": ["low", "medium", "high", "high"],
         "fast": ["medium", "high", "high", "high"]}
for r in ["slow", "medium", "fast"]:
    for b, d in zip(["released", "light", "firm", "full"], table[r]):
        rules.append({"if": {"brake_rate": r, "brake": b}, "then": {"deceleration": d},
                      "comment": "D: pressing the brake decelerates harder the faster it is pressed"})
rules.append({"if": {"accelerator": "released", "brake": "released", "accelerator_rate": "zero"},
              "then": {"acceleration": "zero"},
              "comment": "E: the resting pedal holds the speed"})
assert len(rules) == 24

rb = {
    "description": (
        "HybridTransmission default Mamdani FLC (min/max/centroid, 24 rules). "
        "Inputs: pedal rates (1/s, negative rates clipped to 0 by the caller) and pedal amounts; "
        "outputs: fractions of the maximum wheel acceleration / deceleration the mixer may command. "
        "Groups: A (4) accelerating with the brake released, B (3) the brake overrides the accelerator, "
        "C (4) a held brake decelerates by its amount, D (12) pressing the brake decelerates harder the "
        "faster it is pressed, E (1) the resting accelerator holds the speed. "
        "Output terms: zero = no change of the speed target, idle = the gentle rate of an idling "
        "drivetrain (creep / engine drag), low, medium, high; full symmetric triangles peaking at "
        "0, 0.25, 0.5, 0.75, 1 on the universe [-0.25, 1.25], so one fired rule gives exactly its "
        "peak and resting pedals give exactly 0."),
    "implication": "min",
    "aggregation": "max",
    "defuzzifier": "centroid",
    "inputs": [
        var("accelerator_rate", 0.0, 2.0, RATE, "1/s", "rate at which the accelerator is being pressed"),
        var("brake_rate", 0.0, 2.0, RATE, "1/s", "rate at which the brake is being pressed"),
        var("brake", 0.0, 1.0, ["released", "light", "firm", "full"], "1", "brake pedal amount"),
        var("accelerator", 0.0, 1.0, ["released", "light", "half", "full"], "1", "accelerator pedal amount"),
    ],
    "outputs": [
        var("acceleration", 0.0, 1.0, OUT, "1", "fraction of the maximum wheel acceleration", out=True),
        var("deceleration", 0.0, 1.0, OUT, "1", "fraction of the maximum wheel deceleration", out=True),
    ],
    "rules": rules,
}
path = pathlib.Path("resources/rulebase.json")
text = json.dumps(rb, indent=2)
# Keep number arrays and single-entry objects on one line for readability.
text = re.sub(r"\[\s*([-0-9.e, \n]+?)\s*\]", lambda m: "[" + ", ".join(x.strip() for x in m.group(1).split(",")) + "]", text)
text = re.sub(r'\{\s*("[^"{}]*": "[^"{}]*"(?:,\s*"[^"{}]*": "[^"{}]*")*)\s*\}', lambda m: "{" + re.sub(r",\s*", ", ", m.group(1)) + "}", text)
text = re.sub(r'\{\s*("name": "[^"]*"),\s*("triangle": \[[^\]]*\])\s*\}', r"{\1, \2}", text)
path.write_text(text + "\n")
print(f"wrote {path}")
