"""No-fly zones as the request gives them, and as the planner takes them: shapely polygons
in the planning frame's metres.

A zone is a GeoJSON Polygon or MultiPolygon geometry (RFC 7946: `[lon, lat]` positions in
a lat/lon request; the same shape with `[x, y]` metres in a metre request), holes allowed,
with the altitude band it applies in. `no_fly_zones` is a list of such zones or a GeoJSON
FeatureCollection of them (properties `id`, `floor_m`, `ceiling_m`), the form zones are
published in. The schema only checks shapes and numbers; `project_zones` checks the
geometry (closed, simple rings) and raises `InvalidLayout` with code `invalid_zone`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
import shapely
from pydantic import BaseModel, ConfigDict, Field, model_validator
from shapely.geometry import MultiPolygon, Polygon
from shapely.validation import explain_validity

DEFAULT_MARGIN_M = 10.0
COORD_LIMIT = 1e7  # as the points': |x|, |y| at most 10 000 km
Coordinate = Annotated[float, Field(ge=-COORD_LIMIT, le=COORD_LIMIT, allow_inf_nan=False,
                                    strict=True)]
Position = Annotated[list[Coordinate], Field(min_length=2, max_length=3)]
Ring = list[Position]
ZoneId = int | Annotated[str, Field(max_length=200)]


class PolygonGeometry(BaseModel):
    model_config = ConfigDict(extra="ignore")
    type: Literal["Polygon"]
    coordinates: Annotated[list[Ring], Field(min_length=1)]


class MultiPolygonGeometry(BaseModel):
    model_config = ConfigDict(extra="ignore")
    type: Literal["MultiPolygon"]
    coordinates: Annotated[list[Annotated[list[Ring], Field(min_length=1)]],
                           Field(min_length=1)]


ZoneGeometry = Annotated[PolygonGeometry | MultiPolygonGeometry, Field(discriminator="type")]


class NoFlyZone(BaseModel):
    """Airspace no route may enter, for UAV types whose altitude lies in [floor_m,
    ceiling_m]."""

    model_config = ConfigDict(extra="forbid")
    id: ZoneId
    polygon: ZoneGeometry = Field(description="GeoJSON Polygon or MultiPolygon: [lon, lat] "
                                  "in a lat/lon request, [x, y] metres in a metre request")
    floor_m: float = Field(0.0, ge=0, le=1e5, allow_inf_nan=False, strict=True)
    ceiling_m: float | None = Field(None, ge=0, le=1e5, allow_inf_nan=False, strict=True,
                                    description="none: unlimited")

    @model_validator(mode="after")
    def _band(self) -> NoFlyZone:
        if self.ceiling_m is not None and self.ceiling_m < self.floor_m:
            raise ValueError(f"ceiling_m {self.ceiling_m} is below floor_m {self.floor_m}")
        return self

class ZoneProperties(BaseModel):
    id: ZoneId | None = None
    floor_m: float | None = Field(None, ge=0, le=1e5)
    ceiling_m: float | None = Field(None, ge=0, le=1e5)


class ZoneFeature(BaseModel):
    type: Literal["Feature"]
    id: ZoneId | None = None
    geometry: ZoneGeometry
    properties: ZoneProperties | None = None


class ZoneFeatureCollection(BaseModel):
    """The schema of `no_fly_zones` given as GeoJSON (read by `features_as_zones`)."""

    type: Literal["FeatureCollection"]
    features: list[ZoneFeature]


def features_as_zones(value: Any) -> Any:
    """A GeoJSON FeatureCollection of Polygon / MultiPolygon features as the list of zones
    it stands for (properties id, floor_m, ceiling_m; a feature without an id is
    `zone-<index>`); anything else is left to the schema. Errors then name
    no_fly_zones.<feature index>."""
    if not isinstance(value, dict) or value.get("type") != "FeatureCollection":
        return value
    features = value.get("features")
    if not isinstance(features, list):
        raise ValueError("a FeatureCollection needs a list of features")
    out = []
    for i, f in enumerate(features):
        if not isinstance(f, dict) or f.get("type") != "Feature":
            raise ValueError(f"features.{i}: not a GeoJSON Feature")
        props = f.get("properties") or {}
        if not isinstance(props, dict):
            raise ValueError(f"features.{i}.properties: not an object")
        zid = props.get("id")
        zid = f.get("id") if zid is None else zid
        zone = {"id": zid if zid is not None else f"zone-{i}", "polygon": f.get("geometry")}
        zone |= {k: props[k] for k in ("floor_m", "ceiling_m") if props.get(k) is not None}
        out.append(zone)
    return out


class AirspaceOptions(BaseModel):
    model_config = ConfigDict(extra="forbid")
    margin_m: float = Field(DEFAULT_MARGIN_M, ge=0, le=10_000, allow_inf_nan=False,
                            strict=True, description="the distance every leg and hover "
                            "point keeps from a no-fly zone")


def zone_list(zones: list[NoFlyZone] | None) -> list[NoFlyZone]:
    return list(zones or [])


def polygons_of(geometry: PolygonGeometry | MultiPolygonGeometry) -> list[list[Ring]]:
    return [geometry.coordinates] if isinstance(geometry, PolygonGeometry) else \
        geometry.coordinates


def vertex_count(zone: NoFlyZone) -> int:
    return sum(len(ring) for poly in polygons_of(zone.polygon) for ring in poly)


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


def project_zones(zones: list[NoFlyZone], to_xy: Any, geographic: bool,
                  loc: str = "no_fly_zones") -> list[Zone]:
    """Zones in the planning frame. to_xy(a, b) -> (x, y) maps a position's first two
    numbers (lon, lat or x, y) to metres. Each ring is checked as given (closed, simple:
    else InvalidLayout `invalid_zone`, naming the zone). A lat/lon ring's longitudes are
    first taken the short way round from its first vertex (a ring across the antimeridian
    stays whole) and its edges cut to DEGREES_PER_EDGE, so that an edge straight in lon/lat
    (RFC 7946's and the autopilots' fences') stays within centimetres of its projection:
    a 7.9 km edge at 45 N projected as one chord is 1.2 m off. Degenerate edges the
    projection makes (a ring closed along a pole) are mended."""
    from ..layout import InvalidLayout

    out = []
    seen: set = set()
    for i, zone in enumerate(zones):
        where = f"{loc}.{i}.polygon"
        if zone.id in seen:
            raise InvalidLayout.one(f"{loc}.{i}.id", f"zone id {zone.id!r} given twice",
                                    "invalid_zone")
        seen.add(zone.id)
        parts = []
        for poly in polygons_of(zone.polygon):
            for ring in poly:
                bad = _ring_error(ring)
                if bad:
                    raise InvalidLayout.one(where, f"zone {zone.id!r}: {bad}", "invalid_zone")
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
                raise InvalidLayout.one(where, f"zone {zone.id!r}: not a valid polygon "
                                        f"({explain_validity(given)}); rings must not cross "
                                        "themselves or each other", "invalid_zone")
            parts += around
        # the parts' union: a zone cut at the antimeridian (RFC 7946 3.1.9) is whole again
        shape = shapely.union_all(parts) if parts else Polygon()
        shape = MultiPolygon([g for g in getattr(shape, "geoms", [shape])
                              if isinstance(g, Polygon) and not g.is_empty])
        if shape.area <= 0:
            raise InvalidLayout.one(where, f"zone {zone.id!r}: encloses no area",
                                    "invalid_zone")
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
    return [g for g in getattr(fixed, "geoms", [fixed])
            if isinstance(g, Polygon) and g.area > 0]
