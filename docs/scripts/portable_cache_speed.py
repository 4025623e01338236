"""Planning speed with the kernels compiled for this CPU against NUMBA_CPU_NAME=generic
(the portable cache the Docker image carries). Run it twice, once per setting, each with
its own warm NUMBA_CACHE_DIR:

    NUMBA_CACHE_DIR=/tmp/native python docs/scripts/portable_cache_speed.py
    NUMBA_CPU_NAME=generic NUMBA_CACHE_DIR=/tmp/generic python docs/scripts/portable_cache_speed.py

It plans the paper's K=100 layouts (seeds 1-4) in one process, 10 times each, and prints
the median of the whole plan and of its route search (`timings_ms`), and the plans' energy
(the same plan either way: the kernels' arithmetic does not depend on the CPU flags).
"""

from __future__ import annotations

import json
import os
import statistics

from uavwpt.schema.request import parse_layout
from uavwpt.solvers.generate import generate_layout
from uavwpt.solvers.pipeline import plan_layout
from uavwpt.solvers.warmup import warm_up


def main() -> None:
    done = warm_up()
    print(
        f"NUMBA_CPU_NAME={os.environ.get('NUMBA_CPU_NAME', '(host)')}: warm-up "
        f"{done.seconds:.1f} s, {len(done.compiled)} kernels compiled"
    )
    for seed in (1, 2, 3, 4):
        body = json.loads(generate_layout(500, 100, seed=seed).model_dump_json())
        body["hover_points"] = {"count": 100}
        req = parse_layout(body)
        total, route = [], []
        for _ in range(10):
            plan = plan_layout(req, time_limit_s=5.0)
            total.append(plan.summary.timings_ms["total"])
            route.append(plan.summary.timings_ms["route"])
        print(
            f"seed {seed}: plan {statistics.median(total):.1f} ms, route "
            f"{statistics.median(route):.1f} ms, {plan.summary.total_energy_wh:.6f} Wh, "
            f"{plan.summary.solver.stopped_by}"
        )


if __name__ == "__main__":
    main()
