"""The energy descent's moves, each a new state and the sorties it touched: a hover point
of a source sortie relocated into another sortie at its cheapest place, swapped with one
of its nearest hover points on another airframe (`SortieParams.nearest`), two sorties of
one airframe merged."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from .state import SortieState


@dataclass
class Candidate:
    state: SortieState
    touched: list[int]


def _airframe_of(state: SortieState) -> dict[int, tuple[int, int]]:
    return {r: (t, a) for t, f in enumerate(state.frames) for a, seq in enumerate(f) for r in seq}


def _cheapest_place(state: SortieState, route: list[int], t: int, u: int) -> tuple[int, float]:
    """Where u costs least in the route, and the metres it adds there."""
    depot = state.costs.types[t].depot
    seq = np.array([depot, *route, depot], dtype=np.int64)
    d = state.costs.dist
    added = d[seq[:-1], u] + d[u, seq[1:]] - d[seq[:-1], seq[1:]]
    j = int(np.argmin(added))
    return j, float(added[j])


def _ends(state: SortieState, r: int, i: int) -> tuple[int, int]:
    """The nodes before and after place i of sortie r (the depot at either end)."""
    route, depot = state.routes[r], state.costs.types[state.types[r]].depot
    return (route[i - 1] if i > 0 else depot, route[i + 1] if i + 1 < len(route) else depot)


def relocations(state: SortieState, sources: list[int]) -> Iterator[Candidate]:
    """Each hover point of a source sortie into each other sortie."""
    costs, d = state.costs, state.costs.dist
    for r in sources:
        tr = state.types[r]
        for i, u in enumerate(state.routes[r]):
            a, b = _ends(state, r, i)
            rest = state.routes[r][:i] + state.routes[r][i + 1 :]
            rest_f = (
                costs.changed(state.figures[r], tr, d[a, b] - d[a, u] - d[u, b], u, -1)
                if rest
                else costs.figures([], tr)
            )
            for q in state.live():
                if q == r:
                    continue
                tq = state.types[q]
                j, added = _cheapest_place(state, state.routes[q], tq, u)
                grown_f = costs.changed(state.figures[q], tq, added, u, 1)
                if not grown_f.fits:
                    continue
                cand = state.copy()
                cand.set_route(r, rest, rest_f)
                cand.set_route(q, [*state.routes[q][:j], u, *state.routes[q][j:]], grown_f)
                yield Candidate(cand, [r, q])


def swaps(state: SortieState, sources: list[int]) -> Iterator[Candidate]:
    """Each hover point of a source sortie swapped, in place, with each of its nearest
    hover points on each other airframe."""
    where = _airframe_of(state)
    place = {u: (q, j) for q in state.live() for j, u in enumerate(state.routes[q])}
    flown: dict[tuple[int, int], list[int]] = {}
    for q in state.live():
        flown.setdefault(where.get(q, (-1, q)), []).extend(state.routes[q])
    by_frame = {f: np.array(nodes, dtype=np.int64) for f, nodes in flown.items()}
    costs, d = state.costs, state.costs.dist
    for r in sources:
        for i, u in enumerate(state.routes[r]):
            near = [
                int(v)
                for f, nodes in by_frame.items()
                if f != where.get(r, (-1, r))
                for v in nodes[np.argsort(d[u, nodes], kind="stable")[: state.params.nearest]]
            ]
            a, b = _ends(state, r, i)
            for v in near:
                q, j = place[v]
                c, e = _ends(state, q, j)
                fa = costs.changed(
                    costs.changed(
                        state.figures[r],
                        state.types[r],
                        d[a, v] + d[v, b] - d[a, u] - d[u, b],
                        u,
                        -1,
                    ),
                    state.types[r],
                    0.0,
                    v,
                    1,
                )
                fb = costs.changed(
                    costs.changed(
                        state.figures[q],
                        state.types[q],
                        d[c, u] + d[u, e] - d[c, v] - d[v, e],
                        v,
                        -1,
                    ),
                    state.types[q],
                    0.0,
                    u,
                    1,
                )
                if not (fa.fits and fb.fits):
                    continue
                ra, rb = list(state.routes[r]), list(state.routes[q])
                ra[i], rb[j] = v, u
                cand = state.copy()
                cand.set_route(r, ra, fa)
                cand.set_route(q, rb, fb)
                yield Candidate(cand, [r, q])


def merges(state: SortieState, sources: list[int]) -> Iterator[Candidate]:
    """Two source sorties of one airframe flown as one (either first), when it fits."""
    where = _airframe_of(state)
    for i, r in enumerate(sources):
        for q in sources[i + 1 :]:
            if where.get(r) != where.get(q) or r not in where:
                continue
            t = state.types[r]
            for joined in (
                state.routes[r] + state.routes[q],
                state.routes[r] + state.routes[q][::-1],
            ):
                if state.fits(joined, t):
                    cand = state.copy()
                    cand.set_route(r, joined)
                    cand.set_route(q, [])
                    yield Candidate(cand, [r])
