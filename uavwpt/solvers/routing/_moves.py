"""The moves of the routing local search (P2), one numba function each.

A solution is a set of routes R[r, 0..size[r]+1] = depot, hover points..., depot (node 0
is the depot). Each route must satisfy load <= cap_data and length + hover <= cap_len,
where a hover point's energy is expressed in metres of flight (so the battery is one
length budget). A move looks at one pair (u, v) of neighbours, applies the first improving
move that fits to R and size, and returns its length change (0.0 when none); the caller
then brings the route state up to date with `rebuild`.

Every function here but `new_state` is compiled without NRT (`_nrt=False`: no reference
counting), and the moves are inlined into the descent (`inline="always"`). A move called
with NRT cost ~50 ns per pair in reference counts of its array arguments, more than the
move itself: the descent ran 1.8x slower than as one function.
"""

from __future__ import annotations

import numpy as np
from numba import njit

EPS = 1e-7

# The route state the moves read, kept current by `rebuild` (n nodes, m route rows, k the
# row width of R), three arrays so that a move's call stays cheap:
#   place (2, n): [ROUTE] the route row, [POS] the position of each node
#   totals (3, m): per route [LOAD] data on board, [HOVER] hover energy in metres of
#     flight, [LENGTH] flight metres
#   prefix (3, m, k): the same as sums up to each position of the route
ROUTE, POS = 0, 1
LOAD, HOVER, LENGTH = 0, 1, 2


@njit(cache=True, nogil=True)
def new_state(R, n_nodes):
    """Zeroed (place, totals, prefix, buf) for routes R over n_nodes nodes; buf is scratch
    for rewriting one route."""
    m, k = R.shape
    return (np.zeros((2, n_nodes), np.int64), np.zeros((3, m)), np.zeros((3, m, k)),
            np.empty(k, np.int64))


@njit(cache=True, nogil=True, _nrt=False)
def rebuild(r, R, size, place, totals, prefix, D, demand, w):
    """Recompute route r's figures after R[r] changed."""
    m = size[r]
    prefix[LENGTH, r, 0] = 0.0
    prefix[LOAD, r, 0] = 0.0
    prefix[HOVER, r, 0] = 0.0
    for p in range(1, m + 2):
        a = R[r, p - 1]
        b = R[r, p]
        prefix[LENGTH, r, p] = prefix[LENGTH, r, p - 1] + D[a, b]
        prefix[LOAD, r, p] = prefix[LOAD, r, p - 1] + demand[b]
        prefix[HOVER, r, p] = prefix[HOVER, r, p - 1] + w[b]
        if p <= m:
            place[ROUTE, b] = r
            place[POS, b] = p
    totals[LENGTH, r] = prefix[LENGTH, r, m + 1]
    totals[LOAD, r] = prefix[LOAD, r, m + 1]
    totals[HOVER, r] = prefix[HOVER, r, m + 1]


@njit(cache=True, nogil=True, _nrt=False)
def set_route(r, seq, start, m, R, size):
    """Route r becomes depot, seq[start:start+m], depot."""
    R[r, 0] = 0
    for i in range(m):
        R[r, i + 1] = seq[start + i]
    R[r, m + 1] = 0
    size[r] = m


@njit(cache=True, nogil=True, _nrt=False)
def put_segment(buf, m, L, s0, s1, s2):
    """buf[m:m+L] = (s0, s1, s2)[:L]; returns m + L."""
    buf[m] = s0
    if L > 1:
        buf[m + 1] = s1
    if L > 2:
        buf[m + 2] = s2
    return m + L


@njit(cache=True, nogil=True, _nrt=False)
def move_segment(ru, pu, L, rev, rv, pa, R, size, buf):
    """Move R[ru, pu:pu+L] (L <= 3) to sit after position pa of route rv (positions before
    removal), reversed if rev."""
    s0 = R[ru, pu]
    s1 = R[ru, pu + 1] if L > 1 else 0
    s2 = R[ru, pu + 2] if L > 2 else 0
    if rev and L == 2:
        s0, s1 = s1, s0
    elif rev and L == 3:
        s0, s2 = s2, s0
    m = 0
    if ru == rv and pa == 0:  # right after the depot
        m = put_segment(buf, 0, L, s0, s1, s2)
    for p in range(1, size[ru] + 1):
        if pu <= p < pu + L:
            continue
        buf[m] = R[ru, p]
        m += 1
        if ru == rv and p == pa:
            m = put_segment(buf, m, L, s0, s1, s2)
    set_route(ru, buf, 0, m, R, size)
    if ru == rv:
        return
    m = put_segment(buf, 0, L, s0, s1, s2) if pa == 0 else 0
    for p in range(1, size[rv] + 1):
        buf[m] = R[rv, p]
        m += 1
        if p == pa:
            m = put_segment(buf, m, L, s0, s1, s2)
    set_route(rv, buf, 0, m, R, size)


@njit(cache=True, nogil=True, _nrt=False)
def reverse(r, i, j, R):
    while i < j:
        t = R[r, i]
        R[r, i] = R[r, j]
        R[r, j] = t
        i += 1
        j -= 1


@njit(cache=True, nogil=True, _nrt=False)
def put_run(buf, m, R, r, first, stop, step):
    """buf[m:] = R[r, first:stop:step]; returns the new end of buf."""
    for p in range(first, stop, step):
        buf[m] = R[r, p]
        m += 1
    return m


@njit(cache=True, nogil=True, _nrt=False)
def swap_tails(r1, p1, r2, p2, flip, R, size, buf):
    """Cut routes r1 = A|B after p1 and r2 = C|E after p2; flip=False: A+E and C+B;
    flip=True: A+rev(C) and rev(B)+E."""
    if not flip:
        k = put_run(buf, put_run(buf, 0, R, r1, 1, p1 + 1, 1), R, r2, p2 + 1, size[r2] + 1, 1)
        m = put_run(buf, put_run(buf, k, R, r2, 1, p2 + 1, 1), R, r1, p1 + 1, size[r1] + 1, 1)
    else:
        k = put_run(buf, put_run(buf, 0, R, r1, 1, p1 + 1, 1), R, r2, p2, 0, -1)
        m = put_run(buf, put_run(buf, k, R, r1, size[r1], p1, -1), R, r2, p2 + 1,
                    size[r2] + 1, 1)
    set_route(r1, buf, 0, k, R, size)
    set_route(r2, buf, k, m - k, R, size)


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def relocate(u, v, R, size, place, totals, prefix, buf, D, cap_data, cap_len):
    """Or-opt: the segment of 1..3 starting at u goes after or before v, either way round."""
    ru = place[ROUTE, u]
    pu = place[POS, u]
    rv = place[ROUTE, v]
    pv = place[POS, v]
    for L in range(1, 4):
        if pu + L - 1 > size[ru]:
            break
        if ru == rv and pu <= pv < pu + L:
            break
        s0 = R[ru, pu]
        se = R[ru, pu + L - 1]
        a0 = R[ru, pu - 1]
        b0 = R[ru, pu + L]
        gain = D[a0, s0] + D[se, b0] - D[a0, b0]
        seg_load = prefix[LOAD, ru, pu + L - 1] - prefix[LOAD, ru, pu - 1]
        seg_w = prefix[HOVER, ru, pu + L - 1] - prefix[HOVER, ru, pu - 1]
        seg_len = prefix[LENGTH, ru, pu + L - 1] - prefix[LENGTH, ru, pu]  # inside it
        for side in range(2):
            pa = pv if side == 0 else pv - 1
            if ru == rv and (pa == pu - 1 or pa == pu + L - 1):
                continue
            a = R[rv, pa]
            b = R[rv, pa + 1]
            for rev in range(2):
                if rev == 0:
                    add = D[a, s0] + D[se, b] - D[a, b]
                elif L == 1:
                    continue
                else:
                    add = D[a, se] + D[s0, b] - D[a, b]
                delta = add - gain
                if delta > -EPS:
                    continue
                if ru != rv and (
                        totals[LOAD, rv] + seg_load > cap_data
                        or totals[LENGTH, rv] + add + seg_len + totals[HOVER, rv] + seg_w
                        > cap_len):
                    continue
                move_segment(ru, pu, L, rev == 1, rv, pa, R, size, buf)
                return delta
    return 0.0


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def swap(u, v, R, place, totals, D, demand, w, cap_data, cap_len):
    """Exchange u and v (not neighbours on one route)."""
    ru = place[ROUTE, u]
    pu = place[POS, u]
    rv = place[ROUTE, v]
    pv = place[POS, v]
    if ru == rv and (pv == pu + 1 or pv == pu - 1):
        return 0.0
    ua = R[ru, pu - 1]
    ub = R[ru, pu + 1]
    va = R[rv, pv - 1]
    vb = R[rv, pv + 1]
    du = D[ua, v] + D[v, ub] - D[ua, u] - D[u, ub]
    dv = D[va, u] + D[u, vb] - D[va, v] - D[v, vb]
    if du + dv >= -EPS:
        return 0.0
    if ru != rv:
        dl = demand[v] - demand[u]
        dw = w[v] - w[u]
        if totals[LOAD, ru] + dl > cap_data or totals[LOAD, rv] - dl > cap_data:
            return 0.0
        if (totals[LENGTH, ru] + du + totals[HOVER, ru] + dw > cap_len
                or totals[LENGTH, rv] + dv + totals[HOVER, rv] - dw > cap_len):
            return 0.0
    R[ru, pu] = v
    R[rv, pv] = u
    return du + dv


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def two_opt(u, v, R, place, D):
    """Inside one route: reverse the stretch between u and v to create edge (u, v)."""
    r = place[ROUTE, u]
    i = place[POS, u]
    j = place[POS, v]
    if i > j:
        i, j = j, i
    if j <= i + 1:
        return 0.0
    # variant 1: edges (R[i],R[i+1]),(R[j],R[j+1]) -> (R[i],R[j]),(R[i+1],R[j+1])
    x = R[r, i]
    xn = R[r, i + 1]
    y = R[r, j]
    yn = R[r, j + 1]
    d1 = D[x, y] + D[xn, yn] - D[x, xn] - D[y, yn]
    # variant 2: edges (R[i-1],R[i]),(R[j-1],R[j]) -> (R[i-1],R[j-1]),(R[i],R[j])
    xp = R[r, i - 1]
    yp = R[r, j - 1]
    d2 = D[xp, yp] + D[x, y] - D[xp, x] - D[yp, y]
    if d1 < -EPS and d1 <= d2:
        reverse(r, i + 1, j, R)
        return d1
    if d2 < -EPS:
        reverse(r, i, j - 1, R)
        return d2
    return 0.0


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def tails_delta(r1, q1, r2, q2, flip, R, D):
    """Length change of cutting routes r1, r2 after positions q1, q2 and rejoining them.
    flip=False: each head takes the other's tail; flip=True: r1's head with r2's head
    reversed, r1's tail reversed with r2's tail."""
    x1 = R[r1, q1]
    y1 = R[r1, q1 + 1]
    x2 = R[r2, q2]
    y2 = R[r2, q2 + 1]
    if flip:
        return D[x1, x2] + D[y1, y2] - D[x1, y1] - D[x2, y2]
    return D[x1, y2] + D[x2, y1] - D[x1, y1] - D[x2, y2]


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def tails_fit(r1, q1, r2, q2, flip, R, D, totals, prefix, cap_data, cap_len):
    """Would both routes of that rejoining be within storage and battery?"""
    tail1 = totals[LENGTH, r1] - prefix[LENGTH, r1, q1 + 1]
    tail2 = totals[LENGTH, r2] - prefix[LENGTH, r2, q2 + 1]
    x1 = R[r1, q1]
    y1 = R[r1, q1 + 1]
    x2 = R[r2, q2]
    y2 = R[r2, q2 + 1]
    if not flip:
        l1 = prefix[LENGTH, r1, q1] + D[x1, y2] + tail2
        l2 = prefix[LENGTH, r2, q2] + D[x2, y1] + tail1
        c1 = prefix[LOAD, r1, q1] + totals[LOAD, r2] - prefix[LOAD, r2, q2]
        c2 = prefix[LOAD, r2, q2] + totals[LOAD, r1] - prefix[LOAD, r1, q1]
        w1 = prefix[HOVER, r1, q1] + totals[HOVER, r2] - prefix[HOVER, r2, q2]
        w2 = prefix[HOVER, r2, q2] + totals[HOVER, r1] - prefix[HOVER, r1, q1]
    else:
        l1 = prefix[LENGTH, r1, q1] + D[x1, x2] + prefix[LENGTH, r2, q2]
        l2 = tail1 + D[y1, y2] + tail2
        c1 = prefix[LOAD, r1, q1] + prefix[LOAD, r2, q2]
        c2 = totals[LOAD, r1] + totals[LOAD, r2] - c1
        w1 = prefix[HOVER, r1, q1] + prefix[HOVER, r2, q2]
        w2 = totals[HOVER, r1] + totals[HOVER, r2] - w1
    return c1 <= cap_data and c2 <= cap_data and l1 + w1 <= cap_len and l2 + w2 <= cap_len


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def two_opt_star(u, v, R, size, place, totals, prefix, buf, D, cap_data, cap_len):
    """Between two routes: cut both next to u and v and rejoin them to create edge (u, v),
    the best of the four ways (tails exchanged or both reversed, cut after or before u)
    that fits."""
    ru = place[ROUTE, u]
    pu = place[POS, u]
    rv = place[ROUTE, v]
    pv = place[POS, v]
    best = -EPS
    q1 = q2 = -1
    flip = False
    # the four ways, unrolled (as a loop the descent ran 12% slower): cut after u and
    # before v, cut before u and after v, then the same two with both pieces reversed
    delta = tails_delta(ru, pu, rv, pv - 1, False, R, D)
    if delta < best and tails_fit(ru, pu, rv, pv - 1, False, R, D, totals, prefix, cap_data,
                                  cap_len):
        best, q1, q2, flip = delta, pu, pv - 1, False
    delta = tails_delta(ru, pu - 1, rv, pv, False, R, D)
    if delta < best and tails_fit(ru, pu - 1, rv, pv, False, R, D, totals, prefix, cap_data,
                                  cap_len):
        best, q1, q2, flip = delta, pu - 1, pv, False
    delta = tails_delta(ru, pu, rv, pv, True, R, D)
    if delta < best and tails_fit(ru, pu, rv, pv, True, R, D, totals, prefix, cap_data,
                                  cap_len):
        best, q1, q2, flip = delta, pu, pv, True
    delta = tails_delta(ru, pu - 1, rv, pv - 1, True, R, D)
    if delta < best and tails_fit(ru, pu - 1, rv, pv - 1, True, R, D, totals, prefix,
                                  cap_data, cap_len):
        best, q1, q2, flip = delta, pu - 1, pv - 1, True
    if q1 < 0:
        return 0.0
    swap_tails(ru, q1, rv, q2, flip, R, size, buf)
    return best
