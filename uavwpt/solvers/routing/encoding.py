"""Routes as the numba kernels hold them: R[r, 0..size[r]+1] = start depot, hover points,
end depot; rtype[r] the row's UAV type."""

from __future__ import annotations

import numpy as np

from .problem import RoutingProblem


def to_arrays(
    routes: list[list[int]], n_rows: int, n_nodes: int, depots: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Rows for the routes (then empty ones up to n_rows); depots: each row's depot node
    (node 0 when not given)."""
    R = np.zeros((n_rows, n_nodes + 2), dtype=np.int64)
    size = np.zeros(n_rows, dtype=np.int64)
    for r, route in enumerate(routes):
        R[r, 1 : len(route) + 1] = route
        size[r] = len(route)
    if depots is not None:
        R[:, 0] = depots
        R[np.arange(n_rows), size + 1] = depots
    return R, size


def from_arrays(R: np.ndarray, size: np.ndarray) -> list[list[int]]:
    return [[int(x) for x in R[r, 1 : size[r] + 1]] for r in range(R.shape[0]) if size[r] > 0]


def rows_used(size: np.ndarray) -> list[int]:
    """The rows from_arrays returns routes of, in its order."""
    return [int(r) for r in np.flatnonzero(size > 0)]


def restrict(nb: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Neighbour lists holding only routed hover points (rows keep their width by
    repeating entries; the moves and the ruin skip repeats)."""
    keep_all = mask[nb]
    if keep_all.all():  # every listed hover point is routed (the usual case)
        return np.ascontiguousarray(nb)  # one array layout for the kernels, one compile
    out = nb.copy()
    for i in np.flatnonzero(~keep_all.all(axis=1)):
        keep = nb[i][mask[nb[i]]]
        if keep.size == 0:
            keep = np.flatnonzero(mask)[:1]
        out[i] = np.resize(keep, nb.shape[1])
    return out


def kernel_args(problem: RoutingProblem) -> tuple:
    """The problem's arrays in the order every kernel takes them (after rtype): D, demand,
    w, cap, scale, exc (see `_moves`; the first type's J per metre is the reference).
    With one type at node 0 (rtype None), exc is zero."""
    types = problem.types
    demand = problem.demand.astype(float)
    w = np.vstack([t.hover_m for t in types]).astype(float)
    cap = np.array([[t.cap_data for t in types], [t.cap_len for t in types]], dtype=float)
    scale = np.array([t.flight_j_per_m / types[0].flight_j_per_m for t in types])
    ref = scale[:, None] * w  # hover energy in metres of the reference type's flight
    return problem.dist, demand, w, cap, scale, ref - ref.min(axis=0)


def backward_sums(problem: RoutingProblem, R: np.ndarray) -> np.ndarray | None:
    """Room for every row's prefix sums of its legs flown backwards when the problem's legs
    are directed (`_moves`: back), else None (the kernels compiled without them)."""
    return np.zeros(R.shape) if problem.directed else None


def neighbour_lists(
    problem: RoutingProblem, routed: list[int], k: int
) -> tuple[np.ndarray, np.ndarray]:
    """(k nearest, all) neighbours of every node, restricted to the routed hover points;
    kept on the problem for the next run or start that asks the same (no caller writes
    to them; not flagged read-only, which numba would compile again for)."""
    key = (k, tuple(routed))
    found = problem.neighbour_cache.get(key)
    if found is None:
        mask = np.zeros(problem.n_nodes, dtype=bool)
        mask[routed] = True
        found = (
            restrict(problem.neighbours(k), mask),
            restrict(problem.neighbours(problem.n_hovers + 1), mask),
        )
        # a quality loop asks for many subsets (the search keeps each one's reverse
        # lists here too)
        if len(problem.neighbour_cache) >= 16:
            problem.neighbour_cache.clear()
        problem.neighbour_cache[key] = found
    return found


def all_fit(
    problem: RoutingProblem, R: np.ndarray, size: np.ndarray, rtype: np.ndarray | None = None
) -> bool:
    """Every row within its type's battery and storage (and at its type's depot)."""
    for r in rows_used(size):
        t = 0 if rtype is None else int(rtype[r])
        depot = problem.types[t].depot
        if R[r, 0] != depot or R[r, size[r] + 1] != depot:
            return False
        if not problem.route_fits(R[r, 1 : size[r] + 1], t):
            return False
    return True
