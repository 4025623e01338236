"""Each move kernel of `_moves` on its own, on every pair (u, v) of a tight instance: an
applied move changes the plan's cost by exactly the delta it returns, keeps every route
within its type's battery and storage, and keeps every hover point in exactly one route.
One type (the length) and fleets (several types and depots: the energy) alike."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from instances import FLEET, TIGHT, fleet_problem, fleet_start, start

from uavwpt.solvers.routing import _moves as moves
from uavwpt.solvers.routing.encoding import (
    all_fit,
    backward_sums,
    from_arrays,
    kernel_args,
    rows_used,
    to_arrays,
)
from uavwpt.solvers.routing.problem import FleetType, RoutingProblem

KINDS = ["relocate", "swap", "two_opt", "two_opt_star"]


def route_state(problem: RoutingProblem, R: np.ndarray, size: np.ndarray, rtype) -> tuple:
    D, demand, w, _, scale, exc = kernel_args(problem)
    place, totals, prefix, buf = moves.new_state(
        R, D.shape[0], 0 if rtype is None else scale.shape[0]
    )
    back = backward_sums(problem, R)
    for r in range(R.shape[0]):
        moves.rebuild(r, R, size, rtype, place, totals, prefix, D, demand, w, exc, back)
    return place, totals, prefix, buf, back


def apply(
    kind: str, problem: RoutingProblem, u: int, v: int, R, size, rtype=None, pen=None, cap=None
) -> float:
    """Call one move kernel the way the descent does (cap: the caps' array, the problem's
    when not given); returns its delta: < 0 for the move made, else 0.0, or
    `moves.REFUSED` where a move that shortens the plan was over a cap."""
    D, demand, w, own_cap, scale, exc = kernel_args(problem)
    cap = own_cap if cap is None else cap
    place, totals, prefix, buf, back = route_state(problem, R, size, rtype)
    same_route = place[moves.ROUTE, u] == place[moves.ROUTE, v]
    if kind == "relocate":
        return moves.relocate(
            u, v, R, size, rtype, place, totals, prefix, buf, D, w, cap, scale, exc, back, pen
        )
    if kind == "swap":
        return moves.swap(u, v, R, rtype, place, totals, D, demand, w, cap, scale, exc, pen)
    if kind == "two_opt":
        return moves.two_opt(u, v, R, rtype, place, prefix, D, scale, back) if same_route else 0.0
    return (
        0.0
        if same_route
        else moves.two_opt_star(
            u, v, R, size, rtype, place, totals, prefix, buf, D, w, cap, scale, exc, back, pen
        )
    )


def plan_length(problem: RoutingProblem, R, size) -> float:
    return sum(problem.route_length(r) for r in from_arrays(R, size))


def plan_energy(problem: RoutingProblem, R, size, rtype) -> float:
    """Flight and hover energy of every row, counted from the rows (J)."""
    total = 0.0
    for r in range(R.shape[0]):
        t = problem.types[rtype[r]]
        nodes = R[r, : size[r] + 2]
        length = float(np.hypot(*np.diff(problem.xy[nodes], axis=0).T).sum())
        total += t.flight_j_per_m * (length + t.hover_m[nodes[1:-1]].sum())
    return total


@pytest.mark.parametrize("kind", KINDS)
@settings(max_examples=15, deadline=None)
@given(problem=TIGHT)
def test_move_delta_is_the_length_change_and_routes_stay_flyable(kind, problem):
    R0, size0, nodes = start(problem)
    before = plan_length(problem, R0, size0)
    members = [set(r) for r in from_arrays(R0, size0)]
    for u in nodes:
        for v in nodes:
            if u == v:
                continue
            R, size = R0.copy(), size0.copy()
            delta = apply(kind, problem, u, v, R, size)
            if delta >= 0.0:
                assert delta in (0.0, moves.REFUSED)
                assert (R == R0).all() and (size == size0).all()
                continue
            assert delta < 0
            assert plan_length(problem, R, size) - before == pytest.approx(delta, abs=1e-6)
            assert all_fit(problem, R, size)
            assert sorted(i for r in from_arrays(R, size) for i in r) == nodes
            if kind == "two_opt":  # inside one route: no hover point changes route
                assert [set(r) for r in from_arrays(R, size)] == members


@pytest.mark.parametrize("kind", ["relocate", "swap", "two_opt_star"])
@settings(max_examples=15, deadline=None)
@given(problem=TIGHT)
def test_a_move_refused_is_one_that_shortens_the_plan_over_a_cap(kind, problem):
    """What the descent relies on to test a pair again only when its links change: a move
    that makes no move and refuses none (0.0) makes none with the caps lifted either; one
    that refuses (REFUSED) makes one with them lifted."""
    R0, size0, nodes = start(problem)
    lifted = kernel_args(problem)[3] * 1e9
    for u in nodes:
        for v in nodes:
            if u == v:
                continue
            delta = apply(kind, problem, u, v, R0.copy(), size0.copy())
            if delta < 0.0:
                continue
            free = apply(kind, problem, u, v, R0.copy(), size0.copy(), cap=lifted)
            if delta == moves.REFUSED:
                assert free < 0.0
            else:
                assert delta == 0.0 and free == 0.0


@pytest.mark.parametrize("kind", KINDS)
@settings(max_examples=40, deadline=None)
@given(problem=FLEET)
def test_fleet_move_delta_is_the_energy_change_and_routes_stay_within_their_type(kind, problem):
    R0, size0, rtype, nodes = fleet_start(problem)
    ref = problem.types[0].flight_j_per_m
    before = plan_energy(problem, R0, size0, rtype)
    for u in nodes:
        for v in nodes:
            if u == v:
                continue
            R, size = R0.copy(), size0.copy()
            delta = apply(kind, problem, u, v, R, size, rtype)
            if delta >= 0.0:
                assert delta in (0.0, moves.REFUSED)
                assert (R == R0).all() and (size == size0).all()
                continue
            assert delta < 0
            change = (plan_energy(problem, R, size, rtype) - before) / ref
            assert change == pytest.approx(delta, abs=1e-6 * max(1.0, abs(before / ref)))
            assert all_fit(problem, R, size, rtype)
            assert sorted(i for r in rows_used(size) for i in R[r, 1 : size[r] + 1]) == nodes


@pytest.mark.parametrize("kind", ["relocate", "swap", "two_opt", "two_opt_star"])
def test_each_move_finds_something_on_a_poor_plan(kind):
    """A plan with routes in a bad order and mixed up: every move kind improves some pair
    (so the property test above checks applied moves, not only refusals)."""
    rng = np.random.default_rng(7)
    xy = np.vstack([[0.0, 0.0], rng.uniform(-500, 500, (24, 2))])
    problem = RoutingProblem(xy, np.ones(25), np.zeros(25), 1e9, 1e9)
    routes = [list(range(1, 25, 3)), list(range(2, 25, 3)), list(range(3, 25, 3))]
    R0, size0 = to_arrays(routes, 4, 25)
    found = 0
    for u in range(1, 25):
        for v in range(1, 25):
            if u != v:
                found += apply(kind, problem, u, v, R0.copy(), size0.copy()) < 0
    assert found > 0


@pytest.mark.parametrize("kind", KINDS)
def test_each_move_finds_something_on_a_poor_fleet_plan(kind):
    problem = fleet_problem(3, 24, 500.0)
    problem = RoutingProblem.for_fleet(
        problem.xy[[0, problem.n_nodes - 1]],
        problem.xy[1:-1],
        np.ones(24),
        [
            FleetType(t.name, 1e9, 1e12, t.flight_j_per_m, np.zeros(24), i, 2)
            for i, t in enumerate(problem.types)
        ],
    )
    routes = [
        list(range(1, 25, 4)),
        list(range(2, 25, 4)),
        list(range(3, 25, 4)),
        list(range(4, 25, 4)),
    ]
    rtype = np.array([0, 0, 1, 1], dtype=np.int64)
    R0, size0 = to_arrays(
        routes, 4, problem.n_nodes, np.array([problem.types[t].depot for t in rtype])
    )
    found = 0
    for u in range(1, 25):
        for v in range(1, 25):
            if u != v:
                found += apply(kind, problem, u, v, R0.copy(), size0.copy(), rtype) < 0
    assert found > 0


@pytest.mark.parametrize("kind", ["relocate", "swap", "two_opt_star"])
@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), ratio=st.sampled_from([0.1, 0.4, 2.5, 7.5]))
def test_fleet_move_delta_on_poor_plans(kind, seed, ratio):
    """Routes of random order across two types whose J per metre differ up to 10x: moves of
    segments of 2 and 3 between types are taken here (on a good plan the first improving
    move of a pair is mostly a single hover point's)."""
    rng = np.random.default_rng(seed)
    n = 12
    hover_j = rng.uniform(0.0, 500.0, n)
    problem = RoutingProblem.for_fleet(
        np.array([[0.0, 0.0], [1000.0, 1000.0]]),
        rng.uniform(0, 1000, (n, 2)),
        np.ones(n),
        [
            FleetType("a", 1e9, 1e12, 7.5, hover_j, 0, 2),
            FleetType("b", 1e9, 1e12, 7.5 * ratio, 3.0 * hover_j, 1, 2),
        ],
    )
    rtype = np.array([0, 0, 1, 1], dtype=np.int64)
    perm = rng.permutation(np.arange(1, n + 1))
    R0, size0 = to_arrays(
        [[int(c) for c in perm[i::4]] for i in range(4)],
        4,
        problem.n_nodes,
        np.array([problem.types[t].depot for t in rtype]),
    )
    ref = problem.types[0].flight_j_per_m
    before = plan_energy(problem, R0, size0, rtype)
    applied = 0
    for u in range(1, n + 1):
        for v in range(1, n + 1):
            if u == v:
                continue
            R, size = R0.copy(), size0.copy()
            delta = apply(kind, problem, u, v, R, size, rtype)
            if delta >= 0.0:
                continue
            applied += 1
            change = (plan_energy(problem, R, size, rtype) - before) / ref
            assert change == pytest.approx(delta, abs=1e-6 * max(1.0, before / ref))
    assert applied > 0
