"""Quality mode at large K: the loop works on regions, a few neighbouring routes at a time,
as large-scale VRP solvers decompose a plan (route-based decomposition, POPMUSIC style).

A region is a seed route and the routes whose centres are nearest to it, up to a number
of hover points; its sub-problem is those hover points alone, with at most as many UAVs
as the region has routes, so a better sub-plan is a better whole plan (the other routes
do not change). The Reflector chooses the seed (`RegionQueue`), the Critic improves the
sub-plan with the core search and verifies it through the MCP tools on the sub-instance
only: a tool call costs what the region holds, not the whole plan.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..routing.problem import RoutingProblem

REGION_HOVER_POINTS = 150  # a region the core search converges on quickly (docs/measured.md)
DECOMPOSE_ABOVE = 300  # hover points: above this, rounds work on regions


@dataclass(frozen=True)
class Region:
    routes: tuple[int, ...]  # indices into the plan's routes, the seed first
    nodes: tuple[int, ...]  # their hover points (problem node indices), route by route

    def sub_problem(self, problem: RoutingProblem) -> RoutingProblem:
        """The region's hover points as nodes 1..S of a problem of their own."""
        idx = np.r_[0, np.asarray(self.nodes, dtype=np.int64)]
        return problem.sub(idx, len(self.routes))

    def sub_routes(self, routes: list[list[int]]) -> list[list[int]]:
        """The region's routes in the sub-problem's numbering."""
        local = {node: i + 1 for i, node in enumerate(self.nodes)}
        return [[local[n] for n in routes[r]] for r in self.routes]

    def merged(self, routes: list[list[int]], sub: list[list[int]]) -> list[list[int]]:
        """The plan with the region's routes replaced by sub (in the sub's numbering)."""
        back = [[self.nodes[i - 1] for i in r] for r in sub if r]
        mine = set(self.routes)
        return [r for i, r in enumerate(routes) if i not in mine] + back


def route_centres(problem: RoutingProblem, routes: list[list[int]]) -> np.ndarray:
    return np.array([problem.xy[r].mean(axis=0) if r else problem.xy[0] for r in routes])


def region_of(
    problem: RoutingProblem,
    routes: list[list[int]],
    seed: int,
    max_hover_points: int = REGION_HOVER_POINTS,
) -> Region:
    """The seed route and the routes of nearest centre while the region holds at most
    max_hover_points (always at least two routes when the plan has two)."""
    centres = route_centres(problem, routes)
    order = np.argsort(np.hypot(*(centres - centres[seed]).T), kind="stable")
    chosen: list[int] = []
    count = 0
    for r in order:
        size = len(routes[int(r)])
        if len(chosen) >= 2 and count + size > max_hover_points:
            break
        chosen.append(int(r))
        count += size
    nodes = tuple(n for r in chosen for n in routes[r])
    return Region(tuple(chosen), nodes)


@dataclass
class RegionQueue:
    """The Reflector's choice of where to work next: every route's region in turn, by the
    angle of its centre around the depot; after an improvement the changed routes' regions
    come first. Converged when every region was tried since the last improvement."""

    problem: RoutingProblem
    pending: list[tuple[int, ...]] = field(default_factory=list)  # routes, as keys, to try

    def key(self, route: list[int]) -> tuple[int, ...]:
        return tuple(route)

    def reset(self, routes: list[list[int]], first: list[list[int]] | None = None) -> None:
        centres = route_centres(self.problem, routes)
        rel = centres - self.problem.xy[0]
        order = np.argsort(np.arctan2(rel[:, 1], rel[:, 0]), kind="stable")
        keys = [self.key(routes[int(i)]) for i in order]
        if first:
            front = [self.key(r) for r in first if r]
            keys = front + [k for k in keys if k not in set(front)]
        self.pending = keys

    def next_seed(self, routes: list[list[int]]) -> int | None:
        """The index of the next seed route of `routes`, or None when all were tried."""
        index = {self.key(r): i for i, r in enumerate(routes)}
        while self.pending:
            k = self.pending.pop(0)
            if k in index:
                return index[k]
        return None
