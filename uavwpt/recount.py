"""An independent recount of a plan, from its JSON and the request alone.

Plain-Python arithmetic straight from docs/model.md, sharing no code with the solvers, so that
a benchmark's "feasible" does not rest on the evaluator it is checking. No-fly zones are
checked with shapely's own distance (the solvers' segment test is not used).
"""

from __future__ import annotations

import itertools
import math
from collections import Counter
from dataclasses import dataclass, field
from typing import Any

import shapely

from .recount_schedule import schedule_problems

DEFAULT_MARGIN_M = 10.0  # airspace.margin_m when the request gives none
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
    return beta0 * (p * d ** -ch["alpha_los"] + (1 - p) * ch["nlos_attenuation"]
                    * d ** -ch["alpha_nlos"])


def _fleet(request: dict[str, Any]) -> tuple[dict[str, dict], dict[str, tuple[float, float]]]:
    """UAV types by name (uav, depot, count) and depot positions by id, from the request."""
    depots = {}
    if request.get("depot") is not None or not request.get("depots"):
        d = request.get("depot") or {"x": 500.0, "y": 500.0}
        depots["depot"] = d
    for d in request.get("depots") or []:
        depots[d["id"]] = d
    if request.get("fleet"):
        types = {f["id"]: {"uav": f["uav"], "depot": f["depot"] if f.get("depot") is not None
                           else next(iter(depots)),
                           "count": f["count"]} for f in request["fleet"]}
    else:
        types = {"default": {"uav": request["uav"], "depot": next(iter(depots)),
                             "count": request.get("max_uavs")}}
    return types, {k: (d["x"], d["y"]) if d.get("x") is not None else None
                   for k, d in depots.items()}


def recount(request: dict[str, Any], plan: dict[str, Any], rel: float = 1e-6) -> Recount:
    """Recount a plan. Positions: the request's x, y; for a lat/lon request the plan's own
    x, y of its depots and IoTDs (the projection is checked apart: geodesic lengths)."""
    out = Recount()
    ch = request["channel"]
    types, depot_xy = _fleet(request)
    for d in plan.get("depots", []):
        if depot_xy.get(d["id"]) is None:
            depot_xy[d["id"]] = (d["x"], d["y"])
    noise = 10 ** (ch["noise_dbw"] / 10)
    iotds = {d["id"]: d for d in request["iotds"]}
    for a in [*plan["allocations"], *plan["unassigned"]]:
        if iotds[a.get("iotd_id", a.get("id"))].get("x") is None:
            iotds[a.get("iotd_id", a.get("id"))] = {**iotds[a.get("iotd_id", a.get("id"))],
                                                    "x": a["x"], "y": a["y"]}
    hovers = {h["id"]: h for h in plan["hover_points"]}
    alloc = {a["iotd_id"]: a for a in plan["allocations"]}
    serving = {h: r.get("uav_type", "default") for r in plan["routes"]
               for h in r["hover_point_ids"]}
    per_type = Counter(r.get("uav_type", "default") for r in plan["routes"])
    for name, n in per_type.items():
        if name not in types:
            out.problems.append(f"routes of unknown UAV type {name}")
        elif types[name]["count"] is not None and n > types[name]["count"]:
            out.problems.append(f"{n} routes of type {name}, count {types[name]['count']}")
    unassigned = {u["id"] for u in plan["unassigned"]}
    served = Counter(a["iotd_id"] for a in plan["allocations"])
    for iid in iotds:
        if served[iid] + (iid in unassigned) != 1:
            out.problems.append(f"IoTD {iid} served {served[iid]} times, "
                                f"unassigned={iid in unassigned}")
    if unassigned:
        out.problems.append(f"{len(unassigned)} IoTDs unassigned")
    hover_energy = {}
    for hid, h in hovers.items():
        kind = serving.get(hid, h.get("uav_type"))  # unvisited: the plan's own word
        uav = types[kind]["uav"] if kind in types else next(iter(types.values()))["uav"]
        t_e, t_c_max = h["charge_s"], 0.0
        for iid in h["iotd_ids"]:
            d, a = iotds[iid], alloc[iid]
            g = _gain(math.hypot(d["x"] - h["x"], d["y"] - h["y"]), uav, ch)
            energy = ch["harvest_efficiency"] * g * uav["transmit_power_w"] * t_e
            t_c = a["collect_s"]
            bits = t_c * ch["bandwidth_hz"] * math.log2(1 + g * energy / (noise * t_c))
            if bits < d["data_mb"] * 8e6 * (1 - rel):
                out.problems.append(f"IoTD {iid} uploads {bits:.0f} of "
                                    f"{d['data_mb'] * 8e6:.0f} bits")
            t_c_max = max(t_c_max, t_c)
        e = ((uav["hover_power_w"] + uav["transmit_power_w"]) * t_e
             + uav["hover_power_w"] * t_c_max)
        hover_energy[hid] = e
        if abs(e - h["energy_j"]) > rel * max(1.0, e):
            out.problems.append(f"hover {hid}: energy {h['energy_j']} J, recounted {e} J")
    visits = Counter(hid for r in plan["routes"] for hid in r["hover_point_ids"])
    for hid in hovers:
        if visits[hid] != 1:
            out.problems.append(f"hover point {hid} visited {visits[hid]} times")
    zones, zone_problems = _zone_shapes(request, plan, types)
    out.problems += zone_problems
    margin = _margin(request)
    for hid, h in hovers.items():
        kind = serving.get(hid, h.get("uav_type"))
        uav = types[kind]["uav"] if kind in types else next(iter(types.values()))["uav"]
        for z in _applying(zones, uav):
            if _too_close(shapely.Point(h["x"], h["y"]), z, margin):
                out.problems.append(f"hover point {hid} lies within {margin:g} m of zone "
                                    f"{z['id']!r}")
    for r in plan["routes"]:
        kind = types.get(r.get("uav_type", "default"))
        if kind is None:
            continue
        uav = kind["uav"]
        if r.get("depot", kind["depot"]) != kind["depot"]:
            out.problems.append(f"UAV {r['uav']}: depot {r['depot']}, its type is based at "
                                f"{kind['depot']}")
        home = depot_xy[kind["depot"]]
        pts = [home] + [(hovers[h]["x"], hovers[h]["y"]) for h in r["hover_point_ids"]]
        pts.append(home)
        legs, bad_steps = _flown_legs(r, pts)
        length = sum(math.dist(a, b) for leg in legs for a, b in itertools.pairwise(leg))
        energy = (uav["flight_power_w"] * length / uav["speed_mps"]
                  + sum(hover_energy[h] for h in r["hover_point_ids"]))
        data = sum(iotds[i]["data_mb"] for h in r["hover_point_ids"]
                   for i in hovers[h]["iotd_ids"])
        out.total_length_m += length
        out.total_energy_j += energy
        reserve = uav.get("reserve_pct", 0.0)
        usable = uav["battery_wh"] * 3600 * (1 - reserve / 100)
        if energy > usable * (1 + 1e-9):
            less = f" less its {reserve:g}% reserve" if reserve else ""
            out.problems.append(f"UAV {r['uav']}: {energy / 3600:.3f} Wh over the battery"
                                f"{less} ({usable / 3600:.3f} Wh)")
        if data > uav["storage_mb"] * (1 + 1e-9):
            out.problems.append(f"UAV {r['uav']}: {data:.3f} MB over the storage")
        if abs(length - r["length_m"]) > 1e-6 * max(1.0, length):
            out.problems.append(f"UAV {r['uav']}: length {r['length_m']}, recounted {length}")
        out.problems += _check_legs(r["uav"], legs, _applying(zones, uav), margin)
        if bad_steps:
            out.problems.append(bad_steps)
        elif "steps" in r:
            out.problems += _recount_steps(r, legs, hovers, hover_energy, iotds, uav, rel)
    out.problems += schedule_problems(request, plan, rel)
    return out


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


def _check_legs(uav_no: int, legs: list[list[Point]], zones: list[dict], margin: float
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
                problems.append(f"UAV {uav_no} leg {j} ({leg[0]} -> {leg[-1]}, "
                                f"{len(leg) - 2} via steps) comes {line.distance(z['shape']):.6g}"
                                f" m from zone {z['id']!r}, margin {margin:g} m")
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
        given = [{**(f.get("properties") or {}), "polygon": f["geometry"],
                  "id": _feature_id(f, i)} for i, f in enumerate(given.get("features", []))]
    return [{"id": z["id"], "geometry": z["polygon"], "floor_m": z.get("floor_m", 0.0),
             "ceiling_m": z.get("ceiling_m")} for z in given]


def _feature_id(feature: dict, i: int) -> Any:
    """properties.id, else the feature's id, else zone-<index>."""
    for zid in ((feature.get("properties") or {}).get("id"), feature.get("id")):
        if zid is not None:
            return zid
    return f"zone-{i}"


def _shape(polygons: list[list[list[list[float]]]]) -> shapely.Geometry:
    """The union of polygons given as rings of positions (the first two numbers: x, y)."""
    return shapely.union_all([shapely.Polygon([p[:2] for p in rings[0]],
                                              [[p[:2] for p in r] for r in rings[1:]])
                              for rings in polygons])


def _zone_shapes(request: dict[str, Any], plan: dict[str, Any], types: dict[str, dict]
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
        z["shape"] = _shape(told["zones"][i]["xy"] if geographic else (
            [geometry["coordinates"]] if geometry["type"] == "Polygon"
            else geometry["coordinates"]))
        if _margin(request) <= 1e-6:
            z["core"] = z["shape"].buffer(-1e-6)  # its inside, for a margin of 0
    return zones, problems


def _margin(request: dict[str, Any]) -> float:
    return (request.get("airspace") or {}).get("margin_m", DEFAULT_MARGIN_M)


def _airspace_problems(zones: list[dict], told: dict | None, types: dict[str, dict],
                       margin: float) -> list[str]:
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
            problems.append(f"plan airspace zone {z['id']!r}: applies {t['applies']}, "
                            f"recounted {applies}")
    return problems


def _recount_steps(route: dict, legs: list[list[Point]], hovers: dict,
                   hover_energy: dict, iotds: dict, uav: dict, rel: float) -> list[str]:
    """The route's timeline, step by step: positions, times, distance, energy, battery and
    data on board, recounted from the legs (through their via steps) and the hover points.
    A via step is a bend in flight: no hold, no hover point."""
    steps = route["steps"]
    ids = iter(route["hover_point_ids"])
    where = [legs[0][0], *(p for leg in legs for p in leg[1:])]  # one per step
    problems = []
    battery = uav["battery_wh"] * 3600
    dist = energy = data = 0.0
    t = steps[0]["arrival_s"] if steps else 0.0  # a sortie: when its airframe takes off
    for j, (step, here) in enumerate(zip(steps, where, strict=True)):
        if j > 0:
            leg = math.dist(where[j - 1], here)
            dist += leg
            t += leg / uav["speed_mps"]
            energy += uav["flight_power_w"] * leg / uav["speed_mps"]
        arrival = t
        if step["type"] == "hover":
            hid = next(ids)
            h = hovers[hid]
            if step["hover_point_id"] != hid:
                problems.append(f"UAV {route['uav']} step {j}: hover point "
                                f"{step['hover_point_id']}, route says {hid}")
            t += h["charge_s"] + h["collect_s"]
            energy += hover_energy[hid]
            data += sum(iotds[i]["data_mb"] for i in h["iotd_ids"])
        elif step["type"] == "via" and step.get("hover_point_id") is not None:
            problems.append(f"UAV {route['uav']} step {j}: a via step names hover point "
                            f"{step['hover_point_id']}")
        flying = step["type"] in ("hover", "via")
        want = {"x": here[0], "y": here[1], "arrival_s": arrival, "departure_s": t,
                "distance_m": dist, "energy_used_j": energy,
                "battery_left_j": battery - energy, "data_mb": data,
                "altitude_m": uav["altitude_m"] if flying else 0.0}
        for key, value in want.items():
            if abs(step[key] - value) > rel * max(1.0, abs(value)):
                problems.append(f"UAV {route['uav']} step {j}: {key} {step[key]}, "
                                f"recounted {value}")
    return problems
