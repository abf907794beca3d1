"""The site profile version an assessment was made on, as a column of its own.

Assessments keep their site in the inputs snapshot (``inputs.site.id``); a column with a
foreign key and an index lets the list filter by site as it does by trailer type. Existing
rows are filled in from their snapshot; those made before site profiles have none and
stay NULL.

Revision ID: 0007
Revises: 0006
Create Date: 2026-12-17 09:00:00
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = "0007"
down_revision: str | Sequence[str] | None = "0006"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    with op.batch_alter_table("assessments", schema=None) as batch_op:
        batch_op.add_column(sa.Column("site_id", sa.Integer(), nullable=True))
        batch_op.create_index(batch_op.f("ix_assessments_site_id"), ["site_id"], unique=False)
        batch_op.create_foreign_key(
            batch_op.f("fk_assessments_site_id_site_profiles"), "site_profiles", ["site_id"], ["id"]
        )
    assessments = sa.table("assessments", sa.column("site_id", sa.Integer()), sa.column("inputs", sa.JSON()))
    site_profiles = sa.table("site_profiles", sa.column("id", sa.Integer()))
    # json_extract on SQLite, #>> on PostgreSQL; a snapshot without a site gives NULL.
    snapshot_site_id = assessments.c.inputs[("site", "id")].as_integer()
    # Only ids of stored profiles: the foreign key holds for every row filled in.
    known_site = sa.exists().where(site_profiles.c.id == snapshot_site_id)
    op.execute(assessments.update().where(known_site).values(site_id=snapshot_site_id))


def downgrade() -> None:
    with op.batch_alter_table("assessments", schema=None) as batch_op:
        batch_op.drop_constraint(batch_op.f("fk_assessments_site_id_site_profiles"), type_="foreignkey")
        batch_op.drop_index(batch_op.f("ix_assessments_site_id"))
        batch_op.drop_column("site_id")
