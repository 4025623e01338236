"""The makespan searched by ruin and recreate with every airframe's day held under a cap
(kernels in `_held`): hover points near a random one taken out and put back one by one at
their cheapest place over all sorties (or alone in a new sortie on an airframe), the cost
of a place its energy plus penalties per second a day goes over the cap and per MB or
metre a sortie goes over its storage or battery. `lower_makespan` cuts the cap below the
makespan reached while the search reaches it, saving energy at each cap reached (the
makespan objective's `relax` runs it at a cap of its own). Iterations are counted, not
timed: the same input gives the same plan on any machine (the deadline only guards,
between calls). Its days are sorties plus turnarounds: where recharged packs make an
airframe wait, the caller counts the timetable."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from . import _held
from .assign import packs_bind
from .crew import Crew
from .state import SortieState

PENALTY_S = 200.0  # per second of day over the cap, in J a second of flight costs
PENALTY_MB = 1000.0  # per MB over storage, in J a second of flight costs
PENALTY_M = 1000.0  # per metre over battery, in J a metre of flight costs
RUIN = (5, 20)  # hover points taken out per iteration, fewest and most
THRESHOLD = 0.02  # acceptance over the current plan's cost, falling to 0 over a call
STEP = 0.01  # the first cut of the cap below the makespan reached
LEAST_STEP = 0.001  # a cut below this: the makespan has converged
TRIES = 1000  # iterations that try to reach a cap
POLISH = 3000  # iterations that save energy at each cap reached
HOLD = 3000  # iterations that save energy at the makespan reached
SPARE = 4  # rows for new sorties, and airframes of an unlimited type, beyond today's


def _sortie_cap(max_routes: int | None, crew: Crew) -> int:
    """A type's most sorties for the kernels (-1: no cap): its route cap, and where
    packs are recharged no more than its packs (so that none waits for a recharge,
    which the kernels' days do not count)."""
    caps = [c for c in (max_routes, crew.packs if packs_bind(crew) else None)
            if c is not None]
    return min(caps) if caps else -1


@dataclass
class Packed:
    """A plan's sorties as the kernels' arrays."""

    R: np.ndarray
    size: np.ndarray
    rtype: np.ndarray
    rframe: np.ndarray


class HeldSearch:
    """The kernels' fixed inputs for one SortieState's costs and airframes."""

    def __init__(self, state: SortieState, seed: int = 0) -> None:
        costs = state.costs
        types = costs.types
        self.costs = costs
        self.seed = seed
        self.hm = np.stack([tc.hover_m for tc in types]).astype(np.float64)
        self.hs = np.stack([tc.hover_s for tc in types]).astype(np.float64)
        self.depot = np.array([tc.depot for tc in types], dtype=np.int64)
        self.cap_data = np.array([tc.cap_data for tc in types], dtype=np.float64)
        self.cap_len = np.array([tc.cap_len for tc in types], dtype=np.float64)
        self.speed = np.array([tc.speed_mps for tc in types], dtype=np.float64)
        self.jpm = np.array([tc.flight_j_per_m for tc in types], dtype=np.float64)
        self.max_routes = np.array([_sortie_cap(tc.max_routes, tc.crew) for tc in types],
                                   dtype=np.int64)
        flight = max(tc.flight_j_per_m * tc.speed_mps for tc in types)
        self.pen = np.array([PENALTY_S * flight, PENALTY_MB * flight,
                             PENALTY_M * float(self.jpm.max())])
        # airframes: each type's as the state has them, an unlimited type SPARE more
        self.frame_ids: list[list[int]] = []
        a_type: list[int] = []
        for t, tc in enumerate(types):
            n = len(state.frames[t]) + (SPARE if tc.crew.airframes is None else 0)
            self.frame_ids.append(list(range(len(a_type), len(a_type) + n)))
            a_type += [t] * n
        self.a_type = np.array(a_type, dtype=np.int64)
        self.turn = np.array([types[t].crew.turnaround_s for t in a_type], dtype=np.float64)
        self.alone = np.array([types[t].crew.airframes is None for t in a_type], dtype=np.bool_)
        routed = np.array(sorted(u for r in state.live() for u in state.routes[r]),
                          dtype=np.int64)
        n = costs.dist.shape[0]
        self.neigh = np.zeros((n, len(routed)), dtype=np.int64)
        for u in routed:
            self.neigh[u] = routed[np.argsort(costs.dist[u, routed], kind="stable")]
        self.calls = 0

    def pack(self, state: SortieState) -> Packed:
        """Each airframe's sorties as rows in its order, SPARE empty rows after."""
        rows = len(state.live()) + SPARE
        R = np.zeros((rows, self.costs.dist.shape[0]), dtype=np.int64)
        size = np.zeros(rows, dtype=np.int64)
        rtype = np.zeros(rows, dtype=np.int64)
        rframe = np.full(rows, -1, dtype=np.int64)
        order = [(t, a, r) for t, f in enumerate(state.frames) for a, seq in enumerate(f)
                 for r in seq if state.routes[r]]
        for i, (t, a, r) in enumerate(order):
            route = state.routes[r]
            R[i, :len(route)] = route
            size[i], rtype[i], rframe[i] = len(route), t, self.frame_ids[t][a]
        return Packed(R, size, rtype, rframe)

    def unpack(self, packed: Packed) -> SortieState:
        """The plan as a SortieState, each type's airframes in the state's order."""
        out = SortieState(self.costs, [], [])
        frames: list[list[list[int]]] = [[[] for _ in ids] for ids in self.frame_ids]
        for i in range(packed.size.shape[0]):
            if packed.size[i] == 0:
                continue
            t = int(packed.rtype[i])
            r = out.add_route([int(u) for u in packed.R[i, :packed.size[i]]], t)
            frames[t][self.frame_ids[t].index(int(packed.rframe[i]))].append(r)
        out.frames = [[seq for seq in f if seq] if self.costs.types[t].crew.airframes
                      is None else f for t, f in enumerate(frames)]
        return out

    def run(self, state: SortieState, cap_s: float, iterations: int,
            until_clear: bool = False) -> tuple[SortieState, bool]:
        """The kernel's search from `state` (seeded by this search's seed and its count
        of calls): its plan, and whether it keeps under cap_s with nothing over."""
        p = self.pack(state)
        self.calls += 1
        R, size, rtype, rframe, clear, _ = _held.lns(
            p.R, p.size, p.rtype, p.rframe, self.costs.dist, self.costs.demand, self.hm,
            self.hs, self.depot, self.cap_data, self.cap_len, self.speed, self.jpm,
            self.max_routes, self.a_type, self.turn, self.alone, float(cap_s), self.pen,
            self.neigh, iterations, self.seed * 1_000_003 + self.calls, until_clear,
            RUIN[0], RUIN[1], THRESHOLD)
        return self.unpack(Packed(R, size, rtype, rframe)), bool(clear)


def makespan_s(state: SortieState) -> float:
    """The last landing by the timetable (recharged packs can make airframes wait)."""
    return max((e for t in range(len(state.frames)) for e in state.airframe_ends(t)),
               default=0.0)


def longest_day_s(state: SortieState) -> float:
    """The longest airframe's sorties plus turnarounds: the makespan the kernels count."""
    return max((sum(state.dur[r] for r in seq) + max(0, len(seq) - 1) * tc.crew.turnaround_s
                for tc, f in zip(state.costs.types, state.frames, strict=True) for seq in f),
               default=0.0)


def lower_makespan(state: SortieState, deadline: float, seed: int = 0) -> SortieState:
    """The cap cut by STEP below the longest day reached while the search reaches it and
    the timetable's makespan falls (the cut halved when not, until LEAST_STEP), energy
    saved at each cap reached, then HOLD iterations at the last; the plan of least
    (makespan, airframes landing then, energy) found."""
    from .makespan import plan_key

    search = HeldSearch(state, seed)
    best, step = state, STEP
    while step >= LEAST_STEP and time.perf_counter() < deadline:
        cap = longest_day_s(best) * (1 - step)
        found, clear = search.run(best, cap, TRIES, until_clear=True)
        if not clear or makespan_s(found) >= makespan_s(best) - 1e-6:
            step /= 2
            continue
        polished, clear = search.run(found, cap, POLISH)
        best = polished if clear else found
    if time.perf_counter() < deadline:
        held, clear = search.run(best, longest_day_s(best), HOLD)
        if clear and plan_key(held) < plan_key(best):
            best = held
    return best
