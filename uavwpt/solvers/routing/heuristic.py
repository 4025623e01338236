"""The default P2 solver: savings construction, then iterated local search (ruin and
recreate + descent with relocate/Or-opt, swap, 2-opt, 2-opt*) until a stopping criterion."""

from __future__ import annotations

import copy
import logging
import time
from dataclasses import dataclass, field

import numpy as np

from ..progress import SearchProgress, SearchReport
from ..threads import run_all
from . import _kernels as kernels
from ._moves import over_price
from .construction import cheapest_insertion, savings
from .encoding import all_fit, from_arrays, kernel_args, to_arrays
from .fleet import drop_routes, solve_fleet
from .flyable import (
    Unrouted,
    capacity_bound,
    enforce_route_cap,
    make_flyable,
    split_unroutable,
    uav_limit_reason,
)
from .problem import RoutingProblem, RoutingResult
from .search import (
    DEFAULT_HEURISTIC,
    HeuristicParams,
    OverPrice,
    binding_limit,
    descend,
    locked_report,
    run_ils,
)
from .stop import (
    FirstOf,
    MaxIterations,
    MaxRuntime,
    NoImprovement,
    StoppingCriterion,
    stopped_by,
)

__all__ = ["DEFAULT_HEURISTIC", "HeuristicParams", "default_stop", "solve_heuristic", "sweep"]
log = logging.getLogger(__name__)


def default_stop(time_limit_s: float, max_iterations: int | None = None) -> StoppingCriterion:
    """The caps of the search: the time limit (on the whole search), and max_iterations
    when given (on each run: the search's runs count their iterations apart). Each run
    ends sooner when it has converged (`HeuristicParams.no_improvement`)."""
    if max_iterations is None:
        return MaxRuntime(time_limit_s)
    return FirstOf(MaxRuntime(time_limit_s), MaxIterations(max_iterations))


@dataclass
class _Best:
    unrouted: Unrouted
    length: float
    R: np.ndarray
    size: np.ndarray
    start: str = "savings"

    def key(self) -> tuple[int, float]:
        return len(self.unrouted), self.length


def solve_heuristic(
    problem: RoutingProblem,
    time_limit_s: float = 1.0,
    seed: int = 0,
    max_iterations: int | None = None,
    progress: SearchReport | None = None,
    initial: list[list[int]] | None = None,
    stop: StoppingCriterion | None = None,
    params: HeuristicParams = DEFAULT_HEURISTIC,
) -> RoutingResult:
    """Savings (and `initial`, e.g. the SLM's routes, when they cover every routable hover
    point and fit), each descended; an ILS run from the better one until it converges, and
    `params.restarts_for(K)` runs from sweep partitions (beside it, on a second thread, when no
    hover point is left out; after it, from its plan, when the UAV cap leaves some out;
    at least `off_centre_restarts`, the first run more patient, when the depot lies off
    its hover points' centre and none is left out: `HeuristicParams.off_centre`); the
    best plan wins. `stop` (default: the time limit, and max_iterations when given)
    caps each run (a copy per run: iterations count per run, a deadline is shared). The
    temperature falls with iterations and each run seeds its own generator, so a search
    that the clock does not stop is the same for a seed on any machine. The type's fixed
    cost per route (route_cost_j) is in the search's objective, not in the plan's energy
    (`RoutingProblem.with_route_costs`). Every route of the result is within battery and
    storage. A fleet (several types or depots) is planned by
    `fleet.solve_fleet` under the same stop."""
    start = time.perf_counter()
    stop = stop if stop is not None else default_stop(time_limit_s, max_iterations)
    if problem.is_fleet:
        return solve_fleet(problem, stop, seed, progress, None, params)
    given, problem = problem, problem.with_route_costs()  # the type's cost per route
    nodes, unrouted = split_unroutable(given)
    if not nodes:
        return RoutingResult([], unrouted, stopped_by="converged")
    starts = {"savings": savings(problem, nodes)}
    if (
        initial is not None
        and sorted(i for r in initial for i in r) == sorted(nodes)
        and all(problem.route_fits(r) for r in initial)
    ):
        starts["initial"] = [list(r) for r in initial]
    first = _descend_starts(problem, nodes, starts, unrouted, params)
    kind = "storage" if first is None else binding_limit(problem, first.R, first.size)
    independent = first is not None and len(first.left_out) == len(unrouted)
    far = params.off_centre_from
    if independent and far is not None and problem.depot_offset(nodes) >= far:
        params = params.off_centre()  # not where the UAV cap leaves some out: its runs
        # follow one another, and there six would not converge within fast mode's 5 s
    runs = _Runs(problem, nodes, unrouted, stop, seed, params, progress, start, kind)
    if first is not None and independent and params.restarts_for(len(nodes)) > 0:
        runs.side_by_side(first)  # nothing left out: the runs are independent
    else:  # the UAV cap leaves some out: each run starts from the best plan so far
        runs.one_after_another(first)
    if runs.best is not None and len(runs.best.unrouted) == len(unrouted):
        runs.fewer_routes()
    best, iterations, why, history = runs.best, runs.iterations, runs.why, runs.history
    if best is None:
        return RoutingResult([], unrouted, stopped_by="converged")
    if problem is not given:  # its routes carry their cost: do without those it can
        _drop_routes(problem, best, seed, params)
    routes = make_flyable(given, from_arrays(best.R, best.size), best.unrouted)
    return RoutingResult(routes, best.unrouted, iterations, history, why, best.start)


@dataclass
class _Runs:
    """The ILS runs of one search and the best plan of them (`history`: when each better
    one was found, and its length)."""

    problem: RoutingProblem
    nodes: list[int]
    unrouted: Unrouted
    stop: StoppingCriterion
    seed: int
    params: HeuristicParams
    progress: SearchReport | None
    start: float
    kind: str
    best: _Best | None = None
    iterations: int = 0
    why: str = "converged"
    history: list[tuple[float, float]] = field(default_factory=list)

    def _keep(self, cand: _Best) -> None:
        if self.best is None or cand.key() < self.best.key():
            self.best = cand
            self.history.append((time.perf_counter() - self.start, self.energy_m(cand)))

    def energy_m(self, plan: _Best) -> float:
        """A plan's own length, without the price its routes carry (`with_route_costs`)."""
        return plan.length - self.problem.price_of(plan.size, None, np.ones(1))

    def side_by_side(self, first: Descended) -> None:
        """The first run from `first` and `restarts_for(K)` runs from sweep partitions,
        two at a time on their own threads (each seeds its own thread's generator, so no
        plan depends on the thread)."""
        m = int(np.count_nonzero(first.size))
        report = locked_report(self.progress)
        problem, nodes, unrouted, params = self.problem, self.nodes, self.unrouted, self.params

        def one(run: int) -> tuple[_Best, int, str] | None:
            run_stop = copy.deepcopy(self.stop)  # each run counts its own iterations
            if run == 0:
                begun: Descended | None = first
            elif run_stop(0, np.inf):  # the cap has passed: no further start
                return None
            else:  # the sweep start is descended on the run's own thread
                begun = _descend_starts(
                    problem, nodes, _sweep_start(problem, nodes, m, run, params), unrouted, params
                )
            if begun is None:
                return None
            return _run(
                problem,
                nodes,
                unrouted,
                begun,
                run_stop,
                self.seed,
                run,
                0,
                params,
                report,
                self.start,
                kind=self.kind,
            )

        for out in run_all(one, range(params.restarts_for(len(nodes)) + 1)):
            if out is None:
                continue
            cand, done, run_why = out
            self.iterations += done
            self.why = run_why if self.why == "converged" else self.why
            self._keep(cand)

    def fewer_routes(self) -> None:
        """Empty the best plan's least-energy route into the others (`_without_route`)
        and search the plan a route fewer through plans over the battery and storage at a
        price (`OverPrice`) until one within them costs less than the best, or
        `fewer_routes_per_hover` iterations per hover point (at most `fewer_routes_share`
        of the iterations the search took before the phase) find none; then the next of the
        `fewer_routes_choices` least-energy routes (in turn, each try with a seed of its
        own), until `fewer_routes_tries` in a row find none. A search
        that moves only between plans within the caps seldom finds one a route fewer
        whose routes all fly close to a full battery. Tried only when the plan's energy
        and data would fit in one battery and store fewer (times 1 + fewer_routes_slack)."""
        params, problem = self.params, self.problem
        searched = self.iterations  # the search's before the phase
        failed = 0
        while failed < params.fewer_routes_tries and self.best is not None:
            best = self.best
            routes = from_arrays(best.R, best.size)
            if not _may_lose_a_route(problem, routes, params.fewer_routes_slack):
                return
            stop = copy.deepcopy(self.stop)
            if stop(0, np.inf):
                return
            energy = [problem.route_metres(r) for r in routes]
            order = sorted(range(len(routes)), key=lambda i: (energy[i], i))
            drop = order[failed % min(len(order), params.fewer_routes_choices)]
            kernels.seed_rng(self.seed + 7_919 * (failed + 1) + len(routes))
            over = OverPrice.for_problem(problem)
            rows = _without_route(problem, routes, drop, over.pen)
            R, size = to_arrays(rows, len(rows), problem.n_hovers + 1)
            routed = sorted(i for r in rows for i in r)
            patience = max(
                1,
                round(
                    min(
                        params.fewer_routes_per_hover * len(routed),
                        params.fewer_routes_share * searched,
                    )
                ),
            )
            run_stop = FirstOf(stop, NoImprovement(patience))
            ran = run_ils(
                problem,
                R,
                size,
                routed,
                best.length,
                0.0,
                run_stop,
                0,
                params,
                None,
                self.start,
                over_price=over,
            )
            self.iterations += ran.iterations
            length = kernels.total_length(ran.R, ran.size, ran.R.shape[0], problem.dist)
            # ran.R is its start (over the caps) unless a plan within them beat the best
            if ran.cost < best.length - 1e-7 and all_fit(problem, ran.R, ran.size):
                label = (
                    best.start
                    if best.start.endswith("a route fewer")
                    else (f"{best.start}, a route fewer")
                )
                self._keep(_Best(best.unrouted, length, ran.R, ran.size, label))
                failed = 0
            else:
                failed += 1

    def one_after_another(self, first: Descended | None) -> None:
        """Runs one after another, each from the best plan so far with as many of the
        hover points the UAV cap left out inserted as find room (`_restart`)."""
        for run in range(self.params.restarts_for(len(self.nodes)) + 1):
            if run > 0:
                if self.why != "converged":
                    break
                first = _descend_starts(
                    self.problem,
                    self.nodes,
                    _restart(self.problem, self.nodes, self.best, run, self.params),
                    self.unrouted,
                    self.params,
                )
            if first is None:
                continue
            so_far = self.energy_m(self.best) if self.best is not None else np.inf
            cand, done, self.why = _run(
                self.problem,
                self.nodes,
                self.unrouted,
                first,
                copy.deepcopy(self.stop),
                self.seed,
                run,
                0,
                self.params,
                self.progress,
                self.start,
                so_far,
                self.kind,
            )
            self.iterations += done
            self._keep(cand)


def _run(
    problem: RoutingProblem,
    nodes: list[int],
    unrouted: Unrouted,
    begun: Descended,
    stop: StoppingCriterion,
    seed: int,
    run: int,
    done_before: int,
    params: HeuristicParams,
    progress: SearchReport | None,
    start: float,
    so_far: float = np.inf,
    kind: str = "storage",
) -> tuple[_Best, int, str]:
    """One ILS run from a descended start until it converges (or `stop`; kind: the
    binding limit, which sets the patience): the plan, its iterations and why it
    stopped."""
    kernels.seed_rng(seed + 1_000_003 * run)
    R, size, routed, left_out, label = (
        begun.R,
        begun.size,
        begun.routed,
        begun.left_out,
        begun.label,
    )
    length = kernels.total_length(R, size, R.shape[0], problem.dist)
    cand = _Best(left_out, length, R.copy(), size.copy(), label)
    capped = len(left_out) > len(unrouted)  # the UAV cap left some out: the search
    search = nodes if capped else routed  # may route them, at a penalty when it does not
    if len(search) <= 3:  # up to 3 hover points the descent is optimal
        return cand, 0, "converged"
    run_stop = FirstOf(stop, NoImprovement(params.for_run(run).no_improvement(len(search), kind)))
    report = None
    if progress is not None:

        def report(p: SearchProgress) -> None:
            progress(SearchProgress(p.elapsed_s, min(p.best_length_m, so_far), p.iterations))

    # above any plan's length: a plan leaving fewer out is always cheaper
    penalty = (len(nodes) + R.shape[0] + 1) * problem.longest_leg + 1.0 if capped else 0.0
    ran = run_ils(
        problem,
        R,
        size,
        search,
        length + penalty * (len(search) - len(routed)),
        penalty,
        run_stop,
        done_before,
        params,
        report,
        start,
    )
    cand.R, cand.size, done = ran.R, ran.size, ran.iterations
    cand.length = kernels.total_length(cand.R, cand.size, R.shape[0], problem.dist)
    if capped:
        cand.unrouted = _left_out(problem, nodes, unrouted, cand)
    return cand, done, stopped_by(run_stop)


def _may_lose_a_route(problem: RoutingProblem, routes: list[list[int]], slack: float) -> bool:
    """Could the routes' hover points fit in one route fewer: their data in that many
    stores, and the energy they fly now in that many batteries times 1 + slack (a plan a
    route fewer flies one depot round trip less, and may fly the rest longer)?"""
    if len(routes) < 2:
        return False
    ut = problem.types[0]
    energy = sum(problem.route_metres(r) for r in routes)
    data = float(problem.demand[[i for r in routes for i in r]].sum())
    fewer = len(routes) - 1
    return data <= fewer * ut.cap_data and energy <= fewer * ut.cap_len * (1.0 + slack)


def _without_route(
    problem: RoutingProblem, routes: list[list[int]], drop: int, pen: np.ndarray
) -> list[list[int]]:
    """The routes but routes[drop], whose hover points each go (nearest the depot first)
    where they cost least with the price pen of going over a battery or store
    (`_moves.over_price`): the start of `_Runs.fewer_routes`'s search."""
    dist, demand, hover_m = problem.dist, problem.demand, problem.types[0].hover_m
    cap = kernel_args(problem)[3]
    rows = [list(r) for i, r in enumerate(routes) if i != drop]
    load = [float(demand[r].sum()) for r in rows]
    energy = [problem.route_metres(r) for r in rows]

    def price(data: float, metres: float) -> float:
        return over_price(data, metres, cap, None, 0, pen)

    for c in sorted(routes[drop], key=lambda c: (dist[0, c], c)):
        chosen = (np.inf, -1, -1, 0.0)
        for i, row in enumerate(rows):
            seq = np.array([0, *row, 0], dtype=np.int64)
            add = dist[seq[:-1], c] + dist[c, seq[1:]] - dist[seq[:-1], seq[1:]]
            p = int(np.argmin(add))
            extra = float(add[p])
            cost = extra + price(load[i] + demand[c], energy[i] + extra + hover_m[c])
            cost -= price(load[i], energy[i])
            if cost < chosen[0]:
                chosen = (cost, i, p, extra)
        _, i, p, extra = chosen
        rows[i].insert(p, int(c))
        load[i] += float(demand[c])
        energy[i] += extra + float(hover_m[c])
    return rows


def _drop_routes(problem: RoutingProblem, best: _Best, seed: int, params: HeuristicParams) -> None:
    """The fleet search's `drop_routes` on the plan, in place: where routes carry a cost,
    a route emptied into the others where the plan then costs no more (a ruin takes a few
    hover points out, seldom a whole route)."""
    routed = sorted(i for r in from_arrays(best.R, best.size) for i in r)
    rtype = np.zeros(best.size.shape[0], dtype=np.int64)  # the one type
    kernels.seed_rng(seed)  # its insertions: the same on any thread
    best.R, best.size, _ = drop_routes(problem, best.R, best.size, rtype, routed, params.neighbours)
    best.length = kernels.total_length(best.R, best.size, best.R.shape[0], problem.dist)


def _sweep_start(
    problem: RoutingProblem, nodes: list[int], m: int, run: int, params: HeuristicParams
) -> dict[str, list[list[int]]]:
    if problem.max_routes is not None:
        m = min(m, problem.max_routes)
    runs = params.restarts_for(len(nodes))
    return {f"sweep {run}": sweep(problem, nodes, m, sweep_offset(problem, nodes, run, runs))}


def sweep_offset(problem: RoutingProblem, nodes: list[int], run: int, runs: int) -> float:
    """Where run `run` (1..runs) of the sweep starts begins its sweep: evenly spread angles
    round the depot, or, when the hover points leave a sector wider than that spacing
    empty (a depot at the layout's edge), evenly spread over the angles they do fill, so
    that no two starts begin in the empty sector and give the same partition."""
    step = 2 * np.pi / runs
    rel = problem.xy[nodes] - problem.xy[0]
    rel = rel[np.hypot(rel[:, 0], rel[:, 1]) > 1e-9]  # a point on the depot has no angle
    if rel.shape[0] == 0:
        return step * (run - 1)
    angle = np.sort(np.mod(np.arctan2(rel[:, 1], rel[:, 0]), 2 * np.pi))
    gaps = np.diff(np.r_[angle, angle[0] + 2 * np.pi])
    widest = int(np.argmax(gaps))
    if gaps[widest] <= step:
        return step * (run - 1)
    first = angle[(widest + 1) % len(angle)]  # the first filled angle after the gap
    return float(first + (2 * np.pi - gaps[widest]) * (run - 1) / runs - 1e-9)


def sweep(
    problem: RoutingProblem, nodes: list[int], n_routes: int, offset_rad: float = 0.0
) -> list[list[int]]:
    """Hover points by angle around the depot (from offset_rad), cut into routes as they
    fill up (about len(nodes) / n_routes each, fewer when a route is full)."""
    rel = problem.xy[nodes] - problem.xy[0]
    angle = np.mod(np.arctan2(rel[:, 1], rel[:, 0]) - offset_rad, 2 * np.pi)
    order = [nodes[i] for i in np.argsort(angle, kind="stable")]
    per = max(1, int(np.ceil(len(order) / n_routes)))
    ut = problem.types[0]
    dist, demand, hover_m = problem.dist, problem.demand, ut.hover_m
    routes: list[list[int]] = [[]]
    load = flown = hovered = 0.0  # the last route's, without its flight home
    for node in order:
        last = routes[-1]
        if last and len(last) < per:
            to = flown + dist[last[-1], node]
            spare_data = ut.cap_data - load - demand[node]
            spare_len = ut.cap_len - to - dist[node, 0] - hovered - hover_m[node]
            clear = spare_data > 1e-9 * ut.cap_data and spare_len > 1e-9 * ut.cap_len
            over = spare_data < -1e-9 * ut.cap_data or spare_len < -1e-9 * ut.cap_len
            # clear of the caps by the running sums; near them, the exact recount decides
            if clear or (not over and problem.route_fits([*last, node])):
                last.append(node)
                load, flown, hovered = load + demand[node], to, hovered + hover_m[node]
                continue
        if last:
            routes.append([node])
        else:
            last.append(node)
        load, flown, hovered = demand[node], dist[0, node], hover_m[node]
    return routes


def _restart(
    problem: RoutingProblem, nodes: list[int], best: _Best | None, run: int, params: HeuristicParams
) -> dict[str, list[list[int]]]:
    """The start of a further run: when the UAV cap left hover points out, the best plan
    with as many of them inserted as now find room (its routes are shorter than at the
    start); otherwise (or also) a sweep partition at the run's angle."""
    m = int(np.count_nonzero(best.size)) if best is not None else 1
    starts = _sweep_start(problem, nodes, m, run, params)
    if best is not None and len(best.unrouted) > problem.n_hovers - len(nodes):  # capped
        routes = from_arrays(best.R, best.size)
        routed = {i for r in routes for i in r}
        left = [c for c in nodes if c not in routed]
        if len(cheapest_insertion(problem, routes, left)) < len(left):
            starts = {f"{best.start} + reinserted": routes, **starts}
    return starts


@dataclass
class Descended:
    """A start after the descent: its routes (kernel arrays), the hover points they route,
    those left out (the unroutable and the UAV cap's) and the start's label."""

    R: np.ndarray
    size: np.ndarray
    routed: list[int]
    left_out: Unrouted
    label: str


def _descend_starts(
    problem: RoutingProblem,
    nodes: list[int],
    starts: dict[str, list[list[int]]],
    unrouted: Unrouted,
    params: HeuristicParams,
) -> Descended | None:
    """Descend every start under the UAV cap; the one leaving fewest out, then shortest.
    Routable hover points a start lacks are left out for the UAV cap."""
    n_nodes = problem.n_hovers + 1
    chosen: tuple[tuple[int, float], Descended] | None = None
    for label, cand in starts.items():
        left_out = list(unrouted)
        routes = enforce_route_cap(problem, cand, left_out)
        routed = sorted(i for r in routes for i in r)
        missing = sorted(set(nodes) - set(routed) - {c for c, _ in left_out})
        if missing:
            reason = uav_limit_reason(problem, capacity_bound(problem, nodes))
            left_out += [(c, reason) for c in missing]
        if not routed:
            continue
        spare = 2 if problem.max_routes is None else max(0, problem.max_routes - len(routes))
        R, size = to_arrays(routes, len(routes) + min(spare, 2), n_nodes)
        descend(problem, R, size, None, routed, params.neighbours)  # one type
        key = (len(left_out), kernels.total_length(R, size, R.shape[0], problem.dist))
        if chosen is None or key < chosen[0]:
            chosen = (key, Descended(R, size, routed, left_out, label))
    return None if chosen is None else chosen[1]


def _left_out(
    problem: RoutingProblem, nodes: list[int], unrouted: Unrouted, plan: _Best
) -> Unrouted:
    routed = {i for r in from_arrays(plan.R, plan.size) for i in r}
    reason = uav_limit_reason(problem, capacity_bound(problem, nodes))
    return [*unrouted, *((c, reason) for c in nodes if c not in routed)]
