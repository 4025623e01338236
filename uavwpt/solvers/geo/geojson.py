"""A plan as a GeoJSON FeatureCollection (RFC 7946: WGS84, positions [lon, lat]).

Depots, hover points and IoTDs are Points, each route a LineString from its depot through
its hover points and back; `properties.kind` says which, and carries the plan's figures.
An unassigned IoTD without a position has a null geometry (RFC 7946, 3.2).
"""

from __future__ import annotations

from typing import Literal

from geojson_pydantic import Feature, FeatureCollection, LineString, Point
from pydantic import BaseModel, Field

from ..layout import Id
from ..plan import EnergyParts, Plan, RouteOut
from ..reasons import ReasonCode
from .lonlat import lonlat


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
    hover_point_id: Id | None = Field(description="the hover point serving it; for an "
                                      "unassigned IoTD, the one left out with it")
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


Properties = DepotProperties | HoverPointProperties | IotdProperties | RouteProperties
PlanFeature = Feature[Point | LineString, Properties]
PlanFeatureCollection = FeatureCollection[PlanFeature]


def _point(lon_lat: tuple[float, float]) -> Point:
    return Point(type="Point", coordinates=lon_lat)


def _route(route: RouteOut, i: int) -> PlanFeature:
    line = [lonlat(step, f"routes.{i}.steps.{j}") for j, step in enumerate(route.steps)]
    props = RouteProperties(uav=route.uav, uav_type=route.uav_type, depot=route.depot,
                            hover_point_ids=route.hover_point_ids, length_m=route.length_m,
                            duration_s=route.duration_s, energy_j=route.energy_j,
                            battery_used=route.battery_used, data_mb=route.data_mb)
    geometry = LineString(type="LineString", coordinates=line) if len(line) > 1 else None
    return PlanFeature(type="Feature", id=f"route/{route.uav}", geometry=geometry,
                       properties=props)


def plan_feature_collection(plan: Plan) -> PlanFeatureCollection:
    """The plan's depots, hover points, IoTDs and routes as features; NotGeographic when
    the plan has no lat/lon."""
    features = [PlanFeature(type="Feature", id=f"depot/{d.id}",
                            geometry=_point(lonlat(d, f"depots.{i}")),
                            properties=DepotProperties(id=d.id))
                for i, d in enumerate(plan.depots)]
    features += [PlanFeature(type="Feature", id=f"hover_point/{h.id}",
                             geometry=_point(lonlat(h, f"hover_points.{i}")),
                             properties=HoverPointProperties(
                                 id=h.id, uav_type=h.uav_type, iotd_ids=h.iotd_ids,
                                 data_mb=h.data_mb, charge_s=h.charge_s,
                                 collect_s=h.collect_s, energy_j=h.energy_j))
                 for i, h in enumerate(plan.hover_points)]
    features += [PlanFeature(type="Feature", id=f"iotd/{a.iotd_id}",
                             geometry=_point(lonlat(a, f"allocations.{i}")),
                             properties=IotdProperties(
                                 id=a.iotd_id, hover_point_id=a.hover_point_id,
                                 charge_s=a.charge_s, collect_s=a.collect_s,
                                 harvested_j=a.harvested_j))
                 for i, a in enumerate(plan.allocations)]
    features += [PlanFeature(type="Feature", id=f"iotd/{u.id}",
                             geometry=_point(lonlat(u, f"unassigned.{i}"))
                             if u.x is not None or u.lat is not None else None,
                             properties=IotdProperties(id=u.id, hover_point_id=u.hover_point_id,
                                                       code=u.code, reason=u.reason))
                 for i, u in enumerate(plan.unassigned)]
    features += [_route(r, i) for i, r in enumerate(plan.routes)]
    return PlanFeatureCollection(type="FeatureCollection", features=features)
