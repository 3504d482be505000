"""pip install . in a virtual environment (scikit-build-core, pyproject.toml).

The isolated build fetches scikit-build-core and pybind11 from PyPI: where PyPI cannot be
reached the test is skipped, saying so (the build is then unverified on that machine). Where it
can, the test builds the whole library once (several minutes) and imports the installed module
outside the source tree.
"""

import os
import subprocess
import sys

import pytest

from conftest import ROOT


def pypi_reachable(pip, tmp):
    # One attempt with a 10 s connection timeout: pip's default five retries with back-off
    # spent 15-25 s of every test run on a machine without PyPI.
    r = subprocess.run([pip, "download", "--no-deps", "--quiet", "--retries", "0",
                        "--timeout", "10", "--dest", str(tmp), "scikit-build-core"],
                       capture_output=True, text=True, timeout=120)
    return r.returncode == 0, (r.stderr.strip().splitlines() or ["no output"])[-1]


def test_pip_install_in_a_venv(tmp_path):
    try:
        import venv  # noqa: F401  (Debian's python3-venv)
    except ImportError:
        pytest.skip("python3-venv is not installed")
    venv_dir = tmp_path / "venv"
    r = subprocess.run([sys.executable, "-m", "venv", str(venv_dir)], capture_output=True,
                       text=True)
    if r.returncode != 0:
        pytest.fail(f"python3 -m venv failed (python3-venv installed?): {r.stderr.strip()}")
    pip = str(venv_dir / "bin" / "pip")
    try:
        ok, why = pypi_reachable(pip, tmp_path / "dl")
    except (OSError, subprocess.TimeoutExpired) as e:
        ok, why = False, str(e)
    if not ok:
        pytest.skip(f"PyPI (scikit-build-core) unreachable, pip install . not verified here: {why}")
    r = subprocess.run([pip, "install", ROOT], capture_output=True, text=True, timeout=3600)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-4000:]
    r = subprocess.run([str(venv_dir / "bin" / "python"), "-c",
                        "import heliwake, sys; c = heliwake.load_case(sys.argv[1]); "
                        "print(heliwake.trim(c, 0).converged)",
                        os.path.join(ROOT, "cases", "bo105.json")],
                       capture_output=True, text=True, cwd=str(tmp_path), timeout=600)
    assert r.returncode == 0 and r.stdout.strip() == "True", r.stdout + r.stderr
