"""Writes the FLC benchmark's fixed input set: N pseudo-random points (seeded), uniform over each
input's universe of the rule base, as CSV with a header of input names.

    python bench/flc_inputs.py RULEBASE.json N OUT.csv
"""
import json
import sys

import numpy as np

SEED = 2026


def main():
    rb_path, n, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    rb = json.load(open(rb_path))
    rng = np.random.default_rng(SEED)
    cols = [rng.uniform(*v["range"], n) for v in rb["inputs"]]
    with open(out, "w") as f:
        f.write(",".join(v["name"] for v in rb["inputs"]) + "\n")
        for row in zip(*cols):
            f.write(",".join(repr(float(x)) for x in row) + "\n")


if __name__ == "__main__":
    main()
