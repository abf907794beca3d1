import json
from datetime import datetime, timezone

import pytest
from alembic.autogenerate import compare_metadata
from alembic.migration import MigrationContext
from sqlalchemy import create_engine, inspect, text
from sqlalchemy.exc import IntegrityError

from app.db import create_db_engine
from app.migrate import downgrade_database, upgrade_database
from app.models import Base, TrailerType

TABLES = {"trailer_types", "cargo", "assessments", "api_keys", "users", "audit_events"}
# Rows as an earlier revision of the schema stores them, for the migrations' tests: the
# first cargo record, and an assessment of it on the first trailer type.
INSERT_CARGO = (
    "INSERT INTO cargo (description, mass_kg, length_m, width_m, height_m, cg_lateral_offset_m, cg_from_rear_m, "
    "cg_height_above_deck_m, created_by, created_at) VALUES ('', 1, 1, 1, 1, 0, 1, 0.5, 'x', :at)"
)
INSERT_ASSESSMENT = (
    "INSERT INTO assessments (trailer_type_id, cargo_id, category, rule, tilt_margin_deg, status, model, "
    "formulation, software_version, safety_margin_deg, design_bump_height_m, inputs, results, created_by, "
    "created_at, updated_at) VALUES (1, 1, :category, :rule, :tilt_margin_deg, 'pending', 'm', 'exact', 'v', 5, "
    "0.05, :inputs, '{}', 'x', :at, :at)"
)


def test_sqlite_connections_use_wal_foreign_keys_and_a_busy_timeout(sqlite_database_url):
    engine = create_db_engine(sqlite_database_url, sqlite_busy_timeout_ms=4321)
    try:
        with engine.connect() as connection:
            assert connection.exec_driver_sql("PRAGMA journal_mode").scalar() == "wal"
            assert connection.exec_driver_sql("PRAGMA foreign_keys").scalar() == 1
            assert connection.exec_driver_sql("PRAGMA busy_timeout").scalar() == 4321
    finally:
        engine.dispose()


def test_foreign_keys_are_enforced_on_both_backends(database_url):
    engine = create_db_engine(database_url)
    try:
        with pytest.raises(IntegrityError):
            with engine.begin() as connection:
                connection.execute(
                    text(
                        "INSERT INTO assessments (trailer_type_id, cargo_id, category, rule, tilt_margin_deg, "
                        "status, model, formulation, software_version, safety_margin_deg, design_bump_height_m, "
                        "inputs, results, created_by, created_at, updated_at) VALUES (999, 999, 'safe', 'r', 1, "
                        "'pending', 'm', 'exact', 'v', 5, 0.05, '{}', '{}', 'x', :at, :at)"
                    ),
                    {"at": datetime.now(timezone.utc)},
                )
    finally:
        engine.dispose()


def test_a_new_sqlite_directory_is_created_on_first_use(tmp_path):
    url = f"sqlite:///{tmp_path / 'var' / 'nested' / 'rollover.db'}"
    upgrade_database(url)
    assert (tmp_path / "var" / "nested" / "rollover.db").is_file()


@pytest.mark.parametrize("empty_database_url", ["sqlite", "postgresql"], indirect=True)
def test_migrations_upgrade_downgrade_and_upgrade_again(empty_database_url):
    engine = create_engine(empty_database_url)
    try:
        upgrade_database(empty_database_url)
        assert TABLES <= set(inspect(engine).get_table_names())
        with engine.connect() as connection:
            assert connection.execute(text("SELECT count(*) FROM trailer_types")).scalar() == 5

        downgrade_database(empty_database_url, "0001")
        with engine.connect() as connection:
            assert connection.execute(text("SELECT count(*) FROM trailer_types")).scalar() == 0

        downgrade_database(empty_database_url, "base")
        engine.dispose()
        assert not TABLES & set(inspect(engine).get_table_names())

        upgrade_database(empty_database_url)
        with engine.connect() as connection:
            assert connection.execute(text("SELECT count(*) FROM trailer_types")).scalar() == 5
    finally:
        engine.dispose()


def test_the_migrations_build_exactly_the_models_tables(database_url):
    engine = create_engine(database_url)
    try:
        with engine.connect() as connection:
            context = MigrationContext.configure(connection, opts={"compare_type": True})
            differences = compare_metadata(context, Base.metadata)
    finally:
        engine.dispose()
    assert differences == []


def test_only_one_current_version_per_trailer_type(app):
    with pytest.raises(IntegrityError):
        with app.state.session_factory.begin() as session:
            seeded = session.get(TrailerType, 1)
            session.add(
                TrailerType(
                    type_key=seeded.type_key,
                    version=2,
                    is_current=True,
                    name="another name",
                    **{c: getattr(seeded, c) for c in (
                        "pivot_track_m", "pivot_height_m", "pivot_from_rear_m", "coupling_ahead_of_pivots_m",
                        "coupling_height_above_pivots_m", "deck_height_m", "platform_length_m", "platform_width_m",
                        "tare_mass_kg", "running_gear_set_mass_kg", "swl_kg", "axle_oscillation_limit_deg",
                        "tyre_stiffness_n_per_m", "tyre_damping_ns_per_m", "data_source",
                    )},
                    created_by="test",
                )
            )


def _cargo_row(actor_label: str):
    from app.models import Cargo

    return Cargo(
        description="", booking_ref=None, mass_kg=1.0, length_m=1.0, width_m=1.0, height_m=1.0,
        cg_lateral_offset_m=0.0, cg_from_rear_m=1.0, cg_height_above_deck_m=0.5, created_by=actor_label,
    )


def test_sqlite_writers_in_one_process_take_turns(sqlite_database_url):
    import threading

    from app.db import create_session_factory
    from app.models import Cargo

    engine = create_db_engine(sqlite_database_url, sqlite_busy_timeout_ms=10_000)
    sessions = create_session_factory(engine)
    first = sessions()
    first.add(_cargo_row("first"))
    first.flush()  # holds the write lock until its connection goes back to the pool

    second_done = threading.Event()

    def second_writer():
        with sessions.begin() as session:
            session.add(_cargo_row("second"))
        second_done.set()

    thread = threading.Thread(target=second_writer)
    thread.start()
    assert not second_done.wait(0.3), "the second writer must wait for the first"
    first.rollback()
    first.close()
    assert second_done.wait(5), "the second writer must go ahead once the first has rolled back"
    thread.join()

    errors = []

    def many_writes(name):
        try:
            for _ in range(10):
                with sessions.begin() as session:
                    session.add(_cargo_row(name))
        except Exception as error:  # collected and asserted below
            errors.append(error)

    threads = [threading.Thread(target=many_writes, args=(f"writer-{i}",)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    with sessions() as session:
        assert session.query(Cargo).count() == 81
    engine.dispose()


def test_insert_record_stores_one_row_with_its_defaults_and_attaches_it(app, db_session):
    from app.db import insert_record
    from app.models import AuditEvent, Cargo

    cargo = Cargo(
        booking_ref="INS-1", mass_kg=1000.0, length_m=2.0, width_m=1.0, height_m=1.0,
        cg_lateral_offset_m=0.0, cg_from_rear_m=1.0, cg_height_above_deck_m=0.5, created_by="test",
    )
    insert_record(db_session, cargo)

    assert cargo.id is not None
    assert cargo.description == ""  # the column default, returned by the INSERT
    assert cargo.created_at.tzinfo is not None
    assert inspect(cargo).persistent and db_session.get(Cargo, cargo.id) is cargo
    assert not db_session.dirty and not db_session.new
    row = db_session.execute(text("SELECT booking_ref, mass_kg FROM cargo WHERE id = :id"), {"id": cargo.id}).one()
    assert tuple(row) == ("INS-1", 1000.0)

    event = AuditEvent(action="test.done", entity="cargo", entity_id=str(cargo.id), actor="test")
    insert_record(db_session, event)
    assert event.details == {} and event.at is not None


def test_insert_record_can_leave_the_record_detached(app, db_session):
    from app.db import insert_record
    from app.models import Cargo

    cargo = Cargo(
        booking_ref="INS-2", mass_kg=900.0, length_m=2.0, width_m=1.0, height_m=1.0,
        cg_lateral_offset_m=0.0, cg_from_rear_m=1.0, cg_height_above_deck_m=0.5, created_by="test",
    )
    insert_record(db_session, cargo, attach=False)

    assert inspect(cargo).detached and cargo not in db_session
    assert cargo.id is not None and cargo.created_at is not None
    db_session.commit()
    stored = db_session.get(Cargo, cargo.id)
    assert stored is not cargo and (stored.booking_ref, stored.mass_kg) == ("INS-2", 900.0)
    # Added back, it is the stored row: nothing is inserted a second time.
    db_session.expunge(stored)
    db_session.add(cargo)
    db_session.commit()
    assert db_session.execute(text("SELECT count(*) FROM cargo WHERE booking_ref = 'INS-2'")).scalar() == 1


def test_insert_record_refuses_a_row_the_database_refuses(app, db_session):
    from app.db import insert_record
    from app.models import ApiKey

    insert_record(db_session, ApiKey(name="twin", role="booking", prefix="rk_twin0001", key_hash="a"))
    db_session.commit()
    twin = ApiKey(name="twin", role="booking", prefix="rk_twin0002", key_hash="b")
    with pytest.raises(IntegrityError):
        insert_record(db_session, twin)
    db_session.rollback()
    assert db_session.execute(text("SELECT count(*) FROM api_keys WHERE name = 'twin'")).scalar() == 1
    assert twin.id is None and not inspect(twin).persistent


def test_json_columns_take_what_the_standard_encoder_takes_and_read_back_equal():
    import numpy as np

    from app.db import _json_text

    values = {"phi2_deg": 76.45123456789012, "tiny": 1e-300, "big": 1e16, "flag": np.bool_(True),
              "count": np.int64(3), "share": np.float64(0.1), 2: [None, "ü", (1, 2)]}
    text_form = _json_text(values)
    assert json.loads(text_form) == json.loads(json.dumps({**values, "flag": True, "count": 3, "share": 0.1}))
    # Shortest round-trip form: every float reads back to the same bits.
    assert json.loads(text_form)["phi2_deg"] == 76.45123456789012


def test_an_assessment_s_results_read_back_bit_for_bit(app, db_session):
    from sqlalchemy import select

    from app.models import Assessment
    from app.services.actors import Actor
    from app.services.assessments import SiteRequest, create_assessment

    cargo = {"description": "JSON", "booking_ref": "JSON-1", "mass_kg": 41234.5678, "length_m": 6.0,
             "width_m": 2.4, "height_m": 3.0, "cg_lateral_offset_m": 0.0123, "cg_from_rear_m": 5.0,
             "cg_height_above_deck_m": 1.3}
    created = create_assessment(db_session, trailer_type_id=1, cargo=cargo, site=SiteRequest(design_bump_height_m=0.05, safety_margin_deg=5.0), actor=Actor.system("test"))
    db_session.commit()
    db_session.expunge_all()
    stored = db_session.scalars(select(Assessment).where(Assessment.id == created.id)).one()
    assert stored.results == created.results and stored.inputs == created.inputs


@pytest.mark.parametrize("empty_database_url", ["sqlite", "postgresql"], indirect=True)
def test_migration_0003_adds_the_limits_seeds_them_and_keeps_old_assessments(empty_database_url):
    engine = create_engine(empty_database_url)
    at = datetime.now(timezone.utc)
    try:
        upgrade_database(empty_database_url, "0002")
        with engine.begin() as connection:
            connection.execute(text(INSERT_CARGO), {"at": at})
            connection.execute(text(INSERT_ASSESSMENT), {"at": at, "category": "unsafe", "rule": "rollover_at_design_bump",
                                                         "tilt_margin_deg": 0, "inputs": "{}"})
        upgrade_database(empty_database_url)
        with engine.begin() as connection:
            rows = connection.execute(text(
                "SELECT type_key, side_overhang_limit_m, rear_overhang_limit_m, front_overhang_limit_m, "
                "running_gear_set_capacity_kg, coupling_capacity_kg, limits_data_source FROM trailer_types "
                "ORDER BY id")).all()
            assert [(r.running_gear_set_capacity_kg, r.coupling_capacity_kg) for r in rows] == [
                (55000.0, 60000.0), (45000.0, 60000.0), (30000.0, 60000.0), (25000.0, 60000.0), (40000.0, 50000.0)]
            assert {(r.side_overhang_limit_m, r.rear_overhang_limit_m, r.front_overhang_limit_m) for r in rows} == {
                (1.0, 1.0, 0.5)}
            assert all(r.limits_data_source.startswith("representative — verify") for r in rows)
            assert connection.execute(text("SELECT count(*) FROM assessments")).scalar() == 1
            # A rollover now stores no tilt margin.
            connection.execute(text("UPDATE assessments SET tilt_margin_deg = NULL"))
        downgrade_database(empty_database_url, "0002")
        engine.dispose()
        assert "running_gear_set_capacity_kg" not in {c["name"] for c in inspect(engine).get_columns("trailer_types")}
        with engine.connect() as connection:
            assert connection.execute(text("SELECT tilt_margin_deg FROM assessments")).scalar() == 0.0
    finally:
        engine.dispose()


@pytest.mark.parametrize("empty_database_url", ["sqlite", "postgresql"], indirect=True)
def test_migration_0007_fills_in_each_assessments_site_from_its_snapshot(empty_database_url):
    engine = create_engine(empty_database_url)
    at = datetime.now(timezone.utc)
    # The stern ramp and the level quay as seeded by 0006; a snapshot from before site
    # profiles; a null site; a site id that no stored profile has.
    snapshots = [{"site": {"id": 2, "version": 1}}, {"cargo": {}}, {"site": None}, {"site": {"id": 1}},
                 {"site": {"id": 77}}]
    try:
        upgrade_database(empty_database_url, "0006")
        with engine.begin() as connection:
            connection.execute(text(INSERT_CARGO), {"at": at})
            for inputs in snapshots:
                connection.execute(text(INSERT_ASSESSMENT), {"at": at, "category": "safe", "rule": "within_margins",
                                                             "tilt_margin_deg": 10, "inputs": json.dumps(inputs)})
        upgrade_database(empty_database_url)
        with engine.connect() as connection:
            rows = connection.execute(text("SELECT site_id FROM assessments ORDER BY id")).scalars().all()
        assert rows == [2, None, None, 1, None]
        engine.dispose()
        columns = {c["name"]: c for c in inspect(engine).get_columns("assessments")}
        assert columns["site_id"]["nullable"]
        assert "ix_assessments_site_id" in {i["name"] for i in inspect(engine).get_indexes("assessments")}
        keys = {fk["name"]: fk for fk in inspect(engine).get_foreign_keys("assessments")}
        assert keys["fk_assessments_site_id_site_profiles"]["referred_table"] == "site_profiles"
        # The other constraints survive the rebuilt table.
        assert {"ck_assessments_status_known", "ck_assessments_category_known"} <= {
            c["name"] for c in inspect(engine).get_check_constraints("assessments")}

        downgrade_database(empty_database_url, "0006")
        engine.dispose()
        assert "site_id" not in {c["name"] for c in inspect(engine).get_columns("assessments")}
        with engine.connect() as connection:
            assert connection.execute(text("SELECT count(*) FROM assessments")).scalar() == len(snapshots)
    finally:
        engine.dispose()


def test_a_site_id_must_name_a_stored_site_profile(database_url):
    engine = create_db_engine(database_url)
    at = datetime.now(timezone.utc)
    try:
        with engine.begin() as connection:
            connection.execute(text(INSERT_CARGO), {"at": at})
        with pytest.raises(IntegrityError):
            with engine.begin() as connection:
                connection.execute(text(
                    "INSERT INTO assessments (trailer_type_id, site_id, cargo_id, category, rule, status, model, "
                    "formulation, software_version, safety_margin_deg, design_bump_height_m, inputs, results, "
                    "created_by, created_at, updated_at) VALUES (1, 999, (SELECT max(id) FROM cargo), 'safe', 'r', "
                    "'pending', 'm', 'impulse', 'v', 5, 0.05, '{}', '{}', 'x', :at, :at)"), {"at": at})
    finally:
        engine.dispose()
