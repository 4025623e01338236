"""The evaluator: every figure of a plan and every violated constraint, in one place."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

import numpy as np

from .allocation import allocate, collect_s
from .channel import (
    expected_gain,
    flight_energy_j,
    harvested_energy_j,
    hover_energy_j,
    hover_parts_j,
    mb_to_bits,
)
from .layout import Id, LayoutArrays
from .params import J_PER_WH, Params
from .plan import EnergyParts, Step, Violation

REL_TOL = 1e-9


def energy_of_length_j(length_m: float, hover_energy_j: np.ndarray, params: Params) -> float:
    """Total energy of routes of this total length serving these hover points."""
    return route_energy_j(length_m, params.uav.flight_j_per_m, float(np.sum(hover_energy_j)))


def route_energy_j(length_m: float, flight_j_per_m: float, hover_energy_j: float) -> float:
    """A route's energy from its length and its hover points' energy (P^F len / v + sum e_k)."""
    return float(length_m) * flight_j_per_m + hover_energy_j


def route_violations(subject: str, energy_j: float, data_mb: float, battery_j: float,
                     storage_mb: float) -> list[Violation]:
    """A route over its battery or its storage (within the evaluator's tolerance)."""
    out = []
    if energy_j > battery_j * (1 + REL_TOL):
        out.append(Violation(kind="battery", subject=subject,
                             detail=f"needs {energy_j / J_PER_WH:.3f} Wh of "
                                    f"{battery_j / J_PER_WH:.3f} Wh"))
    if data_mb > storage_mb * (1 + REL_TOL):
        out.append(Violation(kind="storage", subject=subject,
                             detail=f"collects {data_mb:.3f} MB of {storage_mb:.3f} MB"))
    return out


def fleet_violations(n_routes: int, max_uavs: int | None) -> list[Violation]:
    """More routes than the request's max_uavs."""
    if max_uavs is None or n_routes <= max_uavs:
        return []
    return [Violation(kind="too_many_uavs", subject="fleet",
                      detail=f"{n_routes} routes for max_uavs={max_uavs}")]


@dataclass
class Evaluation:
    # per hover point
    hover_data_mb: np.ndarray
    charge_s: np.ndarray
    max_collect_s: np.ndarray
    hover_energy_j: np.ndarray
    hover_part_j: np.ndarray
    transfer_part_j: np.ndarray
    # per IoTD (nan where unassigned)
    collect_s: np.ndarray
    harvested_j: np.ndarray
    # per route
    length_m: np.ndarray
    flight_s: np.ndarray
    route_data_mb: np.ndarray
    route_energy: list[EnergyParts]
    battery_used: np.ndarray
    steps: list[list[Step]]  # the timeline of each route
    # totals
    total: EnergyParts
    total_length_m: float
    violations: list[Violation]

    @property
    def feasible(self) -> bool:
        return not self.violations


def evaluate(layout: LayoutArrays, params: Params, hover_xy: np.ndarray, hover_ids: list[Id],
             labels: np.ndarray, routes: list[list[int]], charge_s: np.ndarray | None = None,
             excused: set[int] | None = None, max_uavs: int | None = None) -> Evaluation:
    """Figures of a plan.

    labels: hover index per IoTD (-1: not served); routes: hover indices per UAV;
    charge_s: T^E per hover point (None: solve P1 here). IoTDs in `excused` are reported
    unassigned elsewhere with a reason; every other unserved IoTD is a violation.
    """
    u = params.uav
    k = hover_xy.shape[0]
    served = labels >= 0
    horizontal = np.hypot(*(layout.xy[served] - hover_xy[labels[served]]).T)
    gain = expected_gain(horizontal, params)
    bits = mb_to_bits(layout.data_mb[served])
    if charge_s is None:
        charge_s = allocate(gain, bits, labels[served], k, params).charge_s
    charge_s = np.asarray(charge_s, dtype=float)
    tc = collect_s(gain, bits, charge_s[labels[served]], params)
    max_tc = np.zeros(k)
    np.maximum.at(max_tc, labels[served], tc)
    e_hover = hover_energy_j(charge_s, max_tc, params)
    hover_part, transfer_part = hover_parts_j(charge_s, max_tc, params)
    data = np.bincount(labels[served], weights=layout.data_mb[served], minlength=k)
    all_tc = np.full(layout.n, np.nan)
    all_tc[served] = tc
    harvested = np.full(layout.n, np.nan)
    harvested[served] = harvested_energy_j(gain, charge_s[labels[served]], params)

    violations: list[Violation] = []
    excused = excused or set()
    for i in np.flatnonzero(~served):
        if int(i) not in excused:
            violations.append(Violation(kind="iotd_unserved", subject=str(layout.ids[i]),
                                        detail="IoTD has no hover point"))
    for i in np.flatnonzero(served)[~np.isfinite(tc)]:
        violations.append(Violation(kind="charge_too_short", subject=str(layout.ids[i]),
                                    detail="the charge time leaves too little energy to "
                                           "upload the data"))
    visits = Counter(h for r in routes for h in r)
    has_iotds = np.bincount(labels[served], minlength=k) > 0
    for h in range(k):
        if visits[h] > 1:
            violations.append(Violation(kind="hover_visited_twice", subject=str(hover_ids[h]),
                                        detail=f"visited {visits[h]} times"))
        if visits[h] == 0 and has_iotds[h]:
            violations.append(Violation(kind="hover_not_visited", subject=str(hover_ids[h]),
                                        detail="serves IoTDs but no route visits it"))
    bad = [h for h in visits if not 0 <= h < k]
    if bad:
        violations.append(Violation(kind="unknown_hover", subject=str(bad[:5]),
                                    detail="routes name hover points that do not exist"))
    lengths, flights, rdata, parts, used, steps = [], [], [], [], [], []
    for r, route in enumerate(routes):
        idx = np.asarray([h for h in route if 0 <= h < k], dtype=np.int64)
        steps.append(timeline(layout.depot, hover_xy, [hover_ids[h] for h in idx], idx,
                              charge_s + max_tc, e_hover, data, params))
        pts = np.vstack([layout.depot, hover_xy[idx], layout.depot])
        length = float(np.hypot(*np.diff(pts, axis=0).T).sum())
        e = EnergyParts(flight=float(flight_energy_j(length, params)),
                        hover=float(hover_part[idx].sum()),
                        transfer=float(transfer_part[idx].sum()), total=0.0)
        e.total = e.flight + e.hover + e.transfer
        lengths.append(length)
        flights.append(length / u.speed_mps)
        rdata.append(float(data[idx].sum()))
        parts.append(e)
        used.append(e.total / u.battery_j)
        violations += route_violations(f"uav {r}", e.total, rdata[-1], u.battery_j,
                                       u.storage_mb)
    violations += fleet_violations(sum(1 for r in routes if r), max_uavs)
    total = EnergyParts(flight=sum(p.flight for p in parts), hover=sum(p.hover for p in parts),
                        transfer=sum(p.transfer for p in parts), total=0.0)
    total.total = total.flight + total.hover + total.transfer
    return Evaluation(data, charge_s, max_tc, e_hover, hover_part, transfer_part, all_tc,
                      harvested, np.asarray(lengths), np.asarray(flights), np.asarray(rdata),
                      parts, np.asarray(used), steps, total, float(sum(lengths)), violations)


def timeline(depot: np.ndarray, hover_xy: np.ndarray, ids: list[Id], route: np.ndarray,
             hover_s: np.ndarray, hover_j: np.ndarray, data_mb: np.ndarray,
             params: Params) -> list[Step]:
    """A route's steps: take-off, each hover (hover_s long, hover_j spent, data_mb
    collected), landing; flight at the UAV's speed and energy per metre."""
    u = params.uav
    pts = np.vstack([depot, hover_xy[route], depot])
    legs = np.hypot(*np.diff(pts, axis=0).T)
    t = dist = energy = data = 0.0
    out = [Step(type="start", x=float(depot[0]), y=float(depot[1]), altitude_m=0.0,
                arrival_s=0.0, departure_s=0.0, distance_m=0.0, energy_used_j=0.0,
                battery_left_j=u.battery_j, data_mb=0.0)]
    for j, h in enumerate(route):
        dist += float(legs[j])
        t += float(legs[j]) / u.speed_mps
        energy += float(legs[j]) * u.flight_j_per_m
        arrival = t
        t += float(hover_s[h])
        energy += float(hover_j[h])
        data += float(data_mb[h])
        out.append(Step(type="hover", hover_point_id=ids[j], x=float(pts[j + 1, 0]),
                        y=float(pts[j + 1, 1]), altitude_m=u.altitude_m, arrival_s=arrival,
                        departure_s=t, distance_m=dist, energy_used_j=energy,
                        battery_left_j=u.battery_j - energy, data_mb=data))
    dist += float(legs[-1])
    t += float(legs[-1]) / u.speed_mps
    energy += float(legs[-1]) * u.flight_j_per_m
    out.append(Step(type="end", x=float(depot[0]), y=float(depot[1]), altitude_m=0.0,
                    arrival_s=t, departure_s=t, distance_m=dist, energy_used_j=energy,
                    battery_left_j=u.battery_j - energy, data_mb=data))
    return out
