"""An independent recount of a plan, from its JSON and the request alone.

Plain-Python arithmetic straight from docs/model.md, sharing no code with the solvers, so that
a benchmark's "feasible" does not rest on the evaluator it is checking. No-fly zones are
checked with shapely's own distance (the solvers' segment test is not used). In a wind, or
with a power curve, every leg is flown again in the request's wind with this module's own
airspeed search (docs/wind.md, "The recount").
"""

from __future__ import annotations

import itertools
import math
from collections import Counter, defaultdict
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely
from pyproj import Transformer
from scipy.interpolate import LinearNDInterpolator, NearestNDInterpolator, PchipInterpolator
from scipy.optimize import brentq
from scipy.spatial import QhullError

DEFAULT_MARGIN_M = 10.0  # airspace.margin_m when the request gives none
# its own constant, as the rest: the recount shares no code with the planner (uavwpt.units)
J_PER_WH = 3600.0
Point = tuple[float, float]


@dataclass
class Recount:
    problems: list[str] = field(default_factory=list)
    total_length_m: float = 0.0
    total_energy_j: float = 0.0

    @property
    def feasible(self) -> bool:
        return not self.problems


def _gain(horizontal: float, uav: dict, ch: dict) -> float:
    alt = uav["altitude_m"]
    theta = math.degrees(math.atan2(alt, horizontal))
    p = ch["b3"] + ch["b4"] / (1 + math.exp(-(ch["b1"] + ch["b2"] * theta)))
    p = min(1.0, max(0.0, p))
    d = math.hypot(horizontal, alt)
    beta0 = 10 ** (ch["beta0_db"] / 10)
    return beta0 * (
        p * d ** -ch["alpha_los"] + (1 - p) * ch["nlos_attenuation"] * d ** -ch["alpha_nlos"]
    )


def _fleet(request: dict[str, Any]) -> tuple[dict[str, dict], dict[str, Point | None]]:
    """UAV types by name (uav, depot, count) and depot positions by id, from the request
    (None for a depot given by lat/lon)."""
    depots = {}
    if request.get("depot") is not None or not request.get("depots"):
        d = request.get("depot") or {"x": 500.0, "y": 500.0}
        depots["depot"] = d
    for d in request.get("depots") or []:
        depots[d["id"]] = d
    if request.get("fleet"):
        types = {
            f["id"]: {
                "uav": f["uav"],
                "depot": f["depot"] if f.get("depot") is not None else next(iter(depots)),
                "count": f["count"],
            }
            for f in request["fleet"]
        }
    else:
        types = {
            "default": {
                "uav": request["uav"],
                "depot": next(iter(depots)),
                "count": request.get("max_uavs"),
            }
        }
    return types, {
        k: (d["x"], d["y"]) if d.get("x") is not None else None for k, d in depots.items()
    }


def recount(request: dict[str, Any], plan: dict[str, Any], rel: float = 1e-6) -> Recount:
    """Recount a plan. Positions: the request's x, y; for a lat/lon request the plan's own
    x, y of its depots and IoTDs (the projection is checked apart: geodesic lengths)."""
    out = Recount()
    types, depot_xy = _fleet(request)
    for d in plan.get("depots", []):
        if depot_xy.get(d["id"]) is None:
            depot_xy[d["id"]] = (d["x"], d["y"])
    iotds = _placed_iotds(request, plan)
    hovers = {h["id"]: h for h in plan["hover_points"]}
    serving = {
        h: r.get("uav_type", "default") for r in plan["routes"] for h in r["hover_point_ids"]
    }
    out.problems += _coverage_problems(plan, types, iotds)
    air, air_problems = _request_air(request, plan, types)
    out.problems += air_problems + _summary_wind_problems(request, plan)
    hover_energy = _hover_energies(
        request, plan, hovers, types, serving, iotds, rel, out.problems, air
    )
    out.problems += _visit_problems(plan, hovers)
    zones, zone_problems = _zone_shapes(request, plan, types)
    out.problems += zone_problems
    margin = _margin(request)
    for hid, h in hovers.items():
        uav = _hover_uav(types, serving, hid, h)
        for z in _applying(zones, uav):
            if _too_close(shapely.Point(h["x"], h["y"]), z, margin):
                out.problems.append(
                    f"hover point {hid} lies within {margin:g} m of zone {z['id']!r}"
                )
    seen = _Seen(request, rel, depot_xy, iotds, hovers, hover_energy, zones, margin, air)
    for r in plan["routes"]:
        kind = types.get(r.get("uav_type", "default"))
        if kind is not None:
            _recount_route(out, r, kind, seen)
    if air is not None:
        out.problems += _grounded_problems(plan, types, air)
    out.problems += schedule_problems(request, plan, rel)
    return out


def _placed_iotds(request: dict[str, Any], plan: dict[str, Any]) -> dict[Any, dict]:
    """The request's IoTDs by id; for a lat/lon request with the plan's own x, y."""
    iotds = {d["id"]: d for d in request["iotds"]}
    for a in [*plan["allocations"], *plan["unassigned"]]:
        if iotds[a.get("iotd_id", a.get("id"))].get("x") is None:
            iotds[a.get("iotd_id", a.get("id"))] = {
                **iotds[a.get("iotd_id", a.get("id"))],
                "x": a["x"],
                "y": a["y"],
            }
    return iotds


def _coverage_problems(plan: dict[str, Any], types: dict[str, dict], iotds: dict) -> list[str]:
    """Routes of each type within its count, every IoTD served once or said unassigned,
    and none unassigned."""
    problems = []
    per_type = Counter(r.get("uav_type", "default") for r in plan["routes"])
    for name, n in per_type.items():
        if name not in types:
            problems.append(f"routes of unknown UAV type {name}")
        elif types[name]["count"] is not None and n > types[name]["count"]:
            problems.append(f"{n} routes of type {name}, count {types[name]['count']}")
    unassigned = {u["id"] for u in plan["unassigned"]}
    served = Counter(a["iotd_id"] for a in plan["allocations"])
    for iid in iotds:
        if served[iid] + (iid in unassigned) != 1:
            problems.append(
                f"IoTD {iid} served {served[iid]} times, unassigned={iid in unassigned}"
            )
    if unassigned:
        problems.append(f"{len(unassigned)} IoTDs unassigned")
    return problems


def _hover_type(types: dict[str, dict], serving: dict, hid: Any, hover: dict) -> str:
    """The type that serves a hover point (unvisited: the type the plan names, else the
    first type)."""
    kind = serving.get(hid, hover.get("uav_type"))
    return kind if kind in types else next(iter(types))


def _hover_uav(types: dict[str, dict], serving: dict, hid: Any, hover: dict) -> dict:
    """The UAV of the type that serves a hover point."""
    return types[_hover_type(types, serving, hid, hover)]["uav"]


def _hover_energies(
    request: dict[str, Any],
    plan: dict[str, Any],
    hovers: dict,
    types: dict[str, dict],
    serving: dict,
    iotds: dict,
    rel: float,
    problems: list[str],
    air: _Air | None = None,
) -> dict[Any, float]:
    """Each hover point's energy, recounted from its charge and collect times (in a wind or
    on a curve with its type's hover power there); into `problems`: an IoTD that uploads
    less than its data, a hover energy the plan gets wrong. A hover point served before a
    re-plan keeps the energy the plan says."""
    ch = request["channel"]
    noise = 10 ** (ch["noise_dbw"] / 10)
    alloc = {a["iotd_id"]: a for a in plan["allocations"]}
    hover_energy = {}
    for hid, h in hovers.items():
        if h.get("served_before"):  # a re-plan: served by the previous plan, as it said
            hover_energy[hid] = h["energy_j"]
            continue
        kind = _hover_type(types, serving, hid, h)
        uav = types[kind]["uav"]
        hover_w = uav["hover_power_w"] if air is None else air.curves[kind].hover_w
        t_e, t_c_max = h["charge_s"], 0.0
        for iid in h["iotd_ids"]:
            d, a = iotds[iid], alloc[iid]
            g = _gain(math.hypot(d["x"] - h["x"], d["y"] - h["y"]), uav, ch)
            energy = ch["harvest_efficiency"] * g * uav["transmit_power_w"] * t_e
            t_c = a["collect_s"]
            bits = t_c * ch["bandwidth_hz"] * math.log2(1 + g * energy / (noise * t_c))
            if bits < d["data_mb"] * 8e6 * (1 - rel):
                problems.append(f"IoTD {iid} uploads {bits:.0f} of {d['data_mb'] * 8e6:.0f} bits")
            t_c_max = max(t_c_max, t_c)
        e = (hover_w + uav["transmit_power_w"]) * t_e + hover_w * t_c_max
        hover_energy[hid] = e
        if abs(e - h["energy_j"]) > rel * max(1.0, e):
            problems.append(f"hover {hid}: energy {h['energy_j']} J, recounted {e} J")
    return hover_energy


def _visit_problems(plan: dict[str, Any], hovers: dict) -> list[str]:
    """Every hover point visited once (a re-plan: those served before it count)."""
    ended = (plan.get("changes") or {}).get("landed", [])
    visits = Counter(
        hid
        for r in [*plan["routes"], *ended]
        for hid in [*r.get("hover_point_ids", []), *r.get("served_hover_point_ids", [])]
    )
    return [f"hover point {hid} visited {visits[hid]} times" for hid in hovers if visits[hid] != 1]


@dataclass
class _Seen:
    """What the routes are recounted against: the request, the positions, the recounted
    hover energies, the zones with their margin and the air (None: still air, constant
    power)."""

    request: dict[str, Any]
    rel: float
    depot_xy: dict[str, Point | None]
    iotds: dict
    hovers: dict
    hover_energy: dict
    zones: list[dict]
    margin: float
    air: _Air | None = None


def _recount_route(out: Recount, r: dict, kind: dict, seen: _Seen) -> None:
    """A route's depot, legs, length, energy within the battery, data within the storage,
    clearance of the zones and (when it has them) its steps; its length and energy added
    to the totals."""
    uav = kind["uav"]
    if r.get("depot", kind["depot"]) != kind["depot"]:
        out.problems.append(
            f"UAV {r['uav']}: depot {r['depot']}, its type is based at {kind['depot']}"
        )
    home = seen.depot_xy[kind["depot"]]
    assert home is not None, f"depot {kind['depot']} has no position"
    start = _in_flight(seen.request, r)
    hovers, iotds = seen.hovers, seen.iotds
    pts = [home if start is None else start.xy]
    pts += [(hovers[h]["x"], hovers[h]["y"]) for h in r["hover_point_ids"]]
    pts.append(home)
    legs, bad_steps = _flown_legs(r, pts)
    length = sum(math.dist(a, b) for leg in legs for a, b in itertools.pairwise(leg))
    hover_j = sum(seen.hover_energy[h] for h in r["hover_point_ids"])
    flown = _fly_route(legs, seen.air, r)
    if flown is None:
        energy = uav["flight_power_w"] * length / uav["speed_mps"] + hover_j
    else:
        energy = sum(f.joules for f in flown) + hover_j
        out.problems += _wind_route_problems(r, flown, hover_j, seen.rel)
    data = sum(iotds[i]["data_mb"] for h in r["hover_point_ids"] for i in hovers[h]["iotd_ids"])
    out.total_length_m += length
    out.total_energy_j += energy
    reserve = uav.get("reserve_pct", 0.0)
    pack = uav["battery_wh"] * J_PER_WH if start is None else start.battery_j
    usable = pack - uav["battery_wh"] * J_PER_WH * reserve / 100
    if energy > usable * (1 + 1e-9):
        less = f" less its {reserve:g}% reserve" if reserve else ""
        out.problems.append(
            f"UAV {r['uav']}: {energy / J_PER_WH:.3f} Wh over the battery"
            f"{' left' if start else ''}{less} ({usable / J_PER_WH:.3f} Wh)"
        )
    on_board = 0.0 if start is None else start.data_mb
    if data + on_board > uav["storage_mb"] * (1 + 1e-9):
        out.problems.append(f"UAV {r['uav']}: {data:.3f} MB over the storage")
    if abs(length - r["length_m"]) > 1e-6 * max(1.0, length):
        out.problems.append(f"UAV {r['uav']}: length {r['length_m']}, recounted {length}")
    out.problems += _check_legs(r["uav"], legs, _applying(seen.zones, uav), seen.margin)
    if bad_steps:
        out.problems.append(bad_steps)
    elif "steps" in r:
        out.problems += _recount_steps(
            r, legs, hovers, seen.hover_energy, iotds, uav, seen.rel, start, flown
        )
        if flown is not None and seen.air is not None:
            curve = seen.air.curves[r.get("uav_type", "default")]
            out.problems += _step_air_problems(r, flown, curve, seen.rel)


@dataclass
class _Start:
    """Where a route in flight starts (a re-plan), from the request's fleet_state."""

    xy: Point
    battery_j: float
    data_mb: float


def _in_flight(request: dict[str, Any], route: dict) -> _Start | None:
    """A flying route's start: the request's position (for lat/lon, the plan's own x, y
    of its first step), battery left and data on board; None for a route from its depot."""
    if route.get("status") != "flying":
        return None
    state = next(s for s in request.get("fleet_state") or [] if s["route"] == route["uav"])
    pos = state["position"]
    xy = (
        (pos["x"], pos["y"])
        if pos.get("x") is not None
        else (route["steps"][0]["x"], route["steps"][0]["y"])
    )
    return _Start(xy, state["battery_left_wh"] * J_PER_WH, state.get("data_mb", 0.0))


def _flown_legs(route: dict, pts: list[Point]) -> tuple[list[list[Point]], str | None]:
    """The route's legs as flown: each from its stop (the depot, a hover point: pts) through
    its via steps' x, y to the next stop; straight without steps. With steps that are not
    start, hover per hover point, end (via steps between them): the straight legs and why."""
    straight = [[a, b] for a, b in itertools.pairwise(pts)]
    steps = route.get("steps")
    if steps is None:
        return straight, None
    kinds = [s["type"] for s in steps]
    stops = [k for k in kinds if k != "via"]
    if kinds[:1] != ["start"] or stops != ["start", *["hover"] * (len(pts) - 2), "end"]:
        return straight, f"UAV {route['uav']}: steps {kinds}"
    legs: list[list[Point]] = [[pts[0]]]
    for s in steps[1:]:
        if s["type"] == "via":
            legs[-1].append((s["x"], s["y"]))
            continue
        legs[-1].append(pts[len(legs)])
        if s["type"] != "end":
            legs.append([pts[len(legs)]])
    return legs, None


def _check_legs(
    uav_no: int, legs: list[list[Point]], zones: list[dict], margin: float
) -> list[str]:
    """Each leg no shorter than its straight chord, and no segment of it within the margin
    of a zone."""
    problems = []
    for j, leg in enumerate(legs):
        path = sum(math.dist(a, b) for a, b in itertools.pairwise(leg))
        chord = math.dist(leg[0], leg[-1])
        if chord > path * (1 + 1e-9) + 1e-9:
            problems.append(f"UAV {uav_no} leg {j}: {path} m flown, its chord is {chord} m")
        line = shapely.LineString(leg) if len(set(leg)) > 1 else shapely.Point(leg[0])
        for z in zones:
            if _too_close(line, z, margin):
                problems.append(
                    f"UAV {uav_no} leg {j} ({leg[0]} -> {leg[-1]}, "
                    f"{len(leg) - 2} via steps) comes {line.distance(z['shape']):.6g}"
                    f" m from zone {z['id']!r}, margin {margin:g} m"
                )
    return problems


def _too_close(geom: shapely.Geometry, zone: dict, margin: float) -> bool:
    """Whether geom comes within the margin of the zone (1e-6 relative or 1e-6 m allowed);
    with no margin, whether it enters the zone's inside."""
    if margin > 1e-6:
        return geom.distance(zone["shape"]) < margin - 1e-6 * max(1.0, margin)
    return geom.intersects(zone["core"])


def _applies(zone: dict, uav: dict) -> bool:
    """Whether the zone's altitude band holds the UAV type's altitude."""
    alt = uav.get("altitude_m", 20.0)
    return zone["floor_m"] <= alt and (zone["ceiling_m"] is None or alt <= zone["ceiling_m"])


def _applying(zones: list[dict], uav: dict) -> list[dict]:
    return [z for z in zones if _applies(z, uav)]


def _request_zones(request: dict[str, Any]) -> list[dict]:
    """The request's zones (a list, or a FeatureCollection's features) as id, geometry
    (GeoJSON), floor_m, ceiling_m, with the schema's defaults."""
    given = request.get("no_fly_zones") or []
    if isinstance(given, dict):  # a FeatureCollection: the band in each feature's properties
        given = [
            {**(f.get("properties") or {}), "polygon": f["geometry"], "id": _feature_id(f, i)}
            for i, f in enumerate(given.get("features", []))
        ]
    return [
        {
            "id": z["id"],
            "geometry": z["polygon"],
            "floor_m": z.get("floor_m", 0.0),
            "ceiling_m": z.get("ceiling_m"),
        }
        for z in given
    ]


def _feature_id(feature: dict, i: int) -> Any:
    """properties.id, else the feature's id, else zone-<index>."""
    for zid in ((feature.get("properties") or {}).get("id"), feature.get("id")):
        if zid is not None:
            return zid
    return f"zone-{i}"


def _shape(polygons: list[list[list[list[float]]]]) -> shapely.Geometry:
    """The union of polygons given as rings of positions (the first two numbers: x, y)."""
    return shapely.union_all(
        [
            shapely.Polygon([p[:2] for p in rings[0]], [[p[:2] for p in r] for r in rings[1:]])
            for rings in polygons
        ]
    )


def _zone_shapes(
    request: dict[str, Any], plan: dict[str, Any], types: dict[str, dict]
) -> tuple[list[dict], list[str]]:
    """The request's zones with their metric shape: from the request's own coordinates,
    or for a lat/lon request the plan's `airspace.zones[].xy` (matched in order, by id);
    and what the plan's airspace block gets wrong."""
    zones = _request_zones(request)
    if not zones:
        return [], []
    told = plan.get("airspace")
    problems = _airspace_problems(zones, told, types, _margin(request))
    geographic = request["iotds"][0].get("x") is None
    if geographic and (told is None or len(told["zones"]) != len(zones)):
        return [], problems  # no metric shape to check against
    for i, z in enumerate(zones):
        geometry = z["geometry"]
        z["shape"] = _shape(
            told["zones"][i]["xy"]
            if geographic and told is not None
            else (
                [geometry["coordinates"]]
                if geometry["type"] == "Polygon"
                else geometry["coordinates"]
            )
        )
        if _margin(request) <= 1e-6:
            z["core"] = z["shape"].buffer(-1e-6)  # its inside, for a margin of 0
    return zones, problems


def _margin(request: dict[str, Any]) -> float:
    return (request.get("airspace") or {}).get("margin_m", DEFAULT_MARGIN_M)


def _airspace_problems(
    zones: list[dict], told: dict | None, types: dict[str, dict], margin: float
) -> list[str]:
    """Where the plan's airspace block differs from the request: its margin, its zones'
    ids and bands, and whether each applies to a type of the fleet."""
    if told is None:
        return ["the request has no-fly zones, the plan's airspace is null"]
    problems = []
    if told["margin_m"] != margin:
        problems.append(f"plan airspace margin_m {told['margin_m']}, the request's {margin}")
    said = [(z["id"], z["floor_m"], z["ceiling_m"]) for z in told["zones"]]
    want = [(z["id"], z["floor_m"], z["ceiling_m"]) for z in zones]
    if said != want:
        problems.append(f"plan airspace zones {said}, the request's {want}")
    for z, t in zip(zones, told["zones"], strict=False):
        applies = any(_applies(z, k["uav"]) for k in types.values())
        if t["applies"] != applies:
            problems.append(
                f"plan airspace zone {z['id']!r}: applies {t['applies']}, recounted {applies}"
            )
    return problems


def _recount_steps(
    route: dict,
    legs: list[list[Point]],
    hovers: dict,
    hover_energy: dict,
    iotds: dict,
    uav: dict,
    rel: float,
    start: _Start | None = None,
    flown: list[_Leg] | None = None,
) -> list[str]:
    """The route's timeline, step by step: positions, times, distance, energy, battery and
    data on board, recounted from the legs (through their via steps) and the hover points.
    A via step is a bend in flight: no hold, no hover point. flown: each pair of
    consecutive steps flown in the wind (None: at the UAV's speed and flight power)."""
    steps = route["steps"]
    ids = iter(route["hover_point_ids"])
    where = [legs[0][0], *(p for leg in legs for p in leg[1:])]  # one per step
    problems = []
    battery = uav["battery_wh"] * J_PER_WH if start is None else start.battery_j
    dist = energy = 0.0
    data = 0.0 if start is None else start.data_mb
    t = steps[0]["arrival_s"] if steps else 0.0  # a sortie: when its airframe takes off
    for j, (step, here) in enumerate(zip(steps, where, strict=True)):
        if j > 0:
            leg = math.dist(where[j - 1], here)
            dist += leg
            if flown is None:
                t += leg / uav["speed_mps"]
                energy += uav["flight_power_w"] * leg / uav["speed_mps"]
            else:
                t += flown[j - 1].seconds
                energy += flown[j - 1].joules
        arrival = t
        if step["type"] == "hover":
            hid = next(ids)
            h = hovers[hid]
            if step["hover_point_id"] != hid:
                problems.append(
                    f"UAV {route['uav']} step {j}: hover point "
                    f"{step['hover_point_id']}, route says {hid}"
                )
            t += h["charge_s"] + h["collect_s"]
            energy += hover_energy[hid]
            data += sum(iotds[i]["data_mb"] for i in h["iotd_ids"])
        elif step["type"] == "via" and step.get("hover_point_id") is not None:
            problems.append(
                f"UAV {route['uav']} step {j}: a via step names hover point "
                f"{step['hover_point_id']}"
            )
        flying = step["type"] in ("hover", "via") or (j == 0 and start is not None)
        want = {
            "x": here[0],
            "y": here[1],
            "arrival_s": arrival,
            "departure_s": t,
            "distance_m": dist,
            "energy_used_j": energy,
            "battery_left_j": battery - energy,
            "data_mb": data,
            "altitude_m": uav["altitude_m"] if flying else 0.0,
        }
        for key, value in want.items():
            if abs(step[key] - value) > rel * max(1.0, abs(value)):
                problems.append(
                    f"UAV {route['uav']} step {j}: {key} {step[key]}, recounted {value}"
                )
    return problems


# Wind: the request's wind in the plan's frame, each type's power curve, and every straight
# piece of a route flown in it by the airspeed this module finds (docs/wind.md).

PIECE_M = 50.0  # a leg in a field is flown in pieces of at most this length
NORTH_STEP_DEG = 1e-4  # the latitude step either side of a field point that finds its north
AIRSPEED_GRID = 257  # airspeeds tried across the allowed range before the bounded search
HEADING_TOL_DEG = 1e-6
ROTARY_WING = {  # Zeng 2019 eq. 12 as the schema's defaults give it
    "blade_profile_w": 79.86,
    "induced_w": 88.63,
    "tip_speed_mps": 120.0,
    "mean_induced_velocity_mps": 4.03,
    "fuselage_drag_ratio": 0.6,
    "air_density": 1.225,
    "rotor_solidity": 0.05,
    "rotor_disc_area_m2": 0.503,
    "min_airspeed_mps": 0.0,
    "max_airspeed_mps": 30.0,
}


@dataclass(frozen=True)
class Curve:
    """A UAV type's flight power against airspeed (W) and its slope (W per m/s), the
    airspeeds it may fly, lo to hi, and its hover power in the request's wind."""

    lo: float
    hi: float
    power_w: Callable[[Any], Any]
    slope_w: Callable[[Any], Any]
    hover_w: float = math.nan


def power_curve(uav: dict, hover_speed_mps: float = 0.0) -> Curve:
    """The curve of a UAV's `power_model` (constant: flight_power_w at speed_mps only), with
    its hover power in a wind of hover_speed_mps: the constant model's hover_power_w, a
    curve's power at that airspeed (inf above its fastest: it cannot hold)."""
    spec = uav.get("power_model") or {"kind": "constant"}
    if spec["kind"] == "constant":
        flight_w = uav["flight_power_w"]
        speed = uav["speed_mps"]
        flat = (lambda v: flight_w + 0.0 * v, lambda v: 0.0 * v)
        return Curve(speed, speed, *flat, uav["hover_power_w"])
    if spec["kind"] == "rotary_wing":
        c = {**ROTARY_WING, **spec}
        (power, slope), lo, hi = _rotary_wing(c), c["min_airspeed_mps"], c["max_airspeed_mps"]
    else:
        power = PchipInterpolator(spec["airspeed_mps"], spec["power_w"])
        slope = power.derivative()
        lo, hi = spec["airspeed_mps"][0], spec["airspeed_mps"][-1]
    hover_w = float(power(hover_speed_mps)) if hover_speed_mps <= hi else math.inf
    return Curve(lo, hi, power, slope, hover_w)


def _rotary_wing(c: dict) -> tuple[Callable[[Any], Any], Callable[[Any], Any]]:
    """P(V) = P0 (1 + 3 V^2 / U^2) + Pi (sqrt(1 + x^2) - x)^(1/2) + d0 rho s A V^3 / 2 with
    x = V^2 / (2 v0^2), the induced term as Pi (1 / (sqrt(1 + x^2) + x))^(1/2); and dP/dV."""
    p0, pi, tip = c["blade_profile_w"], c["induced_w"], c["tip_speed_mps"]
    v0 = c["mean_induced_velocity_mps"]
    drag = (
        c["fuselage_drag_ratio"]
        * c["air_density"]
        * c["rotor_solidity"]
        * c["rotor_disc_area_m2"]
        / 2
    )

    def power(v: Any) -> Any:
        v = np.asarray(v, dtype=float)
        x = v * v / (2 * v0 * v0)
        induced = pi * np.sqrt(1 / (np.sqrt(1 + x * x) + x))
        return p0 * (1 + 3 * v * v / (tip * tip)) + induced + drag * v**3

    def slope(v: Any) -> Any:
        v = np.asarray(v, dtype=float)
        x = v * v / (2 * v0 * v0)
        root = np.sqrt(1 + x * x)
        induced = -pi * np.sqrt(1 / (root + x)) * v / (2 * v0 * v0 * root)
        return p0 * 6 * v / (tip * tip) + induced + 3 * drag * v * v

    return power, slope


def cheapest_airspeed(curve: Curve, w_par: float, w_perp: float) -> float:
    """The airspeed a piece is flown at in a wind w_par along its track and w_perp across:
    of those allowed with V_a > |w_perp| and a ground speed above 0, the one that costs the
    least per metre over the ground, P(V_a) / (sqrt(V_a^2 - w_perp^2) + w_par); nan when
    none flies it. Searched over s = sqrt(V_a^2 - w_perp^2), where the cost is smooth."""
    cross = abs(w_perp)
    if curve.hi <= cross:
        return math.nan
    s_hi = math.sqrt(curve.hi**2 - cross**2)
    if s_hi + w_par <= 0:
        return math.nan
    if curve.lo >= curve.hi:
        return curve.hi
    s_lo = max(math.sqrt(max(curve.lo**2 - cross**2, 0.0)), -w_par)

    def cost(s: Any) -> Any:
        ground = np.asarray(s, dtype=float) + w_par
        power = curve.power_w(np.sqrt(np.square(s) + cross * cross))
        return np.where(ground > 0, power / np.where(ground > 0, ground, 1.0), math.inf)

    def rising(s: float) -> float:
        """The sign of d cost / ds: P'(V) (s / V) (s + w_par) - P(V)."""
        v = math.sqrt(s * s + cross * cross)
        dv = s / v if v > 0 else 1.0
        return float(curve.slope_w(v)) * dv * (s + w_par) - float(curve.power_w(v))

    s = _least(cost, rising, s_lo, s_hi)
    return math.sqrt(s * s + cross * cross)


def _least(
    cost: Callable[[Any], Any], rising: Callable[[float], float], lo: float, hi: float
) -> float:
    """Where cost is least on [lo, hi]: the best of a grid's points and of the points
    between the neighbours of each grid point no dearer than they are where the cost's
    slope (its sign: rising) turns from falling to rising (scipy's brentq)."""
    grid = np.linspace(lo, hi, AIRSPEED_GRID)
    g = cost(grid)
    best = int(np.argmin(g))
    best_s, best_cost = float(grid[best]), float(g[best])
    padded = np.concatenate([[math.inf], g, [math.inf]])
    dips = np.flatnonzero(np.isfinite(g) & (g <= padded[:-2]) & (g <= padded[2:]))
    for i in dips[np.argsort(g[dips])][:8]:
        a, b = float(grid[max(i - 1, 0)]), float(grid[min(i + 1, len(grid) - 1)])
        if not rising(a) < 0 < rising(b):
            continue  # the least is at an end of [lo, hi], a grid point
        s = brentq(rising, a, b, xtol=1e-14)
        if float(cost(s)) < best_cost:
            best_s, best_cost = s, float(cost(s))
    return best_s


@dataclass
class _Air:
    """The request's wind in the plan's frame (a constant (u, v), or a field's linear
    interpolator, None where the points are on one line, and its nearest point's wind),
    the wind speed a hover holds against, the strongest wind, and each type's curve."""

    uv: Point = (0.0, 0.0)
    interpolators: tuple[Any, Any] | None = None
    hover_speed_mps: float = 0.0
    strongest_mps: float = 0.0
    curves: dict[str, Curve] = field(default_factory=dict)

    def at(self, xy: np.ndarray) -> np.ndarray:
        """The wind (u, v) at each of the points, (m, 2)."""
        if self.interpolators is None:
            return np.tile(np.asarray(self.uv, dtype=float), (len(xy), 1))
        linear, nearest = self.interpolators
        inside = np.full(xy.shape, math.nan) if linear is None else linear(xy)
        return np.where(np.isnan(inside), nearest(xy), inside)


def _request_air(
    request: dict[str, Any], plan: dict[str, Any], types: dict[str, dict]
) -> tuple[_Air | None, list[str]]:
    """The air the plan is recounted in, and what keeps it from being read; None in still
    air with every type on the constant model (the figures of docs/model.md)."""
    wind = request.get("wind")
    kinds = [(k["uav"].get("power_model") or {}).get("kind", "constant") for k in types.values()]
    if wind is None and all(k == "constant" for k in kinds):
        return None, []
    air, problems = _Air(), list[str]()
    if wind is not None and wind.get("points") is not None:
        air.interpolators, speeds, problems = _field(wind["points"], plan)
        air.hover_speed_mps, air.strongest_mps = float(np.mean(speeds)), float(np.max(speeds))
    elif wind is not None and wind.get("speed_mps") is not None:
        speed, rad = wind["speed_mps"], math.radians(wind["from_deg"])
        air.uv = (-speed * math.sin(rad), -speed * math.cos(rad))
        air.hover_speed_mps = air.strongest_mps = speed
    elif wind is not None:
        air.uv = (wind["u_mps"], wind["v_mps"])
        air.hover_speed_mps = air.strongest_mps = math.hypot(*air.uv)
    air.curves = {name: power_curve(k["uav"], air.hover_speed_mps) for name, k in types.items()}
    return air, problems


def _field(points: list[dict], plan: dict[str, Any]) -> tuple[Any, np.ndarray, list[str]]:
    """A field's interpolators in the plan's frame (lat/lon points projected and their
    winds turned into it), each point's wind speed, and what is wrong with it."""
    uv = np.array([[p["u_mps"], p["v_mps"]] for p in points], dtype=float)
    speeds = np.hypot(uv[:, 0], uv[:, 1])
    problems = []
    if points[0].get("lat") is None:
        xy = np.array([[p["x"], p["y"]] for p in points], dtype=float)
    else:
        crs = ((plan.get("summary") or {}).get("frame") or {}).get("crs")
        if crs is None:
            return None, speeds, ["the wind's points are in lat/lon, the plan has no frame crs"]
        xy, uv = _into_frame(points, uv, crs)
    try:
        linear = LinearNDInterpolator(xy, uv)
    except QhullError:
        linear = None
        problems.append("the wind's points lie on one line: no field over them")
    return (linear, NearestNDInterpolator(xy, uv)), speeds, problems


def _into_frame(points: list[dict], uv: np.ndarray, crs: str) -> tuple[np.ndarray, np.ndarray]:
    """Lat/lon points projected into the frame, their (east, north) winds as the frame's
    (x, y): north at a point from the projections of NORTH_STEP_DEG south and north of it,
    east that turned 90 degrees clockwise."""
    to_frame = Transformer.from_crs("EPSG:4326", crs, always_xy=True)
    lat = np.array([p["lat"] for p in points], dtype=float)
    lon = np.array([p["lon"] for p in points], dtype=float)
    x, y = to_frame.transform(lon, lat)
    xs, ys = to_frame.transform(lon, np.maximum(lat - NORTH_STEP_DEG, -90.0))
    xn, yn = to_frame.transform(lon, np.minimum(lat + NORTH_STEP_DEG, 90.0))
    north = np.column_stack([np.asarray(xn) - xs, np.asarray(yn) - ys])
    north /= np.hypot(north[:, 0], north[:, 1])[:, None]
    east = np.column_stack([north[:, 1], -north[:, 0]])
    return np.column_stack([x, y]), uv[:, :1] * east + uv[:, 1:] * north


@dataclass(frozen=True)
class _Leg:
    """A straight piece of a route flown in the wind: its length, joules, seconds, airspeed
    (mean over its time) and heading (the mean air velocity's direction, degrees clockwise
    from +y); inf joules and seconds where it cannot be flown, airspeed and heading nan
    then and for a length of 0."""

    length_m: float
    joules: float
    seconds: float
    airspeed_mps: float = math.nan
    heading_deg: float = math.nan

    @property
    def flyable(self) -> bool:
        return math.isfinite(self.seconds)


def fly(a: Point, b: Point, air: _Air, curve: Curve) -> _Leg:
    """The straight piece a -> b, in a field cut into ceil(length / PIECE_M) equal parts
    each flown in the wind at its middle (one part in a constant wind): the UAV crabs, its
    ground speed sqrt(V_a^2 - w_perp^2) + w_par, P(V_a) joules a second."""
    length = math.dist(a, b)
    if length == 0:
        return _Leg(0.0, 0.0, 0.0)
    m = math.ceil(length / PIECE_M) if air.interpolators is not None else 1
    t = ((b[0] - a[0]) / length, (b[1] - a[1]) / length)
    n = (-t[1], t[0])  # t turned 90 degrees to the left
    middle = (np.arange(m) + 0.5) / m
    winds = air.at(np.column_stack([a[0] + middle * (b[0] - a[0]), a[1] + middle * (b[1] - a[1])]))
    joules = seconds = flown_m = 0.0
    along = across = 0.0  # the air velocity's parts along t and n, times the seconds
    for u, v in winds:
        w_par, w_perp = u * t[0] + v * t[1], u * n[0] + v * n[1]
        airspeed = cheapest_airspeed(curve, w_par, w_perp)
        if math.isnan(airspeed):
            return _Leg(length, math.inf, math.inf)
        s = math.sqrt(airspeed**2 - w_perp**2)
        piece_s = length / m / (s + w_par)
        joules += float(curve.power_w(airspeed)) * piece_s
        seconds += piece_s
        flown_m += airspeed * piece_s
        along += s * piece_s
        across -= w_perp * piece_s
    east, north = along * t[0] + across * n[0], along * t[1] + across * n[1]
    heading = math.degrees(math.atan2(east, north)) % 360.0
    return _Leg(length, joules, seconds, flown_m / seconds, 0.0 if heading >= 360 else heading)


def _fly_route(legs: list[list[Point]], air: _Air | None, route: dict) -> list[_Leg] | None:
    """Each straight piece of the route's legs flown in the air, in order (one per pair of
    consecutive steps); None in still air on the constant model."""
    if air is None:
        return None
    curve = air.curves[route.get("uav_type", "default")]
    return [fly(a, b, air, curve) for leg in legs for a, b in itertools.pairwise(leg)]


def _wind_route_problems(r: dict, flown: list[_Leg], hover_j: float, rel: float) -> list[str]:
    """A leg no allowed airspeed flies, and the route's flight seconds, flight joules and
    total joules where they differ from its legs flown in the wind."""
    problems = [
        f"UAV {r['uav']} leg {j}: no allowed airspeed flies it in the wind"
        for j, leg in enumerate(flown)
        if not leg.flyable
    ]
    flight_j = sum(leg.joules for leg in flown)
    told = r.get("energy_j") or {}
    for what, said, want in (
        ("flight_s", r.get("flight_s"), sum(leg.seconds for leg in flown)),
        ("energy_j.flight", told.get("flight"), flight_j),
        ("energy_j.total", told.get("total"), flight_j + hover_j),
    ):
        if said is not None and not _near(said, want, rel):
            problems.append(f"UAV {r['uav']}: {what} {said}, recounted {want}")
    return problems


def _step_air_problems(r: dict, flown: list[_Leg], curve: Curve, rel: float) -> list[str]:
    """Each step's leg (the one leaving it): its airspeed outside the type's range, its
    ground speed and heading unlike the recount's."""
    problems = []
    for j, (step, leg) in enumerate(zip(r["steps"], flown, strict=False)):
        if leg.length_m == 0 or not leg.flyable:
            continue
        where = f"UAV {r['uav']} step {j}"
        said = step.get("airspeed_mps")
        if said is not None and not (
            curve.lo - rel * max(1.0, curve.lo) <= said <= curve.hi + rel * max(1.0, curve.hi)
        ):
            problems.append(f"{where}: airspeed_mps {said}, outside {curve.lo}..{curve.hi}")
        said = step.get("ground_speed_mps")
        if said is not None and not _near(said, leg.length_m / leg.seconds, rel):
            problems.append(
                f"{where}: ground_speed_mps {said}, recounted {leg.length_m / leg.seconds}"
            )
        said = step.get("heading_deg")
        if said is not None and abs((said - leg.heading_deg + 180) % 360 - 180) > HEADING_TOL_DEG:
            problems.append(f"{where}: heading_deg {said}, recounted {leg.heading_deg}")
    return problems


def _grounded_problems(plan: dict[str, Any], types: dict[str, dict], air: _Air) -> list[str]:
    """A route of a type whose max_wind_mps the wind (its strongest point) is over."""
    problems = []
    for r in plan["routes"]:
        name = r.get("uav_type", "default")
        limit = types[name]["uav"].get("max_wind_mps") if name in types else None
        if limit is not None and air.strongest_mps > limit:
            problems.append(
                f"UAV {r['uav']}: type {name} flies in winds up to {limit:g} m/s, "
                f"the wind is {air.strongest_mps:g} m/s"
            )
    return problems


def _summary_wind_problems(request: dict[str, Any], plan: dict[str, Any]) -> list[str]:
    """summary.wind unlike the request's wind (its fields given, nulls left out)."""
    said = _given((plan.get("summary") or {}).get("wind"))
    want = _given(request.get("wind"))
    return [] if said == want else [f"summary.wind {said}, the request's wind {want}"]


def _given(value: Any) -> Any:
    """A JSON value with its null fields left out, at every depth."""
    if isinstance(value, dict):
        return {k: _given(v) for k, v in value.items() if v is not None}
    if isinstance(value, list):
        return [_given(v) for v in value]
    return value


# The schedule: every route flown once as a sortie of an airframe of its type,
# no airframe flying two sorties at once nor taking off before its turnaround is over,
# each sortie as long as its route, no pack flying two sorties without its recharge between
# them (nor twice when packs are not recharged), no more airframes or packs than the
# request has, the summary's makespan and packs, and a makespan over makespan_limit_s said.

TURNAROUND_S = 120.0  # uav.turnaround_s when the request gives none


def crews(request: dict[str, Any]) -> dict[str, dict]:
    """Each UAV type's airframes, turnaround_s, packs and recharge_s, with the defaults."""
    if request.get("fleet"):
        given = {f["id"]: f.get("uav") or {} for f in request["fleet"]}
    else:
        given = {"default": request.get("uav") or {}}
    return {
        name: {
            "airframes": u.get("airframes"),
            "turnaround_s": u.get("turnaround_s", TURNAROUND_S),
            "packs": u.get("packs"),
            "recharge_s": u.get("recharge_s"),
        }
        for name, u in given.items()
    }


def schedule_problems(
    request: dict[str, Any], plan: dict[str, Any], rel: float = 1e-6
) -> list[str]:
    """What is wrong with the plan's schedule; nothing for a plan without one."""
    schedule = plan.get("schedule")
    if schedule is None:
        return []
    kinds = crews(request)
    routes = {r["uav"]: r for r in plan["routes"]}
    problems = _coverage(schedule, routes)
    frames: dict[str, int] = defaultdict(int)
    for a in schedule:
        crew = kinds.get(a["uav_type"])
        if crew is None:
            problems.append(f"airframe {a['airframe']}: unknown type {a['uav_type']}")
            continue
        frames[a["uav_type"]] += 1
        problems += _airframe_day(a, routes, crew, rel)
    for name, n in frames.items():
        cap = kinds[name]["airframes"]
        if cap is not None and n > cap:
            problems.append(f"{n} airframes of type {name}, the request has {cap}")
    problems += _pack_problems(schedule, kinds, plan["summary"].get("packs_used"), rel)
    return problems + _makespan_problems(request, plan, schedule, rel)


def _coverage(schedule: list[dict], routes: dict[int, dict]) -> list[str]:
    """Each route in one sortie, its airframe and sortie as the schedule says."""
    problems = []
    seen: dict[int, int] = defaultdict(int)
    for a in schedule:
        for s in a["sorties"]:
            seen[s["uav"]] += 1
            r = routes.get(s["uav"])
            if r is None:
                problems.append(f"airframe {a['airframe']} flies uav {s['uav']}: no route")
            elif (r.get("airframe"), r.get("sortie")) != (a["airframe"], s["sortie"]):
                problems.append(
                    f"uav {s['uav']}: airframe {r.get('airframe')} sortie "
                    f"{r.get('sortie')}, the schedule says {a['airframe']} "
                    f"sortie {s['sortie']}"
                )
            elif r.get("uav_type", "default") != a["uav_type"] or r["depot"] != a["depot"]:
                problems.append(f"uav {s['uav']}: type or depot unlike airframe {a['airframe']}'s")
    for uav in routes:
        if seen[uav] != 1:
            problems.append(f"uav {uav} flown in {seen[uav]} sorties")
    return problems


def _near(a: float, b: float, rel: float) -> bool:
    return abs(a - b) <= rel * max(1.0, abs(a), abs(b))


def _airframe_day(a: dict, routes: dict[int, dict], crew: dict, rel: float) -> list[str]:
    """Sorties 1, 2, ... in time order, each after the last landing plus the turnaround,
    as long as its route, its steps on the same clock."""
    problems = []
    last_end = None
    for n, s in enumerate(a["sorties"], 1):
        where = f"airframe {a['airframe']} sortie {s['sortie']}"
        if s["sortie"] != n:
            problems.append(f"{where}: numbered {s['sortie']}, its place is {n}")
        if s["start_s"] < -rel:
            problems.append(f"{where}: takes off at {s['start_s']} s, before the start")
        if last_end is not None and s["start_s"] < last_end + crew["turnaround_s"] - rel * max(
            1.0, last_end
        ):
            problems.append(
                f"{where}: takes off at {s['start_s']:.3f} s, the last landing "
                f"{last_end:.3f} s + turnaround {crew['turnaround_s']} s"
            )
        last_end = s["end_s"]
        r = routes.get(s["uav"])
        if r is None:
            continue
        steps = r.get("steps") or []
        if not _near(s["end_s"] - s["start_s"], r["duration_s"], rel):
            problems.append(
                f"{where}: {s['end_s'] - s['start_s']} s long, uav {s['uav']}'s "
                f"route {r['duration_s']} s"
            )
        if steps and not (
            _near(steps[0]["arrival_s"], s["start_s"], rel)
            and _near(steps[-1]["arrival_s"], s["end_s"], rel)
        ):
            problems.append(
                f"{where}: uav {s['uav']}'s steps run {steps[0]['arrival_s']} "
                f"to {steps[-1]['arrival_s']} s"
            )
    if not _near(a["end_s"], last_end or 0.0, rel):
        problems.append(f"airframe {a['airframe']}: end_s {a['end_s']}, last landing {last_end}")
    return problems


def _pack_problems(
    schedule: list[dict], kinds: dict[str, dict], packs_used: int | None, rel: float
) -> list[str]:
    """Per type: pack numbers within its packs, each pack's sorties apart by its recharge
    (once only without recharge)."""
    uses: dict[tuple[str, int], list[tuple[float, float]]] = defaultdict(list)
    for a in schedule:
        for s in a["sorties"]:
            uses[(a["uav_type"], s["pack"])].append((s["start_s"], s["end_s"]))
    problems = []
    for (name, pack), flights in sorted(uses.items()):
        crew = kinds.get(name)
        if crew is None:
            continue
        if pack < 1 or (crew["packs"] is not None and pack > crew["packs"]):
            problems.append(f"type {name}: pack {pack} of {crew['packs']}")
        flights.sort()
        if crew["recharge_s"] is None and len(flights) > 1:
            problems.append(
                f"type {name}: pack {pack} flies {len(flights)} sorties and is not recharged"
            )
            continue
        for (_, end), (start, _) in itertools.pairwise(flights):
            if start < end + (crew["recharge_s"] or 0.0) - rel * max(1.0, end):
                problems.append(
                    f"type {name}: pack {pack} takes off at {start:.3f} s, "
                    f"landed at {end:.3f} s, recharge {crew['recharge_s']} s"
                )
    if packs_used is not None and packs_used != len(uses):
        problems.append(f"summary.packs_used {packs_used}, the schedule flies {len(uses)}")
    return problems


def _makespan_problems(
    request: dict[str, Any], plan: dict[str, Any], schedule: list[dict], rel: float
) -> list[str]:
    summary = plan["summary"]
    makespan = max((s["end_s"] for a in schedule for s in a["sorties"]), default=0.0)
    problems = []
    if summary.get("makespan_s") is not None and not _near(summary["makespan_s"], makespan, rel):
        problems.append(
            f"summary.makespan_s {summary['makespan_s']}, the schedule's last landing {makespan}"
        )
    limit = request.get("makespan_limit_s")
    said = any(v["kind"] == "makespan_limit" for v in summary.get("violations", []))
    if limit is not None and makespan > limit * (1 + rel) and not said:
        problems.append(
            f"the last landing {makespan:.1f} s is over makespan_limit_s {limit} "
            "and the plan does not say so"
        )
    return problems
