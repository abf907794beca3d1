"""CG uncertainty: worst case over the tolerance box and Monte Carlo probabilities."""

import json
import math

import numpy as np
import pytest
from scipy.stats import norm

from rollover_core.batch import critical_thesis_variable
from rollover_core.bump import bump_response
from rollover_core.cli import main
from rollover_core.critical import critical_bump_height
from rollover_core.errors import InputError
from rollover_core.rigid_unit import thesis_unit
from rollover_core.uncertainty import (
    NONE,
    Tolerances,
    search_points,
    thesis_uncertainty,
    truncated_normal_samples,
)


def test_zero_tolerances_give_the_declared_result_and_a_certain_probability():
    for dz, rolls in ((0.05, False), (0.12, True)):
        result = thesis_uncertainty({"dz": dz}, NONE)
        assert result.worst_offsets == (0.0, 0.0, 0.0, 0.0)
        assert result.worst_phi2_deg == pytest.approx(bump_response(thesis_unit(), dz).phi2_deg, abs=1e-9)
        assert result.worst_rollover is rolls
        assert result.p_rollover == float(rolls) and result.p_below_margin == float(rolls)
        assert result.worst_critical_bump_height_m == pytest.approx(critical_bump_height(thesis_unit()), abs=1e-8)
    # 4.9° of margin is below the required 5°: certain, without any sampling spread.
    margin = thesis_uncertainty({"dz": 0.1}, NONE, safety_margin_deg=5.5)
    assert margin.p_rollover == 0.0 and margin.p_below_margin == 1.0


def test_the_search_covers_nominal_axes_and_corners():
    points = search_points(Tolerances(0.2, 0.05, 0.25, 0.03))
    assert points.shape == (4, 25)
    assert np.all(points[:, 0] == 0.0)
    corners = points[:, 9:]
    assert np.all(np.abs(corners) == np.array([[0.2], [0.05], [0.25], [0.03]]))
    assert len({tuple(c) for c in corners.T}) == 16


def test_the_worst_case_is_the_highest_cg_offset_toward_the_bump():
    result = thesis_uncertainty({"dz": 0.05}, Tolerances(cg_height_m=0.2, cg_lateral_m=0.05))
    height, lateral, _, _ = result.worst_offsets
    assert height == 0.2 and lateral == 0.05
    assert result.worst_phi2_deg == pytest.approx(
        bump_response(thesis_unit(rG_z=1.7, Gdisp_x=0.05), 0.05).phi2_deg, abs=1e-9)
    assert result.worst_critical_bump_height_m == pytest.approx(
        critical_bump_height(thesis_unit(rG_z=1.7, Gdisp_x=0.05)), abs=1e-8)


def test_samples_are_a_truncated_normal_with_the_tolerance_as_two_sigma():
    offsets = truncated_normal_samples(Tolerances(cg_height_m=0.2), 200_000, 7)
    heights = offsets[0]
    assert np.all(offsets[1:] == 0.0)
    assert np.max(np.abs(heights)) <= 0.3
    # The standard deviation of a normal truncated at ±3σ is 0.9865 σ.
    assert heights.std() == pytest.approx(0.1 * 0.98648, rel=0.01)
    np.testing.assert_array_equal(truncated_normal_samples(Tolerances(0.2), 100, 3),
                                  truncated_normal_samples(Tolerances(0.2), 100, 3))


def test_kept_draws_are_the_draws_themselves_and_cannot_be_changed():
    from rollover_core.uncertainty import _kept_draws, _standard_draws

    kept = _kept_draws(5000, 11)
    np.testing.assert_array_equal(kept, _standard_draws(5000, 11))
    assert _kept_draws(5000, 11) is kept
    with pytest.raises(ValueError):
        kept[0, 0] = 0.0
    # What a caller gets is its own: changing it leaves the next caller's samples as drawn.
    first = truncated_normal_samples(Tolerances(0.2, 0.1), 5000, 11)
    first[:] = 0.0
    np.testing.assert_array_equal(truncated_normal_samples(Tolerances(0.2, 0.1), 5000, 11)[:2],
                                  kept[:2] * np.array([[0.1], [0.05]]))


def test_monte_carlo_agrees_with_the_exact_probability_for_the_cg_height_alone():
    dz, declared, tolerance = 0.1, 1.5, 0.3
    highest = critical_thesis_variable("rG_z", 0.2, 5.0, dz=dz)
    sigma = tolerance / 2.0
    z = (highest - declared) / sigma
    exact = (norm.cdf(3.0) - norm.cdf(z)) / (norm.cdf(3.0) - norm.cdf(-3.0))
    result = thesis_uncertainty({"dz": dz}, Tolerances(cg_height_m=tolerance), samples=20_000, seed=11)
    standard_error = math.sqrt(exact * (1.0 - exact) / result.samples)
    assert 0.05 < exact < 0.5
    assert abs(result.p_rollover - exact) < 4.0 * standard_error
    assert result.p_below_margin >= result.p_rollover


@pytest.mark.parametrize("kwargs, field", [({"cg_height_m": -0.1}, "cg_height_m"), ({"mass_fraction": 0.7}, "mass_fraction")])
def test_bad_tolerances_are_refused(kwargs, field):
    with pytest.raises(InputError) as error:
        Tolerances(**kwargs)
    assert error.value.field == field


def test_command_line(capsys):
    code = main(["uncertainty", "dz=0.1", "tol_rG_z=0.2", "tol_Gdisp_x=0.05", "--samples", "2000", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0
    assert set(data) == {"worst_phi2_deg", "worst_rollover", "worst_critical_dz_m", "p_rollover", "p_below_margin",
                         "samples", "seed", "safety_margin_deg"}
    assert data["samples"] == 2000 and data["worst_rollover"] is True and 0.0 < data["p_rollover"] < 1.0
    assert main(["uncertainty", "tol_rG_z=-1"]) == 2
    assert "tol_rG_z" in capsys.readouterr().err
