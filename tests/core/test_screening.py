"""Screening a booking list in one pass of the batch path (issue 26): every combination
gets the category, rule, words, tilt margin, critical drop and load checks of the scalar
assessment at the same site."""

import dataclasses
import math

import numpy as np
import pytest

from rollover_core.assessment import Criteria, Detail, Site, assess
from rollover_core.conditions import Conditions
from rollover_core.errors import InputError
from rollover_core.items import CargoItem
from rollover_core.screening import ScreeningSite, screen
from rollover_core.unit import Cargo
from tests.core.test_items import CRADLE, YACHT
from tests.core.test_overhang_and_loads import BOAT, FLAT, GENERATOR, HOUCON_30, HOUCON_40, LOW_DECK

TRAILERS = [HOUCON_30, HOUCON_40, LOW_DECK]


def _cargoes():
    rng = np.random.default_rng(3)
    cargoes = [GENERATOR, BOAT, FLAT, Cargo.of_items([CRADLE, YACHT]),
               dataclasses.replace(GENERATOR, mass_kg=135_000.0),  # over a running gear's capacity
               dataclasses.replace(GENERATOR, width_m=6.0),  # fits no deck
               Cargo.of_items([CRADLE, dataclasses.replace(YACHT, centre_lateral_offset_m=0.3)])]
    for _ in range(24):
        height = float(rng.uniform(0.5, 4.0))
        cargoes.append(Cargo(mass_kg=float(rng.uniform(5e3, 1.2e5)), length_m=float(rng.uniform(2.0, 10.0)),
                             width_m=float(rng.uniform(1.0, 5.0)), height_m=height,
                             cg_lateral_offset_m=float(rng.uniform(-0.3, 0.3)), cg_from_rear_m=float(rng.uniform(4, 8)),
                             cg_height_above_deck_m=float(rng.uniform(0.2, 1.0)) * height))
    return cargoes


SITES = [
    ScreeningSite(),
    ScreeningSite(0.1, 3.0, "exact", Conditions(heel_rad=math.radians(1.0), slope_rad=math.radians(-2.0))),
    ScreeningSite(0.05, 5.0, conditions=Conditions(heel_rad=math.radians(0.5), turn_radius_m=20.0,
                                                   towing_speed_m_per_s=2.0, wind_speed_m_per_s=15.0)),
    # The flat cargo's edge reaches the ground on the low deck.
    ScreeningSite(0.11),
]
# Every way a combination can end is among the lists'.
RULES = [{"does_not_fit", "within_margins", "running_gear_over_capacity", "rollover_at_design_bump",
          "tilt_margin_below_safety_margin"}, set(), set(), {"ground_contact"}]


@pytest.mark.parametrize("site,rules_expected", list(zip(SITES, RULES)),
                         ids=["level", "heel-and-slope", "turn-and-wind", "ground-contact"])
def test_every_combination_agrees_with_the_scalar_assessment(site, rules_expected):
    cargoes = _cargoes()
    cargo_index, trailer_index = (a.ravel() for a in np.meshgrid(np.arange(len(cargoes)), np.arange(len(TRAILERS)),
                                                                   indexing="ij"))
    screened = screen(cargoes, TRAILERS, cargo_index, trailer_index, site)
    assert len(screened) == cargo_index.size
    rules = set()
    for result, c, t in zip(screened, cargo_index, trailer_index):
        assert (result.cargo, result.trailer) == (c, t)
        try:
            expected = assess(TRAILERS[t], cargoes[c],
                              Criteria(site.design_bump_height_m, site.safety_margin_deg, site.formulation),
                              Site(conditions=site.conditions), Detail.VERDICT)
        except InputError as error:
            assert not result.fits and result.field == error.field and result.reason == error.reason
            rules.add("does_not_fit")
            continue
        assert result.fits
        rules.add(result.rule)
        assert (result.category, result.rule, result.reason) == (expected.category, expected.rule, expected.reason)
        assert result.tilt_margin_deg == expected.tilt_margin_deg
        assert result.phi2_deg == expected.phi2_deg and result.worse_side == expected.worse_side
        if expected.critical_bump_height_m is None:
            assert result.critical_bump_height_m is None
        else:
            # Both solvers narrow the crossing to 1e-9 m.
            assert result.critical_bump_height_m == pytest.approx(expected.critical_bump_height_m, abs=1e-9)
        assert result.overhang == expected.overhang
        assert result.load_checks == tuple(expected.load_checks)
    assert rules_expected <= rules, rules


def test_an_empty_list_and_bad_indices():
    assert screen([GENERATOR], TRAILERS, [], []) == []
    with pytest.raises(InputError) as caught:
        screen([GENERATOR], TRAILERS, [1], [0])
    assert caught.value.field == "cargo_index"
    with pytest.raises(InputError) as caught:
        screen([GENERATOR], TRAILERS, [0, 0], [0])
    assert caught.value.field == "trailer_index"
