"""What the one-type search's route-fewer phase costs and gives: the battery-bound layouts
of `uavwpt bench routing --layouts battery` (seeds 1 and 2) solved with the phase and
without it (`fewer_routes_tries` 0), fast mode's 5 s cap, seed 0; each line the wall
time, why it stopped, routes, metres flown and iterations (`docs/measured.md`).

    python docs/scripts/route_fewer_cost.py [layout ...]
"""

from __future__ import annotations

import dataclasses
import sys
import time

from uavwpt.bench.routing import BATTERY_LAYOUTS, battery_instance
from uavwpt.solvers.routing.heuristic import solve_heuristic
from uavwpt.solvers.routing.search import DEFAULT_HEURISTIC

LAYOUTS = [name for name in BATTERY_LAYOUTS if name != "paper K=50"]


def main() -> None:
    without = dataclasses.replace(DEFAULT_HEURISTIC, fewer_routes_tries=0)
    print("| layout | seed | phase | s | stop | routes | m | iterations |")
    print("|---|---|---|---|---|---|---|---|")
    for name in sys.argv[1:] or LAYOUTS:
        for seed in (1, 2):
            problem = battery_instance(name, seed).multi
            solve_heuristic(problem, time_limit_s=5.0, seed=0)  # compiled or loaded first
            for params, phase in ((DEFAULT_HEURISTIC, "with"), (without, "without")):
                t = time.perf_counter()
                res = solve_heuristic(problem, time_limit_s=5.0, seed=0, params=params)
                took = time.perf_counter() - t
                metres = sum(problem.route_length(r) for r in res.routes)
                print(
                    f"| {name} | {seed} | {phase} | {took:.2f} | {res.stopped_by} | "
                    f"{len(res.routes)} | {metres:.1f} | {res.iterations} |",
                    flush=True,
                )


if __name__ == "__main__":
    main()
