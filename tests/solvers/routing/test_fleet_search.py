"""The fleet search's parts: rows trimmed to the used ones and a few spare, routes the
plan can do without dropped, runs repeated from their best plan."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from instances import FLEET, fleet_problem, fleet_start

from uavwpt.solvers.routing import _kernels as kernels
from uavwpt.solvers.routing.encoding import all_fit, from_arrays, kernel_args, to_arrays
from uavwpt.solvers.routing.fleet import _EarlierFound, drop_routes, solve_fleet, trim_rows
from uavwpt.solvers.routing.problem import RoutingProblem
from uavwpt.solvers.routing.search import DEFAULT_HEURISTIC
from uavwpt.solvers.routing.stop import MaxIterations

DATA = Path(__file__).parent.parent / "data"


def cost(problem, R, size, rtype) -> float:
    D, _, _, _, scale, exc = kernel_args(problem)
    return kernels.total_cost(R, size, rtype.shape[0], rtype, D, scale, exc)


def test_trim_rows_keeps_every_route_and_two_empty_rows_of_each_type():
    problem = fleet_problem(1, 12, 400.0)
    rtype = np.array([0, 0, 0, 0, 1, 1, 1, 1, 1], dtype=np.int64)
    depots = np.array([problem.types[t].depot for t in rtype])
    routes = [[1, 2], [], [], [], [3], [], [4, 5], [], []]
    R, size = to_arrays(routes, len(routes), problem.n_nodes, depots)
    R2, size2, rt2 = trim_rows(R, size, rtype, 2)
    assert from_arrays(R2, size2) == [[1, 2], [3], [4, 5]]
    assert rt2.tolist() == [0, 0, 0, 1, 1, 1, 1]  # rows in order: 2 empty per type
    assert (size2 == 0).sum() == 4


def test_a_route_whose_hover_points_fit_elsewhere_at_no_cost_is_dropped():
    # a route cut in two: flown whole it costs less (one flight out and home, not two)
    problem = fleet_problem(3, 8, 300.0)
    R, size, rtype, routed = fleet_start(problem)
    rows = [R[r, 1 : size[r] + 1].tolist() for r in range(len(size))]
    whole = next(r for r in range(len(size)) if size[r] >= 2)
    spare = next(r for r in range(len(size)) if size[r] == 0 and rtype[r] == rtype[whole])
    rows[whole], rows[spare] = rows[whole][:1], rows[whole][1:]
    depots = np.array([problem.types[t].depot for t in rtype])
    R2, size2 = to_arrays(rows, len(rows), problem.n_nodes, depots)
    before = cost(problem, R2, size2, rtype)
    R3, size3, rt3 = drop_routes(problem, R2, size2, rtype, routed, 12)
    assert len(from_arrays(R3, size3)) < len(from_arrays(R2, size2))
    assert cost(problem, R3, size3, rt3) < before
    assert all_fit(problem, R3, size3, rt3)
    assert sorted(i for r in from_arrays(R3, size3) for i in r) == routed


@settings(max_examples=25, deadline=None)
@given(FLEET)
def test_dropping_routes_never_costs_more_and_every_route_still_fits(problem):
    R, size, rtype, routed = fleet_start(problem)
    if not routed:
        return
    before = cost(problem, R, size, rtype)
    R2, size2, rt2 = drop_routes(problem, R, size, rtype, routed, 12)
    assert cost(problem, R2, size2, rt2) <= before + 1e-6
    assert len(from_arrays(R2, size2)) <= len(from_arrays(R, size))
    assert all_fit(problem, R2, size2, rt2)
    assert sorted(i for r in from_arrays(R2, size2) for i in r) == routed
    for r in range(len(size2)):  # each row still has its type's depot at both ends
        depot = problem.types[int(rt2[r])].depot
        assert R2[r, 0] == depot == R2[r, size2[r] + 1]


def test_runs_repeated_from_their_best_plan_search_on_and_stay_deterministic():
    problem = fleet_problem(5, 40, 800.0)
    once = dataclasses.replace(DEFAULT_HEURISTIC, fleet_reheats=0, fleet_reheat_gain=1.0)
    more = dataclasses.replace(DEFAULT_HEURISTIC, fleet_reheats=3, fleet_reheat_gain=0.0)
    a = solve_fleet(problem, MaxIterations(100_000), seed=2, restarts=0, params=once)
    b = solve_fleet(problem, MaxIterations(100_000), seed=2, restarts=0, params=more)
    again = solve_fleet(problem, MaxIterations(100_000), seed=2, restarts=0, params=more)
    assert b.iterations > a.iterations  # at least 3 more runs, each to its convergence
    assert (b.routes, b.route_types) == (again.routes, again.route_types)
    assert a.stopped_by == b.stopped_by == "converged"


def battery_fleet_4():
    """A battery-bound fleet from three depots (K=188) whose converged search, routes
    free, keeps a route of one hover point. Its hover points are given (LS-FCM's, frozen:
    they differ by a few between CPUs)."""
    from uavwpt.schema.request import ExplicitHoverPoint, HoverPointSpec
    from uavwpt.solvers.generate import generate_battery_fleet_layout
    from uavwpt.solvers.pipeline import stages_before_routing
    from uavwpt.solvers.prepare import layout_of

    frozen = json.loads((DATA / "battery-fleet-4-hover-points.json").read_text())
    points = [ExplicitHoverPoint(**p) for p in frozen["points"]]
    req = generate_battery_fleet_layout(4).model_copy(
        update={"hover_points": HoverPointSpec(points=points)}
    )
    return stages_before_routing(layout_of(req))[2]


def search_energy(problem, res) -> float:
    """The search's cost of a result: scaled length plus each type's hover excess."""
    _, _, _, _, scale, exc = kernel_args(problem)
    return sum(
        float(scale[t]) * problem.route_length(r, t) + float(exc[t, r].sum())
        for r, t in zip(res.routes, res.route_types, strict=True)
    )


FREE = dataclasses.replace(DEFAULT_HEURISTIC, fleet_route_cost=0.0)


def test_the_route_minimising_phase_empties_a_small_route_for_little_energy():
    """Routes free: the phase places the one-point route's hover point in the others (no
    row left to open) for at most fleet_route_worth more energy; every route fits, every
    point is routed."""
    problem = battery_fleet_4()
    stop = MaxIterations(10**7)
    without = solve_fleet(problem, stop, params=dataclasses.replace(FREE, fleet_fewer_tries=0))
    got = solve_fleet(problem, stop, params=FREE)
    assert min(len(r) for r in without.routes) <= 2
    assert len(got.routes) < len(without.routes)
    assert (
        search_energy(problem, got)
        <= search_energy(problem, without) * (1 + FREE.fleet_route_worth) + 1e-6
    )
    assert all(problem.route_fits(r, t) for r, t in zip(got.routes, got.route_types, strict=True))
    assert sorted(i for r in got.routes for i in r) == sorted(i for r in without.routes for i in r)


def test_the_phases_tries_side_by_side_give_one_plan_on_every_call():
    """The phase's tries run on two threads; the plan taken is the first in order that
    gives a route fewer, whichever try ends first."""
    problem = battery_fleet_4()
    stop = MaxIterations(10**7)
    plans = [solve_fleet(problem, stop, params=FREE) for _ in range(3)]
    assert len({(tuple(map(tuple, p.routes)), tuple(p.route_types)) for p in plans}) == 1
    assert len({p.iterations for p in plans}) == 1  # the tries up to the plan taken


def test_a_later_try_stops_once_an_earlier_one_has_found_its_plan():
    found = [False, False, False]
    assert not _EarlierFound(found, 2)(0, 1.0)
    found[2] = True  # a try's own plan, or a later one's, stops nothing before it
    assert not _EarlierFound(found, 2)(0, 1.0) and not _EarlierFound(found, 0)(0, 1.0)
    found[1] = True
    assert _EarlierFound(found, 2)(0, 1.0) and not _EarlierFound(found, 1)(0, 1.0)


def bent_fleet_problem() -> RoutingProblem:
    """fleet_problem(2, 30, 600) with its legs given, a fifth of the hover-to-hover legs
    unreachable (as round a no-fly zone) and the rest 10% longer than straight."""
    from uavwpt.solvers.routing.problem import UNREACHABLE_M

    straight = fleet_problem(2, 30, 600.0)
    rng = np.random.default_rng(1)
    dist = straight.dist * 1.1
    hovers = np.arange(1, straight.n_hovers + 1)
    cut = rng.random((hovers.size, hovers.size)) < 0.2
    cut = np.triu(cut, 1) | np.triu(cut, 1).T
    dist[np.ix_(hovers, hovers)] = np.where(cut, UNREACHABLE_M, dist[np.ix_(hovers, hovers)])
    return RoutingProblem(
        straight.xy,
        straight.demand,
        straight.hover_m,
        straight.cap_data,
        straight.cap_len,
        straight.max_routes,
        straight.types,
        straight.n_depots,
        dist,
    )


@pytest.mark.parametrize("bent", [False, True])
def test_a_priced_route_is_longer_by_its_price_and_fits_where_it_fitted(bent):
    """Random routes of 1-7 hover points, some within their battery and some not (on
    legs given round zones, some through an unreachable leg): the priced problem's route
    is route_m longer and fits exactly where the route fitted."""
    problem = bent_fleet_problem() if bent else fleet_problem(2, 30, 600.0)
    priced = problem.priced(250.0)
    rng = np.random.default_rng(0)
    fitted = []
    for _ in range(200):
        t = int(rng.integers(len(problem.types)))
        route = rng.permutation(np.arange(1, problem.n_hovers + 1))[: int(rng.integers(1, 8))]
        assert np.isclose(priced.route_length(route, t), problem.route_length(route, t) + 250)
        fitted.append(problem.route_fits(route, t))
        assert priced.route_fits(route, t) == fitted[-1]
    assert 0 < sum(fitted) < len(fitted)  # both kinds tried
    for t in range(len(problem.types)):
        assert np.array_equal(priced.alone_fits(t), problem.alone_fits(t))
    assert priced.route_length([], 0) == 0.0  # a route not flown costs nothing
    assert priced.route_m == 250.0 and priced.priced(50.0).route_m == 300.0


def test_priced_routes_keep_no_small_route_even_without_the_phase():
    """With routes priced (the default) the search alone leaves no route of one or two
    hover points on the layout where free routes keep one, at no more energy than the
    free search plus one route's price per route it saves."""
    from uavwpt.solvers.routing.fleet import fleet_rows, route_price_m, split_fleet

    problem = battery_fleet_4()
    stop = MaxIterations(10**7)
    free = solve_fleet(problem, stop, params=dataclasses.replace(FREE, fleet_fewer_tries=0))
    priced = solve_fleet(
        problem, stop, params=dataclasses.replace(DEFAULT_HEURISTIC, fleet_fewer_tries=0)
    )
    assert min(len(r) for r in free.routes) <= 2 < min(len(r) for r in priced.routes)
    assert len(priced.routes) < len(free.routes)
    nodes, _ = split_fleet(problem)
    rtype = fleet_rows(problem, nodes)
    depots = np.array([problem.types[t].depot for t in rtype], dtype=np.int64)
    price_m = route_price_m(problem, nodes, rtype, depots, 0, DEFAULT_HEURISTIC)
    saved = len(free.routes) - len(priced.routes)
    assert (
        search_energy(problem, priced)
        <= search_energy(problem, free)
        + saved
        * price_m
        * max(float(t.flight_j_per_m) for t in problem.types)
        / float(problem.types[0].flight_j_per_m)
        + 1e-6
    )
    assert all(
        problem.route_fits(r, t) for r, t in zip(priced.routes, priced.route_types, strict=True)
    )


def test_progress_shows_the_plans_own_energy_not_its_price():
    """The progress events of a priced search carry the unpriced cost: the last best
    shown is the returned plan's own (the price of its 8-9 routes would add ~2.5%)."""
    problem = battery_fleet_4()
    shown: list[float] = []
    got = solve_fleet(
        problem,
        MaxIterations(10**7),
        progress=lambda p: shown.append(p.best_length_m),
        params=dataclasses.replace(DEFAULT_HEURISTIC, fleet_fewer_tries=0),
    )
    assert shown
    assert min(shown) == pytest.approx(search_energy(problem, got), rel=1e-3)
