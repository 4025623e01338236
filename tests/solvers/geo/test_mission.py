"""A route as a MAVLink mission: the WPL file as pymavlink's own loader reads it, and the
QGroundControl .plan's structure."""

import json

import pytest
from geoplans import geographic_plan, metre_plan
from pymavlink import mavutil
from pymavlink.mavwp import MAVWPLoader

from uavwpt.solvers.geo.lonlat import NotGeographic
from uavwpt.solvers.geo.mission import UnknownRoute, mission_qgc, mission_wpl
from uavwpt.solvers.layout import InvalidLayout

mav = mavutil.mavlink


@pytest.fixture(scope="module")
def plan():
    return geographic_plan()


def load_wpl(text, tmp_path):
    path = tmp_path / "mission.waypoints"
    path.write_text(text)
    loader = MAVWPLoader()
    count = loader.load(str(path))
    return count, [loader.wp(i) for i in range(count)]


@pytest.mark.parametrize("index", [0, 1])
def test_the_wpl_file_flies_the_route(plan, index, tmp_path):
    route = plan.routes[index]
    count, items = load_wpl(mission_wpl(plan, route.uav), tmp_path)
    hovers = [s for s in route.steps if s.type == "hover"]
    assert count == 1 + 1 + len(route.hover_point_ids) + 1  # home, take-off, hovers, RTL
    assert [w.command for w in items] == [
        mav.MAV_CMD_NAV_WAYPOINT, mav.MAV_CMD_NAV_TAKEOFF,
        *[mav.MAV_CMD_NAV_WAYPOINT] * len(hovers), mav.MAV_CMD_NAV_RETURN_TO_LAUNCH]
    assert [w.seq for w in items] == list(range(count))
    assert [w.current for w in items] == [1] + [0] * (count - 1)
    assert all(w.autocontinue == 1 for w in items)

    home, takeoff, waypoints = items[0], items[1], items[2:-1]
    start = route.steps[0]
    assert (home.x, home.y, home.z) == pytest.approx((start.lat, start.lon, 0.0), abs=1e-6)
    assert home.frame == mav.MAV_FRAME_GLOBAL
    assert takeoff.frame == mav.MAV_FRAME_GLOBAL_RELATIVE_ALT
    assert takeoff.z == pytest.approx(hovers[0].altitude_m) and takeoff.z > 0
    by_id = {h.id: h for h in plan.hover_points}
    for w, step, hp_id in zip(waypoints, hovers, route.hover_point_ids, strict=True):
        hp = by_id[hp_id]
        assert step.hover_point_id == hp_id
        assert w.param1 == pytest.approx(hp.charge_s + hp.collect_s, abs=1e-5)  # hold, s
        assert w.param1 == pytest.approx(step.departure_s - step.arrival_s, abs=1e-5)
        assert (w.x, w.y) == pytest.approx((hp.lat, hp.lon), abs=1e-6)
        assert w.z == pytest.approx(step.altitude_m)
        assert w.frame == mav.MAV_FRAME_GLOBAL_RELATIVE_ALT


def test_the_wpl_text_is_tab_separated_qgc_wpl_110(plan):
    lines = mission_wpl(plan, plan.routes[0].uav).splitlines()
    assert lines[0] == "QGC WPL 110"
    assert all(len(line.split("\t")) == 12 for line in lines[1:])


def test_the_qgc_plan_has_qgroundcontrols_structure(plan):
    route = plan.routes[1]
    doc = json.loads(json.dumps(mission_qgc(plan, route.uav), allow_nan=False))
    assert (doc["fileType"], doc["version"], doc["groundStation"]) == ("Plan", 1,
                                                                       "QGroundControl")
    assert doc["geoFence"] == {"version": 2, "polygons": [], "circles": []}
    assert doc["rallyPoints"] == {"version": 2, "points": []}
    mission = doc["mission"]
    assert mission["version"] == 2
    assert {"firmwareType", "vehicleType", "cruiseSpeed", "hoverSpeed"} <= set(mission)
    assert mission["hoverSpeed"] == pytest.approx(route.length_m / route.flight_s)
    start = route.steps[0]
    assert mission["plannedHomePosition"] == pytest.approx([start.lat, start.lon, 0.0])

    items = mission["items"]
    assert [i["command"] for i in items] == [
        mav.MAV_CMD_NAV_TAKEOFF, *[mav.MAV_CMD_NAV_WAYPOINT] * len(route.hover_point_ids),
        mav.MAV_CMD_NAV_RETURN_TO_LAUNCH]
    assert [i["doJumpId"] for i in items] == list(range(1, len(items) + 1))
    for item in items:
        assert item["type"] == "SimpleItem" and item["autoContinue"] is True
        assert len(item["params"]) == 7
    hovers = [s for s in route.steps if s.type == "hover"]
    for item, step in zip(items[1:-1], hovers, strict=True):
        assert item["frame"] == mav.MAV_FRAME_GLOBAL_RELATIVE_ALT
        assert item["AltitudeMode"] == 1 and item["AMSLAltAboveTerrain"] is None
        assert item["Altitude"] == item["params"][6] == step.altitude_m
        assert item["params"][0] == pytest.approx(step.departure_s - step.arrival_s)
        assert item["params"][4:6] == pytest.approx([step.lat, step.lon])
    assert items[0]["Altitude"] == hovers[0].altitude_m
    assert items[-1]["frame"] == mav.MAV_FRAME_MISSION and "Altitude" not in items[-1]


def test_an_unknown_uav_is_a_clear_error(plan):
    with pytest.raises(UnknownRoute) as err:
        mission_wpl(plan, 7)
    assert err.value.code == "unknown_route" and err.value.errors[0].loc == "uav"
    assert "uav 7" in str(err.value) and "0, 1" in str(err.value)
    with pytest.raises(UnknownRoute):
        mission_qgc(plan, -1)


def test_a_plan_without_lat_lon_is_a_clear_error():
    for render in (mission_wpl, mission_qgc):
        with pytest.raises(NotGeographic) as err:
            render(metre_plan(), 0)
        assert "origin" in str(err.value) and err.value.errors[0].loc == "routes.0.steps.0"


def test_a_route_that_cannot_be_flown_is_named(plan):
    broken = plan.model_copy(deep=True)
    broken.routes[0].steps = broken.routes[0].steps[:1]  # the start alone
    with pytest.raises(InvalidLayout, match=r"routes\.0\.steps: a mission needs"):
        mission_wpl(broken, broken.routes[0].uav)
    broken = plan.model_copy(deep=True)
    broken.routes[0].steps[1].lat = 91.0
    with pytest.raises(InvalidLayout, match=r"routes\.0\.steps\.1\.lat"):
        mission_qgc(broken, broken.routes[0].uav)
