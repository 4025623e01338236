"""Numba kernels of the held-makespan search (`held`): ruin and recreate over the
sorties with every airframe's day under a cap.

Sortie r is row r of R (its hover points, no depot), `size[r]` long, of type rtype[r],
flown by airframe rframe[r] (-1: an unused row). Per type t: depot[t], cap_data[t],
cap_len[t] (battery in metres of flight), speed[t], jpm[t] (flight J per metre),
max_routes[t] (-1: no cap); per node and type hm[t, u] (hover energy in metres of
flight) and hs[t, u] (hover seconds); per airframe a_type[a], turn[a] and alone[a] (of a
type with unlimited airframes: it flies one sortie at most). An airframe's day
is its sorties' durations (length / speed + hover seconds) plus a turnaround between
each two. The cost: energy, plus pen[0] J per second a day goes over the cap, pen[1] per
MB over storage and pen[2] per metre over battery, summed over sorties and airframes.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _route_stats(R, size, rtype, r, D, demand, hm, hs, depot, st):
    """st[r] = (length, hover seconds, hover metres, data) of sortie r."""
    t = rtype[r]
    prev = depot[t]
    ln = 0.0
    h_s = 0.0
    h_m = 0.0
    data = 0.0
    for p in range(size[r]):
        u = R[r, p]
        ln += D[prev, u]
        h_s += hs[t, u]
        h_m += hm[t, u]
        data += demand[u]
        prev = u
    if size[r] > 0:
        ln += D[prev, depot[t]]
    st[r, 0] = ln
    st[r, 1] = h_s
    st[r, 2] = h_m
    st[r, 3] = data


@njit(cache=True, nogil=True)
def _days(size, rtype, rframe, st, speed, turn, day, n_on):
    """Each airframe's day and how many sorties it flies: `crew.day_s` of its rows in
    their order (the same sums in the same order, each row's duration its length over
    the speed plus its hover seconds)."""
    day[:] = 0.0
    n_on[:] = 0
    for r in range(size.shape[0]):
        a = rframe[r]
        if a < 0 or size[r] == 0:
            continue
        if n_on[a] > 0:
            day[a] += turn[a]
        day[a] += st[r, 0] / speed[rtype[r]] + st[r, 1]
        n_on[a] += 1


@njit(cache=True, nogil=True)
def _cost(size, rtype, st, day, cap_data, cap_len, jpm, cap_s, pen):
    """(the energy, the penalties at pen, whether nothing goes over)."""
    energy = 0.0
    over = 0.0
    clear = True
    for r in range(size.shape[0]):
        if size[r] == 0:
            continue
        t = rtype[r]
        energy += (st[r, 0] + st[r, 2]) * jpm[t]
        mb = st[r, 3] - cap_data[t]
        m = st[r, 0] + st[r, 2] - cap_len[t]
        if mb > 1e-9 * cap_data[t]:  # rounding; the caller checks routing's own test
            over += pen[1] * mb
            clear = False
        if m > 1e-9 * cap_len[t]:
            over += pen[2] * m
            clear = False
    for a in range(day.shape[0]):
        if day[a] > cap_s + 1e-6:
            over += pen[0] * (day[a] - cap_s)
            clear = False
    return energy, over, clear


@njit(cache=True, nogil=True)
def _legs_directed(R, r, n, dp, D):
    """Whether a leg between two of sortie r's nodes (its depot dp included) depends on
    its direction: the only legs a reversal of its segments flies."""
    for p in range(-1, n):
        a = dp if p < 0 else R[r, p]
        for q in range(p + 1, n):
            if D[a, R[r, q]] != D[R[r, q], a]:
                return True
    return False


@njit(cache=True, nogil=True)
def _two_opt(R, size, rtype, r, D, depot, directed=None):
    """Segments of sortie r reversed while one shortens it (first improvement); with
    directed legs a reversed segment is priced as flown backwards (its legs' sums run with
    the segment's end). directed: whether some leg depends on its direction (None: told
    from the sortie's own legs, a look at each pair of them)."""
    n = size[r]
    if n < 3:
        return
    dp = depot[rtype[r]]
    turns = _legs_directed(R, r, n, dp, D) if directed is None else directed
    better = True
    while better:
        better = False
        for i in range(n - 1):
            a = dp if i == 0 else R[r, i - 1]
            b = R[r, i]
            fwd = 0.0  # the legs inside R[r, i..j], as flown and backwards
            bwd = 0.0
            for j in range(i + 1, n):
                c = R[r, j]
                e = dp if j == n - 1 else R[r, j + 1]
                gain = D[a, b] + D[c, e] - D[a, c] - D[b, e]
                if turns:
                    fwd += D[R[r, j - 1], c]
                    bwd += D[c, R[r, j - 1]]
                    gain -= bwd - fwd
                if gain > 1e-9:
                    lo, hi = i, j
                    while lo < hi:
                        R[r, lo], R[r, hi] = R[r, hi], R[r, lo]
                        lo += 1
                        hi -= 1
                    better = True
                    b = R[r, i]
                    fwd, bwd = bwd, fwd


@njit(cache=True, nogil=True)
def _ruin(R, size, neigh, where, k, removed):
    """The k routed hover points nearest a random routed one taken out; their count."""
    routed = np.empty(where.shape[0], dtype=np.int64)
    m = 0
    for u in range(where.shape[0]):
        if where[u] >= 0:
            routed[m] = u
            m += 1
    if m == 0:
        return 0
    seed = routed[np.random.randint(m)]
    n = 0
    for q in range(neigh.shape[1]):
        u = neigh[seed, q]
        if where[u] >= 0:
            removed[n] = u
            n += 1
            if n == k:
                break
    for i in range(n):
        r = where[removed[i]]
        w = 0
        for p in range(size[r]):
            if R[r, p] != removed[i]:
                R[r, w] = R[r, p]
                w += 1
        size[r] = w
        where[removed[i]] = -1
    _shuffle(removed, n)
    return n


@njit(cache=True, nogil=True)
def _shuffle(removed, n):
    """The first n of removed in a random order: their order of re-insertion."""
    for i in range(n - 1, 0, -1):
        j = np.random.randint(i + 1)
        removed[i], removed[j] = removed[j], removed[i]


@njit(cache=True, nogil=True)
def _random_sortie(size):
    """A random row with hover points; -1 when there is none."""
    m = 0
    for r in range(size.shape[0]):
        m += size[r] > 0
    if m == 0:
        return -1
    k = np.random.randint(m)
    for r in range(size.shape[0]):
        if size[r] > 0:
            if k == 0:
                return r
            k -= 1
    return -1


@njit(cache=True, nogil=True)
def _reassign(size, rtype, rframe, a_type, alone):
    """A random sortie moved to another random airframe of its type (not to one of an
    unlimited type's, each of which flies one sortie at most)."""
    r = _random_sortie(size)
    if r < 0:
        return
    a = np.random.randint(a_type.shape[0])
    if a_type[a] != rtype[r] or alone[a] or a == rframe[r]:
        return
    rframe[r] = a


@njit(cache=True, nogil=True)
def _ruin_sortie(R, size, where, removed):
    """Every hover point of a random sortie taken out; their count."""
    r = _random_sortie(size)
    if r < 0:
        return 0
    n = size[r]
    for i in range(n):
        removed[i] = R[r, i]
        where[R[r, i]] = -1
    size[r] = 0
    _shuffle(removed, n)
    return n


@njit(cache=True, nogil=True)
def _over(x, cap):
    return x - cap if x > cap else 0.0


@njit(cache=True, nogil=True)
def _price(
    t, u, metres, r_st, a_day, turn_s, D, demand, hm, hs, cap_data, cap_len, speed, jpm, cap_s, pen
):
    """u's cost where it adds `metres` of flight to a sortie with figures r_st (length,
    hover s, hover m, data) flown on an airframe whose day is a_day (turn_s more when it
    opens a sortie there)."""
    added_s = metres / speed[t] + hs[t, u] + turn_s
    used = r_st[0] + r_st[2]
    c = (metres + hm[t, u]) * jpm[t]
    c += pen[0] * (_over(a_day + added_s, cap_s) - _over(a_day, cap_s))
    c += pen[1] * (_over(r_st[3] + demand[u], cap_data[t]) - _over(r_st[3], cap_data[t]))
    c += pen[2] * (_over(used + metres + hm[t, u], cap_len[t]) - _over(used, cap_len[t]))
    return c


@njit(cache=True, nogil=True)
def _insert(
    R,
    size,
    rtype,
    rframe,
    where,
    st,
    day,
    n_on,
    u,
    D,
    demand,
    hm,
    hs,
    depot,
    cap_data,
    cap_len,
    speed,
    jpm,
    max_routes,
    a_type,
    turn,
    alone,
    cap_s,
    pen,
):
    """u at its cheapest place: within a sortie or alone in a new one at the end of an
    airframe's day (a free row, the type's cap kept); the row, or -1 when there is no
    place (no free row, or every airframe closed to a new sortie)."""
    best_c = np.inf
    best_r = -1
    best_p = 0
    best_a = -1
    fresh = np.zeros(4)
    n_type = np.zeros(depot.shape[0], dtype=np.int64)
    free = -1
    for r in range(size.shape[0]):
        if size[r] == 0:
            if free < 0:
                free = r
            continue
        n_type[rtype[r]] += 1
        t = rtype[r]
        dp = depot[t]
        for p in range(size[r] + 1):
            a = dp if p == 0 else R[r, p - 1]
            b = dp if p == size[r] else R[r, p]
            metres = D[a, u] + D[u, b] - D[a, b]
            c = _price(
                t,
                u,
                metres,
                st[r],
                day[rframe[r]],
                0.0,
                D,
                demand,
                hm,
                hs,
                cap_data,
                cap_len,
                speed,
                jpm,
                cap_s,
                pen,
            )
            if c < best_c:
                best_c, best_r, best_p, best_a = c, r, p, -1
    if free >= 0:
        for a in range(a_type.shape[0]):
            t = a_type[a]
            if (max_routes[t] >= 0 and n_type[t] >= max_routes[t]) or (alone[a] and n_on[a] > 0):
                continue
            metres = 2.0 * D[depot[t], u]
            c = _price(
                t,
                u,
                metres,
                fresh,
                day[a],
                turn[a] if n_on[a] > 0 else 0.0,
                D,
                demand,
                hm,
                hs,
                cap_data,
                cap_len,
                speed,
                jpm,
                cap_s,
                pen,
            )
            if c < best_c:
                best_c, best_r, best_p, best_a = c, free, 0, a
    if best_r < 0:
        return -1
    r = best_r
    if best_a >= 0:
        rtype[r] = a_type[best_a]
        rframe[r] = best_a
    for p in range(size[r], best_p, -1):
        R[r, p] = R[r, p - 1]
    R[r, best_p] = u
    size[r] += 1
    where[u] = r
    _route_stats(R, size, rtype, r, D, demand, hm, hs, depot, st)
    _days(size, rtype, rframe, st, speed, turn, day, n_on)
    return r


@njit(cache=True, nogil=True)
def _candidate(
    R,
    size,
    rtype,
    rframe,
    st,
    day,
    n_on,
    where,
    removed,
    touched,
    D,
    demand,
    hm,
    hs,
    depot,
    cap_data,
    cap_len,
    speed,
    jpm,
    max_routes,
    a_type,
    turn,
    alone,
    cap_s,
    pen,
    neigh,
    ruin_lo,
    ruin_hi,
    p_frame,
    p_sortie,
    directed,
):
    """One ruin and recreate of the plan in (R, size, rtype, rframe), in place (with
    probability p_frame a random sortie first moved to another airframe; with p_sortie the
    ruin a whole sortie), its touched sorties 2-opted and st, day up to date; whether
    every point found a place."""
    n_rows = R.shape[0]
    where[:] = -1
    for r in range(n_rows):
        for p in range(size[r]):
            where[R[r, p]] = r
    k = ruin_lo + np.random.randint(ruin_hi - ruin_lo + 1)
    touched[:] = False
    if np.random.random() < p_frame:
        _reassign(size, rtype, rframe, a_type, alone)
    if np.random.random() < p_sortie:
        n = _ruin_sortie(R, size, where, removed)
    else:
        n = _ruin(R, size, neigh, where, k, removed)
    for r in range(n_rows):
        _route_stats(R, size, rtype, r, D, demand, hm, hs, depot, st)
    _days(size, rtype, rframe, st, speed, turn, day, n_on)
    for i in range(n):
        r = _insert(
            R,
            size,
            rtype,
            rframe,
            where,
            st,
            day,
            n_on,
            removed[i],
            D,
            demand,
            hm,
            hs,
            depot,
            cap_data,
            cap_len,
            speed,
            jpm,
            max_routes,
            a_type,
            turn,
            alone,
            cap_s,
            pen,
        )
        if r < 0:
            return False
        touched[r] = True
    for r in range(n_rows):
        if size[r] == 0:
            rframe[r] = -1
        elif touched[r]:
            _two_opt(R, size, rtype, r, D, depot, directed)
            _route_stats(R, size, rtype, r, D, demand, hm, hs, depot, st)
    _days(size, rtype, rframe, st, speed, turn, day, n_on)
    return True


@njit(cache=True, nogil=True)
def lns(
    R0,
    size0,
    rtype0,
    rframe0,
    D,
    demand,
    hm,
    hs,
    depot,
    cap_data,
    cap_len,
    speed,
    jpm,
    max_routes,
    a_type,
    turn,
    alone,
    cap_s,
    pen,
    neigh,
    iterations,
    seed,
    until_clear,
    ruin_lo,
    ruin_hi,
    threshold,
    p_frame,
    p_sortie,
    directed,
):
    """Ruin and recreate from (R0, size0, rtype0, rframe0) for `iterations`, a plan
    accepted within threshold * (1 - i / iterations) of the current one's cost.
    Returns the plan of least energy whose days all keep under cap_s and nothing goes
    over (or, when none does, the least cost) and whether it is that clear one (with
    until_clear, it stops at the first clear plan). directed: whether some leg of D
    depends on its direction (the cost model says)."""
    np.random.seed(seed)
    n_rows = R0.shape[0]
    st = np.zeros((n_rows, 4))
    day = np.zeros(a_type.shape[0])
    n_on = np.zeros(a_type.shape[0], dtype=np.int64)
    for r in range(n_rows):
        _route_stats(R0, size0, rtype0, r, D, demand, hm, hs, depot, st)
    _days(size0, rtype0, rframe0, st, speed, turn, day, n_on)
    energy, over, found = _cost(size0, rtype0, st, day, cap_data, cap_len, jpm, cap_s, pen)
    cur = (R0.copy(), size0.copy(), rtype0.copy(), rframe0.copy())
    cur_cost = energy + over
    best = (R0.copy(), size0.copy(), rtype0.copy(), rframe0.copy())
    best_cost = cur_cost
    clear_energy = energy if found else np.inf
    removed = np.empty(D.shape[0], dtype=np.int64)
    where = np.full(D.shape[0], -1, dtype=np.int64)
    touched = np.zeros(n_rows, dtype=np.bool_)
    for it in range(iterations):
        if until_clear and found:
            break
        R, size, rtype, rframe = cur[0].copy(), cur[1].copy(), cur[2].copy(), cur[3].copy()
        if not _candidate(
            R,
            size,
            rtype,
            rframe,
            st,
            day,
            n_on,
            where,
            removed,
            touched,
            D,
            demand,
            hm,
            hs,
            depot,
            cap_data,
            cap_len,
            speed,
            jpm,
            max_routes,
            a_type,
            turn,
            alone,
            cap_s,
            pen,
            neigh,
            ruin_lo,
            ruin_hi,
            p_frame,
            p_sortie,
            directed,
        ):
            continue
        e, o, cl = _cost(size, rtype, st, day, cap_data, cap_len, jpm, cap_s, pen)
        if cl and e < clear_energy - 1e-9:
            clear_energy = e
            found = True
            best = (R.copy(), size.copy(), rtype.copy(), rframe.copy())
        if not found and e + o < best_cost - 1e-9:
            best_cost = e + o
            best = (R.copy(), size.copy(), rtype.copy(), rframe.copy())
        if e + o < cur_cost + threshold * (1.0 - it / iterations) * abs(cur_cost):
            cur = (R, size, rtype, rframe)
            cur_cost = e + o
    return best[0], best[1], best[2], best[3], found
