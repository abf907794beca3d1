"""Whatever finite cargo figures arrive, the answer is a category or a 422 naming a field."""

import pytest
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app.main import create_app

from .helpers import HOUCON_40FT

figures = st.floats(min_value=-5.0, max_value=25.0, allow_nan=False, allow_infinity=False)
CARGO_FIELDS = (
    "length_m", "width_m", "height_m", "cg_lateral_offset_m", "cg_from_rear_m", "cg_height_above_deck_m",
)


@pytest.fixture(scope="module")
def evaluate_client(tmp_path_factory, sqlite_template):
    import shutil

    from app.services.actors import Actor
    from app.services.auth import create_api_key
    from app.settings import Settings

    path = tmp_path_factory.mktemp("properties") / "rollover.db"
    shutil.copyfile(sqlite_template, path)
    app = create_app(Settings(database_url=f"sqlite:///{path}", environment="test", secret_key="property-tests-key"))
    with app.state.session_factory.begin() as session:
        key = create_api_key(session, name="property", role="booking", actor=Actor.system("tests")).key
    with TestClient(app) as client:
        client.headers["Authorization"] = f"Bearer {key}"
        yield client


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    mass_kg=st.floats(min_value=-1.0e5, max_value=2.0e5, allow_nan=False, allow_infinity=False),
    values=st.tuples(*[figures] * len(CARGO_FIELDS)),
)
def test_evaluate_never_fails_unexpectedly(evaluate_client, mass_kg, values):
    cargo = dict(zip(CARGO_FIELDS, values), mass_kg=mass_kg)
    response = evaluate_client.post("/api/v1/evaluate", json={"trailer_type_id": HOUCON_40FT, "cargo": cargo})
    if response.status_code == 200:
        body = response.json()
        assert body["category"] in ("safe", "critical", "unsafe")
        if body["rollover"]:
            # No margin to state: the unit rolls over.
            assert body["tilt_margin_deg"] is None and body["category"] == "unsafe"
        else:
            assert body["tilt_margin_deg"] == pytest.approx(90.0 - body["phi2_deg"])
        if body["category"] == "safe":
            assert body["tilt_margin_deg"] >= 5.0 and mass_kg <= 120000.0
    else:
        assert response.status_code == 422, response.text
        fields = [item["field"] for item in response.json()["error"]["fields"]]
        assert fields and all(f.startswith("cargo.") for f in fields)
