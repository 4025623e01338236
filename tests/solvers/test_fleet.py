"""Real fleets: several depots, UAV types unlike in every parameter, each route planned,
evaluated and recounted with its own type."""

import json

import numpy as np
import pytest

from uavwpt.recount import recount
from uavwpt.schema.errors import InvalidInput
from uavwpt.schema.params import Params, UavParams
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.allocation import allocate
from uavwpt.solvers.channel import expected_gain, mb_to_bits
from uavwpt.solvers.generate import generate_layout
from uavwpt.solvers.pipeline import plan_layout

HEXA = {
    "battery_wh": 60.0,
    "storage_mb": 80.0,
    "speed_mps": 12.0,
    "altitude_m": 30.0,
    "flight_power_w": 140.0,
    "hover_power_w": 90.0,
    "transmit_power_w": 15.0,
}


def fleet_body(quads: int = 1, hexas: int = 3, n: int = 150, k: int = 30) -> dict:
    body = json.loads(generate_layout(n, k, seed=3).model_dump_json())
    for key in ("uav", "max_uavs", "depot"):
        body.pop(key, None)
    body["depots"] = [
        {"id": "north", "x": 500.0, "y": 950.0},
        {"id": "south", "x": 100.0, "y": 50.0},
    ]
    body["fleet"] = [
        {"id": "quad", "depot": "north", "count": quads, "uav": {}},
        {"id": "hexa", "depot": "south", "count": hexas, "uav": HEXA},
    ]
    body["hover_points"] = {"count": k}
    body["time_limit_s"] = 2.0
    return body


@pytest.fixture(scope="module")
def mixed():
    req = parse_layout(fleet_body())
    return req, plan_layout(req)


def test_mixed_fleet_routes_stay_within_their_own_type(mixed):
    req, plan = mixed
    types = {f.id: f for f in req.fleet}
    used = {r.uav_type for r in plan.routes}
    assert used == {"quad", "hexa"}  # one quad cannot carry 150 IoTDs' 50.9 MB alone
    for r in plan.routes:
        kind = types[r.uav_type]
        assert r.depot == kind.depot
        assert r.battery_used <= 1 + 1e-9
        assert r.data_mb <= kind.uav.storage_mb + 1e-9
        assert r.energy_j.total == pytest.approx(r.battery_used * kind.uav.battery_wh * 3600)
        home = next(d for d in plan.depots if d.id == kind.depot)
        assert (r.steps[0].x, r.steps[0].y) == (home.x, home.y) == (r.steps[-1].x, r.steps[-1].y)
        assert all(s.altitude_m == kind.uav.altitude_m for s in r.steps[1:-1])
    for name, f in types.items():
        assert sum(r.uav_type == name for r in plan.routes) <= f.count
    assert plan.summary.feasible and not plan.unassigned


def test_the_recount_agrees_with_a_mixed_plan(mixed):
    req, plan = mixed
    rc = recount(json.loads(req.model_dump_json()), json.loads(plan.model_dump_json()))
    assert rc.feasible, rc.problems[:5]
    assert rc.total_energy_j / 3600 == pytest.approx(plan.summary.total_energy_wh, rel=1e-9)


def test_p1_is_solved_for_the_type_that_serves_each_hover_point(mixed):
    req, plan = mixed
    iotds = {d.id: d for d in req.iotds}
    seen = set()
    for h in plan.hover_points:
        uav = next(f.uav for f in req.fleet if f.id == h.uav_type)
        params = Params(uav=uav, channel=req.channel)
        xy = np.array([[iotds[i].x, iotds[i].y] for i in h.iotd_ids])
        gain = expected_gain(np.hypot(*(xy - [h.x, h.y]).T), params)
        bits = mb_to_bits(np.array([iotds[i].data_mb for i in h.iotd_ids]))
        alone = allocate(gain, bits, np.zeros(len(xy), dtype=np.int64), 1, params)
        assert h.charge_s == pytest.approx(alone.charge_s[0], rel=1e-9)
        assert h.energy_j == pytest.approx(alone.hover_energy_j[0], rel=1e-9)
        other = UavParams(**HEXA) if h.uav_type == "quad" else UavParams()
        p_other = Params(uav=other, channel=req.channel)
        g_other = expected_gain(np.hypot(*(xy - [h.x, h.y]).T), p_other)
        e_other = allocate(
            g_other, bits, np.zeros(len(xy), dtype=np.int64), 1, p_other
        ).hover_energy_j[0]
        assert abs(e_other - h.energy_j) > 1e-6 * h.energy_j  # the types really differ
        seen.add(h.uav_type)
    assert seen == {"quad", "hexa"}


def test_one_type_as_a_fleet_gives_the_plan_of_uav_and_max_uavs():
    body = json.loads(generate_layout(120, 25, seed=5).model_dump_json())
    body.update(max_uavs=4, hover_points={"count": 25}, time_limit_s=2.0)
    plain = plan_layout(parse_layout(body))
    as_fleet = {k: v for k, v in body.items() if k not in ("uav", "max_uavs")}
    as_fleet["fleet"] = [{"id": "quad", "count": 4, "uav": body["uav"]}]
    fleet = plan_layout(parse_layout(as_fleet))
    assert [r.hover_point_ids for r in fleet.routes] == [r.hover_point_ids for r in plain.routes]
    assert fleet.summary.total_energy_wh == plain.summary.total_energy_wh
    assert {r.uav_type for r in fleet.routes} == {"quad"}


def test_counts_too_small_leave_hover_points_out_with_the_reason():
    req = parse_layout(fleet_body(quads=1, hexas=1, n=600, k=60))  # 130 of 200 MB
    plan = plan_layout(req)
    assert plan.unassigned and {u.code for u in plan.unassigned} == {"uav_limit"}
    assert len(plan.routes) <= 2
    assert all(r.battery_used <= 1 + 1e-9 for r in plan.routes)
    rc = recount(json.loads(req.model_dump_json()), json.loads(plan.model_dump_json()))
    assert [p for p in rc.problems if "unassigned" not in p] == []


def test_a_hover_point_only_one_type_reaches_is_served_by_it():
    """7.5 km south: out of the quad's range (6.8 km out and back), in the hexa's."""
    body = fleet_body(quads=3, hexas=3, n=60, k=12)
    body["iotds"].append({"id": "far", "x": 100.0, "y": -7500.0, "data_mb": 1.0})
    body["hover_points"] = {"count": 13}
    plan = plan_layout(parse_layout(body))
    far = next(h for h in plan.hover_points if "far" in h.iotd_ids)
    route = next(r for r in plan.routes if far.id in r.hover_point_ids)
    assert route.uav_type == "hexa" and far.uav_type == "hexa"


def errors_of(body: dict) -> dict[str, str]:
    with pytest.raises(InvalidInput) as exc:
        plan_layout(parse_layout(body))
    return {e.loc: e.msg for e in exc.value.errors}


def test_bad_fleets_are_refused_naming_the_field():
    body = fleet_body()
    body["fleet"][1]["depot"] = "west"
    assert "unknown depot 'west'" in errors_of(body)["fleet.1.depot"]
    body = fleet_body()
    body["fleet"][0]["count"] = 0
    assert "fleet.0.count" in errors_of(body)
    body = fleet_body()
    body["uav"] = {}
    assert "either fleet or uav" in errors_of(body)["uav"]
    body = fleet_body()
    del body["fleet"]
    assert "several depots" in errors_of(body)["fleet"]
    body = fleet_body()
    body["fleet"][1]["uav"] = {**HEXA, "battery_wh": 0.01}
    assert "cannot reach the nearest IoTD" in errors_of(body)["fleet.1.uav.battery_wh"]
    body = fleet_body()
    body["fleet"][1]["id"] = "quad"
    assert "duplicate type ids" in errors_of(body)["fleet"]


def test_methods_for_one_type_refuse_a_fleet():
    body = fleet_body()
    body["method"] = "nn2opt"
    assert "fleets" in errors_of(body)["method"]


def test_a_sensor_only_a_far_depots_type_reaches_is_served():
    """Hover points are chosen for the largest-storage type, but one that type cannot
    reach from its depot is kept when another type reaches it from its own."""
    body = {
        "depots": [{"id": "a", "x": 0.0, "y": 0.0}, {"id": "b", "x": 20_000.0, "y": 0.0}],
        "fleet": [
            {"id": "big", "depot": "a", "count": 2, "uav": {"storage_mb": 100.0}},
            {"id": "small", "depot": "b", "count": 2, "uav": {}},
        ],
        "iotds": [
            {"id": "near_a", "x": 100.0, "y": 50.0, "data_mb": 0.5},
            {"id": "near_b", "x": 19_900.0, "y": 50.0, "data_mb": 0.5},
        ],
        "hover_points": {"count": 2},
    }
    plan = plan_layout(parse_layout(body))
    assert not plan.unassigned, plan.unassigned
    by_type = {r.uav_type: r for r in plan.routes}
    hp = {h.id: h for h in plan.hover_points}
    assert [i for h in by_type["small"].hover_point_ids for i in hp[h].iotd_ids] == ["near_b"]


def test_many_types_are_planned():
    """More UAV types than numpy's choose takes (64)."""
    body = fleet_body(quads=1, hexas=1, n=60, k=12)
    body["fleet"] = [
        {
            "id": f"t{i}",
            "depot": "north" if i % 2 else "south",
            "count": 1,
            "uav": {"battery_wh": 20.0 + i},
        }
        for i in range(70)
    ]
    plan = plan_layout(parse_layout(body))
    assert plan.summary.feasible
    assert all(r.battery_used <= 1 + 1e-9 for r in plan.routes)
