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
from rollover_core.batch import bump_batch, thesis_arrays
from rollover_core.rigid_unit import THESIS_STANDARD
from rollover_core.uncertainty import (
    DEFAULT_SAMPLES,
    NONE,
    SCRAMBLINGS,
    Tolerances,
    sample_count,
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
        assert result.p_rollover_standard_error == 0.0 == result.p_below_margin_standard_error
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
    assert heights.std() == pytest.approx(0.1 * 0.98648, rel=0.001)
    # Each scrambling on its own is a truncated normal of the tolerance too.
    for block in heights.reshape(SCRAMBLINGS, -1):
        assert block.std() == pytest.approx(0.1 * 0.98648, rel=0.01)
    np.testing.assert_array_equal(truncated_normal_samples(Tolerances(0.2), 100, 3),
                                  truncated_normal_samples(Tolerances(0.2), 100, 3))
    assert not np.array_equal(truncated_normal_samples(Tolerances(0.2), 100, 3),
                              truncated_normal_samples(Tolerances(0.2), 100, 4))


def test_a_sample_count_is_a_whole_number_of_points_per_scrambling():
    assert sample_count(DEFAULT_SAMPLES) == DEFAULT_SAMPLES == 16 * 256
    assert sample_count(2000) == 2000 and sample_count(1001) == 1008 and sample_count(1) == SCRAMBLINGS
    assert truncated_normal_samples(Tolerances(0.2), 1001, 3).shape == (4, 1008)
    with pytest.raises(InputError) as error:
        sample_count(0)
    assert error.value.field == "samples"


def test_kept_draws_cannot_be_changed_and_a_caller_gets_its_own():
    from rollover_core.uncertainty import _kept_draws

    kept = _kept_draws(5008, 11)
    assert _kept_draws(5008, 11) is kept
    with pytest.raises(ValueError):
        kept[0, 0] = 0.0
    first = truncated_normal_samples(Tolerances(0.2, 0.1), 5008, 11)
    first[:] = 0.0
    np.testing.assert_array_equal(truncated_normal_samples(Tolerances(0.2, 0.1), 5008, 11)[:2],
                                  kept[:2] * np.array([[0.1], [0.05]]))


def test_monte_carlo_agrees_with_the_exact_probability_for_the_cg_height_alone():
    dz, declared, tolerance = 0.1, 1.5, 0.3
    highest = critical_thesis_variable("rG_z", 0.2, 5.0, dz=dz)
    sigma = tolerance / 2.0
    z = (highest - declared) / sigma
    exact = (norm.cdf(3.0) - norm.cdf(z)) / (norm.cdf(3.0) - norm.cdf(-3.0))
    result = thesis_uncertainty({"dz": dz}, Tolerances(cg_height_m=tolerance), seed=11)
    assert 0.05 < exact < 0.5
    assert 0.0 < result.p_rollover_standard_error < math.sqrt(exact * (1.0 - exact) / 10_000)
    assert abs(result.p_rollover - exact) < 4.0 * result.p_rollover_standard_error
    assert result.p_below_margin >= result.p_rollover


def _plain_monte_carlo(declared, tolerances, samples, seed, margin_deg=5.0, chunk=250_000):
    """P(rollover) and P(margin below) from independent draws, redrawn beyond ±3σ."""
    rng = np.random.default_rng(seed)
    sigma = np.array(tolerances.values)[:, None] / 2.0
    rolls = below = 0
    for start in range(0, samples, chunk):
        draws = rng.standard_normal((4, min(chunk, samples - start)))
        while (outside := np.abs(draws) > 3.0).any():
            draws[outside] = rng.standard_normal(int(outside.sum()))
        offsets = draws * sigma
        out = bump_batch(**thesis_arrays(**{**THESIS_STANDARD, **declared,
                                            "rG_z": declared["rG_z"] + offsets[0],
                                            "Gdisp_x": declared["Gdisp_x"] + offsets[1],
                                            "rG_y": declared["rG_y"] + offsets[2],
                                            "load_m": THESIS_STANDARD["load_m"] * (1.0 + offsets[3])}))
        rolls += int(out["rollover"].sum())
        below += int((out["rollover"] | (90.0 - out["phi2_deg"] < margin_deg)).sum())
    return rolls / samples, below / samples


@pytest.mark.thorough
def test_the_probabilities_and_their_stated_errors_hold_against_a_million_plain_samples():
    """50 random cargos on the thesis' unit, each near its critical drop: the quasi-Monte
    Carlo estimate lies within five of its stated standard errors of 10⁶ independent
    samples, the stated errors are as large as the misses really are, and they are no
    wider than those of the 10 000 independent samples this replaced."""
    rng = np.random.default_rng(2024)
    reference_samples = 1_000_000
    z, ratios = [], []
    for _ in range(50):
        declared = {"rG_z": rng.uniform(1.1, 2.2), "Gdisp_x": rng.uniform(-0.05, 0.05), "rG_y": rng.uniform(0.5, 2.0),
                    "load_w": rng.uniform(1.5, 3.0)}
        declared["dz"] = critical_bump_height(thesis_unit(**declared)) * rng.uniform(0.8, 1.1)
        tolerances = Tolerances(cg_height_m=rng.uniform(0.05, 0.3), cg_lateral_m=rng.uniform(0.0, 0.1),
                                cg_along_m=rng.uniform(0.0, 0.5), mass_fraction=rng.uniform(0.0, 0.1))
        found = thesis_uncertainty(declared, tolerances, seed=int(rng.integers(1 << 31)))
        reference = _plain_monte_carlo(declared, tolerances, reference_samples, int(rng.integers(1 << 31)))
        for estimate, error, p in ((found.p_rollover, found.p_rollover_standard_error, reference[0]),
                                   (found.p_below_margin, found.p_below_margin_standard_error, reference[1])):
            combined = math.hypot(error, math.sqrt(p * (1.0 - p) / reference_samples))
            assert abs(estimate - p) <= 5.0 * combined + 1e-12
            if 0.01 < p < 0.99:
                z.append((estimate - p) / combined)
                ratios.append(error / math.sqrt(p * (1.0 - p) / 10_000))
    assert len(z) >= 60
    # Stated errors are honest: the misses are as large as they say, on the whole.
    assert 0.6 < math.sqrt(np.mean(np.square(z))) < 1.5
    # And no wider than 10 000 independent samples' binomial error.
    assert np.mean(ratios) < 0.8 and np.max(ratios) < 1.2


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
