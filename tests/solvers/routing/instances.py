"""The routing tests' instances: tight single-type problems (hover points far apart for a
battery of a few out-and-backs) and two-depot two-type fleets, as hypothesis strategies,
with the starts the tests descend from."""

import numpy as np
from hypothesis import strategies as st

from uavwpt.solvers.routing.encoding import to_arrays
from uavwpt.solvers.routing.flyable import split_unroutable
from uavwpt.solvers.routing.nn2opt import solve_nn2opt
from uavwpt.solvers.routing.problem import FleetType, RoutingProblem


def tight_problem(seed: int, n: int, spread: float, battery_share: float) -> RoutingProblem:
    """Hover points far apart relative to a battery a few out-and-backs long."""
    rng = np.random.default_rng(seed)
    xy = np.vstack([[0.0, 0.0], rng.uniform(-spread, spread, (n, 2))])
    demand = np.r_[0.0, rng.uniform(0.5, 3.0, n)]
    hover_m = np.r_[0.0, rng.uniform(0.0, 0.3 * spread, n)]
    far = 2 * np.hypot(*xy[1:].T).max() + hover_m.max()
    return RoutingProblem(xy, demand, hover_m, 8.0, far * (1 + battery_share))


TIGHT = st.builds(
    tight_problem,
    st.integers(0, 10_000),
    st.integers(4, 30),
    st.floats(50.0, 3000.0),
    st.floats(0.0, 1.5),
)


def start(problem: RoutingProblem) -> tuple[np.ndarray, np.ndarray, list[int]]:
    nodes, _ = split_unroutable(problem)
    routes = solve_nn2opt(problem).routes
    R, size = to_arrays(routes, len(routes) + 2, problem.n_hovers + 1)
    return R, size, nodes


def fleet_problem(seed: int, n: int, spread: float, wing_j_per_m: float = 3.0) -> RoutingProblem:
    """Two depots, two types unlike in battery, storage, J per metre and hover energy."""
    rng = np.random.default_rng(seed)
    hover_xy = rng.uniform(-spread, spread, (n, 2))
    depots = np.array([[-spread, -spread], [spread, 0.3 * spread]])
    data = rng.uniform(0.5, 3.0, n)
    hover_j = rng.uniform(0.0, 50.0 * spread, n)
    far = 2 * np.hypot(*(hover_xy[:, None] - depots[None]).T).max()
    types = [
        FleetType(
            "quad",
            9.0,
            7.5 * (far * (1.6 + rng.uniform(0, 1.5)) + hover_j.max()),
            7.5,
            hover_j,
            0,
            3,
        ),
        FleetType(
            "wing",
            6.0,
            wing_j_per_m * (far * (1.4 + rng.uniform(0, 1.5))) + 2.0 * hover_j.max(),
            wing_j_per_m,
            2.0 * hover_j,
            1,
            3,
        ),
    ]
    return RoutingProblem.for_fleet(depots, hover_xy, data, types)


def fleet_start(problem: RoutingProblem):
    """Rows of both types, filled nearest-first while they fit; what finds no row is left
    out of the instance's check."""
    rtype = np.array([0, 0, 0, 1, 1, 1], dtype=np.int64)
    depots = np.array([problem.types[t].depot for t in rtype])
    left = list(range(1, problem.n_hovers + 1))
    routes: list[list[int]] = []
    for t in rtype:
        route: list[int] = []
        for c in sorted(left, key=lambda c: problem.dist[problem.types[t].depot, c]):
            if problem.route_fits([*route, c], int(t)):
                route.append(c)
        left = [c for c in left if c not in route]
        routes.append(route)
    R, size = to_arrays(routes, len(routes), problem.n_nodes, depots)
    return R, size, rtype, sorted(i for r in routes for i in r)


# J per metre of the second type from a tenth to ten times the first's: a segment of 2 or
# 3 moved between types changes the cost of its inner edges too
FLEET = st.builds(
    fleet_problem,
    st.integers(0, 10_000),
    st.integers(4, 24),
    st.floats(50.0, 3000.0),
    st.sampled_from([0.75, 3.0, 30.0, 75.0]),
)
