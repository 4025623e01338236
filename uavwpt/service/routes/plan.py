"""POST /plan: a fast plan (200) or a quality job (202)."""

from __future__ import annotations

import asyncio
from typing import Annotated

from fastapi import APIRouter, Body, Header, Request, Response
from fastapi.responses import JSONResponse
from pydantic import BaseModel, Field

from ...solvers.layout import LayoutRequest
from ...solvers.plan import SCHEMA_VERSION, Plan
from ..callbacks import CallbackNotAllowed, check_url
from ..deps import JobsDep, MetricsDep, PlannerDep, SettingsDep
from ..errors import Problem, problem
from ..examples import PLAN_EXAMPLE, REQUEST_EXAMPLES
from ..fast import plan_fast, validate_plan_request
from ..jobs import IdempotencyConflict, JobSpec, Status
from ..mode import choose_mode

router = APIRouter(tags=["plans"])
API_PREFIX = "/v1"


class JobAccepted(BaseModel):
    schema_version: str = SCHEMA_VERSION
    job_id: str
    status: Status
    mode: str = "quality"
    mode_reason: str | None = None
    location: str = Field(description="the job's URL: GET it for progress and the plan")


ACCEPTED_HEADERS = {
    "Location": {"description": "the job: GET for status and plan, DELETE to cancel",
                 "schema": {"type": "string"}},
    "Retry-After": {"description": "seconds to wait before the first poll",
                    "schema": {"type": "integer"}},
}


@router.post("/plan", response_model=Plan, status_code=200,
             responses={200: {"description": "a fast plan",
                              "content": {"application/json": {"example": PLAN_EXAMPLE}}},
                        202: {"model": JobAccepted, "description": "quality job queued",
                              "headers": ACCEPTED_HEADERS},
                        413: {"model": Problem}, 422: {"model": Problem},
                        503: {"model": Problem}})
async def post_plan(req: Annotated[LayoutRequest, Body(openapi_examples=REQUEST_EXAMPLES)],
                    request: Request, settings: SettingsDep, jobs: JobsDep,
                    planner: PlannerDep, metrics: MetricsDep,
                    idempotency_key: Annotated[str | None, Header(max_length=200)] = None
                    ) -> Response:
    """Plan a layout. fast: the plan (200); quality: a job (202); auto picks."""
    validate_plan_request(req, settings)
    choice = choose_mode(req)
    if choice.mode == "fast":
        plan = await asyncio.get_running_loop().run_in_executor(
            planner.executor, plan_fast, req, choice, settings, planner)
        metrics.observe_stages(plan.summary.timings_ms, plan.summary.solver.model)
        metrics.observe_plan(plan.summary, "fast")
        return Response(plan.model_dump_json(), media_type="application/json",
                        headers={"x-uavwpt-mode": "fast"})
    limit = min(req.time_limit_s or settings.quality_time_limit_s, settings.max_job_time_s)
    if req.callback_url:
        try:
            await asyncio.get_running_loop().run_in_executor(None, check_url, req.callback_url,
                                                             settings)
        except CallbackNotAllowed as exc:
            return problem(422, "callback_not_allowed", "callback_url not allowed", str(exc))
    spec = JobSpec(body=req.model_dump(mode="json"), time_limit_s=limit,
                   mode_reason=choice.reason, idempotency_key=idempotency_key,
                   callback_url=req.callback_url)
    try:
        view, _ = jobs.submit(spec)
    except IdempotencyConflict as exc:
        return problem(422, "idempotency_conflict", "Idempotency-Key reused", str(exc))
    prefix = API_PREFIX if request.url.path.startswith(API_PREFIX + "/") else ""
    location = f"{prefix}/jobs/{view.job_id}"  # under the path the client used
    accepted = JobAccepted(job_id=view.job_id, status=view.status, mode_reason=choice.reason,
                           location=location)
    return JSONResponse(accepted.model_dump(), status_code=202,
                        headers={"Location": location,
                                 "Retry-After": str(settings.retry_after_s),
                                 "x-uavwpt-mode": "quality"})
