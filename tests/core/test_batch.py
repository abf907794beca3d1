import numpy as np
import pytest

from rollover_core.batch import bump_batch, critical_bump_heights, critical_thesis_variable, thesis_arrays
from rollover_core.bump import bump_response
from rollover_core.critical import critical_bump_height
from rollover_core.errors import InputError
from rollover_core.rigid_unit import thesis_unit


def random_setups(n, seed=1):
    rng = np.random.default_rng(seed)
    return {
        "rG_z": rng.uniform(0.3, 3.5, n),
        "rG_y": rng.uniform(0.0, 4.0, n),
        "Gdisp_x": rng.uniform(-0.3, 0.3, n),
        "wheelbase_w": rng.uniform(0.9, 1.6, n),
        "rC_y": rng.uniform(8.0, 16.0, n),
        "rC_z": rng.uniform(-0.3, 0.5, n),
        "load_w": rng.uniform(0.5, 6.0, n),
        "sup_m": rng.uniform(0.0, 3.0, n),
        "dz": rng.uniform(0.0, 0.2, n),
    }


@pytest.mark.parametrize("formulation", ["impulse", "exact", "thesis"])
def test_batch_agrees_with_the_scalar_path(formulation, monkeypatch):
    monkeypatch.setattr("rollover_core.batch.CHUNK", 7)  # several chunks, one ragged
    setups = random_setups(40)
    batch = bump_batch(**thesis_arrays(**setups), formulation=formulation)
    assert batch["rollover"].any() and not batch["rollover"].all()
    for i in range(40):
        one = {k: float(v[i]) for k, v in setups.items()}
        scalar = bump_response(thesis_unit(**one), one["dz"], formulation)
        for key in ("phi0_deg", "phi1_deg", "phi2_deg"):
            assert abs(batch[key][i] - getattr(scalar, key)) < 1e-9
        assert batch["rollover"][i] == scalar.rollover
        assert batch["energy_after_impact_j"][i] == pytest.approx(scalar.energy_after_impact_j, rel=1e-12)


def test_batch_broadcasts_shared_values():
    out = bump_batch(**thesis_arrays(dz=np.linspace(0.0, 0.1, 5)))
    assert out["phi2_deg"].shape == (5,)
    assert np.all(np.diff(out["phi2_deg"]) > 0)


def test_batch_critical_heights_agree_with_scalar(monkeypatch):
    monkeypatch.setattr("rollover_core.batch.CHUNK", 5)
    setups = random_setups(12, seed=3)
    setups.pop("dz")
    batch = critical_bump_heights(**{k: v for k, v in thesis_arrays(**setups).items() if k != "d"})
    for i in range(12):
        scalar = critical_bump_height(thesis_unit(**{k: float(v[i]) for k, v in setups.items()}))
        assert batch[i] == pytest.approx(scalar, abs=2e-9)


def test_batch_rejects_mismatched_counts():
    arrays = thesis_arrays(rG_z=np.ones(3))
    arrays["d"] = np.zeros(4)
    with pytest.raises(InputError, match="scenario counts"):
        bump_batch(**arrays)


@pytest.mark.parametrize("name, value", [("load_w", 0.0), ("dz", -0.1), ("rG_z", np.nan), ("rC_y", -1.0)])
def test_thesis_arrays_validate(name, value):
    with pytest.raises(InputError) as error:
        thesis_arrays(**{name: value})
    assert error.value.field == name


def test_thesis_arrays_reject_unknown_names():
    with pytest.raises(InputError, match="unknown"):
        thesis_arrays(height=1.0)


def test_highest_cg_that_survives_the_bump():
    highest = critical_thesis_variable("rG_z", 0.2, 5.0)
    assert not bump_response(thesis_unit(rG_z=highest - 1e-6), 0.05).rollover
    assert bump_response(thesis_unit(rG_z=highest + 1e-6), 0.05).rollover
    # At the standard setup's own critical bump the critical height is the standard 1.5 m.
    assert critical_thesis_variable("rG_z", 0.2, 5.0, dz=critical_bump_height(thesis_unit())) == pytest.approx(
        1.5, abs=1e-5
    )


def test_largest_lateral_offset_and_a_range_without_rollover():
    largest = critical_thesis_variable("Gdisp_x", -0.5, 0.5)
    assert 0.0 < largest < 0.55
    assert bump_response(thesis_unit(Gdisp_x=largest + 1e-6), 0.05).rollover
    assert critical_thesis_variable("rG_z", 0.2, 1.0) is None


def test_critical_variable_rejects_fixing_the_solved_variable():
    with pytest.raises(InputError):
        critical_thesis_variable("rG_z", 0.2, 5.0, rG_z=1.0)
