"""One ruin-and-recreate step and a descent on given routes (the agentic Actor's move)."""

from __future__ import annotations

import numpy as np

from . import _kernels as kernels
from .encoding import from_arrays, kernel_args, neighbour_lists, to_arrays
from .problem import RoutingProblem
from .search import descend


def ruin_recreate_descend(
    problem: RoutingProblem, routes: list[list[int]], n_remove: int, seed: int, neighbours: int = 16
) -> list[list[int]] | None:
    """Ruin a string of n_remove nearby hover points, recreate greedily, then descend.
    None when the recreate found no room (the caller keeps what it had)."""
    routed = sorted(i for r in routes for i in r)
    if len(routed) < 2:
        return [list(r) for r in routes]
    rows = len(routes) + (
        1 if problem.max_routes is None or len(routes) < problem.max_routes else 0
    )
    R, size = to_arrays(routes, rows, problem.n_hovers + 1)
    _, nb_full = neighbour_lists(problem, routed, neighbours)
    args = kernel_args(problem)
    order = np.asarray(routed, dtype=np.int64)
    kernels.seed_rng(seed)
    rtype = None  # one UAV type at one depot (see `_moves`)
    if (
        kernels.ruin_recreate(
            R, size, rows, rtype, *args, nb_full, order, max(1, min(n_remove, len(routed))), 0.01
        )
        > 0
    ):
        return None
    np.random.default_rng(seed).shuffle(order)
    descend(problem, R, size, rtype, routed, neighbours, order)
    return from_arrays(R, size)
