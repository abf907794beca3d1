"""Site profiles (versioned) with their operating conditions, default CG tolerances and
route; CG tolerances on cargo records.

The design bump height and the safety margin move from the global settings to the site
profile. Two profiles are seeded:

- "Level quay, still air", the default site: the former settings' 0.05 m bump and 5°
  margin, no heel, slope, turn or wind, no tolerances and no route, so every answer is
  what it was before this revision;
- "Stern ramp, loading", representative: 1° heel, a 7° slope, a 15 m turn at 5 km/h and
  15 m/s wind; ±0.2 m CG height, ±0.05 m lateral, ±0.25 m along and ±3 % mass, a site
  choice; a route of a 3 cm drop at the ramp lip and a 2 cm drop at the hinge 1.8 m
  further, both under the right side.

Revision ID: 0006
Revises: 0005
Create Date: 2026-12-16 09:00:00
"""

from __future__ import annotations

from collections.abc import Sequence
from datetime import datetime, timezone

import sqlalchemy as sa
from alembic import op

revision: str = "0006"
down_revision: str | Sequence[str] | None = "0005"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

SEEDED_BY = "migration:0006_site_profiles"
TOLERANCE_COLUMNS = ("tol_cg_height_m", "tol_cg_lateral_m", "tol_cg_along_m", "tol_mass_fraction")

LEVEL_QUAY = {
    "site_key": "level-quay-still-air",
    "name": "Level quay, still air",
    "is_default": True,
    "design_bump_height_m": 0.05,
    "safety_margin_deg": 5.0,
    "heel_deg": 0.0,
    "slope_deg": 0.0,
    "turn_radius_m": None,
    "towing_speed_kmh": 0.0,
    "wind_speed_ms": 0.0,
    "tol_cg_height_m": 0.0,
    "tol_cg_lateral_m": 0.0,
    "tol_cg_along_m": 0.0,
    "tol_mass_fraction": 0.0,
    "route": [],
    "note": "Level, still ground, straight ahead, the declared CG taken as exact: the thesis' case.",
    "data_source": "the service's former global settings (0.05 m design drop, 5° safety margin)",
}
STERN_RAMP = {
    "site_key": "stern-ramp-loading",
    "name": "Stern ramp, loading",
    "is_default": False,
    "design_bump_height_m": 0.05,
    "safety_margin_deg": 5.0,
    "heel_deg": 1.0,
    "slope_deg": 7.0,
    "turn_radius_m": 15.0,
    "towing_speed_kmh": 5.0,
    "wind_speed_ms": 15.0,
    "tol_cg_height_m": 0.2,
    "tol_cg_lateral_m": 0.05,
    "tol_cg_along_m": 0.25,
    "tol_mass_fraction": 0.03,
    "route": [
        {"position_m": 0.0, "height_change_m": -0.03, "side": "right"},
        {"position_m": 1.8, "height_change_m": -0.02, "side": "right"},
    ],
    "note": "A stern ramp while the ship is loaded: the ramp's slope, the anti-heeling deadband, "
    "the turn onto the deck and a fresh wind. Tolerances: a site choice for CGs taken from "
    "shippers' documents.",
    "data_source": "representative — verify against the ship's ramp drawing, its anti-heeling "
    "deadband and the terminal's wind limit; tolerances are a site choice",
}


def upgrade() -> None:
    site_profiles = op.create_table(
        "site_profiles",
        sa.Column("id", sa.Integer(), nullable=False),
        sa.Column("site_key", sa.String(length=80), nullable=False),
        sa.Column("version", sa.Integer(), nullable=False),
        sa.Column("is_current", sa.Boolean(), nullable=False),
        sa.Column("is_default", sa.Boolean(), nullable=False),
        sa.Column("name", sa.String(length=200), nullable=False),
        sa.Column("design_bump_height_m", sa.Float(), nullable=False),
        sa.Column("safety_margin_deg", sa.Float(), nullable=False),
        sa.Column("heel_deg", sa.Float(), nullable=False),
        sa.Column("slope_deg", sa.Float(), nullable=False),
        sa.Column("turn_radius_m", sa.Float(), nullable=True),
        sa.Column("towing_speed_kmh", sa.Float(), nullable=False),
        sa.Column("wind_speed_ms", sa.Float(), nullable=False),
        *(sa.Column(name, sa.Float(), nullable=False) for name in TOLERANCE_COLUMNS),
        sa.Column("route", sa.JSON(), nullable=False),
        sa.Column("note", sa.Text(), nullable=False),
        sa.Column("data_source", sa.Text(), nullable=False),
        sa.Column("created_by", sa.String(length=200), nullable=False),
        sa.Column("created_at", sa.DateTime(timezone=True), nullable=False),
        sa.CheckConstraint("version >= 1", name=op.f("ck_site_profiles_version_positive")),
        sa.PrimaryKeyConstraint("id", name=op.f("pk_site_profiles")),
        sa.UniqueConstraint("site_key", "version", name=op.f("uq_site_profiles_site_key_version")),
    )
    with op.batch_alter_table("site_profiles", schema=None) as batch_op:
        batch_op.create_index(batch_op.f("ix_site_profiles_site_key"), ["site_key"], unique=False)
        batch_op.create_index("uq_site_profiles_current_site_key", ["site_key"], unique=True,
                              sqlite_where=sa.text("is_current"), postgresql_where=sa.text("is_current"))
        batch_op.create_index("uq_site_profiles_current_name", ["name"], unique=True,
                              sqlite_where=sa.text("is_current"), postgresql_where=sa.text("is_current"))
        batch_op.create_index("uq_site_profiles_current_default", ["is_default"], unique=True,
                              sqlite_where=sa.text("is_current AND is_default"),
                              postgresql_where=sa.text("is_current AND is_default"))
    with op.batch_alter_table("cargo", schema=None) as batch_op:
        for name in TOLERANCE_COLUMNS:
            batch_op.add_column(sa.Column(name, sa.Float(), nullable=True))
    seeded_at = datetime.now(timezone.utc)
    op.bulk_insert(
        site_profiles,
        [{**site, "version": 1, "is_current": True, "created_by": SEEDED_BY, "created_at": seeded_at}
         for site in (LEVEL_QUAY, STERN_RAMP)],
    )


def downgrade() -> None:
    with op.batch_alter_table("cargo", schema=None) as batch_op:
        for name in reversed(TOLERANCE_COLUMNS):
            batch_op.drop_column(name)
    op.drop_table("site_profiles")
