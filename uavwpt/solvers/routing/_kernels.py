"""Numba kernels of the routing local search (P2).

A solution is a set of routes R[r, 0..size[r]+1] = depot, customers..., depot (node 0 is
the depot). Each route must satisfy load <= cap_data and length + wsum <= cap_len, where
w is a hover point's energy expressed in metres of flight (so the battery is one length
budget). Moves: relocate of segments of 1..3 (Or-opt, both orientations, inside and
between routes), swap, 2-opt inside a route, 2-opt* between routes (both variants),
all over neighbour lists; ruin-and-recreate perturbation for the iterated local search.
"""

from __future__ import annotations

import numpy as np
from numba import njit

EPS = 1e-7
RELOCATE, SWAP, TWO_OPT, TWO_OPT_STAR = 1, 2, 4, 8  # the moves of local_search, as bits
ALL_MOVES = RELOCATE | SWAP | TWO_OPT | TWO_OPT_STAR


@njit(cache=True, nogil=True)
def rebuild(r, R, size, route_of, pos_of, load, wsum, length, pre_len, pre_load, pre_w, D,
            demand, w):
    m = size[r]
    pre_len[r, 0] = 0.0
    pre_load[r, 0] = 0.0
    pre_w[r, 0] = 0.0
    for p in range(1, m + 2):
        a = R[r, p - 1]
        b = R[r, p]
        pre_len[r, p] = pre_len[r, p - 1] + D[a, b]
        pre_load[r, p] = pre_load[r, p - 1] + demand[b]
        pre_w[r, p] = pre_w[r, p - 1] + w[b]
        if p <= m:
            route_of[b] = r
            pos_of[b] = p
    length[r] = pre_len[r, m + 1]
    load[r] = pre_load[r, m + 1]
    wsum[r] = pre_w[r, m + 1]


@njit(cache=True, nogil=True)
def _set_route(r, seq, m, R, size):
    R[r, 0] = 0
    for i in range(m):
        R[r, i + 1] = seq[i]
    R[r, m + 1] = 0
    size[r] = m


@njit(cache=True, nogil=True)
def _relocate_apply(ru, pu, L, rev, rv, pa, R, size, buf):
    """Move R[ru, pu:pu+L] to sit after position pa of route rv (positions before removal)."""
    seg = np.empty(L, np.int64)
    for i in range(L):
        seg[i] = R[ru, pu + L - 1 - i] if rev else R[ru, pu + i]
    if ru == rv:
        m = 0
        for p in range(1, size[ru] + 1):
            if pu <= p < pu + L:
                continue
            buf[m] = R[ru, p]
            m += 1
            if p == pa:
                for i in range(L):
                    buf[m] = seg[i]
                    m += 1
        if pa == 0:  # insert right after the depot
            for i in range(m - 1, -1, -1):
                buf[i + L] = buf[i]
            for i in range(L):
                buf[i] = seg[i]
            m += L
        _set_route(ru, buf, m, R, size)
        return
    m = 0
    for p in range(1, size[ru] + 1):
        if pu <= p < pu + L:
            continue
        buf[m] = R[ru, p]
        m += 1
    _set_route(ru, buf, m, R, size)
    m = 0
    for p in range(0, size[rv] + 1):
        if p > 0:
            buf[m] = R[rv, p]
            m += 1
        if p == pa:
            for i in range(L):
                buf[m] = seg[i]
                m += 1
    _set_route(rv, buf, m, R, size)


@njit(cache=True, nogil=True)
def _reverse(r, i, j, R):
    while i < j:
        t = R[r, i]
        R[r, i] = R[r, j]
        R[r, j] = t
        i += 1
        j -= 1


@njit(cache=True, nogil=True)
def _two_opt_star_apply(r1, p1, r2, p2, reverse, R, size, buf):
    """Tails swap after p1 / p2 (reverse=False): A|B, C|E -> A+E, C+B.
    reverse=True: A+rev(C) and rev(B)+E."""
    m1 = size[r1]
    m2 = size[r2]
    m = 0
    if not reverse:
        for p in range(1, p1 + 1):
            buf[m] = R[r1, p]
            m += 1
        for p in range(p2 + 1, m2 + 1):
            buf[m] = R[r2, p]
            m += 1
        k = m
        for p in range(1, p2 + 1):
            buf[m] = R[r2, p]
            m += 1
        for p in range(p1 + 1, m1 + 1):
            buf[m] = R[r1, p]
            m += 1
    else:
        for p in range(1, p1 + 1):
            buf[m] = R[r1, p]
            m += 1
        for p in range(p2, 0, -1):
            buf[m] = R[r2, p]
            m += 1
        k = m
        for p in range(m1, p1, -1):
            buf[m] = R[r1, p]
            m += 1
        for p in range(p2 + 1, m2 + 1):
            buf[m] = R[r2, p]
            m += 1
    _set_route(r1, buf[:k], k, R, size)
    _set_route(r2, buf[k:m], m - k, R, size)


@njit(cache=True, nogil=True)
def local_search(R, size, n_routes, D, demand, w, cap_data, cap_len, neigh, order,
                 allow_inter, moves_on=ALL_MOVES):
    """First-improvement descent to a local optimum with the moves whose bits are set in
    moves_on (RELOCATE, SWAP, TWO_OPT, TWO_OPT_STAR). Returns the number of moves applied."""
    n = D.shape[0]
    max_r = R.shape[0]
    route_of = np.zeros(n, np.int64)
    pos_of = np.zeros(n, np.int64)
    load = np.zeros(max_r)
    wsum = np.zeros(max_r)
    length = np.zeros(max_r)
    width = R.shape[1]
    pre_len = np.zeros((max_r, width))
    pre_load = np.zeros((max_r, width))
    pre_w = np.zeros((max_r, width))
    buf = np.empty(width, np.int64)
    for r in range(n_routes):
        rebuild(r, R, size, route_of, pos_of, load, wsum, length, pre_len, pre_load, pre_w,
                D, demand, w)
    moves = 0
    improved = True
    while improved:
        improved = False
        for u in order:
            if size[route_of[u]] == 0 or R[route_of[u], pos_of[u]] != u:
                continue
            for jn in range(neigh.shape[1]):
                v = neigh[u, jn]
                ru = route_of[u]
                pu = pos_of[u]
                rv = route_of[v]
                pv = pos_of[v]
                if pv == 0 or R[rv, pv] != v:  # v is in no route (left out)
                    continue
                if not allow_inter and ru != rv:
                    continue
                done = False
                # --- relocate segments starting at u, to after v or before v
                for L in range(1, 4 if moves_on & RELOCATE else 1):
                    if pu + L - 1 > size[ru]:
                        break
                    s0 = R[ru, pu]
                    se = R[ru, pu + L - 1]
                    a0 = R[ru, pu - 1]
                    b0 = R[ru, pu + L]
                    if ru == rv and pu <= pv < pu + L:
                        break
                    gain = D[a0, s0] + D[se, b0] - D[a0, b0]
                    seg_load = pre_load[ru, pu + L - 1] - pre_load[ru, pu - 1]
                    seg_w = pre_w[ru, pu + L - 1] - pre_w[ru, pu - 1]
                    seg_len = pre_len[ru, pu + L - 1] - pre_len[ru, pu]  # inside the segment
                    for side in range(2):
                        pa = pv if side == 0 else pv - 1
                        if ru == rv and (pa == pu - 1 or pa == pu + L - 1):
                            continue
                        a = R[rv, pa]
                        b = R[rv, pa + 1]
                        for rev in range(2):
                            if rev == 0:
                                add = D[a, s0] + D[se, b] - D[a, b]
                            else:
                                if L == 1:
                                    continue
                                add = D[a, se] + D[s0, b] - D[a, b]
                            delta = add - gain
                            if delta > -EPS:
                                continue
                            if ru != rv:
                                if load[rv] + seg_load > cap_data:
                                    continue
                                if length[rv] + add + seg_len + wsum[rv] + seg_w > cap_len:
                                    continue
                            _relocate_apply(ru, pu, L, rev == 1, rv, pa, R, size, buf)
                            rebuild(ru, R, size, route_of, pos_of, load, wsum, length,
                                    pre_len, pre_load, pre_w, D, demand, w)
                            if rv != ru:
                                rebuild(rv, R, size, route_of, pos_of, load, wsum, length,
                                        pre_len, pre_load, pre_w, D, demand, w)
                            done = True
                            break
                        if done:
                            break
                    if done:
                        break
                if done:
                    moves += 1
                    improved = True
                    continue
                # --- swap u and v
                if moves_on & SWAP and not (ru == rv and (pv == pu + 1 or pv == pu - 1)):
                    ua = R[ru, pu - 1]
                    ub = R[ru, pu + 1]
                    va = R[rv, pv - 1]
                    vb = R[rv, pv + 1]
                    du = D[ua, v] + D[v, ub] - D[ua, u] - D[u, ub]
                    dv = D[va, u] + D[u, vb] - D[va, v] - D[v, vb]
                    if du + dv < -EPS:
                        ok = True
                        if ru != rv:
                            dl = demand[v] - demand[u]
                            dw = w[v] - w[u]
                            over_data = load[ru] + dl > cap_data or load[rv] - dl > cap_data
                            over_len = (length[ru] + du + wsum[ru] + dw > cap_len
                                        or length[rv] + dv + wsum[rv] - dw > cap_len)
                            ok = not (over_data or over_len)
                        if ok:
                            R[ru, pu] = v
                            R[rv, pv] = u
                            rebuild(ru, R, size, route_of, pos_of, load, wsum, length,
                                    pre_len, pre_load, pre_w, D, demand, w)
                            if rv != ru:
                                rebuild(rv, R, size, route_of, pos_of, load, wsum, length,
                                        pre_len, pre_load, pre_w, D, demand, w)
                            moves += 1
                            improved = True
                            continue
                if ru == rv:
                    if not moves_on & TWO_OPT:
                        continue
                    # --- 2-opt: create edge (u, v)
                    i = pu
                    j = pv
                    if i > j:
                        i, j = j, i
                    # variant 1: edges (R[i],R[i+1]),(R[j],R[j+1]) -> (R[i],R[j]),(R[i+1],R[j+1])
                    x = R[ru, i]
                    xn = R[ru, i + 1]
                    y = R[ru, j]
                    yn = R[ru, j + 1]
                    d1 = D[x, y] + D[xn, yn] - D[x, xn] - D[y, yn]
                    # variant 2: edges (R[i-1],R[i]),(R[j-1],R[j]) -> (R[i-1],R[j-1]),(R[i],R[j])
                    xp = R[ru, i - 1]
                    yp = R[ru, j - 1]
                    d2 = D[xp, yp] + D[x, y] - D[xp, x] - D[yp, y]
                    if d1 < -EPS and d1 <= d2 and j > i + 1:
                        _reverse(ru, i + 1, j, R)
                    elif d2 < -EPS and j > i + 1:
                        _reverse(ru, i, j - 1, R)
                    else:
                        continue
                    rebuild(ru, R, size, route_of, pos_of, load, wsum, length, pre_len,
                            pre_load, pre_w, D, demand, w)
                    moves += 1
                    improved = True
                    continue
                # --- 2-opt* between ru and rv, creating edge (u, v)
                if not moves_on & TWO_OPT_STAR:
                    continue
                best = -EPS
                kind = -1
                # (a) tails swap after pu and pv-1: r1 = A(..u) + (v..), r2 = C(..pv-1) + (u+1..)
                un = R[ru, pu + 1]
                vp = R[rv, pv - 1]
                dlt = D[u, v] + D[vp, un] - D[u, un] - D[vp, v]
                if dlt < best:
                    l1 = pre_len[ru, pu] + D[u, v] + (length[rv] - pre_len[rv, pv])
                    l2 = pre_len[rv, pv - 1] + D[vp, un] + (length[ru] - pre_len[ru, pu + 1])
                    c1 = pre_load[ru, pu] + load[rv] - pre_load[rv, pv - 1]
                    c2 = pre_load[rv, pv - 1] + load[ru] - pre_load[ru, pu]
                    w1 = pre_w[ru, pu] + wsum[rv] - pre_w[rv, pv - 1]
                    w2 = pre_w[rv, pv - 1] + wsum[ru] - pre_w[ru, pu]
                    if c1 <= cap_data and c2 <= cap_data and l1 + w1 <= cap_len and \
                            l2 + w2 <= cap_len:
                        best = dlt
                        kind = 0
                # (a') the mirror: r2 = C(..v) + (u..), r1 = A(..pu-1) + (v+1..)
                up = R[ru, pu - 1]
                vn = R[rv, pv + 1]
                dlt = D[v, u] + D[up, vn] - D[up, u] - D[v, vn]
                if dlt < best:
                    l1 = pre_len[ru, pu - 1] + D[up, vn] + (length[rv] - pre_len[rv, pv + 1])
                    l2 = pre_len[rv, pv] + D[v, u] + (length[ru] - pre_len[ru, pu])
                    c1 = pre_load[ru, pu - 1] + load[rv] - pre_load[rv, pv]
                    c2 = pre_load[rv, pv] + load[ru] - pre_load[ru, pu - 1]
                    w1 = pre_w[ru, pu - 1] + wsum[rv] - pre_w[rv, pv]
                    w2 = pre_w[rv, pv] + wsum[ru] - pre_w[ru, pu - 1]
                    if c1 <= cap_data and c2 <= cap_data and l1 + w1 <= cap_len and \
                            l2 + w2 <= cap_len:
                        best = dlt
                        kind = 1
                # (b) reversed: A(..u) + rev(C(..v)), rev(B(u+1..)) + E(v+1..)
                dlt = D[u, v] + D[un, vn] - D[u, un] - D[v, vn]
                if dlt < best:
                    l1 = pre_len[ru, pu] + D[u, v] + pre_len[rv, pv]
                    l2 = (length[ru] - pre_len[ru, pu + 1]) + D[un, vn] + \
                        (length[rv] - pre_len[rv, pv + 1])
                    c1 = pre_load[ru, pu] + pre_load[rv, pv]
                    c2 = load[ru] + load[rv] - c1
                    w1 = pre_w[ru, pu] + pre_w[rv, pv]
                    w2 = wsum[ru] + wsum[rv] - w1
                    if c1 <= cap_data and c2 <= cap_data and l1 + w1 <= cap_len and \
                            l2 + w2 <= cap_len:
                        best = dlt
                        kind = 2
                # (b') reversed mirror: A(..u-1) + rev(C(..v-1)), rev(B(u..)) + E(v..)
                dlt = D[up, vp] + D[u, v] - D[up, u] - D[vp, v]
                if dlt < best:
                    l1 = pre_len[ru, pu - 1] + D[up, vp] + pre_len[rv, pv - 1]
                    l2 = (length[ru] - pre_len[ru, pu]) + D[u, v] + \
                        (length[rv] - pre_len[rv, pv])
                    c1 = pre_load[ru, pu - 1] + pre_load[rv, pv - 1]
                    c2 = load[ru] + load[rv] - c1
                    w1 = pre_w[ru, pu - 1] + pre_w[rv, pv - 1]
                    w2 = wsum[ru] + wsum[rv] - w1
                    if c1 <= cap_data and c2 <= cap_data and l1 + w1 <= cap_len and \
                            l2 + w2 <= cap_len:
                        best = dlt
                        kind = 3
                if kind < 0:
                    continue
                if kind == 0:
                    _two_opt_star_apply(ru, pu, rv, pv - 1, False, R, size, buf)
                elif kind == 1:
                    _two_opt_star_apply(ru, pu - 1, rv, pv, False, R, size, buf)
                elif kind == 2:
                    _two_opt_star_apply(ru, pu, rv, pv, True, R, size, buf)
                else:
                    _two_opt_star_apply(ru, pu - 1, rv, pv - 1, True, R, size, buf)
                rebuild(ru, R, size, route_of, pos_of, load, wsum, length, pre_len,
                        pre_load, pre_w, D, demand, w)
                rebuild(rv, R, size, route_of, pos_of, load, wsum, length, pre_len,
                        pre_load, pre_w, D, demand, w)
                moves += 1
                improved = True
    return moves


@njit(cache=True, nogil=True)
def total_length(R, size, n_routes, D):
    t = 0.0
    for r in range(n_routes):
        for p in range(size[r] + 1):
            t += D[R[r, p], R[r, p + 1]]
    return t


@njit(cache=True, nogil=True)
def _route_stats(r, R, size, D, demand, w):
    ln = 0.0
    ld = 0.0
    ws = 0.0
    for p in range(size[r] + 1):
        ln += D[R[r, p], R[r, p + 1]]
        ld += demand[R[r, p + 1]]
        ws += w[R[r, p + 1]]
    return ln, ld, ws


@njit(cache=True, nogil=True)
def ruin_recreate(R, size, n_routes, D, demand, w, cap_data, cap_len, neigh_full, routed,
                  n_remove, blink, leave_out=False):
    """Remove a seed customer (drawn from `routed`, the hover points the search may route)
    and its nearest neighbours, reinsert greedily (cheapest feasible position, with a small
    chance to skip a position). Returns the number of customers that found no room: without
    `leave_out` the first such one ends the call (R is then unusable); with it, the
    customers of `routed` not in any route are tried too, and those without room stay out."""
    n = D.shape[0]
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
        m = 0
        for p in range(1, size[r] + 1):
            c = R[r, p]
            if not is_removed[c]:
                m += 1
                R[r, m] = c
        R[r, m + 1] = 0
        size[r] = m
    if leave_out:  # the customers left out so far get another try
        in_route = np.zeros(n, np.bool_)
        for r in range(n_routes):
            for p in range(1, size[r] + 1):
                in_route[R[r, p]] = True
        for c in routed:
            if not in_route[c] and not is_removed[c]:
                removed[k] = c
                is_removed[c] = True
                k += 1
    lens = np.zeros(n_routes)
    loads = np.zeros(n_routes)
    ws = np.zeros(n_routes)
    for r in range(n_routes):
        lens[r], loads[r], ws[r] = _route_stats(r, R, size, D, demand, w)
    np.random.shuffle(removed[:k])
    out = 0
    for i in range(k):
        c = removed[i]
        best = np.inf
        br = -1
        bp = -1
        for r in range(n_routes):
            if loads[r] + demand[c] > cap_data:
                continue
            room = cap_len - lens[r] - ws[r] - w[c]
            for p in range(size[r] + 1):
                a = R[r, p]
                b = R[r, p + 1]
                add = D[a, c] + D[c, b] - D[a, b]
                if add < best and add <= room and np.random.random() >= blink:
                    best = add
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
        lens[br] += best
        loads[br] += demand[c]
        ws[br] += w[c]
    return out


@njit(cache=True, nogil=True)
def seed_rng(seed):
    np.random.seed(seed)


@njit(cache=True, nogil=True)
def ils(R, size, n_routes, D, demand, w, cap_data, cap_len, neigh, neigh_full, routed,
        iterations, temperature0, temperature1, remove_min, remove_max, allow_inter,
        out_penalty=0.0):
    """Iterated local search from (R, size) for a number of iterations; simulated-annealing
    acceptance with the temperature falling linearly from temperature0 to temperature1
    (in metres). With out_penalty > 0 customers of `routed` may be left out, each costing
    out_penalty metres. Returns (best R, best size, best cost); R, size hold the current
    one."""
    leave_out = out_penalty > 0
    cur = total_length(R, size, n_routes, D) + out_penalty * (routed.shape[0] - size.sum())
    best_R = R.copy()
    best_size = size.copy()
    best = cur
    cand_R = R.copy()
    cand_size = size.copy()
    order = routed.copy()
    for it in range(iterations):
        frac = it / max(iterations, 1)
        temp = temperature0 + (temperature1 - temperature0) * frac
        cand_R[:, :] = R
        cand_size[:] = size
        n_remove = np.random.randint(remove_min, remove_max + 1)
        out = ruin_recreate(cand_R, cand_size, n_routes, D, demand, w, cap_data, cap_len,
                            neigh_full, routed, n_remove, 0.01, leave_out)
        if out > 0 and not leave_out:
            continue
        np.random.shuffle(order)
        local_search(cand_R, cand_size, n_routes, D, demand, w, cap_data, cap_len, neigh,
                     order, allow_inter)
        val = total_length(cand_R, cand_size, n_routes, D) + out_penalty * out
        if val < cur - EPS or (temp > 0 and np.random.random() < np.exp(-(val - cur) / temp)):
            R[:, :] = cand_R
            size[:] = cand_size
            cur = val
            if val < best - EPS:
                best = val
                best_R[:, :] = cand_R
                best_size[:] = cand_size
    return best_R, best_size, best
