"""A plan's no-fly zones in WGS84 lon/lat, for the formats that draw or fence them."""

from __future__ import annotations

import math

import numpy as np

from ..plan import Plan, ZoneOut
from .frame import LocalFrame
from .lonlat import NotGeographic

Rings = list[list[list[float]]]  # a polygon: its exterior, then its holes; [lon, lat]


def _bounds(rings: list) -> tuple[float, float, float, float]:
    xs = [float(p[0]) for ring in rings for p in ring]
    ys = [float(p[1]) for ring in rings for p in ring]
    return min(xs), min(ys), max(xs), max(ys)


def given_in_metres(zone: ZoneOut) -> bool:
    """Whether the zone's given polygon is in metres: its bounds are those of `xy` (the
    frame's shape of it), as they are when a metre request gives it; a lat/lon polygon's
    degrees are not its metres."""
    coords = zone.polygon["coordinates"]
    polys = [coords] if zone.polygon["type"] == "Polygon" else coords
    given = _bounds([ring for poly in polys for ring in poly])
    shape = _bounds([ring for poly in zone.xy for ring in poly])
    return all(math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-6)
               for a, b in zip(given, shape, strict=True))


def _frame(plan: Plan, loc: str) -> LocalFrame:
    origin = plan.summary.frame.origin
    if plan.summary.frame.kind != "aeqd" or origin is None or origin.lat is None \
            or origin.lon is None:
        raise NotGeographic(loc)
    return LocalFrame(origin.lat, origin.lon)


def zone_polygons(plan: Plan, i: int) -> list[Rings]:
    """Zone i of the plan as polygons of [lon, lat] rings: the given polygon of a lat/lon
    request, the frame's metres (`xy`) converted of a metre request with origin;
    NotGeographic for a plan without lat/lon."""
    assert plan.airspace is not None
    zone, loc = plan.airspace.zones[i], f"airspace.zones.{i}"
    frame = _frame(plan, loc)
    if not given_in_metres(zone):
        coords = zone.polygon["coordinates"]
        polys = [coords] if zone.polygon["type"] == "Polygon" else coords
        return [[[[float(p[0]), float(p[1])] for p in ring] for ring in poly]
                for poly in polys]
    out = []
    for poly in zone.xy:
        rings = []
        for ring in poly:
            xy = np.asarray(ring, float)
            lat, lon = frame.to_latlon(xy[:, 0], xy[:, 1])
            rings.append([[float(a), float(b)] for a, b in zip(lon, lat, strict=True)])
        out.append(rings)
    return out


def applying_zones(plan: Plan) -> list[int]:
    """The indexes of the zones the plan's legs avoid (they apply to a UAV type of it)."""
    zones = plan.airspace.zones if plan.airspace is not None else []
    return [i for i, z in enumerate(zones) if z.applies]
