"""Re-plan the unusual layouts of tests/solvers/test_unusual_layouts.py and lat/lon layouts at
the poles and across the antimeridian (with a zone and a 20% reserve, and without): each
planned, flown to mid-mission, then every event of `uavwpt.flight_events` (a UAV lost, 10
IoTDs added, 10 removed, a battery 30% low); print each re-plan's summary.violations, the
independent recount's problems (IoTDs it lists as unassigned aside) and its changes. Run from
the checkout: python docs/scripts/replan_sweep.py
"""

import json
import sys

sys.path[:0] = ["tests", "tests/solvers", "docs/scripts"]
from test_unusual_layouts import layouts  # noqa: E402
from violation_sweep_layouts import sweep_cases  # noqa: E402

from uavwpt.flight_events import EVENTS, event_body  # noqa: E402
from uavwpt.recount import recount  # noqa: E402
from uavwpt.schema.request import parse_layout  # noqa: E402
from uavwpt.solvers.pipeline import plan_layout  # noqa: E402

cases = sweep_cases(layouts())
bad = skipped = 0
for name, body in cases.items():
    try:
        plan = plan_layout(parse_layout(body), time_limit_s=5.0)
    except Exception as e:
        print(f"{name:34s} REFUSED {type(e).__name__}: {str(e)[:80]}")
        continue
    body = {k: v for k, v in body.items() if k != "hover_points"}
    for event in EVENTS:
        try:
            req = event_body(body, plan, event, seed=1)
        except (ValueError, IndexError) as e:  # no UAV flying at mid-mission, too few IoTDs
            skipped += 1
            print(f"{name:34s} {event:8s} no such event here ({type(e).__name__})")
            continue
        out = plan_layout(parse_layout(req))
        rc = recount(
            json.loads(parse_layout(req).model_dump_json()), json.loads(out.model_dump_json())
        )
        probs = [x for x in rc.problems if "unassigned" not in x]
        v = out.summary.violations
        bad += bool(v or probs)
        ch = out.changes
        print(
            f"{name:34s} {event:8s} routes={len(out.routes):2d} "
            f"unassigned={len(out.unassigned):3d} changes={ch.change_count} "
            f"violations={[x.kind for x in v]} recount={'ok' if not probs else probs[:2]}"
        )
print("re-plans with violations or recount problems:", bad, "events that did not apply:", skipped)
