"""What a sortie costs in time and energy, per UAV type, over the routing problem's nodes:
the legs (straight, or bent round no-fly zones), each hover point's stay and energy as the
type serving it has them, the type's speed, battery, storage and crew."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..allocation import Allocation
from ..layout import Layout
from ..routing.problem import RoutingProblem
from .crew import Crew


@dataclass(frozen=True)
class TypeCosts:
    depot: int  # the node its sorties start and end at
    cap_data: float
    cap_len: float  # the usable battery in metres of this type's flight
    hover_m: np.ndarray  # per node: hover energy in metres of flight
    hover_s: np.ndarray  # per node: charge plus collect time
    speed_mps: float
    flight_j_per_m: float
    crew: Crew
    max_routes: int | None  # the type's count, max_uavs or unrecharged packs


@dataclass(frozen=True)
class SortieCosts:
    xy: np.ndarray
    dist: np.ndarray
    demand: np.ndarray
    types: list[TypeCosts]

    @classmethod
    def of(cls, problem: RoutingProblem, layout: Layout, allocs: list[Allocation],
           nodes: np.ndarray) -> SortieCosts:
        """node i+1 is hover point nodes[i]; nodes past the hover points are depots."""
        pad = np.zeros(problem.n_nodes - 1 - nodes.shape[0])
        types = []
        for ut, member, alloc in zip(problem.types, layout.fleet, allocs, strict=True):
            u = member.params.uav
            stay = alloc.charge_s[nodes] + alloc.max_collect_s[nodes]
            types.append(TypeCosts(ut.depot, ut.cap_data, ut.cap_len, ut.hover_m,
                                   np.r_[0.0, stay, pad], u.speed_mps, u.flight_j_per_m,
                                   Crew.of(u), ut.count))
        return cls(problem.xy, problem.dist, problem.demand, types)

    def length_m(self, route: Sequence[int], t: int) -> float:
        if not len(route):
            return 0.0
        seq = np.r_[self.types[t].depot, np.asarray(route, dtype=np.int64),
                    self.types[t].depot]
        return float(self.dist[seq[:-1], seq[1:]].sum())

    def figures(self, route: Sequence[int], t: int) -> tuple[float, float, float, float]:
        """(length m, duration s, energy J, data MB) of a sortie; all 0 when empty."""
        if not len(route):
            return 0.0, 0.0, 0.0, 0.0
        tc = self.types[t]
        idx = np.asarray(route, dtype=np.int64)
        length = self.length_m(route, t)
        return (length, length / tc.speed_mps + float(tc.hover_s[idx].sum()),
                (length + float(tc.hover_m[idx].sum())) * tc.flight_j_per_m,
                float(self.demand[idx].sum()))

    def fits(self, length_m: float, route: Sequence[int], t: int) -> bool:
        tc = self.types[t]
        idx = np.asarray(route, dtype=np.int64)
        return bool(self.demand[idx].sum() <= tc.cap_data
                    and length_m + tc.hover_m[idx].sum() <= tc.cap_len)
