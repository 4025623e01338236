"""/v1/jobs: list the jobs; GET and DELETE /v1/jobs/{job_id}: a quality job's status,
plan or reason; cancel."""

from __future__ import annotations

import asyncio
from typing import Annotated

from fastapi import APIRouter, Query, Request, Response
from fastapi.responses import JSONResponse
from pydantic import BaseModel, Field

from ..deps import CallerDep, JobsDep, SettingsDep
from ..geo import GEOJSON_CONTENT, VARY, geojson_response, wants_geojson
from ..job_backends import InvalidCursor, JobFinished, JobView, Status
from ..problems import Problem, problem

router = APIRouter(tags=["jobs"])


class JobList(BaseModel):
    jobs: list[JobView] = Field(description="newest first, without their plans")
    next_cursor: str | None = Field(
        None, description="pass as `cursor` for the next page; none: this is the last"
    )


@router.get(
    "/jobs",
    response_model=JobList,
    responses={401: {"model": Problem}, 422: {"model": Problem}, 503: {"model": Problem}},
)
async def list_jobs(
    jobs: JobsDep,
    caller: CallerDep,
    status: Annotated[Status | None, Query(description="only these")] = None,
    limit: Annotated[int, Query(ge=1, le=200)] = 50,
    cursor: Annotated[str | None, Query(max_length=200)] = None,
) -> Response:
    """The jobs, newest first, a page at a time (plans left out: GET the job for it)."""
    try:
        views, nxt = await asyncio.get_running_loop().run_in_executor(
            None, jobs.list, status, limit, cursor, caller
        )
    except InvalidCursor as exc:
        return problem(422, "invalid_cursor", "Invalid cursor", str(exc))
    page = JobList(jobs=views, next_cursor=nxt)
    return JSONResponse(page.model_dump(mode="json"))


@router.get(
    "/jobs/{job_id}",
    response_model=JobView,
    responses={
        200: {
            "headers": {
                "Retry-After": {
                    "description": "while queued or running: seconds until the next poll",
                    "schema": {"type": "integer"},
                }
            }
            | VARY,
            "description": "the job; once succeeded, with `Accept: application/geo+json` "
            "its plan as GeoJSON (a 422 not_geographic for a plan without "
            "lat/lon)",
            "content": {"application/json": {}, **GEOJSON_CONTENT},
        },
        401: {"model": Problem},
        404: {"model": Problem},
        422: {"model": Problem},
        503: {"model": Problem},
    },
)
async def get_job(
    job_id: str, request: Request, jobs: JobsDep, settings: SettingsDep, caller: CallerDep
) -> Response:
    """A job's status: queued, running (with progress), succeeded (with the plan),
    failed (with the reason) or cancelled. GeoJSON asked for: the plan as GeoJSON once
    the job has succeeded, the job view until then."""
    view = await asyncio.get_running_loop().run_in_executor(None, jobs.get, job_id, caller)
    if view is None:
        return problem(404, "job_not_found", "No such job", f"no job {job_id}")
    headers = {"Vary": "Accept"}
    if view.status in ("queued", "running"):
        headers["Retry-After"] = str(settings.retry_after_s)
    if view.plan is not None and wants_geojson(request.headers.get("accept")):
        return await asyncio.get_running_loop().run_in_executor(
            None, geojson_response, view.plan, "plan.", headers
        )
    return JSONResponse(view.model_dump(mode="json"), headers=headers)


@router.delete(
    "/jobs/{job_id}",
    response_model=JobView,
    responses={
        401: {"model": Problem},
        404: {"model": Problem},
        409: {"model": Problem},
        422: {"model": Problem},
        503: {"model": Problem},
    },
)
async def cancel_job(job_id: str, jobs: JobsDep, caller: CallerDep) -> Response:
    """Cancel a queued or running job (a running one is stopped); 409 if it has ended."""
    try:
        view = await asyncio.get_running_loop().run_in_executor(None, jobs.cancel, job_id, caller)
    except JobFinished as exc:
        return problem(
            409,
            "job_finished",
            "The job has already ended",
            f"job {job_id} is {exc.view.status}; nothing to cancel",
        )
    if view is None:
        return problem(404, "job_not_found", "No such job", f"no job {job_id}")
    return JSONResponse(view.model_dump(mode="json"))
