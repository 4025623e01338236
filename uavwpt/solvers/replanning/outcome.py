"""A re-plan, end to end: the previous plan read and checked, what remains, the routes
repaired and improved, the plan with its `changes` (docs/replan.md)."""

from __future__ import annotations

import dataclasses
import time
from dataclasses import asdict

import numpy as np

from ... import __version__
from ...schema.plan import (
    Added,
    AllocationOut,
    Changes,
    Dropped,
    HoverPointOut,
    Moved,
    Released,
    Solver,
)
from ...schema.reasons import Reason
from ..evaluate import evaluate, hover_types
from ..layout import Layout
from ..serving import allocate_by_type, serving_charge_s
from ..solution import ServedBefore, Solution, Vehicle
from ..sorties.crew import Crew
from ..sorties.schedule import InFlight, Schedule, schedule_routes
from .previous import PreviousPlan
from .remaining import Remaining, remaining_work
from .replanner import (
    REPLAN_ANNEALING,
    RouteSearch,
    anneal,
    fill_new_routes,
    improve,
    insert_pool,
    off_routes,
    route_search,
)


def replan(layout: Layout) -> Solution:
    """Plan the layout again from its previous plan and fleet state; with airframes, the
    routes in flight stay on theirs and the others are sortied after them."""
    t0 = time.perf_counter()
    prev = layout.previous
    assert prev is not None
    rem = remaining_work(layout, prev)
    allocs = allocate_by_type(rem.layout, rem.hp)
    s = route_search(layout, rem, allocs, prev.disruption_j)
    pool = off_routes(s)
    fresh = s.copy()
    left_out = insert_pool(s, layout, rem, prev, pool)
    repaired = (s.energy_j(), s.change_count())
    t = time.perf_counter()
    passes = improve(s)
    if pool:  # the other repair: what is not on a route in new routes first
        fresh_left = fill_new_routes(fresh, layout, rem, prev, pool)
        fresh_passes = improve(fresh)
        if (len(fresh_left), fresh.objective()) < (len(left_out), s.objective() - 1e-6):
            s, left_out, passes = fresh, fresh_left, fresh_passes
    if pool or rem.dropped:  # something to place or room made: a wider search
        s = anneal(s, layout, prev, REPLAN_ANNEALING)
    timings = {"repair": (t - t0) * 1e3, "route": (time.perf_counter() - t) * 1e3}
    solution = _solution(layout, rem, prev, s, allocs, left_out, timings, passes, t0)
    return dataclasses.replace(
        solution,
        changes=_changes(layout, rem, prev, s, left_out, repaired),
        schedule=_schedule(layout, prev, solution),
    )


def _schedule(layout: Layout, prev: PreviousPlan, solution: Solution) -> Schedule | None:
    """With airframes: every route on one of its type's, those in flight on their own."""
    if all(m.params.uav.airframes is None for m in layout.fleet):
        return None
    return schedule_routes(
        solution.route_types,
        solution.evaluation.durations_s(),
        [Crew.of(m.params.uav) for m in layout.fleet],
        flying=[_in_flight(layout, prev, solution, t) for t in range(len(layout.fleet))],
    )


def _in_flight(layout: Layout, prev: PreviousPlan, solution: Solution, t: int) -> InFlight | None:
    """Type t's airframes now: each with the route it flies (the previous plan's airframe
    of that route where it names a free one, else the first free), none, or None when its
    UAV was lost. None when the type's airframes are unlimited."""
    member = layout.fleet[t]
    count = member.params.uav.airframes
    if count is None:
        return None
    frames: InFlight = [[] for _ in range(count)]

    def named(uav: int) -> int | None:
        name = prev.routes[uav].airframe if uav in prev.routes else None
        tail = (name or "").removeprefix(f"{member.name}-")
        a = int(tail) - 1 if name and tail != name and tail.isdecimal() else -1
        return a if 0 <= a < count else None

    for uav, st in sorted(prev.state.items()):
        a = named(uav)
        if st.status == "lost" and prev.route_type.get(uav) == t and a is not None:
            frames[a] = None
    vehicles = solution.vehicles or ()
    flying = [
        (i, v.uav)
        for i, (v, rt) in enumerate(zip(vehicles, solution.route_types, strict=True))
        if rt == t and v.flying
    ]
    unnamed = []
    for i, uav in flying:  # those on the airframe the previous plan names first
        a = named(uav)
        if a is not None and frames[a] == []:
            frames[a] = [i]
        else:
            unnamed.append(i)
    for i in unnamed:  # the checks refuse more in flight than airframes
        free = [b for b, f in enumerate(frames) if f == []] or [
            b for b, f in enumerate(frames) if f is None
        ]
        frames[free[0]] = [i]
    return frames


def _flies(s: RouteSearch, r: int) -> bool:
    """Whether row r is a route of the re-plan: in flight, or with hover points."""
    return bool(s.started[r] or s.size[r] > 0)


def _solution(
    layout: Layout,
    rem: Remaining,
    prev: PreviousPlan,
    s: RouteSearch,
    allocs,
    left_out: dict[int, Reason],
    timings: dict[str, float],
    passes: int,
    t0: float,
) -> Solution:
    """The solution of the remaining work, with what was served before."""
    rows = [r for r in range(len(s.vehicles)) if _flies(s, r)]
    routes = [s.R[r, 1 : s.size[r] + 1].tolist() for r in rows]
    route_types = [int(s.rtype[r]) for r in rows]
    hp = rem.hp
    labels = hp.labels.copy()
    unassigned = dict(rem.unassigned)
    left_with: dict[int, int] = {}
    for p, why in left_out.items():
        for i in np.flatnonzero(labels == p).tolist():
            unassigned[i], left_with[i], labels[i] = why, p, -1
    htype = hover_types(hp.xy.shape[0], routes, route_types, layout.design)
    starts = [s.vehicles[r].start for r in rows]
    ev = evaluate(
        rem.layout,
        layout.params,
        hp.xy,
        hp.ids,
        labels,
        routes,
        serving_charge_s(allocs, htype),
        excused=set(unassigned),
        route_types=route_types,
        fleet=layout.fleet,
        legs=s.legs,
        starts=starts,
    )
    solver = Solver(
        method="replan",
        version=__version__,
        iterations=passes,
        stopped_by="converged",
        start="repaired previous plan",
    )
    vehicles = tuple(
        Vehicle(
            uav=v.uav,
            flying=v.start is not None,
            served_hover_point_ids=tuple(v.served),
            previous_end_s=v.previous_end_s,
            was_at_s=v.was_at_s,
        )
        for v in (s.vehicles[r] for r in rows)
    )
    return Solution(
        iotds=rem.layout,
        hover_points=hp,
        labels=labels,
        routes=tuple(tuple(r) for r in routes),
        route_types=tuple(route_types),
        evaluation=ev,
        unassigned=unassigned,
        left_with=left_with,
        solver=solver,
        timings_ms=timings,
        legs=s.legs,
        started_s=t0,
        vehicles=vehicles,
        served_before=_served_before(layout, rem, prev),
    )


def _served_before(layout: Layout, rem: Remaining, prev: PreviousPlan) -> ServedBefore:
    """The hover points served before the re-plan, and their IoTDs still in the request,
    with the previous plan's figures."""
    here = {layout.ids[i] for i in rem.served_iotds}
    hover_points, allocations = [], []
    for h in rem.served_hover:
        hover = prev.hover[h]
        members = [i for i in hover.iotd_ids if i in here]
        hover_points.append(
            HoverPointOut(
                lat=hover.lat,
                lon=hover.lon,
                id=hover.id,
                x=hover.x,
                y=hover.y,
                uav_type=hover.uav_type,
                iotd_ids=members,
                data_mb=hover.data_mb,
                charge_s=hover.charge_s,
                collect_s=hover.collect_s,
                energy_j=hover.energy_j,
                served_before=True,
            )
        )
        allocations += [AllocationOut(**asdict(prev.allocation[i])) for i in members]
    return ServedBefore(tuple(hover_points), tuple(allocations))


def _changes(
    layout: Layout,
    rem: Remaining,
    prev: PreviousPlan,
    s: RouteSearch,
    left_out: dict[int, Reason],
    repaired: tuple[float, int],
) -> Changes:
    """What the re-plan changed, route by route and hover point by hover point."""
    row_of = {int(p): r for r in range(len(s.vehicles)) for p in s.R[r, 1 : s.size[r] + 1]}
    uav = [v.uav for v in s.vehicles]
    moved, added, released, dropped = [], [], [], list(rem.dropped)
    for p, pend in enumerate(rem.pending):
        to = uav[row_of[p]] if p in row_of else None
        iotds = [layout.ids[i] for i in pend.iotds]
        if pend.new:
            added.append(Added(hover_point_id=pend.id, to_route=to, iotd_ids=iotds))
        elif pend.released_from is not None:
            released.append(
                Released(
                    hover_point_id=pend.id,
                    from_route=pend.released_from,
                    to_route=to,
                    iotd_ids=iotds,
                    data_lost=pend.data_lost,
                )
            )
        elif to is None:
            dropped.append(
                Dropped(
                    hover_point_id=pend.id,
                    from_route=pend.from_uav if pend.from_uav >= 0 else None,
                    reason=left_out[p].text,
                )
            )
        elif pend.from_uav != to:
            moved.append(
                Moved(
                    hover_point_id=pend.id,
                    from_route=pend.from_uav if pend.from_uav >= 0 else _landed_from(prev, pend.id),
                    to_route=to,
                )
            )
    reordered = [
        uav[r]
        for r in range(len(s.vehicles))
        if r < len(rem.vehicles) and s.reordered(r, started_only=False)
    ]
    idle = [v.uav for r, v in enumerate(rem.vehicles) if not _flies(s, r)]
    return Changes(
        disruption_j=s.dj,
        disruption_default=prev.disruption_default,
        moved=moved,
        added=added,
        joined=rem.joined,
        dropped=dropped,
        iotds_gone=rem.gone,
        reordered_routes=reordered,
        released_from_lost=released,
        landed=rem.landed,
        lost=rem.lost,
        new_routes=[v.uav for v in s.vehicles[len(rem.vehicles) :]],
        idle_routes=idle,
        change_count=s.change_count(),
        energy_j=s.energy_j(),
        repaired_energy_j=repaired[0],
        repaired_change_count=repaired[1],
    )


def _landed_from(prev: PreviousPlan, hover_id) -> int:
    """The previous route of a hover point a landed UAV left unserved."""
    return next(r.uav for r in prev.routes.values() if hover_id in r.hover_point_ids)
