"""The routing bench's instances planned by two checkouts of uavwpt: lengths and iterations.

Until 2026-12-14 a run's convergence stop was read only between kernel batches (8, 16, 32,
then 64 iterations) and counted from the end of the batch that found a better plan, so a
run went on up to 63 iterations past its patience. Now a batch ends where the stop would
fire (and never crosses the annealing horizon) and the stop counts from the improving
iteration.

    git worktree add /tmp/then 4a0fc13          # the last commit before that change
    python docs/scripts/batch_end_stop.py /tmp/then .

The instances are built by this checkout (`bench routing`'s K=20/50/100/200, seeds 1 and 2,
multi-UAV and single UAV, and `--layouts battery`) and each checkout plans them with its
default heuristic (a 60 s cap, which none reaches). The result is in docs/bench-batch-stop.md.
"""

import json
import subprocess
import sys
import tempfile

import numpy as np

PLAN = """
import json, sys
sys.path.insert(0, sys.argv[1])
import numpy as np
from uavwpt.solvers.routing.heuristic import solve_heuristic
from uavwpt.solvers.routing.problem import RoutingProblem
from uavwpt.solvers.warmup import warm_up
warm_up()
data = np.load(sys.argv[2])
for i in range(int(data["count"])):
    cap = data[f"cap{i}"]
    problem = RoutingProblem(data[f"xy{i}"], data[f"demand{i}"], data[f"hover{i}"],
                             float(cap[0]), float(cap[1]), None if cap[2] < 0 else int(cap[2]))
    result = solve_heuristic(problem, 60.0)
    length = sum(problem.route_length(r) for r in result.routes)
    print(json.dumps([length, result.iterations, result.stopped_by]), flush=True)
"""


def instances() -> list[tuple[str, object]]:
    from uavwpt.bench.routing import BATTERY_LAYOUTS, battery_instance, make_instance

    out = []
    for k in (20, 50, 100, 200):
        for seed in (1, 2):
            inst = make_instance(k, seed)
            out += [
                (f"K={k} seed {seed} multi", inst.multi),
                (f"K={k} seed {seed} single", inst.single),
            ]
    for name in BATTERY_LAYOUTS:
        for seed in (1, 2):
            out.append((f"{name} seed {seed}", battery_instance(name, seed).multi))
    return out


def plan_with(checkout: str, path: str) -> list[list]:
    done = subprocess.run(
        [sys.executable, "-c", PLAN, checkout, path], check=True, capture_output=True, text=True
    )
    return [json.loads(line) for line in done.stdout.splitlines() if line.startswith("[")]


def main() -> None:
    then, now = sys.argv[1], sys.argv[2]
    cases = instances()
    arrays = {"count": len(cases)}
    for i, (_, p) in enumerate(cases):
        arrays |= {
            f"xy{i}": p.xy,
            f"demand{i}": p.demand,
            f"hover{i}": p.hover_m,
            f"cap{i}": np.array(
                [p.cap_data, p.cap_len, -1 if p.max_routes is None else p.max_routes]
            ),
        }
    with tempfile.NamedTemporaryFile(suffix=".npz", delete=False) as f:
        np.savez(f, **arrays)
    before, after = plan_with(then, f.name), plan_with(now, f.name)
    print("| instance | length then m | iterations then | length now m | iterations now | change |")
    print("|---|---|---|---|---|---|")
    for (name, _), (l0, i0, _), (l1, i1, _) in zip(cases, before, after, strict=True):
        print(f"| {name} | {l0:.1f} | {i0} | {l1:.1f} | {i1} | {100 * (l1 / l0 - 1):+.3f}% |")


if __name__ == "__main__":
    main()
