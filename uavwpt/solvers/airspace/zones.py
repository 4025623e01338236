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
Coordinate = Annotated[float, Field(allow_inf_nan=False, strict=True)]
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

    def applies_at(self, altitude_m: float) -> bool:
        top = math.inf if self.ceiling_m is None else self.ceiling_m
        return self.floor_m <= altitude_m <= top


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
        zid = props.get("id", f.get("id"))
        zone = {"id": zid if zid is not None else f"zone-{i}", "polygon": f.get("geometry")}
        zone |= {k: props[k] for k in ("floor_m", "ceiling_m") if k in props}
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


def project_zones(zones: list[NoFlyZone], to_xy: Any, loc: str = "no_fly_zones"
                  ) -> list[Zone]:
    """Zones in the planning frame. to_xy(a, b) -> (x, y) maps a position's first two
    numbers (lon, lat or x, y) to metres. Raises InvalidLayout (invalid_zone) for an
    unclosed or self-intersecting ring, naming the zone."""
    from ..layout import InvalidLayout

    out = []
    for i, zone in enumerate(zones):
        where = f"{loc}.{i}.polygon"
        parts = []
        for poly in polygons_of(zone.polygon):
            rings = []
            for ring in poly:
                bad = _ring_error(ring)
                if bad:
                    raise InvalidLayout.one(where, f"zone {zone.id!r}: {bad}", "invalid_zone")
                arr = np.asarray([p[:2] for p in ring], dtype=float)
                x, y = to_xy(arr[:, 0], arr[:, 1])
                rings.append(np.column_stack([x, y]))
            part = Polygon(rings[0], rings[1:])
            if not part.is_valid:
                raise InvalidLayout.one(where, f"zone {zone.id!r}: not a valid polygon "
                                        f"({explain_validity(part)}); rings must not cross "
                                        "themselves or each other", "invalid_zone")
            parts.append(part)
        # the parts' union: a zone cut at the antimeridian (RFC 7946 3.1.9) is whole again
        shape = shapely.union_all(parts)
        shape = shape if isinstance(shape, MultiPolygon) else MultiPolygon(
            [g for g in getattr(shape, "geoms", [shape]) if isinstance(g, Polygon)])
        if shape.area <= 0:
            raise InvalidLayout.one(where, f"zone {zone.id!r}: encloses no area",
                                    "invalid_zone")
        out.append(Zone(zone.id, shape, zone.floor_m, zone.ceiling_m, f"{loc}.{i}"))
    return out


def merged(zones: list[Zone]) -> shapely.Geometry:
    """The union of the zones' shapes (empty without zones)."""
    return shapely.union_all([z.shape for z in zones]) if zones else Polygon()
