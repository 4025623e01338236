"""The one cost model: what a leg, a hover point and a route cost each UAV type, and whether
they fit its battery and storage.

Routing counts energy in metres of a type's still-air flight (joules over the type's J per
metre): a route of type t fits when its data is at most the type's storage and its legs plus
its hover points' energy, in those metres, are at most its usable battery (after the
reserve). The leg matrix is directed (`legs_m[i, j]` is the leg i -> j); in still air it is
the legs' lengths and symmetric. Before the hover points are routed (choosing them, clearing
them of zones, the request's checks) the same rules are asked in joules of a round trip.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from ..schema.params import Params, UavParams
from .channel import flight_energy_j


def metres_of_flight(energy_j: Any, flight_j_per_m: float) -> Any:
    """Energy (J, scalar or array) as the metres of flight it would pay for: the unit in
    which routing counts the battery."""
    return energy_j / flight_j_per_m


def energy_of_metres(metres: Any, flight_j_per_m: float) -> Any:
    """Back from metres of flight to joules."""
    return metres * flight_j_per_m


def round_trip_j(out_m: Any, back_m: Any, params: Params) -> Any:
    """The flight energy of a leg out from the depot and the leg back (metres each)."""
    return flight_energy_j(out_m + back_m, params)


def straight_trip_j(depot_xy: np.ndarray, xy: np.ndarray, params: Params) -> Any:
    """The round trip from the depot straight to each point (rows of xy, or one point)
    and back."""
    out_m = np.hypot(*(xy - depot_xy).T)
    return round_trip_j(out_m, out_m, params)


def over_alone(
    trip_j: Any, hover_j: Any, data_mb: Any, uav: UavParams
) -> tuple[np.ndarray, np.ndarray]:
    """Whether one UAV of this type alone cannot serve a hover point: (over the storage,
    over the usable battery with the round trip to it)."""
    return (
        np.asarray(data_mb) > uav.storage_mb,
        np.asarray(trip_j + hover_j) > uav.usable_j,
    )


@dataclass(frozen=True)
class TypeCosts:
    """One UAV type: a route of this type fits when its data <= cap_data and its legs +
    the sum of hover_m over its hover points <= cap_len (the usable battery in metres of
    this type's flight)."""

    name: str
    cap_data: float
    cap_len: float
    hover_m: np.ndarray  # per node: hover energy in metres of this type's flight
    flight_j_per_m: float = 1.0
    depot: int = 0  # the node its routes start and end at
    count: int | None = None  # airframes; None: as many as needed (up to max_routes)
    speed_mps: float = 1.0  # on every leg
    hover_s: np.ndarray | None = field(default=None, repr=False)  # per node: charge + collect
    route_cost_j: float = 0.0  # the fixed cost per route of this type the search adds
    # this type's own directed legs in its metres of flight (a fleet in wind); None: the
    # problem's shared matrix
    legs_m: np.ndarray | None = field(default=None, repr=False)

    def fits(self, length_m: float, hover_m: float, data_mb: float) -> bool:
        """A route of these sums within this type's storage and battery."""
        return bool(data_mb <= self.cap_data and length_m + hover_m <= self.cap_len)

    def energy_j(self, length_m: float, hover_m: float) -> float:
        """A route's energy from its legs and its hover points' energy (metres of flight)."""
        return float((length_m + hover_m) * self.flight_j_per_m)

    def duration_s(self, length_m: float, hover_s: float) -> float:
        """A route's time from its legs and its hover points' stays."""
        return float(length_m / self.speed_mps + hover_s)

    @property
    def battery_j(self) -> float:
        """The usable battery in joules."""
        return float(energy_of_metres(self.cap_len, self.flight_j_per_m))


@dataclass(frozen=True)
class FleetCosts:
    """Every type's costs over the nodes (depots and hover points) of one problem:
    `legs_m` the directed leg matrix, `demand` each node's data (MB)."""

    legs_m: np.ndarray
    demand: np.ndarray
    types: tuple[TypeCosts, ...]

    @cached_property
    def directed(self) -> bool:
        """Whether a leg's cost depends on its direction (the shared matrix is not
        symmetric): the searches then price a reversed stretch of a route as flown
        backwards."""
        return not np.array_equal(self.legs_m, self.legs_m.T)

    def legs_of(self, t: int = 0) -> np.ndarray:
        """Type t's directed legs in metres of its flight: its own where it has them."""
        own = self.types[t].legs_m
        return self.legs_m if own is None else own

    def leg_j(self, t: int = 0) -> np.ndarray:
        """The directed leg energies of type t (J)."""
        return np.asarray(energy_of_metres(self.legs_of(t), self.types[t].flight_j_per_m))

    def leg_s(self, t: int = 0) -> np.ndarray:
        """The directed leg times of type t (s): its legs' energy over its flight power
        (exact for the constant power model, in wind or not)."""
        return self.legs_of(t) / self.types[t].speed_mps

    def route_length(self, route: Sequence[int] | np.ndarray, t: int = 0) -> float:
        """Depot, the route, depot, summed leg by leg in order (cumsum, not numpy's
        pairwise sum), so that the same route always gives the same float."""
        idx = np.asarray(route, dtype=np.int64)
        if idx.shape[0] == 0:
            return 0.0
        nodes = np.empty(idx.shape[0] + 2, dtype=np.int64)
        nodes[0] = nodes[-1] = self.types[t].depot
        nodes[1:-1] = idx
        return float(np.cumsum(self.legs_of(t)[nodes[:-1], nodes[1:]])[-1])

    def route_metres(self, route: Sequence[int] | np.ndarray, t: int = 0) -> float:
        """The route's legs and hovers in metres of type t's flight (its battery's unit)."""
        idx = np.asarray(route, dtype=np.int64)
        return self.route_length(idx, t) + float(self.types[t].hover_m[idx].sum())

    def route_fits(self, route: Sequence[int] | np.ndarray, t: int = 0) -> bool:
        idx = np.asarray(route, dtype=np.int64)
        ut = self.types[t]
        data_mb = float(self.demand[idx].sum())
        if not data_mb <= ut.cap_data:
            return False
        return ut.fits(self.route_length(idx, t), float(ut.hover_m[idx].sum()), data_mb)

    def route_energy_j(self, route: Sequence[int] | np.ndarray, t: int = 0) -> float:
        idx = np.asarray(route, dtype=np.int64)
        return self.types[t].energy_j(
            self.route_length(idx, t), float(self.types[t].hover_m[idx].sum())
        )

    def route_duration_s(self, route: Sequence[int] | np.ndarray, t: int = 0) -> float:
        idx = np.asarray(route, dtype=np.int64)
        ut = self.types[t]
        stays = 0.0 if ut.hover_s is None else float(ut.hover_s[idx].sum())
        return ut.duration_s(self.route_length(idx, t), stays)

    def alone_fits(self, t: int = 0) -> np.ndarray:
        """Which nodes one UAV of type t can serve on its own (out and back)."""
        ut = self.types[t]
        legs = self.legs_of(t)
        out_back = legs[ut.depot] + legs[:, ut.depot]
        return (self.demand <= ut.cap_data) & (out_back + ut.hover_m <= ut.cap_len)
