"""Random zone layouts through the whole pipeline, in metres, across the antimeridian and
round a pole: by the independent recount no leg or hover point comes within the margin of
a zone, every route keeps its reserve, every IoTD is served or listed with a code, and the
same request gives the same plan."""

import json
import math

import numpy as np
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from uavwpt.recount import recount
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.geo.frame import LocalFrame, placed
from uavwpt.solvers.pipeline import plan_layout

PLACES = {"metres": None, "antimeridian": (-16.8, 180.0), "south pole": (-89.7, 0.0)}


def zone_polygon(rng: np.random.Generator, kind: int) -> shapely.Polygon:
    c = rng.uniform(0, 1000, 2)
    r = float(rng.uniform(20, 150))
    if kind == 0:  # convex, 3-20 vertices
        a = np.sort(rng.uniform(0, 2 * np.pi, int(rng.integers(3, 21))))
        return shapely.Polygon(np.c_[c[0] + r * np.cos(a), c[1] + r * np.sin(a)]).convex_hull
    if kind == 1:  # a concave star
        a = np.linspace(0, 2 * np.pi, 12, endpoint=False)
        rr = np.where(np.arange(12) % 2, r, r / 3)
        return shapely.Polygon(np.c_[c[0] + rr * np.cos(a), c[1] + rr * np.sin(a)])
    if kind == 2:  # a long thin one (a road, a river)
        t = float(rng.uniform(0, np.pi))
        d = np.array([math.cos(t), math.sin(t)])
        n = np.array([-d[1], d[0]])
        return shapely.Polygon(
            [
                c - 3 * r * d - 8 * n,
                c + 3 * r * d - 8 * n,
                c + 3 * r * d + 8 * n,
                c - 3 * r * d + 8 * n,
            ]
        )
    return shapely.buffer(shapely.Point(c), r, quad_segs=4).difference(  # a ring
        shapely.buffer(shapely.Point(c), r / 2, quad_segs=4)
    )


def geometry(poly: shapely.Polygon) -> dict:
    rings = [poly.exterior, *poly.interiors]
    return {"type": "Polygon", "coordinates": [[list(p) for p in ring.coords] for ring in rings]}


def random_body(seed: int, n_zones: int, margin: float, reserve: float) -> dict:
    rng = np.random.default_rng(seed)
    xy = rng.uniform(0, 1000, (int(rng.integers(30, 90)), 2))
    depot = (float(rng.uniform(0, 1000)), float(rng.choice([0.0, 500.0])))
    zones = []
    for i in range(n_zones):
        poly = zone_polygon(rng, i % 4)
        if poly.distance(shapely.Point(depot)) > margin + 1.0:  # else: a 422, tested apart
            zones.append({"id": f"z{i}", "polygon": geometry(poly)})
    return {
        "depot": {"x": depot[0], "y": depot[1]},
        "seed": seed,
        "hover_points": {"count": int(rng.integers(6, 20))},
        "uav": {"reserve_pct": reserve},
        "airspace": {"margin_m": margin},
        "no_fly_zones": zones,
        "iotds": [
            {"id": i, "x": float(x), "y": float(y), "data_mb": float(rng.uniform(0.2, 0.5))}
            for i, (x, y) in enumerate(xy)
        ],
    }


def in_lat_lon(body: dict, origin: tuple[float, float]) -> dict:
    frame = LocalFrame(*origin)
    out = placed(body, frame)
    for z in out["no_fly_zones"]:
        for ring in z["polygon"]["coordinates"]:
            for p in ring:
                lat, lon = frame.to_latlon(p[0], p[1])
                p[:] = [float(lon), float(lat)]
    return out


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 100_000),
    n_zones=st.integers(1, 50),
    margin=st.sampled_from([0.0, 10.0, 25.0]),
    reserve=st.sampled_from([0.0, 20.0]),
    place=st.sampled_from(sorted(PLACES)),
)
def test_random_zone_layouts_plan_clear_of_every_zone(seed, n_zones, margin, reserve, place):
    body = random_body(seed, n_zones, margin, reserve)
    if PLACES[place] is not None:
        body = in_lat_lon(body, PLACES[place])
    req = parse_layout(body)
    plan = json.loads(plan_layout(req, time_limit_s=5).model_dump_json())
    rc = recount(json.loads(req.model_dump_json()), plan)
    unassigned = [p for p in rc.problems if "unassigned" in p]
    assert rc.problems == unassigned, rc.problems[:5]
    served = {a["iotd_id"] for a in plan["allocations"]}
    listed = {u["id"] for u in plan["unassigned"]}
    assert served | listed == {d["id"] for d in body["iotds"]} and not served & listed
    assert all(u["code"] for u in plan["unassigned"])
    assert not plan["summary"]["violations"]
    again = json.loads(plan_layout(req, time_limit_s=5).model_dump_json())
    for p in (plan, again):
        p["summary"].pop("timings_ms")
    assert again == plan
