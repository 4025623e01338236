import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from uavwpt.solvers.routing.construction import savings
from uavwpt.solvers.routing.problem import RoutingProblem


def plain_savings(problem, nodes):
    """Clarke-Wright parallel savings written plainly with lists: the oracle of the kernel."""
    d = problem.dist
    routes = {i: [i] for i in nodes}
    owner = {i: i for i in nodes}
    load = {i: float(problem.demand[i]) for i in nodes}
    cost = {i: float(2 * d[0, i] + problem.hover_m[i]) for i in nodes}
    pairs = [
        (d[0, a] + d[0, b] - d[a, b], a, b) for x, a in enumerate(nodes) for b in nodes[x + 1 :]
    ]
    for s, i, j in sorted(pairs, key=lambda p: -p[0]):  # stable: ties in pair order
        if s <= 0:
            break
        ri, rj = owner[i], owner[j]
        A, B = routes[ri], routes[rj]
        if ri == rj or i not in (A[0], A[-1]) or j not in (B[0], B[-1]):
            continue
        if load[ri] + load[rj] > problem.cap_data or cost[ri] + cost[rj] - s > problem.cap_len:
            continue
        if A[-1] != i:
            A.reverse()
        if B[0] != j:
            B.reverse()
        A.extend(B)
        for node in B:
            owner[node] = ri
        load[ri] += load.pop(rj)
        cost[ri] = cost[ri] + cost.pop(rj) - s
        routes.pop(rj)
    return list(routes.values())


@settings(max_examples=60, deadline=None)
@given(st.integers(2, 50), st.integers(0, 10_000), st.floats(1.0, 10.0), st.floats(2000.0, 20000.0))
def test_savings_merges_as_the_plain_algorithm_does(k, seed, cap_data, cap_len):
    rng = np.random.default_rng(seed)
    xy = rng.uniform(0, 1000, (k + 1, 2))
    xy[-1] = xy[1]  # a repeated point: equal savings, broken by pair order
    problem = RoutingProblem(
        xy, np.r_[0.0, rng.uniform(0, 1, k)], np.r_[0.0, rng.uniform(0, 500, k)], cap_data, cap_len
    )
    nodes = sorted(
        rng.choice(np.arange(1, k + 1), size=int(rng.integers(1, k + 1)), replace=False).tolist()
    )
    got = savings(problem, nodes)
    assert got == plain_savings(problem, nodes)
    assert sorted(i for r in got for i in r) == nodes
    # a merged route fits (a hover point alone is as given: the caller routes routable ones)
    assert all(problem.route_fits(r) for r in got if len(r) > 1)
