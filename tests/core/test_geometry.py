import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from rollover_core.geometry import (ARRAY, SCALAR, delta_theta, delta_theta_components, delta_theta_cos_sin,
                                    height_reserve, rodrigues_matrix, rotate, unit)

finite = st.floats(-5.0, 5.0, allow_nan=False)
vectors = st.tuples(finite, finite, finite).map(np.array)
axes = vectors.filter(lambda v: np.linalg.norm(v) > 1e-3).map(lambda v: v / np.linalg.norm(v))


def test_rodrigues_quarter_turn_about_z():
    r = rodrigues_matrix([0.0, 0.0, 2.0], np.pi / 2)
    np.testing.assert_allclose(r @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-15)


def test_rodrigues_rejects_zero_axis():
    with pytest.raises(ValueError, match="axis"):
        rodrigues_matrix([0.0, 0.0, 0.0], 1.0)


@given(axes, vectors, st.floats(-np.pi, np.pi))
def test_rotate_equals_rodrigues_matrix_and_keeps_length(axis, r, angle):
    matrix = rodrigues_matrix(axis, angle)
    np.testing.assert_allclose(matrix @ matrix.T, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(rotate(r, axis, angle), matrix @ r, atol=1e-12)


@given(axes, vectors, st.floats(-1.0, 1.0))
@settings(max_examples=300)
def test_delta_theta_reaches_the_height_or_reports_none(axis, r, dz):
    theta = delta_theta(axis, r, dz)
    reserve = height_reserve(axis, r)
    radius = np.hypot(r[2] - axis[2] * axis @ r, axis[0] * r[1] - axis[1] * r[0])
    reachable = -(2 * radius - reserve) - 1e-12 <= dz <= reserve + 1e-12
    if np.isnan(theta):
        assert not reachable or abs(dz - reserve) < 1e-9 or abs(dz + 2 * radius - reserve) < 1e-9
    else:
        assert rotate(r, axis, theta)[2] == pytest.approx(r[2] + dz, abs=1e-9)


def test_delta_theta_zero_rise_is_no_turn():
    assert delta_theta(unit(np.array([0.0, 1.0, 0.0])), np.array([0.5, 0.0, 1.0]), 0.0) == pytest.approx(0.0)


def test_delta_theta_rise_turns_towards_the_top():
    axis = np.array([0.0, 1.0, 0.0])
    r = np.array([1.0, 0.0, 0.0])  # lying flat; the top is a quarter turn away
    theta = delta_theta(axis, r, 0.5)
    assert rotate(r, axis, theta)[2] == pytest.approx(0.5)
    assert abs(theta) == pytest.approx(np.arcsin(0.5))


def test_delta_theta_without_solution_is_nan():
    axis = np.array([0.0, 1.0, 0.0])
    assert np.isnan(delta_theta(axis, np.array([1.0, 0.0, 0.0]), 1.5))


def test_delta_theta_works_on_batches():
    axis = np.tile(np.array([[0.0], [1.0], [0.0]]), (1, 3))
    r = np.tile(np.array([[1.0], [0.0], [0.0]]), (1, 3))
    theta = delta_theta(axis, r, np.array([0.1, 0.5, 2.0]))
    assert np.isfinite(theta[:2]).all() and np.isnan(theta[2])


@given(axes, vectors, st.floats(-1.0, 1.0))
@settings(max_examples=300)
def test_the_cosine_and_sine_of_delta_theta_without_the_angle(axis, r, dz):
    # Floats and arrays alike: what turning by Δθ takes, NaN where Δθ is.
    # The height changes as r turns (not so about a vertical axis, or for r along the axis).
    assume(np.hypot(r[2] - axis[2] * axis @ r, axis[0] * r[1] - axis[1] * r[0]) > 1e-6)
    theta = delta_theta_components(*map(float, axis), *map(float, r), float(dz), SCALAR)
    cos_sin = delta_theta_cos_sin(*map(float, axis), *map(float, r), float(dz), SCALAR)
    with np.errstate(invalid="ignore", divide="ignore"):
        cos_sin_array = delta_theta_cos_sin(*axis[:, None], *r[:, None], np.array([dz]), ARRAY)
    # A quarter turn whose direction only the sign of a zero picks (r across the axis with
    # no horizontal part) rises by dz either way: both answers are right.
    assume(math.isnan(theta) or abs(axis[0] * r[1] - axis[1] * r[0]) > 1e-9
           or not math.isclose(abs(math.sin(theta)), 1.0, abs_tol=1e-9))
    if math.isnan(theta):
        assert all(math.isnan(c) for c in cos_sin) and np.isnan(cos_sin_array).all()
    else:
        assert cos_sin == pytest.approx((math.cos(theta), math.sin(theta)), abs=1e-9)
        np.testing.assert_allclose(np.ravel(cos_sin_array), cos_sin, rtol=1e-12, atol=1e-15)
