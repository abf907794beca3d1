import pytest

from rollover_core.errors import InputError
from rollover_core.planar import planar_bump


def test_energy_conserved_has_g_back_at_its_height():
    # Approach 1: G ends as high above the dropped B as it stood above the ground at rest.
    result = planar_bump(1, 1.1, 0.55, 1.5, 0.05)
    import math
    r_b = math.hypot(0.55, 1.5)
    assert math.sin(math.radians(result.phi_b2_deg)) * r_b == pytest.approx(1.5 + 0.05)


def test_approaches_order_energy_above_distributed_above_perfect_damping():
    one, two, three = (planar_bump(k, 1.1, 0.55, 1.5, 0.05, 8 / 12).phi_b2_deg for k in (1, 2, 3))
    assert one > three > two


def test_approach_3_without_inertia_is_approach_2():
    assert planar_bump(3, 1.1, 0.55, 1.5, 0.05, 0.0).phi_b2_deg == pytest.approx(
        planar_bump(2, 1.1, 0.55, 1.5, 0.05).phi_b2_deg)


def test_rotation_01_angle():
    result = planar_bump(2, 1.1, 0.55, 1.5, 0.05)
    import math
    assert result.phi_b1_deg - result.phi_b0_deg == pytest.approx(math.degrees(math.asin(0.05 / 1.1)))


def test_approach_2_excludes_an_obtuse_angle_at_g():
    # A low G makes ∠AGB obtuse (cos γ < 0), where the thesis does not derive approach 2.
    result = planar_bump(2, 1.1, 0.55, 0.2, 0.05)
    assert result.status == "excluded" and result.phi_b2_deg is None


def test_rollover_is_reported_not_a_number():
    result = planar_bump(1, 1.1, 0.55, 1.5, 0.5)
    assert result.status == "rollover" and result.phi_b2_deg is None


@pytest.mark.parametrize("args, field", [
    ((4, 1.1, 0.55, 1.5, 0.05), "approach"),
    ((1, 0.0, 0.55, 1.5, 0.05), "wheelbase_w"),
    ((1, 1.1, 1.2, 1.5, 0.05), "x_G"),
    ((1, 1.1, 0.55, -1.0, 0.05), "z_G"),
    ((1, 1.1, 0.55, 1.5, -0.05), "dz"),
    ((1, 1.1, 0.55, 1.5, float("nan")), "dz"),
])
def test_planar_validation(args, field):
    with pytest.raises(InputError) as error:
        planar_bump(*args)
    assert error.value.field == field


def test_negative_radius_of_gyration_is_refused():
    with pytest.raises(InputError) as error:
        planar_bump(3, 1.1, 0.55, 1.5, 0.05, -1.0)
    assert error.value.field == "radius_of_gyration_sq_m2"
