"""The README and the docs are true to the repository: the generated tables match their sources,
the README's examples run as printed, and every relative link points to a file that exists."""
import ast
import os
import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
K_SUN, K_RING = 39 / 110, 71 / 110


def code_blocks(lang: str) -> list:
    return re.findall(rf"^```{lang}\n(.*?)^```", README.read_text(), re.S | re.M)


def test_generated_tables_are_current():
    """README.md and every docs/ page the generator writes (scripts/readme_tables.py TARGETS)."""
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "readme_tables.py"), "--check"],
                       cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_the_two_setup_commands_come_first():
    first = code_blocks("sh")[0]
    commands = [line.split("#")[0].strip() for line in first.splitlines() if line.strip()]
    assert commands == ["bash scripts/demo.sh", "bash scripts/test.sh"], first
    assert (ROOT / "scripts" / "demo.sh").is_file() and (ROOT / "scripts" / "test.sh").is_file()
    assert (ROOT / ".ci" / "run").read_text().rstrip().endswith("exec bash scripts/test.sh")


@pytest.fixture()
def workdir(fmu_path, tmp_path):
    """A directory where the README's relative paths resolve (target/fmu/…, scenarios/…), so
    the examples run exactly as printed without writing into the repository."""
    for name in ("target", "scenarios"):
        (tmp_path / name).symlink_to(ROOT / name, target_is_directory=True)
    return tmp_path


def run_python(code: str, cwd: pathlib.Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], cwd=cwd, capture_output=True, text=True,
                          timeout=600)


def test_fmpy_example_runs(workdir):
    block = next(b for b in code_blocks("python") if "simulate_fmu" in b)
    check = ("\nimport numpy as _np\n"
             "_w = result['wheel_speed']\n"
             "_g = K_RING * result['motor_speed'] + K_SUN * result['engine_speed']\n"
             "assert _w.max() > 0.1, _w.max()\n"
             "assert _np.max(_np.abs(_w - _g)) < 1e-12\n")
    r = run_python(f"K_SUN, K_RING = {K_SUN!r}, {K_RING!r}\n" + block + check, workdir)
    assert r.returncode == 0, r.stderr[-3000:]


def test_fmpy_command_line_example_runs(workdir):
    block = next(b for b in code_blocks("sh") if b.startswith("fmpy simulate"))
    env = dict(os.environ, PATH=os.path.dirname(sys.executable) + os.pathsep + os.environ["PATH"])
    r = subprocess.run(["bash", "-euc", block], cwd=workdir, env=env, capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    out = re.search(r"--output-file (\S+)", block).group(1)
    rows = (workdir / out).read_text().splitlines()
    assert rows[0].startswith('"time"') and len(rows) > 1000, rows[:2]


def test_libcosim_example_runs(workdir):
    """libcosim may end the process on an FMU error, so the example runs in a child process."""
    block = next(b for b in code_blocks("python") if "libcosimpy" in b)
    r = run_python(block, workdir)
    assert r.returncode == 0, r.stderr[-3000:]
    # libcosim's own log lines also start with "[" (a time stamp); the example prints a list
    printed = [line for line in r.stdout.splitlines() if re.fullmatch(r"\[[-+0-9.e, ]+\]", line)]
    assert printed, r.stdout[-3000:]
    engine, motor, wheel = ast.literal_eval(printed[-1])
    assert wheel > 0.1, (engine, motor, wheel)
    assert abs(wheel - (K_RING * motor + K_SUN * engine)) < 1e-12


def test_vehicle_system_example_runs(workdir):
    """The vehicle system's libcosim example: the robot drives the hill route."""
    (workdir / "systems").symlink_to(ROOT / "systems", target_is_directory=True)
    assert (ROOT / "systems" / "VehicleDrive.ssp").is_file(), "scripts/pack.sh writes the SSP"
    block = next(b for b in code_blocks("python") if "from_ssp_file" in b)
    r = run_python(block, workdir)
    assert r.returncode == 0, r.stderr[-3000:]
    printed = [line for line in r.stdout.splitlines() if re.fullmatch(r"\[[-+0-9.e, ]+\]", line)]
    assert printed, r.stdout[-3000:]
    speed, position = ast.literal_eval(printed[-1])
    # over the hill, short of the route's 90 m, no faster than the vehicle's top speed (1.2 m/s)
    assert 60.0 < position < 90.0 and 0.0 <= speed < 1.2, (speed, position)


DOCS = [README, ROOT / "ARCHITECTURE.md", ROOT / "scenarios" / "README.md",
        ROOT / "fuzzy" / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


@pytest.mark.parametrize("page", DOCS, ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_resolve(page):
    text = page.read_text()
    assert "../shared" not in text, f"{page.name} points outside the repository (../shared)"
    broken = []
    for target in re.findall(r"\]\(([^)\s]+)\)", text):
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            continue
        path = (page.parent / target.split("#")[0]).resolve()
        if not path.exists():
            broken.append(target)
    assert not broken, f"{page.relative_to(ROOT)}: links to missing files {broken}"
