"""Seed the trailer catalogue with the five types the thesis names (representative figures).

The thesis (Huss 2013, Table 1) names the types but gives no dimensions; the figures are
estimates within its ranges and public rolltrailer data (DESIGN.md). They are marked as such
until an admin enters values from the manufacturer's drawing.

Revision ID: 0002
Revises: 0001
Create Date: 2026-12-12 13:50:00
"""

from __future__ import annotations

from collections.abc import Sequence
from datetime import datetime, timezone

import sqlalchemy as sa
from alembic import op

revision: str = "0002"
down_revision: str | Sequence[str] | None = "0001"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

SEEDED_BY = "migration:0002_seed_trailer_types"
DATA_SOURCE = "representative — verify against the manufacturer's drawing"
# Representative running-gear contact per set; DESIGN.md gives none.
TYRE_STIFFNESS_N_PER_M = 1.0e7
TYRE_DAMPING_NS_PER_M = 1.5e5

# type_key, name, length, width, deck height, pivot track, pivot height, pivot from rear,
# rC_y, rC_z [m]; tare, set mass (each), SWL [t]; axle oscillation limit [deg]
CATALOGUE = [
    ("houcon-rr-gc-30ft-140t", "Houcon RR-GC-30ft/140t",
     9.1, 3.0, 0.80, 1.10, 0.35, 1.5, 9.0, 0.0, 10, 1.0, 140, 11),
    ("houcon-rr-gc-40ft-120t", "Houcon RR-GC-40ft/120t",
     12.2, 2.6, 0.80, 1.10, 0.35, 1.5, 11.0, 0.0, 9, 1.0, 120, 11),
    ("cimic-rolltrailer-62ft-90t", "CIMIC Rolltrailer 62'/90T",
     18.9, 2.6, 0.80, 1.20, 0.35, 2.0, 13.5, 0.0, 10, 1.0, 90, 11),
    ("cimic-rolltrailer-72ft-80t", "CIMIC Rolltrailer 72'/80T",
     21.9, 2.6, 0.80, 1.20, 0.35, 2.0, 15.0, 0.0, 11, 1.0, 80, 11),
    ("roko-rolltrailer-40ft-swl-100t", "ROKO ROLLTRAILER 40 f SWL 100 t",
     12.2, 2.6, 0.80, 1.10, 0.35, 1.5, 11.0, 0.0, 8, 1.0, 100, 11),
]

trailer_types = sa.table(
    "trailer_types",
    sa.column("type_key", sa.String),
    sa.column("version", sa.Integer),
    sa.column("is_current", sa.Boolean),
    sa.column("name", sa.String),
    sa.column("platform_length_m", sa.Float),
    sa.column("platform_width_m", sa.Float),
    sa.column("deck_height_m", sa.Float),
    sa.column("pivot_track_m", sa.Float),
    sa.column("pivot_height_m", sa.Float),
    sa.column("pivot_from_rear_m", sa.Float),
    sa.column("coupling_ahead_of_pivots_m", sa.Float),
    sa.column("coupling_height_above_pivots_m", sa.Float),
    sa.column("tare_mass_kg", sa.Float),
    sa.column("running_gear_set_mass_kg", sa.Float),
    sa.column("swl_kg", sa.Float),
    sa.column("axle_oscillation_limit_deg", sa.Float),
    sa.column("tyre_stiffness_n_per_m", sa.Float),
    sa.column("tyre_damping_ns_per_m", sa.Float),
    sa.column("data_source", sa.Text),
    sa.column("created_by", sa.String),
    sa.column("created_at", sa.DateTime(timezone=True)),
)


def upgrade() -> None:
    seeded_at = datetime.now(timezone.utc)
    rows = []
    for (type_key, name, length, width, deck, track, pivot_height, pivot_from_rear,
         coupling_y, coupling_z, tare_t, set_t, swl_t, axle_limit) in CATALOGUE:
        rows.append(
            {
                "type_key": type_key,
                "version": 1,
                "is_current": True,
                "name": name,
                "platform_length_m": length,
                "platform_width_m": width,
                "deck_height_m": deck,
                "pivot_track_m": track,
                "pivot_height_m": pivot_height,
                "pivot_from_rear_m": pivot_from_rear,
                "coupling_ahead_of_pivots_m": coupling_y,
                "coupling_height_above_pivots_m": coupling_z,
                "tare_mass_kg": tare_t * 1000.0,
                "running_gear_set_mass_kg": set_t * 1000.0,
                "swl_kg": swl_t * 1000.0,
                "axle_oscillation_limit_deg": float(axle_limit),
                "tyre_stiffness_n_per_m": TYRE_STIFFNESS_N_PER_M,
                "tyre_damping_ns_per_m": TYRE_DAMPING_NS_PER_M,
                "data_source": DATA_SOURCE,
                "created_by": SEEDED_BY,
                "created_at": seeded_at,
            }
        )
    op.bulk_insert(trailer_types, rows)


def downgrade() -> None:
    # Only the seeded versions go; if an assessment refers to one, the foreign key stops
    # the downgrade rather than losing the assessment's trailer.
    op.execute(
        trailer_types.delete().where(
            trailer_types.c.created_by == SEEDED_BY,
            trailer_types.c.version == 1,
        )
    )
