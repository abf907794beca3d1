"""A cargo of several items in the pictures (issue 26): the rear view, the plan view and
the report draw each item's own box."""

from app.pictures import CARGO_FILL
from app.services import assessments
from app.services.actors import Actor

from tests.api.test_cargo_items import CRADLE, YACHT

ITEMS_CARGO = {"description": "Sailing yacht on cradle", "items": [dict(CRADLE), dict(YACHT)]}


def _cargo_boxes(html: str) -> int:
    """Polygons filled as cargo: the tilted pose's boxes in the rear view and the plan view's."""
    return html.count(f'fill="{CARGO_FILL}"')


def test_the_yacht_and_its_cradle_are_drawn_each_in_the_page_and_the_report(page_app, login_as):
    with page_app.state.session_factory.begin() as session:
        made = assessments.create_assessment(session, trailer_type_id=2, cargo=ITEMS_CARGO,
                                             actor=Actor.system("tests"))
        items_id = made.id
        single = assessments.create_assessment(
            session, trailer_type_id=2, actor=Actor.system("tests"),
            cargo={"mass_kg": 20000.0, "length_m": 11.0, "width_m": 4.2, "height_m": 4.4, "cg_lateral_offset_m": 0.0,
                   "cg_from_rear_m": 6.1, "cg_height_above_deck_m": 1.83})
        single_id = single.id
    pia = login_as("pia")
    for path in ("/assessments/{}", "/assessments/{}/report"):
        with_items = pia.get(path.format(items_id))
        one_box = pia.get(path.format(single_id))
        assert with_items.status_code == 200 and one_box.status_code == 200
        # Two boxes where the one-box cargo has one, in the rear view and in the plan view.
        assert _cargo_boxes(with_items.text) == 2 * _cargo_boxes(one_box.text) > 0
