"""No-fly zones as the request gives them (the planner's shapely polygons in the planning
frame's metres are `solvers.airspace.frame_zones`).

A zone is a GeoJSON Polygon or MultiPolygon geometry (RFC 7946: `[lon, lat]` positions in
a lat/lon request; the same shape with `[x, y]` metres in a metre request), holes allowed,
with the altitude band it applies in. `no_fly_zones` is a list of such zones or a GeoJSON
FeatureCollection of them (properties `id`, `floor_m`, `ceiling_m`), the form zones are
published in. The schema only checks shapes and numbers; the planner's `project_zones`
checks the geometry (closed, simple rings) and raises `InvalidInput`, code `invalid_zone`.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

DEFAULT_MARGIN_M = 10.0
COORD_LIMIT = 1e7  # as the points': |x|, |y| at most 10 000 km
Coordinate = Annotated[
    float, Field(ge=-COORD_LIMIT, le=COORD_LIMIT, allow_inf_nan=False, strict=True)
]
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
    coordinates: Annotated[list[Annotated[list[Ring], Field(min_length=1)]], Field(min_length=1)]


ZoneGeometry = Annotated[PolygonGeometry | MultiPolygonGeometry, Field(discriminator="type")]


class NoFlyZone(BaseModel):
    """Airspace no route may enter, for UAV types whose altitude lies in [floor_m,
    ceiling_m]."""

    model_config = ConfigDict(extra="forbid")
    id: ZoneId
    polygon: ZoneGeometry = Field(
        description="GeoJSON Polygon or MultiPolygon: [lon, lat] "
        "in a lat/lon request, [x, y] metres in a metre request"
    )
    floor_m: float = Field(0.0, ge=0, le=1e5, allow_inf_nan=False, strict=True)
    ceiling_m: float | None = Field(
        None, ge=0, le=1e5, allow_inf_nan=False, strict=True, description="none: unlimited"
    )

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
    margin_m: float = Field(
        DEFAULT_MARGIN_M,
        ge=0,
        le=10_000,
        allow_inf_nan=False,
        strict=True,
        description="the distance every leg and hover point keeps from a no-fly zone",
    )


def zone_list(zones: list[NoFlyZone] | None) -> list[NoFlyZone]:
    return list(zones or [])


def polygons_of(geometry: PolygonGeometry | MultiPolygonGeometry) -> list[list[Ring]]:
    return [geometry.coordinates] if isinstance(geometry, PolygonGeometry) else geometry.coordinates


def vertex_count(zone: NoFlyZone) -> int:
    return sum(len(ring) for poly in polygons_of(zone.polygon) for ring in poly)
