"""Health, readiness, the model registry and Prometheus metrics."""

from __future__ import annotations

import asyncio
from typing import Literal

from fastapi import APIRouter, Response
from fastapi.responses import JSONResponse
from prometheus_client import CONTENT_TYPE_LATEST, generate_latest
from pydantic import BaseModel, Field

from ... import __version__
from ...registry import ModelsView
from ..deps import CallerDep, JobsDep, MetricsDep, ResourcesDep, SettingsDep
from ..problems import Problem, problem

router = APIRouter(tags=["operations"])
models_router = APIRouter(tags=["models"])


class Readiness(BaseModel):
    status: Literal["ready", "not ready"]
    checks: dict[str, str] = Field(
        description="registry, queue: ok or why not; queue_backend: redis or local"
    )


@router.get("/healthz")
async def healthz() -> dict[str, str]:
    """The process is up."""
    return {"status": "ok", "version": __version__}


@router.get(
    "/readyz",
    response_model=Readiness,
    responses={503: {"model": Readiness, "description": "not ready, and why"}},
)
async def readyz(jobs: JobsDep, resources: ResourcesDep) -> Response:
    """Ready: the model registry loaded and the job queue reachable."""
    checks = {"registry": resources.registry_error or "ok"}
    queue = await asyncio.get_running_loop().run_in_executor(None, jobs.ping)
    checks["queue"] = queue or "ok"
    checks["queue_backend"] = jobs.name
    ok = resources.registry_error is None and queue is None
    body = Readiness(status="ready" if ok else "not ready", checks=checks)
    return JSONResponse(body.model_dump(), status_code=200 if ok else 503)


@models_router.get(
    "/models",
    response_model=ModelsView,
    responses={401: {"model": Problem}, 503: {"model": Problem}},
)
async def models(resources: ResourcesDep, settings: SettingsDep, caller: CallerDep) -> Response:
    """The model registry: names, versions, default, sizes and measured quality."""
    if resources.registry is None:
        return problem(
            503, "registry_unavailable", "The model registry did not load", resources.registry_error
        )
    default = resources.registry.default
    name = (
        f"slm {default.name} v{default.version}"
        if resources.slm and settings.fast_planner == "slm"
        else "heuristic"
    )
    view = ModelsView(**resources.registry.model_dump(), fast_planner=name)
    return JSONResponse(view.model_dump(mode="json"))


@router.get("/metrics", include_in_schema=False)
async def metrics(metrics: MetricsDep) -> Response:
    data = await asyncio.get_running_loop().run_in_executor(None, generate_latest, metrics.registry)
    return Response(data, media_type=CONTENT_TYPE_LATEST)
