"""The sorties under search: each one's nodes, type and figures, and each type's airframes
with the sorties they fly. An emptied sortie keeps its index (flown by no airframe) until
the plan is read out."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from .assign import Sequences
from .crew import airframe_ends
from .sortie_costs import Figures, SortieCosts
from .sortie_params import DEFAULT_SORTIE, SortieParams


@dataclass
class SortieState:
    """The sorties (nodes, type, figures, duration, energy; an emptied one keeps its
    index), each type's airframes' sequences of them, and the searches' tuning numbers."""

    costs: SortieCosts
    routes: list[list[int]]
    types: list[int]
    figures: list[Figures] = field(default_factory=list)
    dur: list[float] = field(default_factory=list)
    energy: list[float] = field(default_factory=list)
    frames: list[Sequences] = field(default_factory=list)
    params: SortieParams = DEFAULT_SORTIE

    @classmethod
    def of(
        cls,
        costs: SortieCosts,
        routes: Sequence[Sequence[int]],
        types: Sequence[int],
        params: SortieParams = DEFAULT_SORTIE,
    ) -> SortieState:
        state = cls(costs, [], [], params=params)
        for r, t in zip(routes, types, strict=True):
            state.add_route(list(r), t)
        return state

    def add_route(self, route: list[int], t: int) -> int:
        self.routes.append([])
        self.types.append(t)
        self.figures.append(self.costs.figures([], t))
        self.dur.append(0.0)
        self.energy.append(0.0)
        self.set_route(len(self.routes) - 1, route)
        return len(self.routes) - 1

    def set_route(self, r: int, route: list[int], figures: Figures | None = None) -> None:
        """Sortie r flies `route` (its figures, given or recounted); emptied, no airframe
        flies it."""
        self.routes[r] = route
        f = figures if figures is not None else self.costs.figures(route, self.types[r])
        self.figures[r], self.dur[r], self.energy[r] = f, f.duration_s, f.energy_j
        if not route and self.frames:
            for seq in self.frames[self.types[r]]:
                if r in seq:
                    seq.remove(r)

    def copy(self) -> SortieState:
        return SortieState(
            self.costs,
            list(self.routes),
            list(self.types),
            list(self.figures),
            list(self.dur),
            list(self.energy),
            [[list(s) for s in f] for f in self.frames],
            self.params,
        )

    def live(self) -> list[int]:
        return [r for r, route in enumerate(self.routes) if route]

    def fits(self, route: list[int], t: int) -> bool:
        return self.costs.figures(route, t).fits

    def airframe_ends(self, t: int) -> list[float]:
        """Type t's airframes' last landings (`crew.airframe_ends`)."""
        return airframe_ends(self.frames[t], self.dur, self.costs.types[t].crew)

    def late_routes(self, limit_s: float) -> list[int]:
        """The sorties of airframes that land after limit_s."""
        return [
            r
            for t in range(len(self.frames))
            for a, e in enumerate(self.airframe_ends(t))
            if e > limit_s + 1e-6
            for r in self.frames[t][a]
        ]

    def without(self, r: int, node: int) -> SortieState:
        out = self.copy()
        out.set_route(r, [u for u in self.routes[r] if u != node])
        return out


def two_opt(costs: SortieCosts, route: list[int], t: int) -> list[int]:
    """The route with segments reversed while one makes it shorter (first improvement);
    with directed legs a reversed segment is priced as flown backwards."""
    seq = np.r_[costs.types[t].depot, np.asarray(route, dtype=np.int64), costs.types[t].depot]
    d = costs.dist
    legs = d[np.ix_(seq, seq)]  # every leg a reversal can fly
    directed = not np.array_equal(legs, legs.T)
    better = True
    while better:
        better = False
        for i in range(1, len(seq) - 2):
            a, b = seq[i - 1], seq[i]
            c, e = seq[i + 1 : -1], seq[i + 2 :]
            gain = d[a, b] + d[c, e] - d[a, c] - d[b, e]
            if directed:  # seq[i..j] reversed: its legs flown backwards
                inner = seq[i : len(seq) - 1]
                gain -= np.cumsum(d[inner[1:], inner[:-1]] - d[inner[:-1], inner[1:]])
            j = int(np.argmax(gain))
            if gain[j] > 1e-9:
                seq[i : i + j + 2] = seq[i : i + j + 2][::-1].copy()
                better = True
    return [int(x) for x in seq[1:-1]]
