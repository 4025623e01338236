"""The K=500 row of `uavwpt bench scale` planned by another checkout of uavwpt: the
heuristic (10 s) and quality mode (60 s) on the same request, for the same seeds.

    git worktree add /tmp/then f7731a1          # the last commit before the work on issue 10
    python docs/scripts/k500_then_and_now.py /tmp/then 1 2
    python docs/scripts/k500_then_and_now.py . 1 2

The request is built by this checkout (`bench/scale_routing.kmeans_request`, N=2500,
K=500, layout seed 1) and planned by the other one; the gap is over PyVRP's 240 s plan of
`docs/bench-scale.md` (56625.5 m).
"""

import subprocess
import sys
import tempfile

PYVRP_240_M = 56625.5
PLAN = """
import sys, time
sys.path.insert(0, sys.argv[1])
try:  # the request's model moved to uavwpt.schema (issue 23)
    from uavwpt.schema.request import LayoutRequest
except ImportError:
    from uavwpt.solvers.layout import LayoutRequest
from uavwpt.solvers.pipeline import plan_layout
req = LayoutRequest.model_validate_json(open(sys.argv[2]).read())
ref = float(sys.argv[3])
for method, limit in (("heuristic", 10.0), ("agentic", 60.0)):
    for seed in sys.argv[4:]:
        t = time.perf_counter()
        plan = plan_layout(req.model_copy(update={"seed": int(seed)}), method=method,
                           time_limit_s=limit)
        s = plan.summary
        print(f"{method} {limit:g} s seed {seed}: {s.total_length_m:.1f} m, gap "
              f"{100 * (s.total_length_m / ref - 1):.3f}%, {time.perf_counter() - t:.1f} s, "
              f"{s.solver.stopped_by}, violations {len(s.violations)}", flush=True)
"""


def main() -> None:
    from uavwpt.bench.scale_routing import kmeans_request

    checkout, seeds = sys.argv[1], sys.argv[2:] or ["1"]
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        f.write(kmeans_request(2500, 500, 1).model_dump_json())
    subprocess.run(
        [sys.executable, "-c", PLAN, checkout, f.name, str(PYVRP_240_M), *seeds], check=True
    )


if __name__ == "__main__":
    main()
