#!/usr/bin/env bash
# All benchmarks in one run, side by side on this machine, then one table (printed, and written
# into docs/PERFORMANCE.md between its bench markers):
#   FLC (criterion) vs fuzzylite 6 (default resolution and 1000) vs scikit-fuzzy on the same
#   10,000 inputs; DoStep+GetReal through the packed .so (criterion); the 100 s drive natively
#   and through fmpy against a trivial FMU; scaling with communication step, internal step,
#   controller period and number of instances; the step of this build against the build of
#   commit 7abee4e (built in a temporary git worktree, measured A B A B in one process) and
#   the trajectories of both on every scenario.
# Installs what it needs: Debian's fuzzylite packages (apt-get), the project's .venv.
# Takes about 15 minutes (the first run longer: it builds the old commit). Run it on a quiet machine: timings are medians, not magic.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
step() { printf '\n==> %s\n' "$*"; }
target="${CARGO_TARGET_DIR:-$root/target}"
work="$target/bench"
mkdir -p "$work"

step "Dependencies (fuzzylite from Debian, .venv)"
bash scripts/apt-install.sh fuzzylite libfuzzylite-dev g++
bash scripts/venv.sh
py="$root/.venv/bin/python"

base_commit=7abee4e

step "Pack the FMU"
bash scripts/pack.sh
cargo build --quiet --release -p fuzzy --bin flc-eval

step "Build commit $base_commit (the baseline) in a temporary worktree"
# Packed once and kept (target/bench/base.fmu, with the commit it was built from): a fresh
# checkout rebuilds every workspace crate. BENCH_REBUILD_BASE=1 builds it again.
base_dir="$work/base"
base_rev="$(git rev-parse "$base_commit^{commit}")"
if [ "${BENCH_REBUILD_BASE:-0}" = 1 ] || [ ! -f "$work/base.fmu" ] \
  || [ "$(cat "$work/base.fmu.commit" 2>/dev/null)" != "$base_rev" ]; then
  git worktree remove --force "$base_dir" 2>/dev/null || true
  git worktree prune
  git worktree add --detach "$base_dir" "$base_rev" >/dev/null
  (cd "$base_dir" && CARGO_TARGET_DIR="$work/base-target" bash scripts/pack.sh)
  base_fmu="$base_dir/target/fmu/HybridTransmission.fmu"
  [ -f "$base_fmu" ] || base_fmu="$work/base-target/fmu/HybridTransmission.fmu"
  cp "$base_fmu" "$work/base.fmu"
  echo "$base_rev" > "$work/base.fmu.commit"
  git worktree remove --force "$base_dir"
else
  echo "kept $work/base.fmu (built from $base_rev)"
fi

step "Machine"
"$py" - "$work/machine.json" <<'PY'
import datetime, json, os, subprocess, sys
import fmpy, skfuzzy
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
fl = subprocess.run(["dpkg-query", "-W", "-f=${Version}", "libfuzzylite-dev"], capture_output=True, text=True).stdout
md = fmpy.read_model_description("target/fmu/HybridTransmission.fmu")
json.dump({"date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
           "cpu": cpu, "cores": os.cpu_count(), "load": open("/proc/loadavg").read().split()[0],
           "rustc": subprocess.run(["rustc", "--version"], capture_output=True, text=True).stdout.strip(),
           "fuzzylite": fl or "?", "skfuzzy": skfuzzy.__version__, "rulebase": "resources/rulebase.json",
           "real_outputs": sum(v.causality == "output" and v.type == "Real" for v in md.modelVariables)},
          open(sys.argv[1], "w"))
PY
cat "$work/machine.json"; echo

step "FLC inputs and exact outputs (flc-eval)"
"$py" bench/flc_inputs.py resources/rulebase.json 10000 "$work/flc_inputs.csv"
"$target/release/flc-eval" -q resources/rulebase.json < "$work/flc_inputs.csv" > "$work/flc_exact.csv"

step "fuzzylite (C++), same inputs"
"$target/release/flc-eval" export resources/rulebase.json --to fll -o "$work/rulebase.fll"
g++ -O2 -std=c++11 -o "$work/flc_fuzzylite" bench/fuzzylite/flc_fuzzylite.cpp -lfuzzylite
"$work/flc_fuzzylite" "$work/rulebase.fll" "$work/flc_inputs.csv" "$work/fuzzylite_100.csv" 100 11 | tee "$work/fuzzylite_100.json"
"$work/flc_fuzzylite" "$work/rulebase.fll" "$work/flc_inputs.csv" "$work/fuzzylite_1000.csv" 1000 5 | tee "$work/fuzzylite_1000.json"

step "scikit-fuzzy, first 100 of the same inputs"
"$py" bench/skfuzzy_bench.py resources/rulebase.json "$work/flc_inputs.csv" "$work/flc_exact.csv" 100 1001 "$work/skfuzzy.json"
cat "$work/skfuzzy.json"; echo

step "criterion: FLC"
HT_FLC_INPUTS="$work/flc_inputs.csv" cargo bench --quiet -p fuzzy --bench flc

step "criterion: the packed FMU through its C ABI"
cargo bench --quiet --bench fmu 2>&1 | tee "$work/bench_fmu.log"

step "Step A B A B: this build against $base_commit"
HT_AB_FMUS="$root/target/fmu/HybridTransmission.fmu:$work/base.fmu" HT_AB_OUT="$work/step_ab.json" \
  cargo bench --quiet --bench step_ab

step "Step A B A B: the FMI 3.0 front-end against the FMI 2.0 one (the same build)"
HT_AB_FMUS="$root/target/fmu/fmi3/HybridTransmission.fmu:$root/target/fmu/HybridTransmission.fmu" \
  HT_AB_OUT="$work/step_fmi3.json" cargo bench --quiet --bench step_ab

step "Instructions per step (callgrind; independent of the machine's load): this build and $base_commit"
# fmi2DoStep + fmi2GetReal only (--toggle-collect), each FMU alone (A = B), 2 rounds.
ab_bin="$(cargo bench --no-run --bench step_ab --message-format=json 2>/dev/null \
  | "$py" -c 'import json,sys; print([m["executable"] for m in map(json.loads, sys.stdin) if m.get("target", {}).get("name") == "step_ab" and m.get("executable")][-1])')"
for which in new base; do
  fmu="$root/target/fmu/HybridTransmission.fmu"; [ "$which" = base ] && fmu="$work/base.fmu"
  HT_AB_FMUS="$fmu:$fmu" HT_AB_ROUNDS=2 HT_AB_OUT="$work/cg_$which.json" valgrind --tool=callgrind \
    --toggle-collect=fmi2DoStep --toggle-collect=fmi2GetReal --callgrind-out-file="$work/cg_$which.out" \
    "$ab_bin" > /dev/null 2> "$work/cg_$which.log"
done
"$py" - "$work" <<'PY'
import json, re, sys
from pathlib import Path
work = Path(sys.argv[1])
out = {}
for which in ("new", "base"):
    text = (work / f"cg_{which}.out").read_text()
    total = int(re.search(r"^(?:summary|totals): (\d+)", text, re.M).group(1))
    steps = 2 * json.loads((work / f"cg_{which}.json").read_text())["steps_each"]
    out[which] = total / steps
(work / "instructions.json").write_text(json.dumps(out))
print(out)
PY

step "Trajectories against $base_commit on every scenario"
"$py" bench/compare_trajectories.py target/fmu/HybridTransmission.fmu "$work/base.fmu" "$work/trajectories.json" \
  || echo "(trajectories differ beyond 1e-12 relative: see above)"

step "fmpy: 100 s drive, ours vs a trivial FMU"
"$py" bench/fmpy_bench.py target/fmu/HybridTransmission.fmu "$work/fmpy" "$work/fmpy.json"
cat "$work/fmpy.json"; echo

step "Table"
"$py" bench/report.py "$target/criterion" "$work" --write docs/PERFORMANCE.md
