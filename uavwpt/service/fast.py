"""Fast mode: a plan within the request, on the service's planning threads."""

from __future__ import annotations

from ..solvers.airspace.zones import vertex_count, zone_list
from ..solvers.layout import InvalidLayout, LayoutArrays, LayoutRequest
from ..solvers.pipeline import check_reachable, plan_layout
from ..solvers.plan import Plan
from .deps import Planner
from .mode import ModeChoice, clustering_estimate_s, clustering_work, stamp_mode
from .settings import Settings


def validate_plan_request(req: LayoutRequest, settings: Settings) -> None:
    """Checks beyond the schema: the configured size limits, the work a request asks for,
    and a reachable battery."""
    if len(req.iotds) > settings.max_iotds:
        raise InvalidLayout.one("iotds", f"{len(req.iotds)} IoTDs is over the limit of "
                                         f"{settings.max_iotds} (UAVWPT_MAX_IOTDS)",
                                code="too_many_iotds")
    work = clustering_work(req)
    if work > settings.max_work:
        raise InvalidLayout.one("hover_points", f"{len(req.iotds)} IoTDs x "
                                f"{work // len(req.iotds)} hover points = {work} is over the "
                                f"limit of {settings.max_work} (UAVWPT_MAX_WORK); give fewer "
                                "hover points", code="too_much_work")
    vertices = sum(vertex_count(z) for z in zone_list(req.no_fly_zones))
    if vertices > settings.max_zone_vertices:
        raise InvalidLayout.one("no_fly_zones", f"{vertices} zone vertices is over the limit "
                                f"of {settings.max_zone_vertices} (UAVWPT_MAX_ZONE_VERTICES)",
                                code="too_many_zone_vertices")
    layout = LayoutArrays(req)
    # a lat/lon zone's edges are cut to 0.01 degrees: count what the corner graph would get
    cut = sum(len(ring.coords) - 1 for z in layout.flown_zones for p in z.shape.geoms
              for ring in [p.exterior, *p.interiors])
    if cut > settings.max_zone_vertices:
        raise InvalidLayout.one("no_fly_zones", f"{cut} zone vertices once their edges are "
                                "cut to 0.01 degrees (straight in lon/lat) is over the limit "
                                f"of {settings.max_zone_vertices} (UAVWPT_MAX_ZONE_VERTICES)",
                                code="too_many_zone_vertices")
    check_reachable(req, layout)


def check_fast_budget(req: LayoutRequest, settings: Settings) -> None:
    """A fast request whose clustering alone would outlast fast mode's cap is refused."""
    need = clustering_estimate_s(req)
    cap = fast_limit_s(req, settings)
    if need > cap:
        raise InvalidLayout.one("hover_points", f"choosing these hover points takes about "
                                f"{need:.1f} s, over the fast limit of {cap:g} s "
                                "(UAVWPT_FAST_MAX_TIME_S); use mode quality",
                                code="too_much_work")


def fast_limit_s(req: LayoutRequest, settings: Settings) -> float:
    """The whole fast plan's deadline: the request's time limit (or the default), capped."""
    return min(req.time_limit_s or settings.fast_time_limit_s, settings.fast_max_time_s)


def fast_method(req: LayoutRequest, settings: Settings, planner: Planner) -> str:
    use_slm = settings.fast_planner == "slm" and planner.slm is not None
    method = req.method or ("slm" if use_slm else "heuristic")
    if method == "slm" and planner.slm is None:
        raise InvalidLayout.one("method", "no SLM model is loaded: "
                                f"{planner.registry_error or 'the registry has none'}")
    return method


def plan_fast(req: LayoutRequest, choice: ModeChoice, settings: Settings,
              planner: Planner, waited_s: float = 0.0) -> Plan:
    """Plan in the calling thread: the request's time limit (or the default) as a cap,
    counted from the request's arrival (waited_s: the wait for this thread)."""
    cap = fast_limit_s(req, settings)
    limit = max(0.1 * cap, cap - waited_s)
    plan = plan_layout(req, method=fast_method(req, settings, planner), time_limit_s=limit,
                       slm=planner.slm)
    return stamp_mode(plan, "fast", choice.reason)
