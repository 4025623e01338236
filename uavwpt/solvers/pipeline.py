"""layout -> hover points -> P1 -> P2 -> evaluate -> plan."""

from __future__ import annotations

import time
from datetime import datetime, timedelta

import numpy as np
from pydantic import TypeAdapter

from .. import __version__
from .airspace.hover import keep_clear
from .airspace.legs import UNREACHABLE_M, Legs
from .airspace.zones import zone_list
from .allocation import Allocation, allocate
from .channel import expected_gain, flight_energy_j, mb_to_bits
from .evaluate import Evaluation, energy_of_length_j, evaluate, hover_types
from .hover_points import HoverPoints, choose_hover_points, p1_key
from .layout import InvalidLayout, LayoutArrays, LayoutRequest
from .params import J_PER_WH, Params, UavParams
from .plan import (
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
from .progress import SearchProgress, SearchReport, StageReport
from .reasons import Reason
from .routing.fleet import fleet_flyable
from .routing.flyable import make_flyable, prefer_priority
from .routing.heuristic import solve_heuristic
from .routing.nn2opt import solve_nn2opt
from .routing.problem import FleetType, RoutingProblem, RoutingResult

DEFAULT_METHOD = "heuristic"
DEFAULT_TIME_LIMIT_S = 5.0  # a cap: the route search stops when it has converged


def check_reachable(req: LayoutRequest, layout: LayoutArrays) -> None:
    """A battery (of any fleet type) that cannot fly from its depot to the nearest IoTD
    and back is bad input."""
    for i, member in enumerate(layout.fleet):
        u = member.params.uav
        nearest = float(np.hypot(*(layout.xy - layout.depots_xy[member.depot]).T).min())
        need = float(flight_energy_j(2.0 * nearest, member.params))
        if need > u.usable_j:
            loc = "uav.battery_wh" if req.fleet is None else f"fleet.{i}.uav.battery_wh"
            less = f" less its {u.reserve_pct:g}% reserve" if u.reserve_pct else ""
            raise InvalidLayout.one(loc, f"{u.battery_wh} Wh{less} cannot reach the nearest IoTD "
                                    f"({nearest:.1f} m from its depot) and come back: that "
                                    f"flight alone needs {need / J_PER_WH:.3f} Wh")


def allocate_by_type(layout: LayoutArrays, hp: HoverPoints) -> list[Allocation]:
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


def routing_problem(req: LayoutRequest, hp: HoverPoints, layout: LayoutArrays,
                    energy_j: np.ndarray | list[np.ndarray],
                    nodes: np.ndarray, legs: Legs | None = None) -> RoutingProblem:
    """P2 over the hover points `nodes` (indices into hp.xy); node i+1 is nodes[i].
    energy_j: the hover energies, one array per fleet type (or one array); legs: over
    hp.xy then the depots (around no-fly zones), None for straight legs."""
    by_type = energy_j if isinstance(energy_j, list) else [energy_j]
    served = hp.labels >= 0
    k = hp.xy.shape[0]
    data = np.bincount(hp.labels[served], weights=layout.data_mb[served], minlength=k)
    if not req.is_fleet:
        member = layout.fleet[0]
        u = member.params.uav
        order = np.r_[k + member.depot, nodes]
        return RoutingProblem.from_energy(layout.depots_xy[member.depot], hp.xy[nodes],
                                          data[nodes], by_type[0][nodes], u.storage_mb,
                                          u.usable_j, u.flight_j_per_m, member.count,
                                          dist=_legs_between(legs, order))
    types = [FleetType(m.name, m.params.uav.storage_mb, m.params.uav.usable_j,
                       m.params.uav.flight_j_per_m, e[nodes], m.depot, m.count)
             for m, e in zip(layout.fleet, by_type, strict=True)]
    order = np.r_[k, nodes, k + np.arange(1, layout.depots_xy.shape[0])]
    return RoutingProblem.for_fleet(layout.depots_xy, hp.xy[nodes], data[nodes], types,
                                    dist=_legs_between(legs, order))


def _legs_between(legs: Legs | None, order: np.ndarray) -> np.ndarray | None:
    return None if legs is None else legs.dist[np.ix_(order, order)]


def plan_layout(req: LayoutRequest, method: str | None = None, time_limit_s: float | None = None,
                progress: StageReport | None = None, slm: object | None = None,
                llm: object | None = None) -> Plan:
    """Plan a validated layout. method: heuristic | nn2opt | slm | agentic; slm decodes with
    the given runtime (the caller loads it: `registry.default_runtime`)."""
    method = method or req.method or DEFAULT_METHOD
    time_limit_s = time_limit_s or req.time_limit_s or DEFAULT_TIME_LIMIT_S
    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    layout = LayoutArrays(req)
    check_reachable(req, layout)
    params = req.params

    hp = keep_clear(choose_hover_points(req, layout), layout, params)
    timings["cluster"] = (time.perf_counter() - t0) * 1e3
    if progress:
        progress("cluster", {"hover_points": int(hp.xy.shape[0])})

    t = time.perf_counter()
    served = hp.labels >= 0
    allocs = allocate_by_type(layout, hp)
    alloc = allocs[layout.design]
    timings["allocate"] = (time.perf_counter() - t) * 1e3

    t = time.perf_counter()
    legs = plan_legs(layout, hp)
    if legs is not None:
        timings["legs"] = (time.perf_counter() - t) * 1e3
        t = time.perf_counter()
    # one deadline for the whole plan: routing gets what clustering, P1 and the legs left
    time_limit_s = max(0.01, time_limit_s - (t - t0))
    nodes = np.flatnonzero(np.bincount(hp.labels[served], minlength=hp.xy.shape[0]) > 0)
    problem = routing_problem(req, hp, layout, [a.hover_energy_j for a in allocs], nodes,
                              legs)
    hover_total = alloc.hover_energy_j[nodes]
    if problem.is_fleet:  # the search's cost is in the first type's metres, less the
        # hover energy the cheapest type would spend (see routing/_moves.py)
        hover_total = np.min([a.hover_energy_j[nodes] for a in allocs], axis=0)
    if problem.is_fleet and method != "heuristic":
        if req.method is not None:
            raise InvalidLayout.one("method", f"method {method!r} plans one UAV type at one "
                                    "depot; fleets (several types or depots) are planned by "
                                    "'heuristic'")
        method = "heuristic"  # the service's default for the mode
    model_info: dict = {}
    if method == "agentic":
        result = _route_agentic(problem, req, time_limit_s, hover_total, progress, llm,
                                model_info)
    else:
        result = _route(problem, method, time_limit_s, req,
                        _search_reporter(progress, "route", hover_total, req) if progress else None,
                        slm, model_info)
    hover_priority = _hover_priority(layout, hp)
    if problem.is_fleet:
        result.routes, result.route_types = fleet_flyable(problem, result.routes,
                                                          result.route_types, result.unrouted)
    else:
        result.routes = make_flyable(problem, result.routes, result.unrouted)  # every method
        result.routes = prefer_priority(problem, result.routes, result.unrouted,
                                        np.r_[0, hover_priority[nodes]])
        result.route_types = [0] * len(result.routes)
    timings["route"] = (time.perf_counter() - t) * 1e3

    unassigned = dict(hp.unassigned)
    left_with = dict(hp.left_with)  # IoTD index -> the hover point left out with it
    labels = hp.labels.copy()
    ranked = np.ptp(layout.priority) > 0
    for node, reason in result.unrouted:
        k = int(nodes[node - 1])
        if legs is not None and reason.code == "unreachable" and min(
                problem.dist[t.depot, node] for t in problem.types) >= UNREACHABLE_M:
            reason = Reason("unreachable", "no path around the no-fly zones reaches it")
        if reason.code == "uav_limit" and ranked and not problem.is_fleet:
            reason = Reason(reason.code, f"{reason.text} (priority {hover_priority[k]}: the "
                            "lowest priorities are left out first)")
        for i in np.flatnonzero(labels == k):
            unassigned[int(i)] = reason.about(f"hover point {hp.ids[k]}")
            left_with[int(i)] = k
            labels[i] = -1
    routes = [[int(nodes[i - 1]) for i in r] for r in result.routes]

    t = time.perf_counter()
    htype = hover_types(hp.xy.shape[0], routes, result.route_types, layout.design)
    charge_s = serving_charge_s(allocs, htype)
    ev = evaluate(layout, params, hp.xy, hp.ids, labels, routes, charge_s,
                  excused=set(unassigned), route_types=result.route_types, fleet=layout.fleet,
                  legs=legs)
    timings["evaluate"] = (time.perf_counter() - t) * 1e3
    solver = Solver(method=method, version=__version__, iterations=result.iterations or None,
                    stopped_by=result.stopped_by,
                    start=model_info.get("start") or result.start or None,
                    model=model_info.get("model"), agentic=model_info.get("agentic"))
    if "inference_ms" in model_info:
        timings["inference"] = model_info["inference_ms"]
    plan = build_plan(layout, hp, labels, routes, ev, unassigned, solver, timings, left_with,
                      req.start_time, result.route_types)
    plan.airspace = airspace_out(req, layout, legs)
    plan.summary.timings_ms["total"] = round((time.perf_counter() - t0) * 1e3, 3)
    return plan


def plan_legs(layout: LayoutArrays, hp: HoverPoints) -> Legs | None:
    """The legs between hover points and depots around the zones; None without zones."""
    if layout.obstacles is None:
        return None
    return Legs(np.vstack([hp.xy, layout.depots_xy]), layout.obstacles)


def airspace_out(req: LayoutRequest, layout: LayoutArrays, legs: Legs | None
                 ) -> AirspaceOut | None:
    """The zones as the plan carries them (request geometry and frame metres)."""
    if not layout.zones:
        return None
    given = zone_list(req.no_fly_zones)
    flown = {id(z) for z in layout.flown_zones}
    zones = [ZoneOut(id=z.id, floor_m=z.floor_m, ceiling_m=z.ceiling_m,
                     applies=id(z) in flown, polygon=g.polygon,
                     xy=[[[list(map(float, c)) for c in ring.coords]
                          for ring in [p.exterior, *p.interiors]] for p in z.shape.geoms])
             for z, g in zip(layout.zones, given, strict=True)]
    return AirspaceOut(given_in="lonlat" if layout.projected else "metres",
                       margin_m=layout.margin_m, zones=zones,
                       blocked_legs=0 if legs is None else legs.blocked_legs)


def _hover_priority(layout: LayoutArrays, hp: HoverPoints) -> np.ndarray:
    """A hover point's priority: the highest of its IoTDs'."""
    out = np.full(hp.xy.shape[0], np.iinfo(np.int64).min, dtype=np.int64)
    served = hp.labels >= 0
    np.maximum.at(out, hp.labels[served], layout.priority[served])
    return out


def _search_reporter(progress: StageReport, stage: str, hover_energy_j: np.ndarray,
                     req: LayoutRequest) -> SearchReport:
    """A route search's progress as a stage event, with the best plan's energy."""
    params = Params(uav=req.fleet_list()[0].uav, channel=req.channel)  # the reference type

    def report(p: SearchProgress) -> None:
        energy = energy_of_length_j(p.best_length_m, hover_energy_j, params)
        progress(stage, {"elapsed_s": round(p.elapsed_s, 3), "iteration": p.iterations,
                         "best_length_m": round(p.best_length_m, 3),
                         "best_energy_wh": round(energy / J_PER_WH, 6)})
    return report


def _route(problem: RoutingProblem, method: str, time_limit_s: float, req: LayoutRequest,
           progress: SearchReport | None, slm: object | None,
           info: dict) -> RoutingResult:
    seed = req.seed
    if method == "slm":
        from .slm.solve import solve_slm

        if slm is None:
            raise InvalidLayout.one("method", "no SLM model is loaded (the model registry "
                                    "did not load or names no default)")
        result, slm_info = solve_slm(problem, slm, time_limit_s=time_limit_s, seed=seed,
                                     progress=progress, altitude_m=req.uav.altitude_m)
        info.update(slm_info)
        return result
    if method == "nn2opt":
        return solve_nn2opt(problem)
    if method == "heuristic":
        return solve_heuristic(problem, time_limit_s=time_limit_s, seed=seed, progress=progress)
    raise InvalidLayout.one("method", f"unknown method {method!r}")


def _route_agentic(problem: RoutingProblem, req: LayoutRequest, time_limit_s: float,
                   hover_total: np.ndarray, progress: StageReport | None, llm: object | None,
                   info: dict) -> RoutingResult:
    """Quality mode: the fast plan (the heuristic to convergence, at most half the budget)
    is the loop's start, so the result is never worse than fast mode's."""
    from .agentic.loop import AgenticConfig, solve_agentic

    t0 = time.perf_counter()
    start = solve_heuristic(problem, time_limit_s=0.5 * time_limit_s, seed=req.seed)
    cfg = AgenticConfig(config=req.agentic_config, seed=req.seed,
                        time_limit_s=max(0.05, time_limit_s - (time.perf_counter() - t0)))

    report = _search_reporter(progress, "agentic", hover_total, req) if progress else None
    routed = sorted(i for r in start.routes for i in r)
    if not routed:
        return start
    res = solve_agentic(problem, req.uav.flight_j_per_m, cfg, llm, start.routes, report)
    routes = res.routes
    if sorted(i for r in routes for i in r) != routed:  # never trade coverage for length
        routes = start.routes
    info["agentic"] = {"config": cfg.config, "backend": res.backend, "degraded": res.degraded,
                       "rounds": res.rounds, "llm_calls": res.llm_calls,
                       "llm_tokens": res.llm_tokens, "tool_calls": res.tool_calls,
                       "start_length_m": round(res.start_length_m, 3)}
    why = res.stopped_by if start.stopped_by == "converged" else start.stopped_by
    return RoutingResult(routes, start.unrouted, res.rounds, [], why, "agentic")


def with_clock(steps: list[Step], start_time: datetime | None) -> list[Step]:
    """Steps with arrival_time / departure_time from the take-off time, when one is given."""
    if start_time is None:
        return steps
    return [s.model_copy(update={"arrival_time": start_time + timedelta(seconds=s.arrival_s),
                                 "departure_time": start_time
                                 + timedelta(seconds=s.departure_s)}) for s in steps]


def _reserve_j(uav: UavParams) -> float:
    """The battery a route of this type keeps: its reserve_pct of the pack."""
    return uav.battery_j - uav.usable_j


def _geo(layout: LayoutArrays, xy: np.ndarray) -> list[dict[str, float | None]]:
    """lat, lon of each point (None without a geographic frame)."""
    ll = layout.latlon(xy)
    if ll is None:
        return [{"lat": None, "lon": None}] * len(xy)
    return [{"lat": float(a), "lon": float(b)} for a, b in zip(*ll, strict=True)]


def _geo_steps(layout: LayoutArrays, steps: list[Step]) -> list[Step]:
    if layout.frame is None:
        return steps
    geo = _geo(layout, np.array([[s.x, s.y] for s in steps]))
    return [s.model_copy(update=g) for s, g in zip(steps, geo, strict=True)]


def _frame(layout: LayoutArrays) -> Frame:
    if layout.frame is None:
        return Frame(kind="local")
    return Frame(kind="aeqd", origin=GeoPoint(lat=layout.frame.origin_lat,
                                              lon=layout.frame.origin_lon),
                 crs=layout.frame.crs)


_ALLOCATIONS = TypeAdapter(list[AllocationOut])
_HOVER_POINTS = TypeAdapter(list[HoverPointOut])


def build_plan(layout: LayoutArrays, hp: HoverPoints, labels: np.ndarray,
               routes: list[list[int]], ev: Evaluation, unassigned: dict[int, Reason],
               solver: Solver, timings: dict[str, float],
               left_with: dict[int, int] | None = None,
               start_time: datetime | None = None,
               route_types: list[int] | None = None) -> Plan:
    """The plan JSON from the evaluation. left_with: IoTD -> the hover point it was left
    out with; start_time: take-off, for the steps' clock times; route_types: each route's
    fleet type (the first when not given)."""
    left_with = left_with or {}
    route_types = route_types if route_types is not None else [0] * len(routes)
    members: dict[int, list] = {}
    for i in np.flatnonzero(labels >= 0):
        members.setdefault(int(labels[i]), []).append(layout.ids[i])
    shown = sorted(members) if members else []
    hp_geo = _geo(layout, hp.xy)
    htype = ev.hover_type if ev.hover_type is not None else np.zeros(hp.xy.shape[0], int)
    hover_points = _HOVER_POINTS.validate_python([
        {"id": hp.ids[k], "x": float(hp.xy[k, 0]), "y": float(hp.xy[k, 1]), **hp_geo[k],
         "uav_type": layout.fleet[htype[k]].name, "iotd_ids": members[k],
         "data_mb": float(ev.hover_data_mb[k]), "charge_s": float(ev.charge_s[k]),
         "collect_s": float(ev.max_collect_s[k]), "energy_j": float(ev.hover_energy_j[k])}
        for k in shown])
    fleet = layout.fleet
    route_out = [RouteOut(uav=r, uav_type=fleet[route_types[r]].name,
                          depot=layout.depot_ids[fleet[route_types[r]].depot],
                          hover_point_ids=[hp.ids[k] for k in route],
                          length_m=float(ev.length_m[r]), flight_s=float(ev.flight_s[r]),
                          duration_s=ev.steps[r][-1].arrival_s,
                          data_mb=float(ev.route_data_mb[r]), energy_j=ev.route_energy[r],
                          battery_used=float(ev.battery_used[r]),
                          reserve_j=_reserve_j(fleet[route_types[r]].params.uav),
                          steps=with_clock(_geo_steps(layout, ev.steps[r]), start_time))
                 for r, route in enumerate(routes)]
    iotd_geo = _geo(layout, layout.xy)
    # one validation of the whole list (a model per IoTD built one by one was 2 ms of a
    # 35 ms plan at 500 IoTDs)
    served = np.flatnonzero(labels >= 0)
    hover_of = labels[served]
    allocations = _ALLOCATIONS.validate_python([
        {"iotd_id": layout.ids[i], "hover_point_id": hp.ids[k], "x": x, "y": y, **iotd_geo[i],
         "charge_s": charge, "collect_s": collect, "harvested_j": harvested}
        for i, k, x, y, charge, collect, harvested in zip(
            served.tolist(), hover_of.tolist(), *layout.xy[served].T.tolist(),
            ev.charge_s[hover_of].tolist(), ev.collect_s[served].tolist(),
            ev.harvested_j[served].tolist(), strict=True)])
    wh = EnergyParts(**{k: v / J_PER_WH for k, v in ev.total.model_dump().items()})
    summary = Summary(uav_count=len(routes), hover_point_count=len(hover_points),
                      total_length_m=ev.total_length_m, total_energy_wh=wh.total,
                      energy_wh=wh, feasible=ev.feasible and not unassigned,
                      violations=ev.violations, solver=solver,
                      timings_ms={k: round(v, 3) for k, v in timings.items()},
                      notes=hp.notes, frame=_frame(layout))
    depot_geo = _geo(layout, layout.depots_xy)
    return Plan(depots=[DepotOut(id=d, x=float(xy[0]), y=float(xy[1]), **g)
                        for d, xy, g in zip(layout.depot_ids, layout.depots_xy, depot_geo,
                                            strict=True)],
                hover_points=hover_points, routes=route_out, allocations=allocations,
                unassigned=[Unassigned(id=layout.ids[i], code=r.code, reason=r.text,
                                       x=float(layout.xy[i, 0]), y=float(layout.xy[i, 1]),
                                       **iotd_geo[i],
                                       hover_point_id=hp.ids[left_with[i]]
                                       if i in left_with else None)
                            for i, r in sorted(unassigned.items())],
                summary=summary)
