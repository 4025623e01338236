"""Geometries across the antimeridian as RFC 7946 wants them: lines cut at ±180 (3.1.9),
polygons split there or, round a pole, closed along it, and a bbox with west > east when
it crosses (5.2); then the GeoJSON of plans across 180 degrees (Fiji) and round the South
Pole."""

import itertools
import json
import warnings

import pytest
import shapely
from geojson_pydantic import FeatureCollection
from hypothesis import given, settings
from hypothesis import strategies as st
from zoneplans import zone_plan

from uavwpt.outputs.antimeridian import bbox, cut_at_antimeridian, cut_polygon
from uavwpt.outputs.geojson import plan_feature_collection


def steps_within_180(parts):
    """No step jumps more than 180 degrees of longitude (but along a pole, where a polar
    polygon goes from -180 to 180)."""
    return all(
        abs(b[0] - a[0]) <= 180.0 or abs(a[1]) == abs(b[1]) == 90.0
        for part in parts
        for a, b in itertools.pairwise(part)
    )


def test_a_line_that_does_not_cross_is_one_part_as_it_is():
    line = [[10.0, 1.0], [170.0, 2.0], [-10.0, 3.0]]  # 180 degrees at most a step
    assert cut_at_antimeridian(line) == [line]
    assert cut_at_antimeridian([[1.0, 1.0], [1.0, 1.0]]) == [[[1.0, 1.0], [1.0, 1.0]]]


@pytest.mark.parametrize(
    ("a", "b", "end", "start"),
    [
        ([179.99, -16.5], [-179.99, -16.6], [180.0, -16.55], [-180.0, -16.55]),  # eastwards
        ([-179.99, -16.5], [179.99, -16.6], [-180.0, -16.55], [180.0, -16.55]),  # westwards
        ([170.0, 0.0], [-160.0, 3.0], [180.0, 1.0], [-180.0, 1.0]),  # a third of the way
    ],
)
def test_a_step_across_180_is_cut_at_its_latitude_there(a, b, end, start):
    first, second = cut_at_antimeridian([a, b])
    assert first[0] == a and second[-1] == b
    assert first[-1] == pytest.approx(end) and second[0] == pytest.approx(start)


def test_each_crossing_starts_a_part_and_the_positions_stay_in_order():
    line = [[179.9, 0.0], [-179.9, 0.1], [-179.8, 0.2], [179.8, 0.3], [179.7, 0.4]]
    parts = cut_at_antimeridian(line)
    assert len(parts) == 3 and steps_within_180(parts)
    inner = [p for part in parts for p in part if abs(p[0]) != 180.0]
    assert inner == line
    assert [p[0][0] for p in parts[1:]] == [-180.0, 180.0]


def test_an_altitude_is_interpolated_with_the_latitude():
    (_, end), _ = cut_at_antimeridian([[179.0, 10.0, 100.0], [-179.0, 20.0, 200.0]])
    assert end == pytest.approx([180.0, 15.0, 150.0])


def test_a_position_on_180_is_not_repeated_and_no_part_is_a_single_position():
    assert cut_at_antimeridian([[180.0, 1.0], [-179.0, 1.0], [-178.0, 2.0]]) == [
        [[-180.0, 1.0], [-179.0, 1.0], [-178.0, 2.0]]
    ]
    assert cut_at_antimeridian([[170.0, 0.0], [180.0, 1.0], [-170.0, 2.0]]) == [
        [[170.0, 0.0], [180.0, 1.0]],
        [[-180.0, 1.0], [-170.0, 2.0]],
    ]


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.floats(-180, 180), st.floats(-90, 90)), min_size=2, max_size=12))
def test_no_part_steps_more_than_180_degrees(line):
    parts = cut_at_antimeridian([list(p) for p in line])
    assert parts and steps_within_180(parts)
    assert all(-180.0 <= p[0] <= 180.0 and -90.0 <= p[1] <= 90.0 for part in parts for p in part)


def test_bbox_is_the_shortest_longitude_interval_holding_everything():
    assert bbox([[[10.0, 1.0], [20.0, -2.0]], [[15.0, 5.0]]]) == [10.0, -2.0, 20.0, 5.0]
    assert bbox([[[7.0, 8.0]]]) == [7.0, 8.0, 7.0, 8.0]
    assert bbox([]) is None
    # across: west > east
    line = cut_at_antimeridian([[179.9, 1.0], [-179.8, 2.0]])
    assert bbox(line) == [179.9, 1.0, -179.8, 2.0]
    assert bbox([[[170.0, 0.0]], [[-170.0, 0.0]]]) == [170.0, 0.0, -170.0, 0.0]
    assert bbox([[[-170.0, 0.0]], [[170.0, 0.0]], [[100.0, 0.0]]]) == [100.0, 0.0, -170.0, 0.0]


def test_bbox_counts_the_steps_not_only_the_positions():
    # positions at 0, 90, 180, -90 have gaps of 90; the steps between them cover them all
    ring = [[0.0, -89.0], [90.0, -89.0], [180.0, -89.0], [-90.0, -89.0], [0.0, -89.0]]
    assert bbox(cut_at_antimeridian(ring)) == [-180.0, -89.0, 180.0, -89.0]
    points = [[p] for p in ring[:-1]]  # the positions alone leave a gap of 90
    west, _, east, _ = bbox(points)
    assert (east - west) % 360.0 == 270.0


def square(x0, y0, x1, y1):
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]


def test_a_polygon_that_does_not_cross_is_left_as_it_is():
    rings = [square(10, 10, 20, 20), square(12, 12, 14, 14)[::-1]]
    assert cut_polygon(rings) == [rings]
    # the RFC's own cut: parts that touch ±180 do not cross it
    assert cut_polygon([square(179.5, 0, 180, 1)]) == [[square(179.5, 0, 180, 1)]]


def test_a_polygon_across_180_is_split_into_its_two_sides():
    ring = [[179.5, 0.0], [-179.5, 0.0], [-179.5, 1.0], [179.5, 1.0], [179.5, 0.0]]
    parts = cut_polygon([ring])
    assert len(parts) == 2 and steps_within_180([r for poly in parts for r in poly])
    shapes = [shapely.Polygon(p[0], p[1:]) for p in parts]
    bounds = [b for s in sorted(shapes, key=lambda s: s.bounds) for b in s.bounds]
    assert bounds == pytest.approx([-180.0, 0.0, -179.5, 1.0, 179.5, 0.0, 180.0, 1.0])
    assert all(s.exterior.is_ccw for s in shapes)  # RFC 7946's right-hand rule
    assert sum(s.area for s in shapes) == pytest.approx(1.0)


def test_a_hole_across_180_is_cut_with_its_polygon():
    outer = [[179.0, 0.0], [-179.0, 0.0], [-179.0, 2.0], [179.0, 2.0], [179.0, 0.0]]
    hole = [[179.5, 0.5], [179.5, 1.5], [-179.5, 1.5], [-179.5, 0.5], [179.5, 0.5]]
    shapes = [shapely.Polygon(p[0], p[1:]) for p in cut_polygon([outer, hole])]
    assert len(shapes) == 2 and sum(s.area for s in shapes) == pytest.approx(4.0 - 1.0)


def test_a_polygon_round_a_pole_is_closed_along_it():
    ring = [[float(lon), -89.0] for lon in (0, 60, 120, 180, -120, -60, 0)]
    (poly,) = cut_polygon([ring])
    shape = shapely.Polygon(poly[0])
    assert shape.is_valid and shape.exterior.is_ccw
    assert shape.bounds == pytest.approx((-180.0, -90.0, 180.0, -89.0))
    assert steps_within_180(poly)
    north = [[lon, -lat] for lon, lat in ring]
    (poly,) = cut_polygon([north])
    assert shapely.Polygon(poly[0]).bounds == pytest.approx((-180.0, 89.0, 180.0, 90.0))


def features_of(plan):
    """The plan's GeoJSON as JSON, and as a client reads it with geojson-pydantic (which
    warns of a bbox across the antimeridian, though RFC 7946 allows it)."""
    text = plan_feature_collection(plan).model_dump_json()
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", "BBOX crossing the Antimeridian")
        return json.loads(text), FeatureCollection.model_validate_json(text)


def in_bbox(box, lon, lat):
    west, south, east, north = box
    inside = west <= lon <= east if west <= east else lon >= west or lon <= east
    return inside and south <= lat <= north


def positions(geometry):
    coords = geometry["coordinates"]
    kind = geometry["type"]
    if kind == "Point":
        return [coords]
    if kind == "LineString":
        return coords
    if kind in ("MultiLineString", "Polygon"):
        return [p for line in coords for p in line]
    return [p for poly in coords for ring in poly for p in ring]


@pytest.mark.parametrize("name", ["antimeridian", "south_pole"])
def test_routes_are_cut_at_180_and_go_through_every_step(name):
    plan = zone_plan(name)
    doc, _ = features_of(plan)
    routes = [f for f in doc["features"] if f["properties"]["kind"] == "route"]
    assert len(routes) == len(plan.routes) >= 1
    for route, feature in zip(plan.routes, routes, strict=True):
        assert feature["geometry"]["type"] == "MultiLineString"
        parts = feature["geometry"]["coordinates"]
        assert len(parts) >= 2 and steps_within_180(parts)
        inner = [p for part in parts for p in part if abs(p[0]) != 180.0]
        assert inner == [pytest.approx([s.lon, s.lat]) for s in route.steps]
    for f in doc["features"]:
        assert all(in_bbox(doc["bbox"], *p) for p in positions(f["geometry"]))


def test_a_layout_across_180_has_a_bbox_with_west_east_of_east():
    doc, fc = features_of(zone_plan("antimeridian"))
    with pytest.warns(UserWarning, match="Antimeridian"):  # geojson-pydantic's, not ours
        FeatureCollection.model_validate(doc)
    west, south, east, north = doc["bbox"]
    assert west > east and 179.98 < west < 180.0 and -180.0 < east < -179.98
    assert tuple(fc.bbox) == (west, south, east, north)
    (zone,) = [f for f in doc["features"] if f["properties"]["kind"] == "no_fly_zone"]
    # given as one ring across 180: two polygons, one either side
    assert zone["geometry"]["type"] == "MultiPolygon"
    sides = sorted(shapely.Polygon(p[0]).bounds for p in zone["geometry"]["coordinates"])
    assert [b for side in sides for b in side] == pytest.approx(
        [-180.0, -16.506, -179.9996, -16.505, 179.9996, -16.506, 180.0, -16.505]
    )


def test_a_route_round_the_south_pole_has_a_bbox_round_the_globe():
    doc, _ = features_of(zone_plan("south_pole"))
    # the route round the pole crosses every meridian: no gap for west > east (RFC 5.2)
    assert doc["bbox"][0] == -180.0 and doc["bbox"][2] == 180.0
    (zone,) = [f for f in doc["features"] if f["properties"]["kind"] == "no_fly_zone"]
    assert zone["geometry"]["type"] == "Polygon"
    (ring,) = zone["geometry"]["coordinates"]
    assert min(lat for _, lat in ring) == -90.0 == doc["bbox"][1]  # round the pole (5.3)
    assert steps_within_180([ring])
