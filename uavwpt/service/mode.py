"""Fast or quality: which planner a request gets, and why."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from ..solvers.layout import LayoutRequest
from ..solvers.plan import Plan

AUTO_FAST_TIME_S = 2.0
AUTO_FAST_MAX_K = 200


@dataclass(frozen=True)
class ModeChoice:
    mode: Literal["fast", "quality"]
    reason: str


def expected_hover_points(req: LayoutRequest) -> int:
    hp = req.hover_points
    if hp is not None and hp.count is not None:
        return hp.count
    if hp is not None and hp.points is not None:
        return len(hp.points)
    return max(1, round(len(req.iotds) / 5))  # the middle of the auto-K search


def choose_mode(req: LayoutRequest) -> ModeChoice:
    """fast plans in the request, quality queues a job; auto picks by time limit and K."""
    if req.mode == "fast":
        return ModeChoice("fast", "requested")
    if req.mode == "quality":
        return ModeChoice("quality", "requested")
    if req.time_limit_s is not None:
        if req.time_limit_s < AUTO_FAST_TIME_S:
            return ModeChoice("fast", f"auto: time_limit_s {req.time_limit_s:g} < "
                                 f"{AUTO_FAST_TIME_S:g} s")
        return ModeChoice("quality", f"auto: time_limit_s {req.time_limit_s:g} >= "
                                f"{AUTO_FAST_TIME_S:g} s")
    k = expected_hover_points(req)
    if k <= AUTO_FAST_MAX_K:
        return ModeChoice("fast", f"auto: no time limit and K={k} <= {AUTO_FAST_MAX_K}")
    return ModeChoice("quality", f"auto: no time limit and K={k} > {AUTO_FAST_MAX_K}")


def stamp_mode(plan: Plan, mode: str, reason: str) -> Plan:
    """The one place a plan is told which mode made it and why."""
    plan.summary.solver.mode = mode
    plan.summary.solver.mode_reason = reason
    return plan
