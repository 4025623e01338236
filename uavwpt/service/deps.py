"""Typed dependencies of the routes: settings, the job back end, the fast planner."""

from __future__ import annotations

import asyncio
from dataclasses import dataclass
from typing import Annotated, Any

from fastapi import Depends, Request
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer

from . import logs
from .admission import CALLER_KEY
from .auth import ANONYMOUS
from .job_backends import JobBackend
from .metrics import Metrics
from .problems import Refused
from .settings import Settings


@dataclass
class PlanningResources:
    """What fast mode plans with: the threads, the loaded SLM and the registry's state."""

    executor: Any
    slm: Any | None
    registry: Any | None
    registry_error: str | None


# async: FastAPI runs a plain `def` dependency on a worker thread (a thread hop per
# dependency per request, for reading app.state)
async def get_settings_dep(request: Request) -> Settings:
    return request.app.state.settings


async def get_jobs(request: Request) -> JobBackend:
    return request.app.state.jobs


async def get_metrics(request: Request) -> Metrics:
    return request.app.state.metrics


async def get_resources(request: Request) -> PlanningResources:
    s = request.app.state
    return PlanningResources(s.executor, s.slm, s.registry, s.registry_error)


bearer = HTTPBearer(
    auto_error=False, description="an API key, when the service has them (UAVWPT_API_KEYS)"
)


async def get_caller(
    request: Request, _: Annotated[HTTPAuthorizationCredentials | None, Depends(bearer)]
) -> str:
    """The API key's name (raises Unauthorized), counted against the rate limit."""
    ring = request.app.state.keys
    caller = request.scope.get(CALLER_KEY)  # POST /plan: checked before its body was parsed
    if caller is None:
        caller = ANONYMOUS if ring is None else ring.identify(request.headers.get("authorization"))
    logs.caller.set(caller)
    if request.app.state.limiter is not None:
        await asyncio.get_running_loop().run_in_executor(
            None, request.app.state.limiter.hit, caller
        )
    return caller


SettingsDep = Annotated[Settings, Depends(get_settings_dep)]
CallerDep = Annotated[str, Depends(get_caller)]
JobsDep = Annotated[JobBackend, Depends(get_jobs)]
MetricsDep = Annotated[Metrics, Depends(get_metrics)]
ResourcesDep = Annotated[PlanningResources, Depends(get_resources)]


def _query_names(dependant: Any) -> set[str]:
    names = {p.alias for p in dependant.query_params}
    for sub in dependant.dependencies:
        names |= _query_names(sub)
    return names


async def reject_unknown_query(request: Request) -> None:
    """A query parameter the route does not take is a 422 (a typo such as `?staus=` must
    not pass as no filter at all)."""
    route = request.scope.get("route")
    if route is None or not hasattr(route, "dependant"):
        return
    known = _query_names(route.dependant)
    unknown = sorted(set(request.query_params) - known)
    if unknown:
        raise Refused(
            f"query.{unknown[0]}",
            f"unknown query parameter; this path takes {', '.join(sorted(known)) or 'none'}",
        )
