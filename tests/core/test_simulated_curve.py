"""The simulated tilt curve under operating conditions: the same gravity as the analytic
curve, pushing toward the side the ground drops under."""

from __future__ import annotations

import math

import pytest

from rollover_core.assessment import tilt_curve
from rollover_core.conditions import Conditions
from rollover_core.simulation.curve import tilt_curve as simulated_tilt_curve
from rollover_core.unit import Cargo, TrailerType

HOUCON_40FT = TrailerType(
    name="Houcon RR-GC-40ft/120t", pivot_track_m=1.1, pivot_height_m=0.35, pivot_from_rear_m=1.5,
    coupling_ahead_of_pivots_m=11.0, coupling_height_above_pivots_m=0.0, deck_height_m=0.8,
    platform_length_m=12.2, platform_width_m=2.6, tare_mass_kg=9000.0, running_gear_set_mass_kg=1000.0,
    swl_kg=120000.0, axle_oscillation_limit_deg=11.0,
)
CARGO = Cargo(mass_kg=50000.0, length_m=6.0, width_m=2.4, height_m=3.0, cg_lateral_offset_m=0.05,
              cg_from_rear_m=5.0, cg_height_above_deck_m=1.4)
RAMP = Conditions(heel_rad=math.radians(1.0), slope_rad=math.radians(7.0), turn_radius_m=15.0,
                  towing_speed_m_per_s=5.0 / 3.6, wind_speed_m_per_s=15.0)
DROPS = [0.02, 0.03]


@pytest.mark.parametrize("side", ["left", "right"])
def test_the_simulated_curve_follows_the_analytic_one_under_the_conditions(side):
    simulated = simulated_tilt_curve(HOUCON_40FT, CARGO, DROPS, side=side, conditions=RAMP)["phi2_deg"]
    level = simulated_tilt_curve(HOUCON_40FT, CARGO, DROPS, side=side)["phi2_deg"]
    analytic = tilt_curve(HOUCON_40FT, CARGO, DROPS, conditions=RAMP)[f"phi2_{side}_deg"]
    for under, flat, expected in zip(simulated, level, analytic):
        # The conditions push toward the side assessed, so they tilt it further.
        assert under > flat + 0.5
        # On the trailer's own tyres it stays near the rigid impact, closer to rollover a
        # little below it (docs/model.md).
        assert expected - 2.0 < under < expected + 0.5
