"""The held-makespan search (ruin and recreate with every airframe's day under a cap):
its plans keep every hover point once, every sortie within battery and storage and the
types' caps, land by the cap they say they keep, and come out the same for the same
seed."""

import time

import pytest
from test_sortie_plans import body

import uavwpt.solvers.sorties.sortie_plan as sortie_plan
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.pipeline import plan_layout
from uavwpt.solvers.sorties.held import HeldSearch, lower_makespan, makespan_s
from uavwpt.solvers.sorties.makespan import first_frames, plan_key
from uavwpt.solvers.sorties.state import SortieState


def captured(**kw):
    """The costs and energy routes the pipeline hands the makespan search."""
    got = {}
    real = sortie_plan.shorten_makespan

    def capture(costs, routes, types, deadline, **opts):
        got["x"] = (costs, [list(r) for r in routes], list(types))
        return real(costs, routes, types, deadline, **opts)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(sortie_plan, "shorten_makespan", capture)
        plan_layout(parse_layout(body(n=160, k=32, objective="makespan", **kw)))
    return got["x"]


@pytest.fixture(scope="module")
def three_airframes():
    return captured(airframes=3)


def start_of(costs, routes, types) -> SortieState:
    state = SortieState.of(costs, routes, types)
    state.frames = first_frames(state)
    return state


def days(state: SortieState) -> list[float]:
    """Each airframe's day counted here: its sorties' durations and turnarounds."""
    out = []
    for t, f in enumerate(state.frames):
        turn = state.costs.types[t].crew.turnaround_s
        out += [sum(state.costs.figures(state.routes[r], t).duration_s for r in seq)
                + max(0, len(seq) - 1) * turn for seq in f]
    return out


def check_sound(state: SortieState, routes: list[list[int]]) -> None:
    points = sorted(u for r in state.live() for u in state.routes[r])
    assert points == sorted(u for r in routes for u in r)
    flown = sorted(r for f in state.frames for seq in f for r in seq)
    assert flown == state.live()
    for r in state.live():
        assert state.costs.figures(state.routes[r], state.types[r]).fits
    for t, tc in enumerate(state.costs.types):
        n = sum(len(seq) for seq in state.frames[t])
        assert tc.max_routes is None or n <= tc.max_routes
        assert tc.crew.airframes is None or len(state.frames[t]) == tc.crew.airframes


def test_lower_makespan_shortens_the_day_and_keeps_every_sortie_sound(three_airframes):
    costs, routes, types = three_airframes
    start = start_of(costs, routes, types)
    got = lower_makespan(start, time.perf_counter() + 30.0, seed=0)
    check_sound(got, routes)
    assert plan_key(got)[0] < plan_key(start)[0] * 0.97
    assert max(days(got)) == pytest.approx(plan_key(got)[0])


def test_the_same_seed_gives_the_same_plan(three_airframes):
    costs, routes, types = three_airframes
    start = start_of(costs, routes, types)
    a = lower_makespan(start, time.perf_counter() + 30.0, seed=4)
    b = lower_makespan(start, time.perf_counter() + 30.0, seed=4)
    assert a.routes == b.routes and a.frames == b.frames


def test_a_held_run_that_says_clear_lands_by_its_cap(three_airframes):
    """From the energy plan at a cap 3% under its makespan (lower_makespan reaches 4%):
    the clear plan's every day (counted here) within the cap; at a cap no plan can keep
    (a second), not clear, and no hover point lost."""
    costs, routes, types = three_airframes
    start = start_of(costs, routes, types)
    cap = makespan_s(start) * 0.97
    got, clear = HeldSearch(start, 1).run(start, cap, 3000)
    assert clear
    check_sound(got, routes)
    assert max(days(got)) <= cap + 1e-6
    stuck, clear = HeldSearch(start, 1).run(start, 1.0, 200)
    assert not clear
    assert sorted(u for r in stuck.live() for u in stuck.routes[r]) == \
        sorted(u for r in routes for u in r)


def test_pack_and_unpack_give_the_plan_back(three_airframes):
    costs, routes, types = three_airframes
    start = start_of(costs, routes, types)
    search = HeldSearch(start)
    back = search.unpack(search.pack(start))
    assert [back.routes[r] for seq in back.frames[0] for r in seq] == \
        [start.routes[r] for seq in start.frames[0] for r in seq]


def test_unrecharged_packs_cap_the_sorties():
    """4 packs, not recharged: a type flies at most 4 sorties however the search cuts."""
    costs, routes, types = captured(airframes=2, packs=len(captured(airframes=2)[1]))
    start = start_of(costs, routes, types)
    assert costs.types[0].max_routes == len(routes)
    got = lower_makespan(start, time.perf_counter() + 30.0, seed=0)
    check_sound(got, routes)


def test_unlimited_airframes_may_split_the_longest_sortie():
    """airframes unlimited (one a sortie): the makespan is the longest sortie, and the
    search may fly it as two on two airframes."""
    costs, routes, types = captured()
    start = start_of(costs, routes, types)
    got = lower_makespan(start, time.perf_counter() + 30.0, seed=0)
    check_sound(got, routes)
    assert all(len(seq) == 1 for seq in got.frames[0])
    assert plan_key(got)[0] <= plan_key(start)[0] + 1e-6
