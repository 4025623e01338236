"""Load (or compile) the numba kernels once, so the first plan's time limit is its own:
the single-type kernels and the fleet ones (numba compiles each once per machine)."""

from __future__ import annotations

import numpy as np

from .heuristic import solve_heuristic
from .problem import FleetType, RoutingProblem


def warm_up() -> None:
    rng = np.random.default_rng(0)
    xy = np.vstack([[0.0, 0.0], rng.uniform(0, 100, (12, 2))])
    problem = RoutingProblem(xy, np.r_[0.0, np.ones(12)], np.zeros(13), 5.0, 1e6)
    solve_heuristic(problem, time_limit_s=60.0, max_iterations=4)
    hover_j = rng.uniform(0, 100, 12)
    fleet = RoutingProblem.for_fleet(np.array([[0.0, 0.0], [100.0, 100.0]]), xy[1:],
                                     np.ones(12), [FleetType("a", 5.0, 1e6, 7.5, hover_j, 0, 3),
                                                   FleetType("b", 4.0, 1e6, 5.0, hover_j, 1, 3)])
    solve_heuristic(fleet, time_limit_s=60.0, max_iterations=4)
