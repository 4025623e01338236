"""The one cost model: a route's length, fit, energy and duration, and what one UAV can serve
alone, on directed legs; the routing problem and the sorties ask it."""

import numpy as np
import pytest

from uavwpt.schema.params import DEFAULT_PARAMS
from uavwpt.solvers.costs import (
    FleetCosts,
    TypeCosts,
    over_alone,
    round_trip_j,
    straight_trip_j,
)
from uavwpt.solvers.routing.problem import RoutingProblem


def directed(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    legs = rng.uniform(10.0, 100.0, (n, n))
    np.fill_diagonal(legs, 0.0)
    return legs


def fleet(legs: np.ndarray, cap_len: float = 400.0) -> FleetCosts:
    n = legs.shape[0]
    hover_m = np.r_[0.0, np.full(n - 1, 5.0)]
    stays = np.r_[0.0, np.full(n - 1, 30.0)]
    t = TypeCosts("a", 3.0, cap_len, hover_m, 7.5, 0, None, 10.0, stays)
    return FleetCosts(legs, np.r_[0.0, np.ones(n - 1)], (t,))


def test_a_route_is_costed_in_the_direction_it_flies() -> None:
    legs = directed(6, 1)
    costs = fleet(legs)
    route = [1, 2, 3]
    forward = legs[0, 1] + legs[1, 2] + legs[2, 3] + legs[3, 0]
    back = legs[0, 3] + legs[3, 2] + legs[2, 1] + legs[1, 0]
    assert costs.route_length(route) == pytest.approx(forward, rel=1e-12)
    assert costs.route_length(route[::-1]) == pytest.approx(back, rel=1e-12)
    assert costs.route_length(route) != pytest.approx(costs.route_length(route[::-1]))
    assert costs.route_energy_j(route) == pytest.approx((forward + 15.0) * 7.5, rel=1e-12)
    assert costs.route_duration_s(route) == pytest.approx(forward / 10.0 + 90.0, rel=1e-12)
    assert np.allclose(costs.leg_j(), legs * 7.5) and np.allclose(costs.leg_s(), legs / 10.0)


def test_a_route_fits_by_its_data_and_its_directed_legs() -> None:
    legs = directed(6, 2)
    route = [1, 2, 3]
    need = fleet(legs).route_length(route) + 15.0
    assert fleet(legs, cap_len=need).route_fits(route)
    assert not fleet(legs, cap_len=need * (1 - 1e-9)).route_fits(route)
    assert not fleet(legs, cap_len=1e9).route_fits([1, 2, 3, 4])  # 4 MB of 3


def test_alone_out_and_back_in_each_direction() -> None:
    legs = directed(5, 3)
    costs = fleet(legs, cap_len=float(legs[0, 2] + legs[2, 0] + 5.0))
    fits = costs.alone_fits()
    assert fits[2]
    trips = legs[0] + legs[:, 0] + 5.0
    assert np.array_equal(fits[1:], trips[1:] <= costs.types[0].cap_len)


def test_the_routing_problem_asks_the_cost_model() -> None:
    rng = np.random.default_rng(4)
    xy = rng.uniform(0, 1000, (12, 2))
    problem = RoutingProblem(
        xy, np.r_[0.0, np.ones(11)], np.r_[0.0, np.full(11, 20.0)], 4.0, 3000.0
    )
    routes = [[1, 2, 3, 4], [5, 6, 7], [8, 9, 10, 11]]
    for r in routes:
        assert problem.route_length(r) == problem.costs.route_length(r)
        assert problem.route_fits(r) == problem.costs.route_fits(r)
    assert np.array_equal(problem.alone_fits(), problem.costs.alone_fits())


def test_alone_in_joules_agrees_with_routing_in_metres() -> None:
    rng = np.random.default_rng(5)
    uav = DEFAULT_PARAMS.uav
    depot = np.array([500.0, 500.0])
    xy = rng.uniform(-3000, 4000, (300, 2))
    hover_j = rng.uniform(0, uav.usable_j, 300)
    data = rng.uniform(0, 2 * uav.storage_mb, 300)
    over_data, over_energy = over_alone(
        straight_trip_j(depot, xy, DEFAULT_PARAMS), hover_j, data, uav
    )
    problem = RoutingProblem.from_energy(
        depot, xy, data, hover_j, uav.storage_mb, uav.usable_j, uav.flight_j_per_m
    )
    fits = problem.alone_fits()[1:]
    assert np.array_equal(fits, ~over_data & ~over_energy)
    assert 0 < fits.sum() < 300  # both kinds present: the comparison means something
    out = np.hypot(*(xy[0] - depot))
    assert straight_trip_j(depot, xy[0], DEFAULT_PARAMS) == round_trip_j(out, out, DEFAULT_PARAMS)
