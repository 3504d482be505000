"""Fixtures of the heliwake Python tests (tests/python; docs/python.md).

Run from the repository: `python3 -m pytest tests/python` with PYTHONPATH=build/release/python
(CTest's python.pytest sets it, and HELIWAKE_CLI to the heliwake binary they compare with).
"""

import os
import subprocess

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("HELIWAKE_CLI", os.path.join(ROOT, "build", "release", "app", "heliwake"))
    if not os.access(path, os.X_OK):
        pytest.fail(f"the heliwake binary is needed ({path}; set HELIWAKE_CLI)")
    return path


@pytest.fixture(scope="session")
def bo105():
    return os.path.join(ROOT, "cases", "bo105.json")


def run_cli(cli, *args, check=True, cwd=None):
    r = subprocess.run([cli, *args], capture_output=True, text=True, cwd=cwd)
    if check and r.returncode != 0:
        raise AssertionError(f"heliwake {' '.join(args)}: exit {r.returncode}\n{r.stderr}")
    return r
