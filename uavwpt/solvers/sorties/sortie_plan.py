"""The pipeline's sortie step before the evaluation: the makespan objective's routes
(`shape_sorties`). After it the planner puts every route on an airframe
(`schedule.schedule_routes`) and the plan's assembly writes that schedule out
(`schedule_out`)."""

from __future__ import annotations

import time

import numpy as np

from ...schema.reasons import REASONS, Reason
from ..allocation import Allocation
from ..layout import Layout
from ..routing.problem import RoutingProblem, RoutingResult
from .assign import Sequences
from .makespan import drop_for_limit, shorten_makespan
from .sortie_costs import SortieCosts
from .sortie_params import DEFAULT_SORTIE, SortieParams

__all__ = ["shape_sorties"]


def shape_sorties(
    layout: Layout,
    problem: RoutingProblem,
    allocs: list[Allocation],
    nodes: np.ndarray,
    result: RoutingResult,
    deadline: float,
    hover_priority: np.ndarray,
    params: SortieParams = DEFAULT_SORTIE,
) -> list[Sequences] | None:
    """The makespan objective: result's routes (and types) replaced by the makespan
    search's (on params.search_share of the time left, every search with params), hover
    points it leaves out for makespan_limit_s joining result.unrouted; returns each
    type's airframes' sorties (indices into result.routes). None for the energy
    objective (the routes as routing gave them)."""
    opts = layout.options
    if opts.objective != "makespan" or not result.routes:
        return None
    costs = SortieCosts.of(problem, layout, allocs, nodes)
    now = time.perf_counter()
    types = result.route_types or [0] * len(result.routes)
    plan = shorten_makespan(
        costs,
        result.routes,
        types,
        now + max(0.05, (deadline - now) * params.search_share),
        tolerance_pct=opts.makespan_tolerance_pct,
        params=params,
    )
    if opts.makespan_limit_s is not None:
        plan, dropped = drop_for_limit(
            plan, costs, opts.makespan_limit_s, np.r_[0, hover_priority[nodes]], params
        )
        reason = Reason("makespan_limit", REASONS["makespan_limit"])
        result.unrouted += [(u, reason) for u in dropped]
    result.routes, result.route_types = plan.routes, plan.types
    return plan.frames
