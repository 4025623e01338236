"""layout -> hover points -> P1 -> P2 -> evaluate -> plan."""

from __future__ import annotations

import time
from datetime import datetime, timedelta

import numpy as np

from .. import __version__
from .allocation import allocate
from .channel import expected_gain, flight_energy_j, mb_to_bits
from .evaluate import Evaluation, energy_of_length_j, evaluate
from .hover_points import HoverPoints, choose_hover_points
from .layout import InvalidLayout, LayoutArrays, LayoutRequest
from .params import J_PER_WH
from .plan import (
    AllocationOut,
    DepotOut,
    EnergyParts,
    HoverPointOut,
    Plan,
    RouteOut,
    Solver,
    Step,
    Summary,
    Unassigned,
)
from .progress import SearchProgress, SearchReport, StageReport
from .reasons import Reason
from .routing.flyable import make_flyable, prefer_priority
from .routing.heuristic import solve_heuristic
from .routing.nn2opt import solve_nn2opt
from .routing.problem import RoutingProblem, RoutingResult

DEFAULT_METHOD = "heuristic"
DEFAULT_TIME_LIMIT_S = 5.0  # a cap: the route search stops when it has converged


def check_reachable(req: LayoutRequest, layout: LayoutArrays) -> None:
    """A battery that cannot fly to the nearest IoTD and back is bad input."""
    nearest = float(np.hypot(*(layout.xy - layout.depot).T).min())
    need = float(flight_energy_j(2.0 * nearest, req.params))
    if need > req.uav.battery_wh * J_PER_WH:
        raise InvalidLayout.one("uav.battery_wh", f"{req.uav.battery_wh} Wh cannot reach the "
                                f"nearest IoTD ({nearest:.1f} m away) and come back: that "
                                f"flight alone needs {need / J_PER_WH:.3f} Wh")


def routing_problem(req: LayoutRequest, hp: HoverPoints, layout: LayoutArrays,
                    energy_j: np.ndarray, nodes: np.ndarray) -> RoutingProblem:
    """P2 over the hover points `nodes` (indices into hp.xy); node i+1 is nodes[i]."""
    u = req.uav
    served = hp.labels >= 0
    data = np.bincount(hp.labels[served], weights=layout.data_mb[served],
                       minlength=hp.xy.shape[0])
    return RoutingProblem.from_energy(layout.depot, hp.xy[nodes], data[nodes], energy_j[nodes],
                                      u.storage_mb, u.battery_j, u.flight_j_per_m,
                                      req.max_uavs)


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

    hp = choose_hover_points(req, layout)
    timings["cluster"] = (time.perf_counter() - t0) * 1e3
    if progress:
        progress("cluster", {"hover_points": int(hp.xy.shape[0])})

    t = time.perf_counter()
    served = hp.labels >= 0
    gain = expected_gain(np.hypot(*(layout.xy[served] - hp.xy[hp.labels[served]]).T), params)
    alloc = allocate(gain, mb_to_bits(layout.data_mb[served]), hp.labels[served],
                     hp.xy.shape[0], params)
    timings["allocate"] = (time.perf_counter() - t) * 1e3

    t = time.perf_counter()
    # one deadline for the whole plan: routing gets what clustering and P1 left
    time_limit_s = max(0.01, time_limit_s - (t - t0))
    nodes = np.flatnonzero(np.bincount(hp.labels[served], minlength=hp.xy.shape[0]) > 0)
    problem = routing_problem(req, hp, layout, alloc.hover_energy_j, nodes)
    hover_total = alloc.hover_energy_j[nodes]
    model_info: dict = {}
    if method == "agentic":
        result = _route_agentic(problem, req, time_limit_s, hover_total, progress, llm,
                                model_info)
    else:
        result = _route(problem, method, time_limit_s, req,
                        _search_reporter(progress, "route", hover_total, req) if progress else None,
                        slm, model_info)
    result.routes = make_flyable(problem, result.routes, result.unrouted)  # every method
    hover_priority = _hover_priority(layout, hp)
    result.routes = prefer_priority(problem, result.routes, result.unrouted,
                                    np.r_[0, hover_priority[nodes]])
    timings["route"] = (time.perf_counter() - t) * 1e3

    unassigned = dict(hp.unassigned)
    left_with = dict(hp.left_with)  # IoTD index -> the hover point left out with it
    labels = hp.labels.copy()
    ranked = np.ptp(layout.priority) > 0
    for node, reason in result.unrouted:
        k = int(nodes[node - 1])
        if reason.code == "uav_limit" and ranked:
            reason = Reason(reason.code, f"{reason.text} (priority {hover_priority[k]}: the "
                            "lowest priorities are left out first)")
        for i in np.flatnonzero(labels == k):
            unassigned[int(i)] = reason.about(f"hover point {hp.ids[k]}")
            left_with[int(i)] = k
            labels[i] = -1
    routes = [[int(nodes[i - 1]) for i in r] for r in result.routes]

    t = time.perf_counter()
    ev = evaluate(layout, params, hp.xy, hp.ids, labels, routes, alloc.charge_s,
                  excused=set(unassigned), max_uavs=req.max_uavs)
    timings["evaluate"] = (time.perf_counter() - t) * 1e3
    solver = Solver(method=method, version=__version__, iterations=result.iterations or None,
                    stopped_by=result.stopped_by,
                    start=model_info.get("start") or result.start or None,
                    model=model_info.get("model"), agentic=model_info.get("agentic"))
    if "inference_ms" in model_info:
        timings["inference"] = model_info["inference_ms"]
    plan = build_plan(layout, hp, labels, routes, ev, unassigned, solver, timings, left_with,
                      req.start_time)
    plan.summary.timings_ms["total"] = round((time.perf_counter() - t0) * 1e3, 3)
    return plan


def _hover_priority(layout: LayoutArrays, hp: HoverPoints) -> np.ndarray:
    """A hover point's priority: the highest of its IoTDs'."""
    out = np.full(hp.xy.shape[0], np.iinfo(np.int64).min, dtype=np.int64)
    served = hp.labels >= 0
    np.maximum.at(out, hp.labels[served], layout.priority[served])
    return out


def _search_reporter(progress: StageReport, stage: str, hover_energy_j: np.ndarray,
                     req: LayoutRequest) -> SearchReport:
    """A route search's progress as a stage event, with the best plan's energy."""
    def report(p: SearchProgress) -> None:
        energy = energy_of_length_j(p.best_length_m, hover_energy_j, req.params)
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


def build_plan(layout: LayoutArrays, hp: HoverPoints, labels: np.ndarray,
               routes: list[list[int]], ev: Evaluation, unassigned: dict[int, Reason],
               solver: Solver, timings: dict[str, float],
               left_with: dict[int, int] | None = None,
               start_time: datetime | None = None) -> Plan:
    """The plan JSON from the evaluation. left_with: IoTD -> the hover point it was left
    out with; start_time: take-off, for the steps' clock times."""
    left_with = left_with or {}
    members: dict[int, list] = {}
    for i in np.flatnonzero(labels >= 0):
        members.setdefault(int(labels[i]), []).append(layout.ids[i])
    shown = sorted(members) if members else []
    hover_points = [HoverPointOut(id=hp.ids[k], x=float(hp.xy[k, 0]), y=float(hp.xy[k, 1]),
                                  iotd_ids=members[k], data_mb=float(ev.hover_data_mb[k]),
                                  charge_s=float(ev.charge_s[k]),
                                  collect_s=float(ev.max_collect_s[k]),
                                  energy_j=float(ev.hover_energy_j[k])) for k in shown]
    route_out = [RouteOut(uav=r, hover_point_ids=[hp.ids[k] for k in route],
                          length_m=float(ev.length_m[r]), flight_s=float(ev.flight_s[r]),
                          duration_s=ev.steps[r][-1].arrival_s,
                          data_mb=float(ev.route_data_mb[r]), energy_j=ev.route_energy[r],
                          battery_used=float(ev.battery_used[r]),
                          steps=with_clock(ev.steps[r], start_time))
                 for r, route in enumerate(routes)]
    allocations = [AllocationOut(iotd_id=layout.ids[i], hover_point_id=hp.ids[labels[i]],
                                 x=float(layout.xy[i, 0]), y=float(layout.xy[i, 1]),
                                 charge_s=float(ev.charge_s[labels[i]]),
                                 collect_s=float(ev.collect_s[i]),
                                 harvested_j=float(ev.harvested_j[i]))
                   for i in np.flatnonzero(labels >= 0)]
    wh = EnergyParts(**{k: v / J_PER_WH for k, v in ev.total.model_dump().items()})
    summary = Summary(uav_count=len(routes), hover_point_count=len(hover_points),
                      total_length_m=ev.total_length_m, total_energy_wh=wh.total,
                      energy_wh=wh, feasible=ev.feasible and not unassigned,
                      violations=ev.violations, solver=solver,
                      timings_ms={k: round(v, 3) for k, v in timings.items()},
                      notes=hp.notes)
    return Plan(depots=[DepotOut(id="depot", x=float(layout.depot[0]),
                                 y=float(layout.depot[1]))],
                hover_points=hover_points, routes=route_out, allocations=allocations,
                unassigned=[Unassigned(id=layout.ids[i], code=r.code, reason=r.text,
                                       x=float(layout.xy[i, 0]), y=float(layout.xy[i, 1]),
                                       hover_point_id=hp.ids[left_with[i]]
                                       if i in left_with else None)
                            for i, r in sorted(unassigned.items())],
                summary=summary)
