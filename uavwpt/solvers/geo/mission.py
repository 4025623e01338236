"""One route of a plan as a MAVLink mission: a `QGC WPL 110` waypoint file, or a
QGroundControl `.plan`.

The mission: home at the route's depot, take off to the hover altitude, one waypoint per
hover point in visiting order holding for its charge and collect time (its step's
departure - arrival), then return to launch. Altitudes are relative to home. Yaw is left
to the autopilot: NaN (null) in the .plan as QGC writes it, 0 in the WPL file, which some
readers cannot parse NaN in and ArduPilot ignores for waypoints.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from pymavlink.dialects.v20 import common as mavlink

from ..layout import FieldError, InvalidLayout
from ..plan import Plan, RouteOut
from .lonlat import lonlat
from .qgc_plan import QgcMission, QgcPlan, QgcPositionItem, QgcSimpleItem


class UnknownRoute(InvalidLayout):
    """No route of the plan is flown by this UAV."""

    title = "No such route"

    def __init__(self, uav: int, known: list[int]) -> None:
        flown = ", ".join(map(str, known)) or "none"
        super().__init__([FieldError(loc="uav", msg=f"no route is flown by uav {uav}; the "
                                     f"plan's uavs: {flown}")], code="unknown_route")


@dataclass(frozen=True)
class Item:
    """A mission item after home: param1 (hold time), then the position if it has one."""

    command: int
    frame: int
    param1: float = 0.0
    lat: float | None = None
    lon: float | None = None
    alt: float = 0.0


@dataclass(frozen=True)
class Mission:
    home_lat: float
    home_lon: float
    items: list[Item]
    speed_mps: float | None  # length / flight time, None when the route does not say


def _finite(value: float, loc: str) -> float:
    if not math.isfinite(value):
        raise InvalidLayout.one(loc, "not a finite number")
    return value


def route_of(plan: Plan, uav: int) -> tuple[int, RouteOut]:
    """The route flown by `uav`, with its index; UnknownRoute if none is."""
    for i, route in enumerate(plan.routes):
        if route.uav == uav:
            return i, route
    raise UnknownRoute(uav, [r.uav for r in plan.routes])


def mission_of(plan: Plan, uav: int) -> Mission:
    """The mission of `uav`'s route (UnknownRoute, NotGeographic, or InvalidLayout for a
    route without a start or hover steps)."""
    i, route = route_of(plan, uav)
    where = f"routes.{i}.steps"
    starts = [j for j, s in enumerate(route.steps) if s.type == "start"]
    hovers = [j for j, s in enumerate(route.steps) if s.type == "hover"]
    if not starts or not hovers:
        raise InvalidLayout.one(where, "a mission needs a start step and a hover step")
    home_lon, home_lat = lonlat(route.steps[starts[0]], f"{where}.{starts[0]}")
    altitude = _finite(route.steps[hovers[0]].altitude_m, f"{where}.{hovers[0]}.altitude_m")
    items = [Item(mavlink.MAV_CMD_NAV_TAKEOFF, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT,
                  lat=home_lat, lon=home_lon, alt=altitude)]
    for j in hovers:
        step = route.steps[j]
        lon, lat = lonlat(step, f"{where}.{j}")
        hold = _finite(step.departure_s - step.arrival_s, f"{where}.{j}.departure_s")
        if hold < 0:
            raise InvalidLayout.one(f"{where}.{j}.departure_s", "departs before it arrives")
        items.append(Item(mavlink.MAV_CMD_NAV_WAYPOINT, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT,
                          param1=hold, lat=lat, lon=lon,
                          alt=_finite(step.altitude_m, f"{where}.{j}.altitude_m")))
    items.append(Item(mavlink.MAV_CMD_NAV_RETURN_TO_LAUNCH, mavlink.MAV_FRAME_MISSION))
    speed = route.length_m / route.flight_s if route.flight_s > 0 else math.nan
    return Mission(home_lat, home_lon, items,
                   speed if math.isfinite(speed) and speed > 0 else None)


def mission_wpl(plan: Plan, uav: int) -> str:
    """`uav`'s mission as a QGC WPL 110 file: tab-separated index, current, frame, command,
    param1..4, lat, lon, alt, autocontinue; item 0 is home."""
    m = mission_of(plan, uav)
    rows = [(0, 1, mavlink.MAV_FRAME_GLOBAL, mavlink.MAV_CMD_NAV_WAYPOINT, 0.0,
             m.home_lat, m.home_lon, 0.0)]
    rows += [(k, 0, it.frame, it.command, it.param1, 0.0 if it.lat is None else it.lat,
              0.0 if it.lon is None else it.lon, it.alt)
             for k, it in enumerate(m.items, 1)]
    lines = ["QGC WPL 110"]
    for k, current, frame, command, p1, lat, lon, alt in rows:
        fields = [str(k), str(current), str(frame), str(command), f"{p1:.6f}", "0", "0", "0",
                  f"{lat:.8f}", f"{lon:.8f}", f"{alt:.3f}", "1"]
        lines.append("\t".join(fields))
    return "\n".join(lines) + "\n"


# QGC's defaults for a multirotor, when the route gives no speed
QGC_CRUISE_MPS, QGC_HOVER_MPS = 15.0, 5.0


def mission_qgc(plan: Plan, uav: int) -> dict:
    """`uav`'s mission as a QGroundControl .plan (JSON-ready dict)."""
    m = mission_of(plan, uav)
    items: list[QgcPositionItem | QgcSimpleItem] = []
    for k, it in enumerate(m.items, 1):
        if it.lat is None:
            items.append(QgcSimpleItem(command=it.command, frame=it.frame,
                                       params=[0.0] * 7, doJumpId=k))
        else:
            items.append(QgcPositionItem(command=it.command, frame=it.frame,
                                         params=[it.param1, 0.0, 0.0, None, it.lat, it.lon,
                                                 it.alt], doJumpId=k, Altitude=it.alt))
    mission = QgcMission(firmwareType=mavlink.MAV_AUTOPILOT_GENERIC,
                         vehicleType=mavlink.MAV_TYPE_QUADROTOR,
                         cruiseSpeed=m.speed_mps or QGC_CRUISE_MPS,
                         hoverSpeed=m.speed_mps or QGC_HOVER_MPS,
                         plannedHomePosition=[m.home_lat, m.home_lon, 0.0], items=items)
    return QgcPlan(mission=mission).model_dump(mode="json")
