"""The local search kernels on tight instances: every accepted move keeps every route
within battery and storage, and the length the search reports is the recomputed one."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from uavwpt.solvers.routing import _kernels as kernels
from uavwpt.solvers.routing.encoding import (
    all_fit,
    from_arrays,
    kernel_args,
    neighbour_lists,
    to_arrays,
)
from uavwpt.solvers.routing.flyable import split_unroutable
from uavwpt.solvers.routing.nn2opt import solve_nn2opt
from uavwpt.solvers.routing.problem import RoutingProblem


def tight_problem(seed: int, n: int, spread: float, battery_share: float) -> RoutingProblem:
    """Hover points far apart relative to a battery a few out-and-backs long."""
    rng = np.random.default_rng(seed)
    xy = np.vstack([[0.0, 0.0], rng.uniform(-spread, spread, (n, 2))])
    demand = np.r_[0.0, rng.uniform(0.5, 3.0, n)]
    hover_m = np.r_[0.0, rng.uniform(0.0, 0.3 * spread, n)]
    far = 2 * np.hypot(*xy[1:].T).max() + hover_m.max()
    return RoutingProblem(xy, demand, hover_m, 8.0, far * (1 + battery_share))


TIGHT = st.builds(tight_problem, st.integers(0, 10_000), st.integers(4, 30),
                  st.floats(50.0, 3000.0), st.floats(0.0, 1.5))


def start(problem: RoutingProblem) -> tuple[np.ndarray, np.ndarray, list[int]]:
    nodes, _ = split_unroutable(problem)
    routes = solve_nn2opt(problem).routes
    R, size = to_arrays(routes, len(routes) + 2, problem.n_hovers + 1)
    return R, size, nodes


@settings(max_examples=60, deadline=None)
@given(problem=TIGHT)
def test_descent_keeps_every_route_flyable(problem):
    R, size, nodes = start(problem)
    assert all_fit(problem, R, size)
    before = kernels.total_length(R, size, R.shape[0], problem.dist)
    nb, _ = neighbour_lists(problem, nodes, 8)
    kernels.local_search(R, size, R.shape[0], None, *kernel_args(problem), nb,
                         np.asarray(nodes, dtype=np.int64), True, kernels.ALL_MOVES)
    routes = from_arrays(R, size)
    assert all_fit(problem, R, size), [problem.route_fits(r) for r in routes]
    assert sorted(i for r in routes for i in r) == nodes
    after = kernels.total_length(R, size, R.shape[0], problem.dist)
    assert after == np.float64(sum(problem.route_length(r) for r in routes)) or \
        abs(after - sum(problem.route_length(r) for r in routes)) < 1e-6
    assert after <= before + 1e-6


def test_or_opt_between_routes_counts_the_segment_length():
    """A two-point segment whose inner edge is long must not move to a route that has
    room only for its connecting edges (the cause of routes over battery)."""
    xy = np.array([[0, 0], [100, 0], [100, 60], [0, 100], [60, 100]], dtype=float)
    demand = np.array([0, 1, 1, 1, 1], dtype=float)
    hover_m = np.zeros(5)
    p = RoutingProblem(xy, demand, hover_m, 10.0, 330.0)
    routes = [[1, 2], [3, 4]]
    assert all(p.route_fits(r) for r in routes)
    R, size = to_arrays(routes, 3, 5)
    nb, _ = neighbour_lists(p, [1, 2, 3, 4], 4)
    kernels.local_search(R, size, 3, None, *kernel_args(p), nb, np.array([1, 2, 3, 4]), True,
                         kernels.ALL_MOVES)
    assert all_fit(p, R, size), from_arrays(R, size)


@pytest.mark.parametrize("move", [kernels.RELOCATE, kernels.SWAP, kernels.TWO_OPT,
                                  kernels.TWO_OPT_STAR])
@settings(max_examples=25, deadline=None)
@given(problem=TIGHT)
def test_each_move_alone_shortens_and_keeps_routes_flyable(move, problem):
    """One move kind at a time: every applied move is within battery and storage, the
    reported length is the recomputed one, and the plan only gets shorter."""
    R, size, nodes = start(problem)
    before = kernels.total_length(R, size, R.shape[0], problem.dist)
    nb, _ = neighbour_lists(problem, nodes, 8)
    applied = kernels.local_search(R, size, R.shape[0], None, *kernel_args(problem), nb,
                                   np.asarray(nodes, dtype=np.int64), True, move)
    routes = from_arrays(R, size)
    assert all_fit(problem, R, size)
    assert sorted(i for r in routes for i in r) == nodes
    after = kernels.total_length(R, size, R.shape[0], problem.dist)
    assert abs(after - sum(problem.route_length(r) for r in routes)) < 1e-6
    assert after <= before + 1e-9
    if applied:
        assert after < before
    else:
        assert after == before


def test_two_opt_alone_never_moves_a_hover_point_between_routes():
    problem = tight_problem(3, 20, 800.0, 0.8)
    R, size, nodes = start(problem)
    members = [set(r) for r in from_arrays(R, size)]
    nb, _ = neighbour_lists(problem, nodes, 8)
    kernels.local_search(R, size, R.shape[0], None, *kernel_args(problem), nb,
                         np.asarray(nodes, dtype=np.int64), True, kernels.TWO_OPT)
    assert [set(r) for r in from_arrays(R, size)] == members
