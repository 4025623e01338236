"""The descent's compile and the ILS's speed, in CPU seconds (`docs/cold-start.md`).

Run with an empty cache, so that the compile is measured:

    NUMBA_CPU_NAME=generic NUMBA_CACHE_DIR=$(mktemp -d) python docs/scripts/descent_compile.py
"""

from __future__ import annotations

import os

from uavwpt.bench.routing import make_instance
from uavwpt.solvers.routing.encoding import to_arrays
from uavwpt.solvers.routing.heuristic import solve_heuristic
from uavwpt.solvers.routing.nn2opt import solve_nn2opt
from uavwpt.solvers.routing.search import descend


def cpu_s() -> float:
    t = os.times()
    return t.user + t.system


def main() -> None:
    problem = make_instance(20, 99).multi
    routes = solve_nn2opt(problem).routes
    R, size = to_arrays(routes, len(routes) + 2, problem.n_hovers + 1)
    t = cpu_s()
    descend(problem, R, size, None, list(range(1, problem.n_hovers + 1)), 12)
    print(f"compile of the descent (one type): {cpu_s() - t:.1f} s CPU", flush=True)
    t = cpu_s()
    solve_heuristic(problem, time_limit_s=60, max_iterations=64)
    print(f"compile of the ILS around it: {cpu_s() - t:.1f} s CPU", flush=True)
    big = make_instance(1000, 1).multi
    for _ in range(2):
        t = cpu_s()
        res = solve_heuristic(big, time_limit_s=600, seed=0, max_iterations=3000)
        length = sum(big.route_length(r) for r in res.routes)
        print(
            f"K=1000, {res.iterations} iterations: {cpu_s() - t:.2f} s CPU, {length:.1f} m",
            flush=True,
        )


if __name__ == "__main__":
    main()
