"""The makespan search's moves, each a new state and the sorties it touched: a hover point
of a source sortie relocated into another airframe's sortie (its cheapest place), swapped
with one of its nearest hover points there, a source sortie split with its tail flown by
another airframe of its type, two sorties of one airframe merged."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from .state import SortieState

NEAREST = 8  # swap partners per hover point


@dataclass
class Candidate:
    state: SortieState
    touched: list[int]


def _airframe_of(state: SortieState) -> dict[int, tuple[int, int]]:
    return {r: (t, a) for t, f in enumerate(state.frames) for a, seq in enumerate(f)
            for r in seq}


def _cheapest_place(state: SortieState, route: list[int], t: int, u: int) -> int:
    depot = state.costs.types[t].depot
    seq = np.r_[depot, np.asarray(route, dtype=np.int64), depot]
    d = state.costs.dist
    return int(np.argmin(d[seq[:-1], u] + d[u, seq[1:]] - d[seq[:-1], seq[1:]]))


def relocations(state: SortieState, sources: list[int]) -> Iterator[Candidate]:
    """Each hover point of a source sortie into each sortie of another airframe."""
    where = _airframe_of(state)
    for r in sources:
        for u in state.routes[r]:
            rest = [x for x in state.routes[r] if x != u]
            for q in state.live():
                if q == r or where.get(q) == where.get(r):
                    continue
                tq = state.types[q]
                j = _cheapest_place(state, state.routes[q], tq, u)
                grown = [*state.routes[q][:j], u, *state.routes[q][j:]]
                if not state.fits(grown, tq):
                    continue
                cand = state.copy()
                cand.set_route(r, rest)
                cand.set_route(q, grown)
                yield Candidate(cand, [r, q])


def swaps(state: SortieState, sources: list[int]) -> Iterator[Candidate]:
    """Each hover point of a source sortie swapped, in place, with one of its nearest
    hover points on another airframe."""
    where = _airframe_of(state)
    route_of = {u: q for q in state.live() for u in state.routes[q]}
    d = state.costs.dist
    for r in sources:
        for i, u in enumerate(state.routes[r]):
            near = [v for v in np.argsort(d[u], kind="stable")[1:4 * NEAREST].tolist()
                    if v in route_of and where.get(route_of[v]) != where.get(r)][:NEAREST]
            for v in near:
                q = route_of[v]
                a = list(state.routes[r])
                b = list(state.routes[q])
                a[i], b[b.index(v)] = v, u
                if not (state.fits(a, state.types[r]) and state.fits(b, state.types[q])):
                    continue
                cand = state.copy()
                cand.set_route(r, a)
                cand.set_route(q, b)
                yield Candidate(cand, [r, q])


def splits(state: SortieState, sources: list[int]) -> Iterator[Candidate]:
    """Each source sortie cut in two, its tail a new sortie at the end of another airframe
    of its type (a new airframe when the type's are unlimited)."""
    where = _airframe_of(state)
    for r in sources:
        if r not in where or len(state.routes[r]) < 2:
            continue
        t, a = where[r]
        others = [b for b in range(len(state.frames[t])) if b != a]
        if state.costs.types[t].crew.airframes is None:
            others.append(len(state.frames[t]))
        for c in range(1, len(state.routes[r])):
            for b in others:
                cand = state.copy()
                cand.set_route(r, state.routes[r][:c])
                new = cand.add_route(state.routes[r][c:], t)
                if b == len(cand.frames[t]):
                    cand.frames[t].append([])
                cand.frames[t][b].append(new)
                yield Candidate(cand, [r, new])


def merges(state: SortieState, sources: list[int]) -> Iterator[Candidate]:
    """Two source sorties of one airframe flown as one (either first), when it fits."""
    where = _airframe_of(state)
    for i, r in enumerate(sources):
        for q in sources[i + 1:]:
            if where.get(r) != where.get(q) or r not in where:
                continue
            t = state.types[r]
            for joined in (state.routes[r] + state.routes[q],
                           state.routes[r] + state.routes[q][::-1]):
                if state.fits(joined, t):
                    cand = state.copy()
                    cand.set_route(r, joined)
                    cand.set_route(q, [])
                    yield Candidate(cand, [r])
