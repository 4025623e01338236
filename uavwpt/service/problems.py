"""Errors as application/problem+json with a stable `code`, and their handlers."""

from __future__ import annotations

import logging
from typing import Any, Literal, cast, get_args

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from fastapi.routing import APIRoute
from pydantic import BaseModel
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.routing import Match

from ..outputs.unfit import UnfitPlan
from ..schema.errors import FieldError, InvalidInput, field_errors
from ..schema.request import error_code
from ..solvers.planners import NoPlanner
from .auth import Unauthorized
from .job_backends import QueueUnavailable
from .ratelimit import RateLimited

PROBLEM = "application/problem+json"
log = logging.getLogger("uavwpt.service")

ErrorCode = Literal[
    "invalid_layout",
    "too_many_iotds",
    "too_much_work",
    "body_too_large",
    "unauthorized",
    "job_not_found",
    "job_finished",
    "idempotency_conflict",
    "invalid_cursor",
    "callback_not_allowed",
    "not_geographic",
    "unknown_route",
    "invalid_zone",
    "depot_in_no_fly_zone",
    "too_many_zone_vertices",
    "invalid_previous_plan",
    "rate_limited",
    "overloaded",
    "queue_unavailable",
    "registry_unavailable",
    "not_found",
    "method_not_allowed",
    "internal_error",
]
ERRORS: dict[str, tuple[int, str]] = {  # code: (HTTP status, when)
    "invalid_layout": (
        422,
        "a field is missing, out of range or inconsistent (`errors` names each)",
    ),
    "too_many_iotds": (422, "more IoTDs than UAVWPT_MAX_IOTDS"),
    "too_much_work": (
        422,
        "IoTDs x hover points over UAVWPT_MAX_WORK, or (fast mode) more "
        "than the time limit can plan",
    ),
    "body_too_large": (413, "a body over UAVWPT_MAX_BODY_BYTES"),
    "unauthorized": (401, "no API key, or not a valid one (with `WWW-Authenticate: Bearer`)"),
    "job_not_found": (404, "no such job of this API key (or it expired after UAVWPT_RESULT_TTL_S)"),
    "job_finished": (409, "DELETE on a job that has already ended (the body says its status)"),
    "idempotency_conflict": (422, "an Idempotency-Key reused with another body"),
    "invalid_cursor": (422, "a GET /v1/jobs cursor that this service did not give"),
    "callback_not_allowed": (
        422,
        "a callback_url whose host is not allowed "
        "(UAVWPT_CALLBACK_ALLOWED_HOSTS), or callbacks without "
        "UAVWPT_CALLBACK_SECRET",
    ),
    "not_geographic": (
        422,
        "GeoJSON or a mission asked of a plan without lat/lon (its "
        "layout in metres without `origin`; `errors` names the point)",
    ),
    "unknown_route": (422, "POST /v1/missions: no route of the plan is flown by `uav`"),
    "invalid_zone": (
        422,
        "a no-fly zone with an unclosed or self-intersecting ring, no "
        "area, or positions in the other coordinate kind (`errors` names "
        "the zone)",
    ),
    "depot_in_no_fly_zone": (
        422,
        "a depot inside a no-fly zone that applies to its UAVs, or within airspace.margin_m of it",
    ),
    "too_many_zone_vertices": (
        422,
        "more no-fly zone vertices in all than UAVWPT_MAX_ZONE_VERTICES",
    ),
    "invalid_previous_plan": (
        422,
        "a re-plan whose previous_plan is not a plan of this "
        "service (schema_version 1.x), or does not fit the "
        "request or fleet_state: an unknown route, hover point "
        "or UAV type, another frame (`errors` names each)",
    ),
    "rate_limited": (
        429,
        "over UAVWPT_RATE_LIMIT for this API key, or over "
        "UAVWPT_MAX_QUEUED_JOBS_PER_KEY; retry after Retry-After",
    ),
    "overloaded": (
        429,
        "every planning thread busy and UAVWPT_FAST_QUEUE waiting, or "
        "UAVWPT_MAX_QUEUED_JOBS queued; retry after Retry-After",
    ),
    "queue_unavailable": (503, "the job queue (Redis) cannot be reached; retry after Retry-After"),
    "registry_unavailable": (503, "GET /v1/models: the model registry did not load"),
    "not_found": (404, "no such path"),
    "method_not_allowed": (405, "a path without this method (`Allow` lists the ones it has)"),
    "internal_error": (500, "a bug: logged on the server with the request"),
}
assert set(ERRORS) == set(get_args(ErrorCode))


class Refused(ValueError):
    """A request the service refuses by its own rules (an unknown query parameter, a fast
    plan over the fast limit, no SLM model loaded): the field, why, and the code."""

    def __init__(self, loc: str, msg: str, code: ErrorCode = "invalid_layout") -> None:
        self.errors = [FieldError(loc=loc, msg=msg)]
        self.code = code
        super().__init__(f"{loc}: {msg}")


# bad input, each kind from where it is found (a 422 with the same body): the request's
# checks, a plan the formats cannot take, a method without its planner, the service's rules
BAD_INPUT = (InvalidInput, UnfitPlan, NoPlanner, Refused)


class Problem(BaseModel):
    """An error, as RFC 9457 problem details with a stable `code`."""

    type: str = "about:blank"
    title: str
    status: int
    code: ErrorCode
    detail: str | None = None
    errors: list[dict[str, Any]] = []


def problem(
    status: int,
    code: ErrorCode,
    title: str,
    detail: str | None = None,
    errors: list[dict[str, Any]] | None = None,
    headers: dict[str, str] | None = None,
) -> JSONResponse:
    body = Problem(title=title, status=status, code=code, detail=detail, errors=errors or [])
    return JSONResponse(
        body.model_dump(exclude_none=True), status_code=status, media_type=PROBLEM, headers=headers
    )


def install_handlers(app: FastAPI, retry_after_s: int) -> None:
    @app.exception_handler(RequestValidationError)
    async def on_validation(request: Request, exc: RequestValidationError) -> JSONResponse:
        errors = []
        for e in exc.errors():
            loc = [str(p) for p in e.get("loc", ())]
            if loc and loc[0] == "body":
                loc = loc[1:]
            errors += [
                {"loc": f.loc, "msg": f.msg, "type": e.get("type")}
                for f in field_errors(".".join(loc) or "body", str(e.get("msg", "")))
            ]
        code = cast(ErrorCode, error_code([e["loc"] for e in errors]))
        return problem(
            422, code, "The layout is not valid", f"{len(errors)} invalid field(s)", errors
        )

    async def on_invalid(
        request: Request, exc: InvalidInput | UnfitPlan | NoPlanner | Refused
    ) -> JSONResponse:
        title = getattr(exc, "title", "The layout is not valid")  # NotGeographic, ...
        return problem(
            422, cast(ErrorCode, exc.code), title, str(exc), [e.model_dump() for e in exc.errors]
        )

    for kind in BAD_INPUT:
        app.add_exception_handler(kind, on_invalid)  # type: ignore[arg-type]

    @app.exception_handler(StarletteHTTPException)
    async def on_http(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        if exc.status_code == 405:  # Allow: every method of the path, not one route's
            allowed = sorted(
                {
                    m
                    for r in app.routes
                    if isinstance(r, APIRoute) and r.matches(request.scope)[0] != Match.NONE
                    for m in r.methods or ()
                }
            )
            return problem(
                405,
                "method_not_allowed",
                "Method not allowed",
                f"{request.method} is not one of {', '.join(allowed)}",
                headers={"Allow": ", ".join(allowed)},
            )
        if exc.status_code == 404:
            return problem(404, "not_found", "Not found", f"no path {request.url.path}")
        if exc.status_code == 413:
            return problem(413, "body_too_large", "Request body too large", str(exc.detail))
        if exc.status_code == 400:  # FastAPI's answer to a body that is not JSON
            return problem(
                422,
                "invalid_layout",
                "The layout is not valid",
                f"the body is not valid JSON: {exc.detail}",
            )
        return problem(exc.status_code, "internal_error", "Request not handled", str(exc.detail))

    @app.exception_handler(Unauthorized)
    async def on_unauthorized(request: Request, exc: Unauthorized) -> JSONResponse:
        return problem(
            401,
            "unauthorized",
            "An API key is needed",
            str(exc),
            headers={"WWW-Authenticate": "Bearer"},
        )

    @app.exception_handler(RateLimited)
    async def on_rate_limited(request: Request, exc: RateLimited) -> JSONResponse:
        return problem(
            429,
            "rate_limited",
            "Too many requests",
            str(exc),
            headers={"Retry-After": str(exc.retry_after_s)},
        )

    @app.exception_handler(QueueUnavailable)
    async def on_queue_down(request: Request, exc: QueueUnavailable) -> JSONResponse:
        return problem(
            503,
            "queue_unavailable",
            "The job queue is unavailable",
            str(exc),
            headers={"Retry-After": str(retry_after_s)},
        )
