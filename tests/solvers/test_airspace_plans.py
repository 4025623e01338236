"""Plans around no-fly zones, on layouts unlike the paper's: checked with shapely alone
(every leg and hover point clear of the zones by the margin, every IoTD served or listed
with a code, the reserve kept), in metres and in lat/lon across the antimeridian and near
a pole."""

import itertools
import json
import math

import numpy as np
import pytest
import shapely

from uavwpt.schema.errors import InvalidInput
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.pipeline import plan_layout

BATTERY_J = 28.305 * 3600


def square(x0, y0, x1, y1):
    return {"type": "Polygon", "coordinates": [[[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]]}


def disc(cx, cy, r, n=20):
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ring = [[cx + r * math.cos(t), cy + r * math.sin(t)] for t in a]
    return {"type": "Polygon", "coordinates": [[*ring, ring[0]]]}


def uniform_body(n=200, k=40, seed=0, depot=(500.0, 500.0), size=1000.0):
    rng = np.random.default_rng(seed)
    xy = rng.uniform(0, size, (n, 2))
    return {
        "depot": {"x": depot[0], "y": depot[1]},
        "hover_points": {"count": k},
        "iotds": [
            {"id": i, "x": float(x), "y": float(y), "data_mb": float(rng.uniform(0.2, 0.5))}
            for i, (x, y) in enumerate(xy)
        ],
    }


def plan_of(body, **kw):
    return json.loads(
        plan_layout(parse_layout(body), time_limit_s=kw.pop("t", 5)).model_dump_json()
    )


def metric_zones(plan):
    return [
        shapely.MultiPolygon([shapely.Polygon(p[0], p[1:]) for p in z["xy"]])
        for z in plan["airspace"]["zones"]
        if z["applies"]
    ]


def check_clear(body, plan, reserve_pct=0.0):
    """What every zone plan must hold, checked by shapely alone: legs and hover points the
    margin clear of the zones, each route within its battery less the reserve, every IoTD
    served or listed."""
    margin = (body.get("airspace") or {}).get("margin_m", 10.0)
    zones = metric_zones(plan)
    tol = 1e-6
    for r in plan["routes"]:
        steps = r["steps"]
        pts = [(s["x"], s["y"]) for s in steps]
        for a, b in itertools.pairwise(pts):
            seg = shapely.LineString([a, b]) if a != b else shapely.Point(a)
            assert all(seg.distance(z) >= margin - tol for z in zones), (r["uav"], a, b)
        flown = sum(math.dist(a, b) for a, b in itertools.pairwise(pts))
        assert flown == pytest.approx(r["length_m"], rel=1e-9)
        assert all(s["arrival_s"] == s["departure_s"] for s in steps if s["type"] == "via")
        assert steps[-1]["energy_used_j"] <= BATTERY_J * (1 - reserve_pct / 100) * (1 + 1e-9)
    for h in plan["hover_points"]:
        assert all(shapely.Point(h["x"], h["y"]).distance(z) >= margin - tol for z in zones)
    served = {a["iotd_id"] for a in plan["allocations"]}
    listed = {u["id"]: u["code"] for u in plan["unassigned"]}
    assert served | set(listed) == {d["id"] for d in body["iotds"]}
    assert not served & set(listed)
    assert not plan["summary"]["violations"]
    return listed


def test_an_airport_disc_in_the_middle_of_uniform_sensors():
    body = uniform_body(seed=1, depot=(0.0, 500.0)) | {
        "no_fly_zones": [{"id": "airport", "polygon": disc(500, 500, 180)}]
    }
    plan = plan_of(body)
    listed = check_clear(body, plan)
    # a hover point moved out keeps its IoTDs: where that breaks a battery it is left out
    assert set(listed.values()) <= {"in_no_fly_zone", "battery_exceeded_alone"}
    assert "in_no_fly_zone" in listed.values()
    assert plan["airspace"]["blocked_legs"] > 0
    assert any(s["type"] == "via" for r in plan["routes"] for s in r["steps"])


def test_a_river_of_three_thin_zones_with_bridges():
    river = [square(-50, 480, 300, 520), square(340, 470, 660, 530), square(700, 480, 1050, 520)]
    body = uniform_body(seed=2, depot=(500.0, 100.0)) | {
        "no_fly_zones": [{"id": f"river-{i}", "polygon": p} for i, p in enumerate(river)],
        "airspace": {"margin_m": 5.0},
    }
    plan = plan_of(body)
    check_clear(body, plan)
    north = [h for h in plan["hover_points"] if h["y"] > 530]
    assert north  # across the river, through the bridges


def test_a_zone_over_a_whole_cluster_and_a_fence_that_cuts_the_layout_in_two():
    body = uniform_body(n=150, k=30, seed=3, depot=(100.0, 100.0))
    body["iotds"] += [
        {"id": f"c{i}", "x": 700.0 + dx, "y": 300.0 + dy, "data_mb": 0.3}
        for i, (dx, dy) in enumerate([(0, 0), (5, 3), (-4, 6), (2, -5)])
    ]
    # a closed fence round the north of the layout: what lies inside it is cut off
    fence = {
        "type": "Polygon",
        "coordinates": [
            [[-100, 780], [1100, 780], [1100, 1200], [-100, 1200], [-100, 780]],
            [[-50, 830], [-50, 1150], [1050, 1150], [1050, 830], [-50, 830]],
        ],
    }
    body["no_fly_zones"] = [
        {"id": "cluster", "polygon": disc(700, 300, 90)},
        {"id": "fence", "polygon": fence},
    ]
    plan = plan_of(body)
    listed = check_clear(body, plan)
    assert all(listed.get(f"c{i}") == "in_no_fly_zone" for i in range(4))
    north = {d["id"] for d in body["iotds"] if d["y"] > 850}
    assert north and all(listed.get(i) in {"unreachable", "in_no_fly_zone"} for i in north)
    assert any("no path around the no-fly zones" in u["reason"] for u in plan["unassigned"])


def test_a_battery_reserve_is_kept_and_battery_left_reports_the_real_pack():
    body = uniform_body(seed=4, depot=(0.0, 0.0)) | {"uav": {"reserve_pct": 30}}
    plan = plan_of(body)
    check_clear(body | {"no_fly_zones": []}, plan | {"airspace": {"zones": []}}, 30)
    plain = plan_of(uniform_body(seed=4, depot=(0.0, 0.0)))
    assert len(plan["routes"]) > len(plain["routes"])
    for r in plan["routes"]:
        assert r["steps"][-1]["battery_left_j"] >= 0.3 * BATTERY_J * (1 - 1e-9)
        assert r["steps"][0]["battery_left_j"] == pytest.approx(BATTERY_J)


def test_zones_as_a_feature_collection_with_floors_and_ceilings():
    low = {
        "type": "Feature",
        "properties": {"id": "crane", "ceiling_m": 15},
        "geometry": disc(300, 300, 80),
    }
    high = {
        "type": "Feature",
        "id": "tfr",
        "properties": {"floor_m": 0},
        "geometry": square(600, 600, 800, 800),
    }
    body = uniform_body(seed=5) | {
        "no_fly_zones": {"type": "FeatureCollection", "features": [low, high]}
    }
    plan = plan_of(body)
    zones = {z["id"]: z["applies"] for z in plan["airspace"]["zones"]}
    assert zones == {"crane": False, "tfr": True}  # the UAV flies at 20 m, above the crane
    check_clear(body, plan)
    crane = shapely.geometry.shape(disc(300, 300, 80))  # flown over: hover points may be in it
    assert plan["airspace"]["blocked_legs"] > 0 and crane.area > 0


def test_the_same_zone_request_gives_the_same_plan():
    body = uniform_body(seed=6) | {"no_fly_zones": [{"id": "a", "polygon": disc(700, 500, 120)}]}
    a, b = plan_of(body), plan_of(body)
    for p in (a, b):
        p["summary"].pop("timings_ms")
    assert a == b and a["summary"]["solver"]["stopped_by"] == "converged"


def geo_body(lat0, lon0, n=60, spread_deg=0.01, seed=0, k=12):
    rng = np.random.default_rng(seed)
    lats = lat0 + rng.uniform(-spread_deg, spread_deg, n)
    lons = (
        (
            lon0
            + rng.uniform(-spread_deg, spread_deg, n) / max(0.05, math.cos(math.radians(lat0)))
            + 180
        )
        % 360
    ) - 180
    return {
        "depot": {"lat": lat0 - spread_deg, "lon": lon0},
        "hover_points": {"count": k},
        "iotds": [
            {"id": i, "lat": float(a), "lon": float(b), "data_mb": 0.3}
            for i, (a, b) in enumerate(zip(lats, lons, strict=True))
        ],
    }


def test_a_zone_across_the_antimeridian_cut_as_rfc_7946_says():
    body = geo_body(-16.8, 180.0, seed=7)
    west = [
        [179.998, -16.803],
        [180.0, -16.803],
        [180.0, -16.797],
        [179.998, -16.797],
        [179.998, -16.803],
    ]
    east = [
        [-180.0, -16.803],
        [-179.998, -16.803],
        [-179.998, -16.797],
        [-180.0, -16.797],
        [-180.0, -16.803],
    ]
    body["no_fly_zones"] = [
        {"id": "dateline", "polygon": {"type": "MultiPolygon", "coordinates": [[west], [east]]}}
    ]
    plan = plan_of(body)
    (zone,) = metric_zones(plan)
    assert len(zone.geoms) == 1  # the two halves are one zone again
    # 0.004 degrees of longitude at 16.8 S by 0.006 of latitude: about 427 m x 664 m
    assert zone.area == pytest.approx(427 * 664, rel=0.02)
    check_clear(body, plan)


def test_a_zone_around_the_south_pole():
    body = geo_body(-89.95, 0.0, seed=8, spread_deg=0.03)
    ring = [[float(lon), -89.99] for lon in np.linspace(-180, 180, 13)]
    pole = {"type": "Polygon", "coordinates": [[*ring[:-1], ring[0]]]}
    body["no_fly_zones"] = [{"id": "station", "polygon": pole}]
    plan = plan_of(body)
    (zone,) = metric_zones(plan)
    assert zone.contains(shapely.Point(*_pole_xy(plan)))
    check_clear(body, plan)


def _pole_xy(plan):
    from uavwpt.solvers.geo.frame import LocalFrame

    origin = plan["summary"]["frame"]["origin"]
    x, y = LocalFrame(origin["lat"], origin["lon"]).to_xy([-90.0], [0.0])
    return float(x[0]), float(y[0])


@pytest.mark.parametrize(
    ("zone", "code", "text"),
    [
        (
            {"type": "Polygon", "coordinates": [[[0, 0], [100, 100], [100, 0], [0, 100], [0, 0]]]},
            "invalid_zone",
            "not a valid polygon",
        ),
        (
            {"type": "Polygon", "coordinates": [[[0, 0], [100, 0], [100, 100], [0, 100]]]},
            "invalid_zone",
            "not closed",
        ),
        (square(450, 450, 550, 550), "depot_in_no_fly_zone", "inside"),
        (square(505, 450, 600, 550), "depot_in_no_fly_zone", "5.000 m from"),
        # the legs keep the margin and 2 cm: a depot within that cannot take off
        (square(510.005, 450, 600, 550), "depot_in_no_fly_zone", "10.005 m from"),
    ],
)
def test_bad_zones_are_422s_that_name_the_zone(zone, code, text):
    body = uniform_body(n=30, k=5) | {"no_fly_zones": [{"id": "z", "polygon": zone}]}
    with pytest.raises(InvalidInput) as err:
        plan_layout(parse_layout(body))
    assert err.value.code == code and text in str(err.value) and "'z'" in str(err.value)
    assert err.value.errors[0].loc.startswith("no_fly_zones.0")


def test_a_lat_lon_request_with_zones_in_metres_is_refused():
    body = geo_body(48.1, 11.5) | {"no_fly_zones": [{"id": "m", "polygon": square(0, 0, 500, 500)}]}
    with pytest.raises(InvalidInput) as err:
        plan_layout(parse_layout(body))
    assert err.value.code == "invalid_zone" and "[lon, lat]" in str(err.value)


def test_nan_and_a_ceiling_below_the_floor_are_schema_errors():
    bad = {"id": "z", "polygon": square(0, 0, 10, 10), "floor_m": 50, "ceiling_m": 10}
    with pytest.raises(InvalidInput) as err:
        parse_layout(uniform_body(n=20, k=4) | {"no_fly_zones": [bad]})
    assert "below floor_m" in str(err.value)
    text = json.dumps(
        uniform_body(n=20, k=4) | {"no_fly_zones": [{"id": "z", "polygon": square(0, 0, 10, 10)}]}
    ).replace("[0, 0]", "[NaN, 0]", 1)
    with pytest.raises(InvalidInput) as err:
        parse_layout(text)
    assert "no_fly_zones.0.polygon" in str(err.value)


@pytest.mark.parametrize("method", ["heuristic", "nn2opt", "slm", "agentic"])
def test_every_planner_flies_around_the_zones(method):
    from pathlib import Path

    from uavwpt.registry import default_runtime

    body = uniform_body(n=120, k=24, seed=9, depot=(0.0, 500.0)) | {
        "no_fly_zones": [
            {"id": "airport", "polygon": disc(500, 500, 150)},
            {"id": "tower", "polygon": square(250, 200, 300, 800)},
        ]
    }
    slm = (
        default_runtime(Path(__file__).resolve().parents[2] / "models") if method == "slm" else None
    )
    plan = json.loads(
        plan_layout(parse_layout(body), method=method, time_limit_s=3, slm=slm).model_dump_json()
    )
    assert plan["summary"]["solver"]["method"] == method
    check_clear(body, plan)
    assert any(s["type"] == "via" for r in plan["routes"] for s in r["steps"])


def test_the_mcp_tools_take_the_bent_legs():
    from uavwpt.solvers.agentic.models import Instance
    from uavwpt.solvers.agentic.tools import evaluate_routes
    from uavwpt.solvers.airspace.hover import keep_clear
    from uavwpt.solvers.hover_points import choose_hover_points
    from uavwpt.solvers.pipeline import allocate_by_type, plan_legs, routing_problem
    from uavwpt.solvers.prepare import layout_of

    body = uniform_body(n=80, k=16, seed=10, depot=(0.0, 500.0)) | {
        "no_fly_zones": [{"id": "airport", "polygon": disc(500, 500, 200)}]
    }
    req = parse_layout(body)
    layout = layout_of(req)
    hp = keep_clear(choose_hover_points(layout), layout, req.params)
    nodes = np.flatnonzero(np.bincount(hp.labels[hp.labels >= 0], minlength=len(hp.xy)) > 0)
    allocs = allocate_by_type(layout, hp)
    problem = routing_problem(
        hp, layout, [a.hover_energy_j for a in allocs], nodes, plan_legs(layout, hp)
    )
    inst = Instance.model_validate_json(Instance.of(problem, 7.5).model_dump_json())
    again = inst.problem()
    assert again.bent and np.array_equal(again.dist, problem.dist)
    route = list(range(1, problem.n_hovers + 1))
    assert evaluate_routes(inst, [route]).total_length_m == pytest.approx(
        problem.route_length(route), rel=1e-12
    )
    assert inst.bent_legs and len(inst.bent_legs) < problem.n_nodes**2 / 2
    straight = Instance.model_validate(inst.model_dump() | {"bent_legs": None})
    assert evaluate_routes(straight, [route]).total_length_m < problem.route_length(route)


def test_a_depot_inside_a_zone_only_another_type_must_avoid_is_refused():
    """One set of legs avoids every zone a type of the fleet flies in: a depot inside one
    could not take off."""
    body = uniform_body(n=30, k=5)
    body.pop("depot")
    body |= {
        "depots": [{"id": "a", "x": 100.0, "y": 100.0}, {"id": "b", "x": 900.0, "y": 900.0}],
        "fleet": [
            {"id": "low", "depot": "a", "count": 2, "uav": {"altitude_m": 20}},
            {"id": "high", "depot": "b", "count": 2, "uav": {"altitude_m": 120}},
        ],
        "no_fly_zones": [{"id": "z", "ceiling_m": 50, "polygon": disc(900, 900, 40)}],
    }
    with pytest.raises(InvalidInput) as err:
        plan_layout(parse_layout(body))
    assert err.value.code == "depot_in_no_fly_zone" and "'b'" in str(err.value)


def test_duplicate_zone_ids_and_far_zones_are_refused():
    body = uniform_body(n=30, k=5) | {
        "no_fly_zones": [
            {"id": "z", "polygon": disc(100, 100, 20)},
            {"id": "z", "polygon": disc(800, 100, 20)},
        ]
    }
    with pytest.raises(InvalidInput) as err:
        plan_layout(parse_layout(body))
    assert err.value.code == "invalid_zone" and err.value.errors[0].loc == "no_fly_zones.1.id"
    far = geo_body(48.1, 11.5) | {
        "no_fly_zones": [
            {
                "id": "antipode",
                "polygon": {
                    "type": "Polygon",
                    "coordinates": [
                        [[-168.5, -48.1], [-168.4, -48.1], [-168.4, -48.0], [-168.5, -48.1]]
                    ],
                },
            }
        ]
    }
    with pytest.raises(InvalidInput) as err:
        plan_layout(parse_layout(far))
    assert err.value.code == "invalid_zone" and "km from the layout" in str(err.value)


def test_a_pole_zone_as_rfc_7946_writes_it_closed_along_the_pole():
    body = geo_body(-89.95, 0.0, seed=8, spread_deg=0.03)
    lons = [float(x) for x in np.linspace(-180, 180, 13)]
    ring = [[lon, -89.99] for lon in lons] + [[180.0, -90.0], [-180.0, -90.0], [-180.0, -89.99]]
    body["no_fly_zones"] = [
        {"id": "station", "polygon": {"type": "Polygon", "coordinates": [ring]}}
    ]
    plan = plan_of(body)
    (zone,) = metric_zones(plan)
    assert zone.contains(shapely.Point(*_pole_xy(plan)))
    check_clear(body, plan)


def test_a_long_lat_lon_edge_is_straight_in_lon_lat_as_geojson_means_it():
    """A 30 km edge along the 45th parallel: its middle, straight in lon/lat, lies on the
    zone's projected edge within centimetres (one chord would pass 19 m off it)."""
    from uavwpt.solvers.geo.frame import LocalFrame
    from uavwpt.solvers.prepare import layout_of

    body = geo_body(45.0, 10.0, spread_deg=0.005) | {
        "no_fly_zones": [
            {
                "id": "long",
                "polygon": {
                    "type": "Polygon",
                    "coordinates": [
                        [[9.81, 45.05], [10.19, 45.05], [10.19, 45.2], [9.81, 45.2], [9.81, 45.05]]
                    ],
                },
            }
        ]
    }
    layout = layout_of(parse_layout(body))
    frame = layout.frame
    assert isinstance(frame, LocalFrame)
    x, y = frame.to_xy([45.05], [10.0])
    gap = (
        layout.zones[0].shape.exterior.distance(shapely.Point(float(x[0]), float(y[0])))
        if hasattr(layout.zones[0].shape, "exterior")
        else layout.zones[0].shape.boundary.distance(shapely.Point(float(x[0]), float(y[0])))
    )
    assert gap < 0.05


def test_the_service_counts_a_lat_lon_zone_as_its_cut_edges():
    """A four-vertex zone a degree wide is hundreds of vertices once its edges are cut to
    0.01 degrees: the service's vertex limit counts those (the corner graph gets them)."""
    from uavwpt.solvers.prepare import Limits, prepare

    body = geo_body(48.1, 11.5) | {
        "no_fly_zones": [
            {
                "id": "wide",
                "polygon": {
                    "type": "Polygon",
                    "coordinates": [
                        [[11.6, 48.2], [12.6, 48.2], [12.6, 48.6], [11.6, 48.6], [11.6, 48.2]]
                    ],
                },
            }
        ]
    }
    req = parse_layout(body)
    prepare(req, Limits(max_zone_vertices=1000))
    with pytest.raises(InvalidInput) as err:
        prepare(req, Limits(max_zone_vertices=100))
    assert err.value.code == "too_many_zone_vertices" and "cut to 0.01 degrees" in str(err.value)


@pytest.mark.parametrize(
    "body",
    [
        uniform_body(depot=(0.0, 500.0))
        | {"no_fly_zones": [{"id": "airport", "polygon": disc(500, 500, 150)}]},
        uniform_body(seed=2)
        | {
            "no_fly_zones": [
                {"id": "cluster", "polygon": square(100, 100, 400, 400)},
                {"id": "strip", "polygon": square(600, -10, 640, 1010)},
            ]
        },
    ],
)
def test_p1_solved_again_where_points_moved_is_p1_solved_for_all(body):
    """keep_clear solves P1 again only at the moved hover points (and those that lost
    IoTDs): to the bit what solving every hover point gives."""
    from uavwpt.solvers.airspace.hover import keep_clear
    from uavwpt.solvers.hover_points import allocate_for, choose_hover_points
    from uavwpt.solvers.prepare import prepare

    layout = prepare(parse_layout(body | {"hover_points": {"count": 40}}))
    before = choose_hover_points(layout)
    hp = keep_clear(before, layout, layout.params)
    assert hp.solved is not None and not np.array_equal(hp.xy, before.xy)
    full = allocate_for(layout, hp.xy, hp.labels, layout.params)
    for name in ("charge_s", "collect_s", "max_collect_s", "hover_energy_j"):
        assert np.array_equal(getattr(hp.solved.allocation, name), getattr(full, name)), name
