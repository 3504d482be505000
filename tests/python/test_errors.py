"""Errors: CaseError as the CLI's message, ValueError naming the bad argument."""

import json
import os

import numpy as np
import pytest

import heliwake
from conftest import run_cli


def bad_case_text(bo105):
    doc = json.load(open(bo105))
    doc["main_rotor"]["radius_m"] = -1.0
    doc["mass"]["not_a_field"] = 3
    return json.dumps(doc, indent=2)


def test_case_error_is_the_cli_message(cli, bo105, tmp_path):
    path = tmp_path / "bad.json"
    path.write_text(bad_case_text(bo105))
    r = run_cli(cli, "check", str(path), check=False)
    assert r.returncode == 2
    with pytest.raises(heliwake.CaseError) as e:
        heliwake.load_case(str(path))
    # The CLI prints "error: " + the message + "\n".
    assert "error: " + str(e.value) + "\n" == r.stderr
    assert len(e.value.messages) >= 2
    assert "\n".join(e.value.messages) in str(e.value)
    assert any("radius_m" in m for m in e.value.messages)
    assert any("not_a_field" in m for m in e.value.messages)
    assert isinstance(e.value, ValueError)


def test_case_error_from_text_names_the_given_name(bo105):
    with pytest.raises(heliwake.CaseError) as e:
        heliwake.load_case_text(bad_case_text(bo105), name="my case")
    assert all(m.startswith("my case: ") for m in e.value.messages)
    with pytest.raises(heliwake.CaseError) as e:
        heliwake.load_case_text("{not json", name="t")
    assert "invalid JSON" in str(e.value)


def test_missing_file(tmp_path):
    with pytest.raises(heliwake.CaseError) as e:
        heliwake.load_case(str(tmp_path / "nope.json"))
    assert "cannot read" in str(e.value)


def test_case_view_is_read_only(bo105):
    c = heliwake.load_case(bo105)
    assert c.data["main_rotor"]["radius_m"] == json.load(open(bo105))["main_rotor"]["radius_m"]
    with pytest.raises(TypeError):
        c.data["main_rotor"]["radius_m"] = 1.0
    assert c.name == "bo105" and c.path == bo105
    assert c.rotor_radius_m == c.data["main_rotor"]["radius_m"]


@pytest.fixture(scope="module")
def case(bo105):
    return heliwake.load_case(bo105)


@pytest.mark.parametrize("kwargs, name", [
    ({"speed_kt": -1.0}, "speed_kt"),
    ({"speed_kt": float("nan")}, "speed_kt"),
    ({"speed_kt": 500.0}, "speed_kt"),
    ({"speed_kt": "fast"}, "speed_kt"),
    ({"speed_kt": 0.0, "wake": "xx"}, "wake"),
    ({"speed_kt": 0.0, "wake": ["ht", "ht"]}, "wake"),
    ({"speed_kt": 0.0, "wake": {"fin": 1.0}}, "wake"),
    ({"speed_kt": 0.0, "wake": {"ht": 2.0}}, "wake"),
    ({"speed_kt": 0.0, "wake": 3}, "wake"),
    ({"speed_kt": 0.0, "climb_deg": 40.0}, "climb_deg"),
    ({"speed_kt": 0.0, "altitude_m": 1e5}, "altitude_m"),
])
def test_bad_trim_arguments(case, kwargs, name):
    with pytest.raises(ValueError) as e:
        heliwake.trim(case, **kwargs)
    assert str(e.value).startswith(name)


def test_bad_sweep_and_array_arguments(case):
    with pytest.raises(ValueError, match="^speeds"):
        heliwake.trim_sweep(case, [[0, 10]])
    with pytest.raises(ValueError, match="^speeds"):
        heliwake.trim_sweep(case, [10, 0])  # not increasing, as the CLI's --speeds
    with pytest.raises(ValueError, match="^state"):
        heliwake.evaluate(case, np.zeros(21), np.zeros(4))
    with pytest.raises(ValueError, match="^controls"):
        heliwake.evaluate(case, np.zeros(22), np.zeros((2, 2)))
    with pytest.raises(ValueError, match="^state"):
        heliwake.evaluate(case, {"u": 1.0}, np.zeros(4))
    with pytest.raises(ValueError, match="^environment"):
        heliwake.evaluate(case, np.zeros(22), np.zeros(4), environment={"wind": 1})
    m = heliwake.LinearModel.from_matrices(np.diag([-1.0, -2.0]), np.ones((2, 1)))
    with pytest.raises(ValueError, match="^omega"):
        heliwake.frequency_response(m, np.ones((2, 2)))
    with pytest.raises(ValueError, match="^omega"):
        heliwake.frequency_response(m, [1.0, float("inf")])
    with pytest.raises(ValueError, match="^model"):
        heliwake.frequency_response("A", [1.0])
    with pytest.raises(ValueError, match="^A"):
        heliwake.LinearModel.from_matrices(np.ones((2, 3)), np.ones((2, 1)))
    with pytest.raises(ValueError, match="^B"):
        heliwake.LinearModel.from_matrices(np.eye(2), np.ones((3, 1)))
    with pytest.raises(ValueError, match="^point"):
        heliwake.linearize("x")
    with pytest.raises(ValueError, match="^configs"):
        heliwake.study(case, "/nonexistent/x", configs="off,xx")
    with pytest.raises(ValueError, match="^jobs"):
        heliwake.study(case, "/nonexistent/x", jobs=0)
    with pytest.raises(ValueError, match="^speeds"):
        heliwake.study(case, "/nonexistent/x", speeds=[-5])


def test_failed_trim_cannot_be_linearized(case):
    # 400 kt is far beyond the Bo105's envelope: the trim fails (a result, not an exception).
    t = heliwake.trim(case, 400.0)
    assert not t.converged and t.message
    with pytest.raises(ValueError, match="^trim_point: the trim did not converge"):
        heliwake.linearize(t)
    with pytest.raises(ValueError, match="^method"):
        heliwake.linearize(t, method="forward")
    with pytest.raises(ValueError, match="^linearization"):
        heliwake.doublet(None, input="stick")
    with pytest.raises(ValueError, match="^input"):
        heliwake._control_index("input", "stick")
