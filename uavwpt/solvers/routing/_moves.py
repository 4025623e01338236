"""The moves of the routing local search (P2), one numba function each.

A solution is a set of routes R[r, 0..size[r]+1] = start depot, hover points..., end
depot; row r is flown by a UAV of type rtype[r], and its depots stay in R[r, 0] and
R[r, size[r] + 1] whatever the moves do. A route of type t must satisfy load <=
cap[DATA, t] and length + hover <= cap[LEN, t], where a hover point's energy is in metres
of that type's flight, w[t, node] (so the battery is one length budget). The cost of a
route is scale[t] * length + the sum of exc[t, node] over its hover points: its energy in
metres of the reference type's flight, less the hover energy the cheapest type would
spend (so with one type the cost is the length). Legs may be directed (D[a, b] is the leg
from a to b, D[b, a] may differ): then `back` (m, k) holds each route's prefix sums of its
legs flown backwards, back[r, p] = sum of D[R[r, q], R[r, q - 1]] for q <= p, kept by
`rebuild` beside `prefix`, so that a move that reverses a stretch of a route prices it in
O(1) the way it is then flown. With symmetric legs back is None: numba then compiles a
version of every kernel without the backward legs (`if back is not None` is decided at
compile time), which does the arithmetic it did before directed legs. A move looks at one
pair (u, v) of
neighbours, applies the first improving move that fits to R and size, and returns its
cost change (0.0 when none); the caller then brings the route state up to date with
`rebuild`.

The penalised search (the route-fewer phase, `search.OverPrice`) passes pen (2,): the
price per MB over a route's storage and per metre over its battery (`over_price`). A move
between two routes may then leave either over its caps; its cost change includes how
both routes' price changes. A move inside one route is taken only when it shortens the
route, so its price can only fall, and it returns its cost change alone. pen None: every
move keeps both routes within the caps, and numba compiles the version without a price.

One type: rtype is None. numba then compiles a second version of every kernel in which
the type branches below are gone (`if rtype is None` is decided at compile time), so a
single-type search carries none of the types' arithmetic (docs/measured.md: what it would
cost).

Every function here but `new_state` is compiled without NRT (`_nrt=False`: no reference
counting), and the moves but 2-opt* are inlined into the descent (`inline="always"`). A
move called with NRT pays reference counts of its array arguments on every pair, more
than the move itself. Without NRT a call costs less: 2-opt* called, not inlined, is as
fast and halves the descent's compile, while all four called slow the ILS down
(`docs/cold-start.md`, `docs/measured.md`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

EPS = 1e-7
# what relocate, swap and two_opt_star return when they made no move but one that
# shortens the plan was refused for a battery or store (capped search only): the descent
# then tests that pair again when a route's totals change (`_ils.descend_queued`)
REFUSED = 1.0
REFUSED_TAILS = 1e300  # tails_try's: above any best, so no caller takes it

# The route state the moves read, kept current by `rebuild` (n nodes, m route rows, k the
# row width of R), three arrays so that a move's call stays cheap:
#   place (2, n): [ROUTE] the route row, [POS] the position of each node
#   totals (3, m): per route [LOAD] data on board, [HOVER] hover energy in metres of
#     flight, [LENGTH] flight metres
#   prefix (3, m, k): the same as sums up to each position of the route; for fleets
#     (3 + 2 T, m, k): then also, from row 3 + t, the hover metres as type t would spend
#     them, and from row 3 + T + t their excess cost exc[t] (2-opt* between types)
ROUTE, POS = 0, 1
LOAD, HOVER, LENGTH = 0, 1, 2
DATA, LEN = 0, 1  # rows of cap (2, n_types): storage (MB), battery (metres of flight)
LOAD_OVER, ENERGY_OVER = 0, 1  # pen (2,): the price per MB and per metre over the caps


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def type_of(rtype, r):
    """Row r's UAV type (0 with one type)."""
    if rtype is None:
        return 0
    return rtype[r]


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def hover(w, rtype, t, node):
    """A node's hover energy in metres of type t's flight."""
    if rtype is None:
        return w[0, node]
    return w[t, node]


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def data_cap(cap, rtype, t):
    if rtype is None:
        return cap[DATA, 0]
    return cap[DATA, t]


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def len_cap(cap, rtype, t):
    if rtype is None:
        return cap[LEN, 0]
    return cap[LEN, t]


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def turned(prefix, back, r, first, last):
    """How much longer route r's stretch from position first to position last is flown
    the other way round (directed legs: the prefix sums of both directions)."""
    return (back[r, last] - back[r, first]) - (prefix[LENGTH, r, last] - prefix[LENGTH, r, first])


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def over_price(load, energy, cap, rtype, t, pen):
    """What a route of type t with that data on board and that energy (metres of flight,
    hovers included) pays for being over its storage and battery: pen[LOAD_OVER] per MB,
    pen[ENERGY_OVER] per metre (the penalised search; see `relocate`)."""
    price = 0.0
    over_data = load - data_cap(cap, rtype, t)
    if over_data > 0.0:
        price += pen[LOAD_OVER] * over_data
    over_len = energy - len_cap(cap, rtype, t)
    if over_len > 0.0:
        price += pen[ENERGY_OVER] * over_len
    return price


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def over_cap(r, load, add, seg_in, seg_w, totals, cap, rtype, t):
    """Would row r be over its type's store with load more MB, or over its battery with
    add + seg_in metres more flight and seg_w more hover?"""
    data_over = totals[LOAD, r] + load > data_cap(cap, rtype, t)
    return data_over or totals[LENGTH, r] + add + seg_in + totals[HOVER, r] + seg_w > len_cap(
        cap, rtype, t
    )


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def price_change(r, load, energy, totals, cap, rtype, t, pen):
    """How route r's over_price changes when its data and energy become load, energy."""
    return over_price(load, energy, cap, rtype, t, pen) - over_price(
        totals[LOAD, r], totals[LENGTH, r] + totals[HOVER, r], cap, rtype, t, pen
    )


@njit(cache=True, nogil=True)
def new_state(R, n_nodes, n_types=0):
    """Zeroed (place, totals, prefix, buf) for routes R over n_nodes nodes; buf is scratch
    for rewriting one route. n_types: 0 for one type (rtype None)."""
    m, k = R.shape
    return (
        np.zeros((2, n_nodes), np.int64),
        np.zeros((3, m)),
        np.zeros((3 + 2 * n_types, m, k)),
        np.empty(k, np.int64),
    )


@njit(cache=True, nogil=True, _nrt=False)
def rebuild(r, R, size, rtype, place, totals, prefix, D, demand, w, exc, back):
    """Recompute route r's figures after R[r] changed."""
    m = size[r]
    t = type_of(rtype, r)
    prefix[LENGTH, r, 0] = 0.0
    prefix[LOAD, r, 0] = 0.0
    prefix[HOVER, r, 0] = 0.0
    for p in range(1, m + 2):
        a = R[r, p - 1]
        b = R[r, p]
        prefix[LENGTH, r, p] = prefix[LENGTH, r, p - 1] + D[a, b]
        prefix[LOAD, r, p] = prefix[LOAD, r, p - 1] + demand[b]
        prefix[HOVER, r, p] = prefix[HOVER, r, p - 1] + hover(w, rtype, t, b)
        if p <= m:
            place[ROUTE, b] = r
            place[POS, b] = p
    if rtype is not None:  # every type's hover metres and excess cost, for 2-opt*
        n_types = exc.shape[0]
        for t2 in range(n_types):
            prefix[3 + t2, r, 0] = 0.0
            prefix[3 + n_types + t2, r, 0] = 0.0
            for p in range(1, m + 2):
                b = R[r, p]
                prefix[3 + t2, r, p] = prefix[3 + t2, r, p - 1] + w[t2, b]
                prefix[3 + n_types + t2, r, p] = prefix[3 + n_types + t2, r, p - 1] + exc[t2, b]
    if back is not None:  # every leg flown the other way
        back[r, 0] = 0.0
        for p in range(1, m + 2):
            back[r, p] = back[r, p - 1] + D[R[r, p], R[r, p - 1]]
    totals[LENGTH, r] = prefix[LENGTH, r, m + 1]
    totals[LOAD, r] = prefix[LOAD, r, m + 1]
    totals[HOVER, r] = prefix[HOVER, r, m + 1]


@njit(cache=True, nogil=True, _nrt=False)
def set_route(r, seq, start, m, R, size):
    """Route r becomes its start depot, seq[start:start+m], its end depot."""
    end = R[r, size[r] + 1]
    for i in range(m):
        R[r, i + 1] = seq[start + i]
    R[r, m + 1] = end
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
        m = put_run(buf, put_run(buf, k, R, r1, size[r1], p1, -1), R, r2, p2 + 1, size[r2] + 1, 1)
    set_route(r1, buf, 0, k, R, size)
    set_route(r2, buf, k, m - k, R, size)


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def segment_hover(ru, pu, L, R, rtype, prefix, w, exc, tu, tv):
    """The hover metres of route ru's segment of L from pu as type tv spends them, and
    what its hover energy changes by in the cost (0 for the same type)."""
    if tu == tv:
        return prefix[HOVER, ru, pu + L - 1] - prefix[HOVER, ru, pu - 1], 0.0
    seg_w = 0.0
    seg_exc = 0.0
    for p in range(pu, pu + L):
        seg_w += hover(w, rtype, tv, R[ru, p])
        seg_exc += exc[tv, R[ru, p]] - exc[tu, R[ru, p]]
    return seg_w, seg_exc


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def relocation_delta(add, gain, turn, seg_len, seg_exc, rtype, back, scale, tu, tv):
    """An Or-opt's cost change: the legs added less those taken out (turn: the reversed
    segment's inner legs flown backwards); for fleets in each type's metres, the
    segment's inner legs flown by the other type too."""
    if rtype is None:
        delta = add - gain
        if back is not None:
            delta += turn
        return delta
    delta = scale[tv] * add - scale[tu] * gain + (scale[tv] - scale[tu]) * seg_len + seg_exc
    if back is not None:
        delta += scale[tv] * turn
    return delta


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def relocate(u, v, R, size, rtype, place, totals, prefix, buf, D, w, cap, scale, exc, back, pen):
    """Or-opt: the segment of 1..3 starting at u goes after or before v, either way round
    (reversed, its inner legs are flown backwards). pen None: a move must keep both
    routes within storage and battery; pen given (the penalised search): any move may be
    made, its cost change then includes how both routes' over_price change."""
    ru = place[ROUTE, u]
    pu = place[POS, u]
    rv = place[ROUTE, v]
    pv = place[POS, v]
    tu = type_of(rtype, ru)
    tv = type_of(rtype, rv)
    refused = False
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
        seg_len = prefix[LENGTH, ru, pu + L - 1] - prefix[LENGTH, ru, pu]  # inside it
        seg_w, seg_exc = segment_hover(ru, pu, L, R, rtype, prefix, w, exc, tu, tv)
        for side in range(2):
            pa = pv if side == 0 else pv - 1
            if ru == rv and (pa == pu - 1 or pa == pu + L - 1):
                continue
            a = R[rv, pa]
            b = R[rv, pa + 1]
            for rev in range(2):
                turn = 0.0  # the segment's inner legs, reversed, flown backwards
                seg_in = seg_len  # its inner legs' metres after the move
                if rev == 0:
                    add = D[a, s0] + D[se, b] - D[a, b]
                elif L == 1:
                    continue
                else:
                    add = D[a, se] + D[s0, b] - D[a, b]
                    if back is not None:
                        turn = turned(prefix, back, ru, pu, pu + L - 1)
                        seg_in = seg_len + turn
                delta = relocation_delta(
                    add, gain, turn, seg_len, seg_exc, rtype, back, scale, tu, tv
                )
                if pen is not None and ru != rv:
                    delta += price_change(
                        ru,
                        totals[LOAD, ru] - seg_load,
                        totals[LENGTH, ru]
                        - gain
                        - seg_len
                        + totals[HOVER, ru]
                        - (prefix[HOVER, ru, pu + L - 1] - prefix[HOVER, ru, pu - 1]),
                        totals,
                        cap,
                        rtype,
                        tu,
                        pen,
                    ) + price_change(
                        rv,
                        totals[LOAD, rv] + seg_load,
                        totals[LENGTH, rv] + add + seg_in + totals[HOVER, rv] + seg_w,
                        totals,
                        cap,
                        rtype,
                        tv,
                        pen,
                    )
                if delta > -EPS:
                    continue
                if (
                    pen is None
                    and ru != rv
                    and over_cap(rv, seg_load, add, seg_in, seg_w, totals, cap, rtype, tv)
                ):
                    refused = True
                    continue
                move_segment(ru, pu, L, rev == 1, rv, pa, R, size, buf)
                return delta
    return REFUSED if refused else 0.0


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def swap(u, v, R, rtype, place, totals, D, demand, w, cap, scale, exc, pen):
    """Exchange u and v (not neighbours on one route); pen as in `relocate`."""
    ru = place[ROUTE, u]
    pu = place[POS, u]
    rv = place[ROUTE, v]
    pv = place[POS, v]
    if ru == rv and (pv == pu + 1 or pv == pu - 1):
        return 0.0
    tu = type_of(rtype, ru)
    tv = type_of(rtype, rv)
    ua = R[ru, pu - 1]
    ub = R[ru, pu + 1]
    va = R[rv, pv - 1]
    vb = R[rv, pv + 1]
    du = D[ua, v] + D[v, ub] - D[ua, u] - D[u, ub]
    dv = D[va, u] + D[u, vb] - D[va, v] - D[v, vb]
    if rtype is None:
        delta = du + dv
    else:
        delta = scale[tu] * du + scale[tv] * dv + exc[tu, v] - exc[tu, u] + exc[tv, u] - exc[tv, v]
    if pen is not None and ru != rv:
        dl = demand[v] - demand[u]
        delta += price_change(
            ru,
            totals[LOAD, ru] + dl,
            totals[LENGTH, ru]
            + du
            + totals[HOVER, ru]
            + hover(w, rtype, tu, v)
            - hover(w, rtype, tu, u),
            totals,
            cap,
            rtype,
            tu,
            pen,
        ) + price_change(
            rv,
            totals[LOAD, rv] - dl,
            totals[LENGTH, rv]
            + dv
            + totals[HOVER, rv]
            + hover(w, rtype, tv, u)
            - hover(w, rtype, tv, v),
            totals,
            cap,
            rtype,
            tv,
            pen,
        )
    if delta >= -EPS:
        return 0.0
    if pen is None and ru != rv:
        dl = demand[v] - demand[u]
        if totals[LOAD, ru] + dl > data_cap(cap, rtype, tu) or totals[LOAD, rv] - dl > data_cap(
            cap, rtype, tv
        ):
            return REFUSED
        if totals[LENGTH, ru] + du + totals[HOVER, ru] + (
            hover(w, rtype, tu, v) - hover(w, rtype, tu, u)
        ) > len_cap(cap, rtype, tu) or totals[LENGTH, rv] + dv + totals[HOVER, rv] + (
            hover(w, rtype, tv, u) - hover(w, rtype, tv, v)
        ) > len_cap(cap, rtype, tv):
            return REFUSED
    R[ru, pu] = v
    R[rv, pv] = u
    return delta


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def two_opt(u, v, R, rtype, place, prefix, D, scale, back):
    """Inside one route: reverse the stretch between u and v to create edge (u, v); with
    directed legs the reversed stretch is priced as flown backwards."""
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
    if back is not None:  # the stretch reversed: R[i+1..j], R[i..j-1]
        d1 += turned(prefix, back, r, i + 1, j)
        d2 += turned(prefix, back, r, i, j - 1)
    s = 1.0 if rtype is None else scale[type_of(rtype, r)]
    if d1 < -EPS and d1 <= d2:
        reverse(r, i + 1, j, R)
        return d1 if rtype is None else s * d1
    if d2 < -EPS:
        reverse(r, i, j - 1, R)
        return d2 if rtype is None else s * d2
    return 0.0


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def tails_delta(r1, q1, r2, q2, flip, R, size, D, prefix, back):
    """Length change of cutting routes r1, r2 after positions q1, q2 and rejoining them.
    flip=False: each head takes the other's tail; flip=True: r1's head with r2's head
    reversed, r1's tail reversed with r2's tail (with directed legs: both flown backwards, r2's
    from its first leg and r1's to its last)."""
    x1 = R[r1, q1]
    y1 = R[r1, q1 + 1]
    x2 = R[r2, q2]
    y2 = R[r2, q2 + 1]
    if flip:
        delta = D[x1, x2] + D[y1, y2] - D[x1, y1] - D[x2, y2]
        if back is not None:
            delta += turned(prefix, back, r2, 0, q2) + turned(
                prefix, back, r1, q1 + 1, size[r1] + 1
            )
        return delta
    return D[x1, y2] + D[x2, y1] - D[x1, y1] - D[x2, y2]


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def tails_fit(r1, q1, r2, q2, flip, R, size, D, totals, prefix, cap, rtype, t, back, pen):
    """pen None: 0.0 when both routes of that rejoining (of one type t, at one depot)
    would be within storage and battery, else inf; pen given: how their over_price
    changes."""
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
        head2 = prefix[LENGTH, r2, q2]  # r2's head and r1's tail, then flown backwards
        if back is not None:
            head2 = back[r2, q2]
            tail1 = back[r1, size[r1] + 1] - back[r1, q1 + 1]
        l1 = prefix[LENGTH, r1, q1] + D[x1, x2] + head2
        l2 = tail1 + D[y1, y2] + tail2
        c1 = prefix[LOAD, r1, q1] + prefix[LOAD, r2, q2]
        c2 = totals[LOAD, r1] + totals[LOAD, r2] - c1
        w1 = prefix[HOVER, r1, q1] + prefix[HOVER, r2, q2]
        w2 = totals[HOVER, r1] + totals[HOVER, r2] - w1
    if pen is not None:
        return price_change(r1, c1, l1 + w1, totals, cap, rtype, t, pen) + price_change(
            r2, c2, l2 + w2, totals, cap, rtype, t, pen
        )
    cap_data = data_cap(cap, rtype, t)
    cap_len = len_cap(cap, rtype, t)
    if c1 <= cap_data and c2 <= cap_data and l1 + w1 <= cap_len and l2 + w2 <= cap_len:
        return 0.0
    return np.inf


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def joined_length(x, R, r, first, last, reverse_run, end, prefix, D, back):
    """Length from node x through R[r, first..last] (backwards if reverse_run: with
    directed legs, its legs flown backwards) to node end; x straight to end when the run
    is empty."""
    if first > last:
        return D[x, end]
    a = R[r, last] if reverse_run else R[r, first]
    b = R[r, first] if reverse_run else R[r, last]
    if back is not None and reverse_run:
        return D[x, a] + back[r, last] - back[r, first] + D[b, end]
    return D[x, a] + prefix[LENGTH, r, last] - prefix[LENGTH, r, first] + D[b, end]


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def run_sums(prefix, r, first, last, t_from, t_to, n_types):
    """Hover metres of positions first..last of route r as type t_to spends them, and the
    change of their excess cost from type t_from to t_to (fleet prefix sums)."""
    if first > last:
        return 0.0, 0.0
    metres = prefix[3 + t_to, r, last] - prefix[3 + t_to, r, first - 1]
    x = 3 + n_types
    extra = (
        prefix[x + t_to, r, last]
        - prefix[x + t_to, r, first - 1]
        - (prefix[x + t_from, r, last] - prefix[x + t_from, r, first - 1])
    )
    return metres, extra


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def tails_general(
    r1, q1, r2, q2, flip, R, size, rtype, D, w, cap, scale, exc, totals, prefix, back, pen
):
    """tails_delta for routes of any types and depots: the cost change of that rejoining,
    or inf when a route would be over its storage or battery (pen given: any rejoining,
    with the change of both routes' over_price). Each row keeps its depots."""
    n1 = size[r1]
    n2 = size[r2]
    t1 = type_of(rtype, r1)
    t2 = type_of(rtype, r2)
    x1 = R[r1, q1]
    e1 = R[r1, n1 + 1]
    e2 = R[r2, n2 + 1]
    if flip:  # r1 = head1 + reversed head2; r2 = reversed tail1 + tail2
        a1, b1 = 1, q2
        l1 = prefix[LENGTH, r1, q1] + joined_length(x1, R, r2, 1, q2, True, e1, prefix, D, back)
        y2 = R[r2, q2 + 1]
        l2 = (
            joined_length(R[r2, 0], R, r1, q1 + 1, n1, True, y2, prefix, D, back)
            + totals[LENGTH, r2]
            - prefix[LENGTH, r2, q2 + 1]
        )
        c1 = prefix[LOAD, r1, q1] + prefix[LOAD, r2, q2]
        keep2_load = totals[LOAD, r2] - prefix[LOAD, r2, q2]
        keep2_hover = totals[HOVER, r2] - prefix[HOVER, r2, q2]
    else:  # each head takes the other's tail
        a1, b1 = q2 + 1, n2
        l1 = prefix[LENGTH, r1, q1] + joined_length(
            x1, R, r2, q2 + 1, n2, False, e1, prefix, D, back
        )
        l2 = prefix[LENGTH, r2, q2] + joined_length(
            R[r2, q2], R, r1, q1 + 1, n1, False, e2, prefix, D, back
        )
        c1 = prefix[LOAD, r1, q1] + totals[LOAD, r2] - prefix[LOAD, r2, q2]
        keep2_load = prefix[LOAD, r2, q2]
        keep2_hover = prefix[HOVER, r2, q2]
    c2 = keep2_load + totals[LOAD, r1] - prefix[LOAD, r1, q1]
    h_in1, x_in1 = run_sums(prefix, r2, a1, b1, t2, t1, exc.shape[0])
    h_in2, x_in2 = run_sums(prefix, r1, q1 + 1, n1, t1, t2, exc.shape[0])
    priced = 0.0
    if pen is not None:
        priced = price_change(
            r1, c1, l1 + prefix[HOVER, r1, q1] + h_in1, totals, cap, rtype, t1, pen
        ) + price_change(r2, c2, l2 + keep2_hover + h_in2, totals, cap, rtype, t2, pen)
    elif (
        c1 > data_cap(cap, rtype, t1)
        or c2 > data_cap(cap, rtype, t2)
        or l1 + prefix[HOVER, r1, q1] + h_in1 > len_cap(cap, rtype, t1)
        or l2 + keep2_hover + h_in2 > len_cap(cap, rtype, t2)
    ):
        return np.inf
    return (
        scale[t1] * (l1 - totals[LENGTH, r1])
        + scale[t2] * (l2 - totals[LENGTH, r2])
        + x_in1
        + x_in2
        + priced
    )


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def tails_try(
    r1,
    q1,
    r2,
    q2,
    flip,
    simple,
    best,
    R,
    size,
    rtype,
    D,
    w,
    cap,
    totals,
    prefix,
    scale,
    exc,
    back,
    pen,
):
    """The cost change of a 2-opt* rejoining when it is below best and fits (pen given:
    with the change of the routes' over_price), else inf; `simple`: both routes of one
    type at one depot (the length change, prefix sums only)."""
    if simple:
        delta = tails_delta(r1, q1, r2, q2, flip, R, size, D, prefix, back)
        t = type_of(rtype, r1)
        if rtype is not None:
            delta *= scale[t]
        if pen is None and delta >= best:
            return np.inf
        fit = tails_fit(r1, q1, r2, q2, flip, R, size, D, totals, prefix, cap, rtype, t, back, pen)
        if pen is None and fit > 0.0:
            return REFUSED_TAILS
        delta += fit
        return delta if delta < best else np.inf
    return tails_general(
        r1, q1, r2, q2, flip, R, size, rtype, D, w, cap, scale, exc, totals, prefix, back, pen
    )


# not inlined into the descent (the other moves are): it halves the descent's compile and
# runs as fast (docs/cold-start.md)
@njit(cache=True, nogil=True, _nrt=False)
def two_opt_star(
    u, v, R, size, rtype, place, totals, prefix, buf, D, w, cap, scale, exc, back, pen
):
    """Between two routes: cut both next to u and v and rejoin them to create edge (u, v),
    the best of the four ways (tails exchanged or both reversed, cut after or before u)
    that fits (pen given: the cheapest with the change of the routes' over_price)."""
    ru = place[ROUTE, u]
    pu = place[POS, u]
    rv = place[ROUTE, v]
    pv = place[POS, v]
    depot = R[ru, 0]
    if rtype is None:  # one type, one depot
        simple = True
    else:
        simple = (
            rtype[ru] == rtype[rv]
            and R[rv, 0] == depot
            and R[ru, size[ru] + 1] == depot
            and R[rv, size[rv] + 1] == depot
        )
    best = -EPS
    q1 = q2 = -1
    flip = False
    refused = False
    # the four ways, unrolled (a loop is slower; docs/measured.md): cut after u and
    # before v, cut before u and after v, then the same two with both pieces reversed
    delta = tails_try(
        ru,
        pu,
        rv,
        pv - 1,
        False,
        simple,
        best,
        R,
        size,
        rtype,
        D,
        w,
        cap,
        totals,
        prefix,
        scale,
        exc,
        back,
        pen,
    )
    refused = refused or delta == REFUSED_TAILS
    if delta < best:
        best, q1, q2, flip = delta, pu, pv - 1, False
    delta = tails_try(
        ru,
        pu - 1,
        rv,
        pv,
        False,
        simple,
        best,
        R,
        size,
        rtype,
        D,
        w,
        cap,
        totals,
        prefix,
        scale,
        exc,
        back,
        pen,
    )
    refused = refused or delta == REFUSED_TAILS
    if delta < best:
        best, q1, q2, flip = delta, pu - 1, pv, False
    delta = tails_try(
        ru,
        pu,
        rv,
        pv,
        True,
        simple,
        best,
        R,
        size,
        rtype,
        D,
        w,
        cap,
        totals,
        prefix,
        scale,
        exc,
        back,
        pen,
    )
    refused = refused or delta == REFUSED_TAILS
    if delta < best:
        best, q1, q2, flip = delta, pu, pv, True
    delta = tails_try(
        ru,
        pu - 1,
        rv,
        pv - 1,
        True,
        simple,
        best,
        R,
        size,
        rtype,
        D,
        w,
        cap,
        totals,
        prefix,
        scale,
        exc,
        back,
        pen,
    )
    refused = refused or delta == REFUSED_TAILS
    if delta < best:
        best, q1, q2, flip = delta, pu - 1, pv - 1, True
    if q1 < 0:  # between rows of two types or depots its change reads whole tails
        return REFUSED if refused or (pen is None and not simple) else 0.0
    swap_tails(ru, q1, rv, q2, flip, R, size, buf)
    return best
