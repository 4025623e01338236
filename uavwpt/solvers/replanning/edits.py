"""Numba kernels of the re-plan's search: cheapest insertion and a descent (relocate, swap,
2-opt, 2-opt*) over routes that start anywhere (a UAV in flight: its position) and end at their
depot, each with its own battery and storage left, under a cost of energy plus
`disruption_j` per change.

Arrays (N nodes: the pending hover points 0..P-1, then depots and positions):
R[r]: start node, hover points..., end node (size[r] hover points); fj[r]: J per metre;
E[rtype[r], p]: hover energy; dmb[p]: data; bat[r], sto[r]: energy and storage a route may
use; active[r]: a route the search may fill. Changes: prev[p] is the route p was on
(-1: none, so it moves freely); a started route (started[r]) counts as reordered when its
kept hover points (prev == r) are out of their previous order (rank) or its next stop is
not the previous one (first[r], while that is still on it). D[a, b] is the leg from a to b:
when D is not symmetric (directed legs) a reversed stretch of a route is priced as flown
backwards.
"""

from __future__ import annotations

import numpy as np
from numba import njit

EPS = 1e-9


@njit(cache=True, nogil=True)
def route_energy(R, size, r, D, fj, E, rtype):
    ln = 0.0
    hov = 0.0
    for i in range(size[r] + 1):
        ln += D[R[r, i], R[r, i + 1]]
    for i in range(1, size[r] + 1):
        hov += E[rtype[r], R[r, i]]
    return fj[r] * ln + hov


@njit(cache=True, nogil=True)
def route_data(R, size, r, dmb):
    t = 0.0
    for i in range(1, size[r] + 1):
        t += dmb[R[r, i]]
    return t


@njit(cache=True, nogil=True)
def reordered(R, size, r, prev, rank, first, started):
    """Whether started route r is out of its previous order (see the module)."""
    if not started[r]:
        return False
    last = -1
    has_first = False
    for i in range(1, size[r] + 1):
        p = R[r, i]
        if prev[p] == r:
            if rank[p] < last:
                return True
            last = rank[p]
        if p == first[r]:
            has_first = True
    return has_first and R[r, 1] != first[r]


@njit(cache=True, nogil=True)
def _shift_in(R, size, r, j, p):
    """Insert p after position j of route r."""
    for i in range(size[r] + 1, j, -1):
        R[r, i + 1] = R[r, i]
    R[r, j + 1] = p
    size[r] += 1


@njit(cache=True, nogil=True)
def _shift_out(R, size, r, i):
    """Remove the hover point at position i of route r; returns it."""
    p = R[r, i]
    for q in range(i, size[r] + 1):
        R[r, q] = R[r, q + 1]
    size[r] -= 1
    return p


@njit(cache=True, nogil=True)
def _flags(R, size, a, b, prev, rank, first, started):
    n = 1 if reordered(R, size, a, prev, rank, first, started) else 0
    if b != a and reordered(R, size, b, prev, rank, first, started):
        n += 1
    return n


@njit(cache=True, nogil=True)
def best_insertion(
    p,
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
):
    """The cheapest feasible place for p (not on a route): (route, after position, cost
    with disruption); route -1 when none fits."""
    best_r, best_j, best = -1, -1, np.inf
    for r in range(R.shape[0]):
        if not active[r] or load_d[r] + dmb[p] > sto[r] * (1 + EPS):
            continue  # (best_in_route's own test, without the call)
        j, c = best_in_route(
            p,
            r,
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
            best,
        )
        if j >= 0:
            best_r, best_j, best = r, j, c
    return best_r, best_j, best


@njit(cache=True, nogil=True)
def _order_scan(R, size, r, prev, rank, first, p):
    """Route r's kept hover points (prev == r): whether they are out of their previous
    order, whether r's previous next stop (first[r]) is on it, and how many rank below p."""
    last, below, has_first = -1, 0, False
    bad = False
    for i in range(1, size[r] + 1):
        q = R[r, i]
        if prev[q] == r:
            bad = bad or rank[q] < last
            last = rank[q]
            below += 1 if rank[q] < rank[p] else 0
        has_first = has_first or q == first[r]
    return bad, has_first, below


@njit(cache=True, nogil=True)
def best_in_route(
    p,
    r,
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
    best,
):
    """The cheapest feasible place for p on route r below `best` by more than EPS: (after
    position, cost with disruption); position -1 when none. A started route's order flag
    after p goes in is counted from one scan of the route (`_order_scan`), as
    `reordered` would count it."""
    best_j = -1
    if not active[r] or load_d[r] + dmb[p] > sto[r] * (1 + EPS):
        return best_j, best
    moved = dj if prev[p] >= 0 and prev[p] != r else 0.0
    flagged = dj > 0.0 and started[r]
    bad, has_first, below = False, False, 0
    if flagged:
        bad, has_first, below = _order_scan(R, size, r, prev, rank, first, p)
    f0 = 1 if bad or (has_first and R[r, 1] != first[r]) else 0
    has_first = has_first or p == first[r]
    kept = prev[p] == r
    last, seen = -1, 0  # the last kept hover point's rank before the place; how many below p
    for j in range(size[r] + 1):
        if j > 0 and prev[R[r, j]] == r:
            last = rank[R[r, j]]
            seen += 1 if rank[R[r, j]] < rank[p] else 0
        u, v = R[r, j], R[r, j + 1]
        de = fj[r] * (D[u, p] + D[p, v] - D[u, v]) + E[rtype[r], p]
        if load_e[r] + de > bat[r] * (1 + EPS):
            continue
        c = de + moved
        if flagged:
            out_of_order = bad or (kept and (last > rank[p] or seen < below))
            stop = p if j == 0 else R[r, 1]
            f1 = 1 if out_of_order or (has_first and stop != first[r]) else 0
            c += dj * (f1 - f0)
        if c < best - EPS:
            best_j, best = j, c
    return best_j, best
    moved = dj if prev[p] >= 0 and prev[p] != r else 0.0
    for j in range(size[r] + 1):
        u, v = R[r, j], R[r, j + 1]
        de = fj[r] * (D[u, p] + D[p, v] - D[u, v]) + E[rtype[r], p]
        if load_e[r] + de > bat[r] * (1 + EPS):
            continue
        c = de + moved
        if dj > 0.0 and started[r] and (j == 0 or prev[p] == r) and c - dj < best:
            f0 = _flags(R, size, r, r, prev, rank, first, started)
            _shift_in(R, size, r, j, p)
            f1 = _flags(R, size, r, r, prev, rank, first, started)
            _shift_out(R, size, r, j + 1)
            c += dj * (f1 - f0)
        if c < best - EPS:
            best_j, best = j, c
    return best_j, best


@njit(cache=True, nogil=True)
def insert_all(
    pool, R, size, D, fj, E, rtype, dmb, bat, sto, active, prev, rank, first, started, dj
):
    """Cheapest insertion of the pool's hover points, the cheapest first, into active
    routes; returns a mask of those that fit nowhere."""
    n = pool.shape[0]
    left = np.ones(n, dtype=np.bool_)
    load_e = np.array([route_energy(R, size, r, D, fj, E, rtype) for r in range(R.shape[0])])
    load_d = np.array([route_data(R, size, r, dmb) for r in range(R.shape[0])])
    for _ in range(n):
        pick, pr, pj, pc = -1, -1, -1, np.inf
        for k in range(n):
            if not left[k]:
                continue
            r, j, c = best_insertion(
                pool[k],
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
            )
            if r >= 0 and c < pc - EPS:
                pick, pr, pj, pc = k, r, j, c
        if pick < 0:
            break
        _shift_in(R, size, pr, pj, pool[pick])
        left[pick] = False
        load_e[pr] = route_energy(R, size, pr, D, fj, E, rtype)
        load_d[pr] = route_data(R, size, pr, dmb)
    return left


@njit(cache=True, nogil=True)
def _relocate(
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
    where,
):
    """The best relocation of each hover point in turn, made when it pays; returns how
    many were made."""
    made = 0
    for a in range(R.shape[0]):
        for i in range(1, size[a] + 1):
            where[R[a, i]] = a
    for p in range(where.shape[0]):
        a = where[p]
        if a < 0:
            continue
        i = 1
        while R[a, i] != p:
            i += 1
        u, v = R[a, i - 1], R[a, i + 1]
        gain = fj[a] * (D[u, p] + D[p, v] - D[u, v]) + E[rtype[a], p]
        f0 = _flags(R, size, a, a, prev, rank, first, started)
        _shift_out(R, size, a, i)
        load_e[a] -= gain
        load_d[a] -= dmb[p]
        f1 = _flags(R, size, a, a, prev, rank, first, started)
        back = dj if prev[p] >= 0 and prev[p] != a else 0.0
        stay = -gain - back + dj * (f1 - f0)  # the change of taking p off a
        r, j, c = best_insertion(
            p,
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
        )
        if r >= 0 and c + stay < -1e-7 and not (r == a and j == i - 1):
            _shift_in(R, size, r, j, p)
            where[p] = r
            made += 1
        else:
            _shift_in(R, size, a, i - 1, p)
            r = a
        load_e[a] = route_energy(R, size, a, D, fj, E, rtype)
        load_d[a] = route_data(R, size, a, dmb)
        load_e[r] = route_energy(R, size, r, D, fj, E, rtype)
        load_d[r] = route_data(R, size, r, dmb)
    return made


@njit(cache=True, nogil=True)
def _swap(R, size, D, fj, E, rtype, dmb, bat, sto, load_e, load_d, prev, rank, first, started, dj):
    """Swaps of two hover points between routes, each made when it pays (the costs
    written out in the loop: a call per pair costs more than the pair)."""
    made = 0
    for a in range(R.shape[0]):
        for i in range(1, size[a] + 1):
            for b in range(a + 1, R.shape[0]):
                for j in range(1, size[b] + 1):
                    p, q = R[a, i], R[b, j]
                    ua, va, ub, vb = R[a, i - 1], R[a, i + 1], R[b, j - 1], R[b, j + 1]
                    ta, tb = rtype[a], rtype[b]
                    da = fj[a] * (D[ua, q] + D[q, va] - D[ua, p] - D[p, va]) + E[ta, q] - E[ta, p]
                    db = fj[b] * (D[ub, p] + D[p, vb] - D[ub, q] - D[q, vb]) + E[tb, p] - E[tb, q]
                    if (
                        load_e[a] + da > bat[a] * (1 + EPS)
                        or load_e[b] + db > bat[b] * (1 + EPS)
                        or load_d[a] - dmb[p] + dmb[q] > sto[a] * (1 + EPS)
                        or load_d[b] - dmb[q] + dmb[p] > sto[b] * (1 + EPS)
                    ):
                        continue
                    c = (
                        da
                        + db
                        + (dj if prev[q] >= 0 and prev[q] != a else 0.0)
                        + (dj if prev[p] >= 0 and prev[p] != b else 0.0)
                        - (dj if prev[p] >= 0 and prev[p] != a else 0.0)
                        - (dj if prev[q] >= 0 and prev[q] != b else 0.0)
                    )
                    if c - 2 * dj >= -1e-7:
                        continue
                    f0 = _flags(R, size, a, b, prev, rank, first, started)
                    R[a, i], R[b, j] = q, p
                    c += dj * (_flags(R, size, a, b, prev, rank, first, started) - f0)
                    if c < -1e-7:
                        load_e[a] += da
                        load_e[b] += db
                        load_d[a] += dmb[q] - dmb[p]
                        load_d[b] += dmb[p] - dmb[q]
                        made += 1
                    else:
                        R[a, i], R[b, j] = p, q
    return made


@njit(cache=True, nogil=True)
def _reverse(R, r, i, j):
    while i < j:
        R[r, i], R[r, j] = R[r, j], R[r, i]
        i += 1
        j -= 1


@njit(cache=True, nogil=True)
def is_directed(D):
    """Whether some leg's length depends on its direction."""
    for a in range(D.shape[0]):
        for b in range(a):
            if D[a, b] != D[b, a]:
                return True
    return False


@njit(cache=True, nogil=True)
def _two_opt(R, size, D, fj, bat, load_e, prev, rank, first, started, dj, directed):
    """Segment reversals within each route, each made when it pays (`two_opt_route`)."""
    made = 0
    for r in range(R.shape[0]):
        if size[r] > 1:
            made += two_opt_route(
                r, R, size, D, fj, bat, load_e, prev, rank, first, started, dj, directed
            )
    return made


@njit(cache=True, nogil=True)
def two_opt_route(r, R, size, D, fj, bat, load_e, prev, rank, first, started, dj, directed):
    """Segment reversals within route r, each made when it pays (directed: the reversed
    segment's legs flown backwards, their sums running with the segment's end)."""
    made = 0
    for i in range(1, size[r]):
        fwd = 0.0  # the legs inside R[r, i..j], as flown and backwards
        bwd = 0.0
        for j in range(i + 1, size[r] + 1):
            de = fj[r] * (
                D[R[r, i - 1], R[r, j]]
                + D[R[r, i], R[r, j + 1]]
                - D[R[r, i - 1], R[r, i]]
                - D[R[r, j], R[r, j + 1]]
            )
            if directed:
                fwd += D[R[r, j - 1], R[r, j]]
                bwd += D[R[r, j], R[r, j - 1]]
                de += fj[r] * (bwd - fwd)
            if de - dj >= -1e-7 or load_e[r] + de > bat[r] * (1 + EPS):
                continue
            f0 = _flags(R, size, r, r, prev, rank, first, started)
            _reverse(R, r, i, j)
            c = de + dj * (_flags(R, size, r, r, prev, rank, first, started) - f0)
            if c < -1e-7:
                load_e[r] += de
                made += 1
                fwd, bwd = bwd, fwd
            else:
                _reverse(R, r, i, j)
    return made


@njit(cache=True, nogil=True)
def _prefix(R, size, r, D, E, dmb, pl, eh, dp):
    """Route r's length to each position, hover energy (per type) and data up to it."""
    pl[r, 0] = 0.0
    dp[r, 0] = 0.0
    eh[:, r, 0] = 0.0
    for i in range(1, size[r] + 2):
        pl[r, i] = pl[r, i - 1] + D[R[r, i - 1], R[r, i]]
        last = i <= size[r]
        dp[r, i] = dp[r, i - 1] + (dmb[R[r, i]] if last else 0.0)
        for t in range(E.shape[0]):
            eh[t, r, i] = eh[t, r, i - 1] + (E[t, R[r, i]] if last else 0.0)


@njit(cache=True, nogil=True)
def _off_prefix(R, size, r, prev, op):
    """How many of route r's first i hover points are off their previous route, each i."""
    op[r, 0] = 0
    for i in range(1, size[r] + 1):
        p = R[r, i]
        op[r, i] = op[r, i - 1] + (1 if prev[p] >= 0 and prev[p] != r else 0)


@njit(cache=True, nogil=True)
def _cross_tails(R, size, a, i, b, j, buf):
    """Route a keeps its first i hover points then takes b's after its j-th, and b the
    other way round; each keeps its own start and end. Its own inverse."""
    na, nb = size[a] - i, size[b] - j
    for k in range(na):
        buf[k] = R[a, i + 1 + k]
    end_a, end_b = R[a, size[a] + 1], R[b, size[b] + 1]
    for k in range(nb):
        R[a, i + 1 + k] = R[b, j + 1 + k]
    R[a, i + 1 + nb] = end_a
    for k in range(na):
        R[b, j + 1 + k] = buf[k]
    R[b, j + 1 + na] = end_b
    size[a], size[b] = i + nb, j + na


@njit(cache=True, nogil=True)
def _off_route(R, size, r, prev):
    n = 0
    for i in range(1, size[r] + 1):
        if prev[R[r, i]] >= 0 and prev[R[r, i]] != r:
            n += 1
    return n


@njit(cache=True, nogil=True)
def _two_opt_star(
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
    pl,
    eh,
    dp,
    buf,
):
    """Tail exchanges between two routes (2-opt*), each made when it pays."""
    made = 0
    rows = R.shape[0]
    op = np.zeros(pl.shape, dtype=np.int64)  # off their previous route, to each position
    for r in range(rows):
        _prefix(R, size, r, D, E, dmb, pl, eh, dp)
        _off_prefix(R, size, r, prev, op)
    for a in range(rows):
        for b in range(a + 1, rows):
            if not (active[a] and active[b]) or (size[a] == 0 and size[b] == 0):
                continue
            made += _star_pair(
                a,
                b,
                R,
                size,
                D,
                fj,
                E,
                rtype,
                dmb,
                bat,
                sto,
                load_e,
                load_d,
                prev,
                rank,
                first,
                started,
                dj,
                pl,
                eh,
                dp,
                op,
                buf,
            )
    return made


@njit(cache=True, nogil=True)
def _star_pair(
    a,
    b,
    R,
    size,
    D,
    fj,
    E,
    rtype,
    dmb,
    bat,
    sto,
    load_e,
    load_d,
    prev,
    rank,
    first,
    started,
    dj,
    pl,
    eh,
    dp,
    op,
    buf,
):
    """The tail exchanges between routes a and b, each made when it pays. Each is priced
    from the prefix sums (written out here: a call per exchange costs more than it), and
    tried only when its energy saving could outweigh the changes it may undo: the tails'
    hover points off their previous route come home at best, and each route's order
    flag."""
    made = 0
    ta, tb = rtype[a], rtype[b]
    i = 0
    while i <= size[a]:
        j = 0
        while j <= size[b]:
            sa, sb = size[a], size[b]
            if (i == sa and j == sb) or (i == 0 and j == 0):
                j += 1
                continue
            end_a, end_b = R[a, sa + 1], R[b, sb + 1]
            ln = pl[a, i]  # a: its first i, then b's after its j-th
            if j < sb:
                ln += D[R[a, i], R[b, j + 1]] + pl[b, sb] - pl[b, j + 1] + D[R[b, sb], end_a]
            else:
                ln += D[R[a, i], end_a]
            ea = fj[a] * ln + eh[ta, a, i] + eh[ta, b, sb] - eh[ta, b, j]
            ln = pl[b, j]  # b: its first j, then a's after its i-th
            if i < sa:
                ln += D[R[b, j], R[a, i + 1]] + pl[a, sa] - pl[a, i + 1] + D[R[a, sa], end_b]
            else:
                ln += D[R[b, j], end_b]
            eb = fj[b] * ln + eh[tb, b, j] + eh[tb, a, sa] - eh[tb, a, i]
            de = ea + eb - load_e[a] - load_e[b]
            da = dp[a, i] + dp[b, sb] - dp[b, j]
            db = dp[b, j] + dp[a, sa] - dp[a, i]
            bound = dj * (op[a, sa] - op[a, i] + op[b, sb] - op[b, j] + 2)
            if not (
                de - bound >= -1e-7
                or ea > bat[a] * (1 + EPS)
                or eb > bat[b] * (1 + EPS)
                or da > sto[a] * (1 + EPS)
                or db > sto[b] * (1 + EPS)
            ) and _cross_if_pays(a, i, b, j, de, R, size, prev, rank, first, started, dj, buf):
                load_e[a], load_e[b], load_d[a], load_d[b] = ea, eb, da, db
                _prefix(R, size, a, D, E, dmb, pl, eh, dp)
                _prefix(R, size, b, D, E, dmb, pl, eh, dp)
                _off_prefix(R, size, a, prev, op)
                _off_prefix(R, size, b, prev, op)
                made += 1
            j += 1
        i += 1
    return made


@njit(cache=True, nogil=True)
def _cross_if_pays(a, i, b, j, de, R, size, prev, rank, first, started, dj, buf):
    """The tail exchange made when de plus dj per change it makes is below zero; whether
    it was."""
    c0 = (
        _off_route(R, size, a, prev)
        + _off_route(R, size, b, prev)
        + _flags(R, size, a, b, prev, rank, first, started)
    )
    _cross_tails(R, size, a, i, b, j, buf)
    c1 = (
        _off_route(R, size, a, prev)
        + _off_route(R, size, b, prev)
        + _flags(R, size, a, b, prev, rank, first, started)
    )
    if de + dj * (c1 - c0) < -1e-7:
        return True
    _cross_tails(R, size, a, i, b, j, buf)
    return False


@njit(cache=True, nogil=True)
def descend(
    R, size, D, fj, E, rtype, dmb, bat, sto, active, prev, rank, first, started, dj, max_passes
):
    """Relocate, swap, 2-opt and 2-opt* until none pays (or max_passes); returns the
    passes."""
    load_e = np.array([route_energy(R, size, r, D, fj, E, rtype) for r in range(R.shape[0])])
    load_d = np.array([route_data(R, size, r, dmb) for r in range(R.shape[0])])
    where = np.full(E.shape[1], -1, dtype=np.int64)
    width = R.shape[1]
    pl = np.zeros((R.shape[0], width))
    dp = np.zeros((R.shape[0], width))
    eh = np.zeros((E.shape[0], R.shape[0], width))
    buf = np.zeros(width, dtype=np.int64)
    directed = is_directed(D)
    for it in range(max_passes):
        made = _relocate(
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
            where,
        )
        made += _swap(
            R, size, D, fj, E, rtype, dmb, bat, sto, load_e, load_d, prev, rank, first, started, dj
        )
        made += _two_opt(R, size, D, fj, bat, load_e, prev, rank, first, started, dj, directed)
        made += _two_opt_star(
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
            pl,
            eh,
            dp,
            buf,
        )
        if made == 0:
            return it + 1
    return max_passes
