"""A plan's no-fly zones in WGS84 lon/lat, for the formats that draw or fence them."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..schema.plan import Plan
from ..solvers.geo.frame import LocalFrame
from .lonlat import NotGeographic

Rings = list[list[list[float]]]  # a polygon: its exterior, then its holes; [lon, lat]


def _frame(plan: Plan, loc: str) -> LocalFrame:
    origin = plan.summary.frame.origin
    if (
        plan.summary.frame.kind != "aeqd"
        or origin is None
        or origin.lat is None
        or origin.lon is None
    ):
        raise NotGeographic(loc)
    return LocalFrame(origin.lat, origin.lon)


def zone_polygons(plan: Plan, i: int) -> list[Rings]:
    """Zone i of the plan as polygons of [lon, lat] rings: the given polygon of a lat/lon
    request, the frame's metres (`xy`) converted of a metre request with origin;
    NotGeographic for a plan without lat/lon."""
    assert plan.airspace is not None
    zone, loc = plan.airspace.zones[i], f"airspace.zones.{i}"
    frame = _frame(plan, loc)
    if plan.airspace.given_in == "lonlat":
        coords: Any = zone.polygon.coordinates  # a Polygon's rings or a MultiPolygon's
        polys = [coords] if zone.polygon.type == "Polygon" else coords
        return [[[[float(p[0]), float(p[1])] for p in ring] for ring in poly] for poly in polys]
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
