"""One route of a plan as a MAVLink mission: a `QGC WPL 110` waypoint file, or a
QGroundControl `.plan`.

The mission: home at the route's depot, take off to the hover altitude, one waypoint per
hover point in visiting order holding for its charge and collect time (its step's
departure - arrival), with a waypoint without a hold at each bend round a no-fly zone
(a via step) where the route has one, then return to launch. Altitudes are relative to
home. Yaw is left to the autopilot: NaN (null) in the .plan as QGC writes it, 0 in the
WPL file, which some readers cannot parse NaN in and ArduPilot ignores for waypoints.

A plan whose steps carry airspeeds (made in wind, or with a power curve) commands them: a
MAV_CMD_DO_CHANGE_SPEED (airspeed, throttle unchanged) before each leg whose airspeed,
rounded to 0.01 m/s, differs from the last one commanded: the first right after take-off
(in flight: first of all). A leg without one (null, or not finite: a leg of length 0)
keeps the last. Without airspeeds the mission is as before.

The zones that apply are a geofence: exclusion polygons in the .plan's geoFence, or
MAV_MISSION_TYPE_FENCE items in a WPL file of their own (`fence_wpl`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from pymavlink.dialects.v20 import common as mavlink

from ..schema.errors import FieldError
from ..schema.plan import Plan, RouteOut, Step
from .lonlat import lonlat
from .qgc_plan import (
    QgcFence,
    QgcFencePolygon,
    QgcMission,
    QgcPlan,
    QgcPositionItem,
    QgcSimpleItem,
)
from .unfit import UnfitPlan
from .zone_features import applying_zones, zone_polygons


class UnknownRoute(UnfitPlan):
    """No route of the plan is flown by this UAV."""

    title = "No such route"

    def __init__(self, uav: int, known: list[int]) -> None:
        flown = ", ".join(map(str, known)) or "none"
        super().__init__(
            [
                FieldError(
                    loc="uav", msg=f"no route is flown by uav {uav}; the plan's uavs: {flown}"
                )
            ],
            code="unknown_route",
        )


@dataclass(frozen=True)
class Item:
    """A mission item after home: param1 (hold time), params 2..4 (a speed change's), then
    the position if it has one."""

    command: int
    frame: int
    param1: float = 0.0
    lat: float | None = None
    lon: float | None = None
    alt: float = 0.0
    param2: float = 0.0
    param3: float = 0.0
    param4: float = 0.0


@dataclass(frozen=True)
class Mission:
    home_lat: float
    home_lon: float
    items: list[Item]
    speed_mps: float | None  # length / flight time, None when the route does not say


def _finite(value: float, loc: str) -> float:
    if not math.isfinite(value):
        raise UnfitPlan.one(loc, "not a finite number")
    return value


def route_of(plan: Plan, uav: int) -> tuple[int, RouteOut]:
    """The route flown by `uav`, with its index; UnknownRoute if none is."""
    for i, route in enumerate(plan.routes):
        if route.uav == uav:
            return i, route
    raise UnknownRoute(uav, [r.uav for r in plan.routes])


def _waypoint(step: Step, loc: str) -> Item:
    """A hover step's waypoint, holding for its stay; a via step's, without a hold."""
    lon, lat = lonlat(step, loc)
    hold = _finite(step.departure_s - step.arrival_s, f"{loc}.departure_s")
    if hold < 0:
        raise UnfitPlan.one(f"{loc}.departure_s", "departs before it arrives")
    return Item(
        mavlink.MAV_CMD_NAV_WAYPOINT,
        mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT,
        param1=hold if step.type == "hover" else 0.0,
        lat=lat,
        lon=lon,
        alt=_finite(step.altitude_m, f"{loc}.altitude_m"),
    )


SPEED_TYPE_AIRSPEED = 0.0  # DO_CHANGE_SPEED param1
THROTTLE_UNCHANGED = -1.0  # param3
AIRSPEED_DIGITS = 2  # the commanded airspeed, rounded to 0.01 m/s


def _change_speed(airspeed_mps: float) -> Item:
    """Fly `airspeed_mps` (absolute, throttle unchanged) from here on."""
    return Item(
        mavlink.MAV_CMD_DO_CHANGE_SPEED,
        mavlink.MAV_FRAME_MISSION,
        param1=SPEED_TYPE_AIRSPEED,
        param2=airspeed_mps,
        param3=THROTTLE_UNCHANGED,
    )


def _flown(route: RouteOut, where: str, first: list[Item]) -> list[Item]:
    """`first`, then per hover and via step its waypoint, with a speed change before each
    leg whose airspeed differs from the last commanded (the start's leg: after `first`),
    then return to launch."""
    items = list(first)
    commanded: float | None = None
    for j, step in enumerate(route.steps):
        if step.type in ("hover", "via"):
            items.append(_waypoint(step, f"{where}.{j}"))
        airspeed = step.airspeed_mps
        if step.type == "end" or airspeed is None or not math.isfinite(airspeed):
            continue
        rounded = round(airspeed, AIRSPEED_DIGITS)
        if rounded != commanded:
            items.append(_change_speed(rounded))
            commanded = rounded
    items.append(Item(mavlink.MAV_CMD_NAV_RETURN_TO_LAUNCH, mavlink.MAV_FRAME_MISSION))
    return items


def _mean_speed(route: RouteOut) -> float | None:
    """Length over flight time; None when the route does not say."""
    speed = route.length_m / route.flight_s if route.flight_s > 0 else math.nan
    return speed if math.isfinite(speed) and speed > 0 else None


def mission_of(plan: Plan, uav: int) -> Mission:
    """The mission of `uav`'s route (UnknownRoute, NotGeographic, or UnfitPlan for a
    route without a start or hover steps)."""
    i, route = route_of(plan, uav)
    if route.status == "flying":
        return _in_flight(plan, i, route)
    where = f"routes.{i}.steps"
    starts = [j for j, s in enumerate(route.steps) if s.type == "start"]
    hovers = [j for j, s in enumerate(route.steps) if s.type == "hover"]
    if not starts or not hovers:
        raise UnfitPlan.one(where, "a mission needs a start step and a hover step")
    home_lon, home_lat = lonlat(route.steps[starts[0]], f"{where}.{starts[0]}")
    altitude = _finite(route.steps[hovers[0]].altitude_m, f"{where}.{hovers[0]}.altitude_m")
    takeoff = Item(
        mavlink.MAV_CMD_NAV_TAKEOFF,
        mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT,
        lat=home_lat,
        lon=home_lon,
        alt=altitude,
    )
    return Mission(home_lat, home_lon, _flown(route, where, [takeoff]), _mean_speed(route))


def _in_flight(plan: Plan, i: int, route: RouteOut) -> Mission:
    """The rest of a re-planned route in flight, for a UAV in the air: no take-off, its
    next stop first, then home (the depot it took off from: its launch point)."""
    where = f"routes.{i}.steps"
    depot = next((d for d in plan.depots if d.id == route.depot), None)
    if depot is None:
        raise UnfitPlan.one(f"routes.{i}.depot", f"no depot {route.depot!r} in the plan")
    home_lon, home_lat = lonlat(depot, f"depots.{route.depot}")
    return Mission(home_lat, home_lon, _flown(route, where, []), _mean_speed(route))


def fence_polygons(plan: Plan) -> list[list[tuple[float, float]]]:
    """The exterior rings of the zones that apply, as (lat, lon) vertices, the ring not
    closed: one polygon per exterior ring of a zone. Holes are left out: a MAVLink or QGC
    fence polygon has none, so a hole's airspace is fenced off with its zone. A fence is
    2D: it excludes a zone at every altitude, below its floor and above its ceiling too.
    NotGeographic for a plan without lat/lon."""
    out = []
    for i in applying_zones(plan):
        for rings in zone_polygons(plan, i):
            ring = [(lat, lon) for lon, lat in rings[0]]
            out.append(ring[:-1] if len(ring) > 1 and ring[0] == ring[-1] else ring)
    return out


def fence_items(plan: Plan) -> list[Item]:
    """The fence as MAVLink items (MAV_MISSION_TYPE_FENCE): a
    MAV_CMD_NAV_FENCE_POLYGON_VERTEX_EXCLUSION per vertex, param1 its polygon's vertex
    count."""
    return [
        Item(
            mavlink.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_EXCLUSION,
            mavlink.MAV_FRAME_GLOBAL,
            param1=float(len(ring)),
            lat=lat,
            lon=lon,
        )
        for ring in fence_polygons(plan)
        for lat, lon in ring
    ]


def _param(value: float) -> str:
    """params 2..4 in a WPL line: "0" as ever, else six decimals."""
    return "0" if value == 0 else f"{value:.6f}"


def _wpl(rows: list[tuple[int, int, Item]]) -> str:
    """QGC WPL 110 text: per (current, autocontinue, item) a tab-separated line of index,
    current, frame, command, param1..4, lat, lon, alt, autocontinue."""
    lines = ["QGC WPL 110"]
    for k, (current, autocontinue, it) in enumerate(rows):
        lat, lon = (0.0, 0.0) if it.lat is None or it.lon is None else (it.lat, it.lon)
        fields = [
            str(k),
            str(current),
            str(it.frame),
            str(it.command),
            f"{it.param1:.6f}",
            _param(it.param2),
            _param(it.param3),
            _param(it.param4),
            f"{lat:.8f}",
            f"{lon:.8f}",
            f"{it.alt:.3f}",
            str(autocontinue),
        ]
        lines.append("\t".join(fields))
    return "\n".join(lines) + "\n"


def mission_wpl(plan: Plan, uav: int) -> str:
    """`uav`'s mission as a QGC WPL 110 file: tab-separated index, current, frame, command,
    param1..4, lat, lon, alt, autocontinue; item 0 is home."""
    m = mission_of(plan, uav)
    home = Item(
        mavlink.MAV_CMD_NAV_WAYPOINT, mavlink.MAV_FRAME_GLOBAL, lat=m.home_lat, lon=m.home_lon
    )
    return _wpl([(1, 1, home), *((0, 1, it) for it in m.items)])


def fence_wpl(plan: Plan) -> str:
    """The plan's geofence (`fence_items`) as a QGC WPL 110 file of fence items, from index
    0 (no home), as MAVProxy's `fence load` reads it; the header alone when no zone
    applies (uploaded, it clears the vehicle's fence)."""
    return _wpl([(0, 0, it) for it in fence_items(plan)])


# QGC's defaults for a multirotor, when the route gives no speed
QGC_CRUISE_MPS, QGC_HOVER_MPS = 15.0, 5.0


def mission_qgc(plan: Plan, uav: int) -> dict:
    """`uav`'s mission as a QGroundControl .plan (JSON-ready dict), the zones that apply
    in its geoFence as exclusion polygons (`fence_polygons`: holes left out)."""
    m = mission_of(plan, uav)
    items: list[QgcPositionItem | QgcSimpleItem] = []
    for k, it in enumerate(m.items, 1):
        if it.lat is None:
            items.append(
                QgcSimpleItem(
                    command=it.command,
                    frame=it.frame,
                    params=[it.param1, it.param2, it.param3, it.param4, 0.0, 0.0, 0.0],
                    doJumpId=k,
                )
            )
        else:
            items.append(
                QgcPositionItem(
                    command=it.command,
                    frame=it.frame,
                    params=[it.param1, 0.0, 0.0, None, it.lat, it.lon, it.alt],
                    doJumpId=k,
                    Altitude=it.alt,
                )
            )
    mission = QgcMission(
        firmwareType=mavlink.MAV_AUTOPILOT_GENERIC,
        vehicleType=mavlink.MAV_TYPE_QUADROTOR,
        cruiseSpeed=m.speed_mps or QGC_CRUISE_MPS,
        hoverSpeed=m.speed_mps or QGC_HOVER_MPS,
        plannedHomePosition=[m.home_lat, m.home_lon, 0.0],
        items=items,
    )
    fence = QgcFence(
        polygons=[
            QgcFencePolygon(polygon=[[lat, lon] for lat, lon in ring])
            for ring in fence_polygons(plan)
        ]
    )
    return QgcPlan(mission=mission, geoFence=fence).model_dump(mode="json")
