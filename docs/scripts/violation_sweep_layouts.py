"""The lat/lon layouts of the sweeps: at the poles, across the antimeridian, with a zone."""

import math

import numpy as np


def geo(lat0, lon0, n=80, spread=0.01, seed=0, zone=False, reserve=0):
    rng = np.random.default_rng(seed)
    lats = np.clip(lat0 + rng.uniform(-spread, spread, n), -89.999, 89.999)
    lons = lon0 + rng.uniform(-spread, spread, n) / max(0.05, math.cos(math.radians(lat0)))
    lons = (lons + 180) % 360 - 180
    body = {
        "depot": {"lat": lat0, "lon": ((lon0 + 180) % 360) - 180},
        "iotds": [
            {"id": f"s{i}", "lat": float(a), "lon": float(b), "data_mb": 1.0}
            for i, (a, b) in enumerate(zip(lats, lons, strict=True))
        ],
        "hover_points": {"count": 16},
        "uav": {"reserve_pct": reserve},
    }
    if zone:
        d = spread / 3
        c = lat0 + spread / 2
        lo = lon0 + spread / 4 / max(0.05, math.cos(math.radians(lat0)))
        w = d / max(0.05, math.cos(math.radians(lat0)))
        ring = [[lo, c], [lo + w, c], [lo + w, c + d], [lo, c + d], [lo, c]]
        ring = [[((x + 180) % 360) - 180, y] for x, y in ring]
        body["no_fly_zones"] = [{"id": "z", "polygon": {"type": "Polygon", "coordinates": [ring]}}]
    return body


def sweep_cases(unusual):
    """The unusual layouts, then lat/lon ones at the poles and across the antimeridian, each
    without and with a zone (and a 20% reserve)."""
    cases = dict(unusual)
    for lat, lon in (
        (89.95, 0.0),
        (-89.95, 30.0),
        (70.0, 179.995),
        (-40.0, -179.995),
        (0.0, 180.0),
    ):
        for zone in (False, True):
            cases[f"geo {lat},{lon} zone={zone}"] = geo(
                lat, lon, zone=zone, reserve=20 if zone else 0
            )
    return cases
