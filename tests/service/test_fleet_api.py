"""A real fleet over HTTP (real uvicorn): depots and IoTDs in lat/lon, two UAV types; the
plan says who flies what, GeoJSON draws it, a mission flies one route, bad fleets are 422s
naming the field."""

import httpx
import pytest
from geojson_pydantic import FeatureCollection
from servers import api

from uavwpt.solvers.geo.frame import LocalFrame

FRAME = LocalFrame(48.137, 11.575)
WING = {
    "battery_wh": 200.0,
    "storage_mb": 2.0,
    "speed_mps": 16.0,
    "altitude_m": 30.0,
    "flight_power_w": 60.0,
    "hover_power_w": 120.0,
    "transmit_power_w": 10.0,
}


def at(x: float, y: float) -> dict[str, float]:
    lat, lon = FRAME.to_latlon(x, y)
    return {"lat": float(lat), "lon": float(lon)}


def body() -> dict:
    iotds = [
        {"id": f"s{i}", **at(80.0 * (i % 6) - 200, 70.0 * (i // 6) - 150), "data_mb": 0.5}
        for i in range(24)
    ]
    return {
        "depots": [{"id": "north", **at(0, 400)}, {"id": "south", **at(0, -400)}],
        "fleet": [
            {
                "id": "quad",
                "depot": "north",
                "count": 1,
                "uav": {"storage_mb": 6.0, "battery_wh": 200.0},
            },
            {"id": "wing", "depot": "south", "count": 8, "uav": WING},
        ],
        "iotds": iotds,
        "hover_points": {"count": 12},
        "mode": "fast",
        "time_limit_s": 2.0,
    }


@pytest.fixture(scope="module")
def service(tmp_path_factory):
    with api(tmp_path_factory.mktemp("fleet")) as url:
        yield url


def test_a_fleet_in_latlon_is_planned_drawn_and_flown(service):
    r = httpx.post(f"{service}/v1/plan", json=body(), timeout=60)
    assert r.status_code == 200, r.text
    plan = r.json()
    assert {d["id"] for d in plan["depots"]} == {"north", "south"}
    assert {r["uav_type"] for r in plan["routes"]} == {"quad", "wing"}  # 6 MB + 2 MB each
    assert sum(r["uav_type"] == "quad" for r in plan["routes"]) == 1
    for route in plan["routes"]:
        assert route["depot"] == {"quad": "north", "wing": "south"}[route["uav_type"]]
        assert route["battery_used"] <= 1 + 1e-9
        assert all(s["lat"] is not None for s in route["steps"])
    assert plan["summary"]["frame"]["kind"] == "aeqd"
    assert plan["summary"]["feasible"], (plan["unassigned"][:3], plan["summary"]["violations"])

    geo = httpx.post(
        f"{service}/v1/plan", json=body(), timeout=60, headers={"Accept": "application/geo+json"}
    )
    assert geo.status_code == 200, geo.text
    fc = FeatureCollection.model_validate(geo.json())
    lines = [f for f in fc.features if f.geometry.type == "LineString"]
    assert {f.properties["uav_type"] for f in lines} == {"quad", "wing"}

    wing = next(r for r in plan["routes"] if r["uav_type"] == "wing")
    m = httpx.post(
        f"{service}/v1/missions",
        json={"plan": plan, "uav": wing["uav"], "format": "wpl"},
        timeout=30,
    )
    assert m.status_code == 200, m.text
    lines = m.text.splitlines()
    assert lines[0] == "QGC WPL 110"
    assert len(lines) == 1 + 3 + len(wing["hover_point_ids"])  # home, take-off, RTL
    altitudes = {float(line.split("\t")[10]) for line in lines[3:-1]}
    assert altitudes == {30.0}  # the wing's altitude


def test_bad_fleets_are_422s_naming_the_field(service):
    bad = body()
    bad["fleet"][1]["depot"] = "east"
    r = httpx.post(f"{service}/v1/plan", json=bad, timeout=30)
    assert r.status_code == 422
    assert "fleet.1.depot" in {e["loc"] for e in r.json()["errors"]}
    bad = body()
    bad["iotds"][0] = {"id": "s0", "x": 1.0, "y": 2.0, "data_mb": 0.5}
    r = httpx.post(f"{service}/v1/plan", json=bad, timeout=30)
    assert r.status_code == 422
    assert any("mixed coordinate kinds" in e["msg"] for e in r.json()["errors"])


def test_the_openapi_fleet_example_plans_with_both_types_at_their_depots():
    from uavwpt.schema.request import parse_layout
    from uavwpt.service.examples import FLEET_REQUEST
    from uavwpt.solvers.pipeline import plan_layout

    plan = plan_layout(parse_layout(FLEET_REQUEST))
    assert plan.summary.feasible and plan.summary.frame.kind == "aeqd"
    homes = {"quad": "north", "wing": "south"}
    assert all(r.depot == homes[r.uav_type] for r in plan.routes)
