"""Webhooks: a lease token per delivery, and the previous secret during a rotation.

``lease_token`` names the sender that holds a delivery: its completion UPDATE matches on
it, so a sender whose lease ran out cannot overwrite what another sender did since.
``previous_secret`` and ``previous_secret_until`` keep a rotated-out secret signing beside
the new one until the overlap ends.

Revision ID: 0010
Revises: 0009
Create Date: 2026-12-22 11:10:00
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = "0010"
down_revision: str | Sequence[str] | None = "0009"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    with op.batch_alter_table("webhook_outbox", schema=None) as batch_op:
        batch_op.add_column(sa.Column("lease_token", sa.String(length=32), nullable=True))
        batch_op.create_index("ix_webhook_outbox_endpoint_id_status", ["endpoint_id", "status"], unique=False)
    with op.batch_alter_table("webhook_endpoints", schema=None) as batch_op:
        batch_op.add_column(sa.Column("previous_secret", sa.String(length=200), nullable=True))
        batch_op.add_column(sa.Column("previous_secret_until", sa.DateTime(timezone=True), nullable=True))


def downgrade() -> None:
    with op.batch_alter_table("webhook_endpoints", schema=None) as batch_op:
        batch_op.drop_column("previous_secret_until")
        batch_op.drop_column("previous_secret")
    with op.batch_alter_table("webhook_outbox", schema=None) as batch_op:
        batch_op.drop_index("ix_webhook_outbox_endpoint_id_status")
        batch_op.drop_column("lease_token")
