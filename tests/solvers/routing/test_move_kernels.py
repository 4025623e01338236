"""Each move kernel of `_moves` on its own, on every pair (u, v) of a tight instance: an
applied move changes the plan's length by exactly the delta it returns, keeps every route
within battery and storage, and keeps every hover point in exactly one route."""

import numpy as np
import pytest
from hypothesis import given, settings
from test_moves import TIGHT, start

from uavwpt.solvers.routing import _moves as moves
from uavwpt.solvers.routing.encoding import all_fit, from_arrays, kernel_args, to_arrays
from uavwpt.solvers.routing.problem import RoutingProblem


def route_state(problem: RoutingProblem, R: np.ndarray, size: np.ndarray) -> tuple:
    D, demand, w, _, _ = kernel_args(problem)
    place, totals, prefix, buf = moves.new_state(R, D.shape[0])
    for r in range(R.shape[0]):
        moves.rebuild(r, R, size, place, totals, prefix, D, demand, w)
    return place, totals, prefix, buf


def apply(kind: str, problem: RoutingProblem, u: int, v: int, R, size) -> float:
    """Call one move kernel the way the descent does; returns its delta."""
    D, demand, w, cap_data, cap_len = kernel_args(problem)
    place, totals, prefix, buf = route_state(problem, R, size)
    same_route = place[moves.ROUTE, u] == place[moves.ROUTE, v]
    if kind == "relocate":
        return moves.relocate(u, v, R, size, place, totals, prefix, buf, D, cap_data,
                              cap_len)
    if kind == "swap":
        return moves.swap(u, v, R, place, totals, D, demand, w, cap_data, cap_len)
    if kind == "two_opt":
        return moves.two_opt(u, v, R, place, D) if same_route else 0.0
    return 0.0 if same_route else moves.two_opt_star(u, v, R, size, place, totals, prefix,
                                                     buf, D, cap_data, cap_len)


def plan_length(problem: RoutingProblem, R, size) -> float:
    return sum(problem.route_length(r) for r in from_arrays(R, size))


@pytest.mark.parametrize("kind", ["relocate", "swap", "two_opt", "two_opt_star"])
@settings(max_examples=15, deadline=None)
@given(problem=TIGHT)
def test_move_delta_is_the_length_change_and_routes_stay_flyable(kind, problem):
    R0, size0, nodes = start(problem)
    before = plan_length(problem, R0, size0)
    for u in nodes:
        for v in nodes:
            if u == v:
                continue
            R, size = R0.copy(), size0.copy()
            delta = apply(kind, problem, u, v, R, size)
            if delta == 0.0:
                assert (R == R0).all() and (size == size0).all()
                continue
            assert delta < 0
            assert plan_length(problem, R, size) - before == pytest.approx(delta, abs=1e-6)
            assert all_fit(problem, R, size)
            assert sorted(i for r in from_arrays(R, size) for i in r) == nodes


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
