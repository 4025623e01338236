"""POST /v1/plan with sorties: bad crew input is a 422 naming the field; a good one plans
with a schedule."""

import pytest
from fastapi.testclient import TestClient

from uavwpt.service.app import create_app
from uavwpt.service.settings import Settings
from uavwpt.solvers.generate import generate_layout


@pytest.fixture(scope="module")
def client():
    app = create_app(Settings(redis_url=None, api_keys=None, api_keys_file=None))
    with TestClient(app) as c:
        yield c


def body(**uav) -> dict:
    out = generate_layout(60, 12, seed=2).model_dump(mode="json", include={"depot", "iotds"})
    return out | {"hover_points": {"count": 12}, "mode": "fast", "uav": {"storage_mb": 5.0} | uav}


@pytest.mark.parametrize(
    ("uav", "top", "loc"),
    [
        ({"airframes": 0}, {}, "uav.airframes"),
        ({"turnaround_s": -1}, {}, "uav.turnaround_s"),
        ({"recharge_s": -60}, {}, "uav.recharge_s"),
        ({"packs": 0}, {}, "uav.packs"),
        ({}, {"makespan_limit_s": 0}, "makespan_limit_s"),
        ({}, {"makespan_tolerance_pct": -1}, "makespan_tolerance_pct"),
        ({}, {"makespan_tolerance_pct": 60}, "makespan_tolerance_pct"),
        ({}, {"makespan_tolerance_pct": "3"}, "makespan_tolerance_pct"),
        ({}, {"objective": "time"}, "objective"),
    ],
)
def test_bad_crew_input_is_a_422_naming_the_field(client, uav, top, loc):
    r = client.post("/v1/plan", json=body(**uav) | top)
    assert r.status_code == 422 and r.json()["code"] == "invalid_layout"
    assert loc in {e["loc"] for e in r.json()["errors"]}


def test_a_fast_plan_with_two_airframes_has_its_schedule(client):
    r = client.post("/v1/plan", json=body(airframes=2) | {"objective": "makespan"})
    assert r.status_code == 200, r.text
    plan = r.json()
    assert {a["airframe"] for a in plan["schedule"]} == {"default-1", "default-2"}
    assert plan["summary"]["makespan_s"] == max(a["end_s"] for a in plan["schedule"])
    assert all(r["airframe"] in ("default-1", "default-2") for r in plan["routes"])
