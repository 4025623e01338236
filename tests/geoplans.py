"""Plans with lat/lon for the GeoJSON and mission tests: a small layout in metres, planned
for real, then every point given the lat/lon of its x, y in the AEQD frame centred on
(48.1, 11.5), as a layout sent in lat/lon gets them."""

from __future__ import annotations

import functools
import json

from uavwpt.solvers.geo.frame import LocalFrame
from uavwpt.solvers.layout import parse_layout
from uavwpt.solvers.pipeline import plan_layout
from uavwpt.solvers.plan import Frame, GeoPoint, Plan

FRAME = LocalFrame(48.1, 11.5)
# two routes on a small battery, and one IoTD too far to reach (unassigned)
LAYOUT = {"depot": {"x": 0, "y": 0},
          "iotds": [{"id": "a", "x": 300, "y": 0, "data_mb": 0.3},
                    {"id": "b", "x": 305, "y": 8, "data_mb": 0.2},
                    {"id": "c", "x": -300, "y": 40, "data_mb": 0.4},
                    {"id": "d", "x": 0, "y": 320, "data_mb": 0.3},
                    {"id": "far", "x": 9000, "y": 0, "data_mb": 0.3}],
          "uav": {"battery_wh": 3.0}, "method": "nn2opt", "seed": 0}


@functools.cache
def _metre_plan_json() -> str:
    return plan_layout(parse_layout(json.dumps(LAYOUT))).model_dump_json()


def metre_plan() -> Plan:
    """The layout's plan as planned: x, y only, lat/lon null."""
    return Plan.model_validate_json(_metre_plan_json())


def _place(point: GeoPoint) -> None:
    x, y = getattr(point, "x", None), getattr(point, "y", None)
    if x is not None and y is not None:
        lat, lon = FRAME.to_latlon(x, y)
        point.lat, point.lon = float(lat), float(lon)


def with_latlon(plan: Plan) -> Plan:
    """The plan (changed in place) with lat/lon on every point, its frame the AEQD one."""
    for group in (plan.depots, plan.hover_points, plan.allocations, plan.unassigned):
        for point in group:
            _place(point)
    for route in plan.routes:
        for step in route.steps:
            _place(step)
    plan.summary.frame = Frame(kind="aeqd", crs=FRAME.crs,
                               origin=GeoPoint(lat=FRAME.origin_lat, lon=FRAME.origin_lon))
    return plan


def geographic_plan() -> Plan:
    """The layout's plan with lat/lon."""
    return with_latlon(metre_plan())
