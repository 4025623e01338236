"""Plans for the airspace formats tests (GeoJSON, missions, fences): small layouts with a
no-fly zone the routes bend round, in lat/lon and in metres with `origin`, and layouts
across the antimeridian (Fiji) and round the South Pole."""

from __future__ import annotations

import functools
import json

import numpy as np

from uavwpt.schema.plan import Plan
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.pipeline import plan_layout


def ring(x0: float, y0: float, x1: float, y1: float) -> list[list[float]]:
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]


# the zone between the depot and the IoTDs east of it: both legs bend round it
ZONE_LATLON = {
    "depot": {"lat": 48.1, "lon": 11.5},
    "iotds": [
        {"id": 0, "lat": 48.1, "lon": 11.506, "data_mb": 0.3},
        {"id": 1, "lat": 48.101, "lon": 11.507, "data_mb": 0.3},
    ],
    "hover_points": {"count": 2},
    "no_fly_zones": [
        {
            "id": "z1",
            "polygon": {"type": "Polygon", "coordinates": [ring(11.502, 48.0995, 11.504, 48.1005)]},
        },
        # above the fleet's altitude: in the plan, not avoided, not fenced
        {
            "id": "high",
            "floor_m": 500.0,
            "polygon": {"type": "Polygon", "coordinates": [ring(11.4950, 48.098, 11.4960, 48.099)]},
        },
    ],
}
# the same idea in metres round `origin`, the zone with a hole (a MultiPolygon of one)
ZONE_METRES = {
    "origin": {"lat": 48.1, "lon": 11.5},
    "depot": {"x": 0, "y": 0},
    "iotds": [
        {"id": 0, "x": 450, "y": 0, "data_mb": 0.3},
        {"id": 1, "x": 520, "y": 60, "data_mb": 0.3},
    ],
    "hover_points": {"count": 2},
    "no_fly_zones": [
        {
            "id": 7,
            "polygon": {
                "type": "MultiPolygon",
                "coordinates": [[ring(150, -80, 300, 80), ring(200, -20, 250, 20)[::-1]]],
            },
        }
    ],
}
# IoTDs either side of 180 degrees at Fiji's latitude, a zone across it given as one ring
ANTIMERIDIAN = {
    "depot": {"lat": -16.5, "lon": 179.995},
    "iotds": [
        {"id": i, "lat": -16.5 + 0.002 * (i % 3), "lon": lon, "data_mb": 0.3}
        for i, lon in enumerate([179.99, -179.99, 179.992, -179.992, -179.995, 179.998])
    ],
    "hover_points": {"count": 4},
    "no_fly_zones": [
        {
            "id": "dateline",
            "polygon": {
                "type": "Polygon",
                "coordinates": [
                    [
                        [179.9996, -16.506],
                        [-179.9996, -16.506],
                        [-179.9996, -16.505],
                        [179.9996, -16.505],
                        [179.9996, -16.506],
                    ]
                ],
            },
        }
    ],
}
# IoTDs 1.1 km round the South Pole at every 45 degrees of longitude: one route round it
SOUTH_POLE = {
    "depot": {"lat": -89.995, "lon": 0.0},
    "iotds": [
        {"id": i, "lat": -89.99, "lon": float(lon), "data_mb": 0.3}
        for i, lon in enumerate(np.linspace(-170.0, 145.0, 8))
    ],
    "hover_points": {"count": 8},
    "no_fly_zones": [
        {
            "id": "station",
            "polygon": {
                "type": "Polygon",
                "coordinates": [
                    [[float(lon), -89.9995] for lon in [0, 60, 120, 180, -120, -60, 0]]
                ],
            },
        }
    ],
}
LAYOUTS = {
    "zone_latlon": ZONE_LATLON,
    "zone_metres": ZONE_METRES,
    "antimeridian": ANTIMERIDIAN,
    "south_pole": SOUTH_POLE,
}


@functools.cache
def _plan_json(name: str) -> str:
    body = LAYOUTS[name] | {"method": "nn2opt", "seed": 0}
    return plan_layout(parse_layout(json.dumps(body)), time_limit_s=1).model_dump_json()


def zone_plan(name: str) -> Plan:
    """The plan of LAYOUTS[name] (made once per process)."""
    return Plan.model_validate_json(_plan_json(name))
