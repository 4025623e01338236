"""The makespan objective's energy phase: the moves between sorties (2-opt*, chains) and
the makespan tolerance it may spend on energy."""

import time

import pytest
from test_sortie_plans import body, planned

import uavwpt.solvers.sorties.sortie_plan as sortie_plan
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.pipeline import plan_layout
from uavwpt.solvers.sorties.energy_moves import chain_relocations, tail_exchanges
from uavwpt.solvers.sorties.makespan import first_frames, save_energy, shorten_makespan
from uavwpt.solvers.sorties.plans import plan_key
from uavwpt.solvers.sorties.state import SortieState


@pytest.fixture(scope="module")
def search_input(monkeypatch_module):
    """The costs and energy routes the pipeline hands the makespan search (3 airframes)."""
    got = {}
    real = sortie_plan.shorten_makespan

    def capture(costs, routes, types, deadline, **kw):
        got["x"] = (costs, [list(r) for r in routes], list(types))
        return real(costs, routes, types, deadline, **kw)

    monkeypatch_module.setattr(sortie_plan, "shorten_makespan", capture)
    plan_layout(parse_layout(body(n=160, k=32, airframes=3, objective="makespan")))
    return got["x"]


@pytest.fixture(scope="module")
def monkeypatch_module():
    with pytest.MonkeyPatch.context() as mp:
        yield mp


def spoiled(costs, routes, types):
    """The routes with the tails of the first two exchanged at the first cut that fits
    and makes them longer."""
    a, b = routes[0], routes[1]
    for i in range(1, len(a)):
        for j in range(1, len(b)):
            x, y = a[:i] + b[j:], b[:j] + a[i:]
            if (
                costs.figures(x, types[0]).fits
                and costs.figures(y, types[1]).fits
                and costs.length_m(x, 0) + costs.length_m(y, 0)
                > costs.length_m(a, 0) + costs.length_m(b, 0) + 1.0
            ):
                return [x, y, *routes[2:]]
    raise AssertionError("no spoiled pair")


def test_the_energy_moves_shorten_and_fit(search_input):
    costs, routes, types = search_input
    state = SortieState.of(costs, spoiled(costs, routes, types), types)
    state.frames = first_frames(state)
    seen = 0
    for gen in (tail_exchanges, chain_relocations):
        for cand in gen(state, state.live()):
            seen += 1
            assert sum(cand.state.energy) < sum(state.energy)
            assert sorted(u for r in cand.state.live() for u in cand.state.routes[r]) == sorted(
                u for r in routes for u in r
            )
            for r in cand.touched:
                assert costs.figures(cand.state.routes[r], types[0]).fits
    assert seen > 0


@pytest.mark.parametrize("tolerance", [1.0, 5.0])
def test_the_energy_phase_holds_the_makespan_within_the_tolerance(search_input, tolerance):
    """From the plans the makespan search found: the makespan within tolerance of the
    best, the energy no more than the best makespan's plan's, every sortie fits."""
    costs, routes, types = search_input
    found = [
        SortieState.of(costs, p.routes, p.types)
        for p in (
            shorten_makespan(costs, routes, types, time.perf_counter() + 2.0, seed=s)
            for s in (0, 1)
        )
    ]
    for x in found:
        x.frames = first_frames(x)
    top = min(plan_key(x)[0] for x in found)
    strict = min((x for x in found if plan_key(x)[0] <= top + 1e-6), key=lambda x: plan_key(x)[2])
    got = save_energy(found, time.perf_counter() + 2.0, tolerance)
    ms, _, energy = plan_key(got)
    assert ms <= top * (1 + tolerance / 100) + 1e-6
    assert energy <= plan_key(strict)[2] + 1e-6
    assert all(costs.figures(got.routes[r], types[0]).fits for r in got.live())


def test_a_tolerance_saves_energy_and_the_recount_is_clean():
    """The same layout with tolerance 0 and 5: the tolerant plan recounts clean, spends
    no more energy and lands within 5% of the strict one's makespan."""
    strict, _ = planned(
        body(n=160, k=32, airframes=3, objective="makespan", makespan_tolerance_pct=0.0)
    )
    loose, rc = planned(
        body(n=160, k=32, airframes=3, objective="makespan", makespan_tolerance_pct=5.0)
    )
    assert rc.feasible, rc.problems
    assert loose.summary.total_energy_wh <= strict.summary.total_energy_wh * (1 + 1e-9)
    assert loose.summary.makespan_s <= strict.summary.makespan_s * 1.05 + 1e-6
