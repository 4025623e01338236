"""Where the time of a zoned fast plan goes: the paper's K=100 layout of `uavwpt bench
airspace` planned without and with its ten zones, alternately, in one process; the median of
each stage (`summary.timings_ms`) and of parse + prepare (`docs/airspace.md`).

    python docs/scripts/zone_stage_times.py SEED [REPEATS]
"""

from __future__ import annotations

import statistics
import sys
import time

from uavwpt.bench.airspace import paper_body, ten_zones
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.pipeline import plan, plan_layout
from uavwpt.solvers.prepare import prepare


def main() -> None:
    seed = int(sys.argv[1]) if len(sys.argv) > 1 else 1
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 10
    bodies = {"plain": paper_body(seed)}
    bodies["zones"] = bodies["plain"] | {"no_fly_zones": ten_zones(seed, (500.0, 500.0))}
    plan_layout(parse_layout(bodies["zones"]), time_limit_s=5.0)  # kernels, zone caches
    stages: dict[str, dict[str, list[float]]] = {name: {} for name in bodies}
    for _ in range(repeats):
        for name, body in bodies.items():
            t = time.perf_counter()
            layout = prepare(parse_layout(body))
            prepared = time.perf_counter()
            out = plan(layout, time_limit_s=5.0)
            done = time.perf_counter()
            got = stages[name]
            got.setdefault("whole", []).append(1e3 * (done - t))
            got.setdefault("parse + prepare", []).append(1e3 * (prepared - t))
            for stage, ms in out.summary.timings_ms.items():
                got.setdefault(stage, []).append(ms)
    for name, got in stages.items():
        print(name, {k: round(statistics.median(v), 1) for k, v in got.items()})


if __name__ == "__main__":
    main()
