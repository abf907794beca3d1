"""The warm-up compiles every path of the integrator an assessment takes, so that after it
nothing is left to compile when the first request tows a route."""

from rollover_core.assessment import assess
from rollover_core.conditions import Conditions
from rollover_core.simulation import LevelChange, Route
from rollover_core.simulation.warm import compiled_functions, warm_up

from .test_assessment_conditions import GENERATOR
from .test_unit import HOUCON_40


def _signatures() -> dict[str, list]:
    return {name: list(function.signatures) for name, function in compiled_functions().items()}


def test_after_the_warm_up_an_assessment_with_a_route_compiles_nothing():
    warm_up()
    warmed = _signatures()
    assert warmed["integrate"], "the warm-up ran the integrator"
    route = Route((LevelChange(0.0, -0.03, "right"),))
    result = assess(HOUCON_40, GENERATOR, conditions=Conditions(towing_speed_m_per_s=5 / 3.6), route=route)
    assert result.towing["phi_max_deg"] > 0.0
    assert _signatures() == warmed


def test_the_warm_command_says_how_long_it_took(capsys):
    from rollover_core.cli import main

    assert main(["warm"]) == 0
    assert capsys.readouterr().out.startswith("integrator ready in ")
