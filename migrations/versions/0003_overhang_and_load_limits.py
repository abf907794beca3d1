"""Overhang limits and load capacities of the trailer types; no tilt margin on rollover.

Each trailer type gets how far cargo may overhang the deck (each side, rear, front), the
static capacity of one running-gear set and of the gooseneck coupling, and where those
figures come from. The five seeded types get representative values, marked as such:

- capacities for a trailer rated for a distributed load: the static load on one set (and
  on the coupling) with the SWL spread evenly over the whole deck, plus 10 %, rounded up
  to 5 t. A heavy load concentrated near the pivot line therefore overloads the running
  gear, as the manufacturers' load diagrams say;
- overhang limits of 1.0 m each side, 1.0 m at the rear and 0.5 m at the front (the
  gooseneck end), common lashing practice for boats and machinery.

Other types get no overhang and no stated capacity (not checked) until an admin enters them.
An assessment that rolls over stores no tilt margin.

Revision ID: 0003
Revises: 0002
Create Date: 2026-12-15 12:10:00
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = "0003"
down_revision: str | Sequence[str] | None = "0002"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

LIMITS_DATA_SOURCE = (
    "representative — verify against the manufacturer's load diagram (capacities: the SWL "
    "spread over the deck, plus 10 %)"
)
NOT_STATED = "not stated: no overhang allowed, capacities not checked"
SIDE_OVERHANG_M, REAR_OVERHANG_M, FRONT_OVERHANG_M = 1.0, 1.0, 0.5

# type_key: running-gear set capacity, coupling capacity [t]
CAPACITIES = {
    "houcon-rr-gc-30ft-140t": (55, 60),
    "houcon-rr-gc-40ft-120t": (45, 60),
    "cimic-rolltrailer-62ft-90t": (30, 60),
    "cimic-rolltrailer-72ft-80t": (25, 60),
    "roko-rolltrailer-40ft-swl-100t": (40, 50),
}

trailer_types = sa.table(
    "trailer_types",
    sa.column("type_key", sa.String),
    sa.column("side_overhang_limit_m", sa.Float),
    sa.column("rear_overhang_limit_m", sa.Float),
    sa.column("front_overhang_limit_m", sa.Float),
    sa.column("running_gear_set_capacity_kg", sa.Float),
    sa.column("coupling_capacity_kg", sa.Float),
    sa.column("limits_data_source", sa.Text),
)
assessments = sa.table("assessments", sa.column("tilt_margin_deg", sa.Float))


def upgrade() -> None:
    with op.batch_alter_table("trailer_types", schema=None) as batch_op:
        for name in ("side_overhang_limit_m", "rear_overhang_limit_m", "front_overhang_limit_m"):
            batch_op.add_column(sa.Column(name, sa.Float(), nullable=False, server_default="0"))
        batch_op.add_column(sa.Column("running_gear_set_capacity_kg", sa.Float(), nullable=True))
        batch_op.add_column(sa.Column("coupling_capacity_kg", sa.Float(), nullable=True))
        batch_op.add_column(sa.Column("limits_data_source", sa.Text(), nullable=False, server_default=NOT_STATED))
    for type_key, (set_t, coupling_t) in CAPACITIES.items():
        op.execute(
            trailer_types.update()
            .where(trailer_types.c.type_key == type_key)
            .values(
                side_overhang_limit_m=SIDE_OVERHANG_M,
                rear_overhang_limit_m=REAR_OVERHANG_M,
                front_overhang_limit_m=FRONT_OVERHANG_M,
                running_gear_set_capacity_kg=set_t * 1000.0,
                coupling_capacity_kg=coupling_t * 1000.0,
                limits_data_source=LIMITS_DATA_SOURCE,
            )
        )
    # The defaults served only the existing rows; new rows state their figures.
    with op.batch_alter_table("trailer_types", schema=None) as batch_op:
        for name in ("side_overhang_limit_m", "rear_overhang_limit_m", "front_overhang_limit_m",
                     "limits_data_source"):
            batch_op.alter_column(name, server_default=None)
    with op.batch_alter_table("assessments", schema=None) as batch_op:
        batch_op.alter_column("tilt_margin_deg", existing_type=sa.Float(), nullable=True)


def downgrade() -> None:
    # Before this revision a rollover was stored with a margin of 0°.
    op.execute(assessments.update().where(assessments.c.tilt_margin_deg.is_(None)).values(tilt_margin_deg=0.0))
    with op.batch_alter_table("assessments", schema=None) as batch_op:
        batch_op.alter_column("tilt_margin_deg", existing_type=sa.Float(), nullable=False)
    with op.batch_alter_table("trailer_types", schema=None) as batch_op:
        for name in ("limits_data_source", "coupling_capacity_kg", "running_gear_set_capacity_kg",
                     "front_overhang_limit_m", "rear_overhang_limit_m", "side_overhang_limit_m"):
            batch_op.drop_column(name)
