"""Quality mode on regions (large K): a region is a few neighbouring routes, its
sub-problem holds only their hover points, a sub-plan merged back keeps every hover point
once, and the loop on regions returns a feasible plan no worse than its start, having
called the MCP tools on sub-instances (many calls, each with few hover points)."""

import numpy as np

from uavwpt.solvers.agentic.backends import OfflineBackend
from uavwpt.solvers.agentic.loop import AgenticConfig, solve_agentic
from uavwpt.solvers.agentic.models import Instance
from uavwpt.solvers.agentic.regions import RegionQueue, region_of
from uavwpt.solvers.agentic.tools import evaluate_routes
from uavwpt.solvers.routing.heuristic import solve_heuristic
from uavwpt.solvers.routing.problem import RoutingProblem

FJ = 7.5


def problem(n: int = 120, seed: int = 0) -> RoutingProblem:
    rng = np.random.default_rng(seed)
    xy = np.vstack([[0.0, 500.0], rng.uniform(0, 1000, (n, 2))])  # depot at the edge
    return RoutingProblem(
        xy, np.r_[0.0, rng.uniform(0.5, 2.0, n)], np.r_[0.0, rng.uniform(20, 120, n)], 8.0, 6000.0
    )


def test_a_region_is_the_seed_and_its_nearest_routes_and_merges_back():
    p = problem()
    routes = solve_heuristic(p, time_limit_s=5, seed=0, max_iterations=20).routes
    region = region_of(p, routes, 2, max_hover_points=30)
    assert region.routes[0] == 2 and len(region.routes) >= 2
    assert len(region.nodes) <= max(30, sum(len(routes[r]) for r in region.routes[:2]))
    sub = region.sub_problem(p)
    assert sub.n_hovers == len(region.nodes) and sub.max_routes == len(region.routes)
    local = region.sub_routes(routes)
    assert sorted(i for r in local for i in r) == list(range(1, sub.n_hovers + 1))
    # the sub-plan's length is the region's length in the whole plan
    assert np.isclose(
        sum(sub.route_length(r) for r in local),
        sum(p.route_length(routes[r]) for r in region.routes),
    )
    merged = region.merged(routes, [list(reversed(r)) for r in local])
    assert sorted(i for r in merged for i in r) == list(range(1, p.n_hovers + 1))
    assert len(merged) == len(routes)


def test_the_queue_visits_every_route_then_is_empty():
    p = problem()
    routes = solve_heuristic(p, time_limit_s=5, seed=0, max_iterations=20).routes
    q = RegionQueue(p)
    q.reset(routes)
    seen = []
    while (i := q.next_seed(routes)) is not None:
        seen.append(i)
    assert sorted(seen) == list(range(len(routes)))


def test_region_rounds_give_a_feasible_plan_no_worse_than_the_start():
    p = problem(120, seed=5)
    start = solve_heuristic(p, time_limit_s=5, seed=0, max_iterations=10).routes
    start_len = sum(p.route_length(r) for r in start)
    cfg = AgenticConfig(
        time_limit_s=60, tool_time_s=0.2, decompose_above=50, region_hover_points=30
    )
    res = solve_agentic(p, FJ, cfg, OfflineBackend(), start)
    assert evaluate_routes(Instance.of(p, FJ), res.routes).feasible
    assert sorted(i for r in res.routes for i in r) == list(range(1, 121))
    assert res.length_m <= start_len + 1e-6
    assert res.stopped_by == "converged"  # every region tried at every size, no clock
    assert res.tool_calls["improve_routes"] == res.rounds >= len(start)
    # the start, each region's sub-plan, the final plan
    assert res.tool_calls["evaluate_plan"] == res.rounds + 2
    sizes = {h["region_size"] for h in res.history if "region_size" in h}
    assert sizes == {30, 60, 120}  # regions grew to the whole plan
