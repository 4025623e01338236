"""Re-plan the sweep's layouts (the unusual layouts of tests/solvers/test_unusual_layouts.py,
lat/lon at the poles and across the antimeridian, with a zone and a 20% reserve and
without) after several events at once at mid-mission: the busiest flying UAV lost, another
flying one with a pack 30% lower, 10 IoTDs added and 10 not yet served removed; print each
re-plan's summary.violations and the independent recount's problems (IoTDs it lists as
unassigned aside). Run from the checkout: python docs/scripts/replan_compound_sweep.py
"""

import json
import sys

import numpy as np

sys.path[:0] = ["tests", "tests/solvers", "docs/scripts"]
from test_unusual_layouts import layouts  # noqa: E402
from violation_sweep_layouts import sweep_cases  # noqa: E402

from uavwpt.flight_events import mid_mission, new_iotds  # noqa: E402
from uavwpt.outputs.fleet_state import fleet_state_at  # noqa: E402
from uavwpt.recount import recount  # noqa: E402
from uavwpt.schema.request import parse_layout  # noqa: E402
from uavwpt.solvers.pipeline import plan_layout  # noqa: E402


def compound_body(body: dict, plan, seed: int) -> dict | None:  # type: ignore[no-untyped-def]
    """The re-plan request of the four events together; None with fewer than two UAVs in
    the air at mid-mission."""
    state = fleet_state_at(plan, mid_mission(plan))
    flying = [s for s in state if s["status"] == "flying"]
    if len(flying) < 2:
        return None
    left = {r.uav: len(r.hover_point_ids) for r in plan.routes}
    flying.sort(key=lambda s: left[s["route"]] - len(s["done"]), reverse=True)
    flying[0].update(status="lost", position=None, battery_left_wh=None)
    flying[1]["battery_left_wh"] *= 0.7
    rng = np.random.default_rng(seed)
    done = {h for s in state for h in s["done"]}
    todo = [i for h in plan.hover_points if h.id not in done for i in h.iotd_ids]
    gone = set(rng.choice(todo, min(10, len(todo)), replace=False).tolist())
    iotds = [d for d in body["iotds"] if d["id"] not in gone]
    out = {k: v for k, v in body.items() if k != "hover_points"}
    out |= {
        "iotds": iotds + new_iotds(body["iotds"], 10, rng),
        "previous_plan": json.loads(plan.model_dump_json()),
        "fleet_state": state,
    }
    return out


bad = skipped = 0
for name, body in sweep_cases(layouts()).items():
    plan = plan_layout(parse_layout(body), time_limit_s=5.0)
    req = compound_body(body, plan, 1)
    if req is None:
        skipped += 1
        print(f"{name:40s} skipped: fewer than two UAVs in the air at mid-mission")
        continue
    after = plan_layout(parse_layout(req))
    rc = recount(
        json.loads(parse_layout(req).model_dump_json()), json.loads(after.model_dump_json())
    )
    probs = [x for x in rc.problems if "unassigned" not in x]
    v = after.summary.violations
    bad += bool(v or probs)
    ch = after.changes
    print(
        f"{name:40s} routes={len(after.routes):2d} unassigned={len(after.unassigned):3d} "
        f"violations={len(v)} recount={'ok' if not probs else probs[:2]} "
        f"released={len(ch.released_from_lost) if ch else 0} moved={len(ch.moved) if ch else 0}"
    )
print(f"re-plans with violations or recount problems: {bad}; skipped: {skipped}")
