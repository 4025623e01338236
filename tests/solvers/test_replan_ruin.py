"""The re-plan's ruin and recreate kernels (`replanning.ruin`) and the insertion they share
with the repair (`edits.best_in_route`): a place's order flag counted as `reordered`
counts it, insertion within battery and storage, the annealing never worse than where it
starts, every hover point on one route, the same result from the same seed."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from uavwpt.solvers.replanning import edits, ruin

ROUTES = 4  # two started (flying) routes, one planned, one new row


def search(seed: int, p: int) -> tuple:
    """The re-planner's arrays over p hover points (nodes 0..p-1), a depot (p) and two UAVs
    in flight (p + 1, p + 2): the first three rows hold the hover points of the previous
    plan's three routes with two of them swapped (so that most kept hover points are in
    their previous order), two routes are started; spare rows for new routes. (args of
    `edits` but dj)"""
    rng = np.random.default_rng(seed)
    xy = rng.uniform(0.0, 1000.0, (p + 3, 2))
    D = np.hypot(*(xy[:, None] - xy[None]).T)
    rows = ROUTES + p
    R = np.zeros((rows, p + 2), dtype=np.int64)
    size = np.zeros(rows, dtype=np.int64)
    prev = np.full(p, -1, dtype=np.int64)
    rank = np.zeros(p, dtype=np.int64)
    first = np.full(rows, -1, dtype=np.int64)
    before = rng.permutation(p)
    for r, route in enumerate(np.array_split(before, 3)):
        prev[route], rank[route] = r, np.arange(len(route))
        if len(route):
            first[r] = route[0]
    now = before.copy()
    a, b = rng.choice(p, 2, replace=False)
    now[a], now[b] = now[b], now[a]
    for r, (route, start) in enumerate(zip(np.array_split(now, 3), (p + 1, p + 2, p), strict=True)):
        R[r, 0], R[r, 1 : len(route) + 1], R[r, len(route) + 1] = start, route, p
        size[r] = len(route)
    active = np.zeros(rows, dtype=np.bool_)
    active[:3] = True
    started = np.zeros(rows, dtype=np.bool_)
    started[:2] = True
    fj = np.full(rows, 7.5)
    E = rng.uniform(0.0, 3000.0, (1, p))
    dmb = rng.uniform(0.2, 2.0, p)
    bat = np.full(rows, 1e7)
    sto = np.full(rows, float(dmb.sum()))
    return (
        R,
        size,
        D,
        fj,
        E,
        np.zeros(rows, np.int64),
        dmb,
        bat,
        sto,
        active,
        prev,
        rank,
        first,
        started,
    )


def types(p: int, spare: int) -> tuple:
    """One UAV type from the depot (node p), fresh packs, `spare` new routes."""
    return (
        np.array([p], dtype=np.int64),
        np.array([7.5]),
        np.array([1e7]),
        np.array([1e6]),
        np.array([spare], dtype=np.int64),
    )


def loads(args: tuple) -> tuple[np.ndarray, np.ndarray]:
    R, size, D, fj, E, rtype, dmb = args[:7]
    rows = range(R.shape[0])
    return (
        np.array([edits.route_energy(R, size, r, D, fj, E, rtype) for r in rows]),
        np.array([edits.route_data(R, size, r, dmb) for r in rows]),
    )


def on_routes(args: tuple) -> list[int]:
    R, size, active = args[0], args[1], args[9]
    return sorted(int(q) for r in range(R.shape[0]) if active[r] for q in R[r, 1 : size[r] + 1])


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    p=st.integers(3, 14),
    take=st.integers(0, 100),
    dj=st.sampled_from([50.0, 1e6]),  # 1e6: a place flagged wrongly is never the cheapest
)
def test_an_insertions_price_counts_the_order_flag_as_reordered_does(seed, p, take, dj):
    """best_in_route's cheapest place on each route is the cheapest of every place priced
    by putting the hover point there and asking `reordered` (started routes flag a kept
    hover point out of its previous order, or a next stop that is not the previous one)."""
    args = search(seed, p)
    R, size, D, fj, E, _, _, _, _, _, prev, rank, first, started = args
    src = take % 3
    i = 1 + take % max(1, int(size[src]))
    if size[src] == 0:
        return
    q = int(R[src, i])
    edits._shift_out(R, size, src, i)
    load_e, load_d = loads(args)
    for r in range(3):
        f0 = edits._flags(R, size, r, r, prev, rank, first, started)
        priced = []
        for j in range(size[r] + 1):
            u, v = R[r, j], R[r, j + 1]
            edits._shift_in(R, size, r, j, q)
            f1 = edits._flags(R, size, r, r, prev, rank, first, started)
            edits._shift_out(R, size, r, j + 1)
            de = fj[r] * (D[u, q] + D[q, v] - D[u, v]) + E[0, q]
            priced.append(de + (dj if prev[q] != r else 0.0) + dj * (f1 - f0))
        got_j, got = edits.best_in_route(
            q, r, *args[:9], args[9], load_e, load_d, prev, rank, first, started, dj, np.inf
        )
        assert got == pytest.approx(min(priced), rel=1e-12)
        assert priced[got_j] == pytest.approx(got, rel=1e-12)


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 10_000), p=st.integers(4, 14), dj=st.sampled_from([0.0, 400.0]))
def test_annealing_is_never_worse_and_keeps_every_hover_point(seed, p, dj):
    args = search(seed, p)
    R, size, D, fj, E, rtype, _, bat, sto, active, prev, rank, first, started = args
    before = ruin.objective(R, size, D, fj, E, rtype, active, prev, rank, first, started, dj)
    knobs = np.array([5e-2, 3e-4, 2, 6, 10], dtype=float)
    twin = tuple(a.copy() for a in args)
    ruin.anneal(*args, dj, 3, types(p, 2), 60, 7, 50, knobs)
    after = ruin.objective(R, size, D, fj, E, rtype, active, prev, rank, first, started, dj)
    assert after <= before + 1e-6
    assert on_routes(args) == list(range(p))
    load_e, load_d = loads(args)
    assert np.all(load_e[active] <= bat[active] * (1 + 1e-9))
    assert np.all(load_d[active] <= sto[active] * (1 + 1e-9))
    assert sum(active[3:]) <= 2  # new routes within the airframes left
    ruin.anneal(*twin, dj, 3, types(p, 2), 60, 7, 50, knobs)
    assert np.array_equal(twin[0], R) and np.array_equal(twin[1], size)  # the same seed


def test_a_pool_that_fits_nowhere_opens_new_routes_only_while_airframes_last():
    args = search(3, 9)
    args[8][:3] = 0.0  # no route going on has room
    pool = np.arange(9, dtype=np.int64)
    ruin.take_off(pool, args[0], args[1], args[5], args[9], 3, types(9, 0)[4], 9)
    assert not ruin.put_back(pool.copy(), *args, 0.0, 3, types(9, 0))
    args = search(3, 9)
    args[8][:3] = 0.0
    ruin.take_off(pool, args[0], args[1], args[5], args[9], 3, types(9, 0)[4], 9)
    assert ruin.put_back(pool.copy(), *args, 0.0, 3, types(9, 1))
    assert on_routes(args) == list(range(9)) and args[9][3] and not args[9][4:].any()


@pytest.mark.parametrize("dj", [0.0, 400.0])
def test_cached_insertion_places_the_pool_as_cheaply_as_insert_all(dj):
    """Same pool, same routes: the cached insertion ends no dearer than `edits.insert_all`
    by more than a rounding (both place the cheapest point first)."""
    for seed in range(5):
        a, b = search(seed, 12), search(seed, 12)
        pool = np.array([1, 4, 7, 9, 11], dtype=np.int64)
        for args in (a, b):
            ruin.take_off(pool, args[0], args[1], args[5], args[9], 3, np.zeros(1, np.int64), 12)
        left_a = edits.insert_all(pool, *a, dj)
        left_b = ruin.insert_cached(pool, *b, dj)
        assert not left_a.any() and not left_b.any()
        oa = ruin.objective(*a[:6], a[9], *a[10:], dj)
        ob = ruin.objective(*b[:6], b[9], *b[10:], dj)
        assert ob == pytest.approx(oa, rel=1e-9)
