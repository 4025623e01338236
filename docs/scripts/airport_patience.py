"""The airport-disc layouts of `uavwpt bench airspace` routed with other search settings:
the gap to PyVRP's 60 s plan of `docs/bench-airspace.md` for each (`docs/airspace.md`).

    python docs/scripts/airport_patience.py no_improvement_per_hover=8.0 restarts=4 ...

Each argument is a `HeuristicParams` field and its value; the default settings come first.
"""

from __future__ import annotations

import dataclasses
import sys
import time

from uavwpt.bench.airspace import quality_layouts, zone_routing_problem
from uavwpt.solvers.routing.heuristic import solve_heuristic
from uavwpt.solvers.routing.search import DEFAULT_HEURISTIC

PYVRP_60S_M = {1: 9546.1, 2: 9562.8, 3: 10295.4}  # docs/bench-airspace.md, 2026-12-17


def main() -> None:
    variants: dict[str, dict] = {"default": {}}
    for arg in sys.argv[1:]:
        name, value = arg.split("=")
        variants[arg] = {name: type(getattr(DEFAULT_HEURISTIC, name))(value)}
    for seed, reference in PYVRP_60S_M.items():
        problem, _ = zone_routing_problem(quality_layouts(seed)["airport disc"])
        for label, change in variants.items():
            params = dataclasses.replace(DEFAULT_HEURISTIC, **change)
            t = time.perf_counter()
            res = solve_heuristic(problem, time_limit_s=30.0, seed=0, params=params)
            length = sum(problem.route_length(r) for r in res.routes)
            print(
                f"seed {seed} {label:34s} {length:9.1f} m {100 * (length / reference - 1):+6.2f}%"
                f" {time.perf_counter() - t:5.2f} s {res.stopped_by} {res.iterations} it",
                flush=True,
            )


if __name__ == "__main__":
    main()
