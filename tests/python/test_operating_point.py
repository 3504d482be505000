"""linearize() of an OperatingPoint: a trim's own point gives the TrimPoint's linearization bit
for bit (linearize_trim is linearize_point of the trim's operating point), a point built from the
trim's dicts gives the same, and what needs a trim refuses an operating point by name."""

import numpy as np
import pytest

import heliwake


@pytest.fixture(scope="module")
def case(bo105):
    return heliwake.load_case(bo105)


@pytest.fixture(scope="module")
def trim40(case):
    t = heliwake.trim(case, 40, wake="all")
    assert t.converged
    return t


def test_the_trims_operating_point_linearizes_bitwise_as_the_trim(case, trim40):
    op = trim40.operating_point()
    assert isinstance(op, heliwake.OperatingPoint)
    assert np.array_equal(op.state_vector, trim40.state_vector)
    assert np.array_equal(op.controls_vector, trim40.controls_vector)
    assert list(op.activation) == [1.0] * 5
    assert op.density_kg_m3 == trim40.density_kg_m3
    a = heliwake.linearize(trim40)
    b = heliwake.linearize(op)
    for name in ("A", "B", "C", "D"):
        assert np.array_equal(getattr(a.reduced, name), getattr(b.reduced, name)), name
        assert np.array_equal(getattr(a.full, name), getattr(b.full, name)), name
    assert a.derivatives == b.derivatives
    assert b.trim_point is None and a.trim_point is not None
    # The same point written out by hand (state, controls and environment as dicts).
    c = heliwake.operating_point(case, trim40.state, trim40.controls,
                                 environment=trim40.environment, wake="all")
    assert c.state == trim40.state and c.environment["density_kg_m3"] == \
        trim40.environment["density_kg_m3"]
    assert np.array_equal(heliwake.linearize(c, method="central").reduced.A,
                          heliwake.linearize(trim40, method="central").reduced.A)


def test_an_off_trim_point_linearizes_and_what_needs_a_trim_says_so(case, trim40):
    state = dict(trim40.state)
    state["u"] += 2.0  # 2 m/s faster than the trim: a point the linearizer takes as given
    op = heliwake.operating_point(case, state, trim40.controls, environment=trim40.environment,
                                  wake="off")
    lin = heliwake.linearize(op)
    assert lin.reduced.A.shape == (8, 8)
    assert not np.array_equal(lin.reduced.A, heliwake.linearize(trim40).reduced.A)
    with pytest.raises(ValueError, match="to_json: needs a linearization of a TrimPoint"):
        lin.to_json()
    with pytest.raises(ValueError, match="doublet: needs a linearization of a TrimPoint"):
        heliwake.doublet(lin, "lon")
    with pytest.raises(ValueError, match="method: 'auto' needs a TrimPoint"):
        heliwake.linearize(op, method="auto")
    with pytest.raises(ValueError, match="point: .* is not a TrimPoint or an OperatingPoint"):
        heliwake.linearize("40 kt")
    with pytest.raises(ValueError, match="state"):
        heliwake.operating_point(case, [0.0] * 3, trim40.controls)


def test_the_earlier_keyword_and_non_finite_numbers(case, trim40):
    a = heliwake.linearize(trim_point=trim40)
    assert np.array_equal(a.reduced.A, heliwake.linearize(trim40).reduced.A)
    with pytest.raises(ValueError, match="give one of them"):
        heliwake.linearize(trim40, trim_point=trim40)
    # The documents write inf and NaN as strings (JSON has neither); the module gives floats.
    got = heliwake._non_finite({"a": "nan", "b": ["inf", 1.0, "-inf"], "c": "ht"})
    assert np.isnan(got["a"]) and got["b"][0] == float("inf") and got["b"][2] == float("-inf")
    assert got["c"] == "ht" and got["b"][1] == 1.0
