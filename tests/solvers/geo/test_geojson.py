"""The plan as GeoJSON: valid RFC 7946 by geojson-pydantic, [lon, lat] positions, routes
from their depot back to it, the plan's figures in the properties."""

import json

import pytest
from geojson_pydantic import FeatureCollection
from geoplans import geographic_plan, metre_plan

from uavwpt.solvers.geo.frame import geodesic_length_m
from uavwpt.solvers.geo.geojson import plan_feature_collection
from uavwpt.solvers.geo.lonlat import NotGeographic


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


def test_a_route_leaves_its_depot_visits_its_hover_points_in_order_and_returns(plan,
                                                                              features):
    depot = tuple(of_kind(features, "depot")[0].geometry.coordinates)
    hovers = {f.properties["id"]: tuple(f.geometry.coordinates)
              for f in of_kind(features, "hover_point")}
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
    assert (hp["charge_s"], hp["collect_s"], hp["energy_j"]) == (h.charge_s, h.collect_s,
                                                                 h.energy_j)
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
