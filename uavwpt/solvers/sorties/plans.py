"""A plan the sortie searches found (`SortiePlan`, read out of a state by `plan_of`) and
how their plans are judged (`plan_key`): the makespan by the timetable, the airframes
landing then, the energy."""

from __future__ import annotations

from dataclasses import dataclass

from .assign import Key, Sequences, schedule_key
from .state import SortieState

INF_KEY: Key = (float("inf"), 0, float("inf"))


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
        ms, at_top, _ = schedule_key(state.frames[t], state.dur, tc.crew, state.params)
        if ms > top + 1e-6:
            top, count = ms, at_top
        elif ms >= top - 1e-6:
            count += at_top
    return (round(top, 6), count, round(sum(state.energy), 3))


def plan_of(state: SortieState) -> SortiePlan:
    """The non-empty sorties, renumbered in their order, and the frames with them."""
    keep = state.live()
    new = {r: i for i, r in enumerate(keep)}
    frames = [[[new[r] for r in seq if r in new] for seq in f] for f in state.frames]
    return SortiePlan([state.routes[r] for r in keep], [state.types[r] for r in keep], frames)
