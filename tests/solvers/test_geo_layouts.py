"""Layouts in WGS84: projected on the local AEQD frame, planned, and answered with lat/lon
on every point; route lengths agree with geodesic lengths on the ellipsoid."""

import json

import numpy as np
import pytest

from uavwpt.recount import recount
from uavwpt.schema.errors import InvalidInput
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.generate import generate_layout
from uavwpt.solvers.geo.frame import LocalFrame, geodesic_length_m, placed
from uavwpt.solvers.pipeline import plan_layout


def metre_body(n: int = 150, k: int = 30, side_m: float = 1000.0) -> dict:
    body = json.loads(generate_layout(n, k, seed=2, side_m=side_m).model_dump_json())
    body.update(hover_points={"count": k}, time_limit_s=2.0)
    return body


@pytest.mark.parametrize("origin", [(48.137, 11.575), (69.65, 18.96), (-33.87, 151.21)])
def test_a_layout_in_latlon_gives_the_plan_of_the_same_layout_in_metres(origin):
    """The request's frame is centred on the layout, the placement's on (0, 0): the two
    differ by a rotation of about 1e-4 rad (meridian convergence), so an exact tie in the
    clustering or the search may break the other way; the plans agree within 1%."""
    body = metre_body()
    plain = plan_layout(parse_layout(body))
    geo_req = parse_layout(placed(body, LocalFrame(*origin)))
    geo = plan_layout(geo_req)
    assert len(geo.hover_points) == len(plain.hover_points)
    assert len(geo.routes) == len(plain.routes)
    assert geo.summary.total_energy_wh == pytest.approx(plain.summary.total_energy_wh, rel=1e-2)
    assert geo.summary.frame.kind == "aeqd" and "+proj=aeqd" in geo.summary.frame.crs
    for h in geo.hover_points:
        assert -90 <= h.lat <= 90 and -180 <= h.lon <= 180
    rc = recount(json.loads(geo_req.model_dump_json()), json.loads(geo.model_dump_json()))
    assert rc.feasible, rc.problems[:3]


@pytest.mark.parametrize(
    "origin,side_m",
    [((48.137, 11.575), 1000.0), ((69.65, 18.96), 20_000.0), ((0.5, 179.9), 30_000.0)],
)
def test_route_lengths_agree_with_the_geodesic_length(origin, side_m):
    """Within 0.2% of the WGS84 geodesic length of depot -> hover points -> depot, also
    for a 30 km layout across the antimeridian and one at 70 N."""
    body = metre_body(n=100, k=20, side_m=side_m)
    body["uav"] = {"battery_wh": 1000.0, "storage_mb": 1000.0}
    plan = plan_layout(parse_layout(placed(body, LocalFrame(*origin))))
    assert plan.routes
    for r in plan.routes:
        lat = [s.lat for s in r.steps]
        lon = [s.lon for s in r.steps]
        geodesic = geodesic_length_m(lat, lon)
        assert r.length_m == pytest.approx(geodesic, rel=2e-3)
        assert abs(r.length_m / geodesic - 1) < 1e-4  # the AEQD frame does far better


def test_a_metre_request_with_an_origin_carries_latlon():
    body = metre_body(n=60, k=12)
    body["origin"] = {"lat": 52.52, "lon": 13.405}
    plan = plan_layout(parse_layout(body))
    frame = LocalFrame(52.52, 13.405)
    assert plan.summary.frame.origin.lat == 52.52
    depot = plan.depots[0]
    lat, lon = frame.to_latlon(depot.x, depot.y)
    assert (depot.lat, depot.lon) == pytest.approx((float(lat), float(lon)))
    assert depot.x == body["depot"]["x"]  # the metres stay as given
    assert all(a.lat is not None for a in plan.allocations)
    assert all(s.lat is not None for r in plan.routes for s in r.steps)


def test_a_plain_metre_request_has_no_latlon():
    plan = plan_layout(parse_layout(metre_body(n=40, k=8)))
    assert plan.summary.frame.kind == "local"
    assert plan.depots[0].lat is None and plan.hover_points[0].lat is None


def errors_of(body: dict) -> dict[str, str]:
    with pytest.raises(InvalidInput) as exc:
        parse_layout(body)
    return {e.loc: e.msg for e in exc.value.errors}


def test_bad_coordinates_are_refused_naming_the_field():
    body = placed(metre_body(n=20, k=4), LocalFrame(48.0, 11.0))
    mixed = json.loads(json.dumps(body))
    mixed["iotds"][3] = {"id": mixed["iotds"][3]["id"], "x": 1.0, "y": 2.0, "data_mb": 1.0}
    errs = errors_of(mixed)
    assert "mixed coordinate kinds" in errs["iotds.3"]
    both = json.loads(json.dumps(body))
    both["iotds"][0]["x"] = 5.0
    assert "not both" in errs_first(errors_of(both), "iotds.0")
    lat_only = json.loads(json.dumps(body))
    del lat_only["iotds"][1]["lon"]
    assert "both lat and lon" in errs_first(errors_of(lat_only), "iotds.1")
    out_of_range = json.loads(json.dumps(body))
    out_of_range["iotds"][2]["lat"] = 91.0
    assert "iotds.2.lat" in errors_of(out_of_range)
    with_origin = json.loads(json.dumps(body))
    with_origin["origin"] = {"lat": 1.0, "lon": 2.0}
    assert "only for requests in x/y" in errors_of(with_origin)["origin"]
    no_depot = json.loads(json.dumps(body))
    del no_depot["depot"]
    assert "must give its depot" in errors_of(no_depot)["depot"]


def errs_first(errs: dict[str, str], prefix: str) -> str:
    return next(v for k, v in errs.items() if k.startswith(prefix))


def test_the_frame_is_centred_on_the_layout():
    lat = np.array([10.0, 10.2])
    lon = np.array([179.9, -179.7])  # across the antimeridian
    frame = LocalFrame.centred_on(lat, lon)
    assert frame.origin_lat == pytest.approx(10.1)
    assert frame.origin_lon == pytest.approx(-179.9)
    x, y = frame.to_xy(lat, lon)
    assert np.hypot(*np.diff(np.c_[x, y], axis=0).T)[0] < 60_000
