"""The stored records. Tables change only through the Alembic migrations in migrations/."""

from __future__ import annotations

from datetime import datetime, timezone
from typing import Any

from sqlalchemy import (
    JSON,
    Boolean,
    LargeBinary,
    CheckConstraint,
    DateTime,
    Float,
    ForeignKey,
    Index,
    Integer,
    MetaData,
    String,
    Text,
    TypeDecorator,
    UniqueConstraint,
    event,
    inspect,
    text,
)
from sqlalchemy.orm import DeclarativeBase, Mapped, mapped_column, relationship

from app.services.errors import Conflict

NAMING_CONVENTION = {
    "ix": "ix_%(column_0_label)s",
    "uq": "uq_%(table_name)s_%(column_0_N_name)s",
    "ck": "ck_%(table_name)s_%(constraint_name)s",
    "fk": "fk_%(table_name)s_%(column_0_name)s_%(referred_table_name)s",
    "pk": "pk_%(table_name)s",
}

ASSESSMENT_STATUSES = ("pending", "approved", "rejected")
CATEGORIES = ("safe", "critical", "unsafe")
API_KEY_ROLES = ("booking", "approver", "admin")
USER_ROLES = ("planner", "approver", "admin")


def utcnow() -> datetime:
    return datetime.now(timezone.utc)


class UTCDateTime(TypeDecorator[datetime]):
    """A timestamp that is always timezone-aware UTC in Python.

    SQLite keeps no time zone, so values come back naive; they were written as UTC.
    """

    impl = DateTime(timezone=True)
    cache_ok = True

    def process_bind_param(self, value: datetime | None, dialect) -> datetime | None:
        if value is None:
            return None
        if value.tzinfo is None:
            raise ValueError("timestamps must be timezone-aware")
        return value.astimezone(timezone.utc)

    def process_result_value(self, value: datetime | None, dialect) -> datetime | None:
        if value is None:
            return None
        if value.tzinfo is None:
            return value.replace(tzinfo=timezone.utc)
        return value.astimezone(timezone.utc)


def _in(column: str, values: tuple[str, ...]) -> str:
    return f"{column} IN ({', '.join(repr(v) for v in values)})"


class Base(DeclarativeBase):
    metadata = MetaData(naming_convention=NAMING_CONVENTION)
    type_annotation_map = {datetime: UTCDateTime, dict[str, Any]: JSON}


def _versioned_catalogue(table: str, key: str) -> tuple:
    """The rules of a versioned catalogue's table (app.services.versioned): a row per
    version of an entry, the versions of one entry sharing ``key``; at most one current
    version per entry, and current names are unambiguous."""
    current = {"sqlite_where": text("is_current"), "postgresql_where": text("is_current")}
    return (
        UniqueConstraint(key, "version"),
        Index(f"uq_{table}_current_{key}", key, unique=True, **current),
        Index(f"uq_{table}_current_name", "name", unique=True, **current),
        CheckConstraint("version >= 1", name="version_positive"),
    )


class TrailerType(Base):
    """One version of a trailer type. Editing a type adds a version; old rows stay as they
    were, because assessments refer to the version they were made with."""

    __tablename__ = "trailer_types"
    __table_args__ = _versioned_catalogue("trailer_types", "type_key")

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    type_key: Mapped[str] = mapped_column(String(80), index=True)
    version: Mapped[int] = mapped_column(Integer)
    is_current: Mapped[bool] = mapped_column(Boolean)
    name: Mapped[str] = mapped_column(String(200))
    pivot_track_m: Mapped[float] = mapped_column(Float)
    pivot_height_m: Mapped[float] = mapped_column(Float)
    pivot_from_rear_m: Mapped[float] = mapped_column(Float)
    coupling_ahead_of_pivots_m: Mapped[float] = mapped_column(Float)
    coupling_height_above_pivots_m: Mapped[float] = mapped_column(Float)
    deck_height_m: Mapped[float] = mapped_column(Float)
    platform_length_m: Mapped[float] = mapped_column(Float)
    platform_width_m: Mapped[float] = mapped_column(Float)
    tare_mass_kg: Mapped[float] = mapped_column(Float)
    running_gear_set_mass_kg: Mapped[float] = mapped_column(Float)
    swl_kg: Mapped[float] = mapped_column(Float)
    axle_oscillation_limit_deg: Mapped[float] = mapped_column(Float)
    tyre_stiffness_n_per_m: Mapped[float] = mapped_column(Float)
    tyre_damping_ns_per_m: Mapped[float] = mapped_column(Float)
    # How far cargo may stand out beyond the deck's sides and ends.
    side_overhang_limit_m: Mapped[float] = mapped_column(Float)
    rear_overhang_limit_m: Mapped[float] = mapped_column(Float)
    front_overhang_limit_m: Mapped[float] = mapped_column(Float)
    # Static load capacities; NULL when not stated, and then not checked.
    running_gear_set_capacity_kg: Mapped[float | None] = mapped_column(Float)
    coupling_capacity_kg: Mapped[float | None] = mapped_column(Float)
    # Where the figures come from: a drawing reference, or that they are estimates.
    data_source: Mapped[str] = mapped_column(Text)
    # Where the overhang limits and capacities come from (a load diagram, or estimates).
    limits_data_source: Mapped[str] = mapped_column(Text)
    created_by: Mapped[str] = mapped_column(String(200))
    created_at: Mapped[datetime] = mapped_column(default=utcnow)


class Cargo(Base):
    __tablename__ = "cargo"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    description: Mapped[str] = mapped_column(Text, default="")
    booking_ref: Mapped[str | None] = mapped_column(String(64), index=True)
    mass_kg: Mapped[float] = mapped_column(Float)
    length_m: Mapped[float] = mapped_column(Float)
    width_m: Mapped[float] = mapped_column(Float)
    height_m: Mapped[float] = mapped_column(Float)
    cg_lateral_offset_m: Mapped[float] = mapped_column(Float)
    cg_from_rear_m: Mapped[float] = mapped_column(Float)
    cg_height_above_deck_m: Mapped[float] = mapped_column(Float)
    # A measured inertia about the cargo's own CG, by axis: roll about the longitudinal,
    # pitch about the lateral, yaw about the vertical one; a uniform box when absent.
    inertia_roll_kgm2: Mapped[float | None] = mapped_column(Float)
    inertia_pitch_kgm2: Mapped[float | None] = mapped_column(Float)
    inertia_yaw_kgm2: Mapped[float | None] = mapped_column(Float)
    # A cargo of several pieces: each item's figures as given (app.schemas.CargoItemIn);
    # the columns above then hold their combined mass and CG and the box enclosing them.
    items: Mapped[list[Any] | None] = mapped_column(JSON, nullable=True)
    # ± on the declared CG and mass; NULL: the site's default tolerance applies.
    tol_cg_height_m: Mapped[float | None] = mapped_column(Float)
    tol_cg_lateral_m: Mapped[float | None] = mapped_column(Float)
    tol_cg_along_m: Mapped[float | None] = mapped_column(Float)
    tol_mass_fraction: Mapped[float | None] = mapped_column(Float)
    created_by: Mapped[str] = mapped_column(String(200))
    created_at: Mapped[datetime] = mapped_column(default=utcnow)


class SiteProfile(Base):
    """One version of a site profile: where the unit is towed, and in what conditions.
    Editing a profile adds a version, as for trailer types; assessments keep theirs."""

    __tablename__ = "site_profiles"
    __table_args__ = (
        *_versioned_catalogue("site_profiles", "site_key"),
        # One default site among the current versions.
        Index(
            "uq_site_profiles_current_default",
            "is_default",
            unique=True,
            sqlite_where=text("is_current AND is_default"),
            postgresql_where=text("is_current AND is_default"),
        ),
    )

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    site_key: Mapped[str] = mapped_column(String(80), index=True)
    version: Mapped[int] = mapped_column(Integer)
    is_current: Mapped[bool] = mapped_column(Boolean)
    is_default: Mapped[bool] = mapped_column(Boolean)
    name: Mapped[str] = mapped_column(String(200))
    design_bump_height_m: Mapped[float] = mapped_column(Float)
    safety_margin_deg: Mapped[float] = mapped_column(Float)
    heel_deg: Mapped[float] = mapped_column(Float)
    slope_deg: Mapped[float] = mapped_column(Float)
    # NULL: towed straight ahead.
    turn_radius_m: Mapped[float | None] = mapped_column(Float)
    towing_speed_kmh: Mapped[float] = mapped_column(Float)
    wind_speed_ms: Mapped[float] = mapped_column(Float)
    tol_cg_height_m: Mapped[float] = mapped_column(Float)
    tol_cg_lateral_m: Mapped[float] = mapped_column(Float)
    tol_cg_along_m: Mapped[float] = mapped_column(Float)
    tol_mass_fraction: Mapped[float] = mapped_column(Float)
    # The route's level changes in order: [{position_m, height_change_m, side}, ...].
    route: Mapped[list[Any]] = mapped_column(JSON)
    note: Mapped[str] = mapped_column(Text)
    data_source: Mapped[str] = mapped_column(Text)
    created_by: Mapped[str] = mapped_column(String(200))
    created_at: Mapped[datetime] = mapped_column(default=utcnow)


class Assessment(Base):
    __tablename__ = "assessments"
    __table_args__ = (
        UniqueConstraint("idempotency_owner", "idempotency_key"),
        CheckConstraint(_in("status", ASSESSMENT_STATUSES), name="status_known"),
        CheckConstraint(_in("category", CATEGORIES), name="category_known"),
        Index("ix_assessments_created_at_id", "created_at", "id"),
    )

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    trailer_type_id: Mapped[int] = mapped_column(ForeignKey("trailer_types.id"), index=True)
    # The site profile version assessed on; NULL for assessments made before site profiles.
    site_id: Mapped[int | None] = mapped_column(ForeignKey("site_profiles.id"), index=True)
    cargo_id: Mapped[int] = mapped_column(ForeignKey("cargo.id"), index=True)
    booking_ref: Mapped[str | None] = mapped_column(String(64), index=True)
    category: Mapped[str] = mapped_column(String(16), index=True)
    rule: Mapped[str] = mapped_column(String(64))
    # NULL when the unit rolls over at the design bump: there is no margin to state.
    tilt_margin_deg: Mapped[float | None] = mapped_column(Float)
    status: Mapped[str] = mapped_column(String(16), index=True, default="pending")
    model: Mapped[str] = mapped_column(String(64))
    formulation: Mapped[str] = mapped_column(String(16))
    software_version: Mapped[str] = mapped_column(String(32))
    safety_margin_deg: Mapped[float] = mapped_column(Float)
    design_bump_height_m: Mapped[float] = mapped_column(Float)
    # The trailer and cargo values exactly as they were assessed.
    inputs: Mapped[dict[str, Any]] = mapped_column(JSON)
    results: Mapped[dict[str, Any]] = mapped_column(JSON)
    created_by: Mapped[str] = mapped_column(String(200))
    # The person behind created_by (a user, or the user an API key belongs to), so that
    # nobody decides what they created under another identity; NULL for a key of no person.
    created_by_person: Mapped[str | None] = mapped_column(String(100))
    created_at: Mapped[datetime] = mapped_column(default=utcnow)
    updated_at: Mapped[datetime] = mapped_column(default=utcnow)
    decided_by: Mapped[str | None] = mapped_column(String(200))
    decided_at: Mapped[datetime | None] = mapped_column()
    decision_comment: Mapped[str | None] = mapped_column(Text)
    # A retried POST with the same key from the same caller returns this row.
    idempotency_owner: Mapped[str | None] = mapped_column(String(200))
    idempotency_key: Mapped[str | None] = mapped_column(String(255))
    request_fingerprint: Mapped[str | None] = mapped_column(String(64))

    trailer_type: Mapped[TrailerType] = relationship(lazy="raise")
    cargo: Mapped[Cargo] = relationship(lazy="raise")


@event.listens_for(Assessment, "before_update")
def _decided_assessments_are_read_only(_mapper, _connection, target: Assessment) -> None:
    # The service decides with one conditional UPDATE; any later change through the ORM,
    # from whatever code path, is refused here.
    status_history = inspect(target).attrs.status.history
    status_before = status_history.deleted[0] if status_history.deleted else target.status
    if status_before != "pending":
        raise Conflict(f"assessment {target.id} is {status_before} and cannot change")


class Rendering(Base):
    """An assessment drawn once and kept: its pictures (SVG) or its report (PDF), as one
    software version drew them. Later views serve the stored body; a new version draws
    the same stored verdict again, once."""

    __tablename__ = "renderings"
    __table_args__ = (UniqueConstraint("assessment_id", "software_version", "kind"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    assessment_id: Mapped[int] = mapped_column(ForeignKey("assessments.id"))
    software_version: Mapped[str] = mapped_column(String(32))
    kind: Mapped[str] = mapped_column(String(32))
    media_type: Mapped[str] = mapped_column(String(64))
    body: Mapped[bytes] = mapped_column(LargeBinary)
    created_at: Mapped[datetime] = mapped_column(default=utcnow)


class ApiKey(Base):
    __tablename__ = "api_keys"
    __table_args__ = (CheckConstraint(_in("role", API_KEY_ROLES), name="role_known"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    name: Mapped[str] = mapped_column(String(100), unique=True)
    role: Mapped[str] = mapped_column(String(16))
    # The first characters of the key, stored in clear to find the row; the whole key is
    # only kept as a hash.
    prefix: Mapped[str] = mapped_column(String(32), unique=True)
    key_hash: Mapped[str] = mapped_column(String(128))
    created_at: Mapped[datetime] = mapped_column(default=utcnow)
    revoked_at: Mapped[datetime | None] = mapped_column()
    # The person the key acts for; only a booking key may belong to nobody.
    user_id: Mapped[int | None] = mapped_column(ForeignKey("users.id"), index=True)


class User(Base):
    __tablename__ = "users"
    __table_args__ = (CheckConstraint(_in("role", USER_ROLES), name="role_known"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    username: Mapped[str] = mapped_column(String(100), unique=True)
    role: Mapped[str] = mapped_column(String(16))
    password_hash: Mapped[str] = mapped_column(String(255))
    active: Mapped[bool] = mapped_column(Boolean, default=True)
    created_at: Mapped[datetime] = mapped_column(default=utcnow)


class UserSession(Base):
    """A signed-in browser. The cookie carries a random token; only its hash is stored, and
    a session ends on the server (logout, password change, disabled user), not only in the
    browser."""

    __tablename__ = "user_sessions"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    token_hash: Mapped[str] = mapped_column(String(64), unique=True)
    user_id: Mapped[int] = mapped_column(ForeignKey("users.id"), index=True)
    created_at: Mapped[datetime] = mapped_column(default=utcnow)
    expires_at: Mapped[datetime] = mapped_column()
    revoked_at: Mapped[datetime | None] = mapped_column()


LOGIN_FAILURE_SCOPES = ("username", "address")


class LoginFailure(Base):
    """Failed logins in a row for one user name or one client address, and until when
    further attempts are refused."""

    __tablename__ = "login_failures"
    __table_args__ = (CheckConstraint(_in("scope", LOGIN_FAILURE_SCOPES), name="scope_known"),)

    scope: Mapped[str] = mapped_column(String(16), primary_key=True)
    key: Mapped[str] = mapped_column(String(200), primary_key=True)
    failures: Mapped[int] = mapped_column(Integer)
    last_failure_at: Mapped[datetime] = mapped_column()
    blocked_until: Mapped[datetime | None] = mapped_column()


class AuditEvent(Base):
    __tablename__ = "audit_events"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    action: Mapped[str] = mapped_column(String(64), index=True)
    entity: Mapped[str] = mapped_column(String(64))
    entity_id: Mapped[str] = mapped_column(String(64))
    actor: Mapped[str] = mapped_column(String(200))
    at: Mapped[datetime] = mapped_column(default=utcnow)
    details: Mapped[dict[str, Any]] = mapped_column(JSON, default=dict)

    __table_args__ = (Index("ix_audit_events_entity_entity_id", "entity", "entity_id"),)


WEBHOOK_EVENTS = ("assessment.created", "assessment.approved", "assessment.rejected")
WEBHOOK_DELIVERY_STATUSES = ("pending", "delivered", "failed")


class WebhookEndpoint(Base):
    """Where a booking system wants to be told about assessments, and which events."""

    __tablename__ = "webhook_endpoints"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    url: Mapped[str] = mapped_column(String(2000))
    # A list of WEBHOOK_EVENTS.
    events: Mapped[list[str]] = mapped_column(JSON)
    # Kept in clear: the sender needs it to sign every delivery (HMAC), as the receiver
    # does to check them. Never shown again after registration.
    secret: Mapped[str] = mapped_column(String(200))
    # After a rotation the old secret signs too, beside the new one, until then.
    previous_secret: Mapped[str | None] = mapped_column(String(200))
    previous_secret_until: Mapped[datetime | None] = mapped_column()
    description: Mapped[str] = mapped_column(Text, default="")
    active: Mapped[bool] = mapped_column(Boolean, default=True)
    created_by: Mapped[str] = mapped_column(String(200))
    created_at: Mapped[datetime] = mapped_column(default=utcnow)


class WebhookDelivery(Base):
    """The outbox: one event for one endpoint, written in the transaction that made the
    event happen, and sent afterwards by the webhook sender."""

    __tablename__ = "webhook_outbox"
    __table_args__ = (
        UniqueConstraint("event_id", "endpoint_id"),
        CheckConstraint(_in("status", WEBHOOK_DELIVERY_STATUSES), name="status_known"),
        Index("ix_webhook_outbox_status_next_attempt_at", "status", "next_attempt_at"),
        Index("ix_webhook_outbox_endpoint_id_status", "endpoint_id", "status"),
    )

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    endpoint_id: Mapped[int] = mapped_column(ForeignKey("webhook_endpoints.id"), index=True)
    # The same for every endpoint that gets this event: receivers deduplicate on it.
    event_id: Mapped[str] = mapped_column(String(36))
    event_type: Mapped[str] = mapped_column(String(64))
    payload: Mapped[dict[str, Any]] = mapped_column(JSON)
    status: Mapped[str] = mapped_column(String(16), default="pending")
    attempts: Mapped[int] = mapped_column(Integer, default=0)
    next_attempt_at: Mapped[datetime] = mapped_column(default=utcnow)
    # A sender that took the delivery holds it until then; after that another may.
    locked_until: Mapped[datetime | None] = mapped_column()
    # Which sender's lease that is: its completion counts only while it still holds it.
    lease_token: Mapped[str | None] = mapped_column(String(32))
    delivered_at: Mapped[datetime | None] = mapped_column()
    last_error: Mapped[str | None] = mapped_column(Text)
    created_at: Mapped[datetime] = mapped_column(default=utcnow)


class WebhookAttempt(Base):
    """One try at sending a delivery, kept for the admin to see."""

    __tablename__ = "webhook_attempts"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    delivery_id: Mapped[int] = mapped_column(ForeignKey("webhook_outbox.id"), index=True)
    number: Mapped[int] = mapped_column(Integer)
    at: Mapped[datetime] = mapped_column(default=utcnow)
    duration_ms: Mapped[float] = mapped_column(Float)
    # The receiver's HTTP status, or None when no answer came (refused, timed out).
    status_code: Mapped[int | None] = mapped_column(Integer)
    succeeded: Mapped[bool] = mapped_column(Boolean)
    error: Mapped[str | None] = mapped_column(Text)


class Screening(Base):
    """A booking list screened at once: the rows as sent and the answer for each. Never
    changed once stored; its rows may each become a pending assessment."""

    __tablename__ = "screenings"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    row_count: Mapped[int] = mapped_column(Integer)
    # Rows by the category of their trailer type (the one asked for, or the best).
    safe_count: Mapped[int] = mapped_column(Integer)
    critical_count: Mapped[int] = mapped_column(Integer)
    unsafe_count: Mapped[int] = mapped_column(Integer)
    error_count: Mapped[int] = mapped_column(Integer)
    formulation: Mapped[str] = mapped_column(String(20))
    software_version: Mapped[str] = mapped_column(String(40))
    rows: Mapped[list[Any]] = mapped_column(JSON)
    results: Mapped[list[Any]] = mapped_column(JSON)
    created_by: Mapped[str] = mapped_column(String(200))
    created_at: Mapped[datetime] = mapped_column(default=utcnow, index=True)


class IdempotentRequest(Base):
    """A POST made with an ``Idempotency-Key``, and the record it made or changed, so that
    a repeat of the same request answers with that record instead of doing it again.
    Assessments keep their keys in columns of their own."""

    __tablename__ = "idempotent_requests"
    __table_args__ = (UniqueConstraint("owner", "key"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    # The caller's label (app.services.actors.Actor.label): keys are per API key.
    owner: Mapped[str] = mapped_column(String(200))
    key: Mapped[str] = mapped_column(String(255))
    # The operation's id in the OpenAPI document, e.g. "createCargo".
    operation: Mapped[str] = mapped_column(String(64))
    # SHA-256 of the request: the path's record id and the canonical body.
    fingerprint: Mapped[str] = mapped_column(String(64))
    record_id: Mapped[int] = mapped_column(Integer)
    created_at: Mapped[datetime] = mapped_column(default=utcnow)
