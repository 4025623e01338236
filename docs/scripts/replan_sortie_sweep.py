"""Re-plans of plans flown as sorties: the paper's layouts (seeds 1-5, 2 and 3 airframes,
8 MB storage, packs on odd seeds) and the unusual and lat/lon layouts of
violation_sweep.py on 2 airframes, each planned, flown to mid-mission, then every event of
`uavwpt.flight_events`; print the re-plans with summary.violations or a problem of the
independent recount (its schedule check included; IoTDs it lists as unassigned aside).
Run from the checkout: python docs/scripts/replan_sortie_sweep.py
"""

import copy
import json
import sys

sys.path[:0] = ["tests", "tests/solvers", "docs/scripts"]  # the unusual layouts of the tests
from test_unusual_layouts import layouts  # noqa: E402
from violation_sweep_layouts import sweep_cases  # noqa: E402

from uavwpt.flight_events import EVENTS, event_body  # noqa: E402
from uavwpt.recount import recount  # noqa: E402
from uavwpt.schema.request import parse_layout  # noqa: E402
from uavwpt.solvers.generate import generate_layout  # noqa: E402
from uavwpt.solvers.pipeline import plan_layout  # noqa: E402


def with_crew(body: dict, crew: dict) -> dict:
    out = copy.deepcopy(body)
    for member in out["fleet"] if out.get("fleet") else [out]:
        member["uav"] = (member.get("uav") or {}) | crew
    return out


def cases() -> dict[str, dict]:
    out = {}
    for seed in range(1, 6):
        k = 30 + 6 * seed
        body = json.loads(generate_layout(5 * k, k, seed=seed).model_dump_json())
        body["hover_points"] = {"count": k}
        for frames in (2, 3):
            crew = {"storage_mb": 8.0, "airframes": frames, "turnaround_s": 120.0}
            if seed % 2:
                crew |= {"packs": 6, "recharge_s": 900.0}
            out[f"paper seed {seed}, {frames} airframes"] = with_crew(body, crew)
    for name, body in sweep_cases(layouts()).items():
        out[f"{name}, 2 airframes"] = with_crew(body, {"airframes": 2, "turnaround_s": 90.0})
    return out


n = bad = skipped = 0
for name, body in cases().items():
    plan = plan_layout(parse_layout(body), time_limit_s=3.0)
    for event in EVENTS:
        try:
            req = event_body(body, plan, event, 1)
        except ValueError:  # no UAV in the air at mid-mission (all in a turnaround)
            skipped += 1
            continue
        after = plan_layout(parse_layout(req))
        rc = recount(
            json.loads(parse_layout(req).model_dump_json()), json.loads(after.model_dump_json())
        )
        problems = [p for p in rc.problems if "unassigned" not in p]
        kinds = [v.kind for v in after.summary.violations]
        n += 1
        bad += bool(problems or kinds)
        if problems or kinds:
            print(f"{name:45s} {event:8s} violations={kinds} recount={problems[:3]}")
print(
    f"{n} re-plans, {bad} with violations or recount problems, {skipped} events skipped "
    "(no UAV in the air at mid-mission)"
)
