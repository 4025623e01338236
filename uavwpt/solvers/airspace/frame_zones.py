"""No-fly zones as the planner takes them: shapely polygons in the planning frame's metres,
projected and checked from the request's (`schema.zones`): closed, simple rings, or a
`ZoneError` naming the zone."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon
from shapely.validation import explain_validity

from ...schema.zones import NoFlyZone, Ring, ZoneId, polygons_of


class ZoneError(ValueError):
    """A zone that cannot be projected: where the request gives it (`loc`) and why."""

    def __init__(self, loc: str, msg: str) -> None:
        self.loc = loc
        self.msg = msg
        super().__init__(f"{loc}: {msg}")


@dataclass(frozen=True)
class Zone:
    """A zone in the planning frame: `shape` in metres, with its band."""

    id: ZoneId
    shape: MultiPolygon
    floor_m: float
    ceiling_m: float | None
    loc: str  # where the request gave it, for errors

    def applies_at(self, altitude_m: float) -> bool:
        top = math.inf if self.ceiling_m is None else self.ceiling_m
        return self.floor_m <= altitude_m <= top


def _ring_error(ring: Ring) -> str | None:
    if len(ring) < 4:
        return f"a ring needs at least 4 positions (the first repeated last), it has {len(ring)}"
    if ring[0][:2] != ring[-1][:2]:
        return "a ring is not closed: its last position must repeat its first"
    return None


DEGREES_PER_EDGE = 0.01  # lat/lon edges cut to this before projecting (see below)


def project_zones(
    zones: list[NoFlyZone], to_xy: Any, geographic: bool, loc: str = "no_fly_zones"
) -> list[Zone]:
    """Zones in the planning frame. to_xy(a, b) -> (x, y) maps a position's first two
    numbers (lon, lat or x, y) to metres. Each ring is checked as given (closed, simple:
    else ZoneError, naming the zone). A lat/lon ring's longitudes are
    first taken the short way round from its first vertex (a ring across the antimeridian
    stays whole) and its edges cut to DEGREES_PER_EDGE, so that an edge straight in lon/lat
    (RFC 7946's and the autopilots' fences') stays within centimetres of its projection:
    a 7.9 km edge at 45 N projected as one chord is 1.2 m off. Degenerate edges the
    projection makes (a ring closed along a pole) are mended."""
    out = []
    seen: set = set()
    for i, zone in enumerate(zones):
        where = f"{loc}.{i}.polygon"
        if zone.id in seen:
            raise ZoneError(f"{loc}.{i}.id", f"zone id {zone.id!r} given twice")
        seen.add(zone.id)
        parts = []
        for poly in polygons_of(zone.polygon):
            for ring in poly:
                bad = _ring_error(ring)
                if bad:
                    raise ZoneError(where, f"zone {zone.id!r}: {bad}")
            rings = [np.asarray([p[:2] for p in ring], dtype=float) for ring in poly]
            if geographic and any((np.abs(np.diff(r[:, 0])) > 180).any() for r in rings):
                rings = [_unwrapped(r, rings[0][0, 0]) for r in rings]
            given = Polygon(rings[0], rings[1:])
            if given.is_valid:
                if geographic:
                    given = shapely.segmentize(given, DEGREES_PER_EDGE)
                parts += _projected(given, to_xy)
                continue
            # a ring round a pole along a parallel has no area in lon/lat: as projected
            around = _projected(given, to_xy) if geographic else []
            if not around:
                raise ZoneError(
                    where,
                    f"zone {zone.id!r}: not a valid polygon "
                    f"({explain_validity(given)}); rings must not cross "
                    "themselves or each other",
                )
            parts += around
        # the parts' union: a zone cut at the antimeridian (RFC 7946 3.1.9) is whole again
        shape = shapely.union_all(parts) if parts else Polygon()
        shape = MultiPolygon(
            [
                g
                for g in getattr(shape, "geoms", [shape])
                if isinstance(g, Polygon) and not g.is_empty
            ]
        )
        if shape.area <= 0:
            raise ZoneError(where, f"zone {zone.id!r}: encloses no area")
        out.append(Zone(zone.id, shape, zone.floor_m, zone.ceiling_m, f"{loc}.{i}"))
    return out


def _unwrapped(ring: np.ndarray, ref_lon: float) -> np.ndarray:
    out = ring.copy()
    out[:, 0] = ref_lon + (ring[:, 0] - ref_lon + 180.0) % 360.0 - 180.0
    return out


def _projected(given: Polygon, to_xy: Any) -> list[Polygon]:
    """The polygon's rings through to_xy; mended where the projection made them degenerate
    (repeated points, a spike along a pole)."""
    rings = []
    for ring in [given.exterior, *given.interiors]:
        c = np.asarray(ring.coords, dtype=float)
        x, y = to_xy(c[:, 0], c[:, 1])
        rings.append(np.column_stack([x, y]))
    poly = Polygon(rings[0], rings[1:])
    if poly.is_valid:
        return [poly]
    fixed = shapely.make_valid(shapely.remove_repeated_points(poly, 1e-6))
    return [g for g in getattr(fixed, "geoms", [fixed]) if isinstance(g, Polygon) and g.area > 0]
