"""Typed dependencies of the routes: settings, the job back end, the fast planner."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Any

from fastapi import Depends, Request

from .jobs import JobBackend
from .metrics import Metrics
from .settings import Settings


@dataclass
class Planner:
    """What fast mode plans with: the threads, the loaded SLM and the registry's state."""

    executor: Any
    slm: Any | None
    registry: Any | None
    registry_error: str | None


def get_settings_dep(request: Request) -> Settings:
    return request.app.state.settings


def get_jobs(request: Request) -> JobBackend:
    return request.app.state.jobs


def get_metrics(request: Request) -> Metrics:
    return request.app.state.metrics


def get_planner(request: Request) -> Planner:
    s = request.app.state
    return Planner(s.executor, s.slm, s.registry, s.registry_error)


SettingsDep = Annotated[Settings, Depends(get_settings_dep)]
JobsDep = Annotated[JobBackend, Depends(get_jobs)]
MetricsDep = Annotated[Metrics, Depends(get_metrics)]
PlannerDep = Annotated[Planner, Depends(get_planner)]
