"""Route constructions that respect storage and battery: savings and nearest neighbour."""

from __future__ import annotations

import numpy as np

from .problem import RoutingProblem


def savings(problem: RoutingProblem, nodes: list[int]) -> list[list[int]]:
    """Clarke-Wright parallel savings over the given hover points."""
    d = problem.dist
    routes: dict[int, list[int]] = {i: [i] for i in nodes}
    owner = {i: i for i in nodes}
    load = {i: float(problem.demand[i]) for i in nodes}
    cost = {i: float(2 * d[0, i] + problem.hover_m[i]) for i in nodes}  # length + hover_m
    idx = np.asarray(nodes, dtype=np.int64)
    if idx.size < 2:
        return [list(r) for r in routes.values()]
    ii, jj = np.triu_indices(idx.size, k=1)
    a, b = idx[ii], idx[jj]
    s = d[0, a] + d[0, b] - d[a, b]
    order = np.argsort(-s, kind="stable")
    for t in order:
        if s[t] <= 0:
            break
        i, j = int(a[t]), int(b[t])
        ri, rj = owner[i], owner[j]
        if ri == rj:
            continue
        A, B = routes[ri], routes[rj]
        if (A[0] != i and A[-1] != i) or (B[0] != j and B[-1] != j):
            continue
        if load[ri] + load[rj] > problem.cap_data:
            continue
        new_cost = cost[ri] + cost[rj] - s[t]
        if new_cost > problem.cap_len:
            continue
        if A[-1] != i:
            A.reverse()
        if B[0] != j:
            B.reverse()
        A.extend(B)
        for node in B:
            owner[node] = ri
        load[ri] += load.pop(rj)
        cost[ri] = new_cost
        cost.pop(rj)
        routes.pop(rj)
    return [list(r) for r in routes.values()]


def nearest_neighbour(problem: RoutingProblem, nodes: list[int]) -> list[list[int]]:
    """From the depot, fly to the nearest hover point the UAV can still serve and return
    from; when none is left, go home and start the next UAV."""
    d = problem.dist
    left = set(nodes)
    routes: list[list[int]] = []
    while left:
        route: list[int] = []
        here, length, load, hover = 0, 0.0, 0.0, 0.0
        while True:
            cand = sorted(left, key=lambda j: (d[here, j], j))
            nxt = None
            for j in cand:
                if load + problem.demand[j] > problem.cap_data:
                    continue
                if length + d[here, j] + d[j, 0] + hover + problem.hover_m[j] > problem.cap_len:
                    continue
                nxt = j
                break
            if nxt is None:
                break
            route.append(nxt)
            left.discard(nxt)
            length += d[here, nxt]
            load += problem.demand[nxt]
            hover += problem.hover_m[nxt]
            here = nxt
        if not route:  # nothing fits a fresh UAV: caller filters these out first
            raise ValueError(f"hover points {sorted(left)[:5]} do not fit one UAV")
        routes.append(route)
    return routes


def cheapest_insertion(problem: RoutingProblem, routes: list[list[int]],
                       nodes: list[int]) -> list[int]:
    """Insert nodes one by one at their cheapest feasible place; return those left out."""
    d = problem.dist
    left_out = []
    for c in nodes:
        best, where = np.inf, None
        for r, route in enumerate(routes):
            idx = np.asarray(route, dtype=np.int64)
            if problem.demand[idx].sum() + problem.demand[c] > problem.cap_data:
                continue
            room = (problem.cap_len - problem.route_length(route) - problem.hover_m[idx].sum()
                    - problem.hover_m[c])
            seq = [0, *route, 0]
            for p in range(len(seq) - 1):
                add = d[seq[p], c] + d[c, seq[p + 1]] - d[seq[p], seq[p + 1]]
                if add < best and add <= room:
                    best, where = add, (r, p)
        if where is None:
            left_out.append(c)
        else:
            routes[where[0]].insert(where[1], c)
    return left_out
