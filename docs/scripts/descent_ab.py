"""The heuristic's plans on the routing benches' instances (paper, battery-bound, fleet),
one line each: run it with two checkouts on PYTHONPATH to compare two versions of the search
on the same instances (the plans' energy and routes; `docs/cold-start.md`).

    PYTHONPATH=. python docs/scripts/descent_ab.py [SEEDS] > new.jsonl

SEEDS seeds per layout (2 when not given), three times as many fleets.
"""

from __future__ import annotations

import json
import sys
import time

from uavwpt.bench.routing import BATTERY_LAYOUTS, battery_instance, make_instance
from uavwpt.solvers.generate import generate_fleet_layout
from uavwpt.solvers.pipeline import stages_before_routing
from uavwpt.solvers.prepare import layout_of
from uavwpt.solvers.routing.heuristic import solve_heuristic

TIME_LIMIT_S = 5.0


def energy_m(problem, routes, types) -> float:  # type: ignore[no-untyped-def]
    """The search's cost: metres of the first type's flight, hover energy included."""
    t0 = problem.types[0]
    total = 0.0
    for route, t in zip(routes, types or [0] * len(routes), strict=True):
        ft = problem.types[t]
        metres = problem.route_length(route, t) + float(ft.hover_m[route].sum())
        total += metres * ft.flight_j_per_m / t0.flight_j_per_m
    return total


def fleet_problem(seed: int):  # type: ignore[no-untyped-def]
    """The routing benches' two-depot, two-type fleet at K=100."""
    return stages_before_routing(layout_of(generate_fleet_layout(seed)))[2]


def row(name: str, problem) -> dict:  # type: ignore[no-untyped-def]
    t = time.perf_counter()
    res = solve_heuristic(problem, time_limit_s=TIME_LIMIT_S, seed=0)
    took = time.perf_counter() - t
    return {
        "instance": name,
        "cost_m": energy_m(problem, res.routes, res.route_types),
        "routes": len(res.routes),
        "left_out": len(res.unrouted),
        "stopped_by": res.stopped_by,
        "seconds": round(took, 3),
    }


def main() -> None:
    seeds = range(1, int(sys.argv[1]) + 1) if len(sys.argv) > 1 else (1, 2)
    cases = [
        (f"paper K={k} seed={s}", lambda k=k, s=s: make_instance(k, s).multi)
        for k in (20, 50, 100, 200)
        for s in seeds
    ]
    cases += [
        (f"{n} seed={s}", lambda n=n, s=s: battery_instance(n, s).multi)
        for n in BATTERY_LAYOUTS
        for s in seeds
    ]
    cases += [
        (f"fleet K=100 seed={s}", lambda s=s: fleet_problem(s))
        for s in range(1, 3 * len(seeds) + 1)
    ]
    solve_heuristic(make_instance(20, 99).multi, time_limit_s=60.0)  # load the kernels
    for name, build in cases:
        print(json.dumps(row(name, build())), flush=True)
    sys.stdout.flush()


if __name__ == "__main__":
    main()
