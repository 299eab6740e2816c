#!/usr/bin/env bash
# Builds the FMU library (release) and packs target/fmu/HybridTransmission.fmu.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
cargo run --quiet --release -p fmu-pack
