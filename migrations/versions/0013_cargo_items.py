"""A cargo of several items: the items as given, beside their combined figures.

A cargo record is one box or a list of 1 to 20 items (a yacht on its cradle); the items
are kept as a JSON list, and the existing columns hold their combined mass and centre of
gravity and the box enclosing them, so lists and filters read every cargo alike. Existing
rows are one box each and stay NULL.

Revision ID: 0013
Revises: 0012
Create Date: 2026-12-22 11:00:00
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = "0013"
down_revision: str | Sequence[str] | None = "0012"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    with op.batch_alter_table("cargo", schema=None) as batch_op:
        batch_op.add_column(sa.Column("items", sa.JSON(), nullable=True))


def downgrade() -> None:
    with op.batch_alter_table("cargo", schema=None) as batch_op:
        batch_op.drop_column("items")
