"""P2 solvers: the default heuristic (savings + iterated local search) and the paper's
nearest neighbour + 2-opt baseline."""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from . import _kernels as K
from .construction import cheapest_insertion, nearest_neighbour, savings
from .problem import RoutingProblem, RoutingResult

Progress = Callable[[float, float, int], None]  # (elapsed s, best length m, iterations)


def _to_arrays(routes: list[list[int]], n_rows: int, n_nodes: int) -> tuple[np.ndarray,
                                                                           np.ndarray]:
    R = np.zeros((n_rows, n_nodes + 2), dtype=np.int64)
    size = np.zeros(n_rows, dtype=np.int64)
    for r, route in enumerate(routes):
        R[r, 1:len(route) + 1] = route
        size[r] = len(route)
    return R, size


def _from_arrays(R: np.ndarray, size: np.ndarray) -> list[list[int]]:
    return [[int(x) for x in R[r, 1:size[r] + 1]] for r in range(R.shape[0]) if size[r] > 0]


def split_unroutable(problem: RoutingProblem) -> tuple[list[int], list[tuple[int, str]]]:
    """Hover points a UAV can serve alone, and the others with the reason."""
    fits = problem.alone_fits()
    ok, bad = [], []
    for i in range(1, problem.n_hovers + 1):
        if fits[i]:
            ok.append(i)
        elif problem.demand[i] > problem.cap_data:
            bad.append((i, f"data {problem.demand[i]:.3f} MB exceeds the UAV storage "
                           f"{problem.cap_data:.3f} MB"))
        else:
            bad.append((i, "out-and-back flight plus hover needs more than one battery"))
    return ok, bad


def _capacity_bound(problem: RoutingProblem, nodes: list[int]) -> int:
    idx = np.asarray(nodes, dtype=np.int64)
    by_data = problem.demand[idx].sum() / problem.cap_data
    by_energy = problem.hover_m[idx].sum() / problem.cap_len
    return int(np.ceil(max(by_data, by_energy) - 1e-9))


def _enforce_route_cap(problem: RoutingProblem, routes: list[list[int]],
                       unrouted: list[tuple[int, str]]) -> list[list[int]]:
    cap = problem.max_routes
    if cap is None or len(routes) <= cap:
        return routes
    routes = sorted(routes, key=lambda r: problem.demand[np.asarray(r)].sum(), reverse=True)
    need = _capacity_bound(problem, [i for r in routes for i in r])
    while len(routes) > cap:
        victim = routes.pop()
        for c in cheapest_insertion(problem, routes, victim):
            unrouted.append((c, f"max_uavs={cap} UAVs cannot carry every hover point "
                                f"(storage and battery need at least {need}; "
                                "this one found no room)"))
    return routes


def solve_heuristic(problem: RoutingProblem, time_limit_s: float = 1.0, seed: int = 0,
                    max_iterations: int | None = None, neighbours: int = 16,
                    stall_iterations: int | None = None,
                    progress: Progress | None = None,
                    initial: list[list[int]] | None = None) -> RoutingResult:
    """Savings construction, then iterated local search (ruin and recreate + descent with
    relocate/Or-opt, swap, 2-opt, 2-opt*) until the time limit, max_iterations, or
    stall_iterations without a better plan (default 500 per hover point, at least 2000).

    The annealing temperature follows elapsed time, or iterations when max_iterations is
    given: for a seed the result is reproducible when max_iterations is given and reached
    within the time limit; otherwise it depends on the machine's speed. `initial` routes
    (e.g. the SLM's) replace the savings construction when they cover every routable
    hover point."""
    start = time.perf_counter()
    nodes, unrouted = split_unroutable(problem)
    if not nodes:
        return RoutingResult([], unrouted)
    starts = [savings(problem, nodes)]
    if initial is not None and sorted(i for r in initial for i in r) == sorted(nodes) \
            and all(problem.route_fits(r) for r in initial):
        starts.append([list(r) for r in initial])
    n_nodes = problem.n_hovers + 1
    args = (problem.dist, problem.demand.astype(float), problem.hover_m.astype(float),
            float(problem.cap_data), float(problem.cap_len))
    K.seed_rng(seed)
    chosen = None
    for cand in starts:  # descend every start; the ILS goes on from the best one
        left_out = list(unrouted)
        routes = _enforce_route_cap(problem, cand, left_out)
        routed = sorted(i for r in routes for i in r)
        if not routed:
            continue
        spare = 2 if problem.max_routes is None else max(0, problem.max_routes - len(routes))
        R, size = _to_arrays(routes, len(routes) + min(spare, 2), n_nodes)
        mask = np.zeros(n_nodes, dtype=bool)  # hover points left out stay out of the search
        mask[routed] = True
        nb = _restrict(problem.neighbours(neighbours), mask)
        nb_full = _restrict(problem.neighbours(n_nodes), mask)
        K.local_search(R, size, R.shape[0], *args, nb, np.asarray(routed, dtype=np.int64),
                       True)
        length = K.total_length(R, size, R.shape[0], problem.dist)
        key = (len(left_out), length)
        if chosen is None or key < chosen[0]:
            chosen = (key, R, size, routed, left_out, nb, nb_full)
    if chosen is None:
        return RoutingResult([], unrouted)
    (_, best), R, size, routed, unrouted, nb, nb_full = chosen
    best_R, best_size = R.copy(), size.copy()
    history = [(time.perf_counter() - start, best)]
    n = len(routed)
    remove_min, remove_max = min(n, 3), max(min(n, 3), min(n, max(4, n // 6)))
    temp0 = 0.01 * best / max(1.0, np.sqrt(n))  # metres; tuned on K=100 instances
    iterations, batch, last_gain = 0, 8, 0
    stall = stall_iterations if stall_iterations is not None else max(2000, 500 * n)
    while n > 3:  # up to 3 hover points the descent is already optimal
        elapsed = time.perf_counter() - start
        if elapsed >= time_limit_s or (max_iterations is not None
                                       and iterations >= max_iterations):
            break
        if iterations - last_gain >= stall:
            break
        frac = elapsed / time_limit_s
        if max_iterations is not None:
            frac = iterations / max_iterations
            batch = min(batch, max_iterations - iterations)
        t_from = temp0 * max(0.0, 1.0 - frac)
        bR, bs, val = K.ils(R, size, R.shape[0], *args, nb, nb_full, batch, t_from,
                            t_from * 0.9, remove_min, remove_max, True)
        iterations += batch
        if val < best - 1e-7:
            last_gain = iterations
            best, best_R, best_size = val, bR.copy(), bs.copy()
            history.append((time.perf_counter() - start, best))
        if progress:
            progress(time.perf_counter() - start, best, iterations)
        batch = min(batch * 2, 64)
    return RoutingResult(_from_arrays(best_R, best_size), unrouted, iterations, history)


def _restrict(nb: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Neighbour lists holding only routed hover points (rows keep their width by
    repeating the nearest one; repeats are harmless to the moves)."""
    out = nb.copy()
    for i in range(nb.shape[0]):
        keep = nb[i][mask[nb[i]]]
        if keep.size == 0:
            keep = np.flatnonzero(mask)[:1]
        out[i] = np.resize(keep, nb.shape[1])
    return out


def solve_nn2opt(problem: RoutingProblem, seed: int = 0) -> RoutingResult:
    """The paper's baseline: nearest neighbour under both capacities, then 2-opt per route."""
    nodes, unrouted = split_unroutable(problem)
    if not nodes:
        return RoutingResult([], unrouted)
    routes = _enforce_route_cap(problem, nearest_neighbour(problem, nodes), unrouted)
    routes = [two_opt(problem.dist, r) for r in routes]
    return RoutingResult(routes, unrouted)


def two_opt(dist: np.ndarray, route: list[int]) -> list[int]:
    """Best-improvement 2-opt on one closed route through the depot (vectorised scan)."""
    seq = np.array([0, *route, 0], dtype=np.int64)
    m = seq.size
    if m < 5:
        return list(route)
    while True:
        a, b = seq[:-1], seq[1:]
        # delta[i, j] for reversing seq[i+1..j]: d(a_i, a_j) + d(b_i, b_j) - d(a_i,b_i) - d(a_j,b_j)
        delta = (dist[a[:, None], a[None, :]] + dist[b[:, None], b[None, :]]
                 - dist[a, b][:, None] - dist[a, b][None, :])
        delta = np.triu(delta, k=2)
        i, j = np.unravel_index(int(np.argmin(delta)), delta.shape)
        if delta[i, j] >= -1e-9:
            break
        seq[i + 1:j + 1] = seq[i + 1:j + 1][::-1]
    return [int(x) for x in seq[1:-1]]


def warm_up() -> None:
    """Load (or compile) the numba kernels, so the first plan's time limit is its own."""
    rng = np.random.default_rng(0)
    xy = np.vstack([[0.0, 0.0], rng.uniform(0, 100, (12, 2))])
    problem = RoutingProblem(xy, np.r_[0.0, np.ones(12)], np.zeros(13), 5.0, 1e6)
    solve_heuristic(problem, time_limit_s=5.0, max_iterations=4)


def perturb(problem: RoutingProblem, routes: list[list[int]], n_remove: int, seed: int,
            neighbours: int = 16) -> list[list[int]] | None:
    """Ruin a string of n_remove nearby hover points, recreate greedily, then descend.
    None when the recreate found no room (the caller keeps what it had)."""
    n_nodes = problem.n_hovers + 1
    routed = sorted(i for r in routes for i in r)
    if len(routed) < 2:
        return [list(r) for r in routes]
    rows = len(routes) + (1 if problem.max_routes is None or len(routes) < problem.max_routes
                          else 0)
    R, size = _to_arrays(routes, rows, n_nodes)
    mask = np.zeros(n_nodes, dtype=bool)
    mask[routed] = True
    nb = _restrict(problem.neighbours(neighbours), mask)
    nb_full = _restrict(problem.neighbours(n_nodes), mask)
    args = (problem.dist, problem.demand.astype(float), problem.hover_m.astype(float),
            float(problem.cap_data), float(problem.cap_len))
    K.seed_rng(seed)
    if not K.ruin_recreate(R, size, rows, *args, nb_full, max(1, min(n_remove, len(routed))),
                           0.01):
        return None
    order = np.asarray(routed, dtype=np.int64)
    np.random.default_rng(seed).shuffle(order)
    K.local_search(R, size, rows, *args, nb, order, True)
    return _from_arrays(R, size)
