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
