"""Site profiles: where a unit is towed and in what conditions. Like trailer types, a
profile's figures never change in place: an edit adds a version, and assessments keep the
version they were made with.

A request is assessed on one site (the default site when it names none), with optional
overrides of its conditions; :func:`site_settings` turns that into one
:class:`SiteSettings`, the physics core's value objects in SI units, which the assessment
service passes down to the core unchanged.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from rollover_core.conditions import Conditions
from rollover_core.errors import InputError
from rollover_core.simulation import LevelChange, Route
from rollover_core.uncertainty import Tolerances
from sqlalchemy import Row, bindparam, select
from sqlalchemy.orm import Session

from app import limits
from app.limits import CONDITION_LIMITS, SITE_LIMITS
from app.models import SiteProfile
from app.schemas import TOLERANCE_FIELDS, ConditionsIn, SiteIn
from app.services import catalogue_cache
from app.services.actors import Actor
from app.services.errors import Conflict, FieldProblem, InvalidInput
from app.services.physics_inputs import parse_values
from app.services.versioned import Catalogue

CATALOGUE = Catalogue(model=SiteProfile, key_name="site_key", noun="site", entity="site", fallback_key="site")
KMH_PER_M_PER_S = 3.6
CONDITION_FIELDS: tuple[str, ...] = tuple(ConditionsIn.model_fields)
# The conditions a site profile states; the wind's C_d, area and centre are per request.
SITE_CONDITION_FIELDS = ("heel_deg", "slope_deg", "turn_radius_m", "towing_speed_kmh", "wind_speed_ms")
_SITE_FIGURES = tuple(name for name in SiteIn.model_fields if name not in ("is_default",))
# The core's tolerance names for the cargo's / site's tol_* fields.
_CORE_TOLERANCE = {
    "tol_cg_height_m": "cg_height_m",
    "tol_cg_lateral_m": "cg_lateral_m",
    "tol_cg_along_m": "cg_along_m",
    "tol_mass_fraction": "mass_fraction",
}


@dataclass(frozen=True)
class SiteSettings:
    """Everything a request is assessed under, from its site profile and overrides, as the
    physics core takes it: the design bump [m], the required margin [°], the conditions,
    the CG tolerances and the route (None: no route).

    ``requested`` are the conditions in the API's units with where each came from
    ("site" or "request"); ``tolerance_sources`` the same for the tolerances ("cargo" or
    "site")."""

    site: SiteProfile | Row
    design_bump_height_m: float
    safety_margin_deg: float
    conditions: Conditions
    tolerances: Tolerances
    route: Route | None
    requested: dict[str, Any]
    tolerance_values: dict[str, float]
    tolerance_sources: dict[str, str]

    def with_cargo_tolerances(self, cargo_tolerances: Mapping[str, float | None]) -> "SiteSettings":
        """The same settings with the cargo's own tolerances where it declares them."""
        values, sources = {}, {}
        for name in TOLERANCE_FIELDS:
            own = cargo_tolerances.get(name)
            values[name] = float(own) if own is not None else float(getattr(self.site, name))
            sources[name] = "cargo" if own is not None else "site"
        try:
            tolerances = Tolerances(**{_CORE_TOLERANCE[name]: value for name, value in values.items()})
        except InputError as error:
            field = next((n for n, core in _CORE_TOLERANCE.items() if core == error.field), error.field)
            raise InvalidInput.one(f"cargo.{field}", error.reason) from None
        return SiteSettings(
            site=self.site, design_bump_height_m=self.design_bump_height_m,
            safety_margin_deg=self.safety_margin_deg, conditions=self.conditions, tolerances=tolerances,
            route=self.route, requested=self.requested, tolerance_values=values, tolerance_sources=sources,
        )

    def snapshot(self) -> dict[str, Any]:
        """What the stored assessment keeps of its site: the version, the conditions as
        requested, and the tolerances used."""
        return {
            "site": site_snapshot(self.site),
            "conditions_requested": self.requested,
            "tolerances": {"values": self.tolerance_values, "sources": self.tolerance_sources},
        }


def site_snapshot(site: SiteProfile | Row) -> dict[str, Any]:
    return {
        "id": site.id,
        "site_key": site.site_key,
        "version": site.version,
        "name": site.name,
        **{name: getattr(site, name) for name in _SITE_FIGURES},
    }


def route_of(changes: list[Mapping[str, Any]]) -> Route | None:
    """The core's route for stored level changes; None when there are none."""
    if not changes:
        return None
    return Route(tuple(LevelChange(float(c["position_m"]), float(c["height_change_m"]), c["side"]) for c in changes))


def _condition_overrides(conditions: Mapping[str, Any] | ConditionsIn | None) -> dict[str, Any]:
    """Only the fields the request gives: a turn radius of null (straight ahead) overrides
    the site's turn, a turn radius left out keeps it."""
    if conditions is None:
        return {}
    parsed = parse_values(ConditionsIn, conditions, prefix="conditions")
    assert isinstance(parsed, ConditionsIn)
    overrides = parsed.model_dump(exclude_unset=True)
    for name, value in overrides.items():
        if value is None and name not in ("turn_radius_m", "wind_drag_coefficient", "wind_area_m2",
                                           "wind_centre_height_above_deck_m"):
            raise InvalidInput.one(f"conditions.{name}", "must be a number (leave it out to keep the site's)")
    return overrides


def _core_conditions(values: Mapping[str, Any]) -> Conditions:
    optional = {
        name: values[name]
        for name in ("wind_drag_coefficient", "wind_area_m2", "wind_centre_height_above_deck_m")
        if values.get(name) is not None
    }
    if "wind_drag_coefficient" in optional:
        optional["wind_drag_coefficient"] = float(optional["wind_drag_coefficient"])
    return Conditions(
        heel_rad=math.radians(values["heel_deg"]),
        slope_rad=math.radians(values["slope_deg"]),
        turn_radius_m=values["turn_radius_m"],
        towing_speed_m_per_s=values["towing_speed_kmh"] / KMH_PER_M_PER_S,
        wind_speed_m_per_s=values["wind_speed_ms"],
        **optional,
    )


def _check_overrides(design_bump_height_m: float | None, safety_margin_deg: float | None) -> None:
    problems = []
    for name, value in (("design_bump_height_m", design_bump_height_m), ("safety_margin_deg", safety_margin_deg)):
        if value is None:
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            problems.append(FieldProblem(name, "must be a finite number"))
        elif not SITE_LIMITS[name].contains(value):
            problems.append(FieldProblem(name, SITE_LIMITS[name].words()))
    if problems:
        raise InvalidInput(problems)


def site_settings(
    session: Session,
    *,
    site_id: int | None = None,
    conditions: Mapping[str, Any] | ConditionsIn | None = None,
    design_bump_height_m: float | None = None,
    safety_margin_deg: float | None = None,
) -> SiteSettings:
    """The settings of a request: its site (the default site if none is named) with the
    request's overrides. The tolerances are the site's until
    :meth:`SiteSettings.with_cargo_tolerances` applies the cargo's own."""
    _check_overrides(design_bump_height_m, safety_margin_deg)
    overrides = _condition_overrides(conditions)
    site = _site_to_assess_on(session, site_id)
    values = {name: getattr(site, name) for name in SITE_CONDITION_FIELDS}
    values.update({"wind_drag_coefficient": None, "wind_area_m2": None, "wind_centre_height_above_deck_m": None})
    requested = {name: {"value": value, "source": "site"} for name, value in values.items()}
    for name, value in overrides.items():
        values[name] = value
        requested[name] = {"value": value, "source": "request"}
    try:
        core_conditions = _core_conditions(values)
    except InputError as error:
        raise InvalidInput.one(f"conditions.{error.field}", error.reason) from None
    settings = SiteSettings(
        site=site,
        design_bump_height_m=float(site.design_bump_height_m if design_bump_height_m is None else design_bump_height_m),
        safety_margin_deg=float(site.safety_margin_deg if safety_margin_deg is None else safety_margin_deg),
        conditions=core_conditions,
        tolerances=Tolerances(),
        route=route_of(site.route),
        requested=requested,
        tolerance_values={},
        tolerance_sources={},
    )
    return settings.with_cargo_tolerances({})


# --- The catalogue of site profiles ----------------------------------------------------


def _validated(values: Mapping[str, Any] | SiteIn) -> SiteIn:
    parsed = parse_values(SiteIn, values)
    assert isinstance(parsed, SiteIn)
    try:
        route_of([change.model_dump() for change in parsed.route])
    except InputError as error:
        raise InvalidInput.one("route" if error.field == "route" else f"route.{error.field}", error.reason) from None
    return parsed


def _record_values(parsed: SiteIn) -> dict[str, Any]:
    values = parsed.model_dump()
    values["route"] = [change.model_dump() for change in parsed.route]
    return values


def list_sites(session: Session, *, include_superseded: bool = False) -> list[SiteProfile]:
    return CATALOGUE.entries(session, order_by=(SiteProfile.is_default.desc(), SiteProfile.name, SiteProfile.version),
                             include_superseded=include_superseded)


def get_site(session: Session, site_id: int) -> SiteProfile:
    return CATALOGUE.get(session, site_id)


def get_current_site(session: Session, site_id: int) -> SiteProfile:
    """The site to assess on; a superseded version is refused, not substituted."""
    site = get_site(session, site_id)
    CATALOGUE.refuse_superseded(session, site)
    return site


_SITE_ROW = select(*SiteProfile.__table__.columns)
_SELECT_SITE_ROW = _SITE_ROW.where(SiteProfile.__table__.c.id == bindparam("site_id"))
_SELECT_DEFAULT_SITE_ROW = _SITE_ROW.where(SiteProfile.__table__.c.is_current.is_(True),
                                           SiteProfile.__table__.c.is_default.is_(True))


def _site_to_assess_on(session: Session, site_id: int | None) -> Row:
    """The current site a request names, or the default site, as :func:`get_current_site`
    and :func:`default_site` find them.

    Returned as a read-only row with the record's attributes, not as an ORM record: every
    assessment reads one, and loading it through the ORM costs several times as much (as
    for trailer types); and kept in this process while no catalogue change is made
    (app.services.catalogue_cache).
    """
    if site_id is None:
        return default_site(session)
    site = catalogue_cache.cached(session, ("site", site_id), lambda current: current.connection().execute(
        _SELECT_SITE_ROW, {"site_id": site_id}).one_or_none()) if limits.is_record_id(site_id) else None
    if site is None:
        raise CATALOGUE.not_found(site_id)
    CATALOGUE.refuse_superseded(session, site)
    return site


def default_site(session: Session) -> Row:
    """The current default site, as a read-only row (see :func:`_site_to_assess_on`)."""
    site = catalogue_cache.cached(session, "default site", lambda current: current.connection().execute(
        _SELECT_DEFAULT_SITE_ROW).one_or_none())
    if site is None:
        raise Conflict("no site profile is the default; an admin must mark one")
    return site


def _take_over_default(session: Session, except_site_key: str | None) -> None:
    """Whichever site was the default stops being it. Being the default is not one of the
    figures an assessment is made with, so it changes in place."""
    query = select(SiteProfile).where(SiteProfile.is_current.is_(True), SiteProfile.is_default.is_(True))
    for site in session.scalars(query.with_for_update()).all():
        if site.site_key != except_site_key:
            site.is_default = False
    session.flush()


def create_site(session: Session, *, values: Mapping[str, Any] | SiteIn, actor: Actor) -> SiteProfile:
    actor.require_role("admin", "Adding a site profile")
    parsed = _validated(values)

    def take_over_default() -> None:
        if parsed.is_default:
            _take_over_default(session, None)

    return CATALOGUE.add(session, _record_values(parsed), actor=actor, before_storing=take_over_default)


def update_site(session: Session, site_id: int, *, values: Mapping[str, Any] | SiteIn, actor: Actor) -> SiteProfile:
    """Store the edited profile as the site's next version; the edited row stays as it was."""
    actor.require_role("admin", "Editing a site profile")
    parsed = _validated(values)
    previous = CATALOGUE.current_version_to_edit(session, site_id)
    if previous.is_default and not parsed.is_default:
        raise InvalidInput.one("is_default", "one site is always the default: make another site the default instead")

    def hand_over_default(previous: SiteProfile) -> None:
        if parsed.is_default and not previous.is_default:
            _take_over_default(session, previous.site_key)
        previous.is_default = False

    return CATALOGUE.store_next_version(session, previous, _record_values(parsed), actor=actor,
                                        before_superseding=hand_over_default)


def condition_limits_words() -> dict[str, str]:
    """Each condition's limits in words, for help texts."""
    return {name: limit.words() for name, limit in CONDITION_LIMITS.items()}
