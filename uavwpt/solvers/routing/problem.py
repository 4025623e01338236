"""The routing problem P2 in the form the route solvers take."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from ...schema.reasons import Reason
from ..costs import FleetCosts, TypeCosts, metres_of_flight

UNREACHABLE_M = 1e9  # a leg no path around the no-fly zones gives: longer than any battery

# a UAV type as routing sees it: its figures live in the one cost model
UavType = TypeCosts


@dataclass(frozen=True)
class RoutingProblem:
    """Node 0 is the (first) depot, nodes 1..K the hover points, nodes K+1.. further depots.

    demand: data per node (MB); hover_m: each hover's energy in metres of flight
    (e_k / flight J per m), so a route is feasible when its data <= cap_data and
    its length + sum(hover_m) <= cap_len (the battery in metres of flight). Those are
    the first UAV type's; `types` lists every type (one, from these, when not given).
    """

    xy: np.ndarray
    demand: np.ndarray
    hover_m: np.ndarray
    cap_data: float
    cap_len: float
    max_routes: int | None = None
    types: tuple[UavType, ...] = ()
    n_depots: int = 1
    # the legs' lengths; None: straight legs (__post_init__ sets the matrix either way)
    dist: np.ndarray = field(default=None, repr=False)  # type: ignore[arg-type]
    route_m: float = 0.0  # the metres every route's legs carry as its price (`priced`)
    # per type: the metres of its flight its routes' legs carry besides route_m (`priced`)
    type_route_m: tuple[float, ...] = ()
    bent: bool = field(default=False, init=False)  # dist was given (legs around zones)

    if TYPE_CHECKING:  # the generated __init__ as it is called: dist may be None

        def __init__(
            self,
            xy: np.ndarray,
            demand: np.ndarray,
            hover_m: np.ndarray,
            cap_data: float,
            cap_len: float,
            max_routes: int | None = None,
            types: tuple[UavType, ...] = (),
            n_depots: int = 1,
            dist: np.ndarray | None = None,
            route_m: float = 0.0,
            type_route_m: tuple[float, ...] = (),
        ) -> None: ...

    def __post_init__(self) -> None:
        if self.dist is None:
            diff = self.xy[:, None, :] - self.xy[None, :, :]
            object.__setattr__(self, "dist", np.sqrt((diff**2).sum(axis=2)))
        else:
            object.__setattr__(self, "dist", np.ascontiguousarray(self.dist, dtype=float))
            object.__setattr__(self, "bent", True)
        if not self.types:
            object.__setattr__(
                self,
                "types",
                (
                    UavType(
                        "default",
                        self.cap_data,
                        self.cap_len,
                        self.hover_m,
                        1.0,
                        0,
                        self.max_routes,
                    ),
                ),
            )

    @classmethod
    def from_energy(
        cls,
        depot_xy: np.ndarray,
        hover_xy: np.ndarray,
        data_mb: np.ndarray,
        hover_energy_j: np.ndarray,
        storage_mb: float,
        battery_j: float,
        flight_j_per_m: float,
        max_routes: int | None = None,
        dist: np.ndarray | None = None,
        speed_mps: float = 1.0,
        hover_s: np.ndarray | None = None,
        route_cost_j: float = 0.0,
    ) -> RoutingProblem:
        """P2 from the model's units: hover energy and battery in joules; speed_mps and
        hover_s (each hover point's stay) for the routes' durations; route_cost_j the
        fixed cost per route the search adds."""
        hover_m = np.r_[0.0, metres_of_flight(np.asarray(hover_energy_j), flight_j_per_m)]
        cap_len = float(metres_of_flight(battery_j, flight_j_per_m))
        only = UavType(
            "default",
            float(storage_mb),
            cap_len,
            hover_m,
            float(flight_j_per_m),
            0,
            max_routes,
            float(speed_mps),
            None if hover_s is None else np.r_[0.0, hover_s],
            float(route_cost_j),
        )
        return cls(
            np.vstack([np.reshape(depot_xy, (1, 2)), hover_xy]),
            np.r_[0.0, data_mb],
            hover_m,
            float(storage_mb),
            cap_len,
            max_routes,
            (only,),
            dist=dist,
        )

    @classmethod
    def for_fleet(
        cls,
        depots_xy: np.ndarray,
        hover_xy: np.ndarray,
        data_mb: np.ndarray,
        types: list[FleetType],
        dist: np.ndarray | None = None,
    ) -> RoutingProblem:
        """P2 of a fleet: several depots (node 0 and K+1..), several UAV types each with
        its own hover energies (J, per hover point), battery, storage and J per metre."""
        k = hover_xy.shape[0]
        n_extra = depots_xy.shape[0] - 1
        pad = np.zeros(n_extra)
        made = tuple(
            UavType(
                t.name,
                float(t.storage_mb),
                float(metres_of_flight(t.battery_j, t.flight_j_per_m)),
                np.r_[0.0, metres_of_flight(np.asarray(t.hover_energy_j), t.flight_j_per_m), pad],
                float(t.flight_j_per_m),
                0 if t.depot == 0 else k + t.depot,
                t.count,
                float(t.speed_mps),
                None if t.hover_s is None else np.r_[0.0, t.hover_s, pad],
                float(t.route_cost_j),
            )
            for t in types
        )
        first = made[0]
        return cls(
            np.vstack([depots_xy[:1], hover_xy, depots_xy[1:]]),
            np.r_[0.0, data_mb, pad],
            first.hover_m,
            first.cap_data,
            first.cap_len,
            first.count if len(made) == 1 else None,
            made,
            depots_xy.shape[0],
            dist,
        )

    @cached_property
    def longest_leg(self) -> float:
        """The longest leg a route can fly (legs no path gives, UNREACHABLE_M, left out)."""
        if not self.bent:
            return float(self.dist.max())
        flown = self.dist[self.dist < UNREACHABLE_M]
        return float(flown.max()) if flown.size else 0.0

    @property
    def directed(self) -> bool:
        """Whether a leg's length depends on its direction (the cost model's)."""
        return self.costs.directed

    def sub(self, idx: np.ndarray, max_routes: int | None) -> RoutingProblem:
        """The single-type problem over nodes idx (idx[0] its depot), with these legs."""
        idx = np.asarray(idx, dtype=np.int64)
        return RoutingProblem(
            self.xy[idx],
            self.demand[idx],
            self.hover_m[idx],
            self.cap_data,
            self.cap_len,
            max_routes,
            dist=self.dist[np.ix_(idx, idx)] if self.bent else None,
        )

    def priced(self, route_m: float, by_type: Sequence[float] | None = None) -> RoutingProblem:
        """The same problem with every route of type t route_m + by_type[t] metres longer
        (half on the leg out of its depot, half on the leg back) and its battery as much
        larger (less 1e-12 of it, against rounding): the same routes fit, and each costs
        those metres of its type's flight more. route_m: the fleet search's price of a
        route; by_type: each type's fixed cost per route (`route_costs_m`), which then
        lives in the legs (route_cost_j 0). Types at one depot whose by_type differ get
        their own copy of it (a node at the same place, after the depots), so that each
        depot's legs carry one price. A type's own legs (legs_m, in wind) carry its
        price too."""
        extra = [0.0] * len(self.types) if by_type is None else [float(m) for m in by_type]
        problem = self._depot_per_price(extra)
        dist = problem.dist
        hovers = np.arange(1, problem.n_hovers + 1)
        for t, ut in enumerate(problem.types):
            at = next(s for s, u in enumerate(problem.types) if u.depot == ut.depot)
            if at == t:  # each depot's legs priced once (its types' prices agree)
                dist = _depot_legs_longer(dist, ut.depot, hovers, route_m + extra[t])
        types = tuple(
            dataclasses.replace(
                ut,
                cap_len=(ut.cap_len + route_m + extra[t]) * (1 - 1e-12),
                route_cost_j=ut.route_cost_j if by_type is None else 0.0,
                legs_m=None
                if ut.legs_m is None
                else _depot_legs_longer(ut.legs_m, ut.depot, hovers, route_m + extra[t]),
            )
            for t, ut in enumerate(problem.types)
        )
        before = problem.type_route_m or (0.0,) * len(types)
        return problem._with(
            types=types,
            dist=dist,
            route_m=problem.route_m + route_m,
            type_route_m=tuple(b + e for b, e in zip(before, extra, strict=True)),
        )

    def route_costs_m(self) -> list[float]:
        """Each type's fixed cost per route (route_cost_j) in metres of its own flight."""
        return [float(metres_of_flight(t.route_cost_j, t.flight_j_per_m)) for t in self.types]

    def with_route_costs(self) -> RoutingProblem:
        """The problem the searches plan: each type's fixed cost per route in its legs
        (`priced`); this one when no type has one."""
        costs = self.route_costs_m()
        return self.priced(0.0, costs) if any(m > 0.0 for m in costs) else self

    def _depot_per_price(self, by_type: list[float]) -> RoutingProblem:
        """This problem, with a copy of a depot (its place and legs, after the depots) for
        each further price its types carry; those types start and end there."""
        first: dict[tuple[int, float], int] = {}
        copies: list[int] = []  # the depot each new node copies
        moved: dict[int, int] = {}  # type -> its new depot node
        for t, ut in enumerate(self.types):
            if (ut.depot, by_type[t]) in first:
                moved[t] = first[ut.depot, by_type[t]]
            elif any(d == ut.depot for d, _ in first):
                moved[t] = first[ut.depot, by_type[t]] = self.n_nodes + len(copies)
                copies.append(ut.depot)
            else:
                first[ut.depot, by_type[t]] = ut.depot
        if not copies:
            return self
        idx = np.r_[np.arange(self.n_nodes), copies].astype(np.int64)
        pad = np.zeros(len(copies))
        types = tuple(
            dataclasses.replace(
                ut,
                depot=moved.get(t, ut.depot),
                hover_m=np.r_[ut.hover_m, pad],
                hover_s=None if ut.hover_s is None else np.r_[ut.hover_s, pad],
                legs_m=None if ut.legs_m is None else ut.legs_m[np.ix_(idx, idx)],
            )
            for t, ut in enumerate(self.types)
        )
        return self._with(
            xy=self.xy[idx],
            demand=np.r_[self.demand, pad],
            types=types,
            n_depots=self.n_depots + len(copies),
            dist=self.dist[np.ix_(idx, idx)],
        )

    def _with(self, **changed: Any) -> RoutingProblem:
        """This problem with some fields changed (its legs given: bent), the first
        type's figures as its own."""
        fields = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.init}
        fields.update(changed)
        first = fields["types"][0]
        fields.update(hover_m=first.hover_m, cap_data=first.cap_data, cap_len=first.cap_len)
        return RoutingProblem(**fields)

    def price_of(self, size: np.ndarray, rtype: np.ndarray | None, scale: np.ndarray) -> float:
        """What the rows' routes carry as their price, in the kernels' cost (metres of
        the first type's flight): route_m plus the type's type_route_m, times each flown
        row's type scale."""
        if self.route_m == 0.0 and not any(self.type_route_m):
            return 0.0
        flown = size > 0
        types = rtype[flown] if rtype is not None else np.zeros(int(flown.sum()), dtype=np.int64)
        per_type = self.route_m + np.asarray(self.type_route_m or (0.0,) * len(self.types))
        return float((per_type[types] * scale[types]).sum())

    @property
    def n_hovers(self) -> int:
        return self.xy.shape[0] - self.n_depots

    @property
    def n_nodes(self) -> int:
        return self.xy.shape[0]

    @property
    def is_fleet(self) -> bool:
        """More than one type or depot: the fleet search (routing/fleet.py) plans it."""
        return len(self.types) > 1 or self.n_depots > 1 or self.types[0].depot != 0

    @cached_property
    def costs(self) -> FleetCosts:
        """The cost model over these nodes: every rule of a leg's, a route's and a hover
        point's cost and fit."""
        return FleetCosts(self.dist, self.demand, self.types)

    def route_length(self, route: list[int] | np.ndarray, t: int = 0) -> float:
        return self.costs.route_length(route, t)

    def route_metres(self, route: list[int] | np.ndarray, t: int = 0) -> float:
        return self.costs.route_metres(route, t)

    def route_fits(self, route: list[int] | np.ndarray, t: int = 0) -> bool:
        return self.costs.route_fits(route, t)

    def alone_fits(self, t: int = 0) -> np.ndarray:
        """Which nodes one UAV of type t can serve on its own (out and back)."""
        return self.costs.alone_fits(t)

    def depot_offset(self, nodes: list[int]) -> float:
        """How far the depot (node 0) lies from the centroid of the hover points `nodes`,
        over their mean distance from it (0 at the centre; about 1.3 at the middle of an
        edge of a square of uniform points, 1.9 at its corner)."""
        pts = self.xy[np.asarray(nodes, dtype=np.int64)]
        centre = pts.mean(axis=0)
        spread = float(np.sqrt(((pts - centre) ** 2).sum(axis=1)).mean())
        return float(np.hypot(*(self.xy[0] - centre))) / max(spread, 1e-9)

    @cached_property
    def _nearest_first(self) -> np.ndarray:
        """Every node's hover points by distance (itself and the depots last); sorted once.
        Directed legs are sorted by their mean both ways: the legs out of a node alone would
        list only the hover points downwind of it."""
        d = (self.dist + self.dist.T) / 2 if self.directed else self.dist.copy()
        np.fill_diagonal(d, np.inf)
        d[:, 0] = np.inf
        d[:, self.n_hovers + 1 :] = np.inf
        return np.argsort(d, axis=1, kind="stable").astype(np.int64)

    @cached_property
    def neighbour_cache(self) -> dict:
        """`encoding.neighbour_lists` by (k, routed), and their reverse lists by ("reverse",
        k, routed): the runs of a search share them."""
        return {}

    def neighbours(self, k: int) -> np.ndarray:
        """(n_nodes, k) nearest hover points of every node, depot rows unused."""
        k = max(1, min(k, self.n_hovers - 1)) if self.n_hovers > 1 else 1
        return self._nearest_first[:, :k]


def _depot_legs_longer(
    legs: np.ndarray, depot: int, hovers: np.ndarray, metres: float
) -> np.ndarray:
    """A copy of the legs with those out of the depot to the hover points and back each
    metres / 2 longer."""
    out = legs.copy()
    out[depot, hovers] += metres / 2
    out[hovers, depot] += metres / 2
    return out


@dataclass(frozen=True)
class FleetType:
    """A UAV type in the model's units, for RoutingProblem.for_fleet."""

    name: str
    storage_mb: float
    battery_j: float
    flight_j_per_m: float
    hover_energy_j: np.ndarray  # per hover point, as this type spends it
    depot: int  # index into the depots
    count: int | None
    speed_mps: float = 1.0
    hover_s: np.ndarray | None = None  # per hover point: charge plus collect time
    route_cost_j: float = 0.0  # the fixed cost per route the search adds


@dataclass
class RoutingResult:
    routes: list[list[int]]  # hover indices 1..K per UAV, visiting order
    unrouted: list[tuple[int, Reason]]  # hover index and why it is in no route
    iterations: int = 0
    history: list[tuple[float, float]] = field(default_factory=list)  # (elapsed s, length)
    stopped_by: str = "converged"  # converged | iterations | time_limit
    start: str = ""  # which start the returned plan grew from: savings, initial, sweep i
    route_types: list[int] = field(default_factory=list)  # each route's UAV type (fleets)
