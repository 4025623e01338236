"""What a sortie costs in time and energy, per UAV type, over the routing problem's nodes:
the one cost model (`solvers/costs.py`) of the routing problem, each type with its crew."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..allocation import Allocation
from ..costs import FleetCosts, TypeCosts
from ..layout import Layout
from ..routing.problem import RoutingProblem
from .crew import Crew


@dataclass(frozen=True)
class SortieType(TypeCosts):
    """A type's costs with the crew that flies its sorties (airframes, packs, turnaround)."""

    hover_s: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    crew: Crew = field(kw_only=True)

    @property
    def max_routes(self) -> int | None:
        """The type's count, max_uavs or unrecharged packs."""
        return self.count


@dataclass(frozen=True)
class SortieCosts(FleetCosts):
    xy: np.ndarray = field(kw_only=True)
    types: tuple[SortieType, ...]

    @classmethod
    def of(
        cls, problem: RoutingProblem, layout: Layout, allocs: list[Allocation], nodes: np.ndarray
    ) -> SortieCosts:
        """The routing problem's costs, each type with its crew; node i+1 is hover point
        nodes[i], nodes past the hover points are depots. A type without its stays takes
        them from P1 (allocs)."""
        pad = np.zeros(problem.n_nodes - 1 - nodes.shape[0])
        types = []
        for ut, member, alloc in zip(problem.types, layout.fleet, allocs, strict=True):
            given = _fields_of(ut)
            if ut.hover_s is None:
                given["hover_s"] = np.r_[
                    0.0, alloc.charge_s[nodes] + alloc.max_collect_s[nodes], pad
                ]
            given["speed_mps"] = member.params.uav.speed_mps
            given["flight_j_per_m"] = member.params.uav.flight_j_per_m
            types.append(SortieType(**given, crew=Crew.of(member.params.uav)))
        return cls(problem.dist, problem.demand, tuple(types), xy=problem.xy)

    @property
    def dist(self) -> np.ndarray:
        return self.legs_m

    def length_m(self, route: Sequence[int], t: int) -> float:
        return self.route_length(route, t)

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
            tc.duration_s(length_m, hover_s),
            tc.energy_j(length_m, hover_m),
            tc.fits(length_m, hover_m, data_mb),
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


def _fields_of(ut: TypeCosts) -> dict:
    """A type's cost fields, to extend it."""
    return {f.name: getattr(ut, f.name) for f in dataclasses.fields(TypeCosts)}
