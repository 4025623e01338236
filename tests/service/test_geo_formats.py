"""Missions and GeoJSON over HTTP, against a real uvicorn with API keys: POST /v1/missions
(and its deprecated alias), `Accept: application/geo+json` on a fast plan and a job, a
plan with a no-fly zone as GeoJSON, mission and fence, the errors with their codes, and
what the OpenAPI document says."""

import json
import time

import httpx
import pytest
from geojson_pydantic import FeatureCollection
from geoplans import ORIGIN, geographic_plan, metre_plan
from pymavlink import mavutil
from pymavlink.mavwp import MAVWPLoader
from servers import api
from zoneplans import ZONE_LATLON

from uavwpt.service.geo import GEOJSON, wants_geojson

KEY = "geo-key-0123456789"
AUTH = {"Authorization": f"Bearer {KEY}"}
LAYOUT = {
    "iotds": [
        {"id": "a", "x": 420.0, "y": 510.0, "data_mb": 0.35},
        {"id": "b", "x": 423.5, "y": 507.2, "data_mb": 0.25},
        {"id": "c", "x": 610.0, "y": 580.0, "data_mb": 0.4},
    ],
    "method": "nn2opt",
    "time_limit_s": 0.2,
}


@pytest.fixture(scope="module")
def service(tmp_path_factory):
    with api(tmp_path_factory.mktemp("geo"), api_keys=f"geo={KEY}", retry_after_s="1") as url:
        yield url


def mission(url, body, path="/v1/missions", headers=AUTH):
    return httpx.post(f"{url}{path}", json=body, headers=headers, timeout=30)


def wait_for(job_url: str) -> httpx.Response:
    """GET the job as GeoJSON until it is more than the job view (queued, running)."""
    deadline = time.monotonic() + 60
    while (view := httpx.get(job_url, headers=AUTH | {"Accept": GEOJSON}, timeout=10)).headers[
        "content-type"
    ] == "application/json":
        assert view.json()["status"] in ("queued", "running"), view.text  # the view until then
        assert time.monotonic() < deadline
        time.sleep(0.2)
    return view


def test_a_mission_file_in_either_format_and_under_the_deprecated_path(service, tmp_path):
    plan = geographic_plan().model_dump(mode="json")
    r = mission(service, {"plan": plan, "uav": 1, "format": "wpl"})
    assert r.status_code == 200, r.text
    assert r.headers["content-type"].startswith("text/plain")
    assert r.headers["content-disposition"] == "attachment; filename=uav1.waypoints"
    path = tmp_path / "uav1.waypoints"
    path.write_text(r.text)
    assert MAVWPLoader().load(str(path)) == 3 + len(plan["routes"][1]["hover_point_ids"])

    r = mission(service, {"plan": plan, "uav": 0, "format": "qgc"}, path="/missions")
    assert r.status_code == 200, r.text
    assert r.headers["content-type"] == "application/json"
    assert r.headers["content-disposition"] == "attachment; filename=uav0.plan"
    assert r.json()["fileType"] == "Plan" and r.json()["mission"]["items"]
    assert mission(service, {"plan": plan, "uav": 0}).text.startswith("QGC WPL 110\n")


def test_mission_errors_have_their_code_and_name_the_field(service):
    plan = geographic_plan().model_dump(mode="json")
    cases = [
        (
            {"plan": metre_plan().model_dump(mode="json"), "uav": 0},
            "not_geographic",
            "plan.routes.0.steps.0",
        ),
        ({"plan": plan, "uav": 9}, "unknown_route", "uav"),
        ({"plan": plan, "uav": 0, "format": "kml"}, "invalid_layout", "format"),
        ({"plan": plan, "uav": "0"}, "invalid_layout", "uav"),
        ({"plan": plan, "uav": 0, "extra": 1}, "invalid_layout", "extra"),
        ({"uav": 0}, "invalid_layout", "plan"),
    ]
    number_as_text = json.loads(json.dumps(plan))
    number_as_text["routes"][0]["length_m"] = "5"  # the schema says number: refused
    cases.append(({"plan": number_as_text, "uav": 0}, "invalid_layout", "plan.routes.0.length_m"))
    for body, code, loc in cases:
        r = mission(service, body)
        assert r.status_code == 422, (body.get("uav"), r.text)
        assert r.headers["content-type"] == "application/problem+json"
        assert r.json()["code"] == code and r.json()["errors"][0]["loc"] == loc, r.json()
    r = mission(service, {"plan": metre_plan().model_dump(mode="json"), "uav": 0})
    assert "origin" in r.json()["detail"] and r.json()["title"] == "The plan has no lat/lon"


def test_missions_need_a_valid_key_before_the_body_is_read(service):
    for headers in ({}, {"Authorization": "Bearer not-the-key"}):
        r = httpx.post(f"{service}/v1/missions", content=b"{not json", headers=headers)
        assert r.status_code == 401 and r.headers["www-authenticate"] == "Bearer"
        assert r.json()["code"] == "unauthorized"
    r = httpx.post(f"{service}/v1/missions", content=b"{not json", headers=AUTH)
    assert r.status_code == 422 and r.json()["code"] == "invalid_layout"
    assert r.headers["x-request-id"]  # the request context applies too


def test_geojson_of_a_plan_in_metres_is_a_422_not_geographic(service):
    body = LAYOUT | {"mode": "fast"}
    r = httpx.post(f"{service}/v1/plan", json=body, timeout=60, headers=AUTH | {"Accept": GEOJSON})
    assert r.status_code == 422 and r.json()["code"] == "not_geographic", r.text
    assert r.json()["errors"][0]["loc"] == "depots.0"
    r = httpx.post(f"{service}/v1/plan", json=body, headers=AUTH, timeout=60)
    assert r.status_code == 200 and r.headers["content-type"] == "application/json"
    assert r.headers["vary"] == "Accept"


def test_geojson_of_a_job_once_it_has_succeeded(service):
    r = httpx.post(
        f"{service}/v1/plan", json=LAYOUT | {"mode": "quality"}, headers=AUTH, timeout=30
    )
    assert r.status_code == 202, r.text
    job_url = f"{service}{r.headers['location']}"
    view = wait_for(job_url)  # the plan of a layout in metres has no lat/lon
    assert view.status_code == 422 and view.json()["code"] == "not_geographic"
    assert view.json()["errors"][0]["loc"] == "plan.depots.0"
    plain = httpx.get(job_url, headers=AUTH, timeout=10)
    assert plain.json()["status"] == "succeeded" and plain.headers["vary"] == "Accept"


def test_a_fast_plan_as_geojson(service):
    body = LAYOUT | {"mode": "fast", "origin": ORIGIN}
    r = httpx.post(
        f"{service}/v1/plan",
        json=body,
        timeout=60,
        headers=AUTH | {"Accept": f"{GEOJSON}, application/json;q=0.5"},
    )
    assert r.status_code == 200, r.text
    assert r.headers["content-type"] == GEOJSON and r.headers["vary"] == "Accept"
    features = FeatureCollection.model_validate(r.json()).features
    kinds = [f.properties["kind"] for f in features]
    assert kinds.count("depot") == 1 and kinds.count("iotd") == 3 and "route" in kinds
    depot = next(f for f in features if f.properties["kind"] == "depot")
    assert depot.geometry.coordinates[0] > 11.5 and depot.geometry.coordinates[1] > 48.1
    r = httpx.post(f"{service}/v1/plan", json=body, headers=AUTH, timeout=60)
    assert r.headers["content-type"] == "application/json" and "routes" in r.json()


def test_a_succeeded_jobs_plan_as_geojson(service):
    r = httpx.post(
        f"{service}/v1/plan",
        json=LAYOUT | {"mode": "quality", "origin": ORIGIN},
        headers=AUTH,
        timeout=30,
    )
    assert r.status_code == 202, r.text
    view = wait_for(f"{service}{r.headers['location']}")
    assert view.status_code == 200 and view.headers["content-type"] == GEOJSON, view.text
    plan = httpx.get(f"{service}{r.headers['location']}", headers=AUTH).json()["plan"]
    routes = [
        f
        for f in FeatureCollection.model_validate(view.json()).features
        if f.properties["kind"] == "route"
    ]
    assert [f.properties["uav"] for f in routes] == [r["uav"] for r in plan["routes"]]


@pytest.mark.parametrize(
    ("accept", "geo"),
    [
        (None, False),
        ("*/*", False),
        ("application/json", False),
        (GEOJSON, True),
        (f"{GEOJSON};q=0", False),
        (f"application/json, {GEOJSON}", False),
        (f"application/json;q=0.5, {GEOJSON}", True),
        (f"{GEOJSON}, */*;q=0.1", True),
        (f"{GEOJSON};q=0.2, */*", False),
        (f"{GEOJSON};q=bad", False),
    ],
)
def test_content_negotiation(accept, geo):
    assert wants_geojson(accept) is geo


def test_the_openapi_document_names_the_media_types(service):
    spec = httpx.get(f"{service}/openapi.json").json()
    for path, method in (("/v1/plan", "post"), ("/v1/jobs/{job_id}", "get")):
        content = spec["paths"][path][method]["responses"]["200"]["content"]
        assert list(content) == ["application/json", GEOJSON]
    op = spec["paths"]["/v1/missions"]["post"]
    assert op["operationId"] == "createMission" and op["security"] == [{"HTTPBearer": []}]
    assert list(op["responses"]["200"]["content"]) == ["text/plain", "application/json"]
    assert op["requestBody"]["content"]["application/json"]["schema"]["$ref"].endswith(
        "/MissionRequest"
    )
    assert "MissionRequest" in spec["components"]["schemas"]
    assert spec["paths"]["/missions"]["post"]["deprecated"] is True


def test_a_plan_with_a_zone_as_geojson_mission_and_fence(service, tmp_path):
    body = ZONE_LATLON | {"mode": "fast", "method": "nn2opt"}
    r = httpx.post(f"{service}/v1/plan", json=body, timeout=60, headers=AUTH | {"Accept": GEOJSON})
    assert r.status_code == 200 and r.headers["content-type"] == GEOJSON, r.text
    doc = r.json()
    zones = [f for f in doc["features"] if f["properties"]["kind"] == "no_fly_zone"]
    assert {f["properties"]["id"]: f["geometry"]["type"] for f in zones} == {
        "z1": "Polygon",
        "high": "Polygon",
    }
    assert len(doc["bbox"]) == 4 and doc["bbox"][0] < doc["bbox"][2]
    plan = httpx.post(f"{service}/v1/plan", json=body, headers=AUTH, timeout=60).json()
    uav = plan["routes"][0]["uav"]
    r = mission(service, {"plan": plan, "uav": uav, "format": "fence"})
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/plain")
    assert r.headers["content-disposition"] == f"attachment; filename=uav{uav}.fence.waypoints"
    path = tmp_path / "fence.waypoints"
    path.write_text(r.text)
    loader = MAVWPLoader()
    assert loader.load(str(path)) == 4  # z1's four corners; "high" does not apply
    assert {loader.wp(i).command for i in range(4)} == {
        mavutil.mavlink.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_EXCLUSION
    }
    fence = mission(service, {"plan": plan, "uav": uav, "format": "qgc"}).json()["geoFence"]
    assert [len(p["polygon"]) for p in fence["polygons"]] == [4]
    vias = sum(s["type"] == "via" for s in plan["routes"][0]["steps"])
    path.write_text(mission(service, {"plan": plan, "uav": uav}).text)
    assert MAVWPLoader().load(str(path)) == 3 + len(plan["routes"][0]["hover_point_ids"]) + vias
    r = mission(service, {"plan": plan, "uav": 9, "format": "fence"})
    assert r.status_code == 422 and r.json()["code"] == "unknown_route"
