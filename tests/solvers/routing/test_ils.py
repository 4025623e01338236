"""The iterated local search kernel (`_ils`) on tight instances, one type and fleets: the
current and the best plan stay within every type's battery and storage, every hover point
is in exactly one route (or, with a penalty, at most one), the running cost sums agree with
a recount, and the best cost returned is the best plan's."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from instances import FLEET, TIGHT, fleet_start, start

from uavwpt.solvers.routing import _ils
from uavwpt.solvers.routing import _kernels as kernels
from uavwpt.solvers.routing.encoding import (
    all_fit,
    backward_sums,
    from_arrays,
    kernel_args,
    neighbour_lists,
    to_arrays,
)
from uavwpt.solvers.routing.problem import RoutingProblem
from uavwpt.solvers.routing.search import descend, reverse_lists


def run(problem, R, size, rtype, nodes, seed, iterations, temperature, penalty=0.0):
    args = kernel_args(problem)
    D, demand, w, _, scale, exc = args
    nb, nb_full = neighbour_lists(problem, nodes, 8)
    rev_ptr, rev_idx = reverse_lists(nb)
    back = backward_sums(problem, R)
    state = _ils.new_search(R, size, rtype, D, demand, w, scale, exc, back)
    best_R, best_size = R.copy(), size.copy()
    kernels.seed_rng(seed)
    n = len(nodes)
    best, improved_at = _ils.ils(
        R,
        size,
        rtype,
        state,
        best_R,
        best_size,
        np.inf,
        *args,
        nb,
        nb_full,
        rev_ptr,
        rev_idx,
        np.asarray(nodes, dtype=np.int64),
        iterations,
        temperature,
        0.0,
        min(3, n),
        min(n, 6),
        0.01,
        penalty,
        back,
        None,
    )
    run.improved_at = improved_at
    return state, best, best_R, best_size


def cost(problem, R, size, rtype):
    _, _, _, _, scale, exc = kernel_args(problem)
    return kernels.total_cost(R, size, R.shape[0], rtype, problem.dist, scale, exc)


@settings(max_examples=40, deadline=None)
@given(problem=TIGHT, seed=st.integers(0, 10_000))
def test_one_type_search_keeps_routes_flyable_and_its_sums_true(problem, seed):
    R, size, nodes = start(problem)
    before = cost(problem, R, size, None)
    state, best, best_R, best_size = run(problem, R, size, None, nodes, seed, 40, 50.0)
    for arrays in ((R, size), (best_R, best_size)):  # the current and the best plan
        assert all_fit(problem, *arrays)
        assert sorted(i for r in from_arrays(*arrays) for i in r) == nodes
    sums = state[9]
    assert abs(sums[0] - cost(problem, R, size, None)) < 1e-6 * max(1.0, before)
    assert sums[1] == len(nodes)
    assert abs(best - cost(problem, best_R, best_size, None)) < 1e-6 * max(1.0, before)
    assert best <= before + 1e-6


@settings(max_examples=30, deadline=None)
@given(problem=FLEET, seed=st.integers(0, 10_000))
def test_fleet_search_keeps_each_route_within_its_type(problem, seed):
    R, size, rtype, nodes = fleet_start(problem)
    before = cost(problem, R, size, rtype)
    state, best, best_R, best_size = run(problem, R, size, rtype, nodes, seed, 40, 50.0)
    for arrays in ((R, size), (best_R, best_size)):
        assert all_fit(problem, *arrays, rtype)
        assert sorted(i for r in from_arrays(*arrays) for i in r) == nodes
    assert abs(state[9][0] - cost(problem, R, size, rtype)) < 1e-6 * max(1.0, before)
    assert abs(best - cost(problem, best_R, best_size, rtype)) < 1e-6 * max(1.0, before)


@settings(max_examples=30, deadline=None)
@given(problem=TIGHT, seed=st.integers(0, 10_000))
def test_with_a_penalty_hover_points_may_stay_out_but_never_twice(problem, seed):
    R, size, nodes = start(problem)
    R[1:], size[1:] = 0, 0  # one route only: some hover points find no room
    first = [int(c) for c in R[0, 1 : size[0] + 1]]
    penalty = 10 * float(problem.dist.max()) + 1.0
    _, best, best_R, best_size = run(problem, R, size, None, nodes, seed, 40, 0.0, penalty)
    for arrays in ((R, size), (best_R, best_size)):
        assert all_fit(problem, *arrays)
        routed = [i for r in from_arrays(*arrays) for i in r]
        assert len(routed) == len(set(routed)) and set(routed) <= set(nodes)
    out = len(nodes) - int(best_size.sum())
    assert abs(best - cost(problem, best_R, best_size, None) - penalty * out) < 1e-6 * penalty
    assert int(best_size.sum()) >= len(first)  # never fewer routed than the start


def test_a_search_improves_a_poor_plan():
    rng = np.random.default_rng(3)
    xy = np.vstack([[0.0, 0.0], rng.uniform(-500, 500, (40, 2))])
    problem = RoutingProblem(xy, np.ones(41), np.zeros(41), 12.0, 1e9)
    nodes = list(range(1, 41))
    R, size = to_arrays([nodes[i::4] for i in range(4)], 6, 41)
    before = cost(problem, R, size, None)
    _, best, best_R, best_size = run(problem, R, size, None, nodes, 1, 200, 0.0)
    assert best < 0.7 * before
    assert all_fit(problem, best_R, best_size)


@settings(max_examples=20, deadline=None)
@given(problem=TIGHT, seed=st.integers(0, 10_000))
def test_the_kernel_names_the_iteration_that_found_its_best(problem, seed):
    """From the same plan and seed (no annealing), the first improved_at iterations reach
    the best of a longer call, and one fewer does not."""
    R0, size0, nodes = start(problem)
    _, best, _, _ = run(problem, R0.copy(), size0.copy(), None, nodes, seed, 60, 0.0)
    k = run.improved_at
    assert 0 <= k <= 60
    _, best_k, _, _ = run(problem, R0.copy(), size0.copy(), None, nodes, seed, k, 0.0)
    assert best_k == best
    if k > 0:
        _, best_before, _, _ = run(problem, R0.copy(), size0.copy(), None, nodes, seed, k - 1, 0.0)
        assert best_before > best + 1e-9


def full_descent_moves(problem, R, size, rtype, nodes):
    """Moves a full descent still finds: `search.descend` starts from a fresh state, so it
    tests every pair (u, v), those the search's stamps let it skip included."""
    return descend(problem, R.copy(), size.copy(), rtype, nodes, 8)


@settings(max_examples=40, deadline=None)
@given(problem=TIGHT, seed=st.integers(0, 10_000))
def test_the_queued_descent_leaves_a_local_optimum(problem, seed):
    """The pairs the queued descent skips (on one route: none of their links changed; on
    two: neither route changed) hold no improving move: after the search the current plan
    is a local optimum for the full descent too."""
    R, size, nodes = start(problem)
    run(problem, R, size, None, nodes, seed, 40, 50.0)
    assert full_descent_moves(problem, R, size, None, nodes) == 0


@settings(max_examples=25, deadline=None)
@given(problem=FLEET, seed=st.integers(0, 10_000))
def test_the_queued_descent_leaves_a_local_optimum_for_fleets(problem, seed):
    R, size, rtype, nodes = fleet_start(problem)
    run(problem, R, size, rtype, nodes, seed, 40, 50.0)
    assert full_descent_moves(problem, R, size, rtype, nodes) == 0
