"""The drop in MuJoCo against the project's simulation and the analytic model
(docs/validation.md): the static loads and the rest tilt read from the engine, three
cases of the matrix and its cargo of items on its converged settings, the diagnostic model
that takes a case apart, and the document's freshness."""

import math
import re
from pathlib import Path

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from rollover_core.bump import bump_response  # noqa: E402
from rollover_core.conditions import effective_field  # noqa: E402
from rollover_core.errors import InputError  # noqa: E402
from rollover_core.items import CargoItem  # noqa: E402
from rollover_core.simulation import dynamics  # noqa: E402
from rollover_core.statics import normal_forces  # noqa: E402
from rollover_core.unit import Cargo, TrailerType, assemble_unit  # noqa: E402
from rollover_core.validation import (  # noqa: E402
    STANDARD,
    STIFF,
    DropCase,
    EngineSettings,
    compare,
    engine_version,
    mujoco_drop,
    physics_hash,
    physics_sources,
)
from rollover_core.validation.compare import (  # noqa: E402
    IMPULSE_TOLERANCE_DEG,
    SIMULATION_TOLERANCE_DEG,
)
from rollover_core.validation.diagnosis import rigid_unit_with_tyre_law  # noqa: E402
from rollover_core.validation.engine import prepared  # noqa: E402

from tests.core.test_items import CRADLE, YACHT  # noqa: E402
from tests.core.test_overhang_and_loads import BOAT, GENERATOR, HOUCON_40  # noqa: E402

DOCUMENT = Path(__file__).resolve().parents[2] / "docs" / "validation.md"

# The seeded catalogue's figures (migrations 0002 and 0003).
CIMIC_62 = TrailerType(
    name="CIMIC Rolltrailer 62'/90T", pivot_track_m=1.2, pivot_height_m=0.35, pivot_from_rear_m=2.0,
    coupling_ahead_of_pivots_m=13.5, coupling_height_above_pivots_m=0.0, deck_height_m=0.8,
    platform_length_m=18.9, platform_width_m=2.6, tare_mass_kg=10000.0, running_gear_set_mass_kg=1000.0,
    swl_kg=90000.0, axle_oscillation_limit_deg=11.0, side_overhang_limit_m=1.0, rear_overhang_limit_m=1.0,
    front_overhang_limit_m=0.5, running_gear_set_capacity_kg=30000.0, coupling_capacity_kg=60000.0,
)
MACHINE = Cargo(mass_kg=25000.0, length_m=5.0, width_m=2.5, height_m=4.0, cg_lateral_offset_m=0.0,
                cg_from_rear_m=4.0, cg_height_above_deck_m=2.2)
HEEL = math.radians(2.0)
# The yacht on its cradle: the keel 0.4 m above the deck.
YACHT_ON_CRADLE = Cargo.of_items([CRADLE, YACHT])


@pytest.mark.parametrize("heel, slope", [(0.0, 0.0), (HEEL, 0.0), (-HEEL, math.radians(5.0))])
def test_the_engine_holds_the_unit_on_the_static_loads_of_the_statics(heel, slope):
    # MuJoCo's own gravity moment about C, balanced at A and B, is eq. 37-41 under the field.
    case = DropCase(HOUCON_40, GENERATOR, 0.0, heel_rad=heel, slope_rad=slope)
    _, _, n_a, n_b = prepared(case, STANDARD.settings)
    expected_a, expected_b, _ = normal_forces(assemble_unit(HOUCON_40, GENERATOR), effective_field(heel, slope))
    np.testing.assert_allclose(case.field, effective_field(heel, slope), rtol=1e-12)
    assert (n_a, n_b) == pytest.approx((expected_a, expected_b), rel=1e-9)


def test_at_rest_the_unit_stays_at_the_analytic_rest_tilt():
    unit = assemble_unit(CIMIC_62, MACHINE)
    result = mujoco_drop(DropCase(CIMIC_62, MACHINE, 0.0), STANDARD.settings, run_length_s=0.3)
    phi0 = bump_response(unit, 0.0).phi0_deg
    assert math.degrees(result.phi_rad[0]) == pytest.approx(phi0, abs=1e-9)
    assert np.degrees(np.abs(result.phi_rad - result.phi_rad[0])).max() < 1e-3
    assert not result.rollover


def test_items_of_one_box_split_in_two_are_the_same_unit():
    # Two halves side by side: MuJoCo composes the same inertia about C, so the same drop.
    halves = [Cargo(**{**vars(GENERATOR), "mass_kg": 30000.0, "width_m": 1.25, "cg_lateral_offset_m": side * 0.625})
              for side in (-1.0, 1.0)]
    whole = mujoco_drop(DropCase(HOUCON_40, GENERATOR, 0.03), STANDARD.settings, run_length_s=1.2)
    split = mujoco_drop(DropCase(HOUCON_40, halves, 0.03), STANDARD.settings, run_length_s=1.2)
    assert split.phi2_deg == pytest.approx(whole.phi2_deg, abs=1e-6)


MEASURED_YACHT = Cargo.of_items([CRADLE, CargoItem(**{**vars(YACHT), "inertia_roll_kgm2": 40000.0,
                                                       "inertia_yaw_kgm2": 190000.0})])


@pytest.mark.parametrize("cargo", [YACHT_ON_CRADLE, MEASURED_YACHT], ids=["homogeneous", "measured roll and yaw"])
def test_mujoco_composes_the_items_it_gets_one_by_one_into_our_combined_cargo(cargo):
    # Each item a body of its own: MuJoCo's subtree mass and centre of gravity of the cargo
    # bodies are the combined ones of Cargo.of_items, which MuJoCo is never given.
    model, data, _, _ = prepared(DropCase(HOUCON_40, cargo, 0.0), STANDARD.settings)
    bodies = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"cargo_{i}") for i in range(2)]
    assert -1 not in bodies and mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "cargo_2") == -1
    masses = model.body_mass[bodies]
    centre = (masses[:, None] * data.xipos[bodies]).sum(axis=0) / masses.sum()
    platform = data.xipos[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "platform")]
    deck_z = HOUCON_40.deck_height_m - HOUCON_40.pivot_height_m
    assert masses.sum() == pytest.approx(YACHT_ON_CRADLE.mass_kg, rel=1e-12)
    assert centre[2] - deck_z == pytest.approx(YACHT_ON_CRADLE.cg_height_above_deck_m, abs=1e-12)
    assert centre[2] - deck_z == pytest.approx((2000.0 * 0.3 + 18000.0 * 2.0) / 20000.0, abs=1e-12)
    assert centre[1] - platform[1] == pytest.approx(6.1 - HOUCON_40.platform_length_m / 2.0, abs=1e-12)
    # And the inertia about C MuJoCo composes (its mass matrix of the ball joint at rest) is
    # the one our side builds from the combined items by the parallel-axis theorem.
    unit = assemble_unit(HOUCON_40, cargo)
    ours = dynamics.inertia_about(unit.r_C_m, [(unit.mass_A_kg, (0.0, 0.0, 0.0)), (unit.mass_B_kg, unit.r_B_m),
                                               (unit.mass_G_kg, unit.r_G_m)], unit.inertia_G_kgm2)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    np.testing.assert_allclose(full[:3, :3], ours, rtol=1e-9, atol=1e-6 * np.abs(ours).max())
    assert abs(ours[1][2]) > 1e4  # a product of inertia that the check sees


def test_a_cargo_of_items_scaled_away_from_its_items_is_refused():
    scaled = Cargo(**{**vars(YACHT_ON_CRADLE), "mass_kg": 22000.0})
    with pytest.raises(InputError) as error:
        mujoco_drop(DropCase(HOUCON_40, scaled, 0.02), STANDARD.settings, run_length_s=0.01)
    assert error.value.field == "cargo"


def test_a_pad_too_light_for_the_time_step_is_refused():
    with pytest.raises(InputError) as error:
        mujoco_drop(DropCase(HOUCON_40, GENERATOR, 0.05), EngineSettings(timestep_s=1e-4, pad_mass_kg=5.0))
    assert error.value.field == "pad_mass_kg"


# Three cases of the matrix on its settings (converged, see docs/validation.md).
@pytest.mark.parametrize("trailer, cargo, drop, heel", [(HOUCON_40, GENERATOR, 0.02, 0.0),
                                                        (CIMIC_62, MACHINE, 0.02, HEEL)])
def test_mujoco_agrees_with_the_simulation_on_standard_tyres(trailer, cargo, drop, heel):
    result = compare(trailer, cargo, drop, STANDARD, heel_rad=heel, run_length_s=1.5)
    assert not result.mujoco_rollover and not result.simulation_rollover
    assert abs(result.mujoco_minus_simulation) <= SIMULATION_TOLERANCE_DEG[STANDARD.name]
    # The tyres give way: both well apart from the rigid impulse, so the check could fail.
    assert abs(result.mujoco_minus_impulse) > 0.05


def test_mujoco_agrees_with_impulse_on_stiff_tyres():
    result = compare(HOUCON_40, BOAT, 0.05, STIFF, run_length_s=1.5)
    assert not result.mujoco_rollover
    assert abs(result.mujoco_minus_impulse) <= IMPULSE_TOLERANCE_DEG
    assert abs(result.mujoco_minus_simulation) <= SIMULATION_TOLERANCE_DEG[STIFF.name]
    # exact is another formulation, measurably apart: the tolerance separates them.
    assert abs(result.mujoco_deg - result.exact_deg) > 0.1


def test_mujoco_agrees_on_the_yacht_on_its_cradle_made_of_two_items():
    # The matrix's cargo of items: MuJoCo builds the two items, our side their combination.
    standard = compare(HOUCON_40, YACHT_ON_CRADLE, 0.05, STANDARD, run_length_s=1.5)
    assert not standard.mujoco_rollover and not standard.simulation_rollover
    assert abs(standard.mujoco_minus_simulation) <= SIMULATION_TOLERANCE_DEG[STANDARD.name]
    assert abs(standard.mujoco_minus_impulse) > 0.1
    stiff = compare(HOUCON_40, YACHT_ON_CRADLE, 0.05, STIFF, run_length_s=1.5)
    assert not stiff.mujoco_rollover
    assert abs(stiff.mujoco_minus_impulse) <= IMPULSE_TOLERANCE_DEG
    assert abs(stiff.mujoco_minus_simulation) <= SIMULATION_TOLERANCE_DEG[STIFF.name]


def test_mujocos_rigid_unit_under_the_simulations_tyre_law_is_the_simulation():
    # The diagnostic model that takes the cases outside apart: without pads and MuJoCo's
    # contact, with eq. 27-31 at the pivots, MuJoCo's rigid unit gives the simulation's
    # drop; rolling along the heading instead of eq. 30's body axis does not.
    case = DropCase(HOUCON_40, GENERATOR, 0.05)
    law = STANDARD.law(HOUCON_40)
    ours = compare(HOUCON_40, GENERATOR, 0.05, STANDARD, run_length_s=1.2).simulation_deg
    body = rigid_unit_with_tyre_law(case, law, "body", timestep_s=5e-5, run_length_s=1.2)
    heading = rigid_unit_with_tyre_law(case, law, "heading", timestep_s=5e-5, run_length_s=1.2)
    assert body == pytest.approx(ours, abs=0.006)
    assert heading - body > 0.008


def test_the_validation_document_is_as_new_as_the_physics():
    text = DOCUMENT.read_text(encoding="utf-8")
    recorded = re.search(r"Physics sources hash: `([0-9a-f]{64})`", text)
    assert recorded, "docs/validation.md records no physics hash"
    assert recorded.group(1) == physics_hash(), (
        "the physics changed since docs/validation.md was written: run `make validate`")
    assert f"MuJoCo {engine_version()}" in text


def test_the_covered_sources_are_the_model_not_the_service():
    sources = physics_sources()
    for needed in ("rollover_core/unit.py", "rollover_core/bump.py", "rollover_core/conditions.py",
                   "rollover_core/statics.py", "rollover_core/simulation/run.py",
                   "rollover_core/simulation/dynamics.py", "rollover_core/validation/engine.py"):
        assert needed in sources
    assert not [s for s in sources if not s.startswith("rollover_core/")]
    assert "rollover_core/assessment.py" not in sources and "rollover_core/cli.py" not in sources


def test_the_report_cites_the_engine_version_the_document_was_made_with():
    report = (DOCUMENT.parents[1] / "app" / "words.py").read_text(encoding="utf-8")
    cited = re.search(r"validated against MuJoCo (\d+\.\d+), [^<]*see docs/validation\.md", report)
    made_with = re.search(r"Engine: MuJoCo (\d+\.\d+)", DOCUMENT.read_text(encoding="utf-8"))
    assert cited and made_with and cited.group(1) == made_with.group(1)
