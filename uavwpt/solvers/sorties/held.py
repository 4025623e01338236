"""The makespan searched by ruin and recreate with every airframe's day held under a cap
(kernels in `_held`): hover points near a random one (or a whole random sortie) taken out
and put back one by one at their cheapest place over all sorties (or alone in a new sortie
on an airframe), now and then after a random sortie moved to another airframe; the cost
of a place its energy plus penalties per second a day goes over the cap and per MB or
metre a sortie goes over its storage or battery. `lower_makespan` cuts the cap below the
makespan reached while the search reaches it, saving energy at each cap reached (the
makespan objective's `relax` runs it at a cap of its own). Iterations are counted, not
timed (set at K=100, scaled by 100 / K above it): the same input gives the same plan on
any machine that is done before the deadline, which is read between kernel calls. Its
days are sorties plus turnarounds: recharged packs cap its sorties at the packs, so that
none waits, and every plan is judged by the timetable."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from . import _held
from .assign import day_s, packs_bind
from .crew import Crew
from .state import SortieState

PENALTY_S = 200.0  # per second of day over the cap, in J a second of flight costs
PENALTY_MB = 1000.0  # per MB over storage, in J a second of flight costs
PENALTY_M = 1000.0  # per metre over battery, in J a metre of flight costs
RUIN = (5, 20)  # hover points taken out per iteration, fewest and most
P_FRAME = 0.1  # iterations that first move a random sortie to another airframe
P_SORTIE = 0.05  # iterations whose ruin is a whole random sortie
THRESHOLD = 0.02  # acceptance over the current plan's cost, falling to 0 over a call
STEP = 0.01  # the first cut of the cap below the makespan reached
# with several UAV types, until a cut is first missed, the next cut after a cap reached:
# STEP_GROWTH times the last, at most MAX_STEP (the energy routes split the work between
# the types by energy, not time: their first makespan is often far above the least)
STEP_GROWTH = 2.0
MAX_STEP = 0.16
LEAST_STEP = 0.001  # a cut below this: the makespan has converged
TRIES = 1000  # iterations that try to reach a cap
POLISH = 3000  # iterations that save energy at each cap reached
HOLD = 3000  # iterations that save energy at the makespan reached
SPARE = 4  # rows for new sorties, and airframes of an unlimited type, beyond today's


def _sortie_cap(max_routes: int | None, crew: Crew) -> int:
    """A type's most sorties for the kernels (-1: no cap): its route cap, and where
    packs are recharged no more than its packs (so that none waits for a recharge,
    which the kernels' days do not count)."""
    caps = [c for c in (max_routes, crew.packs if packs_bind(crew) else None) if c is not None]
    return min(caps) if caps else -1


@dataclass
class Packed:
    """A plan's sorties as the kernels' arrays, and its airframes: each type's as the
    plan has them, SPARE more of a type with unlimited airframes."""

    R: np.ndarray
    size: np.ndarray
    rtype: np.ndarray
    rframe: np.ndarray
    a_type: np.ndarray
    turn: np.ndarray
    alone: np.ndarray  # of a type with unlimited airframes: one sortie at most
    frame_ids: list[list[int]]  # per type: its airframes' ids


class HeldSearch:
    """The kernels' fixed inputs for one SortieCosts (the routed hover points of the
    state it is made from)."""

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
        self.max_routes = np.array(
            [_sortie_cap(tc.max_routes, tc.crew) for tc in types], dtype=np.int64
        )
        flight = max(tc.flight_j_per_m * tc.speed_mps for tc in types)
        self.pen = np.array(
            [PENALTY_S * flight, PENALTY_MB * flight, PENALTY_M * float(self.jpm.max())]
        )
        routed = np.array(sorted(u for r in state.live() for u in state.routes[r]), dtype=np.int64)
        self.neigh = np.zeros((costs.dist.shape[0], len(routed)), dtype=np.int64)
        for u in routed:
            self.neigh[u] = routed[np.argsort(costs.dist[u, routed], kind="stable")]
        self.calls = 0

    def scaled(self, iterations: int) -> int:
        """A count of iterations set at K=100, scaled by 100 / K above it (an iteration
        costs about K), at least 100."""
        k = max(1, self.neigh.shape[1])
        return max(100, int(iterations * min(1.0, 100 / k)))

    def pack(self, state: SortieState) -> Packed:
        """Each airframe's sorties as rows in its order, SPARE empty rows after."""
        types = self.costs.types
        frame_ids: list[list[int]] = []
        a_type: list[int] = []
        for t, tc in enumerate(types):
            n = len(state.frames[t]) + (SPARE if tc.crew.airframes is None else 0)
            frame_ids.append(list(range(len(a_type), len(a_type) + n)))
            a_type += [t] * n
        order = [
            (t, a, r)
            for t, f in enumerate(state.frames)
            for a, seq in enumerate(f)
            for r in seq
            if state.routes[r]
        ]
        assert sorted(r for _, _, r in order) == state.live(), "a sortie no airframe flies"
        rows = len(order) + SPARE
        R = np.zeros((rows, self.costs.dist.shape[0]), dtype=np.int64)
        size = np.zeros(rows, dtype=np.int64)
        rtype = np.zeros(rows, dtype=np.int64)
        rframe = np.full(rows, -1, dtype=np.int64)
        for i, (t, a, r) in enumerate(order):
            route = state.routes[r]
            R[i, : len(route)] = route
            size[i], rtype[i], rframe[i] = len(route), t, frame_ids[t][a]
        return Packed(
            R,
            size,
            rtype,
            rframe,
            np.array(a_type, dtype=np.int64),
            np.array([types[t].crew.turnaround_s for t in a_type], dtype=np.float64),
            np.array([types[t].crew.airframes is None for t in a_type], dtype=np.bool_),
            frame_ids,
        )

    def unpack(self, packed: Packed) -> SortieState:
        """The plan as a SortieState, each type's airframes in the packed order (a type
        with unlimited airframes: those that fly)."""
        out = SortieState(self.costs, [], [])
        frames: list[list[list[int]]] = [[[] for _ in ids] for ids in packed.frame_ids]
        for i in range(packed.size.shape[0]):
            if packed.size[i] == 0:
                continue
            t = int(packed.rtype[i])
            r = out.add_route([int(u) for u in packed.R[i, : packed.size[i]]], t)
            frames[t][packed.frame_ids[t].index(int(packed.rframe[i]))].append(r)
        out.frames = [
            [seq for seq in f if seq] if self.costs.types[t].crew.airframes is None else f
            for t, f in enumerate(frames)
        ]
        return out

    def run(
        self, state: SortieState, cap_s: float, iterations: int, until_clear: bool = False
    ) -> tuple[SortieState, bool]:
        """The kernel's search from `state` (seeded by this search's seed and its count
        of calls): its plan, and whether that keeps every day under cap_s and every
        sortie within its battery and storage by routing's own test."""
        p = self.pack(state)
        self.calls += 1
        R, size, rtype, rframe, clear = _held.lns(
            p.R,
            p.size,
            p.rtype,
            p.rframe,
            self.costs.dist,
            self.costs.demand,
            self.hm,
            self.hs,
            self.depot,
            self.cap_data,
            self.cap_len,
            self.speed,
            self.jpm,
            self.max_routes,
            p.a_type,
            p.turn,
            p.alone,
            float(cap_s),
            self.pen,
            self.neigh,
            iterations,
            self.seed * 1_000_003 + self.calls,
            until_clear,
            RUIN[0],
            RUIN[1],
            THRESHOLD,
            P_FRAME,
            P_SORTIE,
        )
        out = self.unpack(Packed(R, size, rtype, rframe, p.a_type, p.turn, p.alone, p.frame_ids))
        return out, bool(clear) and all(out.figures[r].fits for r in out.live())


def makespan_s(state: SortieState) -> float:
    """The last landing by the timetable (recharged packs can make airframes wait)."""
    return max((e for t in range(len(state.frames)) for e in state.airframe_ends(t)), default=0.0)


def longest_day_s(state: SortieState) -> float:
    """The longest airframe's sorties plus turnarounds: the makespan the kernels count."""
    return max(
        (
            day_s(seq, state.dur, tc.crew)
            for tc, f in zip(state.costs.types, state.frames, strict=True)
            for seq in f
        ),
        default=0.0,
    )


def lower_makespan(state: SortieState, deadline: float, seed: int = 0) -> SortieState:
    """The cap cut by STEP below the longest day reached while the search reaches it and
    the timetable's makespan falls (the cut halved when not, until LEAST_STEP; with
    several types doubled after each cap reached until one is first missed, up to
    MAX_STEP), energy saved under each cap reached (kept when the timetable lands by the
    cap too), then HOLD iterations at the last cap (kept when better). Never a later
    makespan than `state`'s by the timetable."""
    from .makespan import plan_key

    search = HeldSearch(state, seed)
    tries, polish, hold = (search.scaled(n) for n in (TRIES, POLISH, HOLD))
    best, step = state, STEP
    missed = len(state.costs.types) == 1  # one type: one STEP at a time
    while step >= LEAST_STEP and time.perf_counter() < deadline:
        cap = longest_day_s(best) * (1 - step)
        found, clear = search.run(best, cap, tries, until_clear=True)
        if not clear or makespan_s(found) >= makespan_s(best) - 1e-6:
            step, missed = step / 2, True
            continue
        polished, clear = search.run(found, cap, polish)
        best = polished if clear and makespan_s(polished) <= cap + 1e-6 else found
        if not missed:
            step = min(step * STEP_GROWTH, MAX_STEP)
    if time.perf_counter() < deadline:
        held, clear = search.run(best, longest_day_s(best), hold)
        if clear and plan_key(held) < plan_key(best):
            best = held
    return best
