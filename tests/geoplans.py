"""Plans for the GeoJSON and mission tests: a small layout in metres planned as it is (no
lat/lon), and with `origin` (48.1, 11.5), which gives every point its lat/lon."""

from __future__ import annotations

import functools
import json

from uavwpt.schema.plan import Plan
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.pipeline import plan_layout

ORIGIN = {"lat": 48.1, "lon": 11.5}
# two routes on a small battery, and one IoTD too far to reach (unassigned)
LAYOUT = {
    "depot": {"x": 0, "y": 0},
    "iotds": [
        {"id": "a", "x": 300, "y": 0, "data_mb": 0.3},
        {"id": "b", "x": 305, "y": 8, "data_mb": 0.2},
        {"id": "c", "x": -300, "y": 40, "data_mb": 0.4},
        {"id": "d", "x": 0, "y": 320, "data_mb": 0.3},
        {"id": "far", "x": 9000, "y": 0, "data_mb": 0.3},
    ],
    "uav": {"battery_wh": 3.0},
    "method": "nn2opt",
    "seed": 0,
}


@functools.cache
def _plan_json(geographic: bool) -> str:
    layout = LAYOUT | {"origin": ORIGIN} if geographic else LAYOUT
    return plan_layout(parse_layout(json.dumps(layout))).model_dump_json()


def metre_plan() -> Plan:
    """The layout's plan: x, y only, lat/lon null."""
    return Plan.model_validate_json(_plan_json(False))


def geographic_plan() -> Plan:
    """The layout's plan with `origin`: lat/lon on every point."""
    return Plan.model_validate_json(_plan_json(True))
