"""Writes a rule base (our JSON, see fuzzy/README.md) in fuzzylite's FLL language.

Used by the benchmark to evaluate exactly the same engine with fuzzylite 6. Semantics carried
over: AND = Minimum, OR = Maximum, NOT = `is not`, rule weight = `with w`, implication,
aggregation, defuzzifier, the no-rule-fired default, and inputs clamped to their universe
(lock-range). Anything this script cannot express is an error, never silently dropped.

    python bench/fuzzylite/rulebase_to_fll.py resources/rulebase.json > rulebase.fll
"""
import json
import sys

IMPLICATION = {"min": "Minimum", "product": "AlgebraicProduct"}
AGGREGATION = {"max": "Maximum", "bounded_sum": "BoundedSum", "probabilistic_sum": "AlgebraicSum"}
DEFUZZIFIER = {"centroid": "Centroid", "bisector": "Bisector", "mean_of_maximum": "MeanOfMaximum"}


def num(x):
    return repr(float(x))


def term_fll(term, lo, hi):
    name = term["name"]
    if "triangle" in term:
        return f"Triangle {' '.join(map(num, term['triangle']))}"
    if "trapezoid" in term:
        return f"Trapezoid {' '.join(map(num, term['trapezoid']))}"
    if "left_shoulder" in term:
        a, b = term["left_shoulder"]
        return f"Trapezoid {num(lo)} {num(lo)} {num(a)} {num(b)}"
    if "right_shoulder" in term:
        a, b = term["right_shoulder"]
        return f"Trapezoid {num(a)} {num(b)} {num(hi)} {num(hi)}"
    raise ValueError(f"term {name}: no shape fuzzylite can take")


def condition(cond):
    """A rule antecedent (dict: variable -> term, plus 'any'/'all'/'not') as FLL text."""
    parts = []
    for key, value in cond.items():
        if key == "any":
            parts.append("(" + " or ".join(condition(c) for c in value) + ")")
        elif key == "all":
            parts.append("(" + " and ".join(condition(c) for c in value) + ")")
        elif key == "not":
            if len(value) != 1 or not isinstance(next(iter(value.values())), str):
                raise ValueError(f"'not' of {value}: FLL negates single terms only")
            (var, term), = value.items()
            parts.append(f"{var} is not {term}")
        elif isinstance(value, str):
            parts.append(f"{key} is {value}")
        else:
            raise ValueError(f"condition {key}: {value!r}")
    return " and ".join(parts)


def to_fll(rb, resolution=100):
    out = [f"Engine: {rb.get('name', 'rulebase')}"]
    for v in rb["inputs"]:
        lo, hi = v["range"]
        out += [f"InputVariable: {v['name']}", "  enabled: true",
                f"  range: {num(lo)} {num(hi)}", "  lock-range: true"]
        out += [f"  term: {t['name']} {term_fll(t, lo, hi)}" for t in v["terms"]]
    for v in rb["outputs"]:
        lo, hi = v["range"]
        policy = v.get("no_rule_fired", {"default": 0.0})
        hold = policy == "hold" or (isinstance(policy, dict) and "hold" in policy)
        default = policy.get("default", "nan") if isinstance(policy, dict) else "nan"
        out += [f"OutputVariable: {v['name']}", "  enabled: true",
                f"  range: {num(lo)} {num(hi)}", "  lock-range: false",
                f"  aggregation: {AGGREGATION[rb.get('aggregation', 'max')]}",
                f"  defuzzifier: {DEFUZZIFIER[rb.get('defuzzifier', 'centroid')]} {resolution}",
                f"  default: {default if default == 'nan' else num(default)}",
                f"  lock-previous: {'true' if hold else 'false'}"]
        out += [f"  term: {t['name']} {term_fll(t, lo, hi)}" for t in v["terms"]]
    out += ["RuleBlock: rules", "  enabled: true", "  conjunction: Minimum",
            "  disjunction: Maximum", f"  implication: {IMPLICATION[rb.get('implication', 'min')]}",
            "  activation: General"]
    for r in rb["rules"]:
        then = " and ".join(f"{o} is {t}" for o, t in r["then"].items())
        weight = f" with {num(r['weight'])}" if "weight" in r else ""
        out.append(f"  rule: if {condition(r['if'])} then {then}{weight}")
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    with open(sys.argv[1]) as f:
        sys.stdout.write(to_fll(json.load(f)))
