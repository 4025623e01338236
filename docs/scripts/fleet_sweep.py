"""40 random fleets through fast mode, twice each: 1-3 depots, 1-3 UAV types with 6-28 Wh
packs, 20-400 IoTDs (uniform or clustered), metres or lat/lon. For each plan: a route over
its battery or storage (the independent recount), IoTDs neither served nor listed, how the
route search stopped and in how long; then whether the two identical calls gave the same
routes. Run from the checkout: python docs/scripts/fleet_sweep.py [count]
"""

import json
import sys
import time

import numpy as np

from uavwpt.recount import recount
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.generate import generate_layout, generate_uniform
from uavwpt.solvers.geo.frame import LocalFrame, placed
from uavwpt.solvers.pipeline import plan_layout


def random_fleet(seed: int) -> dict:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(20, 401))
    if rng.random() < 0.5:
        req = generate_uniform(n, seed=seed)
    else:
        req = generate_layout(n, max(1, n // 5), seed=seed)
    body = json.loads(req.model_dump_json())
    for key in ("uav", "max_uavs", "depot"):
        body.pop(key, None)
    n_depots = int(rng.integers(1, 4))
    body["depots"] = [
        {"id": f"d{i}", "x": float(x), "y": float(y)}
        for i, (x, y) in enumerate(rng.uniform(0, 1000, (n_depots, 2)))
    ]
    body["fleet"] = [
        {
            "id": f"t{j}",
            "depot": f"d{int(rng.integers(0, n_depots))}",
            "count": int(rng.integers(3, 13)),
            "uav": {
                "battery_wh": round(float(rng.uniform(6, 28)), 1),
                "storage_mb": round(float(rng.uniform(20, 80)), 1),
            },
        }
        for j in range(int(rng.integers(1, 4)))
    ]
    if rng.random() < 0.3:
        body = placed(body, LocalFrame(float(rng.uniform(-60, 60)), float(rng.uniform(-180, 180))))
    body["time_limit_s"] = 5.0
    return body


def main(count: int) -> None:
    capped = differ = bad = 0
    for seed in range(count):
        body = random_fleet(seed)
        plans = []
        for _ in range(2):
            req = parse_layout(json.loads(json.dumps(body)))
            t = time.perf_counter()
            plan = plan_layout(req)
            plans.append((plan, time.perf_counter() - t))
        plan, dt = plans[0]
        rc = recount(json.loads(req.model_dump_json()), json.loads(plan.model_dump_json()))
        problems = [p for p in rc.problems if "unassigned" not in p]
        same = [r.hover_point_ids for r in plan.routes] == [
            r.hover_point_ids for r in plans[1][0].routes
        ]
        stop = plan.summary.solver.stopped_by
        capped += stop == "time_limit"
        differ += not same
        bad += bool(problems or plan.summary.violations)
        print(
            f"{seed:2d} iotds={len(body['iotds']):3d} K={len(plan.hover_points):3d} "
            f"types={len(body['fleet'])} depots={len(body['depots'])} "
            f"routes={len(plan.routes):2d} unassigned={len(plan.unassigned):3d} "
            f"routing={plan.summary.timings_ms.get('route', 0) / 1e3:.2f}s total={dt:.2f}s "
            f"stop={stop} same={same} recount={'ok' if not problems else problems[:1]}",
            flush=True,
        )
    print(
        f"{count} fleets: {capped} stopped by the time limit, {differ} differ between two "
        f"identical calls, {bad} with a violation or a recount problem"
    )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 40)
