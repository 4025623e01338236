"""Each airframe's hover points routed again, at most as many sorties as it flies: with
the points of an airframe fixed, its day is its flight time plus fixed hovers and
turnarounds, so the shortest routes (routing's own search, P2 over those points) shorten
its day and save energy at once."""

from __future__ import annotations

import time

import numpy as np

from ..routing.heuristic import solve_heuristic
from ..routing.problem import RoutingProblem
from .sortie_costs import SortieCosts
from .state import SortieState


def sub_problem(costs: SortieCosts, t: int, nodes: list[int], max_routes: int) -> RoutingProblem:
    """P2 of type t over these nodes (node i+1 of the result is nodes[i])."""
    tc = costs.types[t]
    idx = np.r_[tc.depot, np.asarray(nodes, dtype=np.int64)]
    return RoutingProblem(
        costs.xy[idx],
        costs.demand[idx],
        tc.hover_m[idx],
        tc.cap_data,
        tc.cap_len,
        max_routes,
        dist=costs.dist[np.ix_(idx, idx)],
    )


def reroute_airframes(state: SortieState, deadline: float) -> bool:
    """Every airframe's sorties replaced by routing's plan of their hover points when it
    is shorter in all and needs no more sorties; whether any was."""
    changed = False
    jobs = [(t, seq) for t, f in enumerate(state.frames) for seq in f if seq]
    for n, (t, seq) in enumerate(jobs):
        left = deadline - time.perf_counter()
        if left <= 0.01:
            break
        nodes = [u for r in seq for u in state.routes[r]]
        sub = sub_problem(state.costs, t, nodes, len(seq))
        local = {u: i + 1 for i, u in enumerate(nodes)}
        initial = [[local[u] for u in state.routes[r]] for r in seq]
        res = solve_heuristic(sub, time_limit_s=left / (len(jobs) - n), seed=0, initial=initial)
        if res.unrouted or len(res.routes) > len(seq):
            continue
        routes = [[nodes[i - 1] for i in r] for r in res.routes]
        old = sum(state.figures[r].length_m for r in seq)
        new = sum(state.costs.length_m(r, t) for r in routes)
        if new >= old - 1e-6:
            continue
        for r, route in zip(list(seq), routes + [[]] * (len(seq) - len(routes)), strict=True):
            state.set_route(r, route)
        changed = True
    return changed
