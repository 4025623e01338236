"""The re-plan's routes: the previous routes with what is left (`remaining`), repaired
(routes over their battery or storage left give up their cheapest-to-lose hover points,
then everything not on a route goes in by cheapest insertion, a new route only where
nothing fits), then improved by relocate, swap and 2-opt, each change made only when it
saves more than `disruption_j` (`edits`), then by ruin and recreate over every route
(`ruin`)."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ...schema.reasons import Reason
from ..airspace.legs import UNREACHABLE_M, Legs
from ..allocation import Allocation
from ..costs import round_trip_j
from ..layout import Layout
from ..threads import run_all
from ..wind.layout_air import shared_metres
from . import edits, ruin
from .previous import PreviousPlan
from .remaining import Remaining, Vehicle

MAX_PASSES = 50


@dataclass(frozen=True)
class Annealing:
    """A ruin and recreate search (`ruin.anneal`): its rounds, its seeds (one run each,
    the best kept), the temperature as a share of the best objective at the first and the
    last round, the fewest and most hover points a round takes off, the most a route taken
    off whole may have; with full_up_to, over more hover points than that the rounds
    shrink in proportion (a round costs about as many)."""

    rounds: int
    seeds: int
    t_start: float
    t_end: float
    min_ruin: int
    max_ruin: int
    max_route: int
    full_up_to: int | None = None

    def rounds_for(self, points: int) -> int:
        if self.full_up_to is None or points <= self.full_up_to:
            return self.rounds
        return max(1, self.rounds * self.full_up_to // points)

    def knobs(self) -> np.ndarray:
        k = np.zeros(5)
        k[[ruin.T_START, ruin.T_END, ruin.MIN_RUIN, ruin.MAX_RUIN, ruin.MAX_ROUTE]] = (
            self.t_start,
            self.t_end,
            self.min_ruin,
            self.max_ruin,
            self.max_route,
        )
        return k


# the re-plan's, after its descent: a cold search and a hot one with larger ruins, the
# better kept (docs/measured.md: their rounds and what they cost)
REPLAN_ANNEALING = (
    Annealing(200, 1, 3e-3, 1e-4, 3, 15, 20, full_up_to=100),
    Annealing(200, 1, 5e-2, 3e-4, 3, 20, 30, full_up_to=100),
)
# a plan from scratch of the remaining work (the bench's and the tests' reference): hotter
# and longer, from no routes
SCRATCH_ANNEALING = Annealing(3000, 3, 5e-2, 3e-4, 5, 40, 60)


@dataclass
class RouteSearch:
    """The kernels' arrays (see `edits`) over the remaining work: rows 0..V-1 the routes
    going on, then spare rows for new routes."""

    R: np.ndarray
    size: np.ndarray
    D: np.ndarray
    fj: np.ndarray
    E: np.ndarray
    rtype: np.ndarray
    dmb: np.ndarray
    bat: np.ndarray
    sto: np.ndarray
    active: np.ndarray
    prev: np.ndarray
    rank: np.ndarray
    first: np.ndarray
    started: np.ndarray
    dj: float
    vehicles: list[Vehicle]
    legs: Legs | None

    def copy(self) -> RouteSearch:
        """A copy to repair another way (the arrays the search changes, and the routes)."""
        return dataclasses.replace(
            self,
            R=self.R.copy(),
            size=self.size.copy(),
            fj=self.fj.copy(),
            rtype=self.rtype.copy(),
            bat=self.bat.copy(),
            sto=self.sto.copy(),
            active=self.active.copy(),
            first=self.first.copy(),
            started=self.started.copy(),
            vehicles=list(self.vehicles),
        )

    def objective(self) -> float:
        """Energy plus disruption_j per change: what the search lowers."""
        return self.energy_j() + self.dj * self.change_count()

    def args(self) -> tuple:
        return (
            self.R,
            self.size,
            self.D,
            self.fj,
            self.E,
            self.rtype,
            self.dmb,
            self.bat,
            self.sto,
            self.active,
            self.prev,
            self.rank,
            self.first,
            self.started,
        )

    def routes(self) -> list[list[int]]:
        return [self.R[r, 1 : self.size[r] + 1].tolist() for r in range(len(self.vehicles))]

    def energy_j(self) -> float:
        return float(
            sum(
                edits.route_energy(self.R, self.size, r, self.D, self.fj, self.E, self.rtype)
                for r in range(len(self.vehicles))
            )
        )

    def change_count(self) -> int:
        """Hover points off their previous route plus started routes reordered."""
        on = np.full(self.prev.shape[0], -1, dtype=np.int64)
        for r in range(len(self.vehicles)):
            on[self.R[r, 1 : self.size[r] + 1]] = r
        moves = int(np.sum((self.prev >= 0) & (on != self.prev)))
        return moves + sum(self.reordered(r) for r in range(len(self.vehicles)))

    def reordered(self, r: int, started_only: bool = True) -> bool:
        started = self.started if started_only else np.ones_like(self.started)
        first = self.first if started_only else np.full_like(self.first, -1)
        return bool(edits.reordered(self.R, self.size, r, self.prev, self.rank, first, started))


def route_search(
    layout: Layout, rem: Remaining, allocs: list[Allocation], dj: float
) -> RouteSearch:
    """The arrays of the search: nodes are the pending hover points, the depots, then the
    flying UAVs' positions (their legs around the zones when there are zones)."""
    P, n_dep = rem.hp.xy.shape[0], layout.depots_xy.shape[0]
    flying = [v for v in rem.vehicles if v.start is not None]
    points = np.vstack(
        [
            rem.hp.xy,
            layout.depots_xy,
            np.array([v.start.xy for v in flying if v.start is not None]).reshape(-1, 2),
        ]
    )
    legs = Legs(points, layout.obstacles) if layout.obstacles is not None else None
    D = legs.dist if legs is not None else np.hypot(*(points[:, None] - points[None]).T)
    if layout.air is not None:  # the legs in wind, directed
        uavs = [m.params.uav for m in layout.fleet]
        D = shared_metres(layout.air, uavs, legs if legs is not None else Legs(points, None))
    rows = len(rem.vehicles) + P
    R = np.zeros((rows, P + 2), dtype=np.int64)
    s = RouteSearch(
        R,
        np.zeros(rows, np.int64),
        np.ascontiguousarray(D),
        np.zeros(rows),
        np.array([a.hover_energy_j for a in allocs]).reshape(len(allocs), P),
        np.zeros(rows, np.int64),
        np.bincount(
            rem.hp.labels[rem.hp.labels >= 0],
            minlength=P,  # float64
            weights=rem.layout.data_mb[rem.hp.labels >= 0],
        ).astype(float),
        np.zeros(rows),
        np.zeros(rows),
        np.zeros(rows, np.bool_),
        np.full(P, -1, np.int64),
        np.zeros(P, np.int64),
        np.full(rows, -1, np.int64),
        np.zeros(rows, np.bool_),
        dj,
        list(rem.vehicles),
        legs,
    )
    f = 0
    for r, v in enumerate(rem.vehicles):
        start = None
        if v.start is not None:
            start = P + n_dep + f
            v.start = type(v.start)(
                v.start.xy, v.start.battery_j, v.start.data_mb, start if legs is not None else None
            )
            f += 1
        _set_row(s, layout, r, v, start)
    return s


def _set_row(s: RouteSearch, layout: Layout, r: int, v: Vehicle, start: int | None) -> None:
    """Row r: vehicle v's start, hover points, depot, type, battery and storage left."""
    P = s.prev.shape[0]
    u = layout.fleet[v.type].params.uav
    depot = P + layout.fleet[v.type].depot
    s.R[r, 0] = depot if start is None else start
    s.R[r, 1 : len(v.seq) + 1] = v.seq
    s.R[r, len(v.seq) + 1] = depot
    s.size[r] = len(v.seq)
    s.fj[r], s.rtype[r], s.active[r] = u.flight_j_per_m, v.type, True
    s.bat[r], s.sto[r] = u.usable_j, u.storage_mb
    if v.start is not None:
        s.bat[r] = v.start.battery_j - (u.battery_j - u.usable_j)
        s.sto[r] = u.storage_mb - v.start.data_mb
        s.started[r] = True
        s.first[r] = v.seq[0] if v.seq else -1
    for i, p in enumerate(v.seq):
        s.prev[p], s.rank[p] = r, i


def shed_overload(s: RouteSearch) -> list[int]:
    """Hover points taken off the routes over their battery or storage left, the one whose
    leaving saves the most energy (or data) first; returns them."""
    out = []
    for r in range(len(s.vehicles)):
        while s.size[r] > 0:
            e = edits.route_energy(s.R, s.size, r, s.D, s.fj, s.E, s.rtype)
            d = edits.route_data(s.R, s.size, r, s.dmb)
            if e <= s.bat[r] * (1 + edits.EPS) and d <= s.sto[r] * (1 + edits.EPS):
                break
            seq = s.R[r, : s.size[r] + 2]
            hov = seq[1:-1]
            if d > s.sto[r] * (1 + edits.EPS):
                i = int(np.argmax(s.dmb[hov])) + 1
            else:
                save = (s.D[seq[:-2], hov] + s.D[hov, seq[2:]] - s.D[seq[:-2], seq[2:]]) * s.fj[
                    r
                ] + s.E[s.rtype[r], hov]
                i = int(np.argmax(save)) + 1
            out.append(int(seq[i]))
            s.R[r, i : s.size[r] + 1] = s.R[r, i + 1 : s.size[r] + 2].copy()
            s.size[r] -= 1
    return out


def off_routes(s: RouteSearch) -> list[int]:
    """What the repair must place: the hover points the overloaded routes shed, then those
    on no route (released, new)."""
    shed = shed_overload(s)
    on = {int(p) for r in range(len(s.vehicles)) for p in s.R[r, 1 : s.size[r] + 1]}
    return shed + [p for p in range(s.prev.shape[0]) if p not in on and p not in shed]


def insert_pool(
    s: RouteSearch, layout: Layout, rem: Remaining, prev: PreviousPlan, pool: list[int]
) -> dict[int, Reason]:
    """The pool's hover points by cheapest insertion; where none fits, a new route of the
    type whose round trip costs least (within its count). Returns those left out, with why."""
    left_out: dict[int, Reason] = {}
    todo = np.array(sorted(pool), dtype=np.int64)
    while todo.size:
        left = edits.insert_all(todo, *s.args(), s.dj)
        todo = todo[left]
        if not todo.size:
            break
        p = int(todo[0])
        row = _open_route(s, layout, rem, prev, p)
        if row is None:
            left_out[p] = _why_alone(s, layout, rem, prev, p)
            todo = todo[1:]
    return left_out


def fill_new_routes(
    s: RouteSearch, layout: Layout, rem: Remaining, prev: PreviousPlan, pool: list[int]
) -> dict[int, Reason]:
    """The pool in new routes of its own first: each opened for the pool's hover point
    farthest from its depot and filled by cheapest insertion; what no new route takes (no
    airframe left) then goes in anywhere (`insert_pool`). A lost UAV's work is often
    best flown by a fresh UAV with a full pack."""
    P = s.prev.shape[0]
    home = P + layout.fleet[layout.design].depot
    todo = sorted(pool, key=lambda p: (-float(s.D[home, p]), p))
    while todo:
        row = _open_route(s, layout, rem, prev, todo[0])
        if row is None:
            break
        only = np.zeros_like(s.active)
        only[row] = True
        args = list(s.args())
        args[9] = only
        left = edits.insert_all(np.array(todo, dtype=np.int64), *args, s.dj)
        todo = [p for p, out in zip(todo, left.tolist(), strict=True) if out]
    return insert_pool(s, layout, rem, prev, todo)


def _available(layout: Layout, prev: PreviousPlan, s: RouteSearch, t: int) -> bool:
    """Whether type t has an airframe for one more route (the landed and lost ones are
    spent)."""
    count = layout.fleet[t].count
    return count is None or _used(layout, prev, s, t) < count


def _used(layout: Layout, prev: PreviousPlan, s: RouteSearch, t: int) -> int:
    """Type t's airframes on a route of s, landed or lost."""
    used = sum(1 for r in range(len(s.vehicles)) if s.rtype[r] == t and s.active[r])
    return used + sum(
        1
        for uav, tt in prev.route_type.items()
        if tt == t and uav in prev.state and prev.state[uav].status != "flying"
    )


def _round_trip(s: RouteSearch, layout: Layout, t: int, p: int) -> float:
    P = s.prev.shape[0]
    d = P + layout.fleet[t].depot
    return float(round_trip_j(s.D[d, p], s.D[p, d], layout.fleet[t].params) + s.E[t, p])


def _open_route(
    s: RouteSearch, layout: Layout, rem: Remaining, prev: PreviousPlan, p: int
) -> int | None:
    """A new route for p: the feasible type with the cheapest round trip; None if none."""
    best: tuple[float, int] | None = None
    for t, member in enumerate(layout.fleet):
        u = member.params.uav
        cost = _round_trip(s, layout, t, p)
        if (
            cost <= u.usable_j
            and s.dmb[p] <= u.storage_mb
            and _available(layout, prev, s, t)
            and (best is None or cost < best[0])
        ):
            best = (cost, t)
    if best is None:
        return None
    r = len(s.vehicles)
    taken = {v.uav for v in s.vehicles} | set(prev.routes)
    v = Vehicle(max(taken, default=-1) + 1, best[1], "new", [])
    s.vehicles.append(v)
    _set_row(s, layout, r, v, None)
    return r


def _why_alone(
    s: RouteSearch, layout: Layout, rem: Remaining, prev: PreviousPlan, p: int
) -> Reason:
    """Why hover point p found no route."""
    pend = rem.pending[p]
    if pend.data_lost:
        return Reason(
            "data_lost",
            f"hover point {pend.id}: the lost UAV had collected its "
            "data, and no UAV left can serve it again",
        )
    fits = [
        t
        for t, m in enumerate(layout.fleet)
        if _round_trip(s, layout, t, p) <= m.params.uav.usable_j
        and s.dmb[p] <= m.params.uav.storage_mb
    ]
    if fits:
        return Reason(
            "uav_limit",
            f"hover point {pend.id}: no UAV left to fly it (every "
            "airframe of the types that could is on a route, landed or lost)",
        )
    P = s.prev.shape[0]
    if all(s.D[P + m.depot, p] >= UNREACHABLE_M for m in layout.fleet):
        return Reason(
            "unreachable", f"hover point {pend.id}: no path around the no-fly zones reaches it"
        )
    if all(s.dmb[p] > m.params.uav.storage_mb for m in layout.fleet):
        return Reason(
            "storage_exceeded_alone",
            f"hover point {pend.id}: its data alone is more than one UAV's storage",
        )
    return Reason(
        "battery_exceeded_alone",
        f"hover point {pend.id}: flying out and back "
        "and hovering there alone needs more than one battery",
    )


def improve(s: RouteSearch) -> int:
    """The descent; returns its passes."""
    return int(edits.descend(*s.args(), s.dj, MAX_PASSES))


def anneal(
    s: RouteSearch, layout: Layout, prev: PreviousPlan, hows: Sequence[Annealing]
) -> RouteSearch:
    """Ruin and recreate over every route from s (`ruin.anneal`), a run for each seed of
    each of hows, side by side on the solver's threads (the kernels release the GIL), new
    routes within each type's airframes: the lowest objective found (s itself when none is
    lower; the first on a tie), its vehicles naming the new routes."""
    runs = [(how, seed) for how in hows for seed in range(how.seeds)]
    found = run_all(lambda run: _anneal_once(s, layout, prev, *run), runs)
    return min([s, *found], key=RouteSearch.objective)


def _anneal_once(
    s: RouteSearch, layout: Layout, prev: PreviousPlan, how: Annealing, seed: int
) -> RouteSearch:
    """One run of `anneal` on a copy of s."""
    fixed = sum(1 for v in s.vehicles if v.status != "new")
    spare = [
        s.R.shape[0] if m.count is None else m.count - _used(layout, prev, s, t)
        for t, m in enumerate(layout.fleet)
    ]
    P = s.prev.shape[0]
    types = (
        np.array([P + m.depot for m in layout.fleet], dtype=np.int64),
        np.array([m.params.uav.flight_j_per_m for m in layout.fleet]),
        np.array([m.params.uav.usable_j for m in layout.fleet]),
        np.array([m.params.uav.storage_mb for m in layout.fleet]),
        np.array(spare, dtype=np.int64),
    )
    c = s.copy()
    args = (c.dj, fixed, types, how.rounds_for(P), seed, MAX_PASSES, how.knobs())
    ruin.anneal(*c.args(), *args)
    _new_rows(c, prev, fixed)
    return c


def _new_rows(s: RouteSearch, prev: PreviousPlan, fixed: int) -> None:
    """The new routes the search left open moved to the rows after those going on, each
    a new vehicle (ids after every previous route's), the other rows closed."""
    opened = [r for r in range(fixed, s.R.shape[0]) if s.active[r] and s.size[r] > 0]
    rest = [r for r in range(fixed, s.R.shape[0]) if r not in set(opened)]
    order = np.array([*range(fixed), *opened, *rest], dtype=np.int64)
    for a in (s.R, s.size, s.fj, s.rtype, s.bat, s.sto, s.active, s.first, s.started):
        a[:] = a[order]
    n = fixed + len(opened)
    s.active[n:], s.size[n:] = False, 0
    vehicles = s.vehicles[:fixed]
    top = max({v.uav for v in vehicles} | set(prev.routes), default=-1)
    s.vehicles = vehicles + [
        Vehicle(top + 1 + i, int(s.rtype[fixed + i]), "new", []) for i in range(len(opened))
    ]


def scratch_search(
    layout: Layout, rem: Remaining, allocs: list[Allocation], prev: PreviousPlan
) -> RouteSearch:
    """The remaining work planned from scratch: no route holds a hover point, no change has
    a price, the UAVs in the air where they are with what their packs have left; cheapest
    insertion, the descent, then SCRATCH_ANNEALING."""
    s = route_search(layout, rem, allocs, 0.0)
    s.size[:] = 0
    for r in range(len(s.vehicles)):
        s.R[r, 1] = s.prev.shape[0] + layout.fleet[s.vehicles[r].type].depot
    s.prev[:], s.started[:], s.first[:] = -1, False, -1
    insert_pool(s, layout, rem, prev, list(range(s.prev.shape[0])))
    improve(s)
    return anneal(s, layout, prev, (SCRATCH_ANNEALING,))
