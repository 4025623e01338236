"""Directed legs (D[a, b] is not D[b, a]): on random asymmetric matrices and random routes,
every move kernel of `_moves` changes the plan's cost by exactly the delta it returns (a
recount leg by leg in the direction flown; reversed stretches, 2-opt's and 2-opt*'s flips,
included), one type and fleets alike; the descent and the ILS report the cost of the plan
they return; savings and nn2opt's 2-opt price legs as flown. On symmetric legs the directed
arithmetic prices every move as the symmetric one does, and the search plans what it
planned before it took directed legs."""

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from instances import fleet_problem, tight_problem

from uavwpt.solvers.routing import _ils
from uavwpt.solvers.routing import _kernels as kernels
from uavwpt.solvers.routing import _moves as moves
from uavwpt.solvers.routing.construction import savings
from uavwpt.solvers.routing.encoding import (
    all_fit,
    backward_sums,
    from_arrays,
    kernel_args,
    neighbour_lists,
    rows_used,
    to_arrays,
)
from uavwpt.solvers.routing.heuristic import solve_heuristic
from uavwpt.solvers.routing.nn2opt import solve_nn2opt, two_opt
from uavwpt.solvers.routing.problem import FleetType, RoutingProblem
from uavwpt.solvers.routing.search import DEFAULT_HEURISTIC, descend, reverse_lists, run_ils
from uavwpt.solvers.routing.stop import MaxIterations

KINDS = ["relocate", "swap", "two_opt", "two_opt_star"]
REL = 1e-9


def skewed(straight: np.ndarray, rng: np.random.Generator, skew: float) -> np.ndarray:
    """Straight legs, each direction longer or shorter by up to `skew` of its length on
    its own (a head or tail wind)."""
    dist = straight * (1.0 + skew * rng.uniform(-1.0, 1.0, straight.shape))
    np.fill_diagonal(dist, 0.0)
    return dist


def one_type(seed: int, n: int, skew: float, battery_share: float | None) -> RoutingProblem:
    """n hover points round the depot, directed legs; battery_share None: no battery limit,
    else the battery a share above the longest out-and-back with its hover."""
    rng = np.random.default_rng(seed)
    xy = np.vstack([[0.0, 0.0], rng.uniform(-500.0, 500.0, (n, 2))])
    dist = skewed(np.hypot(*(xy[:, None] - xy[None]).T), rng, skew)
    demand = np.r_[0.0, rng.uniform(0.5, 3.0, n)]
    hover_m = np.r_[0.0, rng.uniform(0.0, 100.0, n)]
    far = float((dist[0] + dist[:, 0] + hover_m).max())
    battery = 1e12 if battery_share is None else far * (1.0 + battery_share)
    return RoutingProblem(xy, demand, hover_m, 1e9, battery, dist=dist)


def fleet(seed: int, n: int, skew: float, ratio: float) -> RoutingProblem:
    """Two depots, two types (J per metre `ratio` apart), directed legs, no limits."""
    rng = np.random.default_rng(seed)
    hover_xy = rng.uniform(0.0, 1000.0, (n, 2))
    depots = np.array([[0.0, 0.0], [1000.0, 1000.0]])
    xy = np.vstack([depots[:1], hover_xy, depots[1:]])
    dist = skewed(np.hypot(*(xy[:, None] - xy[None]).T), rng, skew)
    hover_j = rng.uniform(0.0, 500.0, n)
    types = [
        FleetType("a", 1e9, 1e12, 7.5, hover_j, 0, 3),
        FleetType("b", 1e9, 1e12, 7.5 * ratio, 3.0 * hover_j, 1, 3),
    ]
    return RoutingProblem.for_fleet(depots, hover_xy, np.ones(n), types, dist=dist)


def random_rows(problem: RoutingProblem, rng: np.random.Generator, rtype=None):
    """The hover points in random order dealt round the rows (one row left empty)."""
    nodes = rng.permutation(np.arange(1, problem.n_hovers + 1))
    rows = 4 if rtype is None else rtype.shape[0]
    deal = rows - 1
    routes = [[int(c) for c in nodes[i::deal]] for i in range(deal)]
    depots = None if rtype is None else np.array([problem.types[t].depot for t in rtype])
    return to_arrays(routes, rows, problem.n_nodes, depots)


def plan_cost(problem: RoutingProblem, R, size, rtype=None) -> float:
    """The kernels' cost recounted leg by leg from the rows: metres with one type, else
    every row's flight and hover energy in metres of the first type's flight."""
    if rtype is None:
        return sum(problem.route_length(r) for r in from_arrays(R, size))
    ref = problem.types[0].flight_j_per_m
    total = 0.0
    for r in rows_used(size):
        ut = problem.types[rtype[r]]
        route = R[r, 1 : size[r] + 1]
        total += ut.flight_j_per_m * (
            problem.route_length(route, rtype[r]) + ut.hover_m[route].sum()
        )
    return total / ref


def route_state(problem: RoutingProblem, R, size, rtype, directed: bool) -> tuple:
    """The route state the moves read; directed: with the backward legs' sums (back)."""
    D, demand, w, _, scale, exc = kernel_args(problem)
    n_types = 0 if rtype is None else scale.shape[0]
    place, totals, prefix, buf = moves.new_state(R, D.shape[0], n_types)
    back = np.zeros(R.shape) if directed else None
    for r in range(R.shape[0]):
        moves.rebuild(r, R, size, rtype, place, totals, prefix, D, demand, w, exc, back)
    return place, totals, prefix, buf, back


def apply(
    kind: str, problem, u: int, v: int, R, size, rtype=None, directed=None, pen=None
) -> float:
    """One move kernel called the way the descent calls it (pen: the penalised search's
    price of being over the caps); returns its delta."""
    directed = problem.directed if directed is None else directed
    D, demand, w, cap, scale, exc = kernel_args(problem)
    place, totals, prefix, buf, back = route_state(problem, R, size, rtype, directed)
    same = place[moves.ROUTE, u] == place[moves.ROUTE, v]
    if kind == "relocate":
        return moves.relocate(
            u, v, R, size, rtype, place, totals, prefix, buf, D, w, cap, scale, exc, back, pen
        )
    if kind == "swap":
        return moves.swap(u, v, R, rtype, place, totals, D, demand, w, cap, scale, exc, pen)
    if kind == "two_opt":
        return moves.two_opt(u, v, R, rtype, place, prefix, D, scale, back) if same else 0.0
    if same:
        return 0.0
    return moves.two_opt_star(
        u, v, R, size, rtype, place, totals, prefix, buf, D, w, cap, scale, exc, back, pen
    )


def check_every_pair(kind: str, problem, R0, size0, rtype=None) -> int:
    """Every pair's move against the recount; returns the moves applied."""
    nodes = sorted(int(c) for r in rows_used(size0) for c in R0[r, 1 : size0[r] + 1])
    before = plan_cost(problem, R0, size0, rtype)
    applied = 0
    for u, v in itertools.permutations(nodes, 2):
        R, size = R0.copy(), size0.copy()
        delta = apply(kind, problem, u, v, R, size, rtype)
        if delta >= 0.0:  # no move (REFUSED: one that shortens the plan was over a cap)
            assert (R == R0).all() and (size == size0).all()
            continue
        applied += 1
        assert delta < 0
        change = plan_cost(problem, R, size, rtype) - before
        assert change == pytest.approx(delta, rel=REL, abs=REL * before)
        assert all_fit(problem, R, size, rtype)
        assert sorted(int(c) for r in rows_used(size) for c in R[r, 1 : size[r] + 1]) == nodes
    return applied


def test_asymmetric_legs_make_a_directed_problem():
    assert one_type(1, 8, 0.3, None).directed
    assert fleet(1, 8, 0.3, 2.0).directed
    assert not one_type(1, 8, 0.0, None).directed
    assert not RoutingProblem(np.zeros((3, 2)), np.ones(3), np.zeros(3), 1.0, 1.0).directed


@pytest.mark.parametrize("kind", KINDS)
@settings(max_examples=12, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    n=st.integers(4, 16),
    skew=st.sampled_from([0.05, 0.3, 0.9]),
    battery_share=st.sampled_from([None, 0.2, 1.0]),
)
def test_every_move_delta_is_the_directed_recount(kind, seed, n, skew, battery_share):
    problem = one_type(seed, n, skew, battery_share)
    R0, size0 = random_rows(problem, np.random.default_rng(seed))
    if not all_fit(problem, R0, size0):  # a battery the random rows are over
        nodes = list(range(1, n + 1))
        R0, size0 = to_arrays([[c] for c in nodes] + [[]], n + 1, problem.n_nodes)
    check_every_pair(kind, problem, R0, size0)


@pytest.mark.parametrize("kind", KINDS)
@settings(max_examples=12, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    n=st.integers(4, 14),
    skew=st.sampled_from([0.05, 0.3, 0.9]),
    ratio=st.sampled_from([0.1, 1.0, 7.5]),
)
def test_every_fleet_move_delta_is_the_directed_recount(kind, seed, n, skew, ratio):
    problem = fleet(seed, n, skew, ratio)
    rtype = np.array([0, 0, 1, 1], dtype=np.int64)
    R0, size0 = random_rows(problem, np.random.default_rng(seed), rtype)
    check_every_pair(kind, problem, R0, size0, rtype)


@pytest.mark.parametrize("kind", KINDS)
def test_each_move_applies_on_directed_legs(kind):
    """Poor plans: every move kind is taken (so the recount above checks applied moves),
    Or-opt's reversed segments included."""
    problem = one_type(4, 16, 0.5, None)
    R0, size0 = random_rows(problem, np.random.default_rng(4))
    assert check_every_pair(kind, problem, R0, size0) > 0
    rtype = np.array([0, 0, 1, 1], dtype=np.int64)
    problem = fleet(4, 14, 0.5, 2.0)
    R0, size0 = random_rows(problem, np.random.default_rng(4), rtype)
    assert check_every_pair(kind, problem, R0, size0, rtype) > 0


def reversed_segments(R0, size0, R, size) -> bool:
    """Whether two hover points next to each other before are next to each other the other
    way round after."""
    links = {
        (int(R0[r, p]), int(R0[r, p + 1])) for r in range(R0.shape[0]) for p in range(1, size0[r])
    }
    after = {(int(R[r, p]), int(R[r, p + 1])) for r in range(R.shape[0]) for p in range(1, size[r])}
    return any((b, a) in after and (a, b) not in after for a, b in links)


def test_or_opt_moves_a_segment_reversed_on_directed_legs():
    found = 0
    for seed in range(6):
        problem = one_type(seed, 14, 0.9, None)
        R0, size0 = random_rows(problem, np.random.default_rng(seed))
        for u, v in itertools.permutations(range(1, 15), 2):
            R, size = R0.copy(), size0.copy()
            if apply("relocate", problem, u, v, R, size) < 0:
                found += reversed_segments(R0, size0, R, size)
    assert found > 0


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(3, 12), fleet_rows=st.booleans())
def test_every_tail_exchange_is_priced_as_flown(seed, n, fleet_rows):
    """2-opt*'s four ways on every cut of two routes, the flips (both pieces reversed)
    included: the cost change `tails_try` gives is the recount after `swap_tails`; on a
    fleet's rows of two types and depots (`tails_general`) and on one type's."""
    rng = np.random.default_rng(seed)
    if fleet_rows:
        problem = fleet(seed, n, 0.5, 3.0)
        rtype = np.array([0, 1, 0], dtype=np.int64)
    else:
        problem = one_type(seed, n, 0.5, None)
        rtype = None
    R0, size0 = random_rows(problem, rng, rtype)
    D, _, w, cap, scale, exc = kernel_args(problem)
    before = plan_cost(problem, R0, size0, rtype)
    for flip, q1, q2 in itertools.product((False, True), range(size0[0] + 1), range(size0[1] + 1)):
        R, size = R0.copy(), size0.copy()
        _, totals, prefix, buf, back = route_state(problem, R, size, rtype, True)
        delta = moves.tails_try(
            0,
            q1,
            1,
            q2,
            flip,
            not fleet_rows,
            np.inf,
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
            None,
        )
        moves.swap_tails(0, q1, 1, q2, flip, R, size, buf)
        change = plan_cost(problem, R, size, rtype) - before
        assert change == pytest.approx(delta, rel=REL, abs=REL * before), (flip, q1, q2)


@pytest.mark.parametrize("kind", KINDS)
@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(4, 14), fleet_rows=st.booleans())
def test_on_symmetric_legs_the_directed_arithmetic_prices_every_move_the_same(
    kind, seed, n, fleet_rows
):
    """Symmetric legs: a leg flown backwards is the same float, so a kernel given the
    backward legs' sums returns the same delta and the same rows as the kernel compiled
    without them."""
    rng = np.random.default_rng(seed)
    if fleet_rows:
        problem = fleet(seed, n, 0.0, 3.0)
        rtype = np.array([0, 0, 1, 1], dtype=np.int64)
    else:
        problem = one_type(seed, n, 0.0, 0.5)
        rtype = None
    assert not problem.directed
    R0, size0 = random_rows(problem, rng, rtype)
    for u, v in itertools.permutations(range(1, n + 1), 2):
        R1, size1 = R0.copy(), size0.copy()
        R2, size2 = R0.copy(), size0.copy()
        d1 = apply(kind, problem, u, v, R1, size1, rtype, directed=False)
        d2 = apply(kind, problem, u, v, R2, size2, rtype, directed=True)
        assert d1 == d2 and (R1 == R2).all() and (size1 == size2).all()


def hover_offset(problem: RoutingProblem, R, size, rtype) -> float:
    """The recount less the kernels' cost: the hover energy the cheapest type would spend,
    which a fleet's cost leaves out (0 with one type); the same for any rows of the same
    hover points."""
    D, _, _, _, scale, exc = kernel_args(problem)
    return plan_cost(problem, R, size, rtype) - kernels.total_cost(
        R, size, R.shape[0], rtype, D, scale, exc
    )


def ils(problem, R, size, rtype, seed: int, iterations: int):
    """An ILS call from (R, size) as `run_ils` makes it: (its state, the best cost, rows)."""
    args = kernel_args(problem)
    D, demand, w, _, scale, exc = args
    nodes = sorted(int(c) for r in rows_used(size) for c in R[r, 1 : size[r] + 1])
    nb, nb_full = neighbour_lists(problem, nodes, 8)
    rev_ptr, rev_idx = reverse_lists(nb)
    back = backward_sums(problem, R)
    state = _ils.new_search(R, size, rtype, D, demand, w, scale, exc, back)
    best_R, best_size = R.copy(), size.copy()
    kernels.seed_rng(seed)
    n = len(nodes)
    best, _ = _ils.ils(
        R,
        size,
        rtype,
        state,
        best_R,
        best_size,
        np.inf,
        *args,
        nb,
        nb_full,
        rev_ptr,
        rev_idx,
        np.asarray(nodes, dtype=np.int64),
        iterations,
        50.0,
        0.0,
        min(3, n),
        min(n, 6),
        0.01,
        0.0,
        back,
        None,
    )
    return state, best, best_R, best_size, nodes


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(5, 30), fleet_rows=st.booleans())
def test_the_ils_reports_the_cost_of_its_plans_and_leaves_a_local_optimum(seed, n, fleet_rows):
    """On directed legs the running cost and the best cost are the recounts of the current
    and the best plan, and a full descent from the current plan finds no move the queued
    descent skipped (a 2-opt's reversed stretch: tested again when its route changed)."""
    rng = np.random.default_rng(seed)
    if fleet_rows:
        problem = fleet(seed, n, 0.4, 2.0)
        rtype = np.array([0, 0, 1, 1, 1], dtype=np.int64)
    else:
        problem = one_type(seed, n, 0.4, 0.5)
        rtype = None
    R, size = random_rows(problem, rng, rtype)
    if not all_fit(problem, R, size, rtype):
        R, size = to_arrays([[c] for c in range(1, n + 1)] + [[]], n + 1, problem.n_nodes)
    offset = hover_offset(problem, R, size, rtype)
    state, best, best_R, best_size, nodes = ils(problem, R, size, rtype, seed, 30)
    assert state[9][0] + offset == pytest.approx(plan_cost(problem, R, size, rtype), rel=REL)
    assert best + offset == pytest.approx(plan_cost(problem, best_R, best_size, rtype), rel=REL)
    for arrays in ((R, size), (best_R, best_size)):
        assert all_fit(problem, *arrays, rtype)
    assert descend(problem, R.copy(), size.copy(), rtype, nodes, 8) == 0


def test_a_search_on_directed_legs_reports_the_recount_of_its_routes():
    problem = one_type(11, 40, 0.4, 0.8)
    res = solve_heuristic(problem, time_limit_s=1e4, seed=0, max_iterations=300)
    assert sorted(c for r in res.routes for c in r) == list(range(1, 41))
    assert all(problem.route_fits(r) for r in res.routes)
    recount = sum(problem.route_length(r) for r in res.routes)
    assert res.history[-1][1] == pytest.approx(recount, rel=REL)
    f = fleet(11, 30, 0.4, 2.0)
    rtype = np.array([0, 0, 0, 1, 1, 1], dtype=np.int64)
    R, size = random_rows(f, np.random.default_rng(11), rtype)
    offset = hover_offset(f, R, size, rtype)
    nodes = list(range(1, 31))
    ran = run_ils(
        f, R, size, nodes, np.inf, 0.0, MaxIterations(200), 0, DEFAULT_HEURISTIC, None, 0.0, rtype
    )
    assert ran.cost + offset == pytest.approx(plan_cost(f, ran.R, ran.size, rtype), rel=REL)
    assert all_fit(f, ran.R, ran.size, rtype)


def leg_sum(dist: np.ndarray, seq) -> float:
    return float(sum(dist[a, b] for a, b in itertools.pairwise(seq)))


@pytest.mark.parametrize("seed", range(5))
def test_nn2opt_two_opt_leaves_no_reversal_that_shortens_the_directed_route(seed):
    problem = one_type(seed, 25, 0.6, None)
    d = problem.dist
    route = two_opt(d, list(range(1, 26)), directed=True)
    assert sorted(route) == list(range(1, 26))
    length = leg_sum(d, [0, *route, 0])
    assert length < leg_sum(d, [0, *range(1, 26), 0])
    seq = [0, *route, 0]
    for i in range(len(seq) - 3):
        for j in range(i + 2, len(seq) - 1):
            turned = seq[: i + 1] + seq[i + 1 : j + 1][::-1] + seq[j + 1 :]
            assert leg_sum(d, turned) >= length - 1e-6
    assert solve_nn2opt(problem).routes  # the solver passes the problem's directed legs


def test_directed_savings_price_each_join_as_flown():
    """Each join of savings on directed legs flies the route ending in a to the one
    starting at b; with no limits it joins everything into one route whose length is the
    out-and-backs less the savings it took, every one of them positive."""
    problem = one_type(3, 12, 0.6, None)
    d = problem.dist
    routes = savings(problem, list(range(1, 13)))
    assert sorted(c for r in routes for c in r) == list(range(1, 13))
    for r in routes:
        inner = list(itertools.pairwise(r))
        taken = sum(d[a, 0] + d[0, b] - d[a, b] for a, b in inner)
        out_back = sum(d[0, c] + d[c, 0] for c in r)
        assert problem.route_length(r) == pytest.approx(out_back - taken, rel=REL)
        assert all(d[a, 0] + d[0, b] - d[a, b] > 0 for a, b in inner)


# the plans of these symmetric instances as the search planned them before it took
# directed legs (computed by that search, the same calls as below)
FROZEN_ONE = [
    [23, 8, 1, 13],
    [14, 5, 7, 21],
    [9, 22, 18, 3, 20],
    [11, 6, 19],
    [2, 24, 4],
    [12, 15, 16, 10, 17],
]
FROZEN_ONE_M = 11631.919383806422
# the fleet's as the search plans it since its plan pays no price on routes
FROZEN_FLEET = [[14, 3, 9, 6], [4, 10, 1, 15], [5, 7, 8, 11], [13, 16, 2], [12]]
FROZEN_FLEET_TYPES = [0, 0, 0, 1, 1]
FROZEN_NN2OPT = [
    [17, 10, 22, 18, 3, 9],
    [2, 24, 11],
    [23, 19, 15, 6],
    [21, 7, 5, 14],
    [20, 13, 8, 1],
    [4, 16, 12],
]
FROZEN_SAVINGS = [
    [1, 8, 13],
    [3, 18, 22, 2, 17],
    [6, 19, 23],
    [9, 20, 14, 5, 7],
    [10, 16, 15, 12],
    [11, 24, 4],
    [21],
]


def test_on_symmetric_legs_the_searches_plan_what_they_planned():
    p = tight_problem(5, 24, 800.0, 0.6)
    assert not p.directed
    res = solve_heuristic(p, time_limit_s=1e4, seed=0, max_iterations=200)
    assert res.routes == FROZEN_ONE
    assert res.history[-1][1] == FROZEN_ONE_M
    assert solve_nn2opt(p).routes == FROZEN_NN2OPT
    assert savings(p, list(range(1, 25))) == FROZEN_SAVINGS
    f = fleet_problem(2, 16, 600.0)
    got = solve_heuristic(f, time_limit_s=1e4, seed=0, max_iterations=200)
    assert (got.routes, got.route_types) == (FROZEN_FLEET, FROZEN_FLEET_TYPES)
