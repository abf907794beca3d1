"""Who is acting: an API key or a signed-in user, with a role."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from app.services.errors import PermissionDenied

# booking (API) and planner (pages) may create and read; approvers also decide; admins
# also keep the catalogue.
ROLE_RANK = {"booking": 1, "planner": 1, "approver": 2, "admin": 3}

_LABEL_PREFIX = {"api_key": "api-key", "user": "user", "system": "system"}


@dataclass(frozen=True)
class Actor:
    kind: Literal["api_key", "user", "system"]
    name: str
    role: str
    # The person acting: a user's name, for the user and for the API keys that belong to
    # them; None for a booking key of no person and for the system.
    person: str | None = None

    @property
    def label(self) -> str:
        """How the actor is recorded in created_by, decided_by and audit events."""
        return f"{_LABEL_PREFIX[self.kind]}:{self.name}"

    def is_same_person(self, label: str, person: str | None) -> bool:
        """Whether the identity ``label``, acting for ``person``, is this actor's person."""
        return label == self.label or (self.person is not None and person == self.person)

    def has_role(self, minimum_role: str) -> bool:
        return ROLE_RANK.get(self.role, 0) >= ROLE_RANK[minimum_role]

    def require_role(self, minimum_role: str, action: str) -> None:
        if not self.has_role(minimum_role):
            raise PermissionDenied(
                f"{action} needs the {minimum_role} role; {self.label} has the {self.role} role"
            )

    @classmethod
    def system(cls, name: str) -> "Actor":
        return cls(kind="system", name=name, role="admin")
