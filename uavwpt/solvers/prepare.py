"""From a validated request to the numeric layout the planning core takes alone, with every
check that needs the layout's numbers, once per request (the schema's own checks ran when
the request was parsed: `request.parse_layout`): `prepare`, and `layout_of`, the one
builder of a Layout from a request (its checks: `checks`)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from ..schema.errors import InvalidInput
from ..schema.ids import Id
from ..schema.params import Params, UavParams
from ..schema.points import Located
from ..schema.request import ExplicitHoverPoint, LayoutRequest
from ..schema.zones import vertex_count, zone_list
from ..units import j_to_wh
from .checks import (
    check_depots_clear,
    check_reach,
    previous_frame,
    previous_plan,
    replan_points,
    replan_points_clear,
    zones_in_frame,
)
from .costs import over_alone, round_trip_j
from .geo.frame import LocalFrame
from .layout import FleetMember, Layout, PlanOptions
from .planners import NoPlanner, planner_for
from .wind.layout_air import Air, air_of
from .wind.power import ConstantPower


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
    _check_method(req)
    layout = layout_of(req)
    _check_cut_vertices(layout, limits)
    check_reachable(layout)
    return layout


def layout_of(req: LayoutRequest) -> Layout:
    """The request's Layout, with the checks its values need: a re-plan's frame, a lat/lon
    layout's reach, the zones, no depot in a zone, and the plan being flown against the
    request (`checks`). `prepare` adds the size limits, the method and the battery's
    reach."""
    depots = req.depot_list()
    # a re-plan keeps the frame of the plan being flown
    frame: LocalFrame | None = previous_frame(req)
    if frame is None and req.geographic:
        lat = np.array([p.lat for p in [*depots, *req.iotds]], dtype=float)
        lon = np.array([p.lon for p in [*depots, *req.iotds]], dtype=float)
        frame = LocalFrame.centred_on(lat, lon)
    elif frame is None and req.origin is not None:
        frame = LocalFrame(req.origin.lat, req.origin.lon)
    projected = req.geographic
    xy = _metres(req.iotds, frame, projected)
    depot_ids: list[Id] = [d.id for d in depots]
    depots_xy = _metres(depots, frame, projected)
    index = {d: i for i, d in enumerate(depot_ids)}
    fleet = [
        FleetMember(
            f.id,
            Params(uav=f.uav, channel=req.channel),
            0 if f.depot is None else index[f.depot],
            _route_cap(f.count, f.uav),
        )
        for f in req.fleet_list()
    ]
    pts = req.hover_points.points if req.hover_points and req.hover_points.points else []
    ids: list[Id] = [d.id for d in req.iotds]
    if projected:
        check_reach(xy, depots_xy)
    zones = zones_in_frame(req, frame, projected)
    altitudes = {m.params.uav.altitude_m for m in fleet}
    # the zones of any type: one set of legs for the fleet (see docs/airspace.md)
    flown_zones = [z for z in zones if any(z.applies_at(a) for a in altitudes)]
    check_depots_clear(depot_ids, depots_xy, flown_zones, req.airspace.margin_m)
    previous = previous_plan(req, fleet, depot_ids, frame)
    explicit_xy = _metres(pts, frame, projected) if pts else np.zeros((0, 2))
    if previous is not None and pts:
        replan_points(pts, explicit_xy, ids, previous)
    air = _air(req, frame)
    if air is not None:
        fleet = _hovering_in(air, fleet)
    layout = Layout(
        frame=frame,
        projected=projected,
        ids=ids,
        xy=xy,
        data_mb=np.array([d.data_mb for d in req.iotds], dtype=float),
        priority=np.array([d.priority for d in req.iotds], dtype=np.int64),
        depot_ids=depot_ids,
        depots_xy=depots_xy,
        fleet=fleet,
        design=req.design_index,
        params=req.params if air is None else fleet[req.design_index].params,
        is_fleet=req.is_fleet,
        given_fleet=req.fleet is not None,
        channel=req.channel,
        hover_count=req.hover_points.count if req.hover_points else None,
        explicit_ids=[p.id for p in pts],
        explicit_xy=explicit_xy,
        explicit_labels=_explicit_labels(pts, ids),
        options=PlanOptions(
            req.method,
            req.time_limit_s,
            req.seed,
            req.agentic_config,
            req.start_time,
            req.objective,
            req.makespan_limit_s,
            req.makespan_tolerance_pct,
        ),
        margin_m=req.airspace.margin_m,
        zones=zones,
        zone_polygons=[z.polygon for z in zone_list(req.no_fly_zones)],  # as given
        flown_zones=flown_zones,
        previous=previous,
        air=air,
        wind=req.wind,
    )
    if previous is not None and pts:
        replan_points_clear(layout, previous)
    return layout


def _air(req: LayoutRequest, frame: LocalFrame | None) -> Air | None:
    """The request's wind in the planning frame with each type's power model (None: still
    air, constant power); a field whose points do not fit the layout is bad input."""
    spec = req.wind
    if spec is not None and spec.points is not None:
        if spec.geographic and frame is None:
            raise InvalidInput.one(
                "wind.points", "lat, lon points need a lat/lon layout or an origin"
            )
        if not spec.geographic and req.geographic:
            raise InvalidInput.one("wind.points", "give lat, lon as the layout's points are")
    try:
        return air_of(spec, frame, [f.uav for f in req.fleet_list()])
    except ValueError as exc:
        raise InvalidInput.one("wind.points", str(exc)) from None


def _hovering_in(air: Air, fleet: list[FleetMember]) -> list[FleetMember]:
    """Each type's hover power in the air: P(|w|) on a power curve (the constant model's
    own otherwise, and where the type cannot hold a hover: it does not fly)."""
    out = []
    for t, m in enumerate(fleet):
        power = air.hover_power_w(t)
        if isinstance(air.models[t], ConstantPower) or not np.isfinite(power):
            out.append(m)
            continue
        uav = m.params.uav.model_copy(update={"hover_power_w": power})
        out.append(replace(m, params=m.params.model_copy(update={"uav": uav})))
    return out


def _metres(points: Sequence[Located], frame: LocalFrame | None, projected: bool) -> np.ndarray:
    """(n, 2) x, y of the points in the planning frame (Layout.metres)."""
    if not projected:
        return np.array([[p.x, p.y] for p in points], dtype=float).reshape(-1, 2)
    assert frame is not None
    x, y = frame.to_xy([p.lat for p in points], [p.lon for p in points])
    return np.column_stack([x, y]).reshape(-1, 2)


def _route_cap(count: int | None, uav: UavParams) -> int | None:
    """The most routes of a type: its count, and its packs when they are not recharged
    (each sortie flies one)."""
    if uav.packs is None or uav.recharge_s is not None:
        return count
    return uav.packs if count is None else min(count, uav.packs)


def _explicit_labels(points: list[ExplicitHoverPoint], ids: list[Id]) -> np.ndarray | None:
    if not points or points[0].iotd_ids is None:
        return None
    index = {iid: i for i, iid in enumerate(ids)}
    labels = np.full(len(ids), -1, dtype=np.int64)
    for k, p in enumerate(points):
        for iid in p.iotd_ids or []:
            labels[index[iid]] = k
    return labels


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


def _check_method(req: LayoutRequest) -> None:
    """A method the request asks for whose planner plans this fleet."""
    if req.method is None:
        return
    try:
        planner_for(req.method, req.is_fleet, asked=True)
    except NoPlanner as exc:
        raise InvalidInput.one("method", exc.msg) from exc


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
        if u.power_model.kind != "constant":  # a curve: routing says what it cannot reach
            continue
        nearest = float(np.hypot(*(layout.xy - layout.depots_xy[member.depot]).T).min())
        need = float(round_trip_j(nearest, nearest, member.params))
        if over_alone(need, 0.0, 0.0, u)[1]:
            loc = "uav.battery_wh" if not layout.given_fleet else f"fleet.{i}.uav.battery_wh"
            less = f" less its {u.reserve_pct:g}% reserve" if u.reserve_pct else ""
            raise InvalidInput.one(
                loc,
                f"{u.battery_wh} Wh{less} cannot reach the nearest IoTD "
                f"({nearest:.1f} m from its depot) and come back: that "
                f"flight alone needs {j_to_wh(need):.3f} Wh",
            )
