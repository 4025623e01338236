"""The held-makespan search (ruin and recreate with every airframe's day under a cap):
its plans keep every hover point once, every sortie within battery and storage and the
types' caps, land by the cap they say they keep, and come out the same for the same
seed."""

import time

import pytest
from test_sortie_plans import body, two_types

import uavwpt.solvers.sorties.held as held
import uavwpt.solvers.sorties.sortie_plan as sortie_plan
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.pipeline import plan_layout
from uavwpt.solvers.sorties.held import HeldSearch, lower_makespan, makespan_s
from uavwpt.solvers.sorties.makespan import first_frames, shorten_makespan
from uavwpt.solvers.sorties.plans import plan_key
from uavwpt.solvers.sorties.sortie_params import DEFAULT_SORTIE, SortieParams
from uavwpt.solvers.sorties.state import SortieState
from uavwpt.solvers.threads import run_all


def captured(layout: dict | None = None, **kw):
    """The costs and energy routes the pipeline hands the makespan search (of `layout`,
    or of body's with kw)."""
    got = {}
    real = sortie_plan.shorten_makespan

    def capture(costs, routes, types, deadline, **opts):
        got["x"] = (costs, [list(r) for r in routes], list(types))
        return real(costs, routes, types, deadline, **opts)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(sortie_plan, "shorten_makespan", capture)
        plan_layout(parse_layout(layout or body(n=160, k=32, objective="makespan", **kw)))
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
        out += [
            sum(state.costs.figures(state.routes[r], t).duration_s for r in seq)
            + max(0, len(seq) - 1) * turn
            for seq in f
        ]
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
    runs = [lower_makespan(start, time.perf_counter() + 30.0, seed=s) for s in range(3)]
    for got in runs:
        check_sound(got, routes)
        assert plan_key(got)[0] <= plan_key(start)[0]
        assert max(days(got)) == pytest.approx(plan_key(got)[0])
    # one seed alone reaches 2.9-4.6% here (8 seeds: 4.1% on average)
    assert min(plan_key(got)[0] for got in runs) < plan_key(start)[0] * 0.97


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
    assert sorted(u for r in stuck.live() for u in stuck.routes[r]) == sorted(
        u for r in routes for u in r
    )


def test_pack_and_unpack_give_the_plan_back(three_airframes):
    costs, routes, types = three_airframes
    start = start_of(costs, routes, types)
    search = HeldSearch(start)
    back = search.unpack(search.pack(start))
    assert [[back.routes[r] for r in seq] for f in back.frames for seq in f] == [
        [start.routes[r] for r in seq] for f in start.frames for seq in f
    ]


def test_two_threads_give_what_one_gives(three_airframes):
    costs, routes, types = three_airframes
    start = start_of(costs, routes, types)
    alone = [lower_makespan(start, time.perf_counter() + 30.0, seed=s) for s in (0, 1)]
    paired = run_all(lambda s: lower_makespan(start, time.perf_counter() + 30.0, seed=s), [0, 1])
    assert [x.routes for x in alone] == [x.routes for x in paired]


def test_unrecharged_packs_cap_the_sorties():
    """As many packs as the energy plan has sorties, not recharged: the search never flies
    more sorties, however it cuts."""
    n = len(captured(airframes=2)[1])
    costs, routes, types = captured(airframes=2, packs=n)
    start = start_of(costs, routes, types)
    assert costs.types[0].max_routes == n
    got = lower_makespan(start, time.perf_counter() + 30.0, seed=0)
    check_sound(got, routes)


def test_recharged_packs_fewer_than_sorties_never_make_the_plan_later():
    """3 packs recharged in 600 s for more sorties than that: airframes wait for packs,
    which the kernels' days do not count; the search's plan still lands no later, by
    the timetable, than the energy routes' own schedule, and shorten_makespan's (with a
    tolerance) lands within it of the strict plan."""
    costs, routes, types = captured(airframes=2, packs=3, recharge_s=600.0)
    assert len(routes) > 3
    start = start_of(costs, routes, types)
    got = lower_makespan(start, time.perf_counter() + 30.0, seed=0)
    check_sound(got, routes)
    assert makespan_s(got) <= makespan_s(start) + 1e-6
    strict = shorten_makespan(costs, routes, types, time.perf_counter() + 30.0)
    loose = shorten_makespan(costs, routes, types, time.perf_counter() + 30.0, tolerance_pct=3.0)
    ms = [plan_key(state_of(costs, p))[0] for p in (strict, loose)]
    assert ms[0] <= makespan_s(start) + 1e-6
    assert ms[1] <= ms[0] * 1.03 + 1e-6


def test_unlimited_airframes_fly_one_sortie_each_and_shorten_the_longest():
    """airframes unlimited (one a sortie): the makespan is the longest sortie; the search
    cuts it (more sorties, each on its own airframe)."""
    costs, routes, types = captured()
    start = start_of(costs, routes, types)
    got = lower_makespan(start, time.perf_counter() + 30.0, seed=0)
    check_sound(got, routes)
    assert all(len(seq) == 1 for seq in got.frames[0])
    assert plan_key(got)[0] < plan_key(start)[0] * 0.99


def state_of(costs, plan) -> SortieState:
    state = SortieState.of(costs, plan.routes, plan.types)
    state.frames = plan.frames
    return state


def test_sorties_moved_between_airframes_stay_on_their_type():
    """Every iteration moving a random sortie to another airframe and every other one
    ruining a whole sortie, on two types: each sortie stays on an airframe of its own
    type (unpack finds it there), every point once, every sortie sound, and a plan said
    clear keeps every day under the cap."""
    costs, routes, types = captured(two_types(5.0) | {"objective": "makespan"})
    start = start_of(costs, routes, types)
    start.params = SortieParams(p_frame=1.0, p_sortie=0.5)
    assert len(set(types)) == 2
    cap = held.longest_day_s(start) * 0.98
    search = HeldSearch(start, seed=1)
    got, clear = search.run(start, cap, 2000)
    check_sound(got, routes)
    assert [len(f) for f in got.frames] == [2, 2]
    if clear:
        assert max(days(got)) <= cap + 1e-6


def test_reassign_moves_a_sortie_only_to_another_airframe_of_its_type():
    """Airframes 0-1 of type 0, 2 of type 1, 3-4 alone (an unlimited type 2): many draws
    move sorties, each to an airframe of its own type that is not alone."""
    import numpy as np

    from uavwpt.solvers.sorties import _held

    a_type = np.array([0, 0, 1, 2, 2])
    alone = np.array([False, False, False, True, True])
    size = np.array([3, 2, 4, 1, 0])
    rtype = np.array([0, 0, 1, 2, 0])
    rframe = np.array([0, 1, 2, 3, -1])
    moved = 0
    for _ in range(2000):
        before = rframe.copy()
        _held._reassign(size, rtype, rframe, a_type, alone)
        changed = np.flatnonzero(rframe != before)
        assert len(changed) <= 1
        for r in changed:
            moved += 1
            assert a_type[rframe[r]] == rtype[r] and not alone[rframe[r]]
    assert moved > 100
    assert rframe[3] == 3 and rframe[2] == 2  # an alone sortie, and the one of type 1


def cuts_tried(monkeypatch, start: SortieState) -> list[float]:
    """The cuts below the longest day reached that lower_makespan tries, in order."""
    cuts: list[float] = []
    real = HeldSearch.run

    def run(self, state, cap_s, iterations, until_clear=False):
        if until_clear:
            cuts.append(1 - cap_s / held.longest_day_s(state))
        return real(self, state, cap_s, iterations, until_clear)

    monkeypatch.setattr(HeldSearch, "run", run)
    lower_makespan(start, time.perf_counter() + 30.0, seed=0)
    monkeypatch.undo()
    return cuts


def test_the_cut_grows_with_several_types_and_is_one_step_with_one(monkeypatch, three_airframes):
    """One type: no cut above the first step. Two types (their energy routes' makespan
    far above the least): after a cut reached the next doubles, so a cut above the first
    step is tried."""
    step = DEFAULT_SORTIE.step
    one = cuts_tried(monkeypatch, start_of(*three_airframes))
    assert one and max(one) <= step + 1e-9
    costs, routes, types = captured(two_types(5.0) | {"objective": "makespan"})
    several = cuts_tried(monkeypatch, start_of(costs, routes, types))
    assert several[0] == pytest.approx(step)
    assert max(several) >= 2 * step - 1e-9
