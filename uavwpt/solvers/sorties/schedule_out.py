"""A `Schedule` as the plan's fields: each route's airframe, sortie and take-off
(`placement`), the schedule per airframe and the violations (a sortie without a pack, a
makespan over makespan_limit_s). Clock times are read off the mission's start_time in one
place (`clock`)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from datetime import datetime, timedelta

from ...schema.plan import AirframeOut, RouteOut, SortieOut, Violation
from .crew import NEVER
from .schedule import FlownSortie, Schedule


def clock(start_time: datetime | None, s: float) -> datetime | None:
    """The clock time s seconds after start_time (None without one, or for NEVER)."""
    return None if start_time is None or s >= NEVER else start_time + timedelta(seconds=s)


@dataclass(frozen=True)
class Placement:
    """A route's airframe (`<uav_type>-<n>`) and sortie on it (1, 2, ...; both None when
    every airframe of its type is lost), and how much later than the mission's start it
    takes off (0 for one that never does)."""

    airframe: str | None
    sortie: int | None
    offset_s: float


def placement(sortie: FlownSortie, type_name: str) -> Placement:
    """Where a route of type `type_name` flies as `sortie`."""
    if sortie.airframe < 0:
        return Placement(None, None, 0.0)
    return Placement(
        f"{type_name}-{sortie.airframe + 1}",
        sortie.place + 1,
        sortie.start_s if sortie.flown else 0.0,
    )


def airframes_out(
    schedule: Schedule,
    routes: Sequence[RouteOut],
    type_names: Sequence[str],
    start_time: datetime | None,
) -> list[AirframeOut]:
    """Each type's airframes in order, each with its sorties flown."""
    out = []
    for ts in schedule.types:
        name = type_names[ts.fleet_type]
        by_route = {x.route: x for x in ts.sorties}
        for a, seq in enumerate(ts.airframes):
            sorties = [
                SortieOut(
                    sortie=x.place + 1,
                    uav=routes[x.route].uav,
                    pack=x.pack + 1,
                    start_s=x.start_s,
                    end_s=x.end_s,
                    start_time=clock(start_time, x.start_s),
                    end_time=clock(start_time, x.end_s),
                )
                for x in (by_route[r] for r in seq)
                if x.flown
            ]
            first = seq[0] if seq else ts.sorties[0].route
            out.append(
                AirframeOut(
                    airframe=f"{name}-{a + 1}",
                    uav_type=name,
                    depot=routes[first].depot,
                    sorties=sorties,
                    end_s=max((x.end_s for x in sorties), default=0.0),
                )
            )
    return out


def schedule_violations(
    schedule: Schedule,
    routes: Sequence[RouteOut],
    type_names: Sequence[str],
    makespan_limit_s: float | None,
) -> list[Violation]:
    """A violation per route that never takes off (no charged pack, or no airframe of its
    type left), and one for a makespan over makespan_limit_s."""
    out = []
    for ts in schedule.types:
        for x in ts.sorties:
            if x.flown:
                continue
            place = placement(x, type_names[ts.fleet_type])
            out.append(
                Violation(
                    kind="schedule",
                    subject=f"uav {routes[x.route].uav}",
                    detail=f"sortie {place.sortie} of {place.airframe}: no charged pack is left"
                    if place.airframe is not None
                    else "no airframe of its type is left (every one was lost)",
                )
            )
    limit, makespan_s = makespan_limit_s, schedule.makespan_s
    if limit is not None and makespan_s > limit * (1 + 1e-9):
        out.append(
            Violation(
                kind="makespan_limit",
                subject="schedule",
                detail=f"the last airframe lands at {makespan_s:.1f} s, makespan_limit_s {limit:g}",
            )
        )
    return out
