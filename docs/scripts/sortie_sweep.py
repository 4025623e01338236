"""Random fleets (fleet_sweep's: 1-3 depots, 1-3 types, 20-400 IoTDs, metres or lat/lon)
flown as sorties: each type 1-3 airframes, a 60-300 s turnaround, and on a third of them
packs (2-5, recharged in 600-1800 s or not), planned by the makespan objective twice and
by the energy objective once, through fast mode. For each: the independent recount (its
schedule check too), whether the two makespan plans are the same, and the makespan
objective's makespan against the energy objective's. Run from the checkout:
python docs/scripts/sortie_sweep.py [count]
"""

import json
import sys
import time

import numpy as np
from fleet_sweep import random_fleet

from uavwpt.recount import recount
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.pipeline import plan_layout


def with_sorties(body: dict, seed: int) -> dict:
    rng = np.random.default_rng(1000 + seed)
    for member in body["fleet"]:
        uav = member["uav"]
        uav["airframes"] = int(rng.integers(1, 4))
        uav["turnaround_s"] = float(rng.integers(60, 301))
        if rng.random() < 1 / 3:
            uav["packs"] = int(rng.integers(2, 6))
            if rng.random() < 0.5:
                uav["recharge_s"] = float(rng.integers(600, 1801))
    return body


def planned(body: dict, objective: str):
    req = parse_layout(json.loads(json.dumps(body | {"objective": objective})))
    t = time.perf_counter()
    plan = plan_layout(req)
    return req, plan, time.perf_counter() - t


def main(count: int) -> None:
    bad = differ = later = 0
    for seed in range(count):
        body = with_sorties(random_fleet(seed), seed)
        req, plan, dt = planned(body, "makespan")
        _, again, _ = planned(body, "makespan")
        _, energy, _ = planned(body, "energy")
        rc = recount(json.loads(req.model_dump_json()), json.loads(plan.model_dump_json()))
        problems = [p for p in rc.problems if "unassigned" not in p]
        same = [r.hover_point_ids for r in plan.routes] == [
            r.hover_point_ids for r in again.routes
        ] and plan.summary.makespan_s == again.summary.makespan_s
        ms, me = plan.summary.makespan_s or 0.0, energy.summary.makespan_s or 0.0
        served = len(plan.unassigned) <= len(energy.unassigned)
        bad += bool(problems)
        differ += not same
        later += ms > me + 1e-6 and served
        frames = [m["uav"]["airframes"] for m in body["fleet"]]
        print(
            f"{seed:2d} iotds={len(body['iotds']):3d} types={len(body['fleet'])} "
            f"airframes={frames} sorties={len(plan.routes):2d} makespan={ms:7.0f} "
            f"(energy objective {me:7.0f}) unassigned={len(plan.unassigned):3d} "
            f"time={dt:.2f}s same={same} recount={'ok' if not problems else problems[:2]}",
            flush=True,
        )
    print(
        f"{count} fleets: {bad} with a recount problem, {differ} differ between two "
        f"identical calls, {later} land later than the energy objective's plan"
    )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 20)
