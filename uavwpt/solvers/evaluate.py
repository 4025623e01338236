"""The evaluator: every figure of a plan and every violated constraint, in one place."""

from __future__ import annotations

import dataclasses
import itertools
from collections import Counter
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from ..schema.params import Params
from ..schema.plan import EnergyParts, Violation
from ..schema.request import Id
from ..units import j_to_wh
from .airspace.legs import Legs
from .allocation import allocate, collect_s
from .channel import (
    expected_gain,
    flight_energy_j,
    harvested_energy_j,
    hover_energy_j,
    hover_parts_j,
    mb_to_bits,
)
from .layout import FleetMember, Layout
from .wind.layout_air import Air
from .wind.wind_legs import Legs as AirLegs

REL_TOL = 1e-9


def energy_of_length_j(length_m: float, hover_energy_j: np.ndarray, params: Params) -> float:
    """Total energy of routes of this total length serving these hover points."""
    return route_energy_j(length_m, params.uav.flight_j_per_m, float(np.sum(hover_energy_j)))


def route_energy_j(length_m: float, flight_j_per_m: float, hover_energy_j: float) -> float:
    """A route's energy from its length and its hover points' energy (P^F len / v + sum e_k)."""
    return float(length_m) * flight_j_per_m + hover_energy_j


def route_violations(
    subject: str, energy_j: float, data_mb: float, battery_j: float, storage_mb: float
) -> list[Violation]:
    """A route over its battery or its storage (within the evaluator's tolerance)."""
    out = []
    if energy_j > battery_j * (1 + REL_TOL):
        out.append(
            Violation(
                kind="battery",
                subject=subject,
                detail=f"needs {j_to_wh(energy_j):.3f} Wh of {j_to_wh(battery_j):.3f} Wh",
            )
        )
    if data_mb > storage_mb * (1 + REL_TOL):
        out.append(
            Violation(
                kind="storage",
                subject=subject,
                detail=f"collects {data_mb:.3f} MB of {storage_mb:.3f} MB",
            )
        )
    return out


def fleet_violations(
    n_routes: int, max_uavs: int | None, subject: str = "fleet", what: str = "max_uavs"
) -> list[Violation]:
    """More routes than the request's max_uavs (or a fleet type's count)."""
    if max_uavs is None or n_routes <= max_uavs:
        return []
    return [
        Violation(
            kind="too_many_uavs", subject=subject, detail=f"{n_routes} routes for {what}={max_uavs}"
        )
    ]


@dataclass(frozen=True)
class TimelineStep:
    """One stop of a route's timeline: seconds from take-off; the cumulative figures as
    the UAV leaves the stop (at the end: as it lands). type: start, hover, via (a bend of a
    leg round a no-fly zone) or end."""

    type: Literal["start", "hover", "via", "end"]
    x: float
    y: float
    altitude_m: float
    arrival_s: float
    departure_s: float
    distance_m: float
    energy_used_j: float
    battery_left_j: float
    data_mb: float
    hover_point_id: Id | None = None
    # the leg that leaves the stop, in wind (None in still air with constant power)
    airspeed_mps: float | None = None
    ground_speed_mps: float | None = None
    heading_deg: float | None = None


@dataclass(frozen=True)
class RouteStart:
    """Where a route in flight starts (a re-plan): its position, the charge in its pack
    and the data on board; leg: its index among the legs' points (None: straight legs)."""

    xy: np.ndarray
    battery_j: float
    data_mb: float
    leg: int | None = None


@dataclass
class PlanEvaluation:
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
    steps: list[list[TimelineStep]]  # the timeline of each route
    # totals
    total: EnergyParts
    total_length_m: float
    violations: list[Violation]
    hover_type: np.ndarray | None = None  # per hover point: the fleet type serving it

    @property
    def feasible(self) -> bool:
        return not self.violations

    def durations_s(self) -> list[float]:
        """Each route's time from take-off to landing (its timeline's last arrival)."""
        return [steps[-1].arrival_s for steps in self.steps]


def hover_types(
    k: int, routes: list[list[int]], route_types: list[int], default: int
) -> np.ndarray:
    """The fleet type serving each hover point: its route's (default where none)."""
    out = np.full(k, default, dtype=np.int64)
    for route, t in zip(routes, route_types, strict=True):
        idx = np.asarray([h for h in route if 0 <= h < k], dtype=np.int64)
        out[idx] = t
    return out


def evaluate(
    layout: Layout,
    params: Params,
    hover_xy: np.ndarray,
    hover_ids: list[Id],
    labels: np.ndarray,
    routes: list[list[int]],
    charge_s: np.ndarray | None = None,
    excused: set[int] | None = None,
    max_uavs: int | None = None,
    route_types: list[int] | None = None,
    fleet: list[FleetMember] | None = None,
    legs: Legs | None = None,
    starts: list[RouteStart | None] | None = None,
) -> PlanEvaluation:
    """Figures of a plan.

    labels: hover index per IoTD (-1: not served); routes: hover indices per UAV;
    charge_s: T^E per hover point, for the type serving it (None: solve P1 here). IoTDs
    in `excused` are reported unassigned elsewhere with a reason; every other unserved
    IoTD is a violation. fleet (None: `params` and max_uavs at layout.depot) and
    route_types: each route's type, whose altitude, powers, battery, storage and depot
    its figures use. legs: the leg lengths and bends around no-fly zones, over hover_xy
    then the depots (None: straight legs). starts: per route, where a route in flight
    starts (None: at its depot, on a full pack).
    """
    if fleet is None:  # params flown from the layout's (design type's) depot
        fleet = [FleetMember("default", params, layout.fleet[layout.design].depot, max_uavs)]
    route_types = list(route_types) if route_types is not None else [0] * len(routes)
    k = hover_xy.shape[0]
    htype = hover_types(k, routes, route_types, layout.design if len(fleet) > 1 else 0)
    h = _hover_figures(layout, hover_xy, labels, htype, fleet, charge_s)
    served = labels >= 0
    violations = _coverage_violations(
        layout, labels, served, h.collect_s[served], routes, hover_ids, k, excused or set()
    )
    rf = _RouteFigures()
    for r, route in enumerate(routes):
        violations += rf.add(
            f"uav {r}",
            fleet[route_types[r]],
            route,
            layout,
            hover_xy,
            hover_ids,
            h,
            legs,
            starts[r] if starts else None,
        )
    for t, member in enumerate(fleet):
        n_t = sum(1 for r, route in enumerate(routes) if route and route_types[r] == t)
        violations += (
            fleet_violations(n_t, member.count)
            if len(fleet) == 1
            else fleet_violations(n_t, member.count, f"fleet {member.name}", "count")
        )
    total = EnergyParts(
        flight=sum(p.flight for p in rf.parts),
        hover=sum(p.hover for p in rf.parts),
        transfer=sum(p.transfer for p in rf.parts),
        total=0.0,
    )
    total.total = total.flight + total.hover + total.transfer
    return PlanEvaluation(
        h.data,
        h.charge_s,
        h.max_tc,
        h.e_hover,
        h.hover_part,
        h.transfer_part,
        h.collect_s,
        h.harvested,
        np.asarray(rf.lengths),
        np.asarray(rf.flights),
        np.asarray(rf.data),
        rf.parts,
        np.asarray(rf.used),
        rf.steps,
        total,
        float(sum(rf.lengths)),
        violations,
        htype,
    )


@dataclass
class _HoverFigures:
    """P1's figures of every hover point with the type serving it; per IoTD (nan when
    not served): its collect time and harvested energy."""

    data: np.ndarray
    charge_s: np.ndarray
    max_tc: np.ndarray
    e_hover: np.ndarray
    hover_part: np.ndarray
    transfer_part: np.ndarray
    collect_s: np.ndarray
    harvested: np.ndarray


def _hover_figures(
    layout: Layout,
    hover_xy: np.ndarray,
    labels: np.ndarray,
    htype: np.ndarray,
    fleet: list[FleetMember],
    charge_s: np.ndarray | None,
) -> _HoverFigures:
    """P1's figures with the serving type's parameters (charge_s: T^E per hover point;
    None: P1 solved here)."""
    k = hover_xy.shape[0]
    served = labels >= 0
    bits = mb_to_bits(layout.data_mb[served])
    charge_given = charge_s is not None
    charge = np.asarray(charge_s, dtype=float) if charge_given else np.zeros(k)
    tc = np.zeros(int(served.sum()))
    harvested_s = np.zeros(int(served.sum()))
    e_hover, hover_part, transfer_part = np.zeros(k), np.zeros(k), np.zeros(k)
    max_tc = np.zeros(k)
    served_labels = labels[served]
    for t, member in enumerate(fleet):
        mine = htype[served_labels] == t
        if not mine.any() and not (htype == t).any():
            continue
        p = member.params
        horizontal = np.hypot(*(layout.xy[served][mine] - hover_xy[served_labels[mine]]).T)
        gain = expected_gain(horizontal, p)
        if not charge_given:
            alloc = allocate(gain, bits[mine], served_labels[mine], k, p)
            charge = np.where(htype == t, alloc.charge_s, charge)
        tc[mine] = collect_s(gain, bits[mine], charge[served_labels[mine]], p)
        harvested_s[mine] = harvested_energy_j(gain, charge[served_labels[mine]], p)
        type_tc = np.zeros(k)
        np.maximum.at(type_tc, served_labels[mine], tc[mine])
        here = htype == t
        max_tc[here] = type_tc[here]
        e_hover[here] = hover_energy_j(charge, max_tc, p)[here]
        hp_part, tr_part = hover_parts_j(charge, max_tc, p)
        hover_part[here], transfer_part[here] = hp_part[here], tr_part[here]
    data = np.bincount(served_labels, weights=layout.data_mb[served], minlength=k)
    all_tc = np.full(layout.n, np.nan)
    all_tc[served] = tc
    harvested = np.full(layout.n, np.nan)
    harvested[served] = harvested_s
    return _HoverFigures(
        data, charge, max_tc, e_hover, hover_part, transfer_part, all_tc, harvested
    )


@dataclass
class _RouteFigures:
    """Each route's length, flight time, data, energy parts, battery share and steps."""

    lengths: list[float] = field(default_factory=list)
    flights: list[float] = field(default_factory=list)
    data: list[float] = field(default_factory=list)
    parts: list[EnergyParts] = field(default_factory=list)
    used: list[float] = field(default_factory=list)
    steps: list[list[TimelineStep]] = field(default_factory=list)

    def add(
        self,
        name: str,
        member: FleetMember,
        route: list[int],
        layout: Layout,
        hover_xy: np.ndarray,
        hover_ids: list[Id],
        h: _HoverFigures,
        legs: Legs | None,
        start: RouteStart | None = None,
    ) -> list[Violation]:
        """The next route's figures; returns its battery and storage violations."""
        k = hover_xy.shape[0]
        u = member.params.uav
        depot = layout.depots_xy[member.depot]
        idx = np.asarray([x for x in route if 0 <= x < k], dtype=np.int64)
        begin = k + member.depot if start is None or start.leg is None else start.leg
        flown = None if legs is None else flown_legs(legs, begin, idx, k + member.depot)
        if layout.air is not None:
            steps = air_timeline(
                layout.air,
                _type_index(layout, member),
                depot,
                hover_xy,
                [hover_ids[x] for x in idx],
                idx,
                h,
                member.params,
                flown,
                start,
            )
            return self._count(name, member, steps, h, idx, start)
        self.steps.append(
            timeline(
                depot,
                hover_xy,
                [hover_ids[x] for x in idx],
                idx,
                h.charge_s + h.max_tc,
                h.e_hover,
                h.data,
                member.params,
                flown,
                start,
            )
        )
        if flown is None:
            first = depot if start is None else start.xy
            pts = np.vstack([first, hover_xy[idx], depot])
            length = float(np.hypot(*np.diff(pts, axis=0).T).sum())
        else:
            length = float(np.cumsum(flown[0])[-1])
        e = EnergyParts(
            flight=float(flight_energy_j(length, member.params)),
            hover=float(h.hover_part[idx].sum()),
            transfer=float(h.transfer_part[idx].sum()),
            total=0.0,
        )
        e.total = e.flight + e.hover + e.transfer
        self.lengths.append(length)
        self.flights.append(length / u.speed_mps)
        return self._close(name, member, e, h, idx, start)

    def _count(
        self,
        name: str,
        member: FleetMember,
        steps: list[TimelineStep],
        h: _HoverFigures,
        idx: np.ndarray,
        start: RouteStart | None,
    ) -> list[Violation]:
        """A route in wind: its figures from its timeline (the legs as flown)."""
        self.steps.append(steps)
        hovering = float(sum(s.departure_s - s.arrival_s for s in steps if s.type == "hover"))
        spent = steps[-1].energy_used_j - float(h.e_hover[idx].sum())
        e = EnergyParts(
            flight=spent,
            hover=float(h.hover_part[idx].sum()),
            transfer=float(h.transfer_part[idx].sum()),
            total=0.0,
        )
        e.total = e.flight + e.hover + e.transfer
        self.lengths.append(steps[-1].distance_m)
        self.flights.append(steps[-1].arrival_s - hovering)
        return self._close(name, member, e, h, idx, start)

    def _close(
        self,
        name: str,
        member: FleetMember,
        e: EnergyParts,
        h: _HoverFigures,
        idx: np.ndarray,
        start: RouteStart | None,
    ) -> list[Violation]:
        """The route's data, energy and battery share, and its violations."""
        u = member.params.uav
        self.data.append(float(h.data[idx].sum()))
        self.parts.append(e)
        if start is None:
            self.used.append(e.total / u.battery_j)
            return route_violations(name, e.total, self.data[-1], u.usable_j, u.storage_mb)
        # in flight: the pack as it is, less the reserve; the storage less what is on board
        self.used.append((u.battery_j - start.battery_j + e.total) / u.battery_j)
        return route_violations(
            name,
            e.total,
            self.data[-1],
            start.battery_j - (u.battery_j - u.usable_j),
            u.storage_mb - start.data_mb,
        )


def _coverage_violations(
    layout: Layout,
    labels: np.ndarray,
    served: np.ndarray,
    tc: np.ndarray,
    routes: list[list[int]],
    hover_ids: list[Id],
    k: int,
    excused: set[int],
) -> list[Violation]:
    """IoTDs unserved or unable to upload, hover points visited twice, never or unknown."""
    violations: list[Violation] = []
    for i in np.flatnonzero(~served):
        if int(i) not in excused:
            violations.append(
                Violation(
                    kind="iotd_unserved",
                    subject=str(layout.ids[i]),
                    detail="IoTD has no hover point",
                )
            )
    for i in np.flatnonzero(served)[~np.isfinite(tc)]:
        violations.append(
            Violation(
                kind="charge_too_short",
                subject=str(layout.ids[i]),
                detail="the charge time leaves too little energy to upload the data",
            )
        )
    visits = Counter(h for r in routes for h in r)
    has_iotds = np.bincount(labels[served], minlength=k) > 0
    for h in range(k):
        if visits[h] > 1:
            violations.append(
                Violation(
                    kind="hover_visited_twice",
                    subject=str(hover_ids[h]),
                    detail=f"visited {visits[h]} times",
                )
            )
        if visits[h] == 0 and has_iotds[h]:
            violations.append(
                Violation(
                    kind="hover_not_visited",
                    subject=str(hover_ids[h]),
                    detail="serves IoTDs but no route visits it",
                )
            )
    bad = [h for h in visits if not 0 <= h < k]
    if bad:
        violations.append(
            Violation(
                kind="unknown_hover",
                subject=str(bad[:5]),
                detail="routes name hover points that do not exist",
            )
        )
    return violations


def flown_legs(
    legs: Legs, depot: int, route: np.ndarray, end: int | None = None
) -> tuple[np.ndarray, list[np.ndarray]]:
    """Each leg's length and bends on depot, route, end (indices into `legs`; end: the
    depot when not given)."""
    seq = np.r_[depot, route, depot if end is None else end].astype(np.int64)
    return (
        legs.dist[seq[:-1], seq[1:]],
        [legs.path(int(a), int(b)) for a, b in itertools.pairwise(seq.tolist())],
    )


def timeline(
    depot: np.ndarray,
    hover_xy: np.ndarray,
    ids: list[Id],
    route: np.ndarray,
    hover_s: np.ndarray,
    hover_j: np.ndarray,
    data_mb: np.ndarray,
    params: Params,
    flown: tuple[np.ndarray, list[np.ndarray]] | None = None,
    start: RouteStart | None = None,
) -> list[TimelineStep]:
    """A route's steps: take-off, each hover (hover_s long, hover_j spent, data_mb
    collected), landing; flight at the UAV's speed and energy per metre. flown: the legs'
    lengths and bends (`flown_legs`) where zones bend them; a bend is a `via` step.
    start: a route in flight starts there (at its altitude, with its pack and data)."""
    u = params.uav
    first = depot if start is None else start.xy
    pts = np.vstack([first, hover_xy[route], depot])
    legs = np.hypot(*np.diff(pts, axis=0).T) if flown is None else flown[0]
    t = dist = energy = 0.0
    battery = u.battery_j if start is None else start.battery_j
    data = 0.0 if start is None else start.data_mb
    out = [
        TimelineStep(
            type="start",
            x=float(first[0]),
            y=float(first[1]),
            altitude_m=0.0 if start is None else u.altitude_m,
            arrival_s=0.0,
            departure_s=0.0,
            distance_m=0.0,
            energy_used_j=0.0,
            battery_left_j=battery,
            data_mb=data,
        )
    ]

    def bends(j: int) -> float:
        """via steps of leg j; returns the metres flown on it up to its last bend."""
        if flown is None or not len(flown[1][j]):
            return 0.0
        nonlocal t, energy
        here, done = pts[j], 0.0
        for b in flown[1][j]:
            seg = float(np.hypot(*(b - here)))
            done += seg
            t += seg / u.speed_mps
            energy += seg * u.flight_j_per_m
            out.append(
                TimelineStep(
                    type="via",
                    x=float(b[0]),
                    y=float(b[1]),
                    altitude_m=u.altitude_m,
                    arrival_s=t,
                    departure_s=t,
                    distance_m=dist + done,
                    energy_used_j=energy,
                    battery_left_j=battery - energy,
                    data_mb=data,
                )
            )
            here = b
        return done

    for j, h in enumerate(route):
        done = bends(j)
        dist += float(legs[j])
        t += float(legs[j] - done) / u.speed_mps
        energy += float(legs[j] - done) * u.flight_j_per_m
        arrival = t
        t += float(hover_s[h])
        energy += float(hover_j[h])
        data += float(data_mb[h])
        out.append(
            TimelineStep(
                type="hover",
                hover_point_id=ids[j],
                x=float(pts[j + 1, 0]),
                y=float(pts[j + 1, 1]),
                altitude_m=u.altitude_m,
                arrival_s=arrival,
                departure_s=t,
                distance_m=dist,
                energy_used_j=energy,
                battery_left_j=battery - energy,
                data_mb=data,
            )
        )
    done = bends(len(route))
    dist += float(legs[-1])
    t += float(legs[-1] - done) / u.speed_mps
    energy += float(legs[-1] - done) * u.flight_j_per_m
    out.append(_landing(depot, t, dist, energy, battery, data))
    return out


def _landing(
    depot: np.ndarray, t: float, distance: float, energy: float, battery: float, data: float
) -> TimelineStep:
    """A route's last step: landed at its depot."""
    return TimelineStep(
        type="end",
        x=float(depot[0]),
        y=float(depot[1]),
        altitude_m=0.0,
        arrival_s=t,
        departure_s=t,
        distance_m=distance,
        energy_used_j=energy,
        battery_left_j=battery - energy,
        data_mb=data,
    )


def air_timeline(
    air: Air,
    t: int,
    depot: np.ndarray,
    hover_xy: np.ndarray,
    ids: list[Id],
    route: np.ndarray,
    h: _HoverFigures,
    params: Params,
    flown: tuple[np.ndarray, list[np.ndarray]] | None = None,
    start: RouteStart | None = None,
) -> list[TimelineStep]:
    """`timeline` in wind: each straight piece (a leg, or a leg's stretch between its
    bends) flown by type t at its own airspeed, ground speed and heading."""
    u = params.uav
    first = depot if start is None else start.xy
    stops = np.vstack([first, hover_xy[route], depot])
    ways = [
        np.vstack([stops[j], *([] if flown is None else [flown[1][j]]), stops[j + 1]])
        for j in range(stops.shape[0] - 1)
    ]
    pieces = air.fly(t, np.vstack([w[:-1] for w in ways]), np.vstack([w[1:] for w in ways]))
    hover_s = h.charge_s + h.max_tc
    clock = distance = energy = arrived = 0.0
    battery = u.battery_j if start is None else start.battery_j
    data = 0.0 if start is None else start.data_mb
    out: list[TimelineStep] = []
    p = 0
    for j, way in enumerate(ways):
        for b in range(way.shape[0] - 1):
            kind = "via" if b else ("start" if j == 0 else "hover")
            altitude = 0.0 if kind == "start" and start is None else u.altitude_m
            step = _stop(kind, way[b], altitude, clock, distance, energy, battery, data, pieces, p)
            if kind == "hover":
                step = dataclasses.replace(step, hover_point_id=ids[j - 1], arrival_s=arrived)
            out.append(step)
            distance += float(pieces.length_m[p])
            clock += float(pieces.seconds[p])
            energy += float(pieces.joules[p])
            p += 1
        arrived = clock
        if j < len(route):
            clock += float(hover_s[route[j]])
            energy += float(h.e_hover[route[j]])
            data += float(h.data[route[j]])
    return [*out, _landing(depot, clock, distance, energy, battery, data)]


def _stop(
    kind: str,
    xy: np.ndarray,
    altitude: float,
    clock: float,
    distance: float,
    energy: float,
    battery: float,
    data: float,
    pieces: AirLegs,
    p: int,
) -> TimelineStep:
    """A stop of a route in wind, with the piece p that leaves it."""

    def finite(v: float) -> float | None:
        return float(v) if np.isfinite(v) else None

    return TimelineStep(
        type=kind,  # type: ignore[arg-type]
        x=float(xy[0]),
        y=float(xy[1]),
        altitude_m=altitude,
        arrival_s=clock,
        departure_s=clock,
        distance_m=distance,
        energy_used_j=energy,
        battery_left_j=battery - energy,
        data_mb=data,
        airspeed_mps=finite(pieces.airspeed_mps[p]),
        ground_speed_mps=finite(pieces.ground_speed_mps[p]),
        heading_deg=finite(pieces.heading_deg[p]),
    )


def _type_index(layout: Layout, member: FleetMember) -> int:
    """The fleet type a member is (by its name; the first for a stand-in)."""
    return next((t for t, m in enumerate(layout.fleet) if m.name == member.name), 0)
