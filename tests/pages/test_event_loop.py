"""Page routes must not block the event loop with database, password or physics work."""

import inspect

from fastapi.routing import APIRoute

from app.api.routing import ApiRoute
from app.db import CommittingRoute
from app.pages import assessment_pages, auth, catalogue


def test_page_routes_run_in_the_thread_pool():
    routes = [
        route
        for module in (assessment_pages, auth, catalogue)
        for route in module.router.routes
        if isinstance(route, APIRoute)
    ]
    posted = {route.path for route in routes if "POST" in route.methods}
    assert {"/login", "/assessments/new", "/pages-api/preview", "/assessments/{assessment_id}/approve"} <= posted
    # Written as sync functions, which a CommittingRoute runs in the default thread pool
    # (not the API lane: a report must not hold up API requests).
    assert [route.path for route in routes if inspect.iscoroutinefunction(inspect.unwrap(route.endpoint))] == []
    assert [route.path for route in routes if not isinstance(route, CommittingRoute) or isinstance(route, ApiRoute)] == []
