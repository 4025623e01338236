"""The route search for fleets: several UAV types (each its own battery, storage, J per
metre and hover energies) based at several depots. The same kernels and ILS as the
single-type heuristic, over one row per airframe; the starts are greedy insertions in
random orders (savings assumes one type at one depot)."""

from __future__ import annotations

import logging
import time

import numpy as np

from ...schema.reasons import Reason, battery_reason
from ..progress import SearchReport
from . import _kernels as kernels
from .encoding import all_fit, kernel_args, rows_used, to_arrays
from .flyable import shed_until_fits
from .problem import RoutingProblem, RoutingResult
from .search import DEFAULT_HEURISTIC, HeuristicParams, descend, run_ils
from .stop import FirstOf, NoImprovement, StoppingCriterion, stopped_by

Unrouted = list[tuple[int, Reason]]
log = logging.getLogger(__name__)


def split_fleet(problem: RoutingProblem) -> tuple[list[int], Unrouted]:
    """Hover points some UAV type can serve alone from its depot, and the others with the
    reason (the closest any type comes)."""
    fits = np.zeros(problem.n_nodes, dtype=bool)
    for t in range(len(problem.types)):
        fits |= problem.alone_fits(t)
    storage = max(t.cap_data for t in problem.types)
    ok, bad = [], []
    for i in range(1, problem.n_hovers + 1):
        if fits[i]:
            ok.append(i)
        elif problem.demand[i] > storage:
            bad.append((i, Reason("storage_exceeded_alone",
                                  f"data {problem.demand[i]:.3f} MB exceeds the largest "
                                  f"UAV storage of the fleet, {storage:.3f} MB")))
        else:
            flight_over = all(2.0 * problem.dist[t.depot, i] > t.cap_len
                              for t in problem.types)
            bad.append((i, battery_reason(
                "no UAV type of the fleet can fly out from its depot and back" if flight_over
                else "no UAV type of the fleet can fly out, hover and come back on one "
                     "battery", flight_over)))
    return ok, bad


def fleet_rows(problem: RoutingProblem, nodes: list[int]) -> np.ndarray:
    """One row per airframe a plan could use: each type's count, but no more than twice
    the routes that type alone would need for these hover points (storage and battery,
    a lower bound) plus four, and no more than hover points: the route state, allocated
    per descent, grows with the rows."""
    idx = np.asarray(nodes, dtype=np.int64)
    rows = []
    for i, t in enumerate(problem.types):
        need = max(problem.demand[idx].sum() / t.cap_data, t.hover_m[idx].sum() / t.cap_len)
        useful = min(len(nodes), 2 * int(np.ceil(need)) + 4)
        rows.append(np.full(min(t.count if t.count is not None else useful, useful), i))
    return np.concatenate(rows).astype(np.int64)


def fleet_limit_reason(problem: RoutingProblem, timed_out: bool = False) -> Reason:
    counts = ", ".join(f"{t.count} {t.name}" for t in problem.types)
    when = " before the time limit stopped the search" if timed_out else ""
    return Reason("uav_limit", f"the fleet ({counts}) cannot carry every hover point within "
                  f"each type's storage and battery; this one found no room{when}")


def greedy_start(problem: RoutingProblem, nodes: list[int], rtype: np.ndarray,
                 depots: np.ndarray, args: tuple, neighbours: int,
                 rounds: int = 3) -> tuple[np.ndarray, np.ndarray, int]:
    """Cheapest insertion in a random order, descended; what found no room is inserted
    again into the shorter routes the descent left, up to `rounds` times (a random order
    spreads early hover points over many rows and fills batteries with detours). Returns
    the rows and how many hover points are still out."""
    n_rows = rtype.shape[0]
    order = np.asarray(nodes, dtype=np.int64)
    R, size = to_arrays([], n_rows, problem.n_nodes, depots)
    out = kernels.recreate(R, size, n_rows, rtype, *args, order.copy(), len(nodes), 0.0, True)
    descend(problem, R, size, rtype, nodes, neighbours, order)
    for _ in range(rounds):
        if out == 0:
            break
        routed = {int(c) for r in rows_used(size) for c in R[r, 1:size[r] + 1]}
        left = np.array([c for c in nodes if c not in routed], dtype=np.int64)
        out = kernels.recreate(R, size, n_rows, rtype, *args, left, left.shape[0], 0.0, True)
        descend(problem, R, size, rtype, nodes, neighbours, order)
    return R, size, out


def solve_fleet(problem: RoutingProblem, stop: StoppingCriterion, seed: int = 0,
                progress: SearchReport | None = None, restarts: int = 3,
                params: HeuristicParams = DEFAULT_HEURISTIC) -> RoutingResult:
    """Greedy insertion in a random order, descended, then ILS until it converges; again
    from `restarts` further orders while `stop` allows; the plan leaving fewest hover
    points out, then cheapest (least energy), wins. Every route is within its type's
    battery and storage."""
    start = time.perf_counter()
    nodes, unrouted = split_fleet(problem)
    if not nodes:
        return RoutingResult([], unrouted, stopped_by="converged")
    rtype = fleet_rows(problem, nodes)
    depots = np.array([problem.types[t].depot for t in rtype], dtype=np.int64)
    args = kernel_args(problem)
    D, _, _, _, scale, exc = args
    n_rows = rtype.shape[0]
    # above any plan's cost: a plan leaving fewer out is always cheaper
    penalty = ((len(nodes) + n_rows + 1) * float(D.max()) * float(scale.max())
               + float(exc.max()) * len(nodes) + 1.0)
    kernels.seed_rng(seed)
    best: tuple[int, float, np.ndarray, np.ndarray] | None = None
    iterations, why = 0, "converged"
    for _run in range(restarts + 1):
        if why != "converged":
            break
        R, size, out = greedy_start(problem, nodes, rtype, depots, args, params.neighbours)
        cost = kernels.total_cost(R, size, n_rows, rtype, D, scale, exc)
        if len(nodes) > 3 or out:
            run_stop = FirstOf(stop, NoImprovement(params.no_improvement(len(nodes), "fleet")))
            ran = run_ils(problem, R, size, nodes, cost + penalty * out,
                          penalty if out else 0.0, run_stop, iterations, params, progress,
                          start, rtype)
            R, size = ran.R, ran.size
            iterations += ran.iterations
            why = stopped_by(run_stop)
            cost = kernels.total_cost(R, size, n_rows, rtype, D, scale, exc)
        left = len(nodes) - int(size.sum())
        if best is None or (left, cost) < best[:2]:
            best = (left, cost, R.copy(), size.copy())
    assert best is not None  # restarts + 1 >= 1 runs
    _, _, R, size = best
    if not all_fit(problem, R, size, rtype):  # a kernel bug: fleet_flyable mends it
        log.error("fleet search produced a route over its type's battery or storage")
    used = rows_used(size)
    routes = [[int(x) for x in R[r, 1:size[r] + 1]] for r in used]
    routed = {i for r in routes for i in r}
    reason = fleet_limit_reason(problem, why == "time_limit")
    unrouted += [(c, reason) for c in nodes if c not in routed]
    return RoutingResult(routes, unrouted, iterations, [], why, "insertion",
                         [int(rtype[r]) for r in used])


def fleet_flyable(problem: RoutingProblem, routes: list[list[int]], route_types: list[int],
                  unrouted: Unrouted) -> tuple[list[list[int]], list[int]]:
    """Every route within its own type's battery and storage, whatever produced it: a
    route over either gives up hover points (the one whose removal saves the most first)
    until it fits; those join `unrouted`. Routes that fit are returned unchanged."""
    out, types = [], []
    reason = fleet_limit_reason(problem)
    for route, t in zip(routes, route_types, strict=True):
        route = list(route)
        unrouted += [(c, reason) for c in shed_until_fits(problem, route, t)]
        if route:
            out.append(route)
            types.append(t)
    return out, types
