"""The plan as GeoJSON: valid RFC 7946 by geojson-pydantic, [lon, lat] positions, routes
from their depot back to it, the plan's figures in the properties, no-fly zones as
polygons, a bbox."""

import json

import pytest
from geojson_pydantic import FeatureCollection
from geoplans import ORIGIN, geographic_plan, metre_plan
from zoneplans import zone_plan

from uavwpt.outputs.geojson import plan_feature_collection
from uavwpt.outputs.lonlat import NotGeographic
from uavwpt.solvers.geo.frame import LocalFrame, geodesic_length_m


@pytest.fixture(scope="module")
def plan():
    return geographic_plan()


@pytest.fixture(scope="module")
def features(plan):
    """The output as a client reads it: JSON text, parsed back by geojson-pydantic."""
    text = plan_feature_collection(plan).model_dump_json()
    return FeatureCollection.model_validate(json.loads(text)).features


def of_kind(features, kind):
    return [f for f in features if f.properties["kind"] == kind]


def test_every_point_and_route_is_a_feature(plan, features):
    assert len(of_kind(features, "depot")) == len(plan.depots) == 1
    assert len(of_kind(features, "hover_point")) == len(plan.hover_points)
    assert len(of_kind(features, "iotd")) == len(plan.allocations) + len(plan.unassigned)
    assert len(of_kind(features, "route")) == len(plan.routes) == 2
    assert {f.geometry.type for f in features} == {"Point", "LineString"}
    assert len({f.id for f in features}) == len(features)


def test_positions_are_lon_then_lat(plan, features):
    depot = of_kind(features, "depot")[0]
    assert tuple(depot.geometry.coordinates) == pytest.approx((11.5, 48.1))  # x, y = 0, 0
    by_id = {f.properties["id"]: f for f in of_kind(features, "hover_point")}
    for h in plan.hover_points:
        lon, lat = by_id[h.id].geometry.coordinates
        assert (lon, lat) == pytest.approx((h.lon, h.lat))
        assert abs(lat - 48.1) < 0.01 and abs(lon - 11.5) < 0.02  # not swapped


def test_a_route_leaves_its_depot_visits_its_hover_points_in_order_and_returns(plan, features):
    depot = tuple(of_kind(features, "depot")[0].geometry.coordinates)
    hovers = {
        f.properties["id"]: tuple(f.geometry.coordinates) for f in of_kind(features, "hover_point")
    }
    for route, feature in zip(plan.routes, of_kind(features, "route"), strict=True):
        line = [tuple(p) for p in feature.geometry.coordinates]
        assert line[0] == pytest.approx(depot) and line[-1] == pytest.approx(depot)
        assert line[1:-1] == [pytest.approx(hovers[h]) for h in route.hover_point_ids]
        # the LineString is the route the plan measured (AEQD: within 0.2%)
        lon, lat = zip(*line, strict=True)
        assert geodesic_length_m(lat, lon) == pytest.approx(route.length_m, rel=2e-3)


def test_properties_carry_the_figures(plan, features):
    route, props = plan.routes[0], of_kind(features, "route")[0].properties
    assert props["uav"] == route.uav and props["uav_type"] == route.uav_type
    assert props["depot"] == route.depot == "depot"
    assert props["hover_point_ids"] == route.hover_point_ids
    assert props["length_m"] == route.length_m and props["duration_s"] == route.duration_s
    assert props["battery_used"] == route.battery_used
    assert props["energy_j"] == route.energy_j.model_dump()
    assert set(props["energy_j"]) == {"flight", "hover", "transfer", "total"}
    h, hp = plan.hover_points[0], of_kind(features, "hover_point")[0].properties
    assert (hp["charge_s"], hp["collect_s"], hp["energy_j"]) == (
        h.charge_s,
        h.collect_s,
        h.energy_j,
    )
    assert hp["iotd_ids"] == h.iotd_ids and "uav_type" in hp


def test_iotds_name_their_hover_point_or_why_they_are_unassigned(plan, features):
    iotds = {f.properties["id"]: f for f in of_kind(features, "iotd")}
    for a in plan.allocations:
        assert iotds[a.iotd_id].properties["hover_point_id"] == a.hover_point_id
        assert tuple(iotds[a.iotd_id].geometry.coordinates) == pytest.approx((a.lon, a.lat))
    far = iotds["far"]
    assert far.properties["code"] == "unreachable" and far.properties["reason"]
    assert far.geometry.coordinates[0] > 11.6  # 9 km east of the depot


def test_a_plan_without_lat_lon_is_a_clear_error():
    with pytest.raises(NotGeographic) as err:
        plan_feature_collection(metre_plan())
    assert isinstance(err.value, ValueError) and err.value.code == "not_geographic"
    assert "origin" in str(err.value) and "lat/lon" in str(err.value)
    assert err.value.errors[0].loc == "depots.0"


def test_the_collection_has_a_bbox_holding_every_position(plan):
    doc = json.loads(plan_feature_collection(plan).model_dump_json())
    west, south, east, north = doc["bbox"]
    assert west < east and south < north
    points = [
        f["geometry"]["coordinates"]
        for f in doc["features"]
        if f["geometry"] and f["geometry"]["type"] == "Point"
    ]
    assert west == min(p[0] for p in points) and north == max(p[1] for p in points)


def zone_features(doc):
    return {
        f["properties"]["id"]: f
        for f in doc["features"]
        if f["properties"]["kind"] == "no_fly_zone"
    }


def test_zones_are_polygon_features_and_routes_bend_round_them():
    plan = zone_plan("zone_latlon")
    doc = json.loads(plan_feature_collection(plan).model_dump_json())
    FeatureCollection.model_validate(doc)
    zones = zone_features(doc)
    assert set(zones) == {"z1", "high"}
    for zone in plan.airspace.zones:
        f = zones[zone.id]
        assert f["id"] == f"no_fly_zone/{zone.id}"
        assert f["geometry"] == zone.polygon.model_dump()  # the request's polygon, as given
        assert f["properties"] == {
            "kind": "no_fly_zone",
            "id": zone.id,
            "floor_m": zone.floor_m,
            "ceiling_m": zone.ceiling_m,
            "applies": zone.applies,
        }
    assert zones["z1"]["properties"]["applies"] and not zones["high"]["properties"]["applies"]
    (route,) = plan.routes
    assert "via" in {s.type for s in route.steps}
    (line,) = [f for f in doc["features"] if f["properties"]["kind"] == "route"]
    assert line["geometry"]["type"] == "LineString"
    assert line["geometry"]["coordinates"] == [pytest.approx([s.lon, s.lat]) for s in route.steps]
    # the zones are in the bbox too: "high" is west and south of every other position
    assert doc["bbox"][:2] == [11.495, 48.098]


def test_a_metre_zone_is_converted_with_the_plans_frame_holes_and_all():
    plan = zone_plan("zone_metres")
    doc = json.loads(plan_feature_collection(plan).model_dump_json())
    (zone,) = plan.airspace.zones
    f = zone_features(doc)[7]
    assert f["geometry"]["type"] == "Polygon"
    rings = f["geometry"]["coordinates"]
    assert len(rings) == 2 == len(zone.xy[0])  # the exterior and its hole
    frame = LocalFrame(ORIGIN["lat"], ORIGIN["lon"])
    for ring, xy in zip(rings, zone.xy[0], strict=True):
        lat, lon = frame.to_latlon([p[0] for p in xy], [p[1] for p in xy])
        assert ring == [pytest.approx([a, b], abs=1e-12) for a, b in zip(lon, lat, strict=True)]
    x0, y0 = frame.to_xy([rings[0][0][1]], [rings[0][0][0]])
    assert (float(x0[0]), float(y0[0])) == pytest.approx(tuple(zone.xy[0][0][0]), abs=1e-6)
