import numpy as np
import pytest

from rollover_core.critical import first_crossing
from rollover_core.errors import InputError


def test_finds_a_linear_crossing_to_the_tolerance():
    x, found = first_crossing(lambda v: v - 0.3, 0.0, 1.0, xtol=1e-12)
    assert found and x == pytest.approx(0.3, abs=1e-12)


def test_finds_the_first_of_several_crossings():
    x, found = first_crossing(lambda v: -np.sin(v), 1.0, 10.0, grid=64)
    assert found and x == pytest.approx(np.pi, abs=1e-9)


def test_bisects_past_infinite_margins():
    margin = lambda v: np.where(v > 0.7, np.inf, v - 0.65)  # noqa: E731
    x, found = first_crossing(margin, 0.0, 1.0, grid=1)
    assert found and x == pytest.approx(0.65, abs=1e-9)


def test_crossing_at_the_start_and_none_at_all():
    x, found = first_crossing(lambda v: v + 1.0, 0.0, 1.0)
    assert found and x == 0.0
    x, found = first_crossing(lambda v: v - 2.0, 0.0, 1.0)
    assert not found and np.isnan(x)


def test_vectorised_over_elements():
    targets = np.array([0.1, 0.5, 0.9, 2.0])
    x, found = first_crossing(lambda v: v - targets, np.zeros(4), np.ones(4))
    np.testing.assert_allclose(x[:3], targets[:3], atol=1e-9)
    assert found.tolist() == [True, True, True, False]


@pytest.mark.parametrize("kwargs, field", [({"xtol": 0.0}, "xtol"), ({"grid": 0}, "grid")])
def test_bad_solver_settings(kwargs, field):
    with pytest.raises(InputError) as error:
        first_crossing(lambda v: v, 0.0, 1.0, **kwargs)
    assert error.value.field == field


def test_empty_interval_is_refused():
    with pytest.raises(InputError) as error:
        first_crossing(lambda v: v, 1.0, 1.0)
    assert error.value.field == "hi"


def test_excess_of_drop_equals_the_impact_state_it_stands_for():
    from rollover_core.bump import excess_of_drop, impact_state, unit_arrays
    from rollover_core.rigid_unit import thesis_unit

    for formulation in ("impulse", "exact", "thesis"):
        arrays = unit_arrays(thesis_unit(Gdisp_x=0.05))
        excess = excess_of_drop(**arrays, formulation=formulation)
        for d in (0.0, 0.03, 0.108, 0.5):
            assert excess(d) == impact_state(**arrays, d=d, formulation=formulation)["excess"]


def test_excess_of_drop_takes_one_unit_only():
    from rollover_core.batch import thesis_arrays
    from rollover_core.bump import excess_of_drop

    batch = thesis_arrays(rG_z=np.array([1.0, 2.0]))
    batch.pop("d", None)
    with pytest.raises(InputError, match="one unit"):
        excess_of_drop(**batch)


def test_the_scalar_search_reuses_the_scan_and_finds_the_same_height():
    from rollover_core.critical import first_crossing_scalar

    calls = []

    def margin(x):
        calls.append(x)
        return x - 0.3

    assert first_crossing_scalar(margin, 0.0, 1.0, grid=4) == pytest.approx(0.3, abs=1e-9)
    assert len(calls) == len(set(calls)), "no point is evaluated twice"
