"""The iterated local search as one numba kernel that keeps its route state between
iterations, so that an iteration costs what it changes, not the size of the plan.

An iteration ruins a few neighbouring hover points, reinserts each at its cheapest fitting
place next to one of its neighbours, and descends; only the pairs (u, v) that may have
changed since u was last tested are tried (on two routes: a route's `modified` stamp
against the node's `tested` stamp, as PyVRP's local search does; on one route: the
`linked` stamps of the hover points the moves read). The rows an iteration touches are
logged first, so a rejected candidate costs the restoring of those rows, not a copy of the
plan. See `_moves` for the arrays and the cost. `descend_queued` from a fresh state
(`new_search`, every node queued) is also the full descent of the starts (`search.descend`):
one descent compiled, not two. numba's cache of this file embeds the inlined moves but is
not invalidated when only `_moves.py` changes: edit this file too (or clear the cache) when
a move changes.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ._moves import (
    EPS,
    HOVER,
    LENGTH,
    LOAD,
    POS,
    ROUTE,
    data_cap,
    hover,
    len_cap,
    new_state,
    over_price,
    rebuild,
    relocate,
    swap,
    two_opt,
    two_opt_star,
    type_of,
)

# The search's state between kernel calls, one tuple of arrays (see `new_search`; with
# directed legs also `back`, passed beside it):
#   place, totals, prefix, buf: the route state of `_moves`
#   cost (m,): each row's cost; stamps (6 n + m + 1,): tested[u] for nodes, modified[r]
#   for rows, linked[x] (when x's predecessor or successor last changed), x's predecessor
#   and successor then, a mask per node (`descend_queued`), its row's type and depot
#   then, the clock (see `_linked`);
#   save_R (m, k), save_size (m,): the
#   logged rows;
#   logged (2 m + 1,): the log's rows in order, their count, then a flag per row;
#   sums (2,): total cost, hover points in routes; queue (2 n + 2,): the nodes to test
#   (a ring), a flag per node, the ring's head and length


@njit(cache=True, nogil=True)
def new_search(R, size, rtype, D, demand, w, scale, exc, back):
    """The state of a search from (R, size); every row counts as modified (the first
    descent tries every pair). back: room for the backward legs' prefix sums when D is
    not symmetric, else None (see `_moves`)."""
    n_types = 0 if rtype is None else exc.shape[0]
    place, totals, prefix, buf = new_state(R, D.shape[0], n_types)
    m = R.shape[0]
    cost = np.zeros(m)
    stamps = np.zeros(6 * D.shape[0] + m + 1, np.int64)
    sums = np.zeros(2)
    stamps[-1] = 1
    for r in range(m):
        rebuild(r, R, size, rtype, place, totals, prefix, D, demand, w, exc, back)
        cost[r] = row_cost(r, size, rtype, totals, prefix, scale, exc)
        sums[0] += cost[r]
        sums[1] += size[r]
        stamps[D.shape[0] + r] = 1
        relink(r, R, size, rtype, stamps, D.shape[0], False)
        for p in range(1, size[r] + 1):  # every pair is tested first
            stamps[D.shape[0] + m + R[r, p]] = 1
    n = D.shape[0]
    queue = np.zeros(2 * n + 2, np.int64)
    for r in range(m):
        for p in range(1, size[r] + 1):
            enqueue(R[r, p], queue, n)
    return (
        place,
        totals,
        prefix,
        buf,
        cost,
        stamps,
        np.zeros_like(R),
        np.zeros(m, np.int64),
        np.zeros(2 * m + 1, np.int64),
        sums,
        queue,
    )


@njit(cache=True, nogil=True, _nrt=False)
def enqueue(u, queue, n):
    """Put node u at the back of the queue of nodes to test, unless it is there."""
    if queue[n + u] != 0:
        return
    queue[n + u] = 1
    queue[(queue[2 * n] + queue[2 * n + 1]) % n] = u
    queue[2 * n + 1] += 1


@njit(cache=True, nogil=True, _nrt=False)
def dequeue(queue, n):
    u = queue[queue[2 * n]]
    queue[2 * n] = (queue[2 * n] + 1) % n
    queue[2 * n + 1] -= 1
    queue[n + u] = 0
    return u


@njit(cache=True, nogil=True, _nrt=False)
def clear_queue(queue, n):
    while queue[2 * n + 1] > 0:
        dequeue(queue, n)


@njit(cache=True, nogil=True, _nrt=False)
def enqueue_row(r, R, size, queue, rev_ptr, rev_idx):
    """Row r changed: its hover points and every node with one of them among its
    neighbours have pairs to test again."""
    n = rev_ptr.shape[0] - 1
    for p in range(1, size[r] + 1):
        x = R[r, p]
        enqueue(x, queue, n)
        for i in range(rev_ptr[x], rev_ptr[x + 1]):
            enqueue(rev_idx[i], queue, n)


@njit(cache=True, nogil=True, _nrt=False)
def relink(r, R, size, rtype, stamps, n, stamp):
    """Note row r's links: each hover point's predecessor and successor, and its row's
    type and depot; with stamp, a point whose links or row kind changed is stamped
    linked now."""
    m = size.shape[0]
    base = n + m
    kinds = 5 * n + m
    kind = 0 if rtype is None else rtype[r] * n + R[r, 0]
    for p in range(1, size[r] + 1):
        x = R[r, p]
        a = R[r, p - 1]
        b = R[r, p + 1]
        if stamps[base + n + x] != a or stamps[base + 2 * n + x] != b or stamps[kinds + x] != kind:
            stamps[base + n + x] = a
            stamps[base + 2 * n + x] = b
            stamps[kinds + x] = kind
            if stamp:
                stamps[base + x] = stamps[-1]


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _linked(x, stamps, n, m):
    """When node x's predecessor, successor or row kind last changed (a depot's stays 0)."""
    return stamps[n + m + x]


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _note_refused(stamps, at, jn, refused):
    """Set (refused) or clear bit jn of the mask stamps[at]."""
    if refused:
        stamps[at] |= 1 << jn
    else:
        stamps[at] &= ~(1 << jn)


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _links_since(u, v, R, size, place, stamps, n, m):
    """The latest stamp of what a move of pair (u, v) reads on u's route and v's: the links
    of u, of its next two hover points (u's segments) and of v (`_linked`)."""
    ru = place[ROUTE, u]
    pu = place[POS, u]
    return max(
        _linked(u, stamps, n, m),
        _linked(v, stamps, n, m),
        _linked(R[ru, pu + 1], stamps, n, m),
        _linked(R[ru, min(pu + 2, size[ru] + 1)], stamps, n, m),
    )


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def row_cost(r, size, rtype, totals, prefix, scale, exc):
    """Row r's cost from its built state: its length with one type, else scale * length
    plus its hover points' excess cost."""
    if rtype is None:
        return totals[LENGTH, r]
    n_types = exc.shape[0]
    return scale[rtype[r]] * totals[LENGTH, r] + prefix[3 + n_types + rtype[r], r, size[r] + 1]


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def in_route(c, R, size, place):
    r = place[ROUTE, c]
    p = place[POS, c]
    return 0 < p <= size[r] and R[r, p] == c


@njit(cache=True, nogil=True, _nrt=False)
def log_row(r, R, size, save_R, save_size, logged):
    """Keep row r as it is (once per iteration) so that a rejection can restore it."""
    m = size.shape[0]
    if logged[m + 1 + r] != 0:
        return
    logged[m + 1 + r] = 1
    logged[logged[m]] = r
    logged[m] += 1
    for p in range(size[r] + 2):
        save_R[r, p] = R[r, p]
    save_size[r] = size[r]


@njit(cache=True, nogil=True, _nrt=False)
def refresh(
    r,
    R,
    size,
    rtype,
    place,
    totals,
    prefix,
    cost,
    stamps,
    sums,
    queue,
    rev_ptr,
    rev_idx,
    D,
    demand,
    w,
    scale,
    exc,
    n_nodes,
    back,
):
    """Row r changed: rebuild its state, its cost and the sums; stamp it modified and queue
    the nodes with pairs to test again."""
    rebuild(r, R, size, rtype, place, totals, prefix, D, demand, w, exc, back)
    new = row_cost(r, size, rtype, totals, prefix, scale, exc)
    sums[0] += new - cost[r]
    cost[r] = new
    stamps[-1] += 1
    stamps[n_nodes + r] = stamps[-1]
    relink(r, R, size, rtype, stamps, n_nodes, True)
    enqueue_row(r, R, size, queue, rev_ptr, rev_idx)


@njit(cache=True, nogil=True, _nrt=False)
def restore(
    R,
    size,
    rtype,
    place,
    totals,
    prefix,
    cost,
    stamps,
    save_R,
    save_size,
    logged,
    D,
    demand,
    w,
    scale,
    exc,
    back,
):
    """Put the logged rows back as they were and empty the log. The stamps stay: the
    plan is again the local optimum it was, so no pair needs a new test (the links are
    noted again without a stamp)."""
    m = size.shape[0]
    for i in range(logged[m]):
        r = logged[i]
        for p in range(save_size[r] + 2):
            R[r, p] = save_R[r, p]
        size[r] = save_size[r]
        rebuild(r, R, size, rtype, place, totals, prefix, D, demand, w, exc, back)
        cost[r] = row_cost(r, size, rtype, totals, prefix, scale, exc)
        relink(r, R, size, rtype, stamps, D.shape[0], False)
        logged[m + 1 + r] = 0
    logged[m] = 0


@njit(cache=True, nogil=True, _nrt=False)
def forget(logged, m):
    """Accept the iteration: the logged rows are the new current plan."""
    for i in range(logged[m]):
        logged[m + 1 + logged[i]] = 0
    logged[m] = 0


@njit(cache=True, nogil=True, _nrt=False)
def descend_queued(
    R,
    size,
    rtype,
    place,
    totals,
    prefix,
    buf,
    cost,
    stamps,
    save_R,
    save_size,
    logged,
    sums,
    queue,
    rev_ptr,
    rev_idx,
    D,
    demand,
    w,
    cap,
    scale,
    exc,
    neigh,
    back,
    pen,
):
    """First-improvement descent over the queued nodes u (until the queue is empty) and
    the pairs (u, v) that may have changed since u was last tested: on two routes, when
    either route changed; on one route, when a link of u, of the next two hover points
    (u's segments) or of v changed (a move inside a route depends on those links only:
    its length change, and it fits when it shortens the route; with directed legs a
    2-opt's also depends on the stretch it reverses: then when u's route changed). Every
    row a move may change is logged first. pen: None, or the price of being over the caps
    (the penalised search, see `_moves.relocate`). Returns moves applied."""
    n = D.shape[0]
    m = size.shape[0]
    moves = 0
    # legs the same both ways, capped: a move between two routes changes the cost by what
    # the links of u, its next two and v and their rows' types give (a 2-opt* between
    # rows of two types or depots refuses: it reads whole tails), so a pair whose last
    # test made no move and refused none (its bit clear in u's mask) needs no new test
    # while those links and rows' kinds stay (`_moves.REFUSED`)
    by_links = back is None and pen is None and neigh.shape[1] <= 63
    masks = 4 * n + m  # stamps[masks + u]: bit jn set when pair (u, neigh[u, jn]) refused one
    while queue[2 * n + 1] > 0:
        u = dequeue(queue, n)
        if not in_route(u, R, size, place):
            continue
        since = stamps[u]
        stamps[u] = stamps[-1]
        for jn in range(neigh.shape[1]):
            v = neigh[u, jn]
            ru = place[ROUTE, u]
            rv = place[ROUTE, v]
            if ru != rv:
                if stamps[n + ru] <= since and stamps[n + rv] <= since:
                    continue
                if (
                    by_links
                    and (stamps[masks + u] >> jn) & 1 == 0
                    and _links_since(u, v, R, size, place, stamps, n, m) <= since
                ):
                    continue
            elif back is not None:
                if stamps[n + ru] <= since:
                    continue
            elif _links_since(u, v, R, size, place, stamps, n, m) <= since:
                continue
            if not in_route(v, R, size, place):
                continue
            log_row(ru, R, size, save_R, save_size, logged)
            log_row(rv, R, size, save_R, save_size, logged)
            delta = relocate(
                u, v, R, size, rtype, place, totals, prefix, buf, D, w, cap, scale, exc, back, pen
            )
            refused = delta > 0.0
            if delta >= 0.0:
                delta = swap(u, v, R, rtype, place, totals, D, demand, w, cap, scale, exc, pen)
                refused = refused or delta > 0.0
            if delta >= 0.0 and ru == rv:
                delta = two_opt(u, v, R, rtype, place, prefix, D, scale, back)
            if delta >= 0.0 and ru != rv:
                delta = two_opt_star(
                    u,
                    v,
                    R,
                    size,
                    rtype,
                    place,
                    totals,
                    prefix,
                    buf,
                    D,
                    w,
                    cap,
                    scale,
                    exc,
                    back,
                    pen,
                )
                refused = refused or delta > 0.0
            if by_links and ru != rv:
                _note_refused(stamps, masks + u, jn, refused)
            if delta >= 0.0:
                continue
            refresh(
                ru,
                R,
                size,
                rtype,
                place,
                totals,
                prefix,
                cost,
                stamps,
                sums,
                queue,
                rev_ptr,
                rev_idx,
                D,
                demand,
                w,
                scale,
                exc,
                n,
                back,
            )
            if rv != ru:
                refresh(
                    rv,
                    R,
                    size,
                    rtype,
                    place,
                    totals,
                    prefix,
                    cost,
                    stamps,
                    sums,
                    queue,
                    rev_ptr,
                    rev_idx,
                    D,
                    demand,
                    w,
                    scale,
                    exc,
                    n,
                    back,
                )
            moves += 1
    return moves


@njit(cache=True, nogil=True, _nrt=False)
def _fits(t, rtype, r, c, add, totals, demand, w, cap):
    return totals[LOAD, r] + demand[c] <= data_cap(cap, rtype, t) and totals[
        LENGTH, r
    ] + add + totals[HOVER, r] + hover(w, rtype, t, c) <= len_cap(cap, rtype, t)


@njit(cache=True, nogil=True, _nrt=False)
def _insert_price(t, rtype, r, c, add, totals, demand, w, cap, pen):
    """How row r's over_price changes when c goes in at `add` more metres."""
    load = totals[LOAD, r]
    energy = totals[LENGTH, r] + totals[HOVER, r]
    return over_price(
        load + demand[c], energy + add + hover(w, rtype, t, c), cap, rtype, t, pen
    ) - over_price(load, energy, cap, rtype, t, pen)


@njit(cache=True, nogil=True, _nrt=False)
def plan_price(size, rtype, totals, cap, pen):
    """The plan's over_price summed over its rows (0.0 when every row fits)."""
    price = 0.0
    for r in range(size.shape[0]):
        if size[r] > 0:
            price += over_price(
                totals[LOAD, r],
                totals[LENGTH, r] + totals[HOVER, r],
                cap,
                rtype,
                type_of(rtype, r),
                pen,
            )
    return price


@njit(cache=True, nogil=True, _nrt=False)
def _insert_cost(r, p, c, R, rtype, D, scale, exc):
    """(cost, length) of putting c after position p of row r."""
    a = R[r, p]
    b = R[r, p + 1]
    add = D[a, c] + D[c, b] - D[a, b]
    if rtype is None:
        return add, add
    t = rtype[r]
    return scale[t] * add + exc[t, c], add


@njit(cache=True, nogil=True)
def insert_near(c, R, size, rtype, place, totals, D, demand, w, cap, scale, exc, neigh, blink, pen):
    """The cheapest fitting place for c next to one of its neighbours (before or after) or
    in an empty row (each empty row of a fleet, the first with one type); every place of
    every row when none of those fits. pen given: every place fits, its cost then includes
    how the row's over_price changes. A place is skipped with chance `blink`. Returns
    (row, position after which c goes) or (-1, -1)."""
    best = np.inf
    br = -1
    bp = -1
    m = size.shape[0]
    for jn in range(neigh.shape[1]):
        v = neigh[c, jn]
        if not in_route(v, R, size, place):
            continue
        r = place[ROUTE, v]
        t = type_of(rtype, r)
        for p in (place[POS, v] - 1, place[POS, v]):
            cost, add = _insert_cost(r, p, c, R, rtype, D, scale, exc)
            if pen is not None:
                cost += _insert_price(t, rtype, r, c, add, totals, demand, w, cap, pen)
            if (
                cost < best
                and (pen is not None or _fits(t, rtype, r, c, add, totals, demand, w, cap))
                and np.random.random() >= blink
            ):
                best, br, bp = cost, r, p
    for r in range(m):
        if size[r] != 0:
            continue
        cost, add = _insert_cost(r, 0, c, R, rtype, D, scale, exc)
        if pen is not None:
            cost += _insert_price(type_of(rtype, r), rtype, r, c, add, totals, demand, w, cap, pen)
        if cost < best and (
            pen is not None or _fits(type_of(rtype, r), rtype, r, c, add, totals, demand, w, cap)
        ):
            best, br, bp = cost, r, 0
        if rtype is None:
            break
    if br >= 0:
        return br, bp
    for r in range(m):
        t = type_of(rtype, r)
        for p in range(size[r] + 1):
            cost, add = _insert_cost(r, p, c, R, rtype, D, scale, exc)
            if pen is not None:
                cost += _insert_price(t, rtype, r, c, add, totals, demand, w, cap, pen)
            if cost < best and (
                pen is not None or _fits(t, rtype, r, c, add, totals, demand, w, cap)
            ):
                best, br, bp = cost, r, p
    return br, bp


@njit(cache=True, nogil=True, _nrt=False)
def close_up(
    is_removed,
    R,
    size,
    rtype,
    place,
    totals,
    prefix,
    cost,
    stamps,
    logged,
    sums,
    queue,
    rev_ptr,
    rev_idx,
    D,
    demand,
    w,
    scale,
    exc,
    back,
):
    """The logged rows (those that held a removed hover point) close up without them."""
    m = size.shape[0]
    for i in range(logged[m]):
        r = logged[i]
        end = R[r, size[r] + 1]
        kept = 0
        for p in range(1, size[r] + 1):
            if not is_removed[R[r, p]]:
                kept += 1
                R[r, kept] = R[r, p]
        R[r, kept + 1] = end
        sums[1] -= size[r] - kept
        size[r] = kept
        refresh(
            r,
            R,
            size,
            rtype,
            place,
            totals,
            prefix,
            cost,
            stamps,
            sums,
            queue,
            rev_ptr,
            rev_idx,
            D,
            demand,
            w,
            scale,
            exc,
            D.shape[0],
            back,
        )


@njit(cache=True, nogil=True)
def perturb(
    R,
    size,
    rtype,
    place,
    totals,
    prefix,
    cost,
    stamps,
    save_R,
    save_size,
    logged,
    sums,
    queue,
    rev_ptr,
    rev_idx,
    D,
    demand,
    w,
    cap,
    scale,
    exc,
    neigh,
    neigh_full,
    routed,
    n_remove,
    blink,
    leave_out,
    back,
    pen,
):
    """Ruin a seed hover point and its nearest neighbours (with leave_out, those in no
    route get another try too), then recreate them one by one in random order, each at
    its cheapest place near a neighbour (`insert_near`). Returns how many found no room;
    without leave_out the first such one ends the call (the caller restores the plan)."""
    n = D.shape[0]
    seed = routed[np.random.randint(0, routed.shape[0])]
    removed = np.empty(n_remove + (routed.shape[0] if leave_out else 0), np.int64)
    is_removed = np.zeros(n, np.bool_)
    k = 0
    for j in range(-1, neigh_full.shape[1]):
        if k >= n_remove:
            break
        c = seed if j < 0 else neigh_full[seed, j]
        if is_removed[c]:  # restricted neighbour lists repeat entries
            continue
        is_removed[c] = True
        removed[k] = c
        k += 1
        if in_route(c, R, size, place):
            log_row(place[ROUTE, c], R, size, save_R, save_size, logged)
    close_up(
        is_removed,
        R,
        size,
        rtype,
        place,
        totals,
        prefix,
        cost,
        stamps,
        logged,
        sums,
        queue,
        rev_ptr,
        rev_idx,
        D,
        demand,
        w,
        scale,
        exc,
        back,
    )
    if leave_out:
        for c in routed:
            if not is_removed[c] and not in_route(c, R, size, place):
                is_removed[c] = True
                removed[k] = c
                k += 1
    np.random.shuffle(removed[:k])
    out = 0
    for i in range(k):
        c = removed[i]
        r, p = insert_near(
            c, R, size, rtype, place, totals, D, demand, w, cap, scale, exc, neigh, blink, pen
        )
        if r < 0:
            out += 1
            if not leave_out:
                return out
            continue
        log_row(r, R, size, save_R, save_size, logged)
        for q in range(size[r] + 1, p, -1):
            R[r, q + 1] = R[r, q]
        R[r, p + 1] = c
        size[r] += 1
        sums[1] += 1
        refresh(
            r,
            R,
            size,
            rtype,
            place,
            totals,
            prefix,
            cost,
            stamps,
            sums,
            queue,
            rev_ptr,
            rev_idx,
            D,
            demand,
            w,
            scale,
            exc,
            n,
            back,
        )
    return out


@njit(cache=True, nogil=True)
def copy_rows(src_R, src_size, dst_R, dst_size):
    for r in range(src_size.shape[0]):
        for p in range(src_size[r] + 2):
            dst_R[r, p] = src_R[r, p]
        dst_size[r] = src_size[r]


@njit(cache=True, nogil=True)
def undo(R, size, rtype, state, D, demand, w, scale, exc, before0, before1, back, tested_from):
    """Reject the iteration: the logged rows back as they were, the sums as before it.
    Every node tested since stamp tested_from has its pairs tested again when a route
    changes, whatever its links: their masks (`descend_queued`) were set on the plan
    rejected."""
    place, totals, prefix, _, cost, stamps, save_R, save_size, logged, sums, _ = state
    masks = 4 * D.shape[0] + size.shape[0]
    for x in range(D.shape[0]):
        if stamps[x] >= tested_from:
            stamps[masks + x] = -1
    restore(
        R,
        size,
        rtype,
        place,
        totals,
        prefix,
        cost,
        stamps,
        save_R,
        save_size,
        logged,
        D,
        demand,
        w,
        scale,
        exc,
        back,
    )
    sums[0] = before0
    sums[1] = before1


@njit(cache=True, nogil=True)
def ils(
    R,
    size,
    rtype,
    state,
    best_R,
    best_size,
    best,
    D,
    demand,
    w,
    cap,
    scale,
    exc,
    neigh,
    neigh_full,
    rev_ptr,
    rev_idx,
    routed,
    iterations,
    temperature0,
    temperature1,
    remove_min,
    remove_max,
    blink,
    out_penalty,
    back,
    pen,
):
    """`iterations` of the iterated local search from the current plan (R, size) and its
    `state` (`new_search`), simulated-annealing acceptance with the temperature falling
    linearly from temperature0 to temperature1 (metres). With out_penalty > 0 hover points
    of `routed` may stay out, each costing out_penalty metres. R, size, state hold the
    current plan after the call; best_R, best_size the best. Returns the best cost (given
    as `best`) and the iteration of this call (1..iterations) that last lowered it, 0 when
    no iteration did (the first descent may still have; the convergence stop counts from
    there). back: the backward legs' prefix sums when D is not symmetric, else None (see
    `_moves`). pen: None, or the price of being over the caps (`_moves.over_price`): the
    search then goes through plans over them at that price, and best (and best_R) is the
    best plan within them."""
    place, totals, prefix, buf, cost, stamps, save_R, save_size, logged, sums, queue = state
    n = D.shape[0]
    leave_out = out_penalty > 0
    n_routed = routed.shape[0]
    m = size.shape[0]
    # a new search's queue holds every node: its start is descended first
    descend_queued(
        R,
        size,
        rtype,
        place,
        totals,
        prefix,
        buf,
        cost,
        stamps,
        save_R,
        save_size,
        logged,
        sums,
        queue,
        rev_ptr,
        rev_idx,
        D,
        demand,
        w,
        cap,
        scale,
        exc,
        neigh,
        back,
        pen,
    )
    forget(logged, m)
    sums[0] = 0.0
    for r in range(size.shape[0]):  # no drift from the running sum between calls
        sums[0] += cost[r]
    cur = sums[0] + out_penalty * (n_routed - sums[1])
    improved_at = 0
    price = 0.0 if pen is None else plan_price(size, rtype, totals, cap, pen)
    if price == 0.0 and cur < best - EPS:
        best = cur
        copy_rows(R, size, best_R, best_size)
    cur += price
    for it in range(iterations):
        frac = it / max(iterations, 1)
        temp = temperature0 + (temperature1 - temperature0) * frac
        before0 = sums[0]
        before1 = sums[1]
        tested_from = stamps[-1]
        n_remove = np.random.randint(remove_min, remove_max + 1)
        out = perturb(
            R,
            size,
            rtype,
            place,
            totals,
            prefix,
            cost,
            stamps,
            save_R,
            save_size,
            logged,
            sums,
            queue,
            rev_ptr,
            rev_idx,
            D,
            demand,
            w,
            cap,
            scale,
            exc,
            neigh,
            neigh_full,
            routed,
            n_remove,
            blink,
            leave_out,
            back,
            pen,
        )
        if out > 0 and not leave_out:
            clear_queue(queue, n)
            undo(
                R, size, rtype, state, D, demand, w, scale, exc, before0, before1, back, tested_from
            )
            continue
        descend_queued(
            R,
            size,
            rtype,
            place,
            totals,
            prefix,
            buf,
            cost,
            stamps,
            save_R,
            save_size,
            logged,
            sums,
            queue,
            rev_ptr,
            rev_idx,
            D,
            demand,
            w,
            cap,
            scale,
            exc,
            neigh,
            back,
            pen,
        )
        val = sums[0] + out_penalty * (n_routed - sums[1])
        price = 0.0 if pen is None else plan_price(size, rtype, totals, cap, pen)
        priced = val + price
        if priced < cur - EPS or (temp > 0 and np.random.random() < np.exp(-(priced - cur) / temp)):
            forget(logged, m)
            cur = priced
            if price == 0.0 and val < best - EPS:
                best = val
                improved_at = it + 1
                copy_rows(R, size, best_R, best_size)
        else:
            undo(
                R, size, rtype, state, D, demand, w, scale, exc, before0, before1, back, tested_from
            )
    return best, improved_at
