"""Routes as the numba kernels hold them: R[r, 0..size[r]+1] = depot, hover points, depot."""

from __future__ import annotations

import numpy as np

from .problem import RoutingProblem


def to_arrays(routes: list[list[int]], n_rows: int, n_nodes: int) -> tuple[np.ndarray,
                                                                          np.ndarray]:
    R = np.zeros((n_rows, n_nodes + 2), dtype=np.int64)
    size = np.zeros(n_rows, dtype=np.int64)
    for r, route in enumerate(routes):
        R[r, 1:len(route) + 1] = route
        size[r] = len(route)
    return R, size


def from_arrays(R: np.ndarray, size: np.ndarray) -> list[list[int]]:
    return [[int(x) for x in R[r, 1:size[r] + 1]] for r in range(R.shape[0]) if size[r] > 0]


def restrict(nb: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Neighbour lists holding only routed hover points (rows keep their width by
    repeating entries; the moves and the ruin skip repeats)."""
    out = nb.copy()
    for i in range(nb.shape[0]):
        keep = nb[i][mask[nb[i]]]
        if keep.size == 0:
            keep = np.flatnonzero(mask)[:1]
        out[i] = np.resize(keep, nb.shape[1])
    return out


def kernel_args(problem: RoutingProblem) -> tuple:
    """The problem's arrays in the order every kernel takes them."""
    return (problem.dist, problem.demand.astype(float), problem.hover_m.astype(float),
            float(problem.cap_data), float(problem.cap_len))


def neighbour_lists(problem: RoutingProblem, routed: list[int],
                    k: int) -> tuple[np.ndarray, np.ndarray]:
    """(k nearest, all) neighbours of every node, restricted to the routed hover points."""
    mask = np.zeros(problem.n_hovers + 1, dtype=bool)
    mask[routed] = True
    return (restrict(problem.neighbours(k), mask),
            restrict(problem.neighbours(problem.n_hovers + 1), mask))


def all_fit(problem: RoutingProblem, R: np.ndarray, size: np.ndarray) -> bool:
    return all(problem.route_fits(r) for r in from_arrays(R, size))
