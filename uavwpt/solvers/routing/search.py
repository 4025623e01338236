"""The iterated local search run shared by the one-type heuristic and the fleet search,
and the tuning numbers of both."""

from __future__ import annotations

import dataclasses
import logging
import threading
import time
from dataclasses import dataclass, field

import numpy as np

from ..progress import SearchProgress, SearchReport
from . import _ils
from . import _kernels as kernels
from .encoding import all_fit, backward_sums, kernel_args, neighbour_lists
from .problem import RoutingProblem
from .stop import StoppingCriterion, iterations_left

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class HeuristicParams:
    """The heuristic's tuning numbers. Chosen by a sweep over restarts, patience and
    neighbourhood (restarts 1-3, 0.25-10 iterations per hover point, 8-16 neighbours) on
    K=100 and K=1000 instances, then: the patience halved where storage binds and doubled
    where the battery binds, ruins up to 60 hover points, and for fleets each route priced
    at 0.3% of a greedy plan's energy while searching (`fleet_route_cost`; the plan
    returned is then searched on unpriced) with two starts side by side from 150 hover
    points; what each choice gave is in docs/measured.md. `uavwpt bench
    fast`, `bench routing --layouts battery|fleet`, `bench scale`."""

    neighbours: int = 12  # granular neighbourhood of the descent
    temperature: float = 0.01  # start temperature: this share of the length / sqrt(n)
    anneal_per_hover: int = 5  # annealing horizon, iterations per hover point ...
    min_anneal: int = 200  # ... and at least this many
    no_improvement_per_hover: float = 0.5  # a run has converged after this many iterations
    battery_no_improvement_per_hover: float = 2.0  # per hover point without a better plan
    fleet_no_improvement_per_hover: float = 2.0  # (storage-bound / battery-bound / fleets),
    min_no_improvement: int = 5000  # at least this / n, times (n / no_improvement_from)^2
    no_improvement_from: int = 100  # above this many hover points
    fleet_growth: float = 0.5  # the power of that growth for fleets
    restarts: int = 1  # further runs from sweep partitions at evenly spread angles ...
    small_restarts: int = 3  # ... and this many below small_below hover points, where
    small_below: int = 80  # runs are cheap and one run alone often stays in a local optimum
    fleet_restarts: int = 3  # further starts of a fleet search (random orders, two at a
    fleet_large_restarts: int = 1  # time), and this many from fleet_large_from hover points
    fleet_large_from: int = 150
    fleet_reheats: int = 3  # a start's runs again from its best until this many in a row
    fleet_large_reheats: int = 0  # (from fleet_large_from hover points: this many), and
    fleet_reheat_gain: float = 0.001  # one more, gain under this share of its cost
    fleet_fewer_tries: int = 2  # small routes the route-minimising phase tries to empty,
    fleet_route_worth: float = 0.001  # the phase's plan: a route fewer for up to this share
    # more cost (the plan returned is still the cheapest found)
    fleet_route_cost: float = 0.003  # each route's price steering the fleet search: this
    # share of its first greedy plan's energy (`fleet.route_price_m`), never in the plan
    # returned (searched on without it, the cheapest kept); 0: no price
    # a depot this far off its hover points' centre (in their mean distance from it; None:
    # never) gets at least off_centre_restarts restarts, and the first run the patience
    # off_centre_no_improvement_per_hover where storage binds (`off_centre`)
    off_centre_from: float | None = 0.5
    off_centre_restarts: int = 5
    off_centre_no_improvement_per_hover: float = 2.0
    first_no_improvement_per_hover: float | None = None  # the first run's, when set
    fewer_routes_tries: int = 2  # one type: tries in a row without a cheaper plan a route
    fewer_routes_choices: int = 3  # fewer, each emptying one of this many least-energy
    fewer_routes_per_hover: float = 100.0  # routes in turn, its patience per hover point
    fewer_routes_share: float = 1.0  # and at most this share of the search's iterations
    fewer_routes_slack: float = 0.02  # before it, and when it is tried (`_Runs.fewer_routes`)
    batch_max: int = 64  # the most iterations per kernel call (8, 16, ... cut where a
    # counting criterion would fire; the criteria are read between calls)
    max_remove: int = 60  # the most hover points one ruin takes out (and at most n / 6)

    def __post_init__(self) -> None:
        """Every number in its range (ValueError naming the first that is not): counts of
        at least 1 where the search divides by them or needs one, rates above 0."""
        at_least = {
            "neighbours": 1,
            "anneal_per_hover": 0,
            "min_anneal": 1,
            "min_no_improvement": 0,
            "no_improvement_from": 1,
            "restarts": 0,
            "small_restarts": 0,
            "small_below": 0,
            "fleet_restarts": 0,
            "fleet_large_restarts": 0,
            "fleet_large_from": 1,
            "fleet_reheats": 0,
            "fleet_fewer_tries": 0,
            "fewer_routes_tries": 0,
            "fewer_routes_choices": 1,
            "fleet_large_reheats": 0,
            "off_centre_restarts": 0,
            "batch_max": 1,
            "max_remove": 1,
        }
        for name, low in at_least.items():
            value = getattr(self, name)
            if not isinstance(value, int) or value < low:
                raise ValueError(
                    f"HeuristicParams.{name} must be an integer >= {low}, not {value!r}"
                )
        first = self.first_no_improvement_per_hover
        if first is not None and not 0.0 < first < float("inf"):
            raise ValueError(
                f"HeuristicParams.first_no_improvement_per_hover must be > 0 or None, not {first!r}"
            )
        for name in (
            "temperature",
            "fleet_growth",
            "fleet_reheat_gain",
            "fleet_route_worth",
            "fleet_route_cost",
            "off_centre_from",
            "fewer_routes_slack",
        ):
            if name == "off_centre_from" and self.off_centre_from is None:
                continue
            if not 0.0 <= getattr(self, name) < float("inf"):
                raise ValueError(
                    f"HeuristicParams.{name} must be >= 0, not {getattr(self, name)!r}"
                )
        for name in (
            "no_improvement_per_hover",
            "battery_no_improvement_per_hover",
            "fleet_no_improvement_per_hover",
            "off_centre_no_improvement_per_hover",
            "fewer_routes_per_hover",
            "fewer_routes_share",
        ):
            value = getattr(self, name)
            if not 0.0 < value < float("inf"):
                raise ValueError(f"HeuristicParams.{name} must be > 0, not {value!r}")

    def off_centre(self) -> HeuristicParams:
        """The search when the depot lies off its hover points' centre (at the layout's
        edge, or beyond it): more starts and, for the first run (from savings) where
        storage binds, more patience. Every route then flies the same long way out and
        back and the routes are long thin petals that a ruin of neighbours rarely
        re-cuts, so the default search lands further from PyVRP's plans there than
        from a depot in the middle, with or without no-fly zones (docs/airspace.md)."""
        return dataclasses.replace(
            self,
            restarts=max(self.restarts, self.off_centre_restarts),
            small_restarts=max(self.small_restarts, self.off_centre_restarts),
            first_no_improvement_per_hover=self.off_centre_no_improvement_per_hover,
        )

    def for_run(self, run: int) -> HeuristicParams:
        """The numbers of run `run` of a search (0: the first, from savings)."""
        first = self.first_no_improvement_per_hover
        if run > 0 or first is None or first <= self.no_improvement_per_hover:
            return self
        return dataclasses.replace(self, no_improvement_per_hover=first)

    def restarts_for(self, n: int) -> int:
        return self.small_restarts if n < self.small_below else self.restarts

    def fleet_restarts_for(self, n: int) -> int:
        return self.fleet_restarts if n < self.fleet_large_from else self.fleet_large_restarts

    def fleet_reheats_for(self, n: int) -> int:
        return self.fleet_reheats if n < self.fleet_large_from else self.fleet_large_reheats

    def anneal_iterations(self, n: int) -> int:
        return max(self.min_anneal, self.anneal_per_hover * n)

    def no_improvement(self, n: int, kind: str = "storage") -> int:
        """Iterations without a better plan after which a run over n hover points has
        converged: at K=100 n / 2 where storage binds, 2 n where the battery binds (a
        ruin finds room less often among full batteries), 2 n for fleets; at least
        5000 / n (small instances are cheap: an iteration costs about n), and times
        (n / 100)^2 above K=100 (a better plan is rarer per iteration when one iteration
        changes a smaller share of the plan), (n / 100)^0.5 for fleets (whose runs are
        repeated from their best plan: `fleet_reheats`). kind: storage, battery or
        fleet."""
        per_hover = {
            "storage": self.no_improvement_per_hover,
            "battery": self.battery_no_improvement_per_hover,
            "fleet": self.fleet_no_improvement_per_hover,
        }[kind]
        grow = max(1.0, n / self.no_improvement_from) ** (
            self.fleet_growth if kind == "fleet" else 2.0
        )
        return max(round(self.min_no_improvement / max(n, 1)), round(per_hover * n * grow))


def binding_limit(problem: RoutingProblem, R: np.ndarray, size: np.ndarray) -> str:
    """'battery' when the battery is the fuller limit on most of the plan's routes (the
    share of cap_len its length and hovers use over the share of cap_data its data
    does), else 'storage'. One UAV type."""
    battery = used = 0
    for r in range(R.shape[0]):
        if size[r] == 0:
            continue
        route = [int(c) for c in R[r, 1 : size[r] + 1]]
        energy = problem.route_length(route) + float(problem.hover_m[route].sum())
        used += 1
        battery += energy / problem.cap_len > float(problem.demand[route].sum()) / problem.cap_data
    return "battery" if 2 * battery > used else "storage"


DEFAULT_HEURISTIC = HeuristicParams()


def reverse_lists(nb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For every node x, the nodes u with x in nb[u] (CSR: rev_idx[rev_ptr[x]:rev_ptr[x+1]])."""
    n = nb.shape[0]
    u = np.repeat(np.arange(n, dtype=np.int64), nb.shape[1])
    x = nb.ravel()
    keep = np.unique(x * n + u)  # restricted lists repeat entries
    x, u = keep // n, keep % n
    rev_ptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(x, minlength=n), out=rev_ptr[1:])
    return rev_ptr, u.astype(np.int64)


def _reverse_lists_of(
    problem: RoutingProblem, routed: list[int], k: int, nb: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """reverse_lists(nb) of `neighbour_lists(problem, routed, k)`, kept beside them."""
    key = ("reverse", k, tuple(routed))
    found = problem.neighbour_cache.get(key)
    if found is None:
        found = problem.neighbour_cache[key] = reverse_lists(nb)
    return found


def descend(
    problem: RoutingProblem,
    R: np.ndarray,
    size: np.ndarray,
    rtype: np.ndarray | None,
    routed: list[int],
    neighbours: int,
    order: np.ndarray | None = None,
) -> int:
    """Descend the rows (R, size) in place to a local optimum of the search's moves
    (relocate, swap, 2-opt, 2-opt*) over the routed hover points' neighbour lists: the ILS
    kernel's own descent from a fresh state, so that no second descent is compiled. The
    hover points are tested first in `order` (routed's order when not given). Returns the
    moves applied."""
    args = kernel_args(problem)
    scale, exc = args[4], args[5]
    nb, _ = neighbour_lists(problem, routed, neighbours)
    rev_ptr, rev_idx = _reverse_lists_of(problem, routed, neighbours, nb)
    back = backward_sums(problem, R)
    state = _ils.new_search(R, size, rtype, *args[:3], scale, exc, back)
    place, totals, prefix, buf, cost, stamps, save_R, save_size, logged, sums, queue = state
    _queue_in_order(queue, routed if order is None else order, problem.n_nodes)
    return int(
        _ils.descend_queued(
            R,
            size,
            rtype,
            place,
            totals,
            prefix,
            buf,
            cost,
            stamps,
            save_R,
            save_size,
            logged,
            sums,
            queue,
            rev_ptr,
            rev_idx,
            *args,
            nb,
            back,
            None,
        )
    )


def _queue_in_order(queue: np.ndarray, order, n: int) -> None:
    """Refill the kernel's queue of nodes to test (a ring of n slots, a flag per node, its
    head and length; see `_ils`) with `order`, each node once."""
    nodes = np.asarray(order, dtype=np.int64)
    nodes = nodes[np.sort(np.unique(nodes, return_index=True)[1])]
    queue[:] = 0
    queue[: nodes.size] = nodes
    queue[n + nodes] = 1
    queue[2 * n + 1] = nodes.size


@dataclass
class IlsRun:
    """What one ILS run found: the best cost, its routes (kernel arrays) and the run's
    iterations."""

    cost: float
    R: np.ndarray
    size: np.ndarray
    iterations: int


def run_ils(
    problem: RoutingProblem,
    R: np.ndarray,
    size: np.ndarray,
    routed: list[int],
    best: float,
    out_penalty: float,
    stop: StoppingCriterion,
    done_before: int,
    params: HeuristicParams,
    progress: SearchReport | None,
    start: float,
    rtype: np.ndarray | None = None,
    over_price: OverPrice | None = None,
) -> IlsRun:
    """One ILS run over the hover points `routed`, in batches between which `stop` is asked
    (with the iterations of the whole search; once more with the iteration that found a
    better plan, so that NoImprovement counts from there). A batch ends where a counting
    criterion would fire (`iterations_left`). With out_penalty > 0 some of them may stay
    out, each costing that many metres. rtype: each row's UAV type (one type when not
    given). over_price: search through plans over the caps at that price, adapted
    between batches (`OverPrice`); the run's best is still the best plan within them."""
    args = kernel_args(problem)
    _, _, _, _, scale, exc = args
    nb, nb_full = neighbour_lists(problem, routed, params.neighbours)
    routed_arr = np.asarray(routed, dtype=np.int64)
    n = len(routed)
    remove_min = min(n, 3)
    remove_max = max(remove_min, min(n, max(4, n // 6), params.max_remove))
    R, size = R.copy(), size.copy()
    back = backward_sums(problem, R)
    state = _ils.new_search(R, size, rtype, *args[:3], scale, exc, back)
    length = kernels.total_cost(R, size, R.shape[0], rtype, problem.dist, scale, exc)
    temp0 = params.temperature * length / max(1.0, np.sqrt(n))  # metres
    horizon = params.anneal_iterations(n)
    best_R, best_size = R.copy(), size.copy()
    kept_R, kept_size = best_R.copy(), best_size.copy()  # the best plan checked to fit
    rev_ptr, rev_idx = _reverse_lists_of(problem, routed, params.neighbours, nb)
    iterations, nominal = 0, 8
    pen = None if over_price is None else over_price.pen

    def batch_of(
        R: np.ndarray,
        size: np.ndarray,
        state: tuple,
        back: np.ndarray | None,
        pen: np.ndarray | None,
        batch: int,
        t_from: float,
        t_to: float,
        best: float,
    ) -> tuple[float, int]:
        """`_ils.ils` on these rows: batch iterations (0: a descent alone) at this price."""
        return _ils.ils(
            R,
            size,
            rtype,
            state,
            best_R,
            best_size,
            best,
            *args,
            nb,
            nb_full,
            rev_ptr,
            rev_idx,
            routed_arr,
            batch,
            t_from,
            t_to,
            remove_min,
            remove_max,
            0.01,
            out_penalty,
            back,
            pen,
        )

    while not stop(done_before + iterations, best):
        batch, t_from, t_to = _next_batch(stop, done_before, iterations, nominal, horizon, temp0)
        before = best
        best, improved_at = batch_of(R, size, state, back, pen, batch, t_from, t_to, best)
        if over_price is not None and _ils.plan_price(size, rtype, state[1], args[3], pen) > 0:
            # the plan ends over the caps: a copy descends at a higher price (as PyVRP
            # repairs), which keeps it as the best when it then fits and costs less
            R_c, size_c = R.copy(), size.copy()
            back_c = backward_sums(problem, R_c)
            state_c = _ils.new_search(R_c, size_c, rtype, *args[:3], scale, exc, back_c)
            repaired = over_price.pen * over_price.repair
            best, _ = batch_of(R_c, size_c, state_c, back_c, repaired, 0, 0.0, 0.0, best)
        if best < before - 1e-7:
            if all_fit(problem, best_R, best_size, rtype):
                kept_R[:], kept_size[:] = best_R, best_size
                if improved_at < batch:  # the criteria count from the improving iteration
                    stop(done_before + iterations + improved_at, best)
            else:  # a kernel bug: never keep a plan a UAV cannot fly
                log.error("route search produced a route over battery or storage; dropped")
                best_R[:], best_size[:], best = kept_R, kept_size, before
        iterations += batch
        if progress:
            shown = kernels.total_cost(
                best_R, best_size, R.shape[0], rtype, problem.dist, scale, exc
            ) - problem.price_of(best_size, rtype, scale)
            progress(SearchProgress(time.perf_counter() - start, shown, done_before + iterations))
        nominal = min(nominal * 2, params.batch_max)
        if over_price is not None:
            nominal = min(nominal, over_price.batch)
            over_price.adapt(_ils.plan_price(size, rtype, state[1], args[3], over_price.pen) > 0)
    return IlsRun(best, best_R, best_size, iterations)


def _next_batch(
    stop: StoppingCriterion,
    done_before: int,
    iterations: int,
    nominal: int,
    horizon: int,
    temp0: float,
) -> tuple[int, float, float]:
    """The next batch's iterations and its temperatures at its start and end. A batch ends
    where a counting criterion would stop, and not past the horizon (the temperature falls
    linearly inside a batch), so how the iterations are cut into batches does not change
    the search."""
    left = iterations_left(stop, done_before + iterations)
    batch = nominal if left is None else max(1, min(nominal, left))
    if iterations < horizon:
        batch = min(batch, horizon - iterations)
    t_from = temp0 * max(0.0, 1.0 - iterations / horizon)
    t_to = temp0 * max(0.0, 1.0 - (iterations + batch) / horizon)
    return batch, t_from, t_to


@dataclass
class OverPrice:
    """The price of being over the caps in a penalised search (as PyVRP's penalty
    manager keeps it): pen = [per MB over storage, per metre over battery], raised by
    `up` after a batch that ends over the caps and lowered by `down` after one that ends
    within them, inside [low, high] times its start, so that the search keeps crossing
    between plans over and within them."""

    pen: np.ndarray
    up: float = 1.3
    down: float = 0.9
    low: float = 0.01
    high: float = 1e3
    batch: int = 16  # the most iterations between two adaptations
    repair: float = 100.0  # a plan over the caps descends again at this many times the price
    start: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self.pen = np.ascontiguousarray(self.pen, dtype=float)
        self.start = self.pen.copy()

    @classmethod
    def for_problem(cls, problem: RoutingProblem, per_metre: float = 1.0) -> OverPrice:
        """per_metre per metre over the battery; a storage's share over as much as the
        same share of the battery (the first type's caps)."""
        first = problem.types[0]
        per_mb = per_metre * first.cap_len / max(first.cap_data, 1e-12)
        return cls(np.array([per_mb, per_metre]))

    def adapt(self, over: bool) -> None:
        factor = self.up if over else self.down
        self.pen[:] = np.clip(self.pen * factor, self.start * self.low, self.start * self.high)


def locked_report(progress: SearchReport | None) -> SearchReport | None:
    """One report for the runs on two threads: a report at a time, the best length of
    both and the iterations of both (each run reports its own running count)."""
    if progress is None:
        return None
    lock = threading.Lock()
    shown = [np.inf]
    counts: dict[int, int] = {}

    def report(p: SearchProgress) -> None:
        with lock:
            shown[0] = min(shown[0], p.best_length_m)
            counts[threading.get_ident()] = p.iterations
            progress(SearchProgress(p.elapsed_s, shown[0], sum(counts.values())))

    return report
