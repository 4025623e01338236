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
    def of(
        cls, problem: RoutingProblem, layout: Layout, allocs: list[Allocation], nodes: np.ndarray
    ) -> SortieCosts:
        """node i+1 is hover point nodes[i]; nodes past the hover points are depots."""
        pad = np.zeros(problem.n_nodes - 1 - nodes.shape[0])
        types = []
        for ut, member, alloc in zip(problem.types, layout.fleet, allocs, strict=True):
            u = member.params.uav
            stay = alloc.charge_s[nodes] + alloc.max_collect_s[nodes]
            types.append(
                TypeCosts(
                    ut.depot,
                    ut.cap_data,
                    ut.cap_len,
                    ut.hover_m,
                    np.r_[0.0, stay, pad],
                    u.speed_mps,
                    u.flight_j_per_m,
                    Crew.of(u),
                    ut.count,
                )
            )
        return cls(problem.xy, problem.dist, problem.demand, types)

    def length_m(self, route: Sequence[int], t: int) -> float:
        if not len(route):
            return 0.0
        depot = self.types[t].depot
        seq = np.array([depot, *route, depot], dtype=np.int64)
        return float(self.dist[seq[:-1], seq[1:]].sum())

    def figures(self, route: Sequence[int], t: int) -> Figures:
        """A sortie's figures, counted from its nodes; all 0 when empty."""
        if not len(route):
            return self.make(t, 0.0, 0.0, 0.0, 0.0)
        tc = self.types[t]
        idx = np.array(route, dtype=np.int64)
        return self.make(
            t,
            self.length_m(route, t),
            float(tc.hover_s[idx].sum()),
            float(tc.hover_m[idx].sum()),
            float(self.demand[idx].sum()),
        )

    def make(
        self, t: int, length_m: float, hover_s: float, hover_m: float, data_mb: float
    ) -> Figures:
        """A type-t sortie's figures from its length and its hover points' sums."""
        tc = self.types[t]
        length_m, hover_s, hover_m = float(length_m), float(hover_s), float(hover_m)
        data_mb = float(data_mb)
        return Figures(
            length_m,
            hover_s,
            hover_m,
            data_mb,
            length_m / tc.speed_mps + hover_s,
            (length_m + hover_m) * tc.flight_j_per_m,
            data_mb <= tc.cap_data and length_m + hover_m <= tc.cap_len,
        )

    def changed(self, f: Figures, t: int, d_length: float, node: int, sign: int) -> Figures:
        """f with its length changed by d_length and `node` added (sign 1) or taken out
        (-1)."""
        tc = self.types[t]
        return self.make(
            t,
            f.length_m + d_length,
            f.hover_s + sign * float(tc.hover_s[node]),
            f.hover_m + sign * float(tc.hover_m[node]),
            f.data_mb + sign * float(self.demand[node]),
        )


@dataclass(frozen=True)
class Figures:
    """A sortie's length, the sums of its hover points' stays, hover energy (metres of
    flight) and data; then its duration, energy and whether it fits its type's battery
    and storage (routing's test)."""

    length_m: float
    hover_s: float
    hover_m: float
    data_mb: float
    duration_s: float
    energy_j: float
    fits: bool
