"""Plans for the tests of the outputs in wind: a small layout with `origin` planned in still
air (one route of five hover points, six legs), and that plan made by hand into one as a
plan made in wind carries it: an airspeed, ground speed and heading on the step each leg
leaves, and `summary.wind`."""

from __future__ import annotations

import functools
import json
from collections.abc import Sequence

from uavwpt.schema.air import Wind
from uavwpt.schema.plan import Plan, RouteOut
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.pipeline import plan_layout

ORIGIN = {"lat": 48.1, "lon": 11.5}
LAYOUT = {
    "depot": {"x": 0, "y": 0},
    "iotds": [
        {"id": "a", "x": 300, "y": 0, "data_mb": 0.3},
        {"id": "b", "x": 300, "y": 300, "data_mb": 0.2},
        {"id": "c", "x": 0, "y": 300, "data_mb": 0.4},
        {"id": "d", "x": -300, "y": 300, "data_mb": 0.3},
        {"id": "e", "x": -300, "y": 0, "data_mb": 0.3},
    ],
    "origin": ORIGIN,
    "method": "nn2opt",
    "seed": 0,
}
# per leg: two equal once rounded to 0.01 m/s (12.0, 12.004), two more (15.46), one
# unknown (it keeps the last), and a last one of its own
LEG_AIRSPEEDS: tuple[float | None, ...] = (12.0, 12.004, 15.456, 15.4649, None, 9.5)
WEST_WIND = Wind(speed_mps=6.0, from_deg=270.0)


@functools.cache
def _still_json() -> str:
    return plan_layout(parse_layout(json.dumps(LAYOUT))).model_dump_json()


def still_plan() -> Plan:
    """The layout's plan in still air with the constant power model: no airspeeds."""
    plan = Plan.model_validate_json(_still_json())
    assert len(plan.routes) == 1 and len(plan.routes[0].steps) == len(LEG_AIRSPEEDS) + 1
    return plan


def _flown(route: RouteOut, airspeeds: Sequence[float | None]) -> RouteOut:
    """`route` with airspeeds[k] on the step leg k leaves (the end step none), a ground
    speed 1 m/s below it and a heading of 10 degrees per leg."""
    assert len(airspeeds) == len(route.steps) - 1
    steps = [
        step.model_copy(
            update={
                "airspeed_mps": v,
                "ground_speed_mps": None if v is None else v - 1.0,
                "heading_deg": None if v is None else 10.0 * k,
            }
        )
        for k, (step, v) in enumerate(zip(route.steps, airspeeds, strict=False))
    ]
    return route.model_copy(update={"steps": [*steps, route.steps[-1]]})


def airspeed_plan(
    airspeeds: Sequence[float | None] = LEG_AIRSPEEDS, wind: Wind | None = WEST_WIND
) -> Plan:
    """The still plan with `airspeeds` on its legs and `wind` in its summary."""
    plan = still_plan()
    routes = [_flown(route, airspeeds) for route in plan.routes]
    return plan.model_copy(
        update={"routes": routes, "summary": plan.summary.model_copy(update={"wind": wind})}
    )
