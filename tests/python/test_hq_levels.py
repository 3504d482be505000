"""heliwake.hq_levels and heliwake.study(hq_boundaries=...) (issue 23, deliverable 4).

The boundaries are the synthetic test charts of tests/reports/hq_boundaries_synthetic.json (made-up
polygons, not ADS-33E-PRF). A study through Python with the option is the CLI's, byte for byte,
and hq_levels gives every row of its handling_qualities.csv the Level the study wrote.
"""

import csv
import json
import math
import os

import pytest

import heliwake
from conftest import ROOT, run_cli

SYNTHETIC = os.path.join(ROOT, "tests", "reports", "hq_boundaries_synthetic.json")


def folder(path):
    out = {}
    for d, _, names in os.walk(path):
        for n in names:
            p = os.path.join(d, n)
            with open(p, "rb") as f:
                out[os.path.relpath(p, path)] = f.read()
    return out


def point_of(row):
    """The hq_levels point of one handling_qualities.csv row."""
    common = {"task_class": row["task_class"], "speed_kt": float(row["speed_kt"])}
    if row["criterion"] == "bandwidth":
        return {"axis": row["axis"], "omega_bw_rad_s": float(row["omega_bw_rad_s"] or "nan"),
                "phase_delay_s": float(row["phase_delay_s"] or "nan"), **common}
    return {"mode": row["mode"], "damping": float(row["damping"]),
            "wn_rad_s": float(row["wn_rad_s"]), **common}


def test_study_with_boundaries_is_the_clis_and_hq_levels_agrees(cli, bo105, tmp_path):
    run_cli(cli, "study", bo105, "--speeds", "0,40", "--configs", "off", "--bode-points", "11",
            "--quiet", "--no-figures", "--hq-boundaries", SYNTHETIC,
            "--out", str(tmp_path / "cli"))
    out = heliwake.study(bo105, str(tmp_path / "py"), speeds=[0, 40], configs=["off"],
                         bode_points=11, figures=False, hq_boundaries=SYNTHETIC)
    assert out["exit_code"] == 0
    a, b = folder(tmp_path / "cli"), folder(tmp_path / "py")
    a.pop("timing.json")
    b.pop("timing.json")
    assert sorted(a) == sorted(b)
    assert [k for k in a if a[k] != b[k]] == []

    with open(tmp_path / "py" / "handling_qualities.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert rows
    with open(SYNTHETIC) as f:
        doc = json.load(f)
    for boundaries in (SYNTHETIC, doc):  # a file path or the same document as a dict
        got = heliwake.hq_levels(boundaries, [point_of(r) for r in rows])
        assert len(got) == len(rows)
        for r, g in zip(rows, got):
            assert (g["chart"] or "") == r["chart"], r
            assert ("" if g["level"] is None else str(g["level"])) == r["level"], r
    # The points fall in several Levels (the synthetic charts are drawn so): not a vacuous check.
    assert {r["level"] for r in rows} >= {"1", "2"}


def test_hq_levels_by_hand_and_bad_arguments():
    with open(SYNTHETIC) as f:
        doc = json.load(f)
    # synthetic_pitch_low_speed: Level 1 an L shape [3, 10] x [0, 0.1] u [3, 5] x [0.1, 0.3],
    # Level 2 [1, 10] x [0, 0.4], outside Level 3; for 0 <= V < 30 kt.
    p = {"axis": "pitch", "task_class": "synthetic_tracking", "speed_kt": 10.0}
    got = heliwake.hq_levels(doc, [
        {**p, "omega_bw_rad_s": 4.0, "phase_delay_s": 0.2},    # in the L's upright: 1
        {**p, "omega_bw_rad_s": 8.0, "phase_delay_s": 0.2},    # in the L's notch: 2
        {**p, "omega_bw_rad_s": 0.5, "phase_delay_s": 0.2},    # outside: the chart's 3
        {**p, "omega_bw_rad_s": 5.0, "phase_delay_s": 0.3},    # on the L's corner: 1
        {**p, "omega_bw_rad_s": math.nan, "phase_delay_s": 0.1},  # undefined bandwidth
        {**p, "task_class": "no_such_class", "omega_bw_rad_s": 4.0, "phase_delay_s": 0.2},
    ])
    assert [g["level"] for g in got] == [1, 2, 3, 1, None, None]
    assert [g["chart"] for g in got][:5] == ["synthetic_pitch_low_speed"] * 5
    assert got[5]["chart"] is None

    with pytest.raises(ValueError, match=r"^points\[0\]: give either"):
        heliwake.hq_levels(doc, [{"task_class": "x", "speed_kt": 0, "damping": 0.1,
                                  "wn_rad_s": 1.0}])
    with pytest.raises(ValueError, match=r"^points\[0\]\.phase_delay_s: missing"):
        heliwake.hq_levels(doc, [{**p, "omega_bw_rad_s": 4.0}])
    with pytest.raises(ValueError, match=r"^points\[0\]\.speed_kt: 'fast' is not a number"):
        heliwake.hq_levels(doc, [{**p, "speed_kt": "fast", "omega_bw_rad_s": 4.0,
                                  "phase_delay_s": 0.1}])
    with pytest.raises(ValueError, match=r"^boundaries:"):
        heliwake.hq_levels(42, [])
    with pytest.raises(ValueError, match=r"^hq_boundaries:"):
        heliwake.study(os.path.join(ROOT, "cases", "bo105.json"), "/nonexistent/x",
                       hq_boundaries=3)
    bad = dict(doc)
    bad["charts"] = [dict(doc["charts"][0], polygons=[{"level": 4, "vertices": [[0, 0], [1, 0],
                                                                               [1, 1], [0, 0]]}])]
    with pytest.raises(heliwake.CaseError) as e:
        heliwake.hq_levels(bad, [])
    assert any("level" in m for m in e.value.messages)
