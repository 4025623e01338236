import itertools

import numpy as np
import pytest

from uavwpt.solvers.routing import _kernels as kernels
from uavwpt.solvers.routing.construction import nearest_neighbour, savings
from uavwpt.solvers.routing.encoding import to_arrays
from uavwpt.solvers.routing.heuristic import solve_heuristic, sweep
from uavwpt.solvers.routing.nn2opt import solve_nn2opt, two_opt
from uavwpt.solvers.routing.problem import RoutingProblem
from uavwpt.solvers.routing.search import DEFAULT_HEURISTIC, run_ils
from uavwpt.solvers.routing.stop import FirstOf, NoImprovement


def random_problem(n=60, seed=0, cap_data=8.0, cap_len=4000.0, max_routes=None):
    rng = np.random.default_rng(seed)
    xy = np.vstack([[500.0, 500.0], rng.uniform(0, 1000, (n, 2))])
    demand = np.r_[0.0, rng.uniform(0.5, 2.0, n)]
    hover = np.r_[0.0, rng.uniform(20, 120, n)]
    return RoutingProblem(xy, demand, hover, cap_data, cap_len, max_routes)


def total(problem, routes):
    return sum(problem.route_length(r) for r in routes)


def check_solution(problem, routes, unrouted=()):
    seen = sorted(i for r in routes for i in r) + sorted(i for i, _ in unrouted)
    assert sorted(seen) == list(range(1, problem.n_hovers + 1))
    for r in routes:
        assert problem.route_fits(r), r


@pytest.mark.parametrize("seed", range(3))
def test_constructions_respect_both_capacities(seed):
    p = random_problem(seed=seed)
    nodes = list(range(1, p.n_hovers + 1))
    check_solution(p, savings(p, nodes))
    check_solution(p, nearest_neighbour(p, nodes))


@pytest.mark.parametrize("seed", range(3))
def test_heuristic_is_feasible_and_beats_its_baselines(seed):
    p = random_problem(seed=seed)
    nodes = list(range(1, p.n_hovers + 1))
    res = solve_heuristic(p, time_limit_s=5.0, seed=seed, max_iterations=300)
    check_solution(p, res.routes, res.unrouted)
    assert total(p, res.routes) < total(p, savings(p, nodes)) - 1.0
    base = solve_nn2opt(p)
    check_solution(p, base.routes, base.unrouted)
    assert total(p, res.routes) < total(p, base.routes)


def test_same_seed_and_iterations_give_the_same_routes():
    p = random_problem(seed=5)
    a = solve_heuristic(p, time_limit_s=30, seed=7, max_iterations=120)
    b = solve_heuristic(p, time_limit_s=30, seed=7, max_iterations=120)
    assert a.routes == b.routes


def test_single_uav_tsp_reaches_the_optimum_of_a_circle():
    angles = np.linspace(0, 2 * np.pi, 41)[:-1]
    rng = np.random.default_rng(1)
    order = rng.permutation(40)
    xy = np.vstack([[0.0, 0.0], np.c_[np.cos(angles), np.sin(angles)][order] * 100 + [0, 100]])
    p = RoutingProblem(xy, np.zeros(41), np.zeros(41), np.inf, np.inf, 1)
    res = solve_heuristic(p, time_limit_s=5, seed=0, max_iterations=200)
    assert len(res.routes) == 1
    # optimal: the polygon through all 40 points, the depot sits on the circle at angle 270 deg
    polygon = 40 * 2 * 100 * np.sin(np.pi / 40)
    assert total(p, res.routes) == pytest.approx(polygon, rel=1e-6)


def test_two_opt_removes_crossings():
    d = random_problem(n=30, seed=2).dist
    route = list(range(1, 31))
    better = two_opt(d, route)
    assert sorted(better) == route
    seq = [0, *better, 0]
    length = sum(d[a, b] for a, b in itertools.pairwise(seq))
    seq0 = [0, *route, 0]
    assert length < sum(d[a, b] for a, b in itertools.pairwise(seq0))
    # no improving 2-opt move is left
    m = len(seq)
    for i in range(m - 3):
        for j in range(i + 2, m - 1):
            delta = (
                d[seq[i], seq[j]]
                + d[seq[i + 1], seq[j + 1]]
                - d[seq[i], seq[i + 1]]
                - d[seq[j], seq[j + 1]]
            )
            assert delta > -1e-6


def test_a_tight_uav_cap_is_reported_with_the_reason():
    p = random_problem(n=40, seed=1, cap_data=8.0, max_routes=2)
    res = solve_heuristic(p, time_limit_s=0.5, seed=0, max_iterations=50)
    assert len(res.routes) <= 2
    check_solution(p, res.routes, res.unrouted)
    assert res.unrouted
    assert all("max_uavs=2" in why.text and why.code == "uav_limit" for _, why in res.unrouted)


def test_hover_points_no_uav_can_serve_alone_are_unrouted():
    p = random_problem(n=10, seed=1)
    demand = p.demand.copy()
    demand[3] = 100.0
    p2 = RoutingProblem(p.xy, demand, p.hover_m, p.cap_data, p.cap_len)
    res = solve_heuristic(p2, time_limit_s=0.5, seed=0, max_iterations=20)
    assert [i for i, _ in res.unrouted] == [3]
    assert "storage" in res.unrouted[0][1].text
    assert res.unrouted[0][1].code == "storage_exceeded_alone"
    check_solution(p2, res.routes, res.unrouted)


def sweep_by_recount(problem, nodes, n_routes, offset_rad=0.0):
    """sweep as the plain algorithm: every trial route recounted by route_fits."""
    rel = problem.xy[nodes] - problem.xy[0]
    angle = np.mod(np.arctan2(rel[:, 1], rel[:, 0]) - offset_rad, 2 * np.pi)
    order = [nodes[i] for i in np.argsort(angle, kind="stable")]
    per = max(1, int(np.ceil(len(order) / n_routes)))
    routes = [[]]
    for node in order:
        trial = [*routes[-1], node]
        if routes[-1] and (len(routes[-1]) >= per or not problem.route_fits(trial)):
            routes.append([node])
        else:
            routes[-1] = trial
    return routes


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_sweep_by_running_sums_cuts_where_the_recount_does(seed):
    """Also with the battery or the storage exactly at a route's total (where the running
    sums hand over to the recount), with hover points that fit no route alone, and with
    no limits."""
    base = random_problem(n=70, seed=seed, cap_data=6.0, cap_len=3000.0)
    nodes = list(range(1, base.n_hovers + 1))
    first = sweep_by_recount(base, nodes, 3, 0.5 * seed)[0]
    exact_len = base.route_length(first) + float(base.hover_m[first].sum())
    exact_data = float(base.demand[first].sum())
    for cap_data, cap_len in (
        (6.0, 3000.0),
        (6.0, exact_len),
        (exact_data, 3000.0),
        (6.0, 900.0),
        (np.inf, np.inf),
    ):
        problem = RoutingProblem(base.xy, base.demand, base.hover_m, cap_data, cap_len)
        for n_routes in (1, 3, 6):
            assert sweep(problem, nodes, n_routes, 0.5 * seed) == sweep_by_recount(
                problem, nodes, n_routes, 0.5 * seed
            )


def test_a_converged_run_stops_where_its_patience_ends():
    """The run's last batch ends exactly `patience` iterations after the last better plan
    (not at the end of a longer batch), counted from the iteration that found it."""
    problem = random_problem(n=60, seed=3)
    nodes = list(range(1, problem.n_hovers + 1))
    kernels.seed_rng(0)
    start_routes = savings(problem, nodes)
    R, size = to_arrays(start_routes, len(start_routes) + 2, problem.n_hovers + 1)
    calls = []

    def record(iterations, best_length):
        calls.append((iterations, best_length))
        return False

    record.reason = "recorded"
    patience = 37
    stop = FirstOf(record, NoImprovement(patience))
    start = sum(problem.route_length(r) for r in start_routes)
    done = run_ils(
        problem, R, size, nodes, start, 0.0, stop, 0, DEFAULT_HEURISTIC, None, 0.0
    ).iterations
    improved = [it for (it, b), (_, a) in zip(calls[1:], calls, strict=False) if b < a - 1e-7]
    assert improved, "the search found no better plan: the test shows nothing"
    assert done == improved[-1] + patience
    assert calls[-1][0] == done


@pytest.mark.parametrize(
    "bad",
    [
        {"neighbours": 0},
        {"min_anneal": 0},
        {"batch_max": 0},
        {"restarts": -1},
        {"temperature": -0.1},
        {"no_improvement_per_hover": 0.0},
        {"neighbours": 2.5},
        {"fleet_growth": -1.0},
        {"fleet_reheat_gain": -0.1},
        {"first_no_improvement_per_hover": 0.0},
        {"fleet_reheats": -1},
        {"off_centre_restarts": -1},
        {"off_centre_from": -0.5},
    ],
)
def test_heuristic_params_out_of_range_are_refused(bad):
    from uavwpt.solvers.routing.search import HeuristicParams

    with pytest.raises(ValueError, match=next(iter(bad))):
        HeuristicParams(**bad)


def test_off_centre_the_search_restarts_more_and_its_first_run_waits_longer():
    from uavwpt.solvers.routing.search import DEFAULT_HEURISTIC

    off = DEFAULT_HEURISTIC.off_centre()
    assert off.restarts_for(100) == off.restarts_for(50) == DEFAULT_HEURISTIC.off_centre_restarts
    first, later = off.for_run(0), off.for_run(1)
    assert first.no_improvement(100) == 4 * later.no_improvement(100)  # 2 K, K / 2
    assert later.no_improvement(100) == DEFAULT_HEURISTIC.no_improvement(100)
    assert DEFAULT_HEURISTIC.for_run(0) is DEFAULT_HEURISTIC  # depot in the middle: unchanged


def test_the_depot_offset_is_zero_in_the_middle_and_grows_towards_the_edge():
    from uavwpt.solvers.routing.problem import RoutingProblem

    ring = np.array([[np.cos(a), np.sin(a)] for a in np.linspace(0, 2 * np.pi, 8, endpoint=False)])

    def offset(depot):
        xy = np.vstack([depot, 100.0 * ring + 500.0])
        p = RoutingProblem(xy, np.ones(9), np.zeros(9), 10.0, 1e6)
        return p.depot_offset(list(range(1, 9)))

    assert offset([500.0, 500.0]) == pytest.approx(0.0, abs=1e-12)
    assert offset([550.0, 500.0]) == pytest.approx(0.5)
    assert offset([400.0, 500.0]) == pytest.approx(1.0)  # on the ring: its radius away


def test_the_solver_threads_come_from_the_environment(monkeypatch):
    from uavwpt.solvers.threads import THREADS_ENV, pool_threads

    monkeypatch.delenv(THREADS_ENV, raising=False)
    assert pool_threads() == 2
    monkeypatch.setenv(THREADS_ENV, "3")
    assert pool_threads() == 3
    for bad in ("0", "two"):
        monkeypatch.setenv(THREADS_ENV, bad)
        with pytest.raises(ValueError, match=THREADS_ENV):
            pool_threads()


def test_sweep_starts_from_a_depot_at_the_edge_begin_where_the_hover_points_are():
    from uavwpt.solvers.routing.heuristic import sweep_offset

    rng = np.random.default_rng(4)
    pts = rng.uniform(0.0, 1000.0, (60, 2))
    nodes = list(range(1, 61))
    centre = RoutingProblem(np.vstack([[500.0, 500.0], pts]), np.ones(61), np.zeros(61), 10.0, 1e6)
    assert [sweep_offset(centre, nodes, run, 5) for run in (1, 2, 3)] == pytest.approx(
        [0.0, 2 * np.pi / 5, 4 * np.pi / 5]
    )  # no empty sector: as before
    edge = RoutingProblem(np.vstack([[0.0, 500.0], pts]), np.ones(61), np.zeros(61), 10.0, 1e6)
    firsts = []
    for run in range(1, 6):
        order = sweep(edge, nodes, 1, sweep_offset(edge, nodes, run, 5))[0]
        firsts.append(order[0])
    assert len(set(firsts)) == 5  # five different first hover points: five partitions


def test_the_off_centre_search_runs_from_an_edge_depot_unless_the_uav_cap_leaves_points_out():
    import dataclasses

    rng = np.random.default_rng(7)
    xy = np.vstack([[0.0, 500.0], rng.uniform(0.0, 1000.0, (60, 2))])
    demand = np.r_[0.0, np.full(60, 1.0)]

    def solved(max_routes, params):
        p = RoutingProblem(xy, demand, np.zeros(61), 10.0, 1e6, max_routes)
        assert p.depot_offset(list(range(1, 61))) > 1.0
        res = solve_heuristic(p, time_limit_s=30.0, seed=0, params=params)
        return res.routes, res.iterations, res.stopped_by

    never = dataclasses.replace(DEFAULT_HEURISTIC, off_centre_from=None)
    free, free_never = solved(None, DEFAULT_HEURISTIC), solved(None, never)
    assert free[2] == free_never[2] == "converged"
    assert free[1] > free_never[1]  # more runs, a more patient first one
    capped = solved(4, DEFAULT_HEURISTIC)  # 4 routes of 10 leave 20 hover points out
    assert capped == solved(4, never)
