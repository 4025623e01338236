"""The closed set of moves the Reflector may suggest, applied by code (and re-checked by
the Critic): relocate, swap, reverse a segment, split or merge routes, local search."""

from __future__ import annotations

import copy

from ..routing.problem import RoutingProblem
from .models import Suggestion


def apply(
    problem: RoutingProblem, routes: list[list[int]], s: Suggestion
) -> list[list[int]] | None:
    """The routes after the move, or None when the move does not apply (bad ids, an empty
    result). Capacities are not checked here: the Critic does that."""
    out = copy.deepcopy(routes)
    nr = len(out)

    def ok_route(r: int | None) -> bool:
        return r is not None and 0 <= r < nr

    where = {n: (r, i) for r, route in enumerate(out) for i, n in enumerate(route)}
    if s.move == "relocate":
        if s.node not in where or not ok_route(s.other_route):
            return None
        r, i = where[s.node]
        out[r].pop(i)
        dest = out[s.other_route]  # type: ignore[index]
        pos = min(
            max(s.i if s.i is not None else _best_position(problem, dest, s.node), 0), len(dest)
        )
        dest.insert(pos, s.node)
    elif s.move == "swap":
        if s.node not in where or s.other_node not in where or s.node == s.other_node:
            return None
        (ra, ia), (rb, ib) = where[s.node], where[s.other_node]
        out[ra][ia], out[rb][ib] = out[rb][ib], out[ra][ia]
    elif s.move == "reverse":
        if not ok_route(s.route) or s.i is None or s.j is None:
            return None
        route = out[s.route]  # type: ignore[index]
        i, j = sorted((s.i, s.j))
        if not (0 <= i < j < len(route)):
            return None
        route[i : j + 1] = route[i : j + 1][::-1]
    elif s.move == "split":
        if not ok_route(s.route) or len(out[s.route]) < 2:  # type: ignore[index]
            return None
        route = out[s.route]  # type: ignore[index]
        cut = s.i if s.i is not None and 0 < s.i < len(route) else len(route) // 2
        out[s.route] = route[:cut]  # type: ignore[index]
        out.append(route[cut:])
    elif s.move == "merge":
        if not ok_route(s.route) or not ok_route(s.other_route) or s.route == s.other_route:
            return None
        out[s.route] = out[s.route] + out[s.other_route]  # type: ignore[index]
        out.pop(s.other_route)  # type: ignore[arg-type]
    else:  # local_search is run by the Critic's tool, not here
        return None
    out = [r for r in out if r]
    return out or None


def _best_position(problem: RoutingProblem, route: list[int], node: int) -> int:
    d = problem.dist
    seq = [0, *route, 0]
    costs = [
        d[seq[p], node] + d[node, seq[p + 1]] - d[seq[p], seq[p + 1]] for p in range(len(seq) - 1)
    ]
    return int(min(range(len(costs)), key=costs.__getitem__))
