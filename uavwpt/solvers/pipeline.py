"""layout -> hover points -> P1 -> P2 -> evaluate -> plan."""

from __future__ import annotations

import dataclasses
import time
from typing import TYPE_CHECKING

import numpy as np

from .. import __version__
from ..schema.plan import Plan, Solver
from ..schema.reasons import Reason
from ..schema.request import DEFAULT_TIME_LIMIT_S, LayoutRequest
from ..units import wh_to_j
from .airspace.hover import keep_clear
from .airspace.legs import UNREACHABLE_M, Legs
from .allocation import Allocation
from .assemble import to_plan
from .evaluate import PlanEvaluation, evaluate, hover_types
from .hover_points import HoverPoints, choose_hover_points
from .layout import Layout
from .planners import RouteTask, planner_for
from .prepare import prepare
from .progress import StageReport
from .replanning.outcome import replan
from .routing.fleet import fleet_flyable
from .routing.flyable import make_flyable, prefer_priority
from .routing.problem import FleetType, RoutingProblem, RoutingResult
from .serving import allocate_by_type, serving_charge_s
from .solution import Solution
from .sorties import shape_sorties
from .sorties.crew import Crew
from .sorties.schedule import schedule_routes
from .wind.layout_air import flight_metres

# the service's mode that plans a layout (fast | quality) and why
Mode = tuple[str, str]

if TYPE_CHECKING:  # types only: the runtimes load when a planner needs them
    from .agentic.backends import Backend
    from .slm.runtime import SlmRuntime


def routing_problem(
    hp: HoverPoints,
    layout: Layout,
    energy_j: np.ndarray | list[np.ndarray],
    nodes: np.ndarray,
    legs: Legs | None = None,
    stays_s: list[np.ndarray] | None = None,
    in_air: list[np.ndarray] | None = None,
) -> RoutingProblem:
    """P2 over the hover points `nodes` (indices into hp.xy); node i+1 is nodes[i].
    energy_j: the hover energies, one array per fleet type (or one array); legs: over
    hp.xy then the depots (around no-fly zones), None for straight legs; stays_s: each
    hover point's charge plus collect time, one array per fleet type (None: unknown);
    in_air: each type's directed legs in wind (`air.flight_metres`, over the same points),
    None in still air."""
    by_type = energy_j if isinstance(energy_j, list) else [energy_j]
    stays: list[np.ndarray | None] = list(stays_s) if stays_s else [None] * len(by_type)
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
            dist=_legs_between(legs, order) if in_air is None else in_air[0][np.ix_(order, order)],
            speed_mps=u.speed_mps,
            hover_s=None if stays[0] is None else stays[0][nodes],
            route_cost_j=wh_to_j(u.route_cost_wh),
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
            m.params.uav.speed_mps,
            None if stay is None else stay[nodes],
            wh_to_j(m.params.uav.route_cost_wh),
        )
        for m, e, stay in zip(layout.fleet, by_type, stays, strict=True)
    ]
    order = np.r_[k, nodes, k + np.arange(1, layout.depots_xy.shape[0])]
    if in_air is None:
        return RoutingProblem.for_fleet(
            layout.depots_xy, hp.xy[nodes], data[nodes], types, dist=_legs_between(legs, order)
        )
    return _fleet_in_air(layout, hp, data, nodes, types, [m[np.ix_(order, order)] for m in in_air])


def _fleet_in_air(
    layout: Layout,
    hp: HoverPoints,
    data: np.ndarray,
    nodes: np.ndarray,
    types: list[FleetType],
    in_air: list[np.ndarray],
) -> RoutingProblem:
    """A fleet's P2 in wind: every type checked on its own directed legs; the searches
    share one matrix, the mean of the flying types' (each type's cost in it scaled by its
    J per metre, as in still air); a grounded type flies no route."""
    air = layout.air
    assert air is not None
    flying = [t for t in range(len(types)) if not air.grounded(t)] or [0]
    shared = np.mean([in_air[t] for t in flying], axis=0)
    types = [
        t if not air.grounded(i) else dataclasses.replace(t, count=0) for i, t in enumerate(types)
    ]
    problem = RoutingProblem.for_fleet(
        layout.depots_xy, hp.xy[nodes], data[nodes], types, dist=shared
    )
    own = tuple(
        dataclasses.replace(ut, legs_m=m) for ut, m in zip(problem.types, in_air, strict=True)
    )
    return dataclasses.replace(problem, types=own)


def stages_before_routing(layout: Layout) -> tuple[HoverPoints, list[Allocation], RoutingProblem]:
    """The hover points, P1 per fleet type and P2 over every hover point with straight
    legs (in the layout's wind, directed): the routing problem alone, for the benches and
    tests that route it."""
    hp = choose_hover_points(layout)
    allocs = allocate_by_type(layout, hp)
    energies = [a.hover_energy_j for a in allocs]
    every = np.arange(hp.xy.shape[0])
    return (
        hp,
        allocs,
        routing_problem(hp, layout, energies, every, None, None, air_legs(layout, hp, None)),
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
    mode: Mode | None = None,
) -> Plan:
    """Plan a request: `prepare` (every check), then `plan`."""
    return plan(prepare(req), method, time_limit_s, progress, slm, llm, mode)


def plan(
    layout: Layout,
    method: str | None = None,
    time_limit_s: float | None = None,
    progress: StageReport | None = None,
    slm: SlmRuntime | None = None,
    llm: Backend | None = None,
    mode: Mode | None = None,
) -> Plan:
    """Plan a prepared layout: hover points, P1, legs, routes (the planner of `method`, the
    request's, else the default), the evaluation, the plan. slm: the runtime the SLM
    decodes with (the caller loads it: `registry.default_runtime`); llm: quality mode's;
    mode: the service's mode that plans it and why, for the plan's solver."""
    if layout.previous is not None:  # a re-plan: from the plan being flown
        solution = replan(layout)
    else:
        solution = solve(layout, method, time_limit_s, progress, slm, llm)
    if mode is not None:
        solver = solution.solver.model_copy(update={"mode": mode[0], "mode_reason": mode[1]})
        solution = dataclasses.replace(solution, solver=solver)
    return to_plan(layout, solution)


def solve(
    layout: Layout,
    method: str | None = None,
    time_limit_s: float | None = None,
    progress: StageReport | None = None,
    slm: SlmRuntime | None = None,
    llm: Backend | None = None,
) -> Solution:
    """The hover points, P1, the legs, the routes, their evaluation and their schedule on
    the airframes (the sortie search's, when it ran) of a plan from scratch."""
    opts = layout.options
    deadline_s = time_limit_s or opts.time_limit_s or DEFAULT_TIME_LIMIT_S
    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    hp, allocs, legs = _points_and_legs(layout, timings, progress)
    served = hp.labels >= 0
    nodes = np.flatnonzero(np.bincount(hp.labels[served], minlength=hp.xy.shape[0]) > 0)
    t = time.perf_counter()
    in_air = air_legs(layout, hp, legs)
    if in_air is not None:
        timings["wind"] = (time.perf_counter() - t) * 1e3
    problem = routing_problem(
        hp,
        layout,
        [a.hover_energy_j for a in allocs],
        nodes,
        legs,
        [a.charge_s + a.max_collect_s for a in allocs],
        in_air,
    )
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
    ev = _evaluate(layout, hp, allocs, labels, routes, result.route_types, unassigned, legs)
    timings["evaluate"] = (time.perf_counter() - t) * 1e3
    if "inference_ms" in task.info:
        timings["inference"] = task.info["inference_ms"]
    solution = Solution(
        iotds=layout,
        hover_points=hp,
        labels=labels,
        routes=tuple(tuple(r) for r in routes),
        route_types=tuple(result.route_types),
        evaluation=ev,
        unassigned=unassigned,
        left_with=left_with,
        solver=_solver(spec.name, result, task.info),
        timings_ms=timings,
        legs=legs,
        started_s=t0,
        schedule=schedule_routes(
            result.route_types,
            ev.durations_s(),
            [Crew.of(m.params.uav) for m in layout.fleet],
            frames,
        ),
    )
    return solution


def flown_in(layout: Layout, solution: Solution) -> PlanEvaluation:
    """A solution's routes, hover points and charge times as they would fly in another
    layout's air (the same IoTDs and fleet): the still-air plan flown in a wind."""
    hp = solution.hover_points
    routes = [list(r) for r in solution.routes]
    return evaluate(
        layout,
        layout.params,
        hp.xy,
        hp.ids,
        solution.labels,
        routes,
        solution.evaluation.charge_s,
        excused=set(solution.unassigned),
        route_types=list(solution.route_types),
        fleet=layout.fleet,
        legs=solution.legs,
    )


def _evaluate(
    layout: Layout,
    hp: HoverPoints,
    allocs: list[Allocation],
    labels: np.ndarray,
    routes: list[list[int]],
    route_types: list[int],
    unassigned: dict[int, Reason],
    legs: Legs | None,
) -> PlanEvaluation:
    """The evaluation of the routes, each hover point charged for the type serving it."""
    htype = hover_types(hp.xy.shape[0], routes, route_types, layout.design)
    return evaluate(
        layout,
        layout.params,
        hp.xy,
        hp.ids,
        labels,
        routes,
        serving_charge_s(allocs, htype),
        excused=set(unassigned),
        route_types=route_types,
        fleet=layout.fleet,
        legs=legs,
    )


def _solver(method: str, result: RoutingResult, info: dict) -> Solver:
    """What the planner says of its search."""
    return Solver(
        method=method,
        version=__version__,
        iterations=result.iterations or None,
        stopped_by=result.stopped_by,
        start=info.get("start") or result.start or None,
        model=info.get("model"),
        agentic=info.get("agentic"),
    )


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
        reason = _in_wind(layout, problem, node, _zone_blocked(layout, legs, k), reason)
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


def air_legs(layout: Layout, hp: HoverPoints, legs: Legs | None) -> list[np.ndarray] | None:
    """Each type's directed legs in the layout's wind over hp.xy then the depots (round
    the zones of `legs`); None in still air with constant power."""
    if layout.air is None:
        return None
    points = legs if legs is not None else Legs(np.vstack([hp.xy, layout.depots_xy]), None)
    return flight_metres(layout.air, [m.params.uav for m in layout.fleet], points, closed=True)


def _zone_blocked(layout: Layout, legs: Legs | None, k: int) -> list[bool]:
    """Per type: whether no path round the zones joins hover point k and its depot."""
    if legs is None:
        return [False] * len(layout.fleet)
    n = legs.points.shape[0] - layout.depots_xy.shape[0]
    return [
        bool(max(legs.dist[k, n + m.depot], legs.dist[n + m.depot, k]) >= UNREACHABLE_M)
        for m in layout.fleet
    ]


def _in_wind(
    layout: Layout, problem: RoutingProblem, node: int, zone_blocked: list[bool], reason: Reason
) -> Reason:
    """wind_limit for a hover point no type may fly to in the wind: every type grounded
    (over its max_wind_mps, or unable to hold a hover), or its legs out and back not
    flyable at any allowed airspeed where the still air would let it fly them."""
    air = layout.air
    if air is None:
        return reason
    for t, ut in enumerate(problem.types):
        if air.grounded(t):
            continue
        legs = problem.costs.legs_of(t)
        if max(legs[ut.depot, node], legs[node, ut.depot]) < UNREACHABLE_M:
            return reason
        if zone_blocked[t]:
            return reason  # no path round the zones: not the wind's doing
    if all(air.grounded(t) for t in range(len(problem.types))):
        return Reason(
            "wind_limit",
            f"the wind ({air.peak_mps:.1f} m/s at its strongest) is over every type's "
            "max_wind_mps, or too strong to hover in",
        )
    return Reason("wind_limit", "no allowed airspeed flies the legs to it and back in the wind")


def plan_legs(layout: Layout, hp: HoverPoints) -> Legs | None:
    """The legs between hover points and depots around the zones; None without zones."""
    if layout.obstacles is None:
        return None
    return Legs(np.vstack([hp.xy, layout.depots_xy]), layout.obstacles)


def _hover_priority(layout: Layout, hp: HoverPoints) -> np.ndarray:
    """A hover point's priority: the highest of its IoTDs'."""
    out = np.full(hp.xy.shape[0], np.iinfo(np.int64).min, dtype=np.int64)
    served = hp.labels >= 0
    np.maximum.at(out, hp.labels[served], layout.priority[served])
    return out
