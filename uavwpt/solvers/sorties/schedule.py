"""The schedule of a plan's routes on their airframes, as a plain value: which airframe
flies which route, in which place, on which pack, its take-off and landing (seconds from
the mission's start, by `crew.timetable`), the makespan, its lower bound and the packs
used. `schedule_out` turns it into the plan's fields."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

from .assign import Sequences, after_flying, assign
from .crew import NEVER, Crew, lower_bound_s, timetable
from .sortie_params import DEFAULT_SORTIE, SortieParams

# a re-plan's airframes of one type: the route each flies now (indices into the plan's
# routes; none, or None when the airframe is lost)
InFlight = list[list[int] | None]


@dataclass(frozen=True)
class FlownSortie:
    """A route as a sortie: its airframe of its type (from 0; -1: every airframe of its
    type lost), its place on it (from 0), its pack (from 0; -1: none), take-off and
    landing (NEVER, inf, when no charged pack is left for it)."""

    route: int  # index into the plan's routes
    airframe: int
    place: int
    pack: int
    start_s: float
    end_s: float

    @property
    def flown(self) -> bool:
        return self.start_s < NEVER


@dataclass(frozen=True)
class TypeSchedule:
    """One fleet type's routes on its airframes."""

    fleet_type: int  # index into the fleet
    airframes: tuple[tuple[int, ...], ...]  # per airframe: the routes it flies, in order
    sorties: tuple[FlownSortie, ...]  # the type's routes, in the plan's order
    bound_s: float  # the type's lower bound on its makespan (`crew.lower_bound_s`)
    packs_used: int


@dataclass(frozen=True)
class Schedule:
    """Every type's schedule (the types that fly a route, in the fleet's order), the last
    landing of a sortie flown (0 for none), the largest of the types' lower bounds and the
    packs used in all."""

    types: tuple[TypeSchedule, ...]
    makespan_s: float
    bound_s: float
    packs_used: int

    def by_route(self) -> dict[int, FlownSortie]:
        """Each scheduled route's sortie, by its index in the plan's routes."""
        return {x.route: x for ts in self.types for x in ts.sorties}


def schedule_routes(
    route_types: Sequence[int],
    duration_s: Sequence[float],
    crews: Sequence[Crew],
    frames: Sequence[Sequences] | None = None,
    flying: Sequence[InFlight | None] | None = None,
    params: SortieParams = DEFAULT_SORTIE,
) -> Schedule:
    """Routes i (of fleet type route_types[i], flying duration_s[i]) on the airframes of
    their type's crew (crews[t]): the better of list scheduling and `frames[t]` (the
    makespan search's airframes, indices into the routes), each improved (`assign`); in a
    re-plan, a type with its `flying` entry: the routes in flight kept on their airframes
    and the others after them (`after_flying`); then flown by the timetable."""
    types = []
    for t, crew in enumerate(crews):
        ids = [i for i, rt in enumerate(route_types) if rt == t]
        if ids:
            types.append(_type_schedule(t, ids, duration_s, crew, frames, flying, params))
    return Schedule(
        tuple(types),
        max((x.end_s for ts in types for x in ts.sorties if x.flown), default=0.0),
        max((ts.bound_s for ts in types), default=0.0),
        sum(ts.packs_used for ts in types),
    )


def _type_schedule(
    t: int,
    ids: list[int],
    duration_s: Sequence[float],
    crew: Crew,
    frames: Sequence[Sequences] | None,
    flying: Sequence[InFlight | None] | None,
    params: SortieParams,
) -> TypeSchedule:
    """Type t's routes `ids` (indices into the plan's routes) on its airframes."""
    durations = [duration_s[i] for i in ids]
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
    seqs = (
        assign(durations, crew, start, params)
        if now is None
        else after_flying(durations, crew, now)
    )
    tt = timetable(seqs, durations, crew, [a for a, seq in enumerate(now or []) if seq])
    left = (
        crew
        if now is None
        else replace(  # a re-plan: the airframes not lost
            crew, airframes=max(1, sum(seq is not None for seq in now))
        )
    )
    return TypeSchedule(
        t,
        tuple(tuple(ids[j] for j in seq) for seq in seqs),
        tuple(
            FlownSortie(ids[j], tt.airframe[j], tt.place[j], tt.pack[j], tt.start_s[j], tt.end_s[j])
            for j in range(len(ids))
        ),
        lower_bound_s(durations, left),
        tt.packs_used,
    )
