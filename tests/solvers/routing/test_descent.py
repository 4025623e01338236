"""The descent (`search.descend`: the ILS kernel's descent from a fresh state) on tight
instances: every accepted move keeps every route within battery and storage, and the
length the search reports is the recomputed one. Each move alone: test_moves."""

import numpy as np
from hypothesis import given, settings
from instances import TIGHT, start

from uavwpt.solvers.routing import _kernels as kernels
from uavwpt.solvers.routing.encoding import (
    all_fit,
    from_arrays,
    to_arrays,
)
from uavwpt.solvers.routing.problem import RoutingProblem
from uavwpt.solvers.routing.search import descend


@settings(max_examples=60, deadline=None)
@given(problem=TIGHT)
def test_descent_keeps_every_route_flyable(problem):
    R, size, nodes = start(problem)
    assert all_fit(problem, R, size)
    before = kernels.total_length(R, size, R.shape[0], problem.dist)
    descend(problem, R, size, None, nodes, 8)
    routes = from_arrays(R, size)
    assert all_fit(problem, R, size), [problem.route_fits(r) for r in routes]
    assert sorted(i for r in routes for i in r) == nodes
    after = kernels.total_length(R, size, R.shape[0], problem.dist)
    assert (
        after == np.float64(sum(problem.route_length(r) for r in routes))
        or abs(after - sum(problem.route_length(r) for r in routes)) < 1e-6
    )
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
    descend(p, R, size, None, [1, 2, 3, 4], 4)
    assert all_fit(p, R, size), from_arrays(R, size)
