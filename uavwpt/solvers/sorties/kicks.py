"""A random step away from a converged schedule, for the makespan search to descend from
anew: a hover point of an airframe that lands last relocated to another airframe's
sortie, or the tail of one of its sorties flown by another airframe; any that fits, better
or not. Seeded: the same seed, the same kicks."""

from __future__ import annotations

import random

from .state import SortieState


def kick(state: SortieState, rng: random.Random, moves: int = 2,
         splitting: bool = True) -> SortieState:
    """`moves` random relocations or (`splitting`) splits from the latest airframes."""
    out = state.copy()
    for _ in range(moves):
        late = [r for r in out.latest_routes() if out.routes[r]]
        if not late:
            break
        r = rng.choice(late)
        if not splitting or rng.random() < 0.5 or len(out.routes[r]) < 2:
            _relocate_one(out, r, rng)
        else:
            _split_one(out, r, rng)
    return out


def _relocate_one(state: SortieState, r: int, rng: random.Random) -> None:
    where = {q: (t, a) for t, f in enumerate(state.frames) for a, seq in enumerate(f)
             for q in seq}
    others = [q for q in state.live() if where.get(q) != where.get(r)]
    if not others:
        return
    u = rng.choice(state.routes[r])
    q = rng.choice(others)
    t = state.types[q]
    grown = min(([*state.routes[q][:j], u, *state.routes[q][j:]]
                 for j in range(len(state.routes[q]) + 1)),
                key=lambda g: state.costs.length_m(g, t))
    if state.fits(grown, t):
        state.set_route(r, [x for x in state.routes[r] if x != u])
        state.set_route(q, grown)


def _split_one(state: SortieState, r: int, rng: random.Random) -> None:
    t, a = next((t, a) for t, f in enumerate(state.frames) for a, seq in enumerate(f)
                if r in seq)
    others = [b for b in range(len(state.frames[t])) if b != a]
    if not others:
        return
    cut = rng.randrange(1, len(state.routes[r]))
    tail = state.routes[r][cut:]
    state.set_route(r, state.routes[r][:cut])
    new = state.add_route(tail, t)
    state.frames[t][rng.choice(others)].append(new)
