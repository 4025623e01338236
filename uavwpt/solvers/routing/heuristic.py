"""The default P2 solver: savings construction, then iterated local search (ruin and
recreate + descent with relocate/Or-opt, swap, 2-opt, 2-opt*) until a stopping criterion."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from . import _kernels as kernels
from .construction import savings
from .encoding import all_fit, from_arrays, kernel_args, neighbour_lists, to_arrays
from .flyable import enforce_route_cap, make_flyable, split_unroutable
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
Progress = Callable[[float, float, int], None]  # (elapsed s, best length m, iterations)


@dataclass(frozen=True)
class HeuristicParams:
    """The heuristic's tuning numbers (tuned on the paper's K=50..200 instances)."""

    neighbours: int = 16  # granular neighbourhood of the descent
    temperature: float = 0.01  # start temperature: this share of the length / sqrt(n)
    anneal_per_hover: int = 60  # annealing horizon, iterations per hover point ...
    min_anneal: int = 1_000  # ... and at least this many
    no_improvement_per_hover: int = 20  # converged after this many iterations per hover
    min_no_improvement: int = 500  # point without a better plan, and at least this many
    batch_max: int = 64  # iterations per kernel call (the criteria are read between calls)

    def anneal_iterations(self, n: int) -> int:
        return max(self.min_anneal, self.anneal_per_hover * n)

    def no_improvement(self, n: int) -> int:
        return max(self.min_no_improvement, self.no_improvement_per_hover * n)


DEFAULT_PARAMS = HeuristicParams()


def default_stop(n: int, time_limit_s: float, max_iterations: int | None = None,
                 params: HeuristicParams = DEFAULT_PARAMS) -> FirstOf:
    """Converged (counted in iterations, sized to the instance), or the time limit as a
    cap, or max_iterations when given."""
    criteria: list[StoppingCriterion] = [NoImprovement(params.no_improvement(n)),
                                         MaxRuntime(time_limit_s)]
    if max_iterations is not None:
        criteria.append(MaxIterations(max_iterations))
    return FirstOf(*criteria)


def solve_heuristic(problem: RoutingProblem, time_limit_s: float = 1.0, seed: int = 0,
                    max_iterations: int | None = None, progress: Progress | None = None,
                    initial: list[list[int]] | None = None,
                    stop: StoppingCriterion | None = None,
                    params: HeuristicParams = DEFAULT_PARAMS) -> RoutingResult:
    """Savings (and `initial`, e.g. the SLM's routes, when they cover every routable hover
    point and fit), each descended; the ILS goes on from the better one until `stop`
    (default: `default_stop`). The temperature falls with iterations, so a run that
    is not stopped by the clock is the same for a seed on any machine. Every route of the
    result is within battery and storage."""
    start = time.perf_counter()
    nodes, unrouted = split_unroutable(problem)
    if not nodes:
        return RoutingResult([], unrouted, stopped_by="converged")
    stop = stop if stop is not None else default_stop(len(nodes), time_limit_s,
                                                      max_iterations, params)
    starts = [savings(problem, nodes)]
    if initial is not None and sorted(i for r in initial for i in r) == sorted(nodes) \
            and all(problem.route_fits(r) for r in initial):
        starts.append([list(r) for r in initial])
    kernels.seed_rng(seed)
    best_start = _descend_starts(problem, starts, unrouted, params)
    if best_start is None:
        return RoutingResult([], unrouted, stopped_by="converged")
    R, size, routed, unrouted = best_start
    best_R, best_size = R.copy(), size.copy()
    best = kernels.total_length(R, size, R.shape[0], problem.dist)
    history = [(time.perf_counter() - start, best)]
    iterations, why = 0, "converged"  # up to 3 hover points the descent is optimal
    if len(routed) > 3:
        best, best_R, best_size, iterations, why = _iterate(
            problem, R, size, routed, best, stop, params, progress, start, history)
    routes = make_flyable(problem, from_arrays(best_R, best_size), unrouted)
    return RoutingResult(routes, unrouted, iterations, history, why)


def _descend_starts(problem: RoutingProblem, starts: list[list[list[int]]],
                    unrouted: list[tuple[int, str]], params: HeuristicParams):
    """Descend every start under the UAV cap; the one leaving fewest out, then shortest."""
    n_nodes = problem.n_hovers + 1
    args = kernel_args(problem)
    chosen = None
    for cand in starts:
        left_out = list(unrouted)
        routes = enforce_route_cap(problem, cand, left_out)
        routed = sorted(i for r in routes for i in r)
        if not routed:
            continue
        spare = 2 if problem.max_routes is None else max(0, problem.max_routes - len(routes))
        R, size = to_arrays(routes, len(routes) + min(spare, 2), n_nodes)
        nb, _ = neighbour_lists(problem, routed, params.neighbours)
        kernels.local_search(R, size, R.shape[0], *args, nb,
                             np.asarray(routed, dtype=np.int64), True)
        key = (len(left_out), kernels.total_length(R, size, R.shape[0], problem.dist))
        if chosen is None or key < chosen[0]:
            chosen = (key, R, size, routed, left_out)
    return None if chosen is None else chosen[1:]


def _iterate(problem: RoutingProblem, R: np.ndarray, size: np.ndarray, routed: list[int],
             best: float, stop: StoppingCriterion, params: HeuristicParams,
             progress: Progress | None, start: float, history: list[tuple[float, float]]):
    """The ILS loop, in batches between which `stop` is asked."""
    args = kernel_args(problem)
    nb, nb_full = neighbour_lists(problem, routed, params.neighbours)
    routed_arr = np.asarray(routed, dtype=np.int64)
    n = len(routed)
    remove_min, remove_max = min(n, 3), max(min(n, 3), min(n, max(4, n // 6)))
    temp0 = params.temperature * best / max(1.0, np.sqrt(n))  # metres
    horizon = iteration_budget(stop) or params.anneal_iterations(n)
    best_R, best_size = R.copy(), size.copy()
    iterations, batch = 0, 8
    while not stop(iterations, best):
        budget = iteration_budget(stop)
        if budget is not None:
            batch = min(batch, budget - iterations)
        t_from = temp0 * max(0.0, 1.0 - iterations / horizon)
        t_to = temp0 * max(0.0, 1.0 - (iterations + batch) / horizon)
        bR, bs, val = kernels.ils(R, size, R.shape[0], *args, nb, nb_full, routed_arr, batch,
                                  t_from, t_to, remove_min, remove_max, True)
        iterations += batch
        if val < best - 1e-7:
            if all_fit(problem, bR, bs):
                best, best_R, best_size = val, bR.copy(), bs.copy()
                history.append((time.perf_counter() - start, best))
            else:  # a kernel bug: never keep a plan a UAV cannot fly
                log.error("route search produced a route over battery or storage; dropped")
        if progress:
            progress(time.perf_counter() - start, best, iterations)
        batch = min(batch * 2, params.batch_max)
    return best, best_R, best_size, iterations, stopped_by(stop)
