"""The pipeline's two sortie steps: before the evaluation, the makespan objective's
routes (`shape_sorties`); after the plan is built, every route put on an airframe
(`schedule_plan`: the schedule found by `schedule.schedule_routes`, written into the plan
by `schedule_out.schedule_out`): its airframe and sortie, its timeline from when the
airframe takes off, the schedule per airframe and the summary's makespan."""

from __future__ import annotations

import time

import numpy as np

from ...schema.plan import Plan
from ...schema.reasons import REASONS, Reason
from ..allocation import Allocation
from ..layout import Layout
from ..routing.problem import RoutingProblem, RoutingResult
from .assign import Sequences
from .crew import Crew
from .makespan import drop_for_limit, shorten_makespan
from .schedule import InFlight, schedule_routes
from .schedule_out import schedule_out
from .sortie_costs import SortieCosts
from .sortie_params import DEFAULT_SORTIE, SortieParams

__all__ = ["InFlight", "schedule_plan", "shape_sorties"]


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


def schedule_plan(
    layout: Layout,
    out: Plan,
    frames: list[Sequences] | None = None,
    flying: list[InFlight | None] | None = None,
) -> None:
    """Every route of the built plan on an airframe of its type (`schedule_routes` over
    the routes' own durations: the best schedule found from `frames`, the makespan
    search's, and from list scheduling; in a re-plan, a type with its `flying` entry: the
    routes in flight kept on their airframes and the others after them), written into the
    plan (`schedule_out`): each route's airframe and sortie and its steps shifted to the
    mission's clock, `schedule`, summary.makespan_s, makespan_bound_s and packs_used; a
    makespan over makespan_limit_s or a sortie without a pack is a violation."""
    names = [m.name for m in layout.fleet]
    index = {name: t for t, name in enumerate(names)}
    schedule = schedule_routes(
        [index.get(r.uav_type, -1) for r in out.routes],
        [r.duration_s for r in out.routes],
        [Crew.of(m.params.uav) for m in layout.fleet],
        frames,
        flying,
    )
    opts = layout.options
    got = schedule_out(schedule, out.routes, names, opts.start_time, opts.makespan_limit_s)
    out.routes, out.schedule = got.routes, got.airframes
    s = out.summary
    s.makespan_s, s.makespan_bound_s = got.makespan_s, got.makespan_bound_s
    s.packs_used = got.packs_used
    s.violations += got.violations
    s.feasible = s.feasible and not s.violations
