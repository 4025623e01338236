"""The request's checks that need the layout's numbers, as `prepare.layout_of` runs them
while it builds the Layout: a re-plan's frame, the reach of a lat/lon layout, the zones
(valid, in the request's kind, near the layout; projected once), no depot in a zone, and
the plan being flown against the request. Each raises InvalidInput naming the field."""

from __future__ import annotations

import json
import threading
from collections import OrderedDict

import numpy as np

from ..schema.errors import FieldError, InvalidInput
from ..schema.ids import Id
from ..schema.plan import AllocationOut, HoverPointOut, Plan, RouteOut
from ..schema.replan import INVALID_PREVIOUS_PLAN, RouteState
from ..schema.request import ExplicitHoverPoint, LayoutRequest
from ..schema.zones import NoFlyZone, polygons_of, zone_list
from .airspace.frame_zones import Zone, ZoneError, project_zones
from .geo.frame import LocalFrame
from .layout import FAR_ZONE_M, MAX_GEO_RADIUS_M, FleetMember, Layout
from .replanning.previous import (
    PreviousAllocation,
    PreviousHoverPoint,
    PreviousPlan,
    PreviousRoute,
    PreviousStep,
    RouteNow,
    default_disruption_j,
)


def previous_frame(req: LayoutRequest) -> LocalFrame | None:
    """A re-plan's frame: the previous plan's, which must be of the request's kind (its
    x, y are the ones the re-plan keeps); None when not a re-plan or a local frame."""
    prev = req.previous
    if prev is None:
        return None
    frame = prev.summary.frame
    loc, code = "previous_plan.summary.frame", "invalid_previous_plan"
    geographic = req.geographic or req.origin is not None
    if (frame.kind == "aeqd") != geographic:
        said = "lat/lon" if frame.kind == "aeqd" else "local metres"
        raise InvalidInput.one(
            loc,
            f"the previous plan is in {said}, the request is not: "
            "give the layout in the previous plan's kind",
            code,
        )
    if frame.kind == "local":
        return None
    assert frame.origin is not None and frame.origin.lat is not None
    if req.origin is not None and (req.origin.lat, req.origin.lon) != (
        frame.origin.lat,
        frame.origin.lon,
    ):
        raise InvalidInput.one(
            "origin",
            "another frame than the previous plan's origin "
            f"({frame.origin.lat}, {frame.origin.lon})",
            code,
        )
    assert frame.origin.lon is not None
    return LocalFrame(frame.origin.lat, frame.origin.lon)


def check_reach(xy: np.ndarray, depots_xy: np.ndarray) -> None:
    """A lat/lon layout within MAX_GEO_RADIUS_M of its frame's centre."""
    far = float(np.hypot(*np.vstack([xy, depots_xy]).T).max())
    if far > MAX_GEO_RADIUS_M:
        raise InvalidInput.one(
            "iotds",
            f"the layout reaches {far / 1000:.0f} km "
            f"from its centre; lat/lon layouts are planned on a "
            f"local frame good to 0.1% within "
            f"{MAX_GEO_RADIUS_M / 1000:.0f} km",
        )


def zones_in_frame(req: LayoutRequest, frame: LocalFrame | None, projected: bool) -> list[Zone]:
    """The request's zones in the planning frame, checked and projected. A service is sent
    the same zones again and again: the last few projections are kept, keyed by the zones
    as given and the frame, so that a repeated set is not projected again."""
    zones = zone_list(req.no_fly_zones)
    if not zones:
        return []
    key = (
        json.dumps([z.model_dump(mode="json") for z in zones]),
        projected,
        None if frame is None else (frame.origin_lat, frame.origin_lon),
    )
    with _PROJECTED_LOCK:
        kept = _PROJECTED.get(key)
        if kept is not None:
            _PROJECTED.move_to_end(key)
            return list(kept)
    try:
        made = _project(zones, frame, projected)
    except ZoneError as exc:
        raise InvalidInput.one(exc.loc, exc.msg, "invalid_zone") from exc
    with _PROJECTED_LOCK:
        _PROJECTED[key] = made
        while len(_PROJECTED) > KEPT_PROJECTIONS:
            _PROJECTED.popitem(last=False)
    return list(made)


KEPT_PROJECTIONS = 8  # zone sets; a Zone is immutable, so layouts share them
_PROJECTED: OrderedDict[tuple, list[Zone]] = OrderedDict()
_PROJECTED_LOCK = threading.Lock()


def _project(zones: list[NoFlyZone], frame: LocalFrame | None, projected: bool) -> list[Zone]:
    """The zones in the planning frame; a lat/lon request's zones must be in [lon, lat]
    degrees, and within the reach of its frame."""
    if not projected:
        return project_zones(
            zones, lambda x, y: (np.asarray(x, float), np.asarray(y, float)), False
        )
    assert frame is not None
    for i, zone in enumerate(zones):
        ring_pts = [p for poly in polygons_of(zone.polygon) for r in poly for p in r]
        if any(not (-180 <= p[0] <= 180 and -90 <= p[1] <= 90) for p in ring_pts):
            raise ZoneError(
                f"no_fly_zones.{i}.polygon",
                f"zone {zone.id!r}: the "
                "request is in lat/lon, so its zones are [lon, lat] "
                "degrees; these positions are not",
            )
        near = frame.distance_m([p[1] for p in ring_pts], [p[0] for p in ring_pts]).min()
        if near > FAR_ZONE_M:
            raise ZoneError(
                f"no_fly_zones.{i}.polygon",
                f"zone {zone.id!r} lies "
                f"{near / 1000:.0f} km from the layout's centre; zones "
                f"must come within {FAR_ZONE_M / 1000:.0f} km of it "
                "(leave out the far ones)",
            )
    return project_zones(zones, lambda lon, lat: frame.to_xy(lat, lon), True)


def check_depots_clear(
    depot_ids: list[Id], depots_xy: np.ndarray, flown_zones: list[Zone], margin_m: float
) -> None:
    """No depot within a zone the fleet avoids, with the margin (the legs keep the margin
    and a little: DELTA_M)."""
    import shapely

    from .airspace.legs import DELTA_M

    for d, xy in enumerate(depots_xy):
        for z in flown_zones:
            gap = float(shapely.distance(shapely.points(xy), z.shape))
            if gap <= margin_m + 2 * DELTA_M:
                where = "inside" if gap == 0 else f"{gap:.3f} m from"
                raise InvalidInput.one(
                    z.loc,
                    f"depot {depot_ids[d]!r} is {where} zone "
                    f"{z.id!r}; routes start and end there, so it must "
                    f"lie outside it and airspace.margin_m "
                    f"({margin_m:g} m) away",
                    "depot_in_no_fly_zone",
                )


def previous_plan(
    req: LayoutRequest, fleet: list[FleetMember], depot_ids: list[Id], frame: LocalFrame | None
) -> PreviousPlan | None:
    """A re-plan's previous plan and fleet state, checked against the request
    (`_check_previous`), as the re-planner takes them; None when the request is not a
    re-plan."""
    plan = req.previous
    if plan is None:
        return None
    fleet_state = list(req.fleet_state or [])
    route_type = _check_previous(plan, fleet_state, fleet, depot_ids)
    given = req.replan.disruption_j if req.replan else None
    default = given is None
    dj = (
        default_disruption_j([r.energy_j.total for r in plan.routes if r.hover_point_ids])
        if default
        else float(given or 0.0)
    )
    hover_points = tuple(_hover_point(h) for h in plan.hover_points)
    return PreviousPlan(
        routes={r.uav: _route(r, route_type[r.uav]) for r in plan.routes},
        route_type=route_type,
        hover_points=hover_points,
        hover={h.id: h for h in hover_points},
        allocation={a.iotd_id: _allocation(a) for a in plan.allocations},
        state={s.route: _route_now(s, frame) for s in fleet_state},
        disruption_j=dj,
        disruption_default=default,
    )


def _check_previous(
    plan: Plan, fleet_state: list[RouteState], fleet: list[FleetMember], depot_ids: list[Id]
) -> dict[int, int]:
    """Each previous route's fleet type (uav -> index into fleet); a mismatch with the
    request is an InvalidInput with code invalid_previous_plan naming each field."""
    errors: list[FieldError] = []
    types = {m.name: t for t, m in enumerate(fleet)}
    hover = {h.id for h in plan.hover_points}
    route_type: dict[int, int] = {}
    for i, r in enumerate(plan.routes):
        errors += _route_errors(fleet, depot_ids, f"previous_plan.routes.{i}", r, types, hover)
        if r.uav_type in types:
            route_type[r.uav] = types[r.uav_type]
    routes = {r.uav: r for r in plan.routes}
    if len(routes) != len(plan.routes):
        errors.append(FieldError(loc="previous_plan.routes", msg="two routes with one uav"))
    for i, s in enumerate(fleet_state):
        errors += _state_errors(f"fleet_state.{i}", s, routes)
    for t, member in enumerate(fleet):
        frames = member.params.uav.airframes
        aloft = sum(1 for s in fleet_state if s.status == "flying" and route_type.get(s.route) == t)
        if frames is not None and aloft > frames:
            errors.append(
                FieldError(
                    loc="fleet_state",
                    msg=f"{aloft} routes of "
                    f"{member.name!r} in flight, more than its {frames} "
                    "airframes",
                )
            )
    if errors:
        raise InvalidInput(errors, INVALID_PREVIOUS_PLAN)
    return route_type


def _hover_point(h: HoverPointOut) -> PreviousHoverPoint:
    return PreviousHoverPoint(
        h.id,
        h.x,
        h.y,
        h.lat,
        h.lon,
        h.uav_type,
        tuple(h.iotd_ids),
        h.data_mb,
        h.charge_s,
        h.collect_s,
        h.energy_j,
        h.served_before,
    )


def _allocation(a: AllocationOut) -> PreviousAllocation:
    return PreviousAllocation(
        a.iotd_id, a.hover_point_id, a.x, a.y, a.lat, a.lon, a.charge_s, a.collect_s, a.harvested_j
    )


def _route(route: RouteOut, type_: int) -> PreviousRoute:
    return PreviousRoute(
        route.uav,
        type_,
        route.airframe,
        tuple(route.hover_point_ids),
        tuple(route.served_hover_point_ids),
        tuple(
            PreviousStep(s.type, s.hover_point_id, s.x, s.y, s.arrival_s, s.departure_s)
            for s in route.steps
        ),
    )


def _route_now(state: RouteState, frame: LocalFrame | None) -> RouteNow:
    """A started route's state, its position (flying) in the planning frame."""
    xy = None
    pos = state.position
    if state.status == "flying" and pos is not None:
        if pos.geographic:
            assert frame is not None
            x, y = frame.to_xy([pos.lat], [pos.lon])
            xy = np.array([float(np.ravel(x)[0]), float(np.ravel(y)[0])])
        else:
            xy = np.array([pos.x, pos.y], float)
    return RouteNow(
        state.route, state.status, xy, state.battery_left_wh, state.data_mb, tuple(state.done)
    )


def _route_errors(
    fleet: list[FleetMember],
    depot_ids: list[Id],
    loc: str,
    route: RouteOut,
    types: dict[str, int],
    hover: set[Id],
) -> list[FieldError]:
    """A previous route of a type the fleet has, based where the type is, over known
    hover points."""
    if route.uav_type not in types:
        return [
            FieldError(
                loc=f"{loc}.uav_type",
                msg=f"UAV type {route.uav_type!r} is not in the request's fleet {list(types)[:10]}",
            )
        ]
    member = fleet[types[route.uav_type]]
    out = []
    if route.depot != depot_ids[member.depot]:
        out.append(
            FieldError(
                loc=f"{loc}.depot",
                msg=f"depot {route.depot!r}, the request "
                f"bases {route.uav_type!r} at "
                f"{depot_ids[member.depot]!r}",
            )
        )
    unknown = [h for h in [*route.hover_point_ids, *route.served_hover_point_ids] if h not in hover]
    if unknown:
        out.append(
            FieldError(loc=f"{loc}.hover_point_ids", msg=f"unknown hover points {unknown[:5]}")
        )
    return out


def _state_errors(loc: str, state: RouteState, routes: dict[int, RouteOut]) -> list[FieldError]:
    """A state of a route the previous plan has, done on that route."""
    route = routes.get(state.route)
    if route is None:
        return [
            FieldError(
                loc=f"{loc}.route",
                msg=f"unknown route {state.route} (the "
                f"previous plan's routes[].uav: {sorted(routes)[:10]})",
            )
        ]
    own = set(route.hover_point_ids) | set(route.served_hover_point_ids)
    other = [h for h in state.done if h not in own]
    if other:
        return [
            FieldError(
                loc=f"{loc}.done", msg=f"hover points {other[:5]} are not on route {state.route}"
            )
        ]
    return []


POSITION_TOLERANCE_M = 0.01  # a kept hover point's position given again, read as the same


def fixed_hover_points(prev: PreviousPlan) -> tuple[dict[Id, str], dict[Id, str]]:
    """The previous plan's hover points a re-plan cannot move, each with why: those
    served (by a route not lost: the data is collected there) and the next stops of
    flying UAVs (each hovers there or is on its way)."""
    served = {h.id: "was served before" for h in prev.hover_points if h.served_before}
    next_stops: dict[Id, str] = {}
    for r in prev.routes.values():
        st = prev.state.get(r.uav)
        if st is None:
            continue
        if st.status == "lost":  # what it served is released: served again
            for h in r.served_hover_point_ids:
                served.pop(h, None)
            continue
        served |= {h: f"was served by route {r.uav}" for h in st.done}
        rest = [h for h in r.hover_point_ids if h not in set(st.done)]
        if st.status == "flying" and rest:
            next_stops[rest[0]] = f"is the next stop of route {r.uav}, in flight"
    return served, next_stops


def replan_points(
    points: list[ExplicitHoverPoint], xy: np.ndarray, ids: list[Id], prev: PreviousPlan
) -> None:
    """A re-plan's explicit hover points against the plan being flown: a served or
    in-flight one at its position; a served one serving only its own IoTDs; with
    iotd_ids, every IoTD not served yet given a point; without, a point left to fly."""
    served, next_stops = fixed_hover_points(prev)
    fixed = served | next_stops
    errors: list[FieldError] = []
    for k, p in enumerate(points):
        if p.id not in fixed:
            continue
        h = prev.hover[p.id]
        if float(np.hypot(xy[k, 0] - h.x, xy[k, 1] - h.y)) > POSITION_TOLERANCE_M:
            errors.append(
                FieldError(
                    loc=f"hover_points.points.{k}",
                    msg=f"hover point {p.id!r} {fixed[p.id]}, so it keeps its position "
                    f"in the previous plan (x={h.x:.2f}, y={h.y:.2f} m): give it there, "
                    "or leave it out",
                )
            )
    at = {i: h for h in served for i in prev.hover[h].iotd_ids}  # IoTD -> where served
    for k, p in enumerate(points):
        other = [i for i in p.iotd_ids or [] if i in at and at[i] != p.id]
        if other:
            errors.append(
                FieldError(
                    loc=f"hover_points.points.{k}.iotd_ids",
                    msg=f"IoTDs {other[:5]} were served before the re-plan (at hover "
                    f"points {sorted({at[i] for i in other}, key=str)[:5]})",
                )
            )
        if p.id in served:
            more = [i for i in p.iotd_ids or [] if at.get(i) != p.id]
            if more:
                errors.append(
                    FieldError(
                        loc=f"hover_points.points.{k}.iotd_ids",
                        msg=f"hover point {p.id!r} {fixed[p.id]} and is not flown again: "
                        f"give IoTDs {more[:5]} another point",
                    )
                )
    errors += _unserved_errors(points, ids, at, set(served))
    if errors:
        raise InvalidInput(errors)


def replan_points_clear(layout: Layout, prev: PreviousPlan) -> None:
    """A re-plan flies its explicit hover points where they are given: each one left to
    fly lies outside every no-fly zone the fleet flies in, with the margin."""
    ob = layout.obstacles
    if ob is None or not layout.explicit_ids:
        return
    served, _ = fixed_hover_points(prev)
    inside = ob.inside(layout.explicit_xy)
    errors = [
        FieldError(
            loc=f"hover_points.points.{k}",
            msg=f"hover point {layout.explicit_ids[k]!r} lies in a no-fly zone or within its "
            f"{layout.margin_m:g} m margin: a re-plan flies to its hover points where they "
            "are given",
        )
        for k in np.flatnonzero(inside).tolist()
        if layout.explicit_ids[k] not in served
    ]
    if errors:
        raise InvalidInput(errors)


def _unserved_errors(
    points: list[ExplicitHoverPoint], ids: list[Id], at: dict[Id, Id], served: set[Id]
) -> list[FieldError]:
    """Every IoTD not served yet has a point to be served from: with iotd_ids, one that
    names it; without, any point that is not served already."""
    todo = [i for i in ids if i not in at]
    if not todo:
        return []
    if points[0].iotd_ids is not None:
        given = {i for p in points for i in p.iotd_ids or []}
        missing = [i for i in todo if i not in given]
        if missing:
            return [
                FieldError(
                    loc="hover_points.points.iotd_ids",
                    msg=f"IoTDs not assigned {missing[:5]}: not served yet, each needs "
                    "a point (a left-out point's IoTDs too)",
                )
            ]
        return []
    if all(p.id in served for p in points):
        return [
            FieldError(
                loc="hover_points.points",
                msg=f"every point given was served before: IoTDs {todo[:5]} not served "
                "yet need a point to be served from",
            )
        ]
    return []
