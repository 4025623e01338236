"""The pipeline's two sortie steps: before the evaluation, the makespan objective's
routes (`shape_sorties`); after the plan is built, every route put on an airframe
(`schedule_plan`): its airframe and sortie, its timeline from when the airframe takes off,
the schedule per airframe and the summary's makespan."""

from __future__ import annotations

import time
from dataclasses import replace
from datetime import datetime, timedelta

import numpy as np

from ...schema.plan import AirframeOut, Plan, RouteOut, SortieOut, Violation
from ...schema.reasons import REASONS, Reason
from ..allocation import Allocation
from ..layout import Layout
from ..routing.problem import RoutingProblem, RoutingResult
from .assign import Sequences, after_flying, assign
from .costs import SortieCosts
from .crew import NEVER, Crew, Timetable, lower_bound_s, timetable
from .makespan import drop_for_limit, shorten_makespan

SEARCH_SHARE = 0.5  # of the time routing left: the makespan search's cap
# a re-plan's airframes of one type: the route each flies now (indices into the plan's
# routes; none, or None when the airframe is lost)
InFlight = list[list[int] | None]


def shape_sorties(
    layout: Layout,
    problem: RoutingProblem,
    allocs: list[Allocation],
    nodes: np.ndarray,
    result: RoutingResult,
    deadline: float,
    hover_priority: np.ndarray,
) -> list[Sequences] | None:
    """The makespan objective: result's routes (and types) replaced by the makespan
    search's, hover points it leaves out for makespan_limit_s joining result.unrouted;
    returns each type's airframes' sorties (indices into result.routes). None for the
    energy objective (the routes as routing gave them)."""
    opts = layout.options
    if opts.objective != "makespan" or not result.routes:
        return None
    costs = SortieCosts.of(problem, layout, allocs, nodes)
    now = time.perf_counter()
    types = result.route_types or [0] * len(result.routes)
    plan = shorten_makespan(
        costs,
        result.routes,
        types,
        now + max(0.05, (deadline - now) * SEARCH_SHARE),
        tolerance_pct=opts.makespan_tolerance_pct,
    )
    if opts.makespan_limit_s is not None:
        plan, dropped = drop_for_limit(
            plan, costs, opts.makespan_limit_s, np.r_[0, hover_priority[nodes]]
        )
        reason = Reason("makespan_limit", REASONS["makespan_limit"])
        result.unrouted += [(u, reason) for u in dropped]
    result.routes, result.route_types = plan.routes, plan.types
    return plan.frames


def schedule_plan(
    layout: Layout,
    out: Plan,
    frames: list[Sequences] | None = None,
    flying: list[InFlight | None] | None = None,
) -> None:
    """Every route of the built plan on an airframe of its type (the best schedule found
    from `frames`, the makespan search's, and from list scheduling; in a re-plan, a type
    with its `flying` entry: the routes in flight kept on their airframes and the others
    after them, `after_flying`): airframe, sortie, the steps shifted to the mission's
    clock, `schedule`, summary.makespan_s, makespan_bound_s and packs_used; a makespan
    over makespan_limit_s or a sortie without a pack is a violation."""
    schedule: list[AirframeOut] = []
    unflown: list[RouteOut] = []
    bound, packs = 0.0, 0
    start_time = layout.options.start_time
    for t, member in enumerate(layout.fleet):
        ids = [i for i, r in enumerate(out.routes) if r.uav_type == member.name]
        if not ids:
            continue
        crew = Crew.of(member.params.uav)
        durations = [out.routes[i].duration_s for i in ids]
        local = {r: j for j, r in enumerate(ids)}
        start = (
            None
            if frames is None or t >= len(frames)
            else [[local[r] for r in seq if r in local] for seq in frames[t]]
        )
        if start is not None and len(start) != crew.frames_for(len(ids)):
            start = None
        frames_now = None if flying is None else flying[t]
        now = (
            None
            if frames_now is None
            else [None if seq is None else [local[r] for r in seq] for seq in frames_now]
        )
        seqs = assign(durations, crew, start) if now is None else after_flying(durations, crew, now)
        tt = timetable(seqs, durations, crew, [a for a, seq in enumerate(now or []) if seq])
        _put_on_airframes([out.routes[i] for i in ids], tt, member.name, start_time)
        schedule += _airframes_out(out, ids, seqs, tt, member.name, start_time)
        left = (
            crew
            if now is None
            else replace(  # a re-plan: the airframes not lost
                crew, airframes=max(1, sum(seq is not None for seq in now))
            )
        )
        bound = max(bound, lower_bound_s(durations, left))
        packs += tt.packs_used
        unflown += [out.routes[i] for j, i in enumerate(ids) if tt.start_s[j] >= NEVER]
    out.schedule = schedule
    s = out.summary
    s.makespan_s = max((a.end_s for a in schedule), default=0.0)
    s.makespan_bound_s, s.packs_used = bound, packs
    s.violations += _schedule_violations(layout, unflown, s.makespan_s)
    s.feasible = s.feasible and not s.violations


def _put_on_airframes(
    routes: list[RouteOut], tt: Timetable, name: str, start_time: datetime | None
) -> None:
    """Each route's airframe and sortie, and its steps from its take-off."""
    for j, route in enumerate(routes):
        if tt.airframe[j] < 0:  # a re-plan's route with every airframe of its type lost
            route.airframe, route.sortie = None, None
            continue
        route.airframe = f"{name}-{tt.airframe[j] + 1}"
        route.sortie = tt.place[j] + 1
        offset = tt.start_s[j] if tt.start_s[j] < NEVER else 0.0
        if offset == 0.0:
            continue
        for step in route.steps:
            step.arrival_s += offset
            step.departure_s += offset
            if start_time is not None:
                step.arrival_time = start_time + timedelta(seconds=step.arrival_s)
                step.departure_time = start_time + timedelta(seconds=step.departure_s)


def _airframes_out(
    out: Plan,
    ids: list[int],
    seqs: Sequences,
    tt: Timetable,
    name: str,
    start_time: datetime | None,
) -> list[AirframeOut]:
    def clock(s: float) -> datetime | None:
        return None if start_time is None or s >= NEVER else start_time + timedelta(seconds=s)

    frames = []
    for a, seq in enumerate(seqs):
        sorties = [
            SortieOut(
                sortie=tt.place[j] + 1,
                uav=out.routes[ids[j]].uav,
                pack=tt.pack[j] + 1,
                start_s=tt.start_s[j],
                end_s=tt.end_s[j],
                start_time=clock(tt.start_s[j]),
                end_time=clock(tt.end_s[j]),
            )
            for j in seq
            if tt.start_s[j] < NEVER
        ]
        depot = out.routes[ids[seq[0]]].depot if seq else out.routes[ids[0]].depot
        frames.append(
            AirframeOut(
                airframe=f"{name}-{a + 1}",
                uav_type=name,
                depot=depot,
                sorties=sorties,
                end_s=max((x.end_s for x in sorties), default=0.0),
            )
        )
    return frames


def _schedule_violations(
    layout: Layout, unflown: list[RouteOut], makespan_s: float
) -> list[Violation]:
    out = [
        Violation(
            kind="schedule",
            subject=f"uav {r.uav}",
            detail=f"sortie {r.sortie} of {r.airframe}: no charged pack is left"
            if r.airframe is not None
            else "no airframe of its type is left (every one was lost)",
        )
        for r in unflown
    ]
    limit = layout.options.makespan_limit_s
    if limit is not None and makespan_s > limit * (1 + 1e-9):
        out.append(
            Violation(
                kind="makespan_limit",
                subject="schedule",
                detail=f"the last airframe lands at {makespan_s:.1f} s, makespan_limit_s {limit:g}",
            )
        )
    return out
