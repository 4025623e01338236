"""The makespan objective: the routes and the schedule together. From the energy routes
and their best schedule, moves that shorten the day of an airframe that lands last: a
hover point relocated to a sortie of another airframe, two swapped between them, a sortie
split with its tail flown by another airframe, two sorties of one airframe merged; the
best move of a round is taken when it makes (makespan, airframes landing last, energy)
smaller. Then, makespan held, moves from any sortie that save energy. Each sortie stays
within its battery and storage (the same test as routing's), the types' route caps and
unrecharged packs are kept, and every touched sortie is 2-opted."""

from __future__ import annotations

import random
import time
from dataclasses import dataclass

import numpy as np

from .assign import Sequences, assign, improve, packs_bind, schedule_key
from .costs import SortieCosts
from .kicks import kick
from .reroute import reroute_airframes
from .sortie_moves import Candidate, merges, relocations, splits, swaps
from .state import SortieState, two_opt

INF_KEY = (float("inf"), 0, float("inf"))
KICKS = 8  # descents from a random step away from the best plan
Key = tuple[float, int, float]


@dataclass
class SortiePlan:
    routes: list[list[int]]  # nodes of the routing problem, per sortie
    types: list[int]
    frames: list[Sequences]  # per type: the sortie indices each airframe flies, in order


def plan_key(state: SortieState) -> Key:
    """(makespan, airframes landing then, total energy) over every type; inf when a type
    flies more sorties than its route cap or its unrecharged packs allow."""
    top, count = 0.0, 0
    for t, tc in enumerate(state.costs.types):
        n = sum(len(seq) for seq in state.frames[t])
        cap = tc.max_routes
        if cap is not None and n > cap:
            return INF_KEY
        ms, at_top, _ = schedule_key(state.frames[t], state.dur, tc.crew)
        if ms > top + 1e-6:
            top, count = ms, at_top
        elif ms >= top - 1e-6:
            count += at_top
    return (round(top, 6), count, round(sum(state.energy), 3))


def first_frames(state: SortieState) -> list[Sequences]:
    """Each type's best schedule of its sorties (list scheduling and its local search)."""
    out = []
    for t, tc in enumerate(state.costs.types):
        ids = [r for r in state.live() if state.types[r] == t]
        local = assign([state.dur[r] for r in ids], tc.crew)
        out.append([[ids[s] for s in seq] for seq in local])
    return out


def shorten_makespan(costs: SortieCosts, routes: list[list[int]], types: list[int],
                     deadline: float, seed: int = 0, kicks: int = KICKS) -> SortiePlan:
    """The makespan search from these routes (`descend`), then from `kicks` random steps
    away from the best plan so far (`kick`), the best kept; each descent stops when no
    move helps or at the deadline (time.perf_counter())."""
    state = SortieState.of(costs, routes, types)
    state.frames = first_frames(state)
    best = descend(state, deadline)
    best_key = plan_key(best)
    rng = random.Random(seed)
    for _ in range(kicks):
        if time.perf_counter() > deadline:
            break
        found = descend(kick(best, rng), deadline)
        if plan_key(found) < best_key:
            best, best_key = found, plan_key(found)
    return best.as_plan()


def descend(state: SortieState, deadline: float, max_rounds: int = 3000) -> SortieState:
    """The best move of each round, from the sorties of the airframes that land last, then
    from any; when none helps, each airframe's sorties routed again (`reroute_airframes`)
    and the moves tried anew; until neither helps."""
    key = plan_key(state)
    for _ in range(max_rounds):
        if time.perf_counter() > deadline:
            break
        best = _best_move(state, key, state.latest_routes())
        if best is None:
            best = _best_move(state, key, state.live())
        if best is not None:
            state = best.state
            _polish(state, best.touched)
        elif not _rerouted(state, key, deadline):
            break
        key = plan_key(state)
    return state


def _rerouted(state: SortieState, key: Key, deadline: float) -> bool:
    """Whether routing each airframe's points again made the plan better (kept if so)."""
    trial = state.copy()
    if not reroute_airframes(trial, deadline) or not plan_key(trial) < key:
        return False
    state.routes, state.figures, state.dur = trial.routes, trial.figures, trial.dur
    state.energy, state.frames = trial.energy, trial.frames
    return True


def _best_move(state: SortieState, key: Key, sources: list[int]) -> Candidate | None:
    best: Candidate | None = None
    best_key = key
    for gen in (relocations, swaps, splits, merges):
        for cand in gen(state, sources):
            k = plan_key(cand.state)
            if k < best_key:
                best, best_key = cand, k
    return best


def _polish(state: SortieState, touched: list[int]) -> None:
    """2-opt the touched sorties, then each type's schedule improved again."""
    for r in touched:
        state.set_route(r, two_opt(state.costs, state.routes[r], state.types[r])
                        if state.routes[r] else [])
    for t, tc in enumerate(state.costs.types):
        if not packs_bind(tc.crew) or len(state.frames[t]) <= 20:
            state.frames[t] = improve(state.frames[t], state.dur, tc.crew, 50)


def drop_for_limit(plan: SortiePlan, costs: SortieCosts, limit_s: float,
                   priority: np.ndarray) -> tuple[SortiePlan, list[int]]:
    """Hover points left out, the lowest priority first (then the one whose leaving
    shortens the makespan most), from the sorties of airframes that land after limit_s,
    until none does; returns the plan and the nodes left out."""
    state = SortieState.of(costs, plan.routes, plan.types)
    state.frames = [[list(s) for s in f] for f in plan.frames]
    dropped: list[int] = []
    while plan_key(state)[0] > limit_s + 1e-6:
        late = [(r, u) for r in state.late_routes(limit_s) for u in state.routes[r]]
        if not late:
            break
        low = min(priority[u] for _, u in late)
        options = [(plan_key(s := state.without(r, u)), u, s) for r, u in late
                   if priority[u] == low]
        _, u, state = min(options, key=lambda o: (o[0], o[1]))
        dropped.append(u)
    return state.as_plan(), dropped
