from fastapi import APIRouter, Query, Response, status

from app.api.contract import IDEMPOTENCY_CONFLICT, errors, reading, with_headers
from app.api.deps import AdminActor, BookingActor, IdempotencyKey, PathId, SessionDep
from app.api.idempotent import creating, once
from app.api.routing import ApiRoute
from app.schemas import SiteIn, SiteOut, site_out
from app.services import sites

router = APIRouter(prefix="/sites", tags=["sites"], route_class=ApiRoute)

NAME_TAKEN = "`conflict`: a current site profile already has this name"


@router.get("", response_model=list[SiteOut], summary="The site profiles, the default first",
            responses=with_headers(reading(), 200, "ETag"))
def list_sites(
    session: SessionDep,
    actor: BookingActor,
    include_superseded: bool = Query(False, description="Also list the earlier versions of each profile"),
) -> list[SiteOut]:
    return [site_out(s) for s in sites.list_sites(session, include_superseded=include_superseded)]


@router.get("/{site_id}", response_model=SiteOut, summary="One site profile version",
            responses=with_headers(reading(404), 200, "ETag"))
def get_site(site_id: PathId, session: SessionDep, actor: BookingActor) -> SiteOut:
    return site_out(sites.get_site(session, site_id))


@router.post(
    "", response_model=SiteOut, status_code=status.HTTP_201_CREATED, summary="Add a site profile (admin)",
    responses=creating(errors(400, 401, 403, 409, 413, 415, 422, conflict=f"{NAME_TAKEN}; {IDEMPOTENCY_CONFLICT}"),
                       SiteOut),
)
def create_site(
    body: SiteIn, session: SessionDep, actor: AdminActor, response: Response, idempotency_key: IdempotencyKey = None
) -> SiteOut:
    site_id = once(response, session, actor=actor, key=idempotency_key, operation="createSite",
                   request=body.model_dump(mode="json"),
                   run=lambda: sites.create_site(session, values=body, actor=actor).id,
                   location="/api/v1/sites/{id}")
    return site_out(sites.get_site(session, site_id))


@router.put(
    "/{site_id}",
    response_model=SiteOut,
    summary="Edit a site profile (admin): stores a new version with a new id",
    description="The edited version stays as it was, so assessments made on it keep their "
    "conditions. Only the current version can be edited. `is_default: true` makes this the "
    "site of requests that name none; the default site cannot be un-defaulted, only replaced.",
    responses=with_headers(
        errors(400, 401, 403, 404, 409, 413, 415, 422,
               conflict=f"`superseded`: this is not the current version (the current id is named); {NAME_TAKEN}; "
               "`conflict`: the default site cannot be un-defaulted"),
        200, "Location"),
)
def update_site(site_id: PathId, body: SiteIn, session: SessionDep, actor: AdminActor, response: Response) -> SiteOut:
    site = sites.update_site(session, site_id, values=body, actor=actor)
    response.headers["Location"] = f"/api/v1/sites/{site.id}"
    return site_out(site)
