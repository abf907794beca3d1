"""The simulated tilt curve under operating conditions: the same gravity as the analytic
curve, pushing toward the side the ground drops under."""

from __future__ import annotations

import math

import pytest

from rollover_core.assessment import tilt_curve
from rollover_core.conditions import Conditions
from rollover_core.simulation.curve import tilt_curve as simulated_tilt_curve
from rollover_core.unit import Cargo

from .test_unit import HOUCON_40 as HOUCON_40FT

CARGO = Cargo(mass_kg=50000.0, length_m=6.0, width_m=2.4, height_m=3.0, cg_lateral_offset_m=0.05,
              cg_from_rear_m=5.0, cg_height_above_deck_m=1.4)
RAMP = Conditions(heel_rad=math.radians(1.0), slope_rad=math.radians(7.0), turn_radius_m=15.0,
                  towing_speed_m_per_s=5.0 / 3.6, wind_speed_m_per_s=15.0)
DROPS = [0.02, 0.03]


@pytest.mark.parametrize("side", ["left", "right"])
def test_the_simulated_curve_follows_the_analytic_one_under_the_conditions(side):
    simulated = simulated_tilt_curve(HOUCON_40FT, CARGO, DROPS, side=side, conditions=RAMP)["phi2_deg"]
    level = simulated_tilt_curve(HOUCON_40FT, CARGO, DROPS, side=side)["phi2_deg"]
    analytic = getattr(tilt_curve(HOUCON_40FT, CARGO, DROPS, conditions=RAMP), f"phi2_{side}_deg")
    for under, flat, expected in zip(simulated, level, analytic):
        # The conditions push toward the side assessed, so they tilt it further.
        assert under > flat + 0.5
        # On the trailer's own tyres it stays near the rigid impact, closer to rollover a
        # little below it (docs/model.md).
        assert expected - 2.0 < under < expected + 0.5
