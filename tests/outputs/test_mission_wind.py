"""A route's mission commands its legs' airspeeds: a MAV_CMD_DO_CHANGE_SPEED before each leg
whose airspeed (rounded to 0.01 m/s) differs from the last commanded, the first right after
take-off; the WPL file as pymavlink loads it, the .plan's items, a route in flight, and a
plan without airspeeds as before."""

import json
import math

import pytest
from pymavlink import mavutil
from pymavlink.mavwp import MAVWPLoader
from windplans import airspeed_plan, still_plan

from uavwpt.outputs.mission import mission_of, mission_qgc, mission_wpl

mav = mavutil.mavlink
WP, SPEED = mav.MAV_CMD_NAV_WAYPOINT, mav.MAV_CMD_DO_CHANGE_SPEED
TAKEOFF, RTL = mav.MAV_CMD_NAV_TAKEOFF, mav.MAV_CMD_NAV_RETURN_TO_LAUNCH


def load_wpl(text, tmp_path):
    path = tmp_path / "mission.waypoints"
    path.write_text(text)
    loader = MAVWPLoader()
    return [loader.wp(i) for i in range(loader.load(str(path)))]


def speeds_of(items):
    return [w.param2 for w in items if w.command == SPEED]


def test_the_wpl_file_changes_speed_before_each_new_airspeed(tmp_path):
    plan = airspeed_plan()  # legs 12.0, 12.004, 15.456, 15.4649, none, 9.5
    (route,) = plan.routes
    items = load_wpl(mission_wpl(plan, route.uav), tmp_path)
    # home, take-off, then per leg: its speed where new, the waypoint it flies to
    assert [w.command for w in items] == [
        WP,
        TAKEOFF,
        SPEED,  # 12.0, right after take-off
        WP,
        WP,  # 12.004: 12.00 again, no change
        SPEED,  # 15.456 -> 15.46
        WP,
        WP,  # 15.4649 -> 15.46 again
        WP,  # no airspeed: 15.46 kept
        SPEED,  # 9.5, the leg home
        RTL,
    ]
    assert speeds_of(items) == [12.0, 15.46, 9.5]
    assert [w.seq for w in items] == list(range(len(items)))
    for w in items:
        if w.command == SPEED:
            assert (w.param1, w.param3, w.param4) == (0.0, -1.0, 0.0)  # airspeed, throttle
            assert w.frame == mav.MAV_FRAME_MISSION and (w.x, w.y, w.z) == (0, 0, 0)
            assert w.current == 0 and w.autocontinue == 1
    hovers = [s for s in route.steps if s.type == "hover"]
    waypoints = [w for w in items[2:] if w.command == WP]
    assert [(w.x, w.y) for w in waypoints] == [
        pytest.approx((s.lat, s.lon), abs=1e-6) for s in hovers
    ]
    assert [w.param1 for w in waypoints] == [
        pytest.approx(s.departure_s - s.arrival_s, abs=1e-5) for s in hovers
    ]


def test_the_qgc_plan_carries_the_same_speed_changes(tmp_path):
    plan = airspeed_plan()
    uav = plan.routes[0].uav
    doc = json.loads(json.dumps(mission_qgc(plan, uav), allow_nan=False))
    items = doc["mission"]["items"]
    wpl = load_wpl(mission_wpl(plan, uav), tmp_path)[1:]  # less home
    assert [i["command"] for i in items] == [w.command for w in wpl]
    assert [i["doJumpId"] for i in items] == list(range(1, len(items) + 1))
    changes = [i for i in items if i["command"] == SPEED]
    assert [i["params"] for i in changes] == [
        [0.0, v, -1.0, 0.0, 0.0, 0.0, 0.0] for v in (12.0, 15.46, 9.5)
    ]
    for i in changes:
        assert i["type"] == "SimpleItem" and i["frame"] == mav.MAV_FRAME_MISSION
        assert "Altitude" not in i and i["autoContinue"] is True
    assert items[-1]["params"] == [0.0] * 7  # return to launch as before


@pytest.mark.parametrize("unknown", [None, math.nan])
def test_one_airspeed_throughout_is_commanded_once(unknown, tmp_path):
    plan = airspeed_plan([14.2, 14.2, unknown, 14.2, 14.204, 14.2])
    items = load_wpl(mission_wpl(plan, plan.routes[0].uav), tmp_path)
    assert [w.command for w in items[:4]] == [WP, TAKEOFF, SPEED, WP]
    assert speeds_of(items) == [14.2]


def test_a_route_in_flight_commands_its_airspeed_first():
    plan = airspeed_plan()
    route = plan.routes[0].model_copy(update={"status": "flying"})
    flying = plan.model_copy(update={"routes": [route]})
    m = mission_of(flying, route.uav)
    assert [it.command for it in m.items][:3] == [SPEED, WP, WP]  # no take-off
    assert [it.param2 for it in m.items if it.command == SPEED] == [12.0, 15.46, 9.5]
    assert m.items[-2].command == SPEED and m.items[-1].command == RTL


def test_without_airspeeds_the_mission_is_as_before_and_with_them_only_gains_speeds():
    still = still_plan()
    uav = still.routes[0].uav
    assert mission_wpl(airspeed_plan([None] * 6), uav) == mission_wpl(still, uav)
    assert mission_qgc(airspeed_plan([None] * 6, wind=None), uav) == mission_qgc(still, uav)
    assert "\t178\t" not in mission_wpl(still, uav)  # MAV_CMD_DO_CHANGE_SPEED
    # the wind plan's lines, the speed changes left out and renumbered, are the still ones
    lines = mission_wpl(airspeed_plan(), uav).splitlines()
    kept = [ln.split("\t")[1:] for ln in lines[1:] if ln.split("\t")[3] != str(SPEED)]
    want = [ln.split("\t")[1:] for ln in mission_wpl(still, uav).splitlines()[1:]]
    assert kept == want and len(lines) == len(want) + 1 + 3
    items = mission_qgc(airspeed_plan(), uav)["mission"]["items"]
    others = [i | {"doJumpId": 0} for i in items if i["command"] != SPEED]
    assert others == [i | {"doJumpId": 0} for i in mission_qgc(still, uav)["mission"]["items"]]
