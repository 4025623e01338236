"""Route constructions that respect storage and battery: savings and nearest neighbour."""

from __future__ import annotations

import numpy as np
from numba import njit

from .problem import RoutingProblem


def savings(problem: RoutingProblem, nodes: list[int]) -> list[list[int]]:
    """Clarke-Wright parallel savings over the given hover points: pairs by saving
    d(0, a) + d(0, b) - d(a, b), largest first (ties in pair order), each joining the two
    routes that end in a and b when the joined route fits storage and battery. With
    directed legs, ordered pairs a -> b by saving d(a, 0) + d(0, b) - d(a, b), each joining
    the route that ends in a to the route that starts at b (no route is reversed)."""
    idx = np.asarray(nodes, dtype=np.int64)
    if idx.size < 2:
        return [[int(i)] for i in idx]
    heads, nxt = _savings(
        idx,
        problem.dist,
        problem.demand,
        problem.hover_m,
        float(problem.cap_data),
        float(problem.cap_len),
        problem.directed,
    )
    routes = []
    for head in heads:
        route, node = [], int(head)
        while node >= 0:
            route.append(node)
            node = int(nxt[node])
        routes.append(route)
    return routes


@njit(cache=True, nogil=True)
def _saving_pairs(idx, D, directed):
    """Every pair (a, b) of idx, in idx order, and its saving s (depot at node 0); directed:
    both (a, b) and (b, a), the saving of flying a -> b."""
    k = idx.size
    pairs = k * (k - 1) // 2 * (2 if directed else 1)
    a = np.empty(pairs, np.int64)
    b = np.empty(pairs, np.int64)
    s = np.empty(pairs)
    t = 0
    for x in range(k):
        for y in range(x + 1, k):
            a[t] = idx[x]
            b[t] = idx[y]
            if not directed:
                s[t] = D[0, idx[x]] + D[0, idx[y]] - D[idx[x], idx[y]]
                t += 1
                continue
            s[t] = D[idx[x], 0] + D[0, idx[y]] - D[idx[x], idx[y]]
            a[t + 1] = idx[y]
            b[t + 1] = idx[x]
            s[t + 1] = D[idx[y], 0] + D[0, idx[x]] - D[idx[y], idx[x]]
            t += 2
    return a, b, s


@njit(cache=True, nogil=True)
def _heads(idx, owner, head):
    """The first node of every route left, in idx order."""
    count = 0
    for i in idx:
        if owner[i] == i and head[i] >= 0:
            count += 1
    heads = np.empty(count, np.int64)
    count = 0
    for i in idx:
        if owner[i] == i and head[i] >= 0:
            heads[count] = head[i]
            count += 1
    return heads


@njit(cache=True, nogil=True)
def _savings(idx, D, demand, hover_m, cap_data, cap_len, directed):
    """The savings merges on linked lists: the first node of every route (in the order of
    idx), and each node's next (-1 at a route's end). directed: pair (i, j) joins only the
    route ending in i to the route starting at j."""
    n = D.shape[0]
    nxt = np.full(n, -1, np.int64)
    prv = np.full(n, -1, np.int64)
    owner = np.full(n, -1, np.int64)  # a route is named by its first node in idx order
    head = np.full(n, -1, np.int64)
    tail = np.full(n, -1, np.int64)
    load = np.zeros(n)
    cost = np.zeros(n)  # length + hover_m
    for i in idx:
        owner[i] = head[i] = tail[i] = i
        load[i] = demand[i]
        cost[i] = (D[0, i] + D[i, 0] if directed else 2 * D[0, i]) + hover_m[i]
    a, b, s = _saving_pairs(idx, D, directed)
    for t in np.argsort(-s, kind="mergesort"):
        if s[t] <= 0:
            break
        i = a[t]
        j = b[t]
        ri = owner[i]
        rj = owner[j]
        if ri == rj or (head[ri] != i and tail[ri] != i) or (head[rj] != j and tail[rj] != j):
            continue
        if directed and (tail[ri] != i or head[rj] != j):
            continue
        if load[ri] + load[rj] > cap_data:
            continue
        new_cost = cost[ri] + cost[rj] - s[t]
        if new_cost > cap_len:
            continue
        if tail[ri] != i:
            _reverse(ri, head, tail, nxt, prv)
        if head[rj] != j:
            _reverse(rj, head, tail, nxt, prv)
        nxt[tail[ri]] = head[rj]
        prv[head[rj]] = tail[ri]
        node = head[rj]
        while node >= 0:
            owner[node] = ri
            node = nxt[node]
        tail[ri] = tail[rj]
        load[ri] += load[rj]
        cost[ri] = new_cost
        head[rj] = -1
    return _heads(idx, owner, head), nxt


@njit(cache=True, nogil=True)
def _reverse(r, head, tail, nxt, prv):
    node = head[r]
    while node >= 0:
        after = nxt[node]
        nxt[node] = prv[node]
        prv[node] = after
        node = after
    head[r], tail[r] = tail[r], head[r]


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


def cheapest_insertion(
    problem: RoutingProblem, routes: list[list[int]], nodes: list[int]
) -> list[int]:
    """Insert nodes one by one at their cheapest feasible place; return those left out."""
    d = problem.dist
    left_out = []
    for c in nodes:
        best, where = np.inf, None
        for r, route in enumerate(routes):
            idx = np.asarray(route, dtype=np.int64)
            if problem.demand[idx].sum() + problem.demand[c] > problem.cap_data:
                continue
            room = (
                problem.cap_len
                - problem.route_length(route)
                - problem.hover_m[idx].sum()
                - problem.hover_m[c]
            )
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
