"""The four agents. Each takes and returns pydantic models; each decision goes through the
back end (an LLM, or the offline algorithm that is also its fallback)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import BaseModel, Field

from ..routing.construction import savings
from ..routing.flyable import split_unroutable
from ..routing.heuristic import sweep
from ..routing.perturb import ruin_recreate_descend
from ..routing.problem import RoutingProblem
from . import moves
from .backends import Backend
from .models import Candidate, Evaluation, Reflection, Score, Suggestion


class InitializerOut(BaseModel):
    construction: Literal["savings", "sweep"] = "savings"
    n_routes: int | None = Field(None, ge=1, description="for sweep: how many routes")
    sweeps: int = Field(
        8,
        ge=0,
        le=32,
        description="sweep partitions at evenly spread start angles, besides the main construction",
    )


class ActorOut(BaseModel):
    """Moves to apply to the best plan, one list per candidate."""

    candidates: list[list[Suggestion]] = Field(default_factory=list, max_length=8)


class Initializer:
    def __init__(self, backend: Backend) -> None:
        self.backend = backend

    def __call__(
        self, problem: RoutingProblem, suggestions: list[Suggestion]
    ) -> list[list[list[int]]]:
        """Feasible initial partitions: the chosen construction first, then sweeps."""
        nodes, _ = split_unroutable(problem)
        prompt = {
            "hover_points": problem.n_hovers,
            "storage_mb": problem.cap_data,
            "total_data_mb": float(problem.demand.sum()),
            "suggestions": [s.model_dump() for s in suggestions],
        }
        out = self.backend.decide("Initializer", prompt, InitializerOut, InitializerOut())
        bound = (
            max(1, int(np.ceil(problem.demand[nodes].sum() / problem.cap_data - 1e-9)))
            if np.isfinite(problem.cap_data)
            else 1
        )
        first = (
            sweep(problem, nodes, out.n_routes or bound)
            if out.construction == "sweep"
            else savings(problem, nodes)
        )
        plans = [first]
        for i in range(out.sweeps):
            for m in (bound, bound + 1):
                plans.append(sweep(problem, nodes, m, 2 * np.pi * i / max(out.sweeps, 1)))
        return plans


class Actor:
    """Several candidates per round; the temperature sets how much each one changes."""

    def __init__(self, backend: Backend, temperature: float = 0.7, candidates: int = 4) -> None:
        self.backend, self.temperature, self.n = backend, temperature, candidates

    def __call__(
        self,
        problem: RoutingProblem,
        best: list[list[int]],
        rng: np.random.Generator,
        suggestions: list[Suggestion],
    ) -> list[Candidate]:
        n = problem.n_hovers
        offline = []
        for c in range(self.n):
            frac = min(0.6, max(0.02, rng.exponential(0.2 * self.temperature)))
            routes = ruin_recreate_descend(
                problem, best, max(2, int(frac * n)), int(rng.integers(2**31))
            )
            if routes is not None:
                offline.append(Candidate(routes=routes, origin=f"actor sample {c}"))
        prompt = {
            "routes": best,
            "temperature": self.temperature,
            "suggestions": [s.model_dump() for s in suggestions],
        }
        out = self.backend.decide("Actor", prompt, ActorOut, ActorOut())
        llm = []
        for i, proposal in enumerate(out.candidates):
            routes = best
            for s in proposal:
                routes = moves.apply(problem, routes, s) or routes
            llm.append(Candidate(routes=routes, origin=f"actor proposal {i}"))
        return llm + offline


def critic_score(ev: Evaluation, k: int) -> Score:
    """The Critic's scores of a plan, each in [0, 1]; plans are compared by feasibility,
    then length (the loop's rule), the parts explain the comparison to the agents."""
    coverage = 1 - len(ev.uncovered) / max(k, 1)
    closure = 1.0  # routes are closed at the depot by construction of the representation
    geometry = 1 / (1 + ev.crossings / max(1, len(ev.routes)))
    used = [r.battery_used for r in ev.routes] or [0.0]
    balance = 1 - min(1.0, float(np.std(used)))
    constraints = 1 / (1 + len(ev.violations))
    parts = {
        "coverage": coverage,
        "closure": closure,
        "geometry": geometry,
        "balance": balance,
        "constraints": constraints,
    }
    return Score(**parts, length_m=ev.total_length_m, feasible=ev.feasible)


class Reflector:
    def __init__(self, backend: Backend) -> None:
        self.backend = backend

    def __call__(
        self, problem: RoutingProblem, best: list[list[int]], ev: Evaluation
    ) -> Reflection:
        return self.backend.decide(
            "Reflector",
            {"routes": best, "evaluation": ev.model_dump()},
            Reflection,
            diagnose(problem, best, ev),
        )


def diagnose(problem: RoutingProblem, routes: list[list[int]], ev: Evaluation) -> Reflection:
    """Rules: uncovered hover points, violations, crossings, imbalance -> targeted moves."""
    notes, out = [], []
    for node in ev.uncovered[:3]:
        target = (
            int(np.argmin([r.storage_used + r.battery_used for r in ev.routes])) if ev.routes else 0
        )
        notes.append(f"hover point {node} is not covered")
        out.append(
            Suggestion(
                move="relocate",
                node=node,
                other_route=target,
                why="cover it in the least loaded route",
            )
        )
    for r, fig in enumerate(ev.routes):
        if fig.battery_used > 1 or fig.storage_used > 1:
            notes.append(f"route {r} breaks its battery or storage")
            out.append(Suggestion(move="split", route=r, why="over capacity"))
    if ev.crossings:
        notes.append(f"{ev.crossings} crossing segments")
        out.append(Suggestion(move="local_search", why="uncross with 2-opt"))
    used = [f.battery_used for f in ev.routes]
    if len(used) >= 2 and max(used) - min(used) > 0.25:
        hi, lo = int(np.argmax(used)), int(np.argmin(used))
        route = routes[hi]
        if route:
            far = max(route, key=lambda n: problem.dist[0, n])
            notes.append(f"routes {hi} and {lo} are unbalanced")
            out.append(
                Suggestion(move="relocate", node=far, other_route=lo, why="balance battery use")
            )
    if len(routes) >= 2:
        smallest = int(np.argmin([len(r) for r in routes]))
        other = int(np.argsort([len(r) for r in routes])[1])
        out.append(
            Suggestion(move="merge", route=other, other_route=smallest, why="try one UAV fewer")
        )
    if not notes:
        notes.append("no violation, no crossing, balanced")
    return Reflection(diagnosis=notes, suggestions=out)
