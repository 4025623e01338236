"""GET /v1/view and POST /v1/geojson on a real uvicorn with API keys: the page and its files
are public and carry their security headers, the data is not; the GeoJSON of a plan the
client holds is the one the plan's job would give."""

from __future__ import annotations

import httpx
import pytest
from servers import api
from viewplans import fleet_plan, paper_plan

from uavwpt.outputs.geojson import plan_feature_collection
from uavwpt.schema.plan import Plan
from uavwpt.view import assets

KEY = "view-key-0123456789"
AUTH = {"Authorization": f"Bearer {KEY}"}
TILES = "https://{s}.tiles.example.org/{z}/{x}/{y}.png"


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    with api(
        tmp_path_factory.mktemp("view"),
        api_keys=f"ops={KEY}",
        tile_url=TILES,
        tile_attribution="© Example <contributors>",
    ) as url:
        yield url


def test_the_page_is_public_with_its_policy(server):
    r = httpx.get(f"{server}/v1/view", params={"job": "abc"})
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
    csp = r.headers["content-security-policy"]
    assert "script-src 'self'" in csp and "img-src 'self' https://*.tiles.example.org" in csp
    assert r.headers["x-content-type-options"] == "nosniff"
    assert r.headers["x-frame-options"] == "DENY"
    assert '"keys":true' in r.text and "\\u003ccontributors\\u003e" in r.text
    assert httpx.get(f"{server}/v1/view", params={"jbo": "1"}).json()["code"] == "invalid_layout"


@pytest.mark.parametrize("name", [*assets.SCRIPTS, *assets.STYLES])
def test_every_file_of_the_page_is_served_as_what_it_is(server, name):
    r = httpx.get(f"{server}/v1/view/static/{name}", params={"v": assets.version()})
    assert r.status_code == 200 and r.content == (assets.STATIC / name).read_bytes()
    kind = "javascript" if name.endswith(".js") else "text/css"
    assert kind in r.headers["content-type"]
    assert r.headers["x-content-type-options"] == "nosniff"


def test_no_other_file_is(server):
    for path in ("nothing.js", "../page.py", "..%2fpage.py", "../../service/settings.py"):
        r = httpx.get(f"{server}/v1/view/static/{path}")
        assert r.status_code == 404, path
        assert r.headers["content-type"] == "application/problem+json"


def test_geojson_of_a_plan_needs_the_key_and_gives_the_jobs_geojson(server):
    body = {"plan": fleet_plan()}
    assert httpx.post(f"{server}/v1/geojson", json=body).status_code == 401
    r = httpx.post(f"{server}/v1/geojson", json=body, headers=AUTH)
    assert r.status_code == 200 and r.headers["content-type"] == "application/geo+json"
    want = plan_feature_collection(Plan.model_validate(fleet_plan())).model_dump(mode="json")
    assert r.json() == want


def test_geojson_of_a_plan_without_lat_lon_names_the_point(server):
    r = httpx.post(f"{server}/v1/geojson", json={"plan": paper_plan()}, headers=AUTH)
    assert r.status_code == 422 and r.json()["code"] == "not_geographic"
    assert r.json()["errors"][0]["loc"].startswith("plan.depots.0")
    bad = httpx.post(f"{server}/v1/geojson", json={"plan": {"routes": 1}}, headers=AUTH)
    assert bad.status_code == 422 and bad.json()["code"] == "invalid_layout"
