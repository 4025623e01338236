"""The makespan objective: the routes and the schedule together, from the energy routes
and their best schedule. The held-makespan search (`held`: ruin and recreate with every
airframe's day under a cap that falls while the search reaches it) finds the makespan;
within `makespan_tolerance_pct` of it, the same search at the relaxed cap and a descent
of moves between sorties that save energy (`sortie_moves`, `energy_moves`: a hover point
relocated or swapped, two sorties of an airframe merged, tails exchanged, chains moved,
each airframe's points routed again) find the plan of least energy. Each sortie stays
within its battery and storage (the same test as routing's), the types' route caps and
unrecharged packs are kept, and every plan is judged by its timetable."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator

import numpy as np

from ..threads import run_all
from .assign import Sequences, assign, improve
from .energy_moves import chain_relocations, tail_exchanges
from .held import HeldSearch, lower_makespan
from .plans import SortiePlan, plan_key, plan_of
from .reroute import reroute_airframes
from .sortie_costs import SortieCosts
from .sortie_moves import Candidate, merges, relocations, swaps
from .sortie_params import DEFAULT_SORTIE, SortieParams
from .state import SortieState, two_opt

KeyFn = Callable[[SortieState], tuple]
Move = Callable[[SortieState, list[int]], Iterator[Candidate]]
# the energy descent's moves, from any sortie into any other
ENERGY_MOVES: tuple[Move, ...] = (relocations, swaps, merges, tail_exchanges, chain_relocations)


def first_frames(state: SortieState) -> list[Sequences]:
    """Each type's best schedule of its sorties (list scheduling and its local search)."""
    out = []
    for t, tc in enumerate(state.costs.types):
        ids = [r for r in state.live() if state.types[r] == t]
        local = assign([state.dur[r] for r in ids], tc.crew, params=state.params)
        out.append([[ids[s] for s in seq] for seq in local])
    return out


def energy_key(cap_s: float) -> KeyFn:
    """The energy phase's worth: the makespan's excess over cap_s, then the energy."""

    def key(state: SortieState) -> tuple:
        ms, _, energy = plan_key(state)
        return (round(max(0.0, ms - cap_s), 6), energy)

    return key


def shorten_makespan(
    costs: SortieCosts,
    routes: list[list[int]],
    types: list[int],
    deadline: float,
    seed: int = 0,
    tolerance_pct: float = 0.0,
    params: SortieParams = DEFAULT_SORTIE,
) -> SortiePlan:
    """The held-makespan search (`held.lower_makespan`) from these routes, params.runs
    seeds on the solver threads (with a tolerance, on params.held_share of the time),
    every search with these params; the plan of least
    (makespan, airframes landing then, energy), the energy routes' own schedule included,
    each judged by the timetable (recharged packs can make an airframe wait); with
    tolerance_pct, the least energy within it of that makespan (`relax` from that plan,
    each run's and the energy routes)."""
    state = SortieState.of(costs, routes, types, params)
    state.frames = first_frames(state)
    runs = params.runs
    now = time.perf_counter()
    held_by = now + (deadline - now) * (params.held_share if tolerance_pct > 0 else 1.0)
    found = run_all(lambda s: lower_makespan(state, held_by, seed * runs + s), range(runs))
    best = min([*found, state], key=plan_key)
    if tolerance_pct > 0:
        best = relax(
            [best, *found, state], plan_key(best)[0] * (1 + tolerance_pct / 100), deadline, seed
        )
    return plan_of(best)


def relax(starts: list[SortieState], cap_s: float, deadline: float, seed: int) -> SortieState:
    """The plan of least energy landing by cap_s: the held search at cap_s from each
    start (the first must land by it; a start given twice runs on two seeds) on the
    solver threads (params.relax iterations each), then the
    energy descent from the plans found."""

    def held(i: int) -> SortieState | None:
        if time.perf_counter() > deadline:
            return None
        search = HeldSearch(starts[i], seed * len(starts) + i)
        out, clear = search.run(starts[i], cap_s, search.scaled(search.params.relax))
        return out if clear and plan_key(out)[0] <= cap_s + 1e-6 else None

    found = [starts[0], *(x for x in run_all(held, range(len(starts))) if x is not None)]
    top = min(plan_key(x)[0] for x in found)
    return save_energy(found, deadline, max(0.0, (cap_s / top - 1) * 100))


def save_energy(found: list[SortieState], deadline: float, tolerance_pct: float) -> SortieState:
    """The energy descent, the makespan held within tolerance_pct of the best of `found`,
    from each distinct plan of `found` within it (at most params.starts of the first, the
    least energy first); the plan of least energy (the best makespan's when none is
    better)."""
    top = min(plan_key(x)[0] for x in found)
    cap = top * (1 + tolerance_pct / 100)
    starts = {plan_key(x)[::2]: x for x in found if plan_key(x)[0] <= cap + 1e-6}
    picked = [starts[k] for k in sorted(starts, key=lambda k: k[1])[: found[0].params.starts]]
    key = energy_key(cap)
    return min((descend(x, deadline, key) for x in picked), key=key)


def descend(state: SortieState, deadline: float, key_fn: KeyFn) -> SortieState:
    """The best move of each round from any sortie (`ENERGY_MOVES`) while key_fn falls;
    when none helps, each airframe's sorties routed again (`reroute_airframes`) and the
    moves tried anew; until neither helps (params.descent_rounds at most)."""
    key = key_fn(state)
    for _ in range(state.params.descent_rounds):
        if time.perf_counter() > deadline:
            break
        best = _best_move(state, key, key_fn, state.live())
        if best is not None:
            state = best.state
            _polish(state, best.touched)
        elif not _rerouted(state, key, key_fn, deadline):
            break
        key = key_fn(state)
    return state


def _rerouted(state: SortieState, key: tuple, key_fn: KeyFn, deadline: float) -> bool:
    """Whether routing each airframe's points again made the plan better (kept if so)."""
    trial = state.copy()
    if not reroute_airframes(trial, deadline) or not key_fn(trial) < key:
        return False
    state.routes, state.figures, state.dur = trial.routes, trial.figures, trial.dur
    state.energy, state.frames = trial.energy, trial.frames
    return True


def _best_move(
    state: SortieState, key: tuple, key_fn: KeyFn, sources: list[int]
) -> Candidate | None:
    best: Candidate | None = None
    best_key = key
    for gen in ENERGY_MOVES:
        for cand in gen(state, sources):
            k = key_fn(cand.state)
            if k < best_key:
                best, best_key = cand, k
    return best


def _polish(state: SortieState, touched: list[int]) -> None:
    """2-opt the touched sorties, then each type's schedule improved again
    (params.polish_rounds; with packs that bind, up to params.polish_frames airframes)."""
    p = state.params
    for r in touched:
        state.set_route(
            r, two_opt(state.costs, state.routes[r], state.types[r]) if state.routes[r] else []
        )
    for t, tc in enumerate(state.costs.types):
        if not tc.crew.packs_bind or len(state.frames[t]) <= p.polish_frames:
            state.frames[t] = improve(state.frames[t], state.dur, tc.crew, p.polish_rounds, p)


def drop_for_limit(
    plan: SortiePlan,
    costs: SortieCosts,
    limit_s: float,
    priority: np.ndarray,
    params: SortieParams = DEFAULT_SORTIE,
) -> tuple[SortiePlan, list[int]]:
    """Hover points left out, the lowest priority first (then the one whose leaving
    shortens the makespan most), from the sorties of airframes that land after limit_s,
    until none does; returns the plan and the nodes left out."""
    state = SortieState.of(costs, plan.routes, plan.types, params)
    state.frames = [[list(s) for s in f] for f in plan.frames]
    dropped: list[int] = []
    while plan_key(state)[0] > limit_s + 1e-6:
        late = [(r, u) for r in state.late_routes(limit_s) for u in state.routes[r]]
        if not late:
            break
        low = min(priority[u] for _, u in late)
        options = [
            (plan_key(s := state.without(r, u)), u, s) for r, u in late if priority[u] == low
        ]
        _, u, state = min(options, key=lambda o: (o[0], o[1]))
        dropped.append(u)
    return plan_of(state), dropped
