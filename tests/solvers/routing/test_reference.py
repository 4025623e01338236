"""Against PyVRP on small battery-bound instances: whenever PyVRP finds a feasible plan in a
few seconds (every hover point routed, within battery, storage and the UAV cap), the
heuristic finds one too, and not much longer."""

import numpy as np
import pytest

from uavwpt.solvers.routing.heuristic import solve_heuristic
from uavwpt.solvers.routing.problem import RoutingProblem

pyvrp = pytest.importorskip("pyvrp")
pytestmark = pytest.mark.filterwarnings("ignore::pyvrp.exceptions.PenaltyBoundWarning")
from uavwpt.solvers.routing.reference import NoFeasiblePlan, pyvrp_routes  # noqa: E402


def battery_bound(seed: int) -> RoutingProblem:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(6, 21))
    side = float(rng.choice([500.0, 1500.0, 3000.0]))
    depot = rng.choice([0.0, 0.5]) * side
    xy = np.vstack([[depot, depot], rng.uniform(0, side, (n, 2))])
    demand = np.r_[0.0, rng.uniform(0.5, 4.0, n)]
    hover_m = np.r_[0.0, rng.uniform(20, 400, n)]
    dist0 = np.hypot(*(xy[1:] - xy[0]).T)
    cap_len = float((2 * dist0 + hover_m[1:]).max() * rng.uniform(1.0, 2.5))
    max_routes = int(rng.integers(2, 8)) if rng.random() < 0.5 else None
    return RoutingProblem(xy, demand, hover_m, 20.0, cap_len, max_routes)


@pytest.mark.parametrize("seed", range(12))
def test_heuristic_is_feasible_where_pyvrp_is(seed):
    p = battery_bound(seed)
    try:
        ref = pyvrp_routes(p, 2.0, 0)
    except NoFeasiblePlan:
        pytest.skip("PyVRP found no feasible plan in 2 s")
    assert sorted(i for r in ref for i in r) == list(range(1, p.n_hovers + 1))
    res = solve_heuristic(p, time_limit_s=5.0, seed=0)
    assert not res.unrouted, res.unrouted
    assert all(p.route_fits(r) for r in res.routes)
    assert p.max_routes is None or len(res.routes) <= p.max_routes
    ours = sum(p.route_length(r) for r in res.routes)
    theirs = sum(p.route_length(r) for r in ref)
    assert ours <= theirs * 1.02


@pytest.mark.parametrize("seed", range(6))
def test_vroom_plans_fit_our_battery_and_storage(seed):
    """VROOM's model of P2 (battery as the time window, hover energy as service) gives
    plans that are feasible for us too, every hover point routed once."""
    pytest.importorskip("vroom")
    from uavwpt.solvers.routing.reference import vroom_routes

    p = battery_bound(seed)
    try:
        routes = vroom_routes(p, 0, 1)
    except NoFeasiblePlan:
        pytest.skip("VROOM left hover points out")
    assert sorted(i for r in routes for i in r) == list(range(1, p.n_hovers + 1))
    assert all(p.route_fits(r) for r in routes)
    assert p.max_routes is None or len(routes) <= p.max_routes


def test_pyvrp_fleet_plans_fit_each_type():
    """One vehicle type and profile per UAV type: PyVRP's fleet plans are within each
    type's battery and storage, and no better than ours by more than a little."""
    from uavwpt.solvers.routing.problem import FleetType
    from uavwpt.solvers.routing.reference import pyvrp_fleet_routes

    rng = np.random.default_rng(3)
    hover_xy = rng.uniform(0, 1000, (16, 2))
    hover_j = rng.uniform(500, 5000, 16)
    p = RoutingProblem.for_fleet(
        np.array([[0.0, 0.0], [1000.0, 1000.0]]),
        hover_xy,
        rng.uniform(0.5, 2.0, 16),
        [
            FleetType("a", 8.0, 60_000.0, 7.5, hover_j, 0, 3),
            FleetType("b", 6.0, 50_000.0, 4.0, 1.5 * hover_j, 1, 3),
        ],
    )
    routes, types = pyvrp_fleet_routes(p, 2.0, 0)
    assert sorted(i for r in routes for i in r) == list(range(1, 17))
    assert all(p.route_fits(r, t) for r, t in zip(routes, types, strict=True))

    def energy(routes, types):
        return sum(
            p.types[t].flight_j_per_m * (p.route_length(r, t) + p.types[t].hover_m[r].sum())
            for r, t in zip(routes, types, strict=True)
        )

    ours = solve_heuristic(p, time_limit_s=120.0, seed=0)  # converges; the cap only
    assert ours.stopped_by == "converged"  # leaves room for compiling the fleet kernels
    assert not ours.unrouted
    assert energy(ours.routes, ours.route_types) <= energy(routes, types) * 1.01


def airport_problem(seed: int, zone: bool = True) -> RoutingProblem:
    """The paper's K=100 layout flown from a depot at the west edge round an airport disc
    (r 150 m) in the middle (without it: `zone` False): the routing problem as the pipeline
    builds it, over the hover points one UAV serves alone."""
    import json
    import math

    from uavwpt.schema.request import parse_layout
    from uavwpt.solvers.airspace.hover import keep_clear
    from uavwpt.solvers.generate import generate_layout
    from uavwpt.solvers.hover_points import choose_hover_points
    from uavwpt.solvers.pipeline import allocate_by_type, plan_legs, routing_problem
    from uavwpt.solvers.prepare import prepare

    ring = [
        [500 + 150 * math.cos(t), 500 + 150 * math.sin(t)]
        for t in np.linspace(0, 2 * np.pi, 20, endpoint=False)
    ]
    body = json.loads(generate_layout(500, 100, seed=seed).model_dump_json())
    body |= {"hover_points": {"count": 100}, "depot": {"x": 0.0, "y": 500.0}}
    if zone:
        body["no_fly_zones"] = [
            {"id": "airport", "polygon": {"type": "Polygon", "coordinates": [ring + ring[:1]]}}
        ]
    layout = prepare(parse_layout(body))
    hp = keep_clear(choose_hover_points(layout), layout, layout.params)
    allocs = allocate_by_type(layout, hp)
    nodes = np.flatnonzero(np.bincount(hp.labels[hp.labels >= 0], minlength=hp.xy.shape[0]) > 0)
    problem = routing_problem(
        hp, layout, [a.hover_energy_j for a in allocs], nodes, plan_legs(layout, hp)
    )
    return problem.sub(np.flatnonzero(problem.alone_fits()), problem.max_routes)


def test_on_legs_round_a_zone_the_heuristic_is_within_half_a_percent_of_pyvrp():
    # seed 2 was 4.4% over PyVRP before the search with its depot off-centre got more starts
    # and patience (the depot is at the middle of an edge, the airport disc in the middle)
    p = airport_problem(2)
    assert p.bent
    ref = pyvrp_routes(p, 5.0, 0)
    res = solve_heuristic(p, time_limit_s=10.0, seed=0)
    assert res.stopped_by == "converged" and not res.unrouted
    ours = sum(p.route_length(r) for r in res.routes)
    assert ours <= 1.005 * sum(p.route_length(r) for r in ref)


def test_from_a_depot_at_the_edge_the_heuristic_is_within_half_a_percent_of_pyvrp():
    # 2.9% over PyVRP 30 s before a depot off its hover points' centre got the stronger
    # search and sweep starts spread over the angles the hover points fill (0.08% after)
    p = airport_problem(3, zone=False)
    assert not p.bent and p.depot_offset(list(range(1, p.n_hovers + 1))) > 1.0
    ref = pyvrp_routes(p, 5.0, 0)
    res = solve_heuristic(p, time_limit_s=10.0, seed=0)
    assert res.stopped_by == "converged" and not res.unrouted
    ours = sum(p.route_length(r) for r in res.routes)
    assert ours <= 1.005 * sum(p.route_length(r) for r in ref)
