"""Results equal to the CLI's files, bitwise: trim.csv/trim.json, the linearization document,
the eval document; shapes, names and units of what the module returns."""

import json
import math

import numpy as np
import pytest

import heliwake
from conftest import run_cli


@pytest.fixture(scope="module")
def case(bo105):
    return heliwake.load_case(bo105)


def test_trim_files_are_the_clis(cli, bo105, case, tmp_path):
    run_cli(cli, "trim", bo105, "--speeds", "0,40", "--wake", "ht,vf", "--climb-deg", "2",
            "--out", str(tmp_path / "cli"))
    points = heliwake.trim_sweep(case, [0, 40], wake=["ht", "vf"], climb_deg=2)
    heliwake.write_trim(points, str(tmp_path / "py"))
    for name in ("trim.csv", "trim.json"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    p = points[1]
    assert p.converged and p.status and p.config == "ht+vf"
    assert p.state_vector.shape == (22,) and p.controls_vector.shape == (4,)
    assert list(p.state) == list(heliwake.STATE_NAMES) and len(p.state_units) == 22
    assert list(p.controls) == ["theta0", "theta1s", "theta1c", "theta0_tr"]
    assert p.control_units == ("rad",) * 4
    # The trim's airspeed: 40 kt in m/s (the knot is 1852/3600 m/s exactly).
    assert p.airspeed_m_s == pytest.approx(40 * 1852 / 3600, rel=1e-15)
    assert p.scaled_residual < 1e-6
    # trim.json's numbers parse back to the very doubles the TrimPoint holds.
    doc = json.loads((tmp_path / "cli" / "trim.json").read_text())
    pts = doc["points"]
    states = pts[1]["state"]
    assert [states[n] for n in heliwake.STATE_NAMES] == p.state_vector.tolist()


def test_wake_dict_and_list_agree(case):
    a = heliwake.trim(case, 20, wake={"ht": 1.0, "vf": 1.0})
    b = heliwake.trim(case, 20, wake="ht,vf")
    assert a.config == b.config == "ht+vf"
    assert np.array_equal(a.state_vector, b.state_vector)
    half = heliwake.trim(case, 20, wake={"ht": 0.5})
    assert half.converged and half.config == "ht=0.5"
    assert half.activation[0] == 0.5


def matrix(j):
    return np.array(j, dtype=float)


def test_linearization_is_the_clis(cli, bo105, case, tmp_path):
    out = tmp_path / "lin.json"
    run_cli(cli, "linearize", bo105, "--speed", "10", "--wake", "ht", "--out", str(out))
    t = heliwake.trim(case, 10, wake="ht", from_hover=True)
    assert t.continuation_kt == [0.0, 10.0]
    lin = heliwake.linearize(t)
    assert lin.to_json() == out.read_text()
    doc = json.loads(out.read_text())
    for key, m in (("full_model", lin.full), ("reduced_model", lin.reduced)):
        jm = doc[key]
        for name in ("A", "B", "C", "D"):
            assert np.array_equal(getattr(m, name), matrix(jm[name])), (key, name)
        assert list(m.states) == jm["state_names"]
        assert list(m.state_units) == jm["state_units"]
        assert list(m.inputs) == jm["input_names"] and list(m.outputs) == jm["output_names"]
    r = lin.reduced
    assert r.A.shape == (8, 8) and r.B.shape == (8, 4) and r.C.shape == (8, 8)
    assert list(r.states) == ["phi", "theta", "p", "q", "r", "u", "v", "w"]
    assert list(r.inputs) == ["theta0", "theta1s", "theta1c", "theta0_tr"]
    assert list(r.state_units) == ["rad", "rad", "rad/s", "rad/s", "rad/s", "m/s", "m/s", "m/s"]
    assert lin.full.A.shape == (18, 18)
    names = [d[0] for d in lin.derivatives]
    assert "M_w" in names and "X_u" in names


def test_eval_is_the_clis(cli, bo105, case, tmp_path):
    run_cli(cli, "trim", bo105, "--speeds", "30", "--wake", "all", "--out", str(tmp_path))
    r = run_cli(cli, "eval", bo105, "--point", str(tmp_path / "trim.json"))
    doc = json.loads(r.stdout)
    t = heliwake.trim(case, 30, wake="all")
    got = heliwake.evaluate(case, t.state, t.controls, environment=t.environment, wake="all")
    for key in ("case", "point"):
        doc.pop(key)
    assert got == doc
    # Trim: every body-axis acceleration vanishes (to the trim tolerance).
    xd = got["state_derivative"]
    assert max(abs(xd[k]) for k in ("u_dot", "v_dot", "w_dot", "p_dot", "q_dot", "r_dot")) < 1e-6


def test_modes_and_frequency_response(case):
    t = heliwake.trim(case, 40)
    lin = heliwake.linearize(t)
    ms = heliwake.modes(lin.reduced)
    assert len(ms) == 8
    ev = np.sort_complex(np.array([m["eigenvalue"] for m in ms]))
    assert np.allclose(ev, np.sort_complex(np.linalg.eigvals(lin.reduced.A)), rtol=1e-9,
                       atol=1e-12)
    labels = {m["label"] for m in ms}
    assert "phugoid" in labels
    for m in ms:
        assert m["wn_rad_s"] == pytest.approx(abs(m["eigenvalue"]), rel=1e-12)
    # Frequency response against C (jwI - A)^-1 B + D by numpy (an independent dense solve).
    omega = np.array([0.1, 1.0, 10.0])
    h = heliwake.frequency_response(lin.full, omega)
    assert h.shape == (3, 18, 4) and h.dtype == complex
    A, B, C, D = lin.full.A, lin.full.B, lin.full.C, lin.full.D
    for i, w in enumerate(omega):
        ref = C @ np.linalg.solve(1j * w * np.eye(18) - A, B) + D
        assert np.allclose(h[i], ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())
    tracked = heliwake.modes([lin.reduced, lin.reduced])
    assert [m["branch"] for m in tracked[0]] == [m["branch"] for m in tracked[1]]


def test_known_second_order_system():
    # x'' + 2 zeta wn x' + wn^2 x = u: poles -zeta wn +- j wn sqrt(1 - zeta^2), H(0) = 1/wn^2.
    wn, zeta = 2.0, 0.3
    m = heliwake.LinearModel.from_matrices([[0, 1], [-wn * wn, -2 * zeta * wn]], [[0], [1]],
                                           C=[[1, 0]])
    ms = heliwake.modes(m)
    assert all(x["wn_rad_s"] == pytest.approx(wn, rel=1e-12) for x in ms)
    assert all(x["damping"] == pytest.approx(zeta, rel=1e-12) for x in ms)
    h = heliwake.frequency_response(m, [0.0, wn])
    assert h[0, 0, 0] == pytest.approx(1 / wn**2, rel=1e-12)
    assert h[1, 0, 0] == pytest.approx(1 / (2j * zeta * wn * wn), rel=1e-12)


def test_doublet_shapes(case):
    lin = heliwake.linearize(heliwake.trim(case, 40))
    d = heliwake.doublet(lin, input="lon", duration_s=3.0, dt_s=0.05, nonlinear=True)
    assert d["outputs"] == ["p", "q", "r", "w", "phi", "theta", "u", "v"]
    assert d["t"].shape == (61,) and d["linear"].shape == (61, 8)
    assert d["nonlinear_ok"] and d["nonlinear"].shape == (61, 8)
    # Before the doublet starts (t < 1 s) both stay at trim.
    assert np.all(np.abs(d["linear"][d["t"] < 1.0]) == 0.0)
    assert np.max(np.abs(d["nonlinear"][d["t"] < 1.0])) < 1e-6
    assert d["normalised_rms_error"].shape == (8,)
    assert math.isfinite(d["normalised_rms_error"][1])


def test_to_control(case):
    control = pytest.importorskip("control")
    lin = heliwake.linearize(heliwake.trim(case, 40))
    s = lin.reduced.to_control()
    assert np.array_equal(s.A, lin.reduced.A)
    assert isinstance(s, control.StateSpace)


def test_to_control_without_python_control(monkeypatch):
    import builtins
    real = builtins.__import__

    def no_control(name, *a, **k):
        if name == "control":
            raise ImportError("No module named 'control'")
        return real(name, *a, **k)

    monkeypatch.setattr(builtins, "__import__", no_control)
    m = heliwake.LinearModel.from_matrices(np.eye(2) * -1.0, np.ones((2, 1)))
    with pytest.raises(ImportError, match="python-control"):
        m.to_control()
