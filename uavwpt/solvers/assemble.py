"""The plan, built once from a planner's or the re-planner's Solution: hover points, routes
with their timelines, allocations, the unassigned with their reasons, the summary."""

from __future__ import annotations

import time
from datetime import datetime

import numpy as np
from pydantic import TypeAdapter

from ..schema.params import UavParams
from ..schema.plan import (
    AirspaceOut,
    AllocationOut,
    DepotOut,
    EnergyParts,
    Frame,
    GeoPoint,
    HoverPointOut,
    Plan,
    RouteOut,
    Solver,
    Step,
    Summary,
    Unassigned,
    ZoneOut,
)
from ..units import j_to_wh
from .airspace.legs import Legs
from .evaluate import PlanEvaluation, TimelineStep
from .hover_points import HoverPoints
from .layout import Layout
from .solution import Solution, Vehicle
from .sorties.schedule import Schedule
from .sorties.schedule_out import (
    Placement,
    airframes_out,
    clock,
    placement,
    schedule_violations,
)

_ALLOCATIONS = TypeAdapter(list[AllocationOut])
_HOVER_POINTS = TypeAdapter(list[HoverPointOut])
_STEPS = TypeAdapter(list[Step])


def to_plan(layout: Layout, solution: Solution) -> Plan:
    """The plan of `solution` for `layout` (the request's; the solution's `iotds` is the
    layout its labels index), built once."""
    s = solution
    lay = s.iotds
    ev = s.evaluation
    opts = layout.options
    names = [m.name for m in layout.fleet]
    places = _placements(s.schedule, names)
    routes = [_route_out(lay, s, r, opts.start_time, places.get(r)) for r in range(len(s.routes))]
    hover_points = _hover_points_out(lay, s.hover_points, s.labels, ev)
    iotd_geo = _geo(lay, lay.xy)
    allocations = _allocations_out(lay, s.hover_points, s.labels, ev, iotd_geo)
    if s.served_before is not None:
        hover_points += list(s.served_before.hover_points)
        allocations += list(s.served_before.allocations)
    summary = _summary(lay, s, len(hover_points))
    airframes = None
    if s.schedule is not None:
        airframes = airframes_out(s.schedule, routes, names, opts.start_time)
        late = schedule_violations(s.schedule, routes, names, opts.makespan_limit_s)
        violations = summary.violations + late
        summary = summary.model_copy(
            update={
                "makespan_s": s.schedule.makespan_s,
                "makespan_bound_s": s.schedule.bound_s,
                "packs_used": s.schedule.packs_used,
                "violations": violations,
                "feasible": summary.feasible and not violations,
            }
        )
    summary.timings_ms["total"] = round((time.perf_counter() - s.started_s) * 1e3, 3)
    return Plan(
        depots=_depots_out(lay),
        hover_points=hover_points,
        routes=routes,
        allocations=allocations,
        unassigned=_unassigned_out(lay, s, iotd_geo),
        summary=summary,
        airspace=airspace_out(layout, s.legs),
        changes=s.changes,
        schedule=airframes,
    )


def _placements(schedule: Schedule | None, names: list[str]) -> dict[int, Placement]:
    """Each scheduled route's airframe, sortie and take-off."""
    if schedule is None:
        return {}
    return {
        x.route: placement(x, names[ts.fleet_type]) for ts in schedule.types for x in ts.sorties
    }


def _route_out(
    layout: Layout, s: Solution, r: int, start_time: datetime | None, place: Placement | None
) -> RouteOut:
    """Route r with its figures and timeline, from its take-off on its airframe (a
    schedule's), as its vehicle (a re-plan's)."""
    ev = s.evaluation
    member = layout.fleet[s.route_types[r]]
    route = RouteOut(
        uav=r,
        uav_type=member.name,
        depot=layout.depot_ids[member.depot],
        hover_point_ids=[s.hover_points.ids[k] for k in s.routes[r]],
        length_m=float(ev.length_m[r]),
        flight_s=float(ev.flight_s[r]),
        duration_s=ev.steps[r][-1].arrival_s,
        data_mb=float(ev.route_data_mb[r]),
        energy_j=ev.route_energy[r],
        battery_used=float(ev.battery_used[r]),
        reserve_j=_reserve_j(member.params.uav),
        steps=steps_out(layout, ev.steps[r], start_time, place.offset_s if place else 0.0),
        airframe=place.airframe if place else None,
        sortie=place.sortie if place else None,
    )
    if s.vehicles is None:
        return route
    return _as_vehicle(route, s.vehicles[r], place is not None)


def _as_vehicle(route: RouteOut, v: Vehicle, scheduled: bool) -> RouteOut:
    """The route as its vehicle in a re-plan: its id, state and what it served; its end
    shift counts a later take-off of a route not begun (scheduled on its airframe)."""
    end_shift_s = None
    if v.previous_end_s is not None:
        end_shift_s = route.duration_s - (v.previous_end_s - v.was_at_s)
        if scheduled and not v.flying:
            end_shift_s += route.steps[0].arrival_s
    return route.model_copy(
        update={
            "uav": v.uav,
            "status": "flying" if v.flying else "planned",
            "served_hover_point_ids": list(v.served_hover_point_ids),
            "end_shift_s": end_shift_s,
        }
    )


def steps_out(
    layout: Layout, steps: list[TimelineStep], start_time: datetime | None, offset_s: float = 0.0
) -> list[Step]:
    """A timeline's steps, offset_s later, with lat/lon (in a geographic frame) and clock
    times from the take-off time (when one is given)."""
    rows = [dict(vars(x)) for x in steps]
    if offset_s != 0.0:
        for row in rows:
            row["arrival_s"] += offset_s
            row["departure_s"] += offset_s
    if layout.frame is not None:
        geo = _geo(layout, np.array([[x.x, x.y] for x in steps]))
        for row, g in zip(rows, geo, strict=True):
            row.update(g)
    if start_time is not None:
        for row in rows:
            row["arrival_time"] = clock(start_time, row["arrival_s"])
            row["departure_time"] = clock(start_time, row["departure_s"])
    return _STEPS.validate_python(rows)


def _summary(layout: Layout, s: Solution, n_hover_points: int) -> Summary:
    ev = s.evaluation
    wh = EnergyParts(**{k: j_to_wh(v) for k, v in ev.total.model_dump().items()})
    return Summary(
        uav_count=len(s.routes),
        hover_point_count=n_hover_points,
        total_length_m=ev.total_length_m,
        total_energy_wh=wh.total,
        energy_wh=wh,
        feasible=ev.feasible and not s.unassigned,
        violations=ev.violations,
        solver=s.solver,
        timings_ms={k: round(v, 3) for k, v in s.timings_ms.items()},
        notes=s.hover_points.notes,
        frame=_frame(layout),
        wind=layout.wind,
    )


def _depots_out(layout: Layout) -> list[DepotOut]:
    depot_geo = _geo(layout, layout.depots_xy)
    return [
        DepotOut(id=d, x=float(xy[0]), y=float(xy[1]), **g)
        for d, xy, g in zip(layout.depot_ids, layout.depots_xy, depot_geo, strict=True)
    ]


def _unassigned_out(
    layout: Layout, s: Solution, iotd_geo: list[dict[str, float | None]]
) -> list[Unassigned]:
    hp = s.hover_points
    return [
        Unassigned(
            id=layout.ids[i],
            code=r.code,
            reason=r.text,
            x=float(layout.xy[i, 0]),
            y=float(layout.xy[i, 1]),
            **iotd_geo[i],
            hover_point_id=hp.ids[s.left_with[i]] if i in s.left_with else None,
        )
        for i, r in sorted(s.unassigned.items())
    ]


def airspace_out(layout: Layout, legs: Legs | None) -> AirspaceOut | None:
    """The zones as the plan carries them (request geometry and frame metres)."""
    if not layout.zones:
        return None
    flown = {id(z) for z in layout.flown_zones}
    zones = [
        ZoneOut(
            id=z.id,
            floor_m=z.floor_m,
            ceiling_m=z.ceiling_m,
            applies=id(z) in flown,
            polygon=given,
            xy=[
                [[list(map(float, c)) for c in ring.coords] for ring in [p.exterior, *p.interiors]]
                for p in z.shape.geoms
            ],
        )
        for z, given in zip(layout.zones, layout.zone_polygons, strict=True)
    ]
    return AirspaceOut(
        given_in="lonlat" if layout.projected else "metres",
        margin_m=layout.margin_m,
        zones=zones,
        blocked_legs=0 if legs is None else legs.blocked_legs,
    )


def _reserve_j(uav: UavParams) -> float:
    """The battery a route of this type keeps: its reserve_pct of the pack."""
    return uav.battery_j - uav.usable_j


def _geo(layout: Layout, xy: np.ndarray) -> list[dict[str, float | None]]:
    """lat, lon of each point (None without a geographic frame)."""
    ll = layout.latlon(xy)
    if ll is None:
        return [{"lat": None, "lon": None}] * len(xy)
    return [{"lat": float(a), "lon": float(b)} for a, b in zip(*ll, strict=True)]


def _frame(layout: Layout) -> Frame:
    if layout.frame is None:
        return Frame(kind="local")
    return Frame(
        kind="aeqd",
        origin=GeoPoint(lat=layout.frame.origin_lat, lon=layout.frame.origin_lon),
        crs=layout.frame.crs,
    )


def _hover_points_out(
    layout: Layout, hp: HoverPoints, labels: np.ndarray, ev: PlanEvaluation
) -> list[HoverPointOut]:
    """The hover points that serve an IoTD, with their IoTDs and times."""
    members: dict[int, list] = {}
    for i in np.flatnonzero(labels >= 0):
        members.setdefault(int(labels[i]), []).append(layout.ids[i])
    hp_geo = _geo(layout, hp.xy)
    htype = ev.hover_type if ev.hover_type is not None else np.zeros(hp.xy.shape[0], int)
    return _HOVER_POINTS.validate_python(
        [
            {
                "id": hp.ids[k],
                "x": float(hp.xy[k, 0]),
                "y": float(hp.xy[k, 1]),
                **hp_geo[k],
                "uav_type": layout.fleet[htype[k]].name,
                "iotd_ids": members[k],
                "data_mb": float(ev.hover_data_mb[k]),
                "charge_s": float(ev.charge_s[k]),
                "collect_s": float(ev.max_collect_s[k]),
                "energy_j": float(ev.hover_energy_j[k]),
            }
            for k in sorted(members)
        ]
    )


def _allocations_out(
    layout: Layout,
    hp: HoverPoints,
    labels: np.ndarray,
    ev: PlanEvaluation,
    iotd_geo: list[dict[str, float | None]],
) -> list[AllocationOut]:
    """Every served IoTD's hover point and times, validated as one list (cheaper than a model
    per IoTD built one by one; docs/measured.md)."""
    served = np.flatnonzero(labels >= 0)
    hover_of = labels[served]
    return _ALLOCATIONS.validate_python(
        [
            {
                "iotd_id": layout.ids[i],
                "hover_point_id": hp.ids[k],
                "x": x,
                "y": y,
                **iotd_geo[i],
                "charge_s": charge,
                "collect_s": collect,
                "harvested_j": harvested,
            }
            for i, k, x, y, charge, collect, harvested in zip(
                served.tolist(),
                hover_of.tolist(),
                *layout.xy[served].T.tolist(),
                ev.charge_s[hover_of].tolist(),
                ev.collect_s[served].tolist(),
                ev.harvested_j[served].tolist(),
                strict=True,
            )
        ]
    )


def routes_plan(
    layout: Layout,
    hp: HoverPoints,
    routes: list[list[int]],
    ev: PlanEvaluation,
    solver: Solver,
    route_types: list[int] | None = None,
    schedule: Schedule | None = None,
) -> Plan:
    """The plan of given routes over hp (every IoTD served by its hover point) with their
    evaluation (and their schedule on the airframes): a reference solver's plan, as the
    benches check it."""
    types = route_types if route_types is not None else [0] * len(routes)
    return to_plan(
        layout,
        Solution(
            iotds=layout,
            hover_points=hp,
            labels=hp.labels,
            routes=tuple(tuple(r) for r in routes),
            route_types=tuple(types),
            evaluation=ev,
            unassigned={},
            left_with={},
            solver=solver,
            timings_ms={},
            legs=None,
            started_s=time.perf_counter(),
            schedule=schedule,
        ),
    )
