"""GET and DELETE /jobs/{job_id}: a quality job's status, plan or reason; cancel."""

from __future__ import annotations

import asyncio

from fastapi import APIRouter, Response
from fastapi.responses import JSONResponse

from ..deps import JobsDep, SettingsDep
from ..errors import Problem, problem
from ..jobs import JobView

router = APIRouter()


@router.get("/jobs/{job_id}", response_model=JobView,
            responses={404: {"model": Problem}, 503: {"model": Problem}})
async def get_job(job_id: str, jobs: JobsDep, settings: SettingsDep) -> Response:
    """A job's status: queued, running (with progress), succeeded (with the plan),
    failed (with the reason) or cancelled."""
    view = await asyncio.get_running_loop().run_in_executor(None, jobs.get, job_id)
    if view is None:
        return problem(404, "job_not_found", "No such job", f"no job {job_id}")
    headers = {}
    if view.status in ("queued", "running"):
        headers["Retry-After"] = str(settings.retry_after_s)
    return JSONResponse(view.model_dump(mode="json"), headers=headers)


@router.delete("/jobs/{job_id}", response_model=JobView,
               responses={404: {"model": Problem}, 503: {"model": Problem}})
async def delete_job(job_id: str, jobs: JobsDep) -> Response:
    """Cancel a queued or running job (a running one is stopped)."""
    view = await asyncio.get_running_loop().run_in_executor(None, jobs.cancel, job_id)
    if view is None:
        return problem(404, "job_not_found", "No such job", f"no job {job_id}")
    return JSONResponse(view.model_dump(mode="json"))
