"""The route search for fleets: several UAV types (each its own battery, storage, J per
metre and hover energies) based at several depots. The same kernels and ILS as the
single-type heuristic, over one row per airframe; the starts are greedy insertions in
random orders (savings assumes one type at one depot)."""

from __future__ import annotations

import copy
import logging
import time
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ...schema.reasons import Reason, battery_reason
from ..progress import SearchReport
from ..threads import run_all
from . import _kernels as kernels
from .encoding import all_fit, kernel_args, rows_used, to_arrays
from .flyable import shed_until_fits
from .problem import RoutingProblem, RoutingResult
from .search import DEFAULT_HEURISTIC, HeuristicParams, descend, locked_report, run_ils
from .stop import FirstOf, NoImprovement, StoppingCriterion, stopped_by

Unrouted = list[tuple[int, Reason]]
log = logging.getLogger(__name__)


def split_fleet(problem: RoutingProblem) -> tuple[list[int], Unrouted]:
    """Hover points some UAV type can serve alone from its depot, and the others with the
    reason (the closest any type comes)."""
    fits = np.zeros(problem.n_nodes, dtype=bool)
    for t in range(len(problem.types)):
        fits |= problem.alone_fits(t)
    storage = max(t.cap_data for t in problem.types)
    ok, bad = [], []
    for i in range(1, problem.n_hovers + 1):
        if fits[i]:
            ok.append(i)
        elif problem.demand[i] > storage:
            bad.append(
                (
                    i,
                    Reason(
                        "storage_exceeded_alone",
                        f"data {problem.demand[i]:.3f} MB exceeds the largest "
                        f"UAV storage of the fleet, {storage:.3f} MB",
                    ),
                )
            )
        else:
            flight_over = all(
                problem.dist[t.depot, i] + problem.dist[i, t.depot] > t.cap_len
                for t in problem.types
            )
            bad.append(
                (
                    i,
                    battery_reason(
                        "no UAV type of the fleet can fly out from its depot and back"
                        if flight_over
                        else "no UAV type of the fleet can fly out, hover and come back on one "
                        "battery",
                        flight_over,
                    ),
                )
            )
    return ok, bad


def fleet_rows(problem: RoutingProblem, nodes: list[int]) -> np.ndarray:
    """One row per airframe a plan could use: each type's count, but no more than twice
    the routes that type alone would need for these hover points (storage and battery,
    a lower bound) plus four, and no more than hover points: the route state, allocated
    per descent, grows with the rows."""
    idx = np.asarray(nodes, dtype=np.int64)
    rows = []
    for i, t in enumerate(problem.types):
        need = max(problem.demand[idx].sum() / t.cap_data, t.hover_m[idx].sum() / t.cap_len)
        useful = min(len(nodes), 2 * int(np.ceil(need)) + 4)
        rows.append(np.full(min(t.count if t.count is not None else useful, useful), i))
    return np.concatenate(rows).astype(np.int64)


def fleet_limit_reason(problem: RoutingProblem, timed_out: bool = False) -> Reason:
    counts = ", ".join(f"{t.count} {t.name}" for t in problem.types)
    when = " before the time limit stopped the search" if timed_out else ""
    return Reason(
        "uav_limit",
        f"the fleet ({counts}) cannot carry every hover point within "
        f"each type's storage and battery; this one found no room{when}",
    )


def greedy_start(
    problem: RoutingProblem,
    nodes: list[int],
    rtype: np.ndarray,
    depots: np.ndarray,
    args: tuple,
    neighbours: int,
    rounds: int = 3,
) -> tuple[np.ndarray, np.ndarray, int]:
    """Cheapest insertion in a random order, descended; what found no room is inserted
    again into the shorter routes the descent left, up to `rounds` times (a random order
    spreads early hover points over many rows and fills batteries with detours). Returns
    the rows and how many hover points are still out."""
    n_rows = rtype.shape[0]
    order = np.asarray(nodes, dtype=np.int64)
    R, size = to_arrays([], n_rows, problem.n_nodes, depots)
    out = kernels.recreate(R, size, n_rows, rtype, *args, order.copy(), len(nodes), 0.0, True)
    descend(problem, R, size, rtype, nodes, neighbours, order)
    for _ in range(rounds):
        if out == 0:
            break
        routed = {int(c) for r in rows_used(size) for c in R[r, 1 : size[r] + 1]}
        left = np.array([c for c in nodes if c not in routed], dtype=np.int64)
        out = kernels.recreate(R, size, n_rows, rtype, *args, left, left.shape[0], 0.0, True)
        descend(problem, R, size, rtype, nodes, neighbours, order)
    return R, size, out


def drop_routes(
    problem: RoutingProblem,
    R: np.ndarray,
    size: np.ndarray,
    rtype: np.ndarray,
    nodes: list[int],
    neighbours: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Routes emptied, the one with fewest hover points first: its hover points inserted
    where they cost least in the other routes (the rows reordered so that the insertion
    sees no empty row), then the descent; kept when every one fits and the plan costs no
    more. Until no route can go. Returns the rows, their sizes and their types (in the
    new row order)."""
    args = kernel_args(problem)
    D, _, _, _, scale, exc = args
    n_rows = rtype.shape[0]
    cost = kernels.total_cost(R, size, n_rows, rtype, D, scale, exc)
    dropped = True
    while dropped:
        dropped = False
        used = sorted(rows_used(size), key=lambda r: (int(size[r]), r))
        for victim in used if len(used) > 1 else []:
            others = [r for r in used if r != victim]
            order = np.asarray(others + [r for r in range(n_rows) if r not in others])
            R2, size2, rt2 = R[order].copy(), size[order].copy(), rtype[order].copy()
            removed = R[victim, 1 : size[victim] + 1].copy()
            at = len(others) + int(np.flatnonzero(order[len(others) :] == victim)[0])
            size2[at] = 0
            R2[at, 1] = R2[at, 0]  # an empty row: depot, depot
            if kernels.recreate(
                R2, size2, len(others), rt2, *args, removed, removed.size, 0.0, False
            ):
                continue
            descend(problem, R2, size2, rt2, nodes, neighbours)
            found = kernels.total_cost(R2, size2, n_rows, rt2, D, scale, exc)
            if found <= cost + 1e-6 and all_fit(problem, R2, size2, rt2):
                R, size, rtype, cost, dropped = R2, size2, rt2, found, True
                break
    return R, size, rtype


def trim_rows(
    R: np.ndarray, size: np.ndarray, rtype: np.ndarray, spare: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The used rows and at most `spare` empty ones of each type (the search's moves try
    every row: more empty rows of one type are the same choice, tried again)."""
    keep, empty = [], dict.fromkeys(range(int(rtype.max()) + 1), 0)
    for r in range(rtype.shape[0]):
        if size[r] > 0 or empty[int(rtype[r])] < spare:
            keep.append(r)
            empty[int(rtype[r])] += size[r] == 0
    return R[keep].copy(), size[keep].copy(), rtype[keep].copy()


@dataclass
class FleetRun:
    """One start's best plan: hover points left out, cost, rows and their types; the
    start's iterations and why its last run stopped."""

    out: int
    cost: float
    R: np.ndarray
    size: np.ndarray
    rtype: np.ndarray
    iterations: int = 0
    stopped_by: str = "converged"


def solve_fleet(
    problem: RoutingProblem,
    stop: StoppingCriterion,
    seed: int = 0,
    progress: SearchReport | None = None,
    restarts: int | None = None,
    params: HeuristicParams = DEFAULT_HEURISTIC,
) -> RoutingResult:
    """Greedy insertion in a random order, descended, then ILS until it converges, then
    again from its best plan (annealed anew) while that finds a better one
    (`params.fleet_reheats_for(n)`); all that from `restarts` further orders (default
    `params.fleet_restarts_for(n)`), two at a time on their own threads (each seeds its
    own generator, so no plan depends on the thread; `stop` copied per start: iterations
    count per start, a deadline is shared). The plan leaving fewest hover points out,
    then cheapest, then the earliest start goes on to the route-minimising phase
    (`_fewer_routes`). The objective is the plan's energy plus each type's fixed cost
    per route (route_cost_j, `RoutingProblem.with_route_costs`). The search may price
    every route besides (`params.fleet_route_cost`, `route_price_m`, on
    `problem.priced`) to steer it to fewer routes; that price is never paid: the plan
    it found is searched on without it (`_unpriced`), and the plan of least objective
    found is kept. Then routes it can do without are dropped (`drop_routes`). Every
    route is within its type's battery and storage; progress shows the plan's own
    energy."""
    start = time.perf_counter()
    nodes, unrouted = split_fleet(problem)
    if not nodes:
        return RoutingResult([], unrouted, stopped_by="converged")
    rtype = fleet_rows(problem, nodes)
    given, objective = problem, problem.with_route_costs()  # each type's cost per route
    depots = np.array([objective.types[t].depot for t in rtype], dtype=np.int64)
    searched = objective
    if params.fleet_route_cost > 0.0:
        price_m = route_price_m(objective, nodes, rtype, depots, seed, params)
        searched = objective.priced(price_m)
    report = locked_report(progress)
    if restarts is None:
        restarts = params.fleet_restarts_for(len(nodes))
    found, iterations, why = _starts(
        searched, nodes, rtype, depots, stop, seed, restarts, params, report, start
    )
    kernels.seed_rng(seed)  # the phases after the starts: the same on any thread
    best = found[0]
    if why == "converged" and not best.out:
        best = _fewer_routes(searched, nodes, best, stop, seed, params, report, start)
        iterations += best.iterations
        found.append(best)
    if searched is not objective:
        best = _unpriced(objective, nodes, best, copy.deepcopy(stop), params, report, start)
        iterations += best.iterations
        why = best.stopped_by if why == "converged" else why
        found.append(best)
    best = min(found, key=lambda f: (f.out, _cost(objective, f)))  # stable: the earliest
    kernels.seed_rng(seed)  # the insertions of drop_routes: the same on any thread
    R, size, rt = drop_routes(objective, best.R, best.size, best.rtype, nodes, params.neighbours)
    used = rows_used(size)
    routes = [[int(x) for x in R[r, 1 : size[r] + 1]] for r in used]
    if not all_fit(objective, R, size, rt) or not all(
        given.route_fits(route, int(rt[r])) for route, r in zip(routes, used, strict=True)
    ):  # a kernel bug: fleet_flyable mends it
        log.error("fleet search produced a route over its type's battery or storage")
    routed = {i for r in routes for i in r}
    reason = fleet_limit_reason(problem, why == "time_limit")
    unrouted += [(c, reason) for c in nodes if c not in routed]
    return RoutingResult(
        routes, unrouted, iterations, [], why, "insertion", [int(rt[r]) for r in used]
    )


def _starts(
    problem: RoutingProblem,
    nodes: list[int],
    rtype: np.ndarray,
    depots: np.ndarray,
    stop: StoppingCriterion,
    seed: int,
    restarts: int,
    params: HeuristicParams,
    report: SearchReport | None,
    start: float,
) -> tuple[list[FleetRun], int, str]:
    """Every start's best plan (`_reheated` from a greedy insertion), the one leaving
    fewest out, then cheapest, then the earliest first; their iterations, and why they
    stopped (converged when every one did)."""
    args = kernel_args(problem)

    def one(run: int) -> FleetRun | None:
        run_stop = copy.deepcopy(stop)
        if run > 0 and run_stop(0, np.inf):  # the cap has passed: no further start
            return None
        kernels.seed_rng(seed + 1_000_003 * run)
        R, size, out = greedy_start(problem, nodes, rtype, depots, args, params.neighbours)
        begun = FleetRun(out, 0.0, *trim_rows(R, size, rtype, 2))
        return _reheated(problem, nodes, begun, run_stop, params, report, start)

    done = [x for x in run_all(one, range(restarts + 1)) if x is not None]
    done.sort(key=lambda f: (f.out, f.cost))  # stable: the earliest start first
    iterations = sum(f.iterations for f in done)
    why = next((f.stopped_by for f in done if f.stopped_by != "converged"), "converged")
    return done, iterations, why


def _cost(problem: RoutingProblem, run: FleetRun) -> float:
    """A plan's cost on this problem's legs (the kernels' cost)."""
    D, _, _, _, scale, exc = kernel_args(problem)
    return float(kernels.total_cost(run.R, run.size, run.rtype.shape[0], run.rtype, D, scale, exc))


def _unpriced(
    objective: RoutingProblem,
    nodes: list[int],
    found: FleetRun,
    stop: StoppingCriterion,
    params: HeuristicParams,
    report: SearchReport | None,
    start: float,
) -> FleetRun:
    """The priced search's plan searched on without the price (`_reheated` on the
    objective's legs: the same nodes, the routes' price gone); its `iterations` are this
    phase's own."""
    begun = FleetRun(found.out, 0.0, found.R.copy(), found.size.copy(), found.rtype.copy())
    return _reheated(objective, nodes, begun, stop, params, report, start)


def route_price_m(
    problem: RoutingProblem,
    nodes: list[int],
    rtype: np.ndarray,
    depots: np.ndarray,
    seed: int,
    params: HeuristicParams,
) -> float:
    """The search's price of a route, in metres of flight: params.fleet_route_cost times
    the energy of a greedy plan (the first start's order, routes free; its flight and
    hover energy in metres of the first type's flight; a route of another type pays those
    metres of its own flight), so that routes the search would not keep at that price
    are not in a plan stopped early either. Not under the stop: one greedy insertion."""
    args = kernel_args(problem)
    D, _, w, _, scale, exc = args
    kernels.seed_rng(seed)
    R, size, _ = greedy_start(problem, nodes, rtype, depots, args, params.neighbours)
    cost = kernels.total_cost(R, size, rtype.shape[0], rtype, D, scale, exc)
    hover = float((scale[:, None] * w).min(axis=0)[nodes].sum())  # what exc leaves out
    return params.fleet_route_cost * (cost + hover)


def _reheated(
    problem: RoutingProblem,
    nodes: list[int],
    run: FleetRun,
    stop: StoppingCriterion,
    params: HeuristicParams,
    progress: SearchReport | None,
    start: float,
    placing: bool = False,
) -> FleetRun:
    """ILS runs from the start, each from the best plan so far, until
    fleet_reheats_for(n) + 1 in a row find nothing better by params.fleet_reheat_gain (a
    smaller gain is kept), or one is not converged; placing (the route-minimising
    phase, whose plan must place every hover point): also once a run ends with hover
    points out and none placed that were out before it. The plan returned carries the
    start's iterations and its last run's stop."""
    D, _, _, _, scale, exc = kernel_args(problem)
    n_rows = run.rtype.shape[0]
    run.cost = kernels.total_cost(run.R, run.size, n_rows, run.rtype, D, scale, exc)
    # above any plan's cost: a plan leaving fewer out is always cheaper
    penalty = (
        (len(nodes) + n_rows + 1) * float(D.max()) * float(scale.max())
        + float(exc.max()) * len(nodes)
        + 1.0
    )
    fails = 0
    while len(nodes) > 3 or run.out:
        out_before = run.out
        run_stop = FirstOf(stop, NoImprovement(params.no_improvement(len(nodes), "fleet")))
        ran = run_ils(
            problem,
            run.R,
            run.size,
            nodes,
            run.cost + penalty * run.out,
            penalty if run.out else 0.0,
            run_stop,
            run.iterations,
            params,
            progress,
            start,
            run.rtype,
        )
        iterations, why = run.iterations + ran.iterations, stopped_by(run_stop)
        found = (
            len(nodes) - int(ran.size.sum()),
            kernels.total_cost(ran.R, ran.size, n_rows, run.rtype, D, scale, exc),
        )
        gained = found < (run.out, run.cost * (1.0 - params.fleet_reheat_gain))
        if found < (run.out, run.cost - 1e-6):
            run = FleetRun(*found, ran.R, ran.size, run.rtype)
        run.iterations, run.stopped_by = iterations, why
        fails = 0 if gained else fails + 1
        if why != "converged" or fails > params.fleet_reheats_for(len(nodes)):
            break
        if placing and run.out > 0 and found[0] >= out_before:
            break
    return run


def _fewer_routes(
    problem: RoutingProblem,
    nodes: list[int],
    best: FleetRun,
    stop: StoppingCriterion,
    seed: int,
    params: HeuristicParams,
    progress: SearchReport | None,
    start: float,
) -> FleetRun:
    """The route-minimising phase: a route of at most half the mean hover points (the
    fewest first, at most params.fleet_fewer_tries of them) taken out with no row left to
    open, its hover points left out for the ILS to place (`_reheated`); the first plan
    in that order that places them all for at most params.fleet_route_worth more energy.
    The tries run side by side (each seeds its own generator); a try stops once an
    earlier one has found its plan (`_EarlierFound`), so the plan is the one the tries
    give one after another. Its `iterations` are those of the tries up to that plan."""
    used = rows_used(best.size)
    mean = float(best.size[used].mean()) if used else 0.0
    small = sorted((r for r in used if best.size[r] <= mean / 2), key=lambda r: (best.size[r], r))
    victims = small[: params.fleet_fewer_tries] if len(used) > 1 else []
    found = [False] * len(victims)

    def one(i: int) -> FleetRun:
        keep = [r for r in used if r != victims[i]]
        trial = FleetRun(
            int(best.size[victims[i]]),
            0.0,
            best.R[keep].copy(),
            best.size[keep].copy(),
            best.rtype[keep].copy(),
        )
        kernels.seed_rng(seed + 7_919 * (i + 1))
        try_stop = FirstOf(copy.deepcopy(stop), _EarlierFound(found, i))
        got = _reheated(problem, nodes, trial, try_stop, params, progress, start, placing=True)
        found[i] = got.out == 0 and got.cost <= best.cost * (1.0 + params.fleet_route_worth)
        return got

    tried = 0
    for i, got in enumerate(run_all(one, range(len(victims)))):
        tried += got.iterations
        if found[i]:
            got.iterations = tried
            return got
    best.iterations = tried
    return best


@dataclass
class _EarlierFound:
    """Fires once a try before try `index` of `_fewer_routes` has found its plan: this
    try's plan is then not the one taken."""

    found: list[bool]
    index: int
    reason: ClassVar[str] = "cancelled"

    def __call__(self, iterations: int, best_length: float) -> bool:
        return any(self.found[: self.index])


def fleet_flyable(
    problem: RoutingProblem, routes: list[list[int]], route_types: list[int], unrouted: Unrouted
) -> tuple[list[list[int]], list[int]]:
    """Every route within its own type's battery and storage, whatever produced it: a
    route over either gives up hover points (the one whose removal saves the most first)
    until it fits; those join `unrouted`. Routes that fit are returned unchanged."""
    out, types = [], []
    reason = fleet_limit_reason(problem)
    for route, t in zip(routes, route_types, strict=True):
        route = list(route)
        unrouted += [(c, reason) for c in shed_until_fits(problem, route, t)]
        if route:
            out.append(route)
            types.append(t)
    return out, types
