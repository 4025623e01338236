"""Fast or quality: which planner a request gets, and why."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from ..schema.request import LayoutRequest
from ..solvers.prepare import clustering_work

AUTO_FAST_TIME_S = 2.0
AUTO_FAST_MAX_K = 200
# LS-FCM's cost per IoTD x hover point, above what `uavwpt bench fast` and `bench scale`
# measure at every size (docs/measured.md); the auto-K search runs it about four times
CLUSTER_S_PER_UNIT = 1e-6
AUTO_K_RUNS = 4


def clustering_estimate_s(req: LayoutRequest) -> float:
    """About how long choosing the hover points takes, before any routing."""
    hp = req.hover_points
    if hp is not None and hp.points is not None:
        return clustering_work(req) * CLUSTER_S_PER_UNIT / 50  # an association, no LS-FCM
    runs = 1 if hp is not None and hp.count is not None else AUTO_K_RUNS
    return clustering_work(req) * CLUSTER_S_PER_UNIT * runs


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


def choose_mode(req: LayoutRequest, fast_cap_s: float = float("inf")) -> ModeChoice:
    """fast plans in the request, quality queues a job; auto picks by time limit, K and the
    estimated clustering time (over fast_cap_s: quality)."""
    if req.mode == "fast":
        return ModeChoice("fast", "requested")
    if req.mode == "quality":
        return ModeChoice("quality", "requested")
    if req.previous_plan is not None:
        return ModeChoice("fast", "auto: a re-plan (no clustering but of new IoTDs)")
    need = clustering_estimate_s(req)
    if need > fast_cap_s:
        return ModeChoice(
            "quality",
            f"auto: choosing the hover points takes about "
            f"{need:.1f} s, over fast mode's {fast_cap_s:g} s",
        )
    if req.time_limit_s is not None:
        if req.time_limit_s < AUTO_FAST_TIME_S:
            return ModeChoice(
                "fast", f"auto: time_limit_s {req.time_limit_s:g} < {AUTO_FAST_TIME_S:g} s"
            )
        return ModeChoice(
            "quality", f"auto: time_limit_s {req.time_limit_s:g} >= {AUTO_FAST_TIME_S:g} s"
        )
    k = expected_hover_points(req)
    if k <= AUTO_FAST_MAX_K:
        return ModeChoice("fast", f"auto: no time limit and K={k} <= {AUTO_FAST_MAX_K}")
    return ModeChoice("quality", f"auto: no time limit and K={k} > {AUTO_FAST_MAX_K}")
