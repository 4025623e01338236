"""Fast mode: a plan within the request, on the service's planning threads."""

from __future__ import annotations

from ..schema.plan import Plan
from ..schema.request import LayoutRequest
from ..solvers.layout import Layout
from ..solvers.pipeline import plan
from ..solvers.planners import DEFAULT_PLANNER, needs
from ..solvers.prepare import Limits
from .deps import PlanningResources
from .mode import ModeChoice, clustering_estimate_s
from .problems import Refused
from .settings import Settings


def limits(settings: Settings) -> Limits:
    """The request sizes the service accepts (UAVWPT_MAX_IOTDS, _MAX_WORK,
    _MAX_ZONE_VERTICES)."""
    return Limits(settings.max_iotds, settings.max_work, settings.max_zone_vertices)


def check_fast_budget(req: LayoutRequest, settings: Settings) -> None:
    """A fast request whose clustering alone would outlast fast mode's cap is refused."""
    if req.previous_plan is not None:  # a re-plan clusters only the new IoTDs
        return
    need = clustering_estimate_s(req)
    cap = fast_limit_s(req, settings)
    if need > cap:
        raise Refused(
            "hover_points",
            f"choosing these hover points takes about "
            f"{need:.1f} s, over the fast limit of {cap:g} s "
            "(UAVWPT_FAST_MAX_TIME_S); use mode quality",
            code="too_much_work",
        )


def fast_limit_s(req: LayoutRequest, settings: Settings) -> float:
    """The whole fast plan's deadline: the request's time limit (or the default), capped."""
    return min(req.time_limit_s or settings.fast_time_limit_s, settings.fast_max_time_s)


def fast_method(req: LayoutRequest, settings: Settings, resources: PlanningResources) -> str:
    """The request's method, else the configured fast planner when its model is loaded,
    else the default resources."""
    use_slm = settings.fast_planner == "slm" and resources.slm is not None
    method = req.method or ("slm" if use_slm else DEFAULT_PLANNER)
    if needs(method) == "slm" and resources.slm is None:
        raise Refused(
            "method",
            f"no SLM model is loaded: {resources.registry_error or 'the registry has none'}",
        )
    return method


def plan_fast(
    req: LayoutRequest,
    layout: Layout,
    choice: ModeChoice,
    settings: Settings,
    resources: PlanningResources,
    waited_s: float = 0.0,
) -> Plan:
    """Plan the request's prepared layout in the calling thread: the request's time limit
    (or the default) as a cap, counted from the request's arrival (waited_s: the wait for
    this thread)."""
    cap = fast_limit_s(req, settings)
    limit = max(0.1 * cap, cap - waited_s)
    return plan(
        layout,
        method=fast_method(req, settings, resources),
        time_limit_s=limit,
        slm=resources.slm,
        mode=("fast", choice.reason),
    )
