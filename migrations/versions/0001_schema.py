"""Schema: trailer types (versioned), cargo, assessments, API keys, users, audit events.

Revision ID: 0001
Revises:
Create Date: 2026-12-12 13:44:18.340236
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = '0001'
down_revision: str | Sequence[str] | None = None
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    op.create_table('api_keys',
    sa.Column('id', sa.Integer(), nullable=False),
    sa.Column('name', sa.String(length=100), nullable=False),
    sa.Column('role', sa.String(length=16), nullable=False),
    sa.Column('prefix', sa.String(length=32), nullable=False),
    sa.Column('key_hash', sa.String(length=128), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('revoked_at', sa.DateTime(timezone=True), nullable=True),
    sa.CheckConstraint("role IN ('booking', 'approver', 'admin')", name=op.f('ck_api_keys_role_known')),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_api_keys')),
    sa.UniqueConstraint('name', name=op.f('uq_api_keys_name')),
    sa.UniqueConstraint('prefix', name=op.f('uq_api_keys_prefix'))
    )
    op.create_table('audit_events',
    sa.Column('id', sa.Integer(), nullable=False),
    sa.Column('action', sa.String(length=64), nullable=False),
    sa.Column('entity', sa.String(length=64), nullable=False),
    sa.Column('entity_id', sa.String(length=64), nullable=False),
    sa.Column('actor', sa.String(length=200), nullable=False),
    sa.Column('at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('details', sa.JSON(), nullable=False),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_audit_events'))
    )
    with op.batch_alter_table('audit_events', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_audit_events_action'), ['action'], unique=False)
        batch_op.create_index('ix_audit_events_entity_entity_id', ['entity', 'entity_id'], unique=False)

    op.create_table('cargo',
    sa.Column('id', sa.Integer(), nullable=False),
    sa.Column('description', sa.Text(), nullable=False),
    sa.Column('booking_ref', sa.String(length=64), nullable=True),
    sa.Column('mass_kg', sa.Float(), nullable=False),
    sa.Column('length_m', sa.Float(), nullable=False),
    sa.Column('width_m', sa.Float(), nullable=False),
    sa.Column('height_m', sa.Float(), nullable=False),
    sa.Column('cg_lateral_offset_m', sa.Float(), nullable=False),
    sa.Column('cg_from_rear_m', sa.Float(), nullable=False),
    sa.Column('cg_height_above_deck_m', sa.Float(), nullable=False),
    sa.Column('inertia_xx_kgm2', sa.Float(), nullable=True),
    sa.Column('inertia_yy_kgm2', sa.Float(), nullable=True),
    sa.Column('inertia_zz_kgm2', sa.Float(), nullable=True),
    sa.Column('created_by', sa.String(length=200), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_cargo'))
    )
    with op.batch_alter_table('cargo', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_cargo_booking_ref'), ['booking_ref'], unique=False)

    op.create_table('trailer_types',
    sa.Column('id', sa.Integer(), nullable=False),
    sa.Column('type_key', sa.String(length=80), nullable=False),
    sa.Column('version', sa.Integer(), nullable=False),
    sa.Column('is_current', sa.Boolean(), nullable=False),
    sa.Column('name', sa.String(length=200), nullable=False),
    sa.Column('pivot_track_m', sa.Float(), nullable=False),
    sa.Column('pivot_height_m', sa.Float(), nullable=False),
    sa.Column('pivot_from_rear_m', sa.Float(), nullable=False),
    sa.Column('coupling_ahead_of_pivots_m', sa.Float(), nullable=False),
    sa.Column('coupling_height_above_pivots_m', sa.Float(), nullable=False),
    sa.Column('deck_height_m', sa.Float(), nullable=False),
    sa.Column('platform_length_m', sa.Float(), nullable=False),
    sa.Column('platform_width_m', sa.Float(), nullable=False),
    sa.Column('tare_mass_kg', sa.Float(), nullable=False),
    sa.Column('running_gear_set_mass_kg', sa.Float(), nullable=False),
    sa.Column('swl_kg', sa.Float(), nullable=False),
    sa.Column('axle_oscillation_limit_deg', sa.Float(), nullable=False),
    sa.Column('tyre_stiffness_n_per_m', sa.Float(), nullable=False),
    sa.Column('tyre_damping_ns_per_m', sa.Float(), nullable=False),
    sa.Column('data_source', sa.Text(), nullable=False),
    sa.Column('created_by', sa.String(length=200), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.CheckConstraint('version >= 1', name=op.f('ck_trailer_types_version_positive')),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_trailer_types')),
    sa.UniqueConstraint('type_key', 'version', name=op.f('uq_trailer_types_type_key_version'))
    )
    with op.batch_alter_table('trailer_types', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_trailer_types_type_key'), ['type_key'], unique=False)
        batch_op.create_index('uq_trailer_types_current_name', ['name'], unique=True, sqlite_where=sa.text('is_current'), postgresql_where=sa.text('is_current'))
        batch_op.create_index('uq_trailer_types_current_type_key', ['type_key'], unique=True, sqlite_where=sa.text('is_current'), postgresql_where=sa.text('is_current'))

    op.create_table('users',
    sa.Column('id', sa.Integer(), nullable=False),
    sa.Column('username', sa.String(length=100), nullable=False),
    sa.Column('role', sa.String(length=16), nullable=False),
    sa.Column('password_hash', sa.String(length=255), nullable=False),
    sa.Column('active', sa.Boolean(), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.CheckConstraint("role IN ('planner', 'approver', 'admin')", name=op.f('ck_users_role_known')),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_users')),
    sa.UniqueConstraint('username', name=op.f('uq_users_username'))
    )
    op.create_table('assessments',
    sa.Column('id', sa.Integer(), nullable=False),
    sa.Column('trailer_type_id', sa.Integer(), nullable=False),
    sa.Column('cargo_id', sa.Integer(), nullable=False),
    sa.Column('booking_ref', sa.String(length=64), nullable=True),
    sa.Column('category', sa.String(length=16), nullable=False),
    sa.Column('rule', sa.String(length=64), nullable=False),
    sa.Column('tilt_margin_deg', sa.Float(), nullable=False),
    sa.Column('status', sa.String(length=16), nullable=False),
    sa.Column('model', sa.String(length=64), nullable=False),
    sa.Column('formulation', sa.String(length=16), nullable=False),
    sa.Column('software_version', sa.String(length=32), nullable=False),
    sa.Column('safety_margin_deg', sa.Float(), nullable=False),
    sa.Column('design_bump_height_m', sa.Float(), nullable=False),
    sa.Column('inputs', sa.JSON(), nullable=False),
    sa.Column('results', sa.JSON(), nullable=False),
    sa.Column('created_by', sa.String(length=200), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('updated_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('decided_by', sa.String(length=200), nullable=True),
    sa.Column('decided_at', sa.DateTime(timezone=True), nullable=True),
    sa.Column('decision_comment', sa.Text(), nullable=True),
    sa.Column('idempotency_owner', sa.String(length=200), nullable=True),
    sa.Column('idempotency_key', sa.String(length=255), nullable=True),
    sa.Column('request_fingerprint', sa.String(length=64), nullable=True),
    sa.CheckConstraint("category IN ('safe', 'critical', 'unsafe')", name=op.f('ck_assessments_category_known')),
    sa.CheckConstraint("status IN ('pending', 'approved', 'rejected')", name=op.f('ck_assessments_status_known')),
    sa.ForeignKeyConstraint(['cargo_id'], ['cargo.id'], name=op.f('fk_assessments_cargo_id_cargo')),
    sa.ForeignKeyConstraint(['trailer_type_id'], ['trailer_types.id'], name=op.f('fk_assessments_trailer_type_id_trailer_types')),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_assessments')),
    sa.UniqueConstraint('idempotency_owner', 'idempotency_key', name=op.f('uq_assessments_idempotency_owner_idempotency_key'))
    )
    with op.batch_alter_table('assessments', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_assessments_booking_ref'), ['booking_ref'], unique=False)
        batch_op.create_index(batch_op.f('ix_assessments_cargo_id'), ['cargo_id'], unique=False)
        batch_op.create_index(batch_op.f('ix_assessments_category'), ['category'], unique=False)
        batch_op.create_index('ix_assessments_created_at_id', ['created_at', 'id'], unique=False)
        batch_op.create_index(batch_op.f('ix_assessments_status'), ['status'], unique=False)
        batch_op.create_index(batch_op.f('ix_assessments_trailer_type_id'), ['trailer_type_id'], unique=False)



def downgrade() -> None:
    with op.batch_alter_table('assessments', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_assessments_trailer_type_id'))
        batch_op.drop_index(batch_op.f('ix_assessments_status'))
        batch_op.drop_index('ix_assessments_created_at_id')
        batch_op.drop_index(batch_op.f('ix_assessments_category'))
        batch_op.drop_index(batch_op.f('ix_assessments_cargo_id'))
        batch_op.drop_index(batch_op.f('ix_assessments_booking_ref'))

    op.drop_table('assessments')
    op.drop_table('users')
    with op.batch_alter_table('trailer_types', schema=None) as batch_op:
        batch_op.drop_index('uq_trailer_types_current_type_key', sqlite_where=sa.text('is_current'), postgresql_where=sa.text('is_current'))
        batch_op.drop_index('uq_trailer_types_current_name', sqlite_where=sa.text('is_current'), postgresql_where=sa.text('is_current'))
        batch_op.drop_index(batch_op.f('ix_trailer_types_type_key'))

    op.drop_table('trailer_types')
    with op.batch_alter_table('cargo', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_cargo_booking_ref'))

    op.drop_table('cargo')
    with op.batch_alter_table('audit_events', schema=None) as batch_op:
        batch_op.drop_index('ix_audit_events_entity_entity_id')
        batch_op.drop_index(batch_op.f('ix_audit_events_action'))

    op.drop_table('audit_events')
    op.drop_table('api_keys')
