"""The routing problem P2 in the form the route solvers take."""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..reasons import Reason


def metres_of_flight(energy_j, flight_j_per_m: float):  # type: ignore[no-untyped-def]
    """Energy (J, scalar or array) as the metres of flight it would pay for: the unit in
    which routing counts the battery."""
    return energy_j / flight_j_per_m


def energy_of_metres(metres, flight_j_per_m: float):  # type: ignore[no-untyped-def]
    """Back from metres of flight to joules."""
    return metres * flight_j_per_m


@dataclass(frozen=True)
class RoutingProblem:
    """Node 0 is the depot, nodes 1..K the hover points.

    demand: data per node (MB); hover_m: each hover's energy in metres of flight
    (e_k / flight J per m), so a route is feasible when its data <= cap_data and
    its length + sum(hover_m) <= cap_len (the battery in metres of flight).
    """

    xy: np.ndarray
    demand: np.ndarray
    hover_m: np.ndarray
    cap_data: float
    cap_len: float
    max_routes: int | None = None
    dist: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        diff = self.xy[:, None, :] - self.xy[None, :, :]
        object.__setattr__(self, "dist", np.sqrt((diff**2).sum(axis=2)))

    @classmethod
    def from_energy(cls, depot_xy: np.ndarray, hover_xy: np.ndarray, data_mb: np.ndarray,
                    hover_energy_j: np.ndarray, storage_mb: float, battery_j: float,
                    flight_j_per_m: float, max_routes: int | None = None) -> RoutingProblem:
        """P2 from the model's units: hover energy and battery in joules."""
        return cls(np.vstack([np.reshape(depot_xy, (1, 2)), hover_xy]),
                   np.r_[0.0, data_mb],
                   np.r_[0.0, metres_of_flight(np.asarray(hover_energy_j), flight_j_per_m)],
                   float(storage_mb), float(metres_of_flight(battery_j, flight_j_per_m)),
                   max_routes)

    @property
    def n_hovers(self) -> int:
        return self.xy.shape[0] - 1

    def route_length(self, route: list[int]) -> float:
        nodes = [0, *route, 0]
        return float(sum(self.dist[a, b] for a, b in itertools.pairwise(nodes)))

    def route_fits(self, route: list[int]) -> bool:
        idx = np.asarray(route, dtype=np.int64)
        return bool(self.demand[idx].sum() <= self.cap_data
                    and self.route_length(route) + self.hover_m[idx].sum() <= self.cap_len)

    def alone_fits(self) -> np.ndarray:
        """Which hover points one UAV can serve on its own (out and back)."""
        out_back = 2.0 * self.dist[0]
        return (self.demand <= self.cap_data) & (out_back + self.hover_m <= self.cap_len)

    @cached_property
    def _nearest_first(self) -> np.ndarray:
        """Every node's hover points by distance (itself and the depot last); sorted once."""
        d = self.dist.copy()
        np.fill_diagonal(d, np.inf)
        d[:, 0] = np.inf
        return np.argsort(d, axis=1, kind="stable").astype(np.int64)

    def neighbours(self, k: int) -> np.ndarray:
        """(K+1, k) nearest hover points of every node, node 0 row unused."""
        k = max(1, min(k, self.n_hovers - 1)) if self.n_hovers > 1 else 1
        return self._nearest_first[:, :k]


@dataclass
class RoutingResult:
    routes: list[list[int]]  # hover indices 1..K per UAV, visiting order
    unrouted: list[tuple[int, Reason]]  # hover index and why it is in no route
    iterations: int = 0
    history: list[tuple[float, float]] = field(default_factory=list)  # (elapsed s, length)
    stopped_by: str = "converged"  # converged | iterations | time_limit
    start: str = ""  # which start the returned plan grew from: savings, initial, sweep i
