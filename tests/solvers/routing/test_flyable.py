"""What a fleet can fly: the UAV cap and the last check of every route."""

import numpy as np

from uavwpt.solvers.routing.flyable import enforce_route_cap, make_flyable
from uavwpt.solvers.routing.problem import RoutingProblem


def line(n: int = 6, cap_len: float = 1000.0, max_routes: int | None = None) -> RoutingProblem:
    xy = np.vstack([[0.0, 0.0], np.c_[np.arange(1, n + 1) * 50.0, np.zeros(n)]])
    return RoutingProblem(
        xy, np.r_[0.0, np.ones(n)], np.r_[0.0, np.full(n, 10.0)], 3.0, cap_len, max_routes
    )


def test_make_flyable_splits_a_route_over_the_battery():
    p = line()
    over = [[1, 2, 3, 4, 5, 6]]  # 6 MB on a 3 MB UAV, 600 m + 60 m of hover
    unrouted: list = []
    routes = make_flyable(p, over, unrouted)
    assert all(p.route_fits(r) for r in routes)
    assert sorted(i for r in routes for i in r) == [1, 2, 3, 4, 5, 6] and not unrouted


def test_make_flyable_leaves_out_what_the_cap_cannot_carry():
    p = line(max_routes=1)
    unrouted: list = []
    routes = make_flyable(p, [[1, 2, 3, 4, 5, 6]], unrouted)
    assert len(routes) == 1 and p.route_fits(routes[0])
    assert len(routes[0]) + len(unrouted) == 6
    assert all("max_uavs=1" in why.text and why.code == "uav_limit" for _, why in unrouted)


def test_routes_that_fit_come_back_unchanged_and_empty_routes_are_harmless():
    p = line(max_routes=2)
    fine = [[1, 2, 3], [4, 5, 6]]
    assert make_flyable(p, fine, []) == fine
    unrouted: list = []
    assert enforce_route_cap(p, [[1, 2, 3], [], [4, 5, 6]], unrouted) == fine
    assert not unrouted
