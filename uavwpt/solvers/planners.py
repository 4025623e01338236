"""The route planners (P2) in one table: what each supports, and how it routes. The
pipeline, the service's mode choice and the CLI read it instead of matching names."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

import numpy as np

from ..schema.errors import FieldError
from ..schema.params import Params
from ..units import j_to_wh
from .evaluate import energy_of_length_j
from .layout import Layout
from .progress import SearchProgress, SearchReport, StageReport
from .routing.heuristic import solve_heuristic
from .routing.nn2opt import solve_nn2opt
from .routing.problem import RoutingProblem, RoutingResult

if TYPE_CHECKING:  # types only: the runtimes load when a planner needs them
    from .agentic.backends import Backend
    from .slm.runtime import SlmRuntime


class NoPlanner(ValueError):
    """A method no planner plans this layout with: unknown, one that plans one UAV type
    asked of a fleet, or one whose runtime is not loaded (`msg` says which)."""

    code = "invalid_layout"

    def __init__(self, msg: str) -> None:
        self.msg = msg
        super().__init__(f"method: {msg}")

    @property
    def errors(self) -> list[FieldError]:
        """The request's field it is about: `method`."""
        return [FieldError(loc="method", msg=self.msg)]


@dataclass
class RouteTask:
    """What a planner routes: the problem, the layout it came from, the deadline left, the
    hover energy of each hover point (for progress in Wh), and the runtimes it may need."""

    problem: RoutingProblem
    layout: Layout
    time_limit_s: float
    hover_energy_j: np.ndarray
    progress: StageReport | None = None
    slm: SlmRuntime | None = None  # an SLM runtime (`registry.default_runtime`)
    llm: Backend | None = None  # an LLM backend for quality mode
    info: dict = field(default_factory=dict)  # what the planner reports (model, agentic)


@dataclass(frozen=True)
class Planner:
    name: str
    what: str
    fleets: bool  # plans several UAV types and depots
    time_limit: bool  # stops by the time limit (else it ends when it is done)
    progress: bool  # reports the search's progress
    needs: Literal["slm", "llm"] | None  # a runtime the caller loads
    route: Callable[[RouteTask], RoutingResult]


def search_reporter(
    progress: StageReport, stage: str, hover_energy_j: np.ndarray, layout: Layout
) -> SearchReport:
    """A route search's progress as a stage event, with the best plan's energy."""
    params = Params(uav=layout.fleet[0].params.uav, channel=layout.channel)  # the reference

    def report(p: SearchProgress) -> None:
        energy = energy_of_length_j(p.best_length_m, hover_energy_j, params)
        progress(
            stage,
            {
                "elapsed_s": round(p.elapsed_s, 3),
                "iteration": p.iterations,
                "best_length_m": round(p.best_length_m, 3),
                "best_energy_wh": round(j_to_wh(energy), 6),
            },
        )

    return report


def _reporter(task: RouteTask, stage: str = "route") -> SearchReport | None:
    if task.progress is None:
        return None
    return search_reporter(task.progress, stage, task.hover_energy_j, task.layout)


def _heuristic(task: RouteTask) -> RoutingResult:
    return solve_heuristic(
        task.problem,
        time_limit_s=task.time_limit_s,
        seed=task.layout.options.seed,
        progress=_reporter(task),
    )


def _nn2opt(task: RouteTask) -> RoutingResult:
    return solve_nn2opt(task.problem)


def _slm(task: RouteTask) -> RoutingResult:
    from .slm.solve import solve_slm

    if task.slm is None:
        raise NoPlanner(
            "no SLM model is loaded (the model registry did not load or names no default)"
        )
    result, info = solve_slm(
        task.problem,
        task.slm,
        time_limit_s=task.time_limit_s,
        seed=task.layout.options.seed,
        progress=_reporter(task),
        altitude_m=task.layout.params.uav.altitude_m,
    )
    task.info.update(info)
    return result


def _agentic(task: RouteTask) -> RoutingResult:
    """Quality mode: the fast plan (the heuristic to convergence, at most half the budget)
    is the loop's start, so the result is never worse than fast mode's."""
    from .agentic.loop import AgenticConfig, solve_agentic

    t0 = time.perf_counter()
    opts = task.layout.options
    start = solve_heuristic(task.problem, time_limit_s=0.5 * task.time_limit_s, seed=opts.seed)
    cfg = AgenticConfig(
        config=opts.agentic_config,
        seed=opts.seed,
        time_limit_s=max(0.05, task.time_limit_s - (time.perf_counter() - t0)),
    )
    routed = sorted(i for r in start.routes for i in r)
    if not routed:
        return start
    res = solve_agentic(
        task.problem,
        task.layout.params.uav.flight_j_per_m,
        cfg,
        task.llm,
        start.routes,
        _reporter(task, "agentic"),
    )
    routes = res.routes
    if sorted(i for r in routes for i in r) != routed:  # never trade coverage for length
        routes = start.routes
    task.info["agentic"] = {
        "config": cfg.config,
        "backend": res.backend,
        "degraded": res.degraded,
        "rounds": res.rounds,
        "llm_calls": res.llm_calls,
        "llm_tokens": res.llm_tokens,
        "tool_calls": res.tool_calls,
        "start_length_m": round(res.start_length_m, 3),
    }
    why = res.stopped_by if start.stopped_by == "converged" else start.stopped_by
    return RoutingResult(routes, start.unrouted, res.rounds, [], why, "agentic")


PLANNERS: dict[str, Planner] = {
    p.name: p
    for p in [
        Planner(
            "heuristic",
            "savings and sweep starts, then the iterated local search until it "
            "converges (fast mode's planner)",
            fleets=True,
            time_limit=True,
            progress=True,
            needs=None,
            route=_heuristic,
        ),
        Planner(
            "nn2opt",
            "nearest neighbour, then 2-opt: the paper's baseline",
            fleets=False,
            time_limit=False,
            progress=False,
            needs=None,
            route=_nn2opt,
        ),
        Planner(
            "slm",
            "the small transformer's routes (ONNX), polished by the local search",
            fleets=False,
            time_limit=True,
            progress=True,
            needs="slm",
            route=_slm,
        ),
        Planner(
            "agentic",
            "quality mode: the fast plan, then the Initializer / Actor / Critic / "
            "Reflector loop with its tools",
            fleets=False,
            time_limit=True,
            progress=True,
            needs="llm",
            route=_agentic,
        ),
    ]
}
DEFAULT_PLANNER = "heuristic"
FLEET_PLANNER = "heuristic"  # plans fleets when the request names no method


def needs(method: str | None) -> str | None:
    """The runtime a method's planner needs ("slm", "llm"), None for none or unknown."""
    spec = PLANNERS.get(method or DEFAULT_PLANNER)
    return None if spec is None else spec.needs


def planner_for(method: str | None, fleet: bool, asked: bool) -> Planner:
    """The planner for a method (the default when None); a fleet gets FLEET_PLANNER
    unless the request itself asked for a planner that cannot plan fleets (NoPlanner)."""
    spec = PLANNERS.get(method or DEFAULT_PLANNER)
    if spec is None:
        raise NoPlanner(f"unknown method {method!r} (one of {', '.join(PLANNERS)})")
    if fleet and not spec.fleets:
        if asked:
            raise NoPlanner(
                f"method {spec.name!r} plans one UAV type at "
                "one depot; fleets (several types or depots) are planned "
                f"by {FLEET_PLANNER!r}",
            )
        spec = PLANNERS[FLEET_PLANNER]
    return spec
