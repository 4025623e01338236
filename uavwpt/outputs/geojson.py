"""A plan as a GeoJSON FeatureCollection (RFC 7946: WGS84, positions [lon, lat]).

Depots, hover points and IoTDs are Points, each route a LineString from its depot through
its steps (hover points, and the bends round no-fly zones) and back, each no-fly zone a
Polygon or MultiPolygon; `properties.kind` says which, and carries the plan's figures.
A plan whose steps carry airspeeds gives each route its legs' `airspeeds_mps`.
An unassigned IoTD without a position has a null geometry (RFC 7946, 3.2). A route or
zone across the antimeridian is cut there (a MultiLineString, a MultiPolygon: 3.1.9); the
collection's `bbox` then has west > east (5.2), or spans -180..180 when a route goes
round a pole.
"""

from __future__ import annotations

import math
from typing import Literal

from geojson_pydantic import (
    Feature,
    FeatureCollection,
    LineString,
    MultiLineString,
    MultiPolygon,
    Point,
    Polygon,
)
from geojson_pydantic.geometries import Geometry
from pydantic import BaseModel, Field

from ..schema.plan import EnergyParts, Plan, RouteOut
from ..schema.reasons import ReasonCode
from ..schema.request import Id
from .antimeridian import bbox, cut_at_antimeridian, cut_polygon
from .lonlat import lonlat
from .zone_features import zone_polygons


class DepotProperties(BaseModel):
    kind: Literal["depot"] = "depot"
    id: Id


class HoverPointProperties(BaseModel):
    kind: Literal["hover_point"] = "hover_point"
    id: Id
    uav_type: str | None
    iotd_ids: list[Id]
    data_mb: float
    charge_s: float
    collect_s: float
    energy_j: float


class IotdProperties(BaseModel):
    kind: Literal["iotd"] = "iotd"
    id: Id
    hover_point_id: Id | None = Field(
        description="the hover point serving it; for an unassigned IoTD, the one left out with it"
    )
    charge_s: float | None = None
    collect_s: float | None = None
    harvested_j: float | None = None
    code: ReasonCode | None = Field(None, description="unassigned: why, as a stable code")
    reason: str | None = None


class RouteProperties(BaseModel):
    kind: Literal["route"] = "route"
    uav: int
    uav_type: str
    depot: Id
    hover_point_ids: list[Id]
    length_m: float
    duration_s: float
    energy_j: EnergyParts = Field(description="flight, hover, transfer and total, J")
    battery_used: float
    data_mb: float
    airframe: str | None = Field(None, description="the drone flying it")
    sortie: int | None = Field(None, description="its place among the airframe's sorties")
    start_s: float | None = Field(None, description="take-off, s from the mission's start")
    airspeeds_mps: list[float | None] | None = Field(
        None,
        exclude_if=lambda v: v is None,
        description="each leg's airspeed, m/s, in the order of the line's steps (the leg "
        "that leaves each step; null where unknown); only when the plan's steps carry "
        "airspeeds",
    )


class ZoneProperties(BaseModel):
    kind: Literal["no_fly_zone"] = "no_fly_zone"
    id: int | str
    floor_m: float
    ceiling_m: float | None = Field(description="none: unlimited")
    applies: bool = Field(
        description="whether the routes avoid it (it applies to a UAV type of the fleet)"
    )


Properties = (
    DepotProperties | HoverPointProperties | IotdProperties | RouteProperties | ZoneProperties
)
PlanGeometry = Point | LineString | MultiLineString | Polygon | MultiPolygon
PlanFeature = Feature[PlanGeometry, Properties]
PlanFeatureCollection = FeatureCollection[PlanFeature]


def _point(lon_lat: tuple[float, float]) -> Point:
    return Point(type="Point", coordinates=lon_lat)


def _line(positions: list[tuple[float, float]]) -> LineString | MultiLineString | None:
    """A LineString, or a MultiLineString when it crosses the antimeridian; None for less
    than two positions."""
    parts = cut_at_antimeridian(positions) if len(positions) > 1 else []
    if len(parts) > 1:
        return MultiLineString(type="MultiLineString", coordinates=parts)
    return LineString(type="LineString", coordinates=parts[0]) if parts else None


def has_airspeeds(plan: Plan) -> bool:
    """Whether a step of the plan carries an airspeed (a plan made in wind or with a power
    curve)."""
    return any(s.airspeed_mps is not None for r in plan.routes for s in r.steps)


def leg_airspeeds(route: RouteOut) -> list[float | None]:
    """The airspeed of each leg between consecutive steps (the one its first step
    carries), None where unknown or not finite."""
    out: list[float | None] = []
    for step in route.steps[:-1]:
        v = step.airspeed_mps
        out.append(v if v is not None and math.isfinite(v) else None)
    return out


def _route(route: RouteOut, i: int, airspeeds: bool) -> PlanFeature:
    """Through every step in order: start, hovers, vias (bends round zones), end."""
    line = [lonlat(step, f"routes.{i}.steps.{j}") for j, step in enumerate(route.steps)]
    props = RouteProperties(
        uav=route.uav,
        uav_type=route.uav_type,
        depot=route.depot,
        hover_point_ids=route.hover_point_ids,
        length_m=route.length_m,
        duration_s=route.duration_s,
        energy_j=route.energy_j,
        battery_used=route.battery_used,
        data_mb=route.data_mb,
        airframe=route.airframe,
        sortie=route.sortie,
        start_s=route.steps[0].arrival_s if route.steps else None,
        airspeeds_mps=leg_airspeeds(route) if airspeeds else None,
    )
    return PlanFeature(
        type="Feature", id=f"route/{route.uav}", geometry=_line(line), properties=props
    )


def _zone(plan: Plan, i: int) -> PlanFeature:
    """Zone i as a Polygon, or a MultiPolygon (given so, or cut at the antimeridian)."""
    assert plan.airspace is not None
    zone = plan.airspace.zones[i]
    polys = [part for poly in zone_polygons(plan, i) for part in cut_polygon(poly)]
    geometry: Polygon | MultiPolygon = (
        Polygon(type="Polygon", coordinates=polys[0])
        if len(polys) == 1
        else MultiPolygon(type="MultiPolygon", coordinates=polys)
    )
    props = ZoneProperties(
        id=zone.id, floor_m=zone.floor_m, ceiling_m=zone.ceiling_m, applies=zone.applies
    )
    return PlanFeature(
        type="Feature", id=f"no_fly_zone/{zone.id}", geometry=geometry, properties=props
    )


def _lines_of(geometry: Geometry | None) -> list:
    """The geometry's positions as lines (a Point: a line of one; rings are lines), for
    the bbox."""
    if geometry is None:
        return []
    coords = geometry.model_dump()["coordinates"]
    if geometry.type == "Point":
        return [[coords]]
    if geometry.type == "LineString":
        return [coords]
    if geometry.type == "MultiPolygon":
        return [ring for poly in coords for ring in poly]
    return coords  # MultiLineString: its lines; Polygon: its rings


def plan_feature_collection(plan: Plan) -> PlanFeatureCollection:
    """The plan's depots, hover points, IoTDs, routes and no-fly zones as features, with
    their bbox; NotGeographic when the plan has no lat/lon."""
    features = [
        PlanFeature(
            type="Feature",
            id=f"depot/{d.id}",
            geometry=_point(lonlat(d, f"depots.{i}")),
            properties=DepotProperties(id=d.id),
        )
        for i, d in enumerate(plan.depots)
    ]
    features += [
        PlanFeature(
            type="Feature",
            id=f"hover_point/{h.id}",
            geometry=_point(lonlat(h, f"hover_points.{i}")),
            properties=HoverPointProperties(
                id=h.id,
                uav_type=h.uav_type,
                iotd_ids=h.iotd_ids,
                data_mb=h.data_mb,
                charge_s=h.charge_s,
                collect_s=h.collect_s,
                energy_j=h.energy_j,
            ),
        )
        for i, h in enumerate(plan.hover_points)
    ]
    features += [
        PlanFeature(
            type="Feature",
            id=f"iotd/{a.iotd_id}",
            geometry=_point(lonlat(a, f"allocations.{i}")),
            properties=IotdProperties(
                id=a.iotd_id,
                hover_point_id=a.hover_point_id,
                charge_s=a.charge_s,
                collect_s=a.collect_s,
                harvested_j=a.harvested_j,
            ),
        )
        for i, a in enumerate(plan.allocations)
    ]
    features += [
        PlanFeature(
            type="Feature",
            id=f"iotd/{u.id}",
            geometry=_point(lonlat(u, f"unassigned.{i}"))
            if u.x is not None or u.lat is not None
            else None,
            properties=IotdProperties(
                id=u.id, hover_point_id=u.hover_point_id, code=u.code, reason=u.reason
            ),
        )
        for i, u in enumerate(plan.unassigned)
    ]
    airspeeds = has_airspeeds(plan)
    features += [_route(r, i, airspeeds) for i, r in enumerate(plan.routes)]
    zones = plan.airspace.zones if plan.airspace is not None else []
    features += [_zone(plan, i) for i in range(len(zones))]
    out = PlanFeatureCollection(type="FeatureCollection", features=features)
    # set after validation: geojson-pydantic warns on a bbox across the antimeridian
    box = bbox([line for f in features for line in _lines_of(f.geometry)])
    out.bbox = None if box is None else (box[0], box[1], box[2], box[3])
    return out
