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

step "cargo clippy -D warnings"
cargo clippy --workspace --all-targets --quiet -- -D warnings

step "cargo doc (warnings are errors)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet

step "Rust tests"
cargo test --workspace --quiet 2>&1 | tail -n 200

step "Pack the FMU"
bash scripts/pack.sh

step "Python tests (fmpy, libcosim, scikit-fuzzy)"
HT_SKIP_PACK=1 "$PYTHON" -m pytest -q tests/python
