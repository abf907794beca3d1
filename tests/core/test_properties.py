"""Properties of the 3D analytic model over valid ranges (hypothesis)."""

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from rollover_core.bump import bump_response
from rollover_core.rigid_unit import thesis_unit

RANGES = {
    "dz": (0.0, 0.25),
    "rG_z": (0.3, 4.0),
    "rG_y": (0.0, 5.0),
    "Gdisp_x": (-0.35, 0.35),
    "wheelbase_w": (0.8, 2.0),
    "rC_y": (6.0, 20.0),
    "load_w": (0.5, 8.0),
    "sup_m": (0.0, 5.0),
}


def setups():
    return st.fixed_dictionaries({name: st.floats(lo, hi) for name, (lo, hi) in RANGES.items()})


def phi2(variables, formulation="impulse"):
    dz = variables["dz"]
    unit = thesis_unit(**{k: v for k, v in variables.items() if k != "dz"})
    return bump_response(unit, dz, formulation).phi2_deg


MONOTONIC = [
    (formulation, name, direction)
    for formulation in ("impulse", "exact", "thesis")
    for name, direction in (("dz", 1), ("rG_z", 1), ("rG_y", 1), ("Gdisp_x", 1), ("wheelbase_w", -1))
    # The printed eq. 15–17 count the along-axis length of r_AG as lever arm, so moving G
    # forward wrongly adds inertia: see the test below.
    if (formulation, name) != ("thesis", "rG_y")
]


@pytest.mark.parametrize("formulation, name, direction", MONOTONIC)
@settings(max_examples=60, deadline=None)
@given(setup=setups(), fraction=st.floats(0.0, 1.0), step=st.floats(1e-4, 1.0))
def test_phi2_is_monotonic(name, direction, formulation, setup, fraction, step):
    lo, hi = RANGES[name]
    low = lo + fraction * (hi - lo)
    high = min(hi, low + step * (hi - lo))
    assume(high > low)
    if name == "rG_y":
        # G near the coupling drops little in rotation 0–1, and ϕ2 falls again: moving G
        # forward raises ϕ2 only over the rear part of the trailer.
        assume(high <= setup["rC_y"] / 3.0)
    before = phi2({**setup, name: low}, formulation)
    after = phi2({**setup, name: high}, formulation)
    assert direction * (after - before) >= -1e-9


@settings(max_examples=80, deadline=None)
@given(setup=setups(), factor=st.floats(1e-3, 1e4))
def test_scaling_every_mass_changes_nothing(setup, factor):
    dz = setup.pop("dz")
    unit = thesis_unit(**setup)
    base = bump_response(unit, dz)
    scaled = bump_response(unit.scaled_masses(factor), dz)
    assert scaled.phi2_deg == pytest.approx(base.phi2_deg, abs=1e-9)
    assert scaled.rollover == base.rollover
    assert scaled.energy_after_impact_j == pytest.approx(base.energy_after_impact_j * factor, rel=1e-9)


@settings(max_examples=80, deadline=None)
@given(setup=setups())
def test_mirrored_unit_with_the_bump_on_the_other_side_gives_the_same_phi2(setup):
    dz = setup.pop("dz")
    offset = setup.pop("Gdisp_x")
    right = bump_response(thesis_unit(**setup, Gdisp_x=offset), dz)
    # Mirroring the unit puts the offset on the other side; dropping the ground under A of
    # the original is dropping it under B of the mirror.
    left_of_mirror = bump_response(thesis_unit(**setup, Gdisp_x=-offset).mirrored(), dz)
    assert left_of_mirror.phi2_deg == pytest.approx(right.phi2_deg, abs=1e-9)


@settings(max_examples=150, deadline=None)
@given(setup=setups())
def test_the_momentum_conserving_impact_always_absorbs_energy(setup):
    # docs/model.md: by Cauchy–Schwarz, E_1 ≤ the kinetic energy just before the impact.
    dz = setup.pop("dz")
    assume(dz > 1e-4)
    result = bump_response(thesis_unit(**setup), dz, "impulse")
    # A G left of A–C (unstable at rest towards A) rises as B drops: no impact to speak of.
    assume(result.phi1_deg < 90.0 and result.energy_released_j > 0.0)
    assert 0.0 <= result.energy_after_impact_j <= result.energy_released_j * (1 + 1e-12)
    assert result.energy_absorbed_j >= -1e-12 * result.energy_released_j


def test_thesis_formulation_is_not_monotonic_in_rG_y():
    """A finding, not a wish: the printed form lets ϕ2 fall as G moves towards C."""
    exact = [phi2({"dz": 0.25, "rG_z": 0.5, "rG_y": y}, "exact") for y in (0.3, 1.0)]
    thesis = [phi2({"dz": 0.25, "rG_z": 0.5, "rG_y": y}, "thesis") for y in (0.3, 1.0)]
    assert exact[1] > exact[0] + 1.0
    assert thesis[1] < thesis[0] - 1.0
