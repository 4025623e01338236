"""The penalised search (`_moves.over_price`, `search.OverPrice`): on random asymmetric
matrices and rows over their storage and battery, every move's delta is the recount of
the plan's cost plus its price of being over the caps; with no price (pen None) the moves
keep to the caps; a penalised run from rows over the battery returns a plan within it,
and the route-fewer phase never plans longer or with more routes."""

import dataclasses
import itertools
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_directed_moves import apply, one_type, plan_cost, random_rows

from uavwpt.solvers.routing.encoding import all_fit, from_arrays, rows_used, to_arrays
from uavwpt.solvers.routing.heuristic import _without_route, solve_heuristic
from uavwpt.solvers.routing.problem import FleetType, RoutingProblem
from uavwpt.solvers.routing.search import DEFAULT_HEURISTIC, OverPrice, run_ils
from uavwpt.solvers.routing.stop import MaxIterations

REL = 1e-9
PRICED = ["relocate", "swap", "two_opt_star"]


def capped_fleet(seed: int, n: int, skew: float) -> RoutingProblem:
    """Two depots, two types, directed legs, storage and battery below what random rows
    carry and fly."""
    rng = np.random.default_rng(seed)
    hover_xy = rng.uniform(0.0, 1000.0, (n, 2))
    depots = np.array([[0.0, 0.0], [1000.0, 1000.0]])
    xy = np.vstack([depots[:1], hover_xy, depots[1:]])
    straight = np.hypot(*(xy[:, None] - xy[None]).T)
    dist = straight * (1.0 + skew * rng.uniform(-1.0, 1.0, straight.shape))
    np.fill_diagonal(dist, 0.0)
    hover_j = rng.uniform(0.0, 500.0, n)
    data = rng.uniform(0.5, 3.0, n)
    types = [
        FleetType("a", data.sum() / 4, 7.5 * 2500.0, 7.5, hover_j, 0, 2),
        FleetType("b", data.sum() / 3, 15.0 * 3000.0, 15.0, 2.0 * hover_j, 1, 2),
    ]
    return RoutingProblem.for_fleet(depots, hover_xy, data, types, dist=dist)


def price_recount(problem: RoutingProblem, R, size, pen, rtype=None) -> float:
    """Every used row's storage and battery overrun, recounted from its hover points."""
    price = 0.0
    for r in rows_used(size):
        t = 0 if rtype is None else int(rtype[r])
        ut = problem.types[t]
        route = R[r, 1 : size[r] + 1]
        load = float(problem.demand[route].sum())
        energy = problem.route_length(route, t) + float(ut.hover_m[route].sum())
        price += pen[0] * max(0.0, load - ut.cap_data) + pen[1] * max(0.0, energy - ut.cap_len)
    return price


def check_priced_pairs(kind: str, problem, R0, size0, pen, rtype=None) -> int:
    """Every pair's penalised move against the recount of cost plus price; returns the
    moves applied. A move inside one route returns its cost change only: it is taken
    when it shortens the route, so the route's price can only fall with it."""
    nodes = sorted(int(c) for r in rows_used(size0) for c in R0[r, 1 : size0[r] + 1])
    row = {int(c): r for r in rows_used(size0) for c in R0[r, 1 : size0[r] + 1]}

    def total(R, size) -> float:
        return plan_cost(problem, R, size, rtype) + price_recount(problem, R, size, pen, rtype)

    before = total(R0, size0)
    applied = 0
    for u, v in itertools.permutations(nodes, 2):
        R, size = R0.copy(), size0.copy()
        delta = apply(kind, problem, u, v, R, size, rtype, pen=pen)
        if delta == 0.0:
            assert (R == R0).all() and (size == size0).all()
            continue
        applied += 1
        assert delta < 0
        change = total(R, size) - before
        if row[u] == row[v]:
            assert change <= delta + REL * before
        else:
            assert change == pytest.approx(delta, rel=REL, abs=REL * before)
        assert sorted(int(c) for r in rows_used(size) for c in R[r, 1 : size[r] + 1]) == nodes
    return applied


@pytest.mark.parametrize("kind", [*PRICED, "two_opt"])
@settings(max_examples=10, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    n=st.integers(4, 14),
    skew=st.sampled_from([0.0, 0.5]),
    per_metre=st.sampled_from([0.05, 1.0, 40.0]),
)
def test_every_penalised_move_delta_is_the_recount_of_cost_and_price(
    kind, seed, n, skew, per_metre
):
    problem = one_type(seed, n, skew, 0.1)
    R0, size0 = random_rows(problem, np.random.default_rng(seed))
    pen = OverPrice.for_problem(problem, per_metre).pen
    check_priced_pairs(kind, problem, R0, size0, pen)


@pytest.mark.parametrize("kind", [*PRICED, "two_opt"])
@settings(max_examples=10, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    n=st.integers(4, 12),
    skew=st.sampled_from([0.5]),
    per_metre=st.sampled_from([0.1, 5.0]),
)
def test_every_penalised_fleet_move_delta_is_the_recount(kind, seed, n, skew, per_metre):
    problem = capped_fleet(seed, n, skew)
    rtype = np.array([0, 0, 1, 1], dtype=np.int64)
    R0, size0 = random_rows(problem, np.random.default_rng(seed), rtype)
    pen = OverPrice.for_problem(problem, per_metre).pen
    check_priced_pairs(kind, problem, R0, size0, pen, rtype)


@pytest.mark.parametrize("kind", PRICED)
def test_penalised_moves_are_taken_on_rows_over_the_caps(kind):
    """Rows over the caps: moves are applied (the recount above checks applied moves), and
    some leave a row over its caps that the hard moves would refuse."""
    problem = one_type(3, 14, 0.4, 0.1)
    R0, size0 = random_rows(problem, np.random.default_rng(3))
    assert not all_fit(problem, R0, size0)
    pen = OverPrice.for_problem(problem, 0.05).pen
    assert check_priced_pairs(kind, problem, R0, size0, pen) > 0
    over_after = 0
    for u, v in itertools.permutations(range(1, 15), 2):
        R, size = R0.copy(), size0.copy()
        if apply(kind, problem, u, v, R, size, pen=pen) < 0:
            over_after += not all_fit(problem, R, size)
    assert over_after > 0


def test_the_price_adapts_within_its_bounds():
    problem = one_type(1, 8, 0.3, 0.1)
    over = OverPrice.for_problem(problem)
    start = over.pen.copy()
    for _ in range(200):
        over.adapt(True)
    assert over.pen == pytest.approx(start * over.high)
    for _ in range(400):
        over.adapt(False)
    assert over.pen == pytest.approx(start * over.low)
    over.adapt(True)
    assert over.pen == pytest.approx(start * over.low * over.up)


def battery_bound(seed: int, n: int) -> RoutingProblem:
    """n hover points in a ring round the depot; a battery that takes a few of them a route."""
    rng = np.random.default_rng(seed)
    angle = rng.uniform(0.0, 2 * np.pi, n)
    radius = rng.uniform(300.0, 600.0, n)
    xy = np.vstack([[0.0, 0.0], np.c_[radius * np.cos(angle), radius * np.sin(angle)]])
    hover_m = np.r_[0.0, rng.uniform(50.0, 150.0, n)]
    return RoutingProblem(xy, np.ones(n + 1), hover_m, 1e9, 2600.0)


@pytest.mark.parametrize("seed", [1, 2, 4])
def test_a_penalised_run_from_rows_over_the_battery_returns_a_plan_within_it(seed):
    """A plan with a route more than it needs, the first of its routes that leaves rows
    over the battery emptied into the others (`heuristic._without_route`): the penalised
    ILS returns a plan within every battery with those routes, shorter than the plan it
    started from."""
    problem = battery_bound(seed, 30)
    nodes = list(range(1, 31))
    best = solve_heuristic(problem, max_iterations=2000, time_limit_s=60.0, seed=0).routes
    longest = max(best, key=len)
    half = len(longest) // 2
    extra = [r for r in best if r is not longest] + [longest[:half], longest[half:]]
    assert all(problem.route_fits(r) for r in extra)
    extra_m = sum(problem.route_length(r) for r in extra)
    over = OverPrice.for_problem(problem)
    emptied = (_without_route(problem, extra, drop, over.pen) for drop in range(len(extra)))
    rows = next(rows for rows in emptied if not all(problem.route_fits(r) for r in rows))
    R, size = to_arrays(rows, len(rows), problem.n_nodes)
    ran = run_ils(
        problem,
        R,
        size,
        nodes,
        extra_m,
        0.0,
        MaxIterations(3000),
        0,
        DEFAULT_HEURISTIC,
        None,
        time.perf_counter(),
        over_price=over,
    )
    routes = from_arrays(ran.R, ran.size)
    assert all(problem.route_fits(r) for r in routes)
    assert sorted(i for r in routes for i in r) == nodes
    assert len(routes) == len(best)
    assert sum(problem.route_length(r) for r in routes) < extra_m
    assert ran.cost == pytest.approx(sum(problem.route_length(r) for r in routes))


def test_without_a_price_the_search_plans_as_before():
    """fewer_routes_tries 0 leaves the search within the caps: on battery-bound rings the
    phase's plans are never longer and never fly more routes."""
    without = dataclasses.replace(DEFAULT_HEURISTIC, fewer_routes_tries=0)
    for seed in range(3):
        problem = battery_bound(seed, 30)
        a = solve_heuristic(problem, max_iterations=2000, time_limit_s=60.0, seed=0, params=without)
        b = solve_heuristic(problem, max_iterations=2000, time_limit_s=60.0, seed=0)
        assert all(problem.route_fits(r) for r in b.routes)
        length = [sum(problem.route_length(r) for r in x.routes) for x in (a, b)]
        assert length[1] <= length[0] + 1e-6
        assert len(b.routes) <= len(a.routes)
