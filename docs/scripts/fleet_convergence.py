"""Random fleets planned in fast mode (the 5 s cap): how long the search takes to converge.

Each seed draws a metre layout: a square of side 800, 1000 or 1400 m with 150-1600 IoTDs
(0.1-1 MB each), 1-3 depots, 1-3 UAV types (battery 15, 28.3 or 40 Wh; storage 30, 50 or
80 MB; 8, 10 or 15 m/s; reserve 0, 10 or 20%), 0-3 square no-fly zones and K = N / 5
hover points; each type at a depot in turn, `count` 40 (--capped: 2-11, so that the UAVs
cannot serve every IoTD). Prints per layout the route stage's time and why it stopped,
and the share that converged within 3 s. A layout whose depot lies in a zone's margin is
refused (422) and counted apart.

    PYTHONPATH=. python docs/scripts/fleet_convergence.py [FIRST_SEED] [LAST_SEED] [--capped]
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np

from uavwpt.schema.request import parse_layout
from uavwpt.solvers.pipeline import plan_layout


def body(seed: int, capped: bool = False) -> dict:
    rng = np.random.default_rng(seed)
    side = float(rng.choice([800, 1000, 1400]))
    n = int(rng.integers(150, 1600))
    n_depots, n_types = int(rng.integers(1, 4)), int(rng.integers(1, 4))
    depots = [
        {"id": f"d{i}", "x": float(rng.uniform(0, side)), "y": float(rng.uniform(0, side))}
        for i in range(n_depots)
    ]
    fleet = []
    for t in range(n_types):
        uav = {
            "battery_wh": float(rng.choice([15, 28.305, 40])),
            "storage_mb": float(rng.choice([30, 50, 80])),
            "speed_mps": float(rng.choice([8, 10, 15])),
            "reserve_pct": float(rng.choice([0, 10, 20])),
        }
        count = int(rng.integers(2, 12)) if capped else 40
        fleet.append(
            {"id": f"t{t}", "depot": depots[t % n_depots]["id"], "count": count, "uav": uav}
        )
    iotds = [
        {"id": i, "x": float(x), "y": float(y), "data_mb": float(rng.uniform(0.1, 1.0))}
        for i, (x, y) in enumerate(rng.uniform(0, side, (n, 2)))
    ]
    zones = []
    for z in range(int(rng.integers(0, 4))):
        cx, cy = rng.uniform(0.2 * side, 0.8 * side, 2)
        r = rng.uniform(30, 100)
        ring = [[cx - r, cy - r], [cx + r, cy - r], [cx + r, cy + r], [cx - r, cy + r]]
        zones.append(
            {"id": f"z{z}", "polygon": {"type": "Polygon", "coordinates": [[*ring, ring[0]]]}}
        )
    out = {
        "depots": depots,
        "fleet": fleet,
        "iotds": iotds,
        "mode": "fast",
        "hover_points": {"count": max(20, n // 5)},
    }
    if zones:
        out["no_fly_zones"] = zones
    return out


def main(argv: list[str]) -> None:
    capped = "--capped" in argv
    given = [int(a) for a in argv if not a.startswith("--")]
    first, last = (given + [0, 24][len(given) :])[:2]
    times, refused = [], 0
    print(
        "| seed | IoTDs | depots | types | zones | K | routes | unassigned | route s | stopped by |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for seed in range(first, last):
        b = body(seed, capped)
        try:
            req = parse_layout(json.dumps(b))
            t = time.perf_counter()
            plan = plan_layout(req, time_limit_s=5.0)
            elapsed = time.perf_counter() - t
        except ValueError as e:  # the request's own checks (a depot in a zone's margin)
            refused += 1
            print(f"| {seed} | refused: {str(e)[:70]} |")
            continue
        route_s = plan.summary.timings_ms.get("route", 0.0) / 1e3
        times.append(route_s)
        zones = len(b.get("no_fly_zones", []))
        print(
            f"| {seed} | {len(b['iotds'])} | {len(b['depots'])} | {len(b['fleet'])} | {zones} "
            f"| {len(plan.hover_points)} | {len(plan.routes)} | {len(plan.unassigned)} "
            f"| {route_s:.2f} | {plan.summary.solver.stopped_by} ({elapsed:.2f} s in all) |"
        )
    within = sum(t <= 3.0 for t in times)
    print(f"\nplanned {len(times)}, refused {refused}; route stage within 3 s: {within}")
    print(f"route stage s: median {np.median(times):.2f}, max {max(times):.2f}")


if __name__ == "__main__":
    main(sys.argv[1:])
