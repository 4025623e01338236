"""Fast mode: a plan within the request, on the service's planning threads."""

from __future__ import annotations

from ..solvers.layout import InvalidLayout, LayoutArrays, LayoutRequest
from ..solvers.pipeline import check_reachable, plan_layout
from ..solvers.plan import Plan
from .deps import Planner
from .mode import ModeChoice, stamp_mode
from .settings import Settings


def validate_plan_request(req: LayoutRequest, settings: Settings) -> None:
    """Checks beyond the schema: the configured size limit and a reachable battery."""
    if len(req.iotds) > settings.max_iotds:
        raise InvalidLayout.one("iotds", f"{len(req.iotds)} IoTDs is over the limit of "
                                         f"{settings.max_iotds} (UAVWPT_MAX_IOTDS)",
                                code="too_many_iotds")
    check_reachable(req, LayoutArrays(req))


def fast_method(req: LayoutRequest, settings: Settings, planner: Planner) -> str:
    use_slm = settings.fast_planner == "slm" and planner.slm is not None
    method = req.method or ("slm" if use_slm else "heuristic")
    if method == "slm" and planner.slm is None:
        raise InvalidLayout.one("method", "no SLM model is loaded: "
                                f"{planner.registry_error or 'the registry has none'}")
    return method


def plan_fast(req: LayoutRequest, choice: ModeChoice, settings: Settings,
              planner: Planner) -> Plan:
    """Plan in the calling thread: the request's time limit (or the default) as a cap."""
    limit = min(req.time_limit_s or settings.fast_time_limit_s, settings.fast_max_time_s)
    plan = plan_layout(req, method=fast_method(req, settings, planner), time_limit_s=limit,
                       slm=planner.slm)
    return stamp_mode(plan, "fast", choice.reason)
