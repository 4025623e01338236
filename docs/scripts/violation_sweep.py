"""Plan the unusual layouts of tests/solvers/test_unusual_layouts.py and lat/lon layouts at
the poles and across the antimeridian (with a zone and a 20% reserve, and without); print
each plan's summary.violations and the independent recount's problems (IoTDs it lists as
unassigned aside). Run from the checkout: python docs/scripts/violation_sweep.py
"""

import json
import sys

sys.path[:0] = ["tests", "tests/solvers", "docs/scripts"]  # the unusual layouts of the tests
from test_unusual_layouts import layouts  # noqa: E402
from violation_sweep_layouts import sweep_cases  # noqa: E402

from uavwpt.recount import recount  # noqa: E402
from uavwpt.schema.request import parse_layout  # noqa: E402
from uavwpt.solvers.pipeline import plan_layout  # noqa: E402

cases = sweep_cases(layouts())
bad = 0
for name, body in cases.items():
    try:
        p = plan_layout(parse_layout(body), time_limit_s=5.0)
    except Exception as e:
        print(f"{name:40s} REFUSED {type(e).__name__}: {str(e)[:100]}")
        continue
    rc = recount(json.loads(parse_layout(body).model_dump_json()), json.loads(p.model_dump_json()))
    probs = [x for x in rc.problems if "unassigned" not in x]
    v = p.summary.violations
    bad += bool(v or probs)
    print(
        f"{name:40s} routes={len(p.routes):2d} unassigned={len(p.unassigned):3d} "
        f"violations={len(v)} recount={'ok' if not probs else probs[:2]}"
    )
print("plans with violations or recount problems:", bad)
