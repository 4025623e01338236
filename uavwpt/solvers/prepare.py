"""From a validated request to the numeric layout the planning core takes alone, with every
check that needs the layout's numbers, once per request (the schema's own checks ran when
the request was parsed: `layout.parse_layout`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..schema.errors import InvalidInput
from ..schema.request import LayoutRequest
from ..schema.zones import vertex_count, zone_list
from ..units import j_to_wh
from .channel import flight_energy_j
from .layout import Layout
from .planners import planner_for


@dataclass(frozen=True)
class Limits:
    """The sizes an entry accepts (None: any); the service's come from its settings."""

    max_iotds: int | None = None
    max_work: int | None = None  # IoTDs x hover points of the clustering
    max_zone_vertices: int | None = None  # counted again after lat/lon edges are cut

    def __post_init__(self) -> None:
        for name in ("max_iotds", "max_work", "max_zone_vertices"):
            value = getattr(self, name)
            if value is not None and value < 0:
                raise ValueError(f"{name} must be at least 0, not {value}")


NO_LIMITS = Limits()


def prepare(req: LayoutRequest, limits: Limits = NO_LIMITS) -> Layout:
    """The request's layout in numbers, checked: the size limits, the zones (valid, clear
    of every depot, within the vertex limit once cut) and a battery that reaches the
    nearest IoTD, and a method whose planner plans this fleet. Raises InvalidInput naming
    the field."""
    _check_sizes(req, limits)
    if req.method is not None:  # a planner that can plan this fleet
        planner_for(req.method, req.is_fleet, asked=True)
    layout = Layout(req)
    _check_cut_vertices(layout, limits)
    check_reachable(layout)
    if layout.previous is not None:  # a re-plan: the plan being flown, checked here
        from .replanning.previous import read_previous

        layout.previous_read = read_previous(layout)
    return layout


def clustering_work(req: LayoutRequest) -> int:
    """IoTDs x hover points: the size of the clustering (its memberships, its time)."""
    n = len(req.iotds)
    hp = req.hover_points
    if hp is not None and hp.points is not None:
        return n * len(hp.points)
    if hp is not None and hp.count is not None:
        return n * hp.count
    return n * max(1, n // 3)  # the auto-K search's largest K


def _check_sizes(req: LayoutRequest, limits: Limits) -> None:
    if limits.max_iotds is not None and len(req.iotds) > limits.max_iotds:
        raise InvalidInput.one(
            "iotds",
            f"{len(req.iotds)} IoTDs is over the limit of {limits.max_iotds} (UAVWPT_MAX_IOTDS)",
            code="too_many_iotds",
        )
    work = clustering_work(req)
    if limits.max_work is not None and work > limits.max_work:
        raise InvalidInput.one(
            "hover_points",
            f"{len(req.iotds)} IoTDs x "
            f"{work // len(req.iotds)} hover points = {work} is over the "
            f"limit of {limits.max_work} (UAVWPT_MAX_WORK); give fewer "
            "hover points",
            code="too_much_work",
        )
    vertices = sum(vertex_count(z) for z in zone_list(req.no_fly_zones))
    if limits.max_zone_vertices is not None and vertices > limits.max_zone_vertices:
        raise InvalidInput.one(
            "no_fly_zones",
            f"{vertices} zone vertices is over the limit "
            f"of {limits.max_zone_vertices} (UAVWPT_MAX_ZONE_VERTICES)",
            code="too_many_zone_vertices",
        )


def _check_cut_vertices(layout: Layout, limits: Limits) -> None:
    """A lat/lon zone's edges are cut to 0.01 degrees: count what the corner graph gets."""
    if limits.max_zone_vertices is None:
        return
    cut = sum(
        len(ring.coords) - 1
        for z in layout.flown_zones
        for p in z.shape.geoms
        for ring in [p.exterior, *p.interiors]
    )
    if cut > limits.max_zone_vertices:
        raise InvalidInput.one(
            "no_fly_zones",
            f"{cut} zone vertices once their edges are "
            "cut to 0.01 degrees (straight in lon/lat) is over the limit "
            f"of {limits.max_zone_vertices} (UAVWPT_MAX_ZONE_VERTICES)",
            code="too_many_zone_vertices",
        )


def check_reachable(layout: Layout) -> None:
    """A battery (of any fleet type) that cannot fly from its depot to the nearest IoTD
    and back is bad input."""
    for i, member in enumerate(layout.fleet):
        u = member.params.uav
        nearest = float(np.hypot(*(layout.xy - layout.depots_xy[member.depot]).T).min())
        need = float(flight_energy_j(2.0 * nearest, member.params))
        if need > u.usable_j:
            loc = "uav.battery_wh" if not layout.given_fleet else f"fleet.{i}.uav.battery_wh"
            less = f" less its {u.reserve_pct:g}% reserve" if u.reserve_pct else ""
            raise InvalidInput.one(
                loc,
                f"{u.battery_wh} Wh{less} cannot reach the nearest IoTD "
                f"({nearest:.1f} m from its depot) and come back: that "
                f"flight alone needs {j_to_wh(need):.3f} Wh",
            )
