"""The independent recount with no-fly zones and a battery reserve: it passes real plans
around a square, a U-shaped, a holed and a two-part zone (metres and lat/lon), and flags a
leg through a zone, a bend moved into one, a hover point within the margin and a route over
its reserve."""

from __future__ import annotations

import copy
import functools
import json

import pytest

from uavwpt.recount import recount
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.generate import generate_layout
from uavwpt.solvers.geo.frame import LocalFrame, placed
from uavwpt.solvers.pipeline import plan_layout


def polygon(*rings: list[tuple[float, float]]) -> dict:
    """A GeoJSON Polygon from open rings (closed here)."""
    return {"type": "Polygon", "coordinates": [[*map(list, r), list(r[0])] for r in rings]}


def box(x0: float, y0: float, x1: float, y1: float) -> list[tuple[float, float]]:
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


AIRPORT = {"id": "airport", "polygon": polygon(box(600, 300, 800, 700))}
U_SHAPE = {
    "id": "u",
    "polygon": polygon(
        [
            (550, 250),
            (850, 250),
            (850, 750),
            (800, 750),
            (800, 300),
            (600, 300),
            (600, 750),
            (550, 750),
        ]
    ),
}
HOLED = {"id": "holed", "polygon": polygon(box(150, 550, 450, 850), box(250, 650, 350, 750))}
TWO_PARTS = {
    "id": "two",
    "polygon": {
        "type": "MultiPolygon",
        "coordinates": [
            polygon(box(150, 150, 350, 300))["coordinates"],
            polygon(box(650, 650, 850, 800))["coordinates"],
        ],
    },
}
ZONES = {"square": [AIRPORT], "u": [U_SHAPE], "hole": [HOLED], "multi": [TWO_PARTS]}


def layout(zones: list[dict], **extra: object) -> dict:
    body = json.loads(generate_layout(80, 16, seed=6).model_dump_json())
    body.update(hover_points={"count": 16}, no_fly_zones=zones, uav={"reserve_pct": 20.0}, **extra)
    return body


@functools.cache
def _planned(body_json: str) -> tuple[str, str]:
    req = parse_layout(json.loads(body_json))
    return req.model_dump_json(), plan_layout(req, time_limit_s=0.5).model_dump_json()


def planned(body: dict) -> tuple[dict, dict]:
    """The request (with its defaults) and its plan, as JSON dicts (fresh copies)."""
    req, plan = _planned(json.dumps(body, sort_keys=True))
    return json.loads(req), json.loads(plan)


def served_problems(req: dict, plan: dict) -> list[str]:
    """The recount's problems, less IoTDs left unassigned (those in or ringed by a zone)."""
    return [p for p in recount(req, plan).problems if "unassigned" not in p]


def bent_route(plan: dict) -> tuple[dict, list[int]]:
    """A route with via steps, and their indices."""
    for r in plan["routes"]:
        vias = [j for j, s in enumerate(r["steps"]) if s["type"] == "via"]
        if vias:
            return r, vias
    raise AssertionError("no route bends round a zone")


@pytest.mark.parametrize("name", list(ZONES))
def test_real_zone_plans_recount_clean(name):
    req, plan = planned(layout(ZONES[name]))
    assert plan["airspace"]["blocked_legs"] > 0
    bent_route(plan)
    assert served_problems(req, plan) == []
    assert max(r["battery_used"] for r in plan["routes"]) <= 0.8 + 1e-9


def test_a_latlon_plan_is_checked_against_the_plans_own_zone_metres():
    frame = LocalFrame(48.137, 11.575)
    body = placed(layout([]), frame)
    zone = copy.deepcopy(U_SHAPE)
    for ring in zone["polygon"]["coordinates"]:
        for p in ring:
            lat, lon = frame.to_latlon(p[0], p[1])
            p[:] = [float(lon), float(lat)]
    body["no_fly_zones"] = [zone]
    req, plan = planned(body)
    assert req["iotds"][0]["x"] is None and plan["airspace"]["blocked_legs"] > 0
    assert served_problems(req, plan) == []
    route, vias = bent_route(plan)
    del route["steps"][vias[0]]
    assert any("from zone 'u'" in p for p in recount(req, plan).problems)
    plan["airspace"] = None
    assert "the plan's airspace is null" in " ".join(recount(req, plan).problems)


def test_a_leg_without_its_bends_crosses_the_zone():
    req, plan = planned(layout([AIRPORT]))
    route, _ = bent_route(plan)
    route["steps"] = [s for s in route["steps"] if s["type"] != "via"]
    problems = recount(req, plan).problems
    assert any("from zone 'airport'" in p for p in problems), problems
    assert any("length" in p for p in problems)  # the plan's length is the bent one


def test_a_bend_moved_into_the_zone_is_caught():
    req, plan = planned(layout([AIRPORT]))
    route, vias = bent_route(plan)
    route["steps"][vias[0]].update(x=700.0, y=500.0)
    problems = recount(req, plan).problems
    assert any("comes 0 m from zone 'airport'" in p for p in problems), problems


def test_a_via_step_that_holds_is_caught():
    req, plan = planned(layout([AIRPORT]))
    route, vias = bent_route(plan)
    route["steps"][vias[0]]["departure_s"] += 5.0
    problems = recount(req, plan).problems
    assert any(f"step {vias[0]}: departure_s" in p for p in problems), problems


def test_a_wider_margin_in_the_request_flags_legs_and_hover_points():
    req, plan = planned(layout([AIRPORT]))
    req["airspace"]["margin_m"] = 150.0
    problems = recount(req, plan).problems
    assert any("plan airspace margin_m 10.0" in p for p in problems)
    assert any(p.startswith("hover point") and "within 150 m" in p for p in problems)
    assert any("margin 150 m" in p for p in problems)


def test_no_margin_still_keeps_legs_out_of_the_zone():
    req, plan = planned(layout([AIRPORT], airspace={"margin_m": 0.0}))
    assert served_problems(req, plan) == []
    route, _ = bent_route(plan)
    route["steps"] = [s for s in route["steps"] if s["type"] != "via"]
    assert any("from zone 'airport'" in p for p in recount(req, plan).problems)


def test_a_route_over_its_reserve_is_caught():
    req, plan = planned(layout([AIRPORT]))
    most = max(r["battery_used"] for r in plan["routes"])
    req["uav"]["reserve_pct"] = 100 * (1 - most / 2)  # half the most-used route's energy
    problems = recount(req, plan).problems
    assert any("over the battery less its" in p for p in problems), problems


def test_a_zone_above_the_uavs_is_not_one_the_legs_avoid():
    """A FeatureCollection (as the body gives it; the parsed request lists its zones): the
    airport applies at 20 m, a band at 50..80 m does not and the straight legs cross it;
    the recount says so only when the request's band is moved down to them."""
    high = {
        "type": "Feature",
        "geometry": polygon(box(100, 100, 900, 200)),
        "properties": {"id": "high", "floor_m": 50.0, "ceiling_m": 80.0},
    }
    low = {"type": "Feature", "id": "airport", "geometry": AIRPORT["polygon"]}
    collection = {"type": "FeatureCollection", "features": [high, low]}
    req, plan = planned(layout(collection))
    assert [z["applies"] for z in plan["airspace"]["zones"]] == [False, True]
    assert served_problems(req, plan) == []
    assert served_problems({**req, "no_fly_zones": collection}, plan) == []
    high["properties"]["floor_m"] = 0.0
    problems = recount({**req, "no_fly_zones": collection}, plan).problems
    assert any("from zone 'high'" in p for p in problems), problems
    assert any("applies False, recounted True" in p for p in problems)
