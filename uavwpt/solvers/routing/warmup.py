"""Load (or compile) the numba kernels once, so the first plan's time limit is its own."""

from __future__ import annotations

import numpy as np

from .heuristic import solve_heuristic
from .problem import RoutingProblem


def warm_up() -> None:
    rng = np.random.default_rng(0)
    xy = np.vstack([[0.0, 0.0], rng.uniform(0, 100, (12, 2))])
    problem = RoutingProblem(xy, np.r_[0.0, np.ones(12)], np.zeros(13), 5.0, 1e6)
    solve_heuristic(problem, time_limit_s=5.0, max_iterations=4)
