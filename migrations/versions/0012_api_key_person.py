"""API keys belong to a person, and an assessment records the person who created it.

``api_keys.user_id``: the user a key acts for (NULL: a booking key of no person).
``assessments.created_by_person``: the user name behind ``created_by``, so that the rule
"nobody decides what they created" compares people, not identities. Existing assessments
created by a user get that user's name; those created by a key had no person then and keep
NULL.

Revision ID: 0012
Revises: 0011
Create Date: 2026-12-22 11:00:00
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = "0012"
down_revision: str | Sequence[str] | None = "0011"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

_USER_LABEL = "user:"


def upgrade() -> None:
    with op.batch_alter_table("api_keys", schema=None) as batch_op:
        batch_op.add_column(sa.Column("user_id", sa.Integer(), nullable=True))
        batch_op.create_index(batch_op.f("ix_api_keys_user_id"), ["user_id"], unique=False)
        batch_op.create_foreign_key(batch_op.f("fk_api_keys_user_id_users"), "users", ["user_id"], ["id"])
    with op.batch_alter_table("assessments", schema=None) as batch_op:
        batch_op.add_column(sa.Column("created_by_person", sa.String(length=100), nullable=True))
    assessments = sa.table("assessments", sa.column("created_by", sa.String()),
                           sa.column("created_by_person", sa.String()))
    op.execute(
        assessments.update()
        .where(assessments.c.created_by.startswith(_USER_LABEL, autoescape=True))
        .values(created_by_person=sa.func.substr(assessments.c.created_by, len(_USER_LABEL) + 1))
    )


def downgrade() -> None:
    with op.batch_alter_table("assessments", schema=None) as batch_op:
        batch_op.drop_column("created_by_person")
    with op.batch_alter_table("api_keys", schema=None) as batch_op:
        batch_op.drop_constraint(batch_op.f("fk_api_keys_user_id_users"), type_="foreignkey")
        batch_op.drop_index(batch_op.f("ix_api_keys_user_id"))
        batch_op.drop_column("user_id")
