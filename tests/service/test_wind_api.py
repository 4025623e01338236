"""Wind over HTTP (real uvicorn): a lat/lon fleet planned in a wind field, its steps'
airspeeds, its mission's speed changes and its GeoJSON airspeeds; bad winds and power
models are 422s naming the field."""

import httpx
import pytest
from servers import api
from test_fleet_api import at, body

# MAV_CMD_DO_CHANGE_SPEED
CHANGE_SPEED = 178


def windy() -> dict:
    b = body()
    b["wind"] = {
        "points": [
            {**at(-600, -600), "u_mps": 5.0, "v_mps": 1.0},
            {**at(600, -600), "u_mps": 2.0, "v_mps": -3.0},
            {**at(0, 700), "u_mps": -4.0, "v_mps": 0.0},
        ]
    }
    b["fleet"][1]["uav"]["power_model"] = {"kind": "rotary_wing"}
    return b


@pytest.fixture(scope="module")
def service(tmp_path_factory):
    # the session's warm-up compiled the wind kernels (tests/test_warmup_wind.py)
    with api(tmp_path_factory.mktemp("wind")) as url:
        yield url


def test_a_fleet_in_a_wind_field_is_planned_flown_and_drawn(service):
    r = httpx.post(f"{service}/v1/plan", json=windy(), timeout=60)
    assert r.status_code == 200, r.text
    plan = r.json()
    assert plan["summary"]["feasible"], (plan["unassigned"][:3], plan["summary"]["violations"])
    assert plan["summary"]["wind"]["points"][0]["u_mps"] == 5.0
    for route in plan["routes"]:
        legs = route["steps"][:-1]
        assert all(s["airspeed_mps"] > 0 and s["ground_speed_mps"] > 0 for s in legs)
        assert route["steps"][-1]["airspeed_mps"] is None
    rotary = next(r for r in plan["routes"] if r["uav_type"] == "wing")
    speeds = {round(s["airspeed_mps"], 2) for s in rotary["steps"][:-1]}
    assert len(speeds) > 1  # the rotary-wing type picks each leg's airspeed

    m = httpx.post(
        f"{service}/v1/missions",
        json={"plan": plan, "uav": rotary["uav"], "format": "wpl"},
        timeout=30,
    )
    assert m.status_code == 200, m.text
    commands = [int(line.split("\t")[3]) for line in m.text.splitlines()[1:]]
    assert 1 <= commands.count(CHANGE_SPEED) <= len(rotary["steps"]) - 1

    geo = httpx.post(
        f"{service}/v1/plan", json=windy(), timeout=60, headers={"Accept": "application/geo+json"}
    )
    assert geo.status_code == 200, geo.text
    routes = [f for f in geo.json()["features"] if f["properties"]["kind"] == "route"]
    assert all(f["properties"]["airspeeds_mps"] for f in routes)


@pytest.mark.parametrize(
    ("change", "field"),
    [
        (lambda b: b.update(wind={"speed_mps": -2.0, "from_deg": 0.0}), "wind.speed_mps"),
        (lambda b: b.update(wind={"speed_mps": 3.0, "from_deg": 400.0}), "wind.from_deg"),
        (lambda b: b.update(wind={"u_mps": 1.0, "v_mps": 1.0, "from_deg": 3.0}), "wind"),
        (lambda b: b["wind"]["points"].pop(), "wind.points"),
        (
            lambda b: b["fleet"][1]["uav"].update(
                power_model={"kind": "rotary_wing", "induced_w": -1}
            ),
            "fleet.1.uav.power_model",
        ),
    ],
)
def test_bad_winds_and_power_models_are_422s_naming_the_field(service, change, field):
    bad = windy()
    change(bad)
    r = httpx.post(f"{service}/v1/plan", json=bad, timeout=30)
    assert r.status_code == 422, r.text
    locs = [e["loc"] for e in r.json()["errors"]]
    assert any(loc.startswith(field) for loc in locs), locs
