"""layout -> hover points -> P1 -> P2 -> evaluate -> plan."""

from __future__ import annotations

import time
from datetime import datetime, timedelta
from typing import TYPE_CHECKING

import numpy as np
from pydantic import TypeAdapter

from .. import __version__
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
from ..schema.reasons import Reason
from ..schema.request import DEFAULT_TIME_LIMIT_S, LayoutRequest
from ..units import j_to_wh
from .airspace.hover import keep_clear
from .airspace.legs import UNREACHABLE_M, Legs
from .allocation import Allocation, allocate
from .channel import expected_gain, mb_to_bits
from .evaluate import PlanEvaluation, evaluate, hover_types
from .hover_points import HoverPoints, choose_hover_points, p1_key
from .layout import Layout
from .planners import RouteTask, planner_for
from .prepare import prepare
from .progress import StageReport
from .routing.fleet import fleet_flyable
from .routing.flyable import make_flyable, prefer_priority
from .routing.problem import FleetType, RoutingProblem, RoutingResult
from .sorties import schedule_plan, shape_sorties

if TYPE_CHECKING:  # types only: the runtimes load when a planner needs them
    from .agentic.backends import Backend
    from .slm.runtime import SlmRuntime


def allocate_by_type(layout: Layout, hp: HoverPoints) -> list[Allocation]:
    """P1 for every fleet type (its altitude and powers set the times and energies);
    types with the same radio and powers share one solution."""
    served = hp.labels >= 0
    horizontal = np.hypot(*(layout.xy[served] - hp.xy[hp.labels[served]]).T)
    bits = mb_to_bits(layout.data_mb[served])
    done: dict[tuple, Allocation] = {}
    out = []
    for member in layout.fleet:
        key = p1_key(member.params)
        if key not in done and hp.solved is not None:  # choosing the points solved it
            found = hp.solved.for_(key, hp.xy, hp.labels)
            if found is not None:
                done[key] = found
        if key not in done:
            gain = expected_gain(horizontal, member.params)
            done[key] = allocate(gain, bits, hp.labels[served], hp.xy.shape[0], member.params)
        out.append(done[key])
    return out


def serving_charge_s(allocs: list[Allocation], htype: np.ndarray) -> np.ndarray:
    """T^E of each hover point as P1 solved it for the type serving it."""
    if len(allocs) == 1:
        return allocs[0].charge_s
    return np.stack([a.charge_s for a in allocs])[htype, np.arange(htype.shape[0])]


def routing_problem(
    hp: HoverPoints,
    layout: Layout,
    energy_j: np.ndarray | list[np.ndarray],
    nodes: np.ndarray,
    legs: Legs | None = None,
) -> RoutingProblem:
    """P2 over the hover points `nodes` (indices into hp.xy); node i+1 is nodes[i].
    energy_j: the hover energies, one array per fleet type (or one array); legs: over
    hp.xy then the depots (around no-fly zones), None for straight legs."""
    by_type = energy_j if isinstance(energy_j, list) else [energy_j]
    served = hp.labels >= 0
    k = hp.xy.shape[0]
    data = np.bincount(hp.labels[served], weights=layout.data_mb[served], minlength=k)
    if not layout.is_fleet:
        member = layout.fleet[0]
        u = member.params.uav
        order = np.r_[k + member.depot, nodes]
        return RoutingProblem.from_energy(
            layout.depots_xy[member.depot],
            hp.xy[nodes],
            data[nodes],
            by_type[0][nodes],
            u.storage_mb,
            u.usable_j,
            u.flight_j_per_m,
            member.count,
            dist=_legs_between(legs, order),
        )
    types = [
        FleetType(
            m.name,
            m.params.uav.storage_mb,
            m.params.uav.usable_j,
            m.params.uav.flight_j_per_m,
            e[nodes],
            m.depot,
            m.count,
        )
        for m, e in zip(layout.fleet, by_type, strict=True)
    ]
    order = np.r_[k, nodes, k + np.arange(1, layout.depots_xy.shape[0])]
    return RoutingProblem.for_fleet(
        layout.depots_xy, hp.xy[nodes], data[nodes], types, dist=_legs_between(legs, order)
    )


def stages_before_routing(layout: Layout) -> tuple[HoverPoints, list[Allocation], RoutingProblem]:
    """The hover points, P1 per fleet type and P2 over every hover point with straight
    legs: the routing problem alone, for the benches and tests that route it."""
    hp = choose_hover_points(layout)
    allocs = allocate_by_type(layout, hp)
    return (
        hp,
        allocs,
        routing_problem(hp, layout, [a.hover_energy_j for a in allocs], np.arange(hp.xy.shape[0])),
    )


def _legs_between(legs: Legs | None, order: np.ndarray) -> np.ndarray | None:
    return None if legs is None else legs.dist[np.ix_(order, order)]


def plan_layout(
    req: LayoutRequest,
    method: str | None = None,
    time_limit_s: float | None = None,
    progress: StageReport | None = None,
    slm: SlmRuntime | None = None,
    llm: Backend | None = None,
) -> Plan:
    """Plan a request: `prepare` (every check), then `plan`."""
    return plan(prepare(req), method, time_limit_s, progress, slm, llm)


def plan(
    layout: Layout,
    method: str | None = None,
    time_limit_s: float | None = None,
    progress: StageReport | None = None,
    slm: SlmRuntime | None = None,
    llm: Backend | None = None,
) -> Plan:
    """Plan a prepared layout: hover points, P1, legs, routes (the planner of `method`, the
    request's, else the default), the evaluation, the plan. slm: the runtime the SLM
    decodes with (the caller loads it: `registry.default_runtime`); llm: quality mode's."""
    if layout.previous is not None:  # a re-plan: from the plan being flown
        from .replanning.outcome import replan

        return replan(layout)
    opts = layout.options
    deadline_s = time_limit_s or opts.time_limit_s or DEFAULT_TIME_LIMIT_S
    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    hp, allocs, legs = _points_and_legs(layout, timings, progress)
    served = hp.labels >= 0
    nodes = np.flatnonzero(np.bincount(hp.labels[served], minlength=hp.xy.shape[0]) > 0)
    problem = routing_problem(hp, layout, [a.hover_energy_j for a in allocs], nodes, legs)
    spec = planner_for(method or opts.method, problem.is_fleet, asked=opts.method is not None)
    t = time.perf_counter()
    # one deadline for the whole plan: routing gets what clustering, P1 and the legs left
    task = RouteTask(
        problem,
        layout,
        max(0.01, deadline_s - (t - t0)),
        _hover_total(problem, allocs, nodes, layout.design),
        progress,
        slm,
        llm,
    )
    priority = _hover_priority(layout, hp)
    result = _flyable(spec.route(task), problem, priority[nodes])
    frames = shape_sorties(layout, problem, allocs, nodes, result, t0 + deadline_s, priority)
    timings["route"] = (time.perf_counter() - t) * 1e3
    labels, unassigned, left_with = _left_out(result, problem, layout, hp, nodes, legs, priority)
    routes = [[int(nodes[i - 1]) for i in r] for r in result.routes]

    t = time.perf_counter()
    htype = hover_types(hp.xy.shape[0], routes, result.route_types, layout.design)
    ev = evaluate(
        layout,
        layout.params,
        hp.xy,
        hp.ids,
        labels,
        routes,
        serving_charge_s(allocs, htype),
        excused=set(unassigned),
        route_types=result.route_types,
        fleet=layout.fleet,
        legs=legs,
    )
    timings["evaluate"] = (time.perf_counter() - t) * 1e3
    info = task.info
    solver = Solver(
        method=spec.name,
        version=__version__,
        iterations=result.iterations or None,
        stopped_by=result.stopped_by,
        start=info.get("start") or result.start or None,
        model=info.get("model"),
        agentic=info.get("agentic"),
    )
    if "inference_ms" in info:
        timings["inference"] = info["inference_ms"]
    out = build_plan(
        layout,
        hp,
        labels,
        routes,
        ev,
        unassigned,
        solver,
        timings,
        left_with,
        opts.start_time,
        result.route_types,
    )
    out.airspace = airspace_out(layout, legs)
    schedule_plan(layout, out, frames)
    out.summary.timings_ms["total"] = round((time.perf_counter() - t0) * 1e3, 3)
    return out


def _points_and_legs(
    layout: Layout, timings: dict[str, float], progress: StageReport | None
) -> tuple[HoverPoints, list[Allocation], Legs | None]:
    """The hover points (clear of the zones), P1 for every type, and the legs around the
    zones (None without zones)."""
    t = time.perf_counter()
    hp = keep_clear(choose_hover_points(layout), layout, layout.params)
    timings["cluster"] = (time.perf_counter() - t) * 1e3
    if progress:
        progress("cluster", {"hover_points": int(hp.xy.shape[0])})
    t = time.perf_counter()
    allocs = allocate_by_type(layout, hp)
    timings["allocate"] = (time.perf_counter() - t) * 1e3
    t = time.perf_counter()
    legs = plan_legs(layout, hp)
    if legs is not None:
        timings["legs"] = (time.perf_counter() - t) * 1e3
    return hp, allocs, legs


def _hover_total(
    problem: RoutingProblem, allocs: list[Allocation], nodes: np.ndarray, design: int
) -> np.ndarray:
    """The hover energy of each routed hover point as progress counts it: the design
    type's; for fleets the cheapest type's (the search's cost is in the first type's
    metres less that, see routing/_moves.py)."""
    if problem.is_fleet:
        return np.min([a.hover_energy_j[nodes] for a in allocs], axis=0)
    return allocs[design].hover_energy_j[nodes]


def _flyable(
    result: RoutingResult, problem: RoutingProblem, hover_priority: np.ndarray
) -> RoutingResult:
    """Every route within its type's battery and storage, whatever the planner gave (what
    had to go joins result.unrouted, lowest priorities first)."""
    if problem.is_fleet:
        result.routes, result.route_types = fleet_flyable(
            problem, result.routes, result.route_types, result.unrouted
        )
    else:
        result.routes = make_flyable(problem, result.routes, result.unrouted)
        result.routes = prefer_priority(
            problem, result.routes, result.unrouted, np.r_[0, hover_priority]
        )
        result.route_types = [0] * len(result.routes)
    return result


def _left_out(
    result: RoutingResult,
    problem: RoutingProblem,
    layout: Layout,
    hp: HoverPoints,
    nodes: np.ndarray,
    legs: Legs | None,
    hover_priority: np.ndarray,
) -> tuple[np.ndarray, dict[int, Reason], dict[int, int]]:
    """The IoTDs of hover points no route serves join the unassigned, with the reason:
    (labels, unassigned, left_with: IoTD -> the hover point it was left out with)."""
    unassigned = dict(hp.unassigned)
    left_with = dict(hp.left_with)
    labels = hp.labels.copy()
    ranked = np.ptp(layout.priority) > 0
    for node, reason in result.unrouted:
        k = int(nodes[node - 1])
        if (
            legs is not None
            and reason.code == "unreachable"
            and min(problem.dist[t.depot, node] for t in problem.types) >= UNREACHABLE_M
        ):
            reason = Reason("unreachable", "no path around the no-fly zones reaches it")
        if reason.code == "uav_limit" and ranked and not problem.is_fleet:
            reason = Reason(
                reason.code,
                f"{reason.text} (priority {hover_priority[k]}: the "
                "lowest priorities are left out first)",
            )
        for i in np.flatnonzero(labels == k):
            unassigned[int(i)] = reason.about(f"hover point {hp.ids[k]}")
            left_with[int(i)] = k
            labels[i] = -1
    return labels, unassigned, left_with


def plan_legs(layout: Layout, hp: HoverPoints) -> Legs | None:
    """The legs between hover points and depots around the zones; None without zones."""
    if layout.obstacles is None:
        return None
    return Legs(np.vstack([hp.xy, layout.depots_xy]), layout.obstacles)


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


def _hover_priority(layout: Layout, hp: HoverPoints) -> np.ndarray:
    """A hover point's priority: the highest of its IoTDs'."""
    out = np.full(hp.xy.shape[0], np.iinfo(np.int64).min, dtype=np.int64)
    served = hp.labels >= 0
    np.maximum.at(out, hp.labels[served], layout.priority[served])
    return out


def with_clock(steps: list[Step], start_time: datetime | None) -> list[Step]:
    """Steps with arrival_time / departure_time from the take-off time, when one is given."""
    if start_time is None:
        return steps
    return [
        s.model_copy(
            update={
                "arrival_time": start_time + timedelta(seconds=s.arrival_s),
                "departure_time": start_time + timedelta(seconds=s.departure_s),
            }
        )
        for s in steps
    ]


def _reserve_j(uav: UavParams) -> float:
    """The battery a route of this type keeps: its reserve_pct of the pack."""
    return uav.battery_j - uav.usable_j


def _geo(layout: Layout, xy: np.ndarray) -> list[dict[str, float | None]]:
    """lat, lon of each point (None without a geographic frame)."""
    ll = layout.latlon(xy)
    if ll is None:
        return [{"lat": None, "lon": None}] * len(xy)
    return [{"lat": float(a), "lon": float(b)} for a, b in zip(*ll, strict=True)]


def _geo_steps(layout: Layout, steps: list[Step]) -> list[Step]:
    if layout.frame is None:
        return steps
    geo = _geo(layout, np.array([[s.x, s.y] for s in steps]))
    return [s.model_copy(update=g) for s, g in zip(steps, geo, strict=True)]


def _frame(layout: Layout) -> Frame:
    if layout.frame is None:
        return Frame(kind="local")
    return Frame(
        kind="aeqd",
        origin=GeoPoint(lat=layout.frame.origin_lat, lon=layout.frame.origin_lon),
        crs=layout.frame.crs,
    )


_ALLOCATIONS = TypeAdapter(list[AllocationOut])
_HOVER_POINTS = TypeAdapter(list[HoverPointOut])


def build_plan(
    layout: Layout,
    hp: HoverPoints,
    labels: np.ndarray,
    routes: list[list[int]],
    ev: PlanEvaluation,
    unassigned: dict[int, Reason],
    solver: Solver,
    timings: dict[str, float],
    left_with: dict[int, int] | None = None,
    start_time: datetime | None = None,
    route_types: list[int] | None = None,
) -> Plan:
    """The plan JSON from the evaluation. left_with: IoTD -> the hover point it was left
    out with; start_time: take-off, for the steps' clock times; route_types: each route's
    fleet type (the first when not given)."""
    left_with = left_with or {}
    route_types = route_types if route_types is not None else [0] * len(routes)
    hover_points = _hover_points_out(layout, hp, labels, ev)
    fleet = layout.fleet
    route_out = [
        RouteOut(
            uav=r,
            uav_type=fleet[route_types[r]].name,
            depot=layout.depot_ids[fleet[route_types[r]].depot],
            hover_point_ids=[hp.ids[k] for k in route],
            length_m=float(ev.length_m[r]),
            flight_s=float(ev.flight_s[r]),
            duration_s=ev.steps[r][-1].arrival_s,
            data_mb=float(ev.route_data_mb[r]),
            energy_j=ev.route_energy[r],
            battery_used=float(ev.battery_used[r]),
            reserve_j=_reserve_j(fleet[route_types[r]].params.uav),
            steps=with_clock(_geo_steps(layout, ev.steps[r]), start_time),
        )
        for r, route in enumerate(routes)
    ]
    iotd_geo = _geo(layout, layout.xy)
    wh = EnergyParts(**{k: j_to_wh(v) for k, v in ev.total.model_dump().items()})
    summary = Summary(
        uav_count=len(routes),
        hover_point_count=len(hover_points),
        total_length_m=ev.total_length_m,
        total_energy_wh=wh.total,
        energy_wh=wh,
        feasible=ev.feasible and not unassigned,
        violations=ev.violations,
        solver=solver,
        timings_ms={k: round(v, 3) for k, v in timings.items()},
        notes=hp.notes,
        frame=_frame(layout),
    )
    depot_geo = _geo(layout, layout.depots_xy)
    return Plan(
        depots=[
            DepotOut(id=d, x=float(xy[0]), y=float(xy[1]), **g)
            for d, xy, g in zip(layout.depot_ids, layout.depots_xy, depot_geo, strict=True)
        ],
        hover_points=hover_points,
        routes=route_out,
        allocations=_allocations_out(layout, hp, labels, ev, iotd_geo),
        unassigned=[
            Unassigned(
                id=layout.ids[i],
                code=r.code,
                reason=r.text,
                x=float(layout.xy[i, 0]),
                y=float(layout.xy[i, 1]),
                **iotd_geo[i],
                hover_point_id=hp.ids[left_with[i]] if i in left_with else None,
            )
            for i, r in sorted(unassigned.items())
        ],
        summary=summary,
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
