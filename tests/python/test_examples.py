"""The examples in examples/python run (few speeds, to stay quick) and produce their outputs."""

import os
import subprocess
import sys

import pytest

from conftest import ROOT

EXAMPLES = os.path.join(ROOT, "examples", "python")


def run(script, *args):
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, os.path.join(EXAMPLES, script), *args],
                       capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


def test_tail_area_sweep(tmp_path):
    out = run("tail_area_sweep.py", "--fractions", "0.5,1,1.5", "--speed", "60",
              "--out", str(tmp_path))
    png = tmp_path / "tail_area_sweep.png"
    assert png.stat().st_size > 1000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    csv = (tmp_path / "tail_area_sweep.csv").read_text()
    assert "3 tail areas" in out
    table = csv.split("area_m2,M_w\n")[1].split()
    area, mw = zip(*[(float(x), float(y)) for x, y in (r.split(",") for r in table)])
    # Independent expectation: the tail's share of M_w is its quasi-steady lift slope times its
    # area times its arm (nose-down pitching moment for a positive w), so M_w falls linearly with
    # the area; the trim moves a little with the area, hence 2 % on the second difference.
    d1, d2 = mw[1] - mw[0], mw[2] - mw[1]
    assert d1 < 0 and d2 < 0
    assert abs(d2 - d1) < 0.02 * abs(d1)


def test_control_interop():
    out = run("control_interop.py", "--speed", "40")
    assert "FAILED" not in out
    assert "python-control" in out or "scipy" in out
    assert out.count(" ok") == 3


def test_table2_comparison(tmp_path):
    out = run("table2_comparison.py", "--speeds", "40", "--configs", "ht,all",
              "--out", str(tmp_path))
    lines = (tmp_path / "table2.csv").read_text().splitlines()
    assert lines[0].startswith("speed_kt,config,mode") and len(lines) == 3
    assert "| 40 | ht |" in out and "| 40 | all |" in out
