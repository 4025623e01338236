"""A route as a MAVLink mission: the WPL file as pymavlink's own loader reads it, and the
QGroundControl .plan's structure; bends round no-fly zones as waypoints, the zones as a
geofence (the .plan's, and a WPL file of fence items)."""

import json

import pytest
from geoplans import geographic_plan, metre_plan
from pymavlink import mavutil
from pymavlink.mavwp import MAVWPLoader
from zoneplans import zone_plan

from uavwpt.cli import main
from uavwpt.outputs.lonlat import NotGeographic
from uavwpt.outputs.mission import (
    UnknownRoute,
    fence_items,
    fence_wpl,
    mission_qgc,
    mission_wpl,
)
from uavwpt.outputs.unfit import UnfitPlan
from uavwpt.schema.plan import Frame
from uavwpt.solvers.geo.frame import LocalFrame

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
        mav.MAV_CMD_NAV_WAYPOINT,
        mav.MAV_CMD_NAV_TAKEOFF,
        *[mav.MAV_CMD_NAV_WAYPOINT] * len(hovers),
        mav.MAV_CMD_NAV_RETURN_TO_LAUNCH,
    ]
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
    assert (doc["fileType"], doc["version"], doc["groundStation"]) == ("Plan", 1, "QGroundControl")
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
        mav.MAV_CMD_NAV_TAKEOFF,
        *[mav.MAV_CMD_NAV_WAYPOINT] * len(route.hover_point_ids),
        mav.MAV_CMD_NAV_RETURN_TO_LAUNCH,
    ]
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
    with pytest.raises(UnfitPlan, match=r"routes\.0\.steps: a mission needs"):
        mission_wpl(broken, broken.routes[0].uav)
    broken = plan.model_copy(deep=True)
    broken.routes[0].steps[1].lat = 91.0
    with pytest.raises(UnfitPlan, match=r"routes\.0\.steps\.1\.lat"):
        mission_qgc(broken, broken.routes[0].uav)


@pytest.mark.parametrize("name", ["zone_latlon", "zone_metres"])
def test_bends_round_a_zone_are_waypoints_without_a_hold(name, tmp_path):
    plan = zone_plan(name)
    (route,) = plan.routes
    flown = [s for s in route.steps if s.type in ("hover", "via")]
    assert {s.type for s in flown} == {"hover", "via"}
    count, items = load_wpl(mission_wpl(plan, route.uav), tmp_path)
    assert count == 1 + 1 + len(flown) + 1  # home, take-off, hovers and vias, RTL
    assert [w.command for w in items] == [
        mav.MAV_CMD_NAV_WAYPOINT,
        mav.MAV_CMD_NAV_TAKEOFF,
        *[mav.MAV_CMD_NAV_WAYPOINT] * len(flown),
        mav.MAV_CMD_NAV_RETURN_TO_LAUNCH,
    ]
    for w, step in zip(items[2:-1], flown, strict=True):
        assert (w.x, w.y) == pytest.approx((step.lat, step.lon), abs=1e-6)
        assert w.z == pytest.approx(step.altitude_m) and w.z > 0
        assert w.frame == mav.MAV_FRAME_GLOBAL_RELATIVE_ALT
        hold = step.departure_s - step.arrival_s
        assert w.param1 == pytest.approx(hold if step.type == "hover" else 0.0, abs=1e-5)
    assert all(w.param1 == 0.0 for w, s in zip(items[2:-1], flown, strict=True) if s.type == "via")
    doc = mission_qgc(plan, route.uav)
    qgc = doc["mission"]["items"][1:-1]
    assert [i["params"][4:6] for i in qgc] == [pytest.approx([s.lat, s.lon]) for s in flown]
    assert [i["params"][0] for i in qgc] == [pytest.approx(w.param1, abs=1e-5) for w in items[2:-1]]


def exterior_latlon(plan, zone):
    """The zone's exterior ring as (lat, lon), not closed, from its given lat/lon polygon
    or (the metre layout's) its frame metres."""
    origin = plan.summary.frame.origin
    if zone.polygon.type == "MultiPolygon":  # zone_metres: [x, y]
        xy = zone.xy[0][0]
        lat, lon = LocalFrame(origin.lat, origin.lon).to_latlon(
            [p[0] for p in xy], [p[1] for p in xy]
        )
        return list(zip(lat, lon, strict=True))[:-1]
    return [(lat, lon) for lon, lat in zone.polygon.coordinates[0]][:-1]


@pytest.mark.parametrize("name", ["zone_latlon", "zone_metres"])
def test_the_qgc_plan_fences_off_the_zones_that_apply(name):
    plan = zone_plan(name)
    doc = json.loads(json.dumps(mission_qgc(plan, plan.routes[0].uav), allow_nan=False))
    fence = doc["geoFence"]
    assert fence["version"] == 2 and fence["circles"] == []
    applying = [z for z in plan.airspace.zones if z.applies]
    assert len(applying) == 1  # zone_latlon's "high" is above the fleet: not fenced
    # one polygon per exterior ring of a zone that applies; a hole cannot be fenced
    assert [p["polygon"] for p in fence["polygons"]] == [
        [pytest.approx([lat, lon], abs=1e-12) for lat, lon in exterior_latlon(plan, z)]
        for z in applying
    ]
    for p in fence["polygons"]:
        assert p["inclusion"] is False and p["version"] == 1
        assert len(p["polygon"]) == 4 and p["polygon"][0] != p["polygon"][-1]  # not closed
        assert all(abs(lat - 48.1) < 0.01 for lat, _ in p["polygon"])  # [lat, lon]


@pytest.mark.parametrize("name", ["zone_latlon", "zone_metres"])
def test_the_fence_file_loads_in_pymavlink_as_exclusion_vertices(name, tmp_path):
    plan = zone_plan(name)
    count, items = load_wpl(fence_wpl(plan), tmp_path)
    (zone,) = [z for z in plan.airspace.zones if z.applies]
    ring = exterior_latlon(plan, zone)
    assert count == len(ring) == len(fence_items(plan))
    assert [w.seq for w in items] == list(range(count))
    for w, (lat, lon) in zip(items, ring, strict=True):
        assert w.command == mav.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_EXCLUSION
        assert w.param1 == len(ring)  # the polygon's vertex count
        assert (w.x, w.y) == pytest.approx((lat, lon), abs=1e-8)
        assert w.frame == mav.MAV_FRAME_GLOBAL and w.current == 0


def test_without_zones_the_fence_is_empty(plan):
    assert fence_wpl(plan) == "QGC WPL 110\n"
    assert mission_qgc(plan, 0)["geoFence"]["polygons"] == []


def test_a_fence_needs_lat_lon():
    plan = zone_plan("zone_metres").model_copy(deep=True)
    plan.summary.frame = Frame(kind="local")  # as a metre request without origin
    with pytest.raises(NotGeographic) as err:
        fence_wpl(plan)
    assert err.value.errors[0].loc == "airspace.zones.0"


def test_the_cli_writes_the_fence_beside_the_mission(tmp_path, capsys):
    plan_file, fence, out = tmp_path / "plan.json", tmp_path / "fence.txt", tmp_path / "m.txt"
    plan_file.write_text(zone_plan("zone_latlon").model_dump_json())
    assert (
        main(
            [
                "mission",
                str(plan_file),
                "--uav",
                "0",
                "--format",
                "wpl",
                "-o",
                str(out),
                "--fence",
                str(fence),
            ]
        )
        == 0
    )
    assert "4 fence vertices" in capsys.readouterr().err
    assert MAVWPLoader().load(str(fence)) == 4
    assert out.read_text() == mission_wpl(zone_plan("zone_latlon"), 0)
    plan_file.write_text(geographic_plan().model_dump_json())
    assert (
        main(["mission", str(plan_file), "--uav", "0", "-o", str(out), "--fence", str(fence)]) == 0
    )
    assert "no no-fly zones" in capsys.readouterr().err
    assert fence.read_text() == "QGC WPL 110\n"
