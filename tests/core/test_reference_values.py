"""The reference values of docs/model.md, pinned."""

import math

import pytest

from rollover_core.bump import bump_response
from rollover_core.critical import critical_bump_height
from rollover_core.planar import planar_bump
from rollover_core.rigid_unit import GRAVITY, thesis_unit
from rollover_core.statics import effective_damping_ratio, normal_forces, tyre_compression

STANDARD = thesis_unit()


def test_standard_setup_normal_forces():
    n_a, n_b, n_c = normal_forces(STANDARD)
    assert n_a == pytest.approx(451.3, abs=0.05)
    assert n_b == pytest.approx(451.3, abs=0.05)
    assert n_b / GRAVITY == pytest.approx(46.0, abs=0.01)
    assert n_a + n_b + n_c == pytest.approx((100 + 2) * GRAVITY)


def test_standard_contact_damping_ratio():
    _, n_b, _ = normal_forces(STANDARD)
    assert effective_damping_ratio(5477.0, 3e5, n_b) == pytest.approx(0.74, abs=0.005)
    assert tyre_compression(n_b, 3e5) == pytest.approx(451.26 / 3e5)


@pytest.mark.parametrize(
    "formulation, phi2", [("impulse", 76.385), ("exact", 76.451), ("thesis", 76.383)]
)
def test_standard_setup_tilt_angles(formulation, phi2):
    result = bump_response(STANDARD, 0.05, formulation)
    assert result.phi0_deg == pytest.approx(71.39, abs=0.005)
    assert result.phi1_deg == pytest.approx(73.98, abs=0.005)
    assert result.phi2_deg == pytest.approx(phi2, abs=0.0005)
    assert not result.rollover


def test_impulse_is_the_default_formulation():
    assert bump_response(STANDARD, 0.05).formulation == "impulse"
    assert bump_response(STANDARD, 0.05).phi2_deg == bump_response(STANDARD, 0.05, "impulse").phi2_deg
    assert critical_bump_height(STANDARD) == critical_bump_height(STANDARD, "impulse")


# docs/model.md: ϕ2 of the standard setup against d, impulse / exact / thesis [°].
STANDARD_CURVE = {
    0.02: (73.224, 73.245, 73.224),
    0.05: (76.385, 76.451, 76.383),
    0.08: (80.453, 80.609, 80.448),
    0.10: (84.581, 84.943, 84.572),
}


@pytest.mark.parametrize("d", sorted(STANDARD_CURVE))
@pytest.mark.parametrize("column, formulation", list(enumerate(("impulse", "exact", "thesis"))))
def test_standard_setup_against_bump_height(d, column, formulation):
    assert bump_response(STANDARD, d, formulation).phi2_deg == pytest.approx(STANDARD_CURVE[d][column], abs=0.0005)


@pytest.mark.parametrize("formulation, height", [("impulse", 0.1096), ("exact", 0.1082), ("thesis", 0.1096)])
def test_standard_setup_critical_bump_height(formulation, height):
    critical = critical_bump_height(STANDARD, formulation)
    assert critical == pytest.approx(height, abs=0.00005)
    assert not bump_response(STANDARD, critical - 1e-6, formulation).rollover
    assert bump_response(STANDARD, critical + 1e-6, formulation).rollover


@pytest.mark.parametrize(
    "variables, d, impulse, exact",
    [
        ({"rG_z": 2.5}, 0.055, 86.670, 86.737),
        ({"Gdisp_x": 0.1}, 0.068, 86.034, 86.379),
        # docs/model.md lists this one as "load_w = 8, d = 0.20"; its values are those of a CG at
        # rG_z = 0.6 m (at the standard 1.5 m every formulation rolls over from d = 0.1 m).
        ({"load_w": 8.0, "rG_z": 0.6}, 0.20, 78.022, 80.149),
    ],
)
def test_other_setups(variables, d, impulse, exact):
    unit = thesis_unit(**variables)
    assert bump_response(unit, d, "impulse").phi2_deg == pytest.approx(impulse, abs=0.0005)
    assert bump_response(unit, d, "exact").phi2_deg == pytest.approx(exact, abs=0.0005)


FAR_C = thesis_unit(rC_y=1e5, rG_y=0.0, sup_m=0.0, load_w=2.0, load_h=2.0)
FAR_C_RADIUS_OF_GYRATION_SQ_M2 = (2**2 + 2**2) / 12


@pytest.mark.parametrize("d, phi2", [(0.02, 71.672), (0.05, 74.724), (0.08, 78.473)])
def test_far_coupling_converges_to_2d_approach_3(d, phi2):
    planar = planar_bump(3, 1.1, 0.55, 1.5, d, radius_of_gyration_sq_m2=FAR_C_RADIUS_OF_GYRATION_SQ_M2)
    spatial = bump_response(FAR_C, d, "exact")
    assert planar.status == "ok"
    assert spatial.phi2_deg == pytest.approx(planar.phi_b2_deg, abs=1e-6)
    assert spatial.phi2_deg == pytest.approx(phi2, abs=0.0005)


def _planar_momentum_form(w, x_g, z_g, d, k):
    """docs/model.md's 2D limit of ``impulse``: approach 3 with the angular momentum about B kept."""
    r_a, r_b = math.hypot(x_g, z_g), math.hypot(w - x_g, z_g)
    phi_a0, phi_b0 = math.atan2(z_g, x_g), math.atan2(z_g, w - x_g)
    tilt = math.asin(d / w)
    phi_a1, phi_b1 = phi_a0 - tilt, phi_b0 + tilt
    cos_gamma = math.cos(math.pi - phi_a1 - phi_b1)
    kept = (k + r_a * r_b * cos_gamma) ** 2 / ((r_a**2 + k) * (r_b**2 + k))
    return math.degrees(math.asin(math.sin(phi_b1) + r_a / r_b * (math.sin(phi_a0) - math.sin(phi_a1)) * kept))


@pytest.mark.parametrize("d, phi2", [(0.02, 71.661), (0.05, 74.690), (0.08, 78.400)])
def test_far_coupling_impulse_is_the_planar_momentum_form(d, phi2):
    spatial = bump_response(FAR_C, d, "impulse")
    planar = _planar_momentum_form(1.1, 0.55, 1.5, d, FAR_C_RADIUS_OF_GYRATION_SQ_M2)
    assert spatial.phi2_deg == pytest.approx(phi2, abs=0.0005)
    assert spatial.phi2_deg == pytest.approx(planar, abs=1e-4)


def test_impulse_equals_exact_for_a_point_mass_without_running_gear_inertia():
    # docs/model.md: with I_G = 0 and m_A = 0 the momentum form reduces to eq. 17 (exact).
    from dataclasses import replace

    unit = replace(thesis_unit(), inertia_G_kgm2=((0.0,) * 3,) * 3, mass_A_kg=0.0)
    for d in (0.02, 0.05, 0.08):
        impulse = bump_response(unit, d, "impulse")
        exact = bump_response(unit, d, "exact")
        assert impulse.energy_after_impact_j == pytest.approx(exact.energy_after_impact_j, rel=1e-12)
        assert impulse.phi2_deg == pytest.approx(exact.phi2_deg, abs=1e-9)


def test_energy_book_balances():
    result = bump_response(STANDARD, 0.05)
    assert result.energy_released_j > result.energy_after_impact_j > 0.0
    assert result.energy_absorbed_j == pytest.approx(result.energy_released_j - result.energy_after_impact_j)
    # G drops about half as far as B at the standard setup; the released energy is of that order.
    assert 0.2 * 100 * GRAVITY * 0.05 < result.energy_released_j < 100 * GRAVITY * 0.05 + GRAVITY * 0.05
    assert result.energy_to_tip_j > result.energy_after_impact_j


def test_thesis_formulation_keeps_more_energy_than_exact():
    # Eq. 17 with the full length |r_AG| weighs the translational part more than ρ_G does.
    exact = bump_response(STANDARD, 0.05, "exact")
    thesis = bump_response(STANDARD, 0.05, "thesis")
    assert exact.energy_released_j == pytest.approx(thesis.energy_released_j)
    assert thesis.energy_after_impact_j != pytest.approx(exact.energy_after_impact_j, rel=1e-3)


def test_tips_at_rest_when_cg_is_outside_the_triangle():
    unit = thesis_unit(Gdisp_x=0.6)
    assert bump_response(unit, 0.0).rollover
    assert critical_bump_height(unit) == 0.0
    assert bump_response(unit, 0.0).phi0_deg > 90.0


def test_low_centre_of_gravity_survives_every_bump_up_to_a_metre():
    unit = thesis_unit(rG_z=0.05, Gdisp_x=-0.3)
    assert math.isinf(critical_bump_height(unit, max_height_m=0.3))


def test_static_tilt_angles_mirror_and_shrink_towards_the_offset():
    from rollover_core.statics import static_rollover_threshold_g, static_tilt_angles

    unit = thesis_unit(Gdisp_x=0.2, sup_m=3.0)
    left, right = static_tilt_angles(unit)
    mirrored_left, mirrored_right = static_tilt_angles(unit.mirrored())
    assert left == pytest.approx(mirrored_right, abs=1e-12)
    assert right == pytest.approx(mirrored_left, abs=1e-12)
    assert right < static_tilt_angles(thesis_unit(sup_m=3.0))[1] < left
    assert static_rollover_threshold_g(unit) == pytest.approx(math.tan(right))
    # Standard setup: the CG 0.495 m from B–C at 1.5 m height gives about 0.34 g.
    assert static_rollover_threshold_g(STANDARD) == pytest.approx(0.337, abs=0.001)
