"""What a fleet can fly: hover points no UAV can serve alone, the UAV cap, and a last
check that every returned route is within battery and storage."""

from __future__ import annotations

import numpy as np

from ...schema.reasons import Reason, battery_reason
from .construction import cheapest_insertion
from .problem import RoutingProblem

Unrouted = list[tuple[int, Reason]]  # hover index and why it is in no route


def split_unroutable(problem: RoutingProblem) -> tuple[list[int], Unrouted]:
    """Hover points a UAV can serve alone, and the others with the reason."""
    fits = problem.alone_fits()
    ok, bad = [], []
    for i in range(1, problem.n_hovers + 1):
        if fits[i]:
            ok.append(i)
        elif problem.demand[i] > problem.cap_data:
            bad.append(
                (
                    i,
                    Reason(
                        "storage_exceeded_alone",
                        f"data {problem.demand[i]:.3f} MB exceeds the UAV storage "
                        f"{problem.cap_data:.3f} MB",
                    ),
                )
            )
        else:
            out_back = problem.dist[0, i] + problem.dist[i, 0]
            bad.append(
                (
                    i,
                    battery_reason(
                        "out-and-back flight alone needs more than one battery"
                        if out_back > problem.cap_len
                        else "out-and-back flight plus hover needs more than one battery",
                        out_back > problem.cap_len,
                    ),
                )
            )
    return ok, bad


def capacity_bound(problem: RoutingProblem, nodes: list[int]) -> int:
    """A lower bound on the UAVs these hover points need: data, and battery counting
    hover energy plus the out-and-back flight to the farthest of them."""
    idx = np.asarray(nodes, dtype=np.int64)
    by_data = problem.demand[idx].sum() / problem.cap_data
    by_energy = problem.hover_m[idx].sum() / problem.cap_len
    return max(1, int(np.ceil(max(by_data, by_energy) - 1e-9)))


def uav_limit_reason(problem: RoutingProblem, need: int) -> Reason:
    return Reason(
        "uav_limit",
        f"max_uavs={problem.max_routes} UAVs cannot carry every hover "
        f"point (storage and battery need at least {need}); this one found no room",
    )


def enforce_route_cap(
    problem: RoutingProblem, routes: list[list[int]], unrouted: Unrouted
) -> list[list[int]]:
    """At most max_routes routes: the lightest routes are dissolved into the others;
    what finds no room joins `unrouted` with the reason."""
    cap = problem.max_routes
    routes = [r for r in routes if r]
    if cap is None or len(routes) <= cap:
        return routes
    routes = sorted(
        routes, key=lambda r: problem.demand[np.asarray(r, dtype=np.int64)].sum(), reverse=True
    )
    need = capacity_bound(problem, [i for r in routes for i in r])
    while len(routes) > cap:
        victim = routes.pop()
        for c in cheapest_insertion(problem, routes, victim):
            unrouted.append((c, uav_limit_reason(problem, need)))
    return routes


def shed_until_fits(problem: RoutingProblem, route: list[int], t: int = 0) -> list[int]:
    """Take hover points out of `route` (the one whose removal saves the most first) until
    it is within type t's battery and storage; returns them."""
    depot, hover_m = problem.types[t].depot, problem.types[t].hover_m
    shed = []
    while route and not problem.route_fits(route, t):
        seq = [depot, *route, depot]
        saves = [
            problem.dist[seq[p - 1], seq[p]]
            + problem.dist[seq[p], seq[p + 1]]
            - problem.dist[seq[p - 1], seq[p + 1]]
            + hover_m[seq[p]]
            for p in range(1, len(seq) - 1)
        ]
        shed.append(route.pop(int(np.argmax(saves))))
    return shed


def make_flyable(
    problem: RoutingProblem, routes: list[list[int]], unrouted: Unrouted
) -> list[list[int]]:
    """Every route within battery and storage, whatever produced it. A route over either
    gives up hover points (the one whose removal saves the most first) until it fits;
    those are inserted elsewhere, on a new UAV while max_routes allows, or join
    `unrouted`. Routes that already fit are returned unchanged."""
    if all(problem.route_fits(r) for r in routes):
        return routes
    out = [list(r) for r in routes if problem.route_fits(r)]
    evicted: list[int] = []
    for route in (list(r) for r in routes if not problem.route_fits(r)):
        evicted += shed_until_fits(problem, route)
        if route:
            out.append(route)
    alone = problem.alone_fits()
    unrouted.extend(s for s in split_unroutable(problem)[1] if s[0] in evicted)
    left = cheapest_insertion(problem, out, [c for c in evicted if alone[c]])
    while left and (problem.max_routes is None or len(out) < problem.max_routes):
        out.append([])
        still = cheapest_insertion(problem, out, left)
        out = [r for r in out if r]
        if len(still) == len(left):  # a fresh UAV took none (rounding at the alone limit)
            break
        left = still
    need = capacity_bound(problem, [i for r in out for i in r] + left)
    unrouted.extend((c, uav_limit_reason(problem, need)) for c in left)
    return out


def prefer_priority(
    problem: RoutingProblem, routes: list[list[int]], unrouted: Unrouted, priority: np.ndarray
) -> list[list[int]]:
    """What the UAV limit leaves out, lowest priority first. priority: per node (index 0
    the depot). For each hover point left out for the limit, highest priority first:
    take routed hover points of lower priority out (lowest first, nearest first) until it
    fits; then put them back where they fit. The trade stands when what stays out is all of
    lower priority; `unrouted` is updated. Without differing priorities nothing changes."""
    capped = [c for c, why in unrouted if why.code == "uav_limit"]
    if not capped or np.ptp(priority[1:]) == 0:
        return routes
    out = set(capped)
    for c in sorted(capped, key=lambda c: -priority[c]):
        lower = sorted(
            (i for r in routes for i in r if priority[i] < priority[c]),
            key=lambda i: (priority[i], problem.dist[c, i]),
        )
        trial = [list(r) for r in routes]
        taken: list[int] = []
        for i in lower:
            next(r for r in trial if i in r).remove(i)
            taken.append(i)
            if not cheapest_insertion(problem, trial, [c]):
                still = cheapest_insertion(problem, trial, taken)
                routes = [r for r in trial if r]
                out = (out - {c}) | set(still)
                break
            # c did not fit yet: its insertion attempt changed nothing, take the next one
    need = capacity_bound(problem, [i for r in routes for i in r] + sorted(out))
    reason = uav_limit_reason(problem, need)
    kept = [(c, why) for c, why in unrouted if why.code != "uav_limit"]
    unrouted[:] = kept + [(c, reason) for c in sorted(out)]
    return routes
