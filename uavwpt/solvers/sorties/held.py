"""The makespan searched by ruin and recreate with every airframe's day held under a cap
(kernels in `_held`): hover points near a random one (or a whole random sortie) taken out
and put back one by one at their cheapest place over all sorties (or alone in a new sortie
on an airframe), now and then after a random sortie moved to another airframe; the cost
of a place its energy plus penalties per second a day goes over the cap and per MB or
metre a sortie goes over its storage or battery. `lower_makespan` cuts the cap below the
makespan reached while the search reaches it, saving energy at each cap reached (the
makespan objective's `relax` runs it at a cap of its own). Iterations are counted, not
timed (`SortieParams`: set at K=100, scaled by 100 / K above it): the same input gives
the same plan on any machine that is done before the deadline, read between kernel
calls. Its days are sorties plus turnarounds (`_held._days`, the twin of `crew.day_s`):
recharged packs cap its sorties at the packs, so that none waits, and every plan is
judged by the timetable."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from . import _held
from .crew import Crew, day_s
from .plans import plan_key
from .state import SortieState


def _sortie_cap(max_routes: int | None, crew: Crew) -> int:
    """A type's most sorties for the kernels (-1: no cap): its route cap, and where
    packs are recharged no more than its packs (so that none waits for a recharge,
    which the kernels' days do not count)."""
    caps = [c for c in (max_routes, crew.packs if crew.packs_bind else None) if c is not None]
    return min(caps) if caps else -1


@dataclass
class Packed:
    """A plan's sorties as the kernels' arrays, and its airframes: each type's as the
    plan has them, params.spare more of a type with unlimited airframes."""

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
    state it is made from, and its tuning numbers)."""

    def __init__(self, state: SortieState, seed: int = 0) -> None:
        costs = state.costs
        types = costs.types
        p = self.params = state.params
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
            [p.penalty_s * flight, p.penalty_mb * flight, p.penalty_m * float(self.jpm.max())]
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
        """Each airframe's sorties as rows in its order, params.spare empty rows after."""
        types, spare = self.costs.types, self.params.spare
        frame_ids: list[list[int]] = []
        a_type: list[int] = []
        for t, tc in enumerate(types):
            n = len(state.frames[t]) + (spare if tc.crew.airframes is None else 0)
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
        rows = len(order) + spare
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
        out = SortieState(self.costs, [], [], params=self.params)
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
            self.params.ruin[0],
            self.params.ruin[1],
            self.params.threshold,
            self.params.p_frame,
            self.params.p_sortie,
            self.costs.directed,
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
    """The cap cut by `step` below the longest day reached while the search reaches it
    and the timetable's makespan falls (the cut halved when not, until `least_step`; with
    several types grown by `step_growth` after each cap reached until one is first
    missed, up to `max_step`), energy saved under each cap reached (kept when the
    timetable lands by the cap too), then `hold` iterations at the last cap (kept when
    better); the numbers state.params'. Never a later makespan than `state`'s by the
    timetable."""
    p = state.params
    search = HeldSearch(state, seed)
    tries, polish, hold = (search.scaled(n) for n in (p.tries, p.polish, p.hold))
    best, step = state, p.step
    missed = len(state.costs.types) == 1  # one type: one step at a time
    while step >= p.least_step and time.perf_counter() < deadline:
        cap = longest_day_s(best) * (1 - step)
        found, clear = search.run(best, cap, tries, until_clear=True)
        if not clear or makespan_s(found) >= makespan_s(best) - 1e-6:
            step, missed = step / 2, True
            continue
        polished, clear = search.run(found, cap, polish)
        best = polished if clear and makespan_s(polished) <= cap + 1e-6 else found
        if not missed:
            step = min(step * p.step_growth, p.max_step)
    if time.perf_counter() < deadline:
        held, clear = search.run(best, longest_day_s(best), hold)
        if clear and plan_key(held) < plan_key(best):
            best = held
    return best
