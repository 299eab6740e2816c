#!/usr/bin/env bash
# The whole test suite: formatting, lints, docs, Rust tests, the packed FMU, and the Python
# tests through fmpy/libcosim. Installs its own Python dependencies into .venv.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
step() { printf '\n==> %s\n' "$*"; }

step "Python environment (.venv)"
bash scripts/venv.sh
export PYTHON="$root/.venv/bin/python"

step "cargo fmt --check"
cargo fmt --all -- --check
cargo fmt --manifest-path fuzz/Cargo.toml -- --check

step "cargo clippy -D warnings"
cargo clippy --workspace --all-targets --quiet -- -D warnings

step "cargo doc (warnings are errors)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet

step "Rust tests"
cargo test --workspace --quiet 2>&1 | tail -n 200

step "Long run: 1 h simulated at 1 ms (release)"
cargo test --release --quiet --test long_run -- --nocapture 2>&1 | tail -n 20

step "valgrind memcheck: C-ABI tests and a C importer"
bash scripts/valgrind.sh

step "Fuzzing: replay the corpora, then 60 s per target (cargo-fuzz, ASan)"
bash scripts/fuzz.sh 60

step "Pack the FMU"
bash scripts/pack.sh

step "Benchmarks run once each (criterion --test; timings: scripts/bench.sh)"
cargo bench --quiet -p fuzzy --bench flc -- --test
cargo bench --quiet --bench fmu -- --test

step "Debian packages of the cross-checks (fuzzylite, the C++ reference FLC)"
bash scripts/apt-install.sh fuzzylite libfuzzylite-dev g++

step "Python tests (fmpy, libcosim, scikit-fuzzy, fuzzylite)"
HT_SKIP_PACK=1 "$PYTHON" -m pytest -q tests/python
