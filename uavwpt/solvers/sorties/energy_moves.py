"""The energy descent's moves between two sorties, yielded only when they shorten the
flight and both sorties still fit their battery and storage (the makespan is the
descent's key to judge): the tails of two sorties of a type exchanged (2-opt*: either
head with the other's tail, or the two heads together and the two tails together), and a
chain of hover points (`SortieParams.chain` long) moved, either way round, to its
cheapest place in another sortie."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from .sortie_moves import Candidate
from .state import SortieState


def _closed(state: SortieState, r: int) -> np.ndarray:
    depot = state.costs.types[state.types[r]].depot
    return np.array([depot, *state.routes[r], depot], dtype=np.int64)


def _pair(
    state: SortieState, r: int, q: int, new_r: list[int], new_q: list[int]
) -> Candidate | None:
    """Sorties r and q flown as new_r and new_q, when both fit and the energy falls."""
    costs = state.costs
    fr, fq = costs.figures(new_r, state.types[r]), costs.figures(new_q, state.types[q])
    if not (fr.fits and fq.fits):
        return None
    if fr.energy_j + fq.energy_j >= state.energy[r] + state.energy[q] - 1e-9:
        return None
    cand = state.copy()
    cand.set_route(r, new_r, fr)
    cand.set_route(q, new_q, fq)
    return Candidate(cand, [r, q])


def tail_exchanges(state: SortieState, sources: list[int]) -> Iterator[Candidate]:
    """Each pair of sorties of a type cut once each (after i of r's nodes, j of q's):
    r's head with q's tail and q's head with r's tail, or r's head with q's head reversed
    and r's tail reversed with q's tail; those that shorten the two."""
    d, gain_m = state.costs.dist, state.params.gain_m
    live = state.live()
    for r in sources:
        a = _closed(state, r)
        for q in live:
            if (q <= r and q in sources) or q == r or state.types[q] != state.types[r]:
                continue
            b = _closed(state, q)
            old = d[a[:-1], a[1:]][:, None] + d[b[:-1], b[1:]][None, :]
            straight = d[a[:-1][:, None], b[1:][None, :]] + d[b[:-1][None, :], a[1:][:, None]]
            crossed = d[a[:-1][:, None], b[:-1][None, :]] + d[a[1:][:, None], b[1:][None, :]]
            ra, rb = state.routes[r], state.routes[q]
            for gain, flip in ((old - straight, False), (old - crossed, True)):
                for i, j in zip(*np.nonzero(gain > gain_m), strict=True):
                    if flip:
                        new_r, new_q = ra[:i] + rb[:j][::-1], ra[i:][::-1] + rb[j:]
                    else:
                        new_r, new_q = ra[:i] + rb[j:], rb[:j] + ra[i:]
                    if new_r and new_q and (cand := _pair(state, r, q, new_r, new_q)):
                        yield cand


def chain_relocations(state: SortieState, sources: list[int]) -> Iterator[Candidate]:
    """Each chain of params.chain consecutive hover points of a source sortie moved into its
    cheapest place, as it is or reversed, in each other sortie; those that shorten the
    two."""
    d = state.costs.dist
    for r in sources:
        a = _closed(state, r)
        route = state.routes[r]
        for size in state.params.chain:
            for i in range(len(route) - size + 1):
                s0, s1 = route[i], route[i + size - 1]
                saved = d[a[i], s0] + d[s1, a[i + size + 1]] - d[a[i], a[i + size + 1]]
                yield from _chain_into(state, r, i, size, float(saved))


def _chain_into(state: SortieState, r: int, i: int, size: int, saved: float) -> Iterator[Candidate]:
    d = state.costs.dist
    route = state.routes[r]
    chain = route[i : i + size]
    rest = route[:i] + route[i + size :]
    for q in state.live():
        if q == r:
            continue
        b = _closed(state, q)
        base = d[b[:-1], b[1:]]
        ways = (
            d[b[:-1], chain[0]] + d[chain[-1], b[1:]] - base,
            d[b[:-1], chain[-1]] + d[chain[0], b[1:]] - base,
        )
        for way, added in enumerate(ways):
            j = int(np.argmin(added))
            if added[j] >= saved - state.params.gain_m:
                continue
            piece = chain if way == 0 else chain[::-1]
            grown = [*state.routes[q][:j], *piece, *state.routes[q][j:]]
            if rest and (cand := _pair(state, r, q, rest, grown)):
                yield cand
