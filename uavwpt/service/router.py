"""Fast or quality: which planner a request gets, and why."""

from __future__ import annotations

from dataclasses import dataclass

from ..solvers.layout import LayoutRequest

AUTO_FAST_TIME_S = 2.0
AUTO_FAST_MAX_K = 200


@dataclass(frozen=True)
class Route:
    mode: str  # "fast" | "quality"
    reason: str


def expected_hover_points(req: LayoutRequest) -> int:
    hp = req.hover_points
    if hp is not None and hp.count is not None:
        return hp.count
    if hp is not None and hp.points is not None:
        return len(hp.points)
    return max(1, round(len(req.iotds) / 5))  # the middle of the auto-K search


def choose_mode(req: LayoutRequest) -> Route:
    if req.mode == "fast":
        return Route("fast", "requested")
    if req.mode == "quality":
        return Route("quality", "requested")
    if req.time_limit_s is not None:
        if req.time_limit_s < AUTO_FAST_TIME_S:
            return Route("fast", f"auto: time_limit_s {req.time_limit_s:g} < "
                                 f"{AUTO_FAST_TIME_S:g} s")
        return Route("quality", f"auto: time_limit_s {req.time_limit_s:g} >= "
                                f"{AUTO_FAST_TIME_S:g} s")
    k = expected_hover_points(req)
    if k <= AUTO_FAST_MAX_K:
        return Route("fast", f"auto: no time limit and K={k} <= {AUTO_FAST_MAX_K}")
    return Route("quality", f"auto: no time limit and K={k} > {AUTO_FAST_MAX_K}")
