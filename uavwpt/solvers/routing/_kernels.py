"""Numba kernels of the routing search (P2) besides the iterated local search (`_ils`,
whose descent every caller uses, see `search.descend`): the plan's cost and length, and the
ruin-and-recreate step of the starts and the agentic Actor.
Routes are rows of R (start depot, hover points..., end depot), row r of UAV type
rtype[r]; see `_moves` for the arrays (w, cap, scale, exc) and the cost.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ._moves import (
    data_cap,
    hover,
    len_cap,
    type_of,
)


@njit(cache=True, nogil=True)
def total_length(R, size, n_routes, D):
    t = 0.0
    for r in range(n_routes):
        for p in range(size[r] + 1):
            t += D[R[r, p], R[r, p + 1]]
    return t


@njit(cache=True, nogil=True)
def total_cost(R, size, n_routes, rtype, D, scale, exc):
    """The routes' cost (see `_moves`): their length when there is one type."""
    if rtype is None:
        return total_length(R, size, n_routes, D)
    t = 0.0
    for r in range(n_routes):
        ln = 0.0
        for p in range(size[r] + 1):
            ln += D[R[r, p], R[r, p + 1]]
        t += scale[rtype[r]] * ln
        for p in range(1, size[r] + 1):
            t += exc[rtype[r], R[r, p]]
    return t


@njit(cache=True, nogil=True)
def _route_stats(r, R, size, rtype, D, demand, w):
    ln = 0.0
    ld = 0.0
    ws = 0.0
    t = type_of(rtype, r)
    for p in range(size[r] + 1):
        ln += D[R[r, p], R[r, p + 1]]
        ld += demand[R[r, p + 1]]
        ws += hover(w, rtype, t, R[r, p + 1])
    return ln, ld, ws


@njit(cache=True, nogil=True)
def ruin(R, size, n_routes, neigh_full, routed, n_remove, leave_out):
    """Take a seed hover point (drawn from `routed`, those the search may route) and its
    nearest neighbours out of their routes; with leave_out, also list the hover points of
    `routed` that are in no route. Returns (removed, how many)."""
    n = neigh_full.shape[0]
    seed = routed[np.random.randint(0, routed.shape[0])]
    removed = np.empty(n_remove + (routed.shape[0] if leave_out else 0), np.int64)
    is_removed = np.zeros(n, np.bool_)
    removed[0] = seed
    is_removed[seed] = True
    k = 1
    for j in range(neigh_full.shape[1]):
        if k >= n_remove:
            break
        c = neigh_full[seed, j]
        if is_removed[c]:  # restricted neighbour lists repeat entries
            continue
        removed[k] = c
        is_removed[c] = True
        k += 1
    for r in range(n_routes):
        end = R[r, size[r] + 1]
        m = 0
        for p in range(1, size[r] + 1):
            c = R[r, p]
            if not is_removed[c]:
                m += 1
                R[r, m] = c
        R[r, m + 1] = end
        size[r] = m
    if leave_out:  # the hover points left out so far get another try
        in_route = np.zeros(n, np.bool_)
        for r in range(n_routes):
            for p in range(1, size[r] + 1):
                in_route[R[r, p]] = True
        for c in routed:
            if not in_route[c] and not is_removed[c]:
                removed[k] = c
                is_removed[c] = True
                k += 1
    return removed, k


@njit(cache=True, nogil=True)
def recreate(R, size, n_routes, rtype, D, demand, w, cap, scale, exc, removed, k, blink, leave_out):
    """Reinsert removed[:k] in random order, each at its cheapest position that fits, a
    position skipped with chance `blink`. Returns how many found no room: without
    leave_out the first such one ends the call (R is then unusable)."""
    lens = np.zeros(n_routes)
    loads = np.zeros(n_routes)
    ws = np.zeros(n_routes)
    for r in range(n_routes):
        lens[r], loads[r], ws[r] = _route_stats(r, R, size, rtype, D, demand, w)
    np.random.shuffle(removed[:k])
    out = 0
    for i in range(k):
        c = removed[i]
        best = np.inf
        br = -1
        bp = -1
        bl = 0.0
        for r in range(n_routes):
            t = type_of(rtype, r)
            if loads[r] + demand[c] > data_cap(cap, rtype, t):
                continue
            room = len_cap(cap, rtype, t) - lens[r] - ws[r] - hover(w, rtype, t, c)
            for p in range(size[r] + 1):
                a = R[r, p]
                b = R[r, p + 1]
                add = D[a, c] + D[c, b] - D[a, b]
                cost = add if rtype is None else scale[t] * add + exc[t, c]
                if cost < best and add <= room and np.random.random() >= blink:
                    best = cost
                    bl = add
                    br = r
                    bp = p
        if br < 0:
            out += 1
            if not leave_out:
                return out
            continue
        for p in range(size[br] + 1, bp, -1):
            R[br, p + 1] = R[br, p]
        R[br, bp + 1] = c
        size[br] += 1
        lens[br] += bl
        loads[br] += demand[c]
        ws[br] += hover(w, rtype, type_of(rtype, br), c)
    return out


@njit(cache=True, nogil=True)
def ruin_recreate(
    R,
    size,
    n_routes,
    rtype,
    D,
    demand,
    w,
    cap,
    scale,
    exc,
    neigh_full,
    routed,
    n_remove,
    blink,
    leave_out=False,
):
    """The ILS perturbation: `ruin` then `recreate`. Returns the number of hover points
    that found no room (with leave_out they stay out, else R is unusable)."""
    removed, k = ruin(R, size, n_routes, neigh_full, routed, n_remove, leave_out)
    return recreate(
        R, size, n_routes, rtype, D, demand, w, cap, scale, exc, removed, k, blink, leave_out
    )


@njit(cache=True, nogil=True)
def seed_rng(seed):
    np.random.seed(seed)
