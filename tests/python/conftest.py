"""Shared fixtures: the packed FMU, built once per test session."""
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU = ROOT / "target" / "fmu" / "HybridTransmission.fmu"


def build_fmu() -> pathlib.Path:
    """Packs the FMU unless HT_SKIP_PACK is set (scripts/test.sh packs it just before)."""
    if not (os.environ.get("HT_SKIP_PACK") and FMU.exists()):
        subprocess.run(["cargo", "run", "--quiet", "--release", "-p", "fmu-pack"], cwd=ROOT, check=True)
    return FMU


@pytest.fixture(scope="session")
def fmu_path() -> str:
    return str(build_fmu())
