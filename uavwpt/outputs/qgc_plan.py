"""QGroundControl's `.plan` file (its developer guide, "Plan File Format"), as pydantic
models: a mission of SimpleItems, a geofence of exclusion polygons and no rally points.
(Versions are plain integers: a client generated from the OpenAPI document mis-writes
integer consts.)"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, Field


class QgcSimpleItem(BaseModel):
    """A mission item without a position (e.g. return to launch)."""

    type: Literal["SimpleItem"] = "SimpleItem"
    command: int = Field(description="MAV_CMD")
    frame: int = Field(description="MAV_FRAME")
    params: list[float | None] = Field(
        min_length=7,
        max_length=7,
        description="param1..7; null is NaN (e.g. yaw: the autopilot's own)",
    )
    autoContinue: bool = True
    doJumpId: int = Field(description="1, 2, ... in mission order")


class QgcPositionItem(QgcSimpleItem):
    """A mission item at a position: params 5..7 are lat, lon, altitude."""

    AMSLAltAboveTerrain: None = None
    Altitude: float = Field(description="above home (AltitudeMode 1)")
    AltitudeMode: int = Field(1, description="1: relative to home")


class QgcMission(BaseModel):
    version: int = 2
    firmwareType: int = Field(description="MAV_AUTOPILOT")
    vehicleType: int = Field(description="MAV_TYPE")
    globalPlanAltitudeMode: int = Field(1, description="1: relative to home")
    cruiseSpeed: float = Field(description="m/s, QGC's time estimates")
    hoverSpeed: float = Field(description="m/s, QGC's time estimates")
    plannedHomePosition: list[float] = Field(
        min_length=3, max_length=3, description="[lat, lon, altitude AMSL]"
    )
    items: list[QgcPositionItem | QgcSimpleItem]


class QgcFencePolygon(BaseModel):
    """A fence polygon: its vertices [lat, lon] (QGC's order), the ring not closed."""

    inclusion: bool = Field(False, description="false: the vehicle must stay out of it")
    polygon: list[list[float]] = Field(min_length=3, description="[lat, lon] vertices")
    version: int = 1


class QgcFence(BaseModel):
    version: int = 2
    polygons: list[QgcFencePolygon] = []
    circles: list[dict] = []


class QgcRallyPoints(BaseModel):
    version: int = 2
    points: list[list[float]] = []


class QgcPlan(BaseModel):
    """A QGroundControl .plan file."""

    fileType: Literal["Plan"] = "Plan"
    version: int = 1
    groundStation: str = "QGroundControl"
    mission: QgcMission
    geoFence: QgcFence = QgcFence()
    rallyPoints: QgcRallyPoints = QgcRallyPoints()
