"""The cargo's inertia columns named by axis: roll, pitch and yaw.

They were named after the core's model axes (xx: about the lateral axis, yy: about the
longitudinal one), which the form read the other way round. The values keep their axis:
xx is pitch, yy is roll, zz is yaw.

Revision ID: 0008
Revises: 0007
Create Date: 2026-12-22 11:00:00
"""

from __future__ import annotations

from collections.abc import Sequence

from alembic import op

revision: str = "0008"
down_revision: str | Sequence[str] | None = "0007"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

RENAMES = (("inertia_xx_kgm2", "inertia_pitch_kgm2"), ("inertia_yy_kgm2", "inertia_roll_kgm2"),
           ("inertia_zz_kgm2", "inertia_yaw_kgm2"))


def upgrade() -> None:
    with op.batch_alter_table("cargo", schema=None) as batch_op:
        for old, new in RENAMES:
            batch_op.alter_column(old, new_column_name=new)


def downgrade() -> None:
    with op.batch_alter_table("cargo", schema=None) as batch_op:
        for old, new in RENAMES:
            batch_op.alter_column(new, new_column_name=old)
