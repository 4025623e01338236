"""The paper's baseline: nearest neighbour under both capacities, then 2-opt per route."""

from __future__ import annotations

import numpy as np

from .construction import nearest_neighbour
from .flyable import enforce_route_cap, split_unroutable
from .problem import RoutingProblem, RoutingResult


def solve_nn2opt(problem: RoutingProblem) -> RoutingResult:
    nodes, unrouted = split_unroutable(problem)
    if not nodes:
        return RoutingResult([], unrouted)
    routes = enforce_route_cap(problem, nearest_neighbour(problem, nodes), unrouted)
    routes = [two_opt(problem.dist, r, problem.directed) for r in routes]
    return RoutingResult(routes, unrouted, stopped_by="converged")


def two_opt(dist: np.ndarray, route: list[int], directed: bool = False) -> list[int]:
    """Best-improvement 2-opt on one closed route through the depot (vectorised scan);
    directed: dist is not symmetric, a reversed stretch is priced as flown backwards."""
    seq = np.array([0, *route, 0], dtype=np.int64)
    m = seq.size
    if m < 5:
        return list(route)
    while True:
        a, b = seq[:-1], seq[1:]
        # delta[i, j] for reversing seq[i+1..j]: d(a_i, a_j) + d(b_i, b_j) - d(a_i,b_i) - d(a_j,b_j)
        delta = (
            dist[a[:, None], a[None, :]]
            + dist[b[:, None], b[None, :]]
            - dist[a, b][:, None]
            - dist[a, b][None, :]
        )
        if directed:  # seq[i+1..j] reversed: its legs flown backwards, turn[j] - turn[i+1]
            turn = np.r_[0.0, np.cumsum(dist[b, a] - dist[a, b])]
            delta += turn[None, :-1] - turn[1:, None]
        delta = np.triu(delta, k=2)
        i, j = np.unravel_index(int(np.argmin(delta)), delta.shape)
        if delta[i, j] >= -1e-9:
            break
        seq[i + 1 : j + 1] = seq[i + 1 : j + 1][::-1]
    return [int(x) for x in seq[1:-1]]
