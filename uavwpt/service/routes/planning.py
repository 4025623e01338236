"""POST /plan: a fast plan (200) or a quality job (202)."""

from __future__ import annotations

import asyncio
import contextlib
import time
from collections.abc import Callable, Coroutine
from typing import Annotated, Any

from fastapi import APIRouter, Body, Header, Request, Response
from fastapi.responses import JSONResponse
from fastapi.routing import APIRoute
from pydantic import Field, ValidationError

from ...schema.plan import Plan
from ...schema.request import LayoutRequest
from ...solvers.prepare import prepare
from ..admission import ClientGone, Overloaded
from ..callbacks import CallbackNotAllowed, check_url
from ..deps import CallerDep, JobsDep, MetricsDep, ResourcesDep, SettingsDep
from ..examples import PLAN_EXAMPLE, REQUEST_EXAMPLES
from ..fast import check_fast_budget, fast_limit_s, limits, plan_fast
from ..geo import GEOJSON_CONTENT, VARY, geojson_response, wants_geojson
from ..job_backends import IdempotencyConflict, JobBackend, JobHead, JobSpec
from ..mode import choose_mode
from ..problems import Problem, problem
from ..settings import Settings


class ParsedInOnePass(APIRoute):
    """POST /plan's body parsed and validated in one pass from its bytes by pydantic's
    JSON parser, with no json.loads before it; FastAPI is handed the LayoutRequest where
    it reads the body's JSON (Starlette's `Request.json` keeps what it parsed in
    `_json`) and takes the model as it is. A body that pass refuses goes through FastAPI's
    own json.loads and validation as before, so that every error is the one it gives."""

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        handler = super().get_route_handler()

        async def parsed_first(request: Request) -> Response:
            try:
                body = await request.body()
            except Exception:  # FastAPI meets the same failure reading it: its answer
                return await handler(request)
            if body:
                with contextlib.suppress(ValidationError):
                    request._json = LayoutRequest.model_validate_json(body)
            return await handler(request)

        return parsed_first


router = APIRouter(tags=["plans"], route_class=ParsedInOnePass)
API_PREFIX = "/v1"


class JobAccepted(JobHead):
    location: str = Field(description="the job's URL: GET it for progress and the plan")


ACCEPTED_HEADERS = {
    "Location": {
        "description": "the job: GET for status and plan, DELETE to cancel",
        "schema": {"type": "string"},
    },
    "Retry-After": {
        "description": "seconds to wait before the first poll",
        "schema": {"type": "integer"},
    },
}


JOB_LINKS = {
    op: {"operationId": op, "parameters": {"job_id": "$response.body#/job_id"}, "description": what}
    for op, what in (
        ("getJob", "the job's status, progress and plan"),
        ("cancelJob", "cancel the job"),
    )
}


@router.post(
    "/plan",
    response_model=Plan,
    status_code=200,
    responses={
        200: {
            "description": "a fast plan; with `Accept: application/geo+json` "
            "as GeoJSON (a 422 not_geographic for a plan "
            "without lat/lon)",
            "headers": VARY,
            "content": {"application/json": {"example": PLAN_EXAMPLE}, **GEOJSON_CONTENT},
        },
        202: {
            "model": JobAccepted,
            "description": "quality job queued",
            "headers": ACCEPTED_HEADERS,
            "links": JOB_LINKS,
        },
        401: {"model": Problem},
        413: {"model": Problem},
        422: {"model": Problem},
        429: {"model": Problem, "headers": {"Retry-After": ACCEPTED_HEADERS["Retry-After"]}},
        503: {"model": Problem},
    },
)
async def post_plan(
    req: Annotated[LayoutRequest, Body(openapi_examples=REQUEST_EXAMPLES)],
    request: Request,
    caller: CallerDep,
    settings: SettingsDep,
    jobs: JobsDep,
    resources: ResourcesDep,
    metrics: MetricsDep,
    idempotency_key: Annotated[str | None, Header(max_length=200)] = None,
) -> Response:
    """Plan a layout. fast: the plan (200); quality: a job (202); auto picks."""
    # every check, once (zones are grown and projected here: off the event loop)
    layout = await asyncio.get_running_loop().run_in_executor(None, prepare, req, limits(settings))
    choice = choose_mode(req, fast_limit_s(req, settings))
    if choice.mode == "fast":
        check_fast_budget(req, settings)
        arrived = time.perf_counter()
        try:
            async with request.app.state.admission.slot(request):
                plan = await asyncio.get_running_loop().run_in_executor(
                    resources.executor,
                    plan_fast,
                    req,
                    layout,
                    choice,
                    settings,
                    resources,
                    time.perf_counter() - arrived,
                )
        except Overloaded as exc:
            return problem(
                429,
                "overloaded",
                "Too busy to plan now",
                str(exc),
                headers={"Retry-After": str(settings.retry_after_s)},
            )
        except ClientGone:
            return Response(status_code=499)  # nobody to answer: nothing was planned
        metrics.observe_stages(plan.summary.timings_ms, plan.summary.solver.model)
        metrics.observe_plan(plan.summary, "fast")
        headers = {"x-uavwpt-mode": "fast", "Vary": "Accept"}
        if wants_geojson(request.headers.get("accept")):  # CPU work: off the event loop
            return await asyncio.get_running_loop().run_in_executor(
                None, geojson_response, plan, "", headers
            )
        return Response(plan.model_dump_json(), media_type="application/json", headers=headers)
    return await _queue_job(req, request, caller, choice.reason, settings, jobs, idempotency_key)


async def _queue_job(
    req: LayoutRequest,
    request: Request,
    caller: str,
    mode_reason: str,
    settings: Settings,
    jobs: JobBackend,
    idempotency_key: str | None,
) -> Response:
    """A quality job (202), unless the queue or the caller's share of it is full."""
    loop = asyncio.get_running_loop()
    depth = await loop.run_in_executor(None, jobs.depth)
    if depth["queued"] >= settings.max_queued_jobs:
        return problem(
            429,
            "overloaded",
            "The job queue is full",
            f"{depth['queued']} jobs queued (UAVWPT_MAX_QUEUED_JOBS)",
            headers={"Retry-After": str(settings.retry_after_s)},
        )
    mine = await loop.run_in_executor(None, jobs.active, caller)
    if mine >= settings.max_queued_jobs_per_key:
        return problem(
            429,
            "rate_limited",
            "Too many jobs of this API key",
            f"{mine} queued or running (UAVWPT_MAX_QUEUED_JOBS_PER_KEY)",
            headers={"Retry-After": str(settings.retry_after_s)},
        )
    limit = min(req.time_limit_s or settings.quality_time_limit_s, settings.max_job_time_s)
    if req.callback_url:
        try:
            await loop.run_in_executor(None, check_url, req.callback_url, settings)
        except CallbackNotAllowed as exc:
            return problem(422, "callback_not_allowed", "callback_url not allowed", str(exc))
    spec = JobSpec(
        body=req.model_dump(mode="json"),
        time_limit_s=limit,
        mode_reason=mode_reason,
        callback_url=req.callback_url,
        owner=caller,
        idempotency_key=f"{len(caller)}:{caller}:{idempotency_key}"  # unambiguous
        if idempotency_key
        else None,
    )
    try:
        view, _ = await loop.run_in_executor(None, jobs.submit, spec)
    except IdempotencyConflict as exc:
        return problem(422, "idempotency_conflict", "Idempotency-Key reused", str(exc))
    prefix = API_PREFIX if request.url.path.startswith(API_PREFIX + "/") else ""
    location = f"{prefix}/jobs/{view.job_id}"  # under the path the client used
    accepted = JobAccepted(
        job_id=view.job_id, status=view.status, mode_reason=mode_reason, location=location
    )
    return JSONResponse(
        accepted.model_dump(),
        status_code=202,
        headers={
            "Location": location,
            "Retry-After": str(settings.retry_after_s),
            "x-uavwpt-mode": "quality",
        },
    )
