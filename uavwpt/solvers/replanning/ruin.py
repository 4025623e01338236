"""Numba kernels of the re-plan's ruin and recreate: hover points taken off the routes
(a cluster, a route, a stretch of one, or a random few), put back by cheapest insertion
(a new route where none fits), the descent after (`edits`), the result kept by simulated
annealing on energy plus `disruption_j` per change. A fixed number of rounds from a fixed
seed: no clock is read, so the same request gives the same re-plan.

The arrays are `edits`'s; rows 0..n_fixed-1 are the routes going on (never closed), the
rows after them new routes, open while `active`. Per UAV type t: tdepot[t] its depot's
node, tfj[t] its J per metre, tbat[t] and tsto[t] a fresh pack's usable energy and its
storage, spare[t] how many more routes of it may open.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .edits import (
    EPS,
    _shift_in,
    best_in_route,
    descend,
    is_directed,
    reordered,
    route_data,
    route_energy,
    two_opt_route,
)

# knobs[]: the annealing's temperature as a share of the best objective at the first and
# the last round, the fewest and most hover points a round takes off, the most a route
# taken off whole may have
T_START, T_END, MIN_RUIN, MAX_RUIN, MAX_ROUTE = range(5)


@njit(cache=True, nogil=True)
def objective(R, size, D, fj, E, rtype, active, prev, rank, first, started, dj):
    """Energy plus dj per change (a hover point off its previous route, a started route
    reordered) over the active routes."""
    total = 0.0
    on = np.full(prev.shape[0], -1, dtype=np.int64)
    for r in range(R.shape[0]):
        if not active[r]:
            continue
        total += route_energy(R, size, r, D, fj, E, rtype)
        for i in range(1, size[r] + 1):
            on[R[r, i]] = r
        if reordered(R, size, r, prev, rank, first, started):
            total += dj
    for p in range(prev.shape[0]):
        if prev[p] >= 0 and on[p] != prev[p]:
            total += dj
    return total


@njit(cache=True, nogil=True)
def _on_routes(R, size, active):
    """The hover points on the active routes."""
    n = 0
    for r in range(R.shape[0]):
        if active[r]:
            n += size[r]
    out = np.empty(n, dtype=np.int64)
    k = 0
    for r in range(R.shape[0]):
        if active[r]:
            for i in range(1, size[r] + 1):
                out[k] = R[r, i]
                k += 1
    return out


@njit(cache=True, nogil=True)
def _pick_route(size, active, smallest, largest):
    """A random active route with at least `smallest` hover points and at most MAX_ROUTE
    (-1: none)."""
    n = 0
    for r in range(size.shape[0]):
        if active[r] and smallest <= size[r] <= largest:
            n += 1
    if n == 0:
        return -1
    k = np.random.randint(n)
    for r in range(size.shape[0]):
        if active[r] and smallest <= size[r] <= largest:
            if k == 0:
                return r
            k -= 1
    return -1


@njit(cache=True, nogil=True)
def choose_ruin(R, size, D, active, knobs):
    """The hover points to take off: around a random one (its nearest by legs both ways),
    a whole short route, a stretch of a route, or a random few; empty when none."""
    on = _on_routes(R, size, active)
    if on.shape[0] == 0:
        return on
    n = min(on.shape[0], np.random.randint(int(knobs[MIN_RUIN]), int(knobs[MAX_RUIN]) + 1))
    kind = np.random.randint(4)
    if kind == 0:
        p0 = on[np.random.randint(on.shape[0])]
        near = np.array([D[p0, q] + D[q, p0] for q in on])
        return on[np.argsort(near)[:n]]
    if kind == 1 or kind == 2:
        r = _pick_route(size, active, 1 if kind == 1 else 2, int(knobs[MAX_ROUTE]))
        if r < 0:
            return on[:0]
        if kind == 1:
            return R[r, 1 : size[r] + 1].copy()
        length = min(size[r], np.random.randint(2, 11))
        i = np.random.randint(size[r] - length + 1)
        return R[r, 1 + i : 1 + i + length].copy()
    return np.random.permutation(on)[:n]


@njit(cache=True, nogil=True)
def take_off(pool, R, size, rtype, active, n_fixed, spare, n_points):
    """The pool's hover points off their routes; a new route left empty closes."""
    out = np.zeros(n_points, dtype=np.bool_)
    for p in pool:
        out[p] = True
    for r in range(R.shape[0]):
        if not active[r]:
            continue
        k = 1
        for i in range(1, size[r] + 1):
            if not out[R[r, i]]:
                R[r, k] = R[r, i]
                k += 1
        R[r, k] = R[r, size[r] + 1]  # the end node
        size[r] = k - 1
        if r >= n_fixed and size[r] == 0:
            active[r] = False
            spare[rtype[r]] += 1


@njit(cache=True, nogil=True)
def open_route(p, R, size, D, E, dmb, fj, rtype, bat, sto, active, n_fixed, types):
    """A new route for p alone, of the type with the cheapest round trip that fits and
    has an airframe left; returns its row, -1 when none."""
    tdepot, tfj, tbat, tsto, spare = types
    best_t, best = -1, np.inf
    for t in range(tdepot.shape[0]):
        d = tdepot[t]
        cost = tfj[t] * (D[d, p] + D[p, d]) + E[t, p]
        fits = cost <= tbat[t] * (1 + EPS) and dmb[p] <= tsto[t] * (1 + EPS)
        if spare[t] > 0 and fits and cost < best:
            best_t, best = t, cost
    if best_t < 0:
        return -1
    for r in range(n_fixed, R.shape[0]):
        if not active[r]:
            d = tdepot[best_t]
            R[r, 0], R[r, 1], R[r, 2] = d, p, d
            size[r] = 1
            fj[r], rtype[r], bat[r], sto[r] = tfj[best_t], best_t, tbat[best_t], tsto[best_t]
            active[r] = True
            spare[best_t] -= 1
            return r
    return -1


@njit(cache=True, nogil=True)
def insert_cached(
    pool, R, size, D, fj, E, rtype, dmb, bat, sto, active, prev, rank, first, started, dj
):
    """Cheapest insertion of the pool's hover points into the active routes, the cheapest
    first (as `edits.insert_all`), each point's cheapest place on each route kept from
    one insertion to the next: only the route that took a point is priced again. Returns
    a mask of those that fit nowhere."""
    n = pool.shape[0]
    rows = np.flatnonzero(active)
    load_e = np.array([route_energy(R, size, r, D, fj, E, rtype) for r in range(R.shape[0])])
    load_d = np.array([route_data(R, size, r, dmb) for r in range(R.shape[0])])
    at = np.full((n, rows.shape[0]), -1, dtype=np.int64)
    cost = np.full((n, rows.shape[0]), np.inf)
    left = np.ones(n, dtype=np.bool_)
    col = -1  # the route the last point went into
    for step in range(n + 1):
        for k in range(n):
            for c in range(rows.shape[0]):
                if left[k] and (step == 0 or c == col):
                    at[k, c], cost[k, c] = best_in_route(
                        pool[k],
                        rows[c],
                        R,
                        size,
                        D,
                        fj,
                        E,
                        rtype,
                        dmb,
                        bat,
                        sto,
                        active,
                        load_e,
                        load_d,
                        prev,
                        rank,
                        first,
                        started,
                        dj,
                        np.inf,
                    )
        pick, col, pc = -1, -1, np.inf
        for k in range(n):
            for c in range(rows.shape[0]):
                if left[k] and cost[k, c] < pc - EPS:
                    pick, col, pc = k, c, cost[k, c]
        if pick < 0:
            break
        r = rows[col]
        _shift_in(R, size, r, at[pick, col], pool[pick])
        left[pick] = False
        load_e[r] = route_energy(R, size, r, D, fj, E, rtype)
        load_d[r] = route_data(R, size, r, dmb)
    return left


@njit(cache=True, nogil=True)
def put_back(
    pool,
    R,
    size,
    D,
    fj,
    E,
    rtype,
    dmb,
    bat,
    sto,
    active,
    prev,
    rank,
    first,
    started,
    dj,
    n_fixed,
    types,
):
    """The pool by cheapest insertion, a new route for the first that fits nowhere, until
    all are placed; False when one fits nowhere and no new route can take it."""
    todo = pool.copy()
    while todo.shape[0] > 0:
        left = insert_cached(
            todo, R, size, D, fj, E, rtype, dmb, bat, sto, active, prev, rank, first, started, dj
        )
        todo = todo[left]
        if todo.shape[0] == 0:
            return True
        row = open_route(todo[0], R, size, D, E, dmb, fj, rtype, bat, sto, active, n_fixed, types)
        if row < 0:
            return False
        todo = todo[1:]
    return True


@njit(cache=True, nogil=True)
def _copy(R, size, fj, rtype, bat, sto, active, spare, to):
    """The routes' changing arrays into `to` (arrays of the same shapes)."""
    to[0][:] = R
    to[1][:] = size
    to[2][:] = fj
    to[3][:] = rtype
    to[4][:] = bat
    to[5][:] = sto
    to[6][:] = active
    to[7][:] = spare


@njit(cache=True, nogil=True)
def _restore(R, size, fj, rtype, bat, sto, active, spare, src):
    R[:] = src[0]
    size[:] = src[1]
    fj[:] = src[2]
    rtype[:] = src[3]
    bat[:] = src[4]
    sto[:] = src[5]
    active[:] = src[6]
    spare[:] = src[7]


@njit(cache=True, nogil=True)
def _state(R, size, fj, rtype, bat, sto, active, spare):
    """A copy of the routes' changing arrays (`_copy`, `_restore`)."""
    return (
        R.copy(),
        size.copy(),
        fj.copy(),
        rtype.copy(),
        bat.copy(),
        sto.copy(),
        active.copy(),
        spare.copy(),
    )


@njit(cache=True, nogil=True)
def _changed(R, size, r, was):
    """Whether route r is not what it was (was: `_state`'s arrays)."""
    same = size[r] == was[1][r]
    i = 1
    while same and i <= size[r]:
        same = R[r, i] == was[0][r, i]
        i += 1
    return not same


@njit(cache=True, nogil=True)
def one_round(
    R,
    size,
    D,
    fj,
    E,
    rtype,
    dmb,
    bat,
    sto,
    active,
    prev,
    rank,
    first,
    started,
    dj,
    n_fixed,
    types,
    knobs,
    directed,
    was,
):
    """Ruin, recreate and 2-opt on the routes that changed (from `was`, the routes before
    the round); their objective, inf when a hover point taken off fits nowhere again (or
    there was none to take)."""
    pool = choose_ruin(R, size, D, active, knobs)
    if pool.shape[0] == 0:
        return np.inf
    take_off(pool, R, size, rtype, active, n_fixed, types[4], prev.shape[0])
    if not put_back(
        pool,
        R,
        size,
        D,
        fj,
        E,
        rtype,
        dmb,
        bat,
        sto,
        active,
        prev,
        rank,
        first,
        started,
        dj,
        n_fixed,
        types,
    ):
        return np.inf
    load_e = np.zeros(R.shape[0])
    for r in range(R.shape[0]):
        if active[r] and size[r] > 1 and _changed(R, size, r, was):
            load_e[r] = route_energy(R, size, r, D, fj, E, rtype)
            two_opt_route(r, R, size, D, fj, bat, load_e, prev, rank, first, started, dj, directed)
    return objective(R, size, D, fj, E, rtype, active, prev, rank, first, started, dj)


@njit(cache=True, nogil=True)
def anneal(
    R,
    size,
    D,
    fj,
    E,
    rtype,
    dmb,
    bat,
    sto,
    active,
    prev,
    rank,
    first,
    started,
    dj,
    n_fixed,
    types,
    rounds,
    seed,
    max_passes,
    knobs,
):
    """`rounds` rounds of ruin, recreate and 2-opt from the routes given, each result kept
    by simulated annealing (one worse by up to T x -ln(u), u uniform, T falling from
    knobs[T_START] to knobs[T_END] of the best objective), then the descent from the
    best; leaves that in the arrays and returns how many rounds improved on the best."""
    np.random.seed(seed)
    spare = types[4]
    directed = is_directed(D)
    cur = _state(R, size, fj, rtype, bat, sto, active, spare)
    best = _state(R, size, fj, rtype, bat, sto, active, spare)
    best_obj = objective(R, size, D, fj, E, rtype, active, prev, rank, first, started, dj)
    cur_obj = best_obj
    improved = 0
    for k in range(rounds):
        _restore(R, size, fj, rtype, bat, sto, active, spare, cur)
        obj = one_round(
            R,
            size,
            D,
            fj,
            E,
            rtype,
            dmb,
            bat,
            sto,
            active,
            prev,
            rank,
            first,
            started,
            dj,
            n_fixed,
            types,
            knobs,
            directed,
            cur,
        )
        temp = knobs[T_START] * (knobs[T_END] / knobs[T_START]) ** (k / rounds) * best_obj
        if obj < cur_obj - temp * np.log(1.0 - np.random.random()):
            _copy(R, size, fj, rtype, bat, sto, active, spare, cur)
            cur_obj = obj
            if obj < best_obj - 1e-6:
                _copy(R, size, fj, rtype, bat, sto, active, spare, best)
                best_obj = obj
                improved += 1
    _restore(R, size, fj, rtype, bat, sto, active, spare, best)
    descend(
        R, size, D, fj, E, rtype, dmb, bat, sto, active, prev, rank, first, started, dj, max_passes
    )
    return improved
