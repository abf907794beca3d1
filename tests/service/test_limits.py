"""The one set of input limits: the schemas, the service and the forms read the same ranges."""

import pytest

from app import limits
from app.pages import forms
from app.schemas import AssessmentRequest, CargoIn, TrailerTypeIn

FORM_FIELDS = forms.CARGO_NUMBER_FIELDS + forms.CARGO_INERTIA_FIELDS + forms.CONDITION_FIELDS + forms.TRAILER_NUMBER_FIELDS


def _schema_range(model, name):
    properties = model.model_json_schema()["properties"][name]
    if "anyOf" in properties:  # optional: the number's branch carries the range
        properties = next(branch for branch in properties["anyOf"] if branch.get("type") == "number")
    low = properties["exclusiveMinimum"] if "exclusiveMinimum" in properties else properties["minimum"]
    return low, properties["maximum"]


@pytest.mark.parametrize("name", list(limits.CARGO))
def test_cargo_schema_ranges_are_the_limits(name):
    limit = limits.CARGO[name]
    if name != "inertia_kgm2":
        schema = CargoIn.model_json_schema()["properties"][name]
        branch = next((b for b in schema.get("anyOf", []) if b.get("type") == "number"), schema)
        assert ("exclusiveMinimum" in branch) == limit.above_minimum
    if name == "inertia_kgm2":
        item = CargoIn.model_json_schema()["properties"][name]["anyOf"][0]["items"]
        low = item["exclusiveMinimum"] if limit.above_minimum else item["minimum"]
        assert (low, item["maximum"]) == (limit.minimum, limit.maximum)
    else:
        assert _schema_range(CargoIn, name) == (limit.minimum, limit.maximum)


@pytest.mark.parametrize("name", list(limits.TRAILER_TYPE))
def test_trailer_type_schema_ranges_are_the_limits(name):
    limit = limits.TRAILER_TYPE[name]
    assert _schema_range(TrailerTypeIn, name) == (limit.minimum, limit.maximum)


@pytest.mark.parametrize("name", list(limits.CONDITIONS))
def test_condition_schema_ranges_are_the_limits(name):
    limit = limits.CONDITIONS[name]
    assert _schema_range(AssessmentRequest, name) == (limit.minimum, limit.maximum)


@pytest.mark.parametrize("spec", FORM_FIELDS, ids=lambda spec: spec.name)
def test_every_form_field_uses_the_limits_in_its_own_unit(spec):
    table = {**limits.CARGO, **limits.TRAILER_TYPE, **limits.CONDITIONS}
    limit = table["inertia_kgm2" if spec.service_name.startswith("inertia_") else spec.service_name]
    assert spec.limit is limit
    assert spec.minimum * spec.factor == pytest.approx(limit.minimum)
    assert spec.maximum * spec.factor == pytest.approx(limit.maximum)
    assert spec.help.endswith(f"Limits: {spec.limits_text}.")


def test_ranges_read_as_people_write_them():
    assert limits.CARGO["mass_kg"].described("t", 1000.0) == "0.01–1000 t"
    assert limits.CARGO["cg_lateral_offset_m"].described("m") == "−3 to 3 m"
    assert limits.CARGO["inertia_kgm2"].described("kg·m²") == "0–10⁹ kg·m²"
    assert limits.CONDITIONS["safety_margin_deg"].described("°") == "0–45°"
    assert limits.Limit(0.0, 1.5e7).described("N/m") == "0–1.5·10⁷ N/m"


def test_the_seeded_catalogue_lies_within_the_limits(sqlite_database_url):
    from sqlalchemy import create_engine, select

    from app.models import TrailerType

    engine = create_engine(sqlite_database_url)
    try:
        with engine.connect() as connection:
            rows = connection.execute(select(TrailerType.__table__)).mappings().all()
    finally:
        engine.dispose()
    assert len(rows) == 5
    for row in rows:
        for name, limit in limits.TRAILER_TYPE.items():
            assert limit.contains(row[name]), (row["name"], name, row[name])


@pytest.mark.parametrize("text, refused", [("BK-1001", False), ("two\nlines\tand a tab", False),
                                           ("nul\x00", True), ("bell\x07", True), ("del\x7f", True),
                                           ("c1\x85", True), ("lone \ud800", True), ("Ångström ϕ2 °", False)])
def test_control_characters(text, refused):
    assert limits.has_control_characters(text) is refused
