"""The fast path's time by stage, in process: a default fast request of 500 IoTDs (K=100,
the four layouts of `uavwpt bench fast`) from its JSON text to the plan's JSON text, and
VROOM at exploration level 0 routing the same hover points, each the median of repeats.

    PYTHONPATH=. python docs/scripts/fast_path_stages.py [REPEATS]

Stages: `parse` (the body's JSON validated), `prepare` (the checks, the Layout), then the
plan's own `timings_ms` (`cluster`: LS-FCM; `allocate`: P1; `wind`/`legs` where they run;
`route`: the search and its checks; `evaluate`), `assemble` (the Plan from the solution)
and `dump` (the plan's JSON text). Prints a markdown table.
"""

from __future__ import annotations

import json
import statistics
import sys
import time

from uavwpt.bench.fast_plans import bodies, same_hover_points
from uavwpt.schema.request import parse_layout
from uavwpt.solvers import pipeline
from uavwpt.solvers.assemble import to_plan
from uavwpt.solvers.prepare import prepare
from uavwpt.solvers.routing.reference import vroom_routes

STAGES = ("parse", "prepare", "cluster", "allocate", "route", "evaluate", "assemble", "dump")


def one_run(text: str) -> dict[str, float]:
    """Each stage's milliseconds for one fast plan of the body `text`."""
    out: dict[str, float] = {}
    t = time.perf_counter()
    req = parse_layout(text)
    out["parse"] = (time.perf_counter() - t) * 1e3
    t = time.perf_counter()
    layout = prepare(req)
    out["prepare"] = (time.perf_counter() - t) * 1e3
    solution = pipeline.solve(layout, method="heuristic")
    out.update(solution.timings_ms)
    t = time.perf_counter()
    plan = to_plan(layout, solution)
    out["assemble"] = (time.perf_counter() - t) * 1e3
    t = time.perf_counter()
    dumped = plan.model_dump_json()
    out["dump"] = (time.perf_counter() - t) * 1e3
    out["whole"] = sum(v for k, v in out.items() if k != "total")
    out["_plan"] = dumped  # type: ignore[assignment]
    return out


def vroom_ms(body: dict, plan_text: str, repeats: int) -> float:
    problem = same_hover_points(body, json.loads(plan_text))
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        vroom_routes(problem, exploration_level=0, threads=2)
        times.append((time.perf_counter() - t) * 1e3)
    return statistics.median(times)


def main(repeats: int) -> None:
    rows = []
    for i, body in enumerate(bodies(4), start=1):
        text = json.dumps(body)
        one_run(text)  # loads what the first call loads
        runs = [one_run(text) for _ in range(repeats)]
        med = {k: statistics.median(r.get(k, 0.0) for r in runs) for k in (*STAGES, "whole")}
        vroom = vroom_ms(body, str(runs[-1]["_plan"]), repeats)
        rows.append((i, med, vroom))
    print("| layout | " + " | ".join(STAGES) + " | whole | VROOM-0 | ratio |")
    print("|---" * (len(STAGES) + 4) + "|")
    for i, med, vroom in rows:
        cells = " | ".join(f"{med[s]:.1f}" for s in STAGES)
        print(f"| {i} | {cells} | {med['whole']:.1f} | {vroom:.1f} | {med['whole'] / vroom:.2f} |")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 20)
