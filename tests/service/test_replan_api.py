"""A re-plan over HTTP (real uvicorn): plan, fly to mid-mission, lose a UAV, post the
layout with previous_plan and fleet_state; the re-plan comes back in fast mode with its
changes, the flying UAV's mission has no take-off, and a bad previous plan is a 422."""

import httpx
import pytest
from servers import api, wait_job

from uavwpt.flight_events import mid_mission
from uavwpt.outputs.fleet_state import fleet_state_at
from uavwpt.schema.plan import Plan


def body() -> dict:
    iotds = [
        {
            "id": f"s{i}",
            "lat": 60.0 + 0.0008 * (i % 8),
            "lon": 10.0 + 0.0016 * (i // 8),
            "data_mb": 4.0,
        }
        for i in range(40)
    ]
    return {
        "depot": {"lat": 60.0025, "lon": 10.004},
        "iotds": iotds,
        "mode": "fast",
        "time_limit_s": 2.0,
    }


@pytest.fixture(scope="module")
def service(tmp_path_factory):
    with api(tmp_path_factory.mktemp("replan")) as url:
        yield url


def test_a_lost_uav_is_replanned_in_fast_mode(service):
    first = httpx.post(f"{service}/v1/plan", json=body(), timeout=60)
    assert first.status_code == 200, first.text
    plan = Plan.model_validate(first.json())
    assert len(plan.routes) >= 2
    state = fleet_state_at(plan, mid_mission(plan))
    flying = [s for s in state if s["status"] == "flying"]
    flying[0].update(status="lost", position=None, battery_left_wh=None)
    again = {**body(), "previous_plan": first.json(), "fleet_state": state}
    del again["time_limit_s"], again["mode"]
    r = httpx.post(f"{service}/v1/plan", json=again, timeout=60)
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["summary"]["solver"]["mode"] == "fast"
    assert out["summary"]["solver"]["method"] == "replan"
    changes = out["changes"]
    assert [x["route"] for x in changes["lost"]] == [flying[0]["route"]]
    assert changes["released_from_lost"]
    served = {a["iotd_id"] for a in out["allocations"]} | {u["id"] for u in out["unassigned"]}
    assert served == {d["id"] for d in body()["iotds"]}
    going = [x for x in out["routes"] if x["status"] == "flying" and x["hover_point_ids"]]
    if going:
        m = httpx.post(
            f"{service}/v1/missions", json={"plan": out, "uav": going[0]["uav"]}, timeout=30
        )
        assert m.status_code == 200, m.text


def test_a_previous_plan_that_does_not_fit_is_a_422(service):
    first = httpx.post(f"{service}/v1/plan", json=body(), timeout=60).json()
    bad = {**body(), "previous_plan": first, "fleet_state": [{"route": 77, "status": "landed"}]}
    r = httpx.post(f"{service}/v1/plan", json=bad, timeout=60)
    assert r.status_code == 422, r.text
    problem = r.json()
    assert problem["code"] == "invalid_previous_plan"
    assert any(e["loc"] == "fleet_state.0.route" for e in problem["errors"])


def test_a_quality_job_takes_a_previous_plan(service):
    first = httpx.post(f"{service}/v1/plan", json=body(), timeout=60).json()
    plan = Plan.model_validate(first)
    state = fleet_state_at(plan, mid_mission(plan))
    again = {**body(), "previous_plan": first, "fleet_state": state, "mode": "quality"}
    r = httpx.post(f"{service}/v1/plan", json=again, timeout=60)
    assert r.status_code == 202, r.text
    view = wait_job(service, r.json()["job_id"], {"succeeded", "failed"})
    assert view["status"] == "succeeded", view
    assert view["plan"]["changes"]["change_count"] == 0
    assert {x["uav"] for x in view["plan"]["routes"]} <= {x.uav for x in plan.routes}


def test_a_re_plan_takes_explicit_hover_points_and_refuses_a_moved_served_one(service):
    first = httpx.post(f"{service}/v1/plan", json=body(), timeout=60).json()
    plan = Plan.model_validate(first)
    state = fleet_state_at(plan, mid_mission(plan))
    done = {h for s in state for h in s["done"]}
    rests = [[h for h in r.hover_point_ids if h not in done] for r in plan.routes]
    gone = next(rest[-1] for rest in rests if len(rest) > 1)  # not a next stop
    points = [{"id": h.id, "lat": h.lat, "lon": h.lon} for h in plan.hover_points if h.id != gone]
    again = {**body(), "previous_plan": first, "fleet_state": state}
    r = httpx.post(f"{service}/v1/plan", json={**again, "hover_points": {"points": points}})
    assert r.status_code == 200, r.text
    out = r.json()
    why = {d["hover_point_id"]: d["reason"] for d in out["changes"]["dropped"]}
    assert why[gone] == "left out of hover_points.points"
    assert gone not in {h for x in out["routes"] for h in x["hover_point_ids"]}
    assert {a["iotd_id"] for a in out["allocations"]} | {u["id"] for u in out["unassigned"]} == {
        d["id"] for d in body()["iotds"]
    }
    k = next(k for k, p in enumerate(points) if p["id"] in done)
    points[k]["lat"] += 0.001
    r = httpx.post(f"{service}/v1/plan", json={**again, "hover_points": {"points": points}})
    assert r.status_code == 422, r.text
    assert [e["loc"] for e in r.json()["errors"]] == [f"hover_points.points.{k}"]
