"""Directed legs (D[a, b] is not D[b, a]) in the re-planner's moves (`replanning.edits`) and
the sorties' 2-opt (`sorties._held._two_opt`, `sorties.state.two_opt`): on random asymmetric
matrices every move's energy change is the recount of the routes it leaves, and a 2-opt
leaves no reversal that would shorten a route flown as it is then flown."""

from __future__ import annotations

import itertools
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from uavwpt.solvers.replanning import edits
from uavwpt.solvers.sorties import _held
from uavwpt.solvers.sorties.state import two_opt

REL = 1e-9


def skewed(n: int, rng: np.random.Generator, skew: float) -> np.ndarray:
    """Straight legs between n random points, each direction longer or shorter by up to
    `skew` of its length on its own."""
    xy = rng.uniform(0.0, 1000.0, (n, 2))
    dist = np.hypot(*(xy[:, None] - xy[None]).T) * (1.0 + skew * rng.uniform(-1, 1, (n, n)))
    np.fill_diagonal(dist, 0.0)
    return dist


def search(seed: int, p: int, skew: float) -> tuple:
    """The re-planner's arrays over p pending hover points (nodes 0..p-1), two depots (p,
    p + 1) and a UAV in flight (p + 2): three routes of two types with the hover points in
    random order, no limits, no previous plan. (args of `edits` but dj, D)"""
    rng = np.random.default_rng(seed)
    D = skewed(p + 3, rng, skew)
    order = rng.permutation(p)
    routes = [order[0::3], order[1::3], order[2::3]]
    ends = [(p + 2, p), (p, p), (p + 1, p + 1)]
    R = np.zeros((3, p + 2), dtype=np.int64)
    size = np.zeros(3, dtype=np.int64)
    for r, (route, (a, b)) in enumerate(zip(routes, ends, strict=True)):
        R[r, 0], R[r, 1 : len(route) + 1], R[r, len(route) + 1] = a, route, b
        size[r] = len(route)
    fj = np.array([7.5, 7.5, 20.0])
    E = rng.uniform(0.0, 3000.0, (2, p))
    rtype = np.array([0, 0, 1], dtype=np.int64)
    big = np.full(3, 1e15)
    return (
        R,
        size,
        D,
        fj,
        E,
        rtype,
        np.ones(p),
        big,
        big.copy(),
        np.ones(3, dtype=np.bool_),
        np.full(p, -1, dtype=np.int64),
        np.zeros(p, dtype=np.int64),
        np.full(3, -1, dtype=np.int64),
        np.zeros(3, dtype=np.bool_),
    )


def energies(args: tuple) -> np.ndarray:
    R, size, D, fj, E, rtype = args[:6]
    return np.array([edits.route_energy(R, size, r, D, fj, E, rtype) for r in range(3)])


def run_move(kind: str, args: tuple) -> tuple[int, np.ndarray]:
    """One of the re-planner's moves over every route; (moves made, the energies it
    kept for the routes)."""
    R, size, D, fj, E, _, dmb, bat, _, _, prev, rank, first, started = args
    load_e = energies(args)
    load_d = np.array([edits.route_data(R, size, r, dmb) for r in range(3)])
    if kind == "relocate":
        where = np.full(E.shape[1], -1, dtype=np.int64)
        made = edits._relocate(*args[:10], load_e, load_d, prev, rank, first, started, 0.0, where)
    elif kind == "swap":
        made = edits._swap(*args[:9], load_e, load_d, prev, rank, first, started, 0.0)
    elif kind == "two_opt":
        made = edits._two_opt(
            R, size, D, fj, bat, load_e, prev, rank, first, started, 0.0, edits.is_directed(D)
        )
    else:
        width = R.shape[1]
        made = edits._two_opt_star(
            *args[:10],
            load_e,
            load_d,
            prev,
            rank,
            first,
            started,
            0.0,
            np.zeros((3, width)),
            np.zeros((E.shape[0], 3, width)),
            np.zeros((3, width)),
            np.zeros(width, dtype=np.int64),
        )
    return made, load_e


@pytest.mark.parametrize("kind", ["relocate", "swap", "two_opt", "two_opt_star"])
@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 10_000), p=st.integers(3, 15), skew=st.sampled_from([0.1, 0.5, 0.9]))
def test_each_replan_move_keeps_the_energy_it_counts_true(kind, seed, p, skew):
    """The energies a move carries on (its deltas added, or its rejoined routes priced) are
    the routes' recounts; a move made lowers the total; every hover point stays on one
    route."""
    args = search(seed, p, skew)
    before = energies(args).sum()
    made, load_e = run_move(kind, args)
    after = energies(args)
    assert load_e == pytest.approx(after, rel=REL, abs=REL * before)
    if made:
        assert after.sum() < before
    R, size = args[0], args[1]
    assert sorted(int(c) for r in range(3) for c in R[r, 1 : size[r] + 1]) == list(range(p))


def test_the_replan_two_opt_reverses_on_directed_legs():
    made = sum(run_move("two_opt", search(seed, 14, 0.9))[0] for seed in range(5))
    assert made > 0


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 10_000), p=st.integers(3, 15))
def test_the_replan_descent_leaves_no_reversal_that_saves_energy(seed, p):
    args = search(seed, p, 0.6)
    R, size, D = args[0], args[1], args[2]
    passes = edits.descend(*args, 0.0, 50)
    assert passes < 50
    for r in range(3):
        now = edits.route_energy(R, size, r, D, args[3], args[4], args[5])
        for i, j in itertools.combinations(range(1, size[r] + 1), 2):
            turned = R.copy()
            turned[r, i : j + 1] = R[r, i : j + 1][::-1]
            assert edits.route_energy(turned, size, r, D, args[3], args[4], args[5]) >= now - 1e-6


def test_directed_is_told_from_the_legs():
    rng = np.random.default_rng(0)
    assert edits.is_directed(skewed(6, rng, 0.3))
    sym = skewed(6, rng, 0.0)
    assert not edits.is_directed(sym) and np.array_equal(sym, sym.T)


def length(D: np.ndarray, depot: int, route) -> float:
    seq = [depot, *route, depot]
    return float(sum(D[a, b] for a, b in itertools.pairwise(seq)))


def no_shorter_reversal(D: np.ndarray, depot: int, route: list[int]) -> bool:
    now = length(D, depot, route)
    for i, j in itertools.combinations(range(len(route)), 2):
        turned = route[:i] + route[i : j + 1][::-1] + route[j + 1 :]
        if length(D, depot, turned) < now - 1e-6:
            return False
    return True


@settings(max_examples=30, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    n=st.integers(3, 14),
    skew=st.sampled_from([0.0, 0.1, 0.5, 0.9]),
)
def test_the_sortie_two_opts_leave_no_reversal_that_shortens_the_sortie(seed, n, skew):
    rng = np.random.default_rng(seed)
    D = skewed(n + 1, rng, skew)
    route = [int(c) for c in rng.permutation(np.arange(1, n + 1))]
    before = length(D, 0, route)
    R = np.array([route], dtype=np.int64)
    told = R.copy()  # told whether the legs are directed, not looking at them
    _held._two_opt(R, np.array([n]), np.zeros(1, dtype=np.int64), 0, D, np.zeros(1, np.int64))
    _held._two_opt(
        told, np.array([n]), np.zeros(1, np.int64), 0, D, np.zeros(1, np.int64), skew > 0.0
    )
    assert (told == R).all()
    held = [int(c) for c in R[0]]
    costs = SimpleNamespace(dist=D, types=[SimpleNamespace(depot=0)])
    state = two_opt(costs, route, 0)
    for got in (held, state):
        assert sorted(got) == sorted(route)
        assert length(D, 0, got) <= before + 1e-9
        assert no_shorter_reversal(D, 0, got)
