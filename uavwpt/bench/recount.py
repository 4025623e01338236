"""An independent recount of a plan, from its JSON and the request alone.

Plain-Python arithmetic straight from docs/model.md, sharing no code with the solvers, so that
a benchmark's "feasible" does not rest on the evaluator it is checking.
"""

from __future__ import annotations

import itertools
import math
from collections import Counter
from dataclasses import dataclass, field
from typing import Any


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
        length = sum(math.dist(a, b) for a, b in itertools.pairwise(pts))
        energy = (uav["flight_power_w"] * length / uav["speed_mps"]
                  + sum(hover_energy[h] for h in r["hover_point_ids"]))
        data = sum(iotds[i]["data_mb"] for h in r["hover_point_ids"]
                   for i in hovers[h]["iotd_ids"])
        out.total_length_m += length
        out.total_energy_j += energy
        if energy > uav["battery_wh"] * 3600 * (1 + 1e-9):
            out.problems.append(f"UAV {r['uav']}: {energy / 3600:.3f} Wh over the battery")
        if data > uav["storage_mb"] * (1 + 1e-9):
            out.problems.append(f"UAV {r['uav']}: {data:.3f} MB over the storage")
        if abs(length - r["length_m"]) > 1e-6 * max(1.0, length):
            out.problems.append(f"UAV {r['uav']}: length {r['length_m']}, recounted {length}")
        if "steps" in r:
            out.problems += _recount_steps(r, pts, hovers, hover_energy, iotds, uav, rel)
    return out


def _recount_steps(route: dict, pts: list[tuple[float, float]], hovers: dict,
                   hover_energy: dict, iotds: dict, uav: dict, rel: float) -> list[str]:
    """The route's timeline, step by step: positions, times, distance, energy, battery and
    data on board, recounted from the legs and the hover points."""
    steps = route["steps"]
    ids = route["hover_point_ids"]
    kinds = [s["type"] for s in steps]
    if kinds != ["start", *["hover"] * len(ids), "end"]:
        return [f"UAV {route['uav']}: steps {kinds}"]
    problems = []
    battery = uav["battery_wh"] * 3600
    t = dist = energy = data = 0.0
    for j, step in enumerate(steps):
        if j > 0:
            leg = math.dist(pts[j - 1], pts[j])
            dist += leg
            t += leg / uav["speed_mps"]
            energy += uav["flight_power_w"] * leg / uav["speed_mps"]
        arrival = t
        if step["type"] == "hover":
            h = hovers[ids[j - 1]]
            if step["hover_point_id"] != ids[j - 1]:
                problems.append(f"UAV {route['uav']} step {j}: hover point "
                                f"{step['hover_point_id']}, route says {ids[j - 1]}")
            t += h["charge_s"] + h["collect_s"]
            energy += hover_energy[ids[j - 1]]
            data += sum(iotds[i]["data_mb"] for i in h["iotd_ids"])
        want = {"x": pts[j][0], "y": pts[j][1], "arrival_s": arrival, "departure_s": t,
                "distance_m": dist, "energy_used_j": energy,
                "battery_left_j": battery - energy, "data_mb": data,
                "altitude_m": uav["altitude_m"] if step["type"] == "hover" else 0.0}
        for key, value in want.items():
            if abs(step[key] - value) > rel * max(1.0, abs(value)):
                problems.append(f"UAV {route['uav']} step {j}: {key} {step[key]}, "
                                f"recounted {value}")
    return problems
