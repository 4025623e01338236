"""The default P2 solver: savings construction, then iterated local search (ruin and
recreate + descent with relocate/Or-opt, swap, 2-opt, 2-opt*) until a stopping criterion."""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

import numpy as np

from ..progress import SearchProgress, SearchReport
from . import _kernels as kernels
from .construction import cheapest_insertion, savings
from .encoding import all_fit, from_arrays, kernel_args, neighbour_lists, one_type, to_arrays
from .flyable import (
    Unrouted,
    capacity_bound,
    enforce_route_cap,
    make_flyable,
    split_unroutable,
    uav_limit_reason,
)
from .problem import RoutingProblem, RoutingResult
from .stop import (
    FirstOf,
    MaxIterations,
    MaxRuntime,
    NoImprovement,
    StoppingCriterion,
    iteration_budget,
    stopped_by,
)

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class HeuristicParams:
    """The heuristic's tuning numbers (tuned on the paper's and battery-bound K=50..200
    instances, `uavwpt bench routing`)."""

    neighbours: int = 16  # granular neighbourhood of the descent
    temperature: float = 0.01  # start temperature: this share of the length / sqrt(n)
    anneal_per_hover: int = 60  # annealing horizon, iterations per hover point ...
    min_anneal: int = 1_000  # ... and at least this many
    no_improvement_per_hover: int = 10  # a run has converged after this many iterations
    min_no_improvement: int = 300  # per hover point without a better plan (at least this)
    restarts: int = 3  # further runs from sweep partitions at evenly spread angles
    batch_max: int = 64  # iterations per kernel call (the criteria are read between calls)

    def anneal_iterations(self, n: int) -> int:
        return max(self.min_anneal, self.anneal_per_hover * n)

    def no_improvement(self, n: int) -> int:
        return max(self.min_no_improvement, self.no_improvement_per_hover * n)


DEFAULT_PARAMS = HeuristicParams()


def default_stop(time_limit_s: float, max_iterations: int | None = None) -> StoppingCriterion:
    """The caps on the whole search: the time limit, and max_iterations when given. Each
    run of the search ends when it has converged (`HeuristicParams.no_improvement`)."""
    if max_iterations is None:
        return MaxRuntime(time_limit_s)
    return FirstOf(MaxRuntime(time_limit_s), MaxIterations(max_iterations))


@dataclass
class _Best:
    unrouted: Unrouted
    length: float
    R: np.ndarray
    size: np.ndarray
    start: str = "savings"

    def key(self) -> tuple[int, float]:
        return len(self.unrouted), self.length


def solve_heuristic(problem: RoutingProblem, time_limit_s: float = 1.0, seed: int = 0,
                    max_iterations: int | None = None, progress: SearchReport | None = None,
                    initial: list[list[int]] | None = None,
                    stop: StoppingCriterion | None = None,
                    params: HeuristicParams = DEFAULT_PARAMS) -> RoutingResult:
    """Savings (and `initial`, e.g. the SLM's routes, when they cover every routable hover
    point and fit), each descended; an ILS run from the better one until it converges, then
    `params.restarts` runs from sweep partitions; the best plan wins. `stop` (default: the
    time limit, and max_iterations when given) caps the whole search. The temperature
    falls with iterations, so a search that the clock does not stop is the same for a
    seed on any machine. Every route of the result is within battery and storage. A fleet
    (several types or depots) is planned by `fleet.solve_fleet` under the same stop."""
    start = time.perf_counter()
    stop = stop if stop is not None else default_stop(time_limit_s, max_iterations)
    if problem.is_fleet:
        from .fleet import solve_fleet

        return solve_fleet(problem, stop, seed, progress, params.restarts, params)
    nodes, unrouted = split_unroutable(problem)
    if not nodes:
        return RoutingResult([], unrouted, stopped_by="converged")
    starts = {"savings": savings(problem, nodes)}
    if initial is not None and sorted(i for r in initial for i in r) == sorted(nodes) \
            and all(problem.route_fits(r) for r in initial):
        starts["initial"] = [list(r) for r in initial]
    kernels.seed_rng(seed)
    history: list[tuple[float, float]] = []
    best: _Best | None = None
    iterations, why = 0, "converged"
    for run in range(params.restarts + 1):
        if run > 0:
            if why != "converged":
                break
            starts = _restart(problem, nodes, best, run, params)
        begun = _descend_starts(problem, nodes, starts, unrouted, params)
        if begun is None:
            continue
        R, size, routed, left_out, label = begun
        length = kernels.total_length(R, size, R.shape[0], problem.dist)
        cand = _Best(left_out, length, R.copy(), size.copy(), label)
        capped = len(left_out) > len(unrouted)  # the UAV cap left some out: the search
        search = nodes if capped else routed  # may route them, at a penalty when it does not
        if len(search) > 3:  # up to 3 hover points the descent is optimal
            run_stop = FirstOf(stop, NoImprovement(params.no_improvement(len(search))))
            report = None
            if progress is not None:
                so_far = best.length if best is not None else np.inf

                def report(p: SearchProgress, so_far: float = so_far) -> None:
                    progress(SearchProgress(p.elapsed_s, min(p.best_length_m, so_far),
                                            p.iterations))
            # above any plan's length: a plan leaving fewer out is always cheaper
            penalty = (len(nodes) + R.shape[0] + 1) * float(problem.dist.max()) + 1.0 \
                if capped else 0.0
            _, cand.R, cand.size, done = _iterate(
                problem, R, size, search, length + penalty * (len(search) - len(routed)),
                penalty, run_stop, iterations, params, report, start)
            cand.length = kernels.total_length(cand.R, cand.size, R.shape[0], problem.dist)
            if capped:
                cand.unrouted = _left_out(problem, nodes, unrouted, cand)
            iterations += done
            why = stopped_by(run_stop)
        if best is None or cand.key() < best.key():
            best = cand
            history.append((time.perf_counter() - start, best.length))
    if best is None:
        return RoutingResult([], unrouted, stopped_by="converged")
    routes = make_flyable(problem, from_arrays(best.R, best.size), best.unrouted)
    return RoutingResult(routes, best.unrouted, iterations, history, why, best.start)


def sweep(problem: RoutingProblem, nodes: list[int], n_routes: int,
          offset_rad: float = 0.0) -> list[list[int]]:
    """Hover points by angle around the depot (from offset_rad), cut into routes as they
    fill up (about len(nodes) / n_routes each, fewer when a route is full)."""
    rel = problem.xy[nodes] - problem.xy[0]
    angle = np.mod(np.arctan2(rel[:, 1], rel[:, 0]) - offset_rad, 2 * np.pi)
    order = [nodes[i] for i in np.argsort(angle, kind="stable")]
    per = max(1, int(np.ceil(len(order) / n_routes)))
    routes: list[list[int]] = [[]]
    for node in order:
        trial = [*routes[-1], node]
        if routes[-1] and (len(routes[-1]) >= per or not problem.route_fits(trial)):
            routes.append([node])
        else:
            routes[-1] = trial
    return routes


def _restart(problem: RoutingProblem, nodes: list[int], best: _Best | None, run: int,
             params: HeuristicParams) -> dict[str, list[list[int]]]:
    """The start of a further run: when the UAV cap left hover points out, the best plan
    with as many of them inserted as now find room (its routes are shorter than at the
    start); otherwise (or also) a sweep partition at the run's angle."""
    m = int(np.count_nonzero(best.size)) if best is not None else 1
    if problem.max_routes is not None:
        m = min(m, problem.max_routes)
    starts = {f"sweep {run}": sweep(problem, nodes, m, 2 * np.pi * (run - 1) / params.restarts)}
    if best is not None and len(best.unrouted) > problem.n_hovers - len(nodes):  # capped
        routes = from_arrays(best.R, best.size)
        routed = {i for r in routes for i in r}
        left = [c for c in nodes if c not in routed]
        if len(cheapest_insertion(problem, routes, left)) < len(left):
            starts = {f"{best.start} + reinserted": routes, **starts}
    return starts


def _descend_starts(problem: RoutingProblem, nodes: list[int],
                    starts: dict[str, list[list[int]]], unrouted: Unrouted,
                    params: HeuristicParams):
    """Descend every start under the UAV cap; the one leaving fewest out, then shortest.
    Routable hover points a start lacks are left out for the UAV cap."""
    n_nodes = problem.n_hovers + 1
    args = kernel_args(problem)
    chosen = None
    for label, cand in starts.items():
        left_out = list(unrouted)
        routes = enforce_route_cap(problem, cand, left_out)
        routed = sorted(i for r in routes for i in r)
        missing = sorted(set(nodes) - set(routed) - {c for c, _ in left_out})
        if missing:
            reason = uav_limit_reason(problem, capacity_bound(problem, nodes))
            left_out += [(c, reason) for c in missing]
        if not routed:
            continue
        spare = 2 if problem.max_routes is None else max(0, problem.max_routes - len(routes))
        R, size = to_arrays(routes, len(routes) + min(spare, 2), n_nodes)
        nb, _ = neighbour_lists(problem, routed, params.neighbours)
        kernels.local_search(R, size, R.shape[0], one_type(R.shape[0]), *args, nb,
                             np.asarray(routed, dtype=np.int64), True)
        key = (len(left_out), kernels.total_length(R, size, R.shape[0], problem.dist))
        if chosen is None or key < chosen[0]:
            chosen = (key, R, size, routed, left_out, label)
    return None if chosen is None else chosen[1:]


def _left_out(problem: RoutingProblem, nodes: list[int], unrouted: Unrouted,
              plan: _Best) -> Unrouted:
    routed = {i for r in from_arrays(plan.R, plan.size) for i in r}
    reason = uav_limit_reason(problem, capacity_bound(problem, nodes))
    return [*unrouted, *((c, reason) for c in nodes if c not in routed)]


def _iterate(problem: RoutingProblem, R: np.ndarray, size: np.ndarray, routed: list[int],
             best: float, out_penalty: float, stop: StoppingCriterion, done_before: int,
             params: HeuristicParams, progress: SearchReport | None, start: float,
             rtype: np.ndarray | None = None):
    """One ILS run over the hover points `routed`, in batches between which `stop` is asked
    (with the iterations of the whole search). With out_penalty > 0 some of them may stay
    out, each costing that many metres. rtype: each row's UAV type (one type when not
    given). Returns the best cost, its routes and the iterations of this run."""
    args = kernel_args(problem)
    rtype = one_type(R.shape[0]) if rtype is None else rtype
    _, _, _, _, scale, exc = args
    nb, nb_full = neighbour_lists(problem, routed, params.neighbours)
    routed_arr = np.asarray(routed, dtype=np.int64)
    n = len(routed)
    remove_min, remove_max = min(n, 3), max(min(n, 3), min(n, max(4, n // 6)))
    length = kernels.total_cost(R, size, R.shape[0], rtype, problem.dist, scale, exc)
    temp0 = params.temperature * length / max(1.0, np.sqrt(n))  # metres
    horizon = params.anneal_iterations(n)
    best_R, best_size = R.copy(), size.copy()
    iterations, batch = 0, 8
    budget = iteration_budget(stop)
    while not stop(done_before + iterations, best):
        if budget is not None:
            batch = max(1, min(batch, budget - done_before - iterations))
        t_from = temp0 * max(0.0, 1.0 - iterations / horizon)
        t_to = temp0 * max(0.0, 1.0 - (iterations + batch) / horizon)
        bR, bs, val = kernels.ils(R, size, R.shape[0], rtype, *args, nb, nb_full, routed_arr,
                                  batch, t_from, t_to, remove_min, remove_max, True,
                                  out_penalty)
        iterations += batch
        if val < best - 1e-7:
            if all_fit(problem, bR, bs, rtype):
                best, best_R, best_size = val, bR.copy(), bs.copy()
            else:  # a kernel bug: never keep a plan a UAV cannot fly
                log.error("route search produced a route over battery or storage; dropped")
        if progress:
            shown = kernels.total_cost(best_R, best_size, R.shape[0], rtype, problem.dist,
                                       scale, exc)
            progress(SearchProgress(time.perf_counter() - start, shown, done_before + iterations))
        batch = min(batch * 2, params.batch_max)
    return best, best_R, best_size, iterations
