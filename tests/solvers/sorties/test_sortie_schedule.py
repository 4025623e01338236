"""The schedule as a plain value (`schedule_routes`) and as the plan's fields
(`schedule_out`): the timetable's take-offs and landings, the makespan, and a plan's
airframes, sorties, steps and clock times from it."""

import dataclasses
import math
from datetime import UTC, datetime, timedelta

import pytest
from test_sortie_plans import body, planned

from uavwpt.solvers.sorties.assign import assign
from uavwpt.solvers.sorties.crew import Crew, lower_bound_s, timetable
from uavwpt.solvers.sorties.schedule import schedule_routes
from uavwpt.solvers.sorties.schedule_out import clock, placement

QUAD = Crew(airframes=2, turnaround_s=100.0, packs=None, recharge_s=None)
WING = Crew(airframes=1, turnaround_s=50.0, packs=2, recharge_s=None)


def test_each_types_routes_fly_by_the_timetable():
    """Routes 0, 2, 3 of type 0 on two airframes, 1, 4, 5 of type 1 on one airframe with
    two packs not recharged: every take-off and landing as the timetable of each type's
    sequences, the third wing sortie never flies (and counts in no landing)."""
    durations = [600.0, 300.0, 500.0, 400.0, 200.0, 100.0]
    got = schedule_routes([0, 1, 0, 0, 1, 1], durations, [QUAD, WING])
    assert [ts.fleet_type for ts in got.types] == [0, 1]
    for ts, crew, ids in zip(got.types, [QUAD, WING], [[0, 2, 3], [1, 4, 5]], strict=True):
        assert [x.route for x in ts.sorties] == ids
        assert sorted(r for seq in ts.airframes for r in seq) == ids
        local = {r: j for j, r in enumerate(ids)}
        tt = timetable(
            [[local[r] for r in seq] for seq in ts.airframes], [durations[r] for r in ids], crew
        )
        assert [x.start_s for x in ts.sorties] == tt.start_s
        assert [x.end_s for x in ts.sorties] == tt.end_s
        assert [x.airframe for x in ts.sorties] == tt.airframe
        assert [x.place for x in ts.sorties] == tt.place
        assert ts.bound_s == lower_bound_s([durations[r] for r in ids], crew)
    unflown = [x for ts in got.types for x in ts.sorties if not x.flown]
    assert len(unflown) == 1 and unflown[0].route in (1, 4, 5) and unflown[0].end_s == math.inf
    flown = [x.end_s for ts in got.types for x in ts.sorties if x.flown]
    assert got.makespan_s == max(flown) and math.isfinite(got.makespan_s)
    assert got.bound_s == max(ts.bound_s for ts in got.types)
    assert got.packs_used == 3 + 2
    assert got.by_route()[3] == got.types[0].sorties[2]
    with pytest.raises(dataclasses.FrozenInstanceError):
        got.makespan_s = 0.0  # type: ignore[misc]


def test_the_makespan_searchs_airframes_start_the_assignment_and_a_replan_keeps_its_flights():
    """frames (per type, indices into the plan's routes) start `assign` as its own local
    indices; a re-plan's route in flight stays first on its airframe and takes off at 0,
    a lost airframe flies none and the bound counts the airframes left."""
    durations = [500.0, 900.0, 500.0, 400.0, 300.0]
    crew = Crew(airframes=2, turnaround_s=0.0, packs=None, recharge_s=None)
    got = schedule_routes([0, 1, 0, 0, 0], durations, [crew, QUAD], frames=[[[0, 2], [3, 4]]])
    ids = [0, 2, 3, 4]
    local = assign([durations[r] for r in ids], crew, [[0, 1], [2, 3]])
    assert got.types[0].airframes == tuple(tuple(ids[j] for j in seq) for seq in local)
    lost = Crew(airframes=3, turnaround_s=60.0, packs=None, recharge_s=None)
    got = schedule_routes([0] * 5, durations, [lost], flying=[[[2], None, []]])
    ts = got.types[0]
    assert ts.airframes[0][0] == 2 and ts.airframes[1] == ()
    assert ts.sorties[2].start_s == 0.0 and ts.sorties[2].airframe == 0
    assert ts.bound_s == lower_bound_s(durations, dataclasses.replace(lost, airframes=2))


def test_no_route_no_schedule():
    got = schedule_routes([], [], [QUAD])
    assert got.types == () and got.makespan_s == 0.0 and got.packs_used == 0


def test_clock_times_are_the_start_time_plus_the_seconds():
    start = datetime(2026, 12, 18, 8, tzinfo=UTC)
    assert clock(start, 90.5) == start + timedelta(seconds=90.5)
    assert clock(None, 90.5) is None and clock(start, math.inf) is None


def test_a_plans_schedule_is_the_schedules_value():
    """A plan of two airframes with a start time: its routes' airframes, sorties, steps
    and clock times, its schedule per airframe and its makespan are those of
    schedule_routes over its routes' durations; a later sortie's steps start at its
    take-off."""
    plan, rc = planned(body(airframes=2, start_time="2026-12-18T08:00:00Z"))
    assert rc.feasible, rc.problems
    crew = Crew(airframes=2, turnaround_s=120.0, packs=None, recharge_s=None)
    got = schedule_routes([0] * len(plan.routes), [r.duration_s for r in plan.routes], [crew])
    assert plan.summary.makespan_s == got.makespan_s
    assert plan.summary.makespan_bound_s == got.bound_s
    start = datetime(2026, 12, 18, 8, tzinfo=UTC)
    for i, route in enumerate(plan.routes):
        x = got.by_route()[i]
        place = placement(x, "default")
        assert (route.airframe, route.sortie) == (place.airframe, place.sortie)
        assert route.steps[0].arrival_s == x.start_s
        assert route.steps[-1].arrival_time == clock(start, route.steps[-1].arrival_s)
    flown = [(a.airframe, [(s.uav, s.start_s, s.end_s) for s in a.sorties]) for a in plan.schedule]
    assert flown == [
        (
            f"default-{a + 1}",
            [(plan.routes[r].uav, got.by_route()[r].start_s, got.by_route()[r].end_s) for r in seq],
        )
        for a, seq in enumerate(got.types[0].airframes)
    ]
    late = max(plan.routes, key=lambda r: r.steps[0].arrival_s)
    assert late.steps[0].arrival_s > 0.0  # a sortie after another on its airframe
    assert late.steps[-1].arrival_s - late.steps[0].arrival_s == pytest.approx(late.duration_s)
