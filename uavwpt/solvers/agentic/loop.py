"""The anytime loop: Initializer -> (Actor -> Critic -> Reflector) per round, to a budget.
It keeps the best plan the evaluator has verified and never returns worse than its start."""

from __future__ import annotations

import asyncio
import time
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from mcp import Client
from pydantic import BaseModel, Field

from ..progress import SearchProgress, SearchReport
from ..routing.problem import RoutingProblem
from ..routing.stop import FirstOf, MaxIterations, MaxRuntime, NoImprovement
from . import moves
from .agents import Actor, Initializer, Reflector, critic_score
from .backends import Backend, OfflineBackend
from .models import Candidate, Evaluation, Instance, Suggestion
from .regions import DECOMPOSE_ABOVE, REGION_HOVER_POINTS, RegionQueue, region_of
from .tools import build_server, evaluate_routes

ConfigName = Literal["A1", "A2", "A3", "A4", "A5", "A6"]
# which agents (and the local-search tool) each configuration of the paper uses
CONFIGS: dict[str, dict[str, bool]] = {
    "A1": {
        "initializer": False,
        "actor": True,
        "critic": False,
        "reflector": False,
        "local_search": False,
    },  # one agent refining its own proposal
    "A2": {
        "initializer": True,
        "actor": True,
        "critic": False,
        "reflector": False,
        "local_search": False,
    },
    "A3": {
        "initializer": True,
        "actor": True,
        "critic": True,
        "reflector": False,
        "local_search": False,
    },
    "A4": {
        "initializer": True,
        "actor": False,
        "critic": True,
        "reflector": True,
        "local_search": False,
    },
    "A5": {
        "initializer": True,
        "actor": True,
        "critic": True,
        "reflector": True,
        "local_search": False,
    },
    "A6": {
        "initializer": True,
        "actor": True,
        "critic": True,
        "reflector": True,
        "local_search": True,
    },
}


class AgenticConfig(BaseModel):
    config: ConfigName = "A6"
    rounds: int = Field(200, ge=1)
    stall_rounds: int = Field(
        20, ge=1, description="converged after this many rounds without a shorter plan"
    )
    time_limit_s: float = Field(10.0, gt=0, description="a cap on the clock")
    candidates: int = Field(4, ge=1, le=16)
    temperature: float = Field(0.7, ge=0, le=2)
    tool_time_s: float = Field(0.5, gt=0, description="local search per tool call")
    decompose_above: int = Field(
        DECOMPOSE_ABOVE,
        ge=1,
        description="above this many hover points (A6) rounds work on regions of a few routes",
    )
    region_hover_points: int = Field(
        REGION_HOVER_POINTS,
        ge=2,
        description="a region's first size (it doubles when every region was tried)",
    )
    seed: int = 0


@dataclass
class LoopResult:
    routes: list[list[int]]
    length_m: float
    start_length_m: float
    rounds: int
    history: list[dict] = field(default_factory=list)
    tool_calls: dict[str, int] = field(default_factory=dict)
    stopped_by: str = "converged"
    backend: str = "offline"
    degraded: bool = False
    llm_calls: int = 0
    llm_tokens: int = 0
    transcript: list[dict] = field(default_factory=list)


class Critic:
    """Scores candidates; constraints and (A6) local search through the MCP tools."""

    def __init__(
        self, client: Client | None, instance: Instance, local_search: bool, tool_time_s: float
    ) -> None:
        self.client, self.instance = client, instance
        self.local_search, self.tool_time_s = local_search, tool_time_s
        self.calls: dict[str, int] = {}
        self._sent = instance.model_dump()  # the instance as every tool call sends it

    def _payload(self, instance: Instance | None) -> dict:
        return self._sent if instance is None else instance.model_dump()

    async def _tool(self, name: str, args: dict) -> dict:
        assert self.client is not None
        self.calls[name] = self.calls.get(name, 0) + 1
        r = await self.client.call_tool(name, args)
        if r.is_error or r.structured_content is None:
            raise RuntimeError(f"tool {name} failed: {r.content}")
        return r.structured_content

    async def evaluate(
        self, routes: list[list[int]], instance: Instance | None = None
    ) -> Evaluation:
        """The plan's figures and violations (of the whole instance unless given one)."""
        if self.client is None:  # configurations without a Critic check in code directly
            return evaluate_routes(instance or self.instance, routes)
        data = await self._tool(
            "evaluate_plan", {"instance": self._payload(instance), "routes": routes}
        )
        return Evaluation.model_validate(data)

    async def improve(
        self,
        routes: list[list[int]],
        seed: int,
        instance: Instance | None = None,
        restarts: int = 0,
    ) -> list[list[int]]:
        if self.client is None or not self.local_search:
            return routes
        data = await self._tool(
            "improve_routes",
            {
                "instance": self._payload(instance),
                "routes": routes,
                "time_limit_s": self.tool_time_s,
                "seed": seed,
                "restarts": restarts,
            },
        )
        return data["routes"]


def _start_pool(
    problem: RoutingProblem,
    use: dict[str, bool],
    initializer: Initializer,
    suggestions: list[Suggestion],
    start: list[list[int]] | None,
    regions: bool,
) -> list[Candidate]:
    """The plans the loop may start from: the Initializer's (or one construction when it
    is off), and `start` last; with regions, `start` alone (the core's converged plan;
    whole-plan rounds would cost K)."""
    if regions:
        pool = []
    elif use["initializer"]:
        pool = [
            Candidate(routes=r, origin="initializer") for r in initializer(problem, suggestions)
        ]
    else:  # one agent alone: a single construction
        from ..routing.construction import savings
        from ..routing.flyable import split_unroutable

        pool = [
            Candidate(routes=savings(problem, split_unroutable(problem)[0]), origin="construction")
        ]
    if start:
        pool.append(Candidate(routes=start, origin="start plan"))
    return pool


async def _best_start(
    pool: list[Candidate], critic: Critic, rng: np.random.Generator, cfg: AgenticConfig, t0: float
) -> tuple[list[list[int]], Evaluation]:
    """The shortest feasible plan of the pool, each improved by the Critic first (`start`
    as given), within half the time limit; else the most covering (the last)."""
    best, best_ev = None, None
    for cand in pool:
        if time.monotonic() - t0 >= cfg.time_limit_s / 2:  # the cap only
            break
        routes = (
            cand.routes
            if cand.origin == "start plan"
            else await critic.improve(cand.routes, int(rng.integers(2**31)))
        )
        ev = await critic.evaluate(routes)
        cand = Candidate(routes=routes, origin=cand.origin)
        if ev.feasible and (best_ev is None or ev.total_length_m < best_ev.total_length_m):
            best, best_ev = cand.routes, ev
    if best is None or best_ev is None:  # nothing feasible: take the most covering
        best = pool[-1].routes
        best_ev = await critic.evaluate(best)
    return best, best_ev


async def _candidates(
    problem: RoutingProblem,
    best: list[list[int]],
    use: dict[str, bool],
    actor: Actor,
    suggestions: list[Suggestion],
    rng: np.random.Generator,
) -> list[Candidate]:
    """A round's candidates: the Actor's (when on), the Reflector's suggested moves applied
    to the best plan, else the best plan itself."""
    cands: list[Candidate] = []
    if use["actor"]:
        cands += await asyncio.to_thread(actor, problem, best, rng, suggestions)
    for s in suggestions:
        moved = moves.apply(problem, best, s)
        if moved is not None:
            cands.append(Candidate(routes=moved, origin=f"reflector {s.move}"))
    return cands or [Candidate(routes=best, origin="keep")]


async def _judge(
    cands: list[Candidate],
    critic: Critic,
    best: list[list[int]],
    best_ev: Evaluation,
    problem: RoutingProblem,
    rng: np.random.Generator,
    cfg: AgenticConfig,
    t0: float,
) -> tuple[list[list[int]], Evaluation, bool]:
    """The Critic improves and evaluates each candidate while time is left; the best
    feasible one shorter than the best plan replaces it. Returns (best, its evaluation,
    whether it improved)."""
    improved = False
    for c in cands:
        if time.monotonic() - t0 >= cfg.time_limit_s:
            break
        routes = await critic.improve(c.routes, int(rng.integers(2**31)))
        ev = await critic.evaluate(routes)
        if (
            critic_score(ev, problem.n_hovers).feasible
            and ev.total_length_m < best_ev.total_length_m - 1e-6
        ):
            best, best_ev, improved = routes, ev, True
    return best, best_ev, improved


async def run_loop(
    problem: RoutingProblem,
    flight_j_per_m: float,
    cfg: AgenticConfig,
    backend: Backend | None = None,
    start: list[list[int]] | None = None,
    progress: SearchReport | None = None,
) -> LoopResult:
    backend = backend or OfflineBackend()
    use = CONFIGS[cfg.config]
    t0 = time.monotonic()
    rng = np.random.default_rng(cfg.seed)
    instance = Instance.of(problem, flight_j_per_m)
    server = build_server()
    async with Client(server) as client:
        critic = Critic(
            client if use["critic"] else None, instance, use["local_search"], cfg.tool_time_s
        )
        initializer, actor = Initializer(backend), Actor(backend, cfg.temperature, cfg.candidates)
        reflector = Reflector(backend)
        suggestions: list[Suggestion] = []
        regions = (
            bool(start)
            and use["critic"]
            and use["local_search"]
            and problem.n_hovers > cfg.decompose_above
        )
        pool = _start_pool(problem, use, initializer, suggestions, start, regions)
        best, best_ev = await _best_start(pool, critic, rng, cfg, t0)
        start_len = best_ev.total_length_m
        history = [{"round": 0, "best_length_m": start_len, "elapsed_s": 0.0}]
        rounds = 0
        if regions:
            best, best_ev, rounds, why = await _region_rounds(
                problem, flight_j_per_m, critic, best, best_ev, cfg, t0, rng, progress, history
            )
            calls = dict(critic.calls)
            u = backend.usage
            return LoopResult(
                best,
                best_ev.total_length_m,
                start_len,
                rounds,
                history,
                calls,
                why,
                backend.name,
                u.degraded,
                u.calls,
                u.prompt_tokens + u.completion_tokens,
                u.transcript,
            )
        stop = FirstOf(
            MaxIterations(cfg.rounds),
            NoImprovement(cfg.stall_rounds),
            MaxRuntime(max(0.0, cfg.time_limit_s - (time.monotonic() - t0))),
        )
        while not stop(rounds, best_ev.total_length_m):
            rounds = rnd = rounds + 1
            cands = await _candidates(problem, best, use, actor, suggestions, rng)
            best, best_ev, improved = await _judge(
                cands, critic, best, best_ev, problem, rng, cfg, t0
            )
            if use["reflector"]:
                reflection = await asyncio.to_thread(reflector, problem, best, best_ev)
                suggestions = reflection.suggestions
            history.append(
                {
                    "round": rnd,
                    "best_length_m": best_ev.total_length_m,
                    "elapsed_s": round(time.monotonic() - t0, 3),
                    "improved": improved,
                }
            )
            if progress:
                progress(SearchProgress(time.monotonic() - t0, best_ev.total_length_m, rnd))
        calls = dict(critic.calls)
    u = backend.usage
    return LoopResult(
        best,
        best_ev.total_length_m,
        start_len,
        rounds,
        history,
        calls,
        stop.stopped_by() or "converged",
        backend.name,
        u.degraded,
        u.calls,
        u.prompt_tokens + u.completion_tokens,
        u.transcript,
    )


async def _region_rounds(
    problem: RoutingProblem,
    flight_j_per_m: float,
    critic: Critic,
    best: list[list[int]],
    best_ev: Evaluation,
    cfg: AgenticConfig,
    t0: float,
    rng: np.random.Generator,
    progress: SearchReport | None,
    history: list[dict],
) -> tuple[list[list[int]], Evaluation, int, str]:
    """Rounds on regions: the Reflector's queue picks a seed route, the Critic improves the
    region's sub-plan with the core search and verifies it on the sub-instance; a shorter
    verified sub-plan replaces the region's routes. Converged when every route's region
    was tried since the last improvement at the largest region size: when every region of
    one size was tried without a better plan, regions grow twice as large (up to the whole
    plan). The whole plan is verified once, at the end."""
    queue = RegionQueue(problem)
    queue.reset(best)
    size = cfg.region_hover_points
    start, start_ev = best, best_ev
    length = best_ev.total_length_m
    rounds, why = 0, "converged"
    while True:
        if time.monotonic() - t0 >= cfg.time_limit_s:
            why = "time_limit"
            break
        seed = queue.next_seed(best)
        if seed is None:
            if size >= problem.n_hovers:
                break
            size *= 2
            queue.reset(best)
            continue
        rounds += 1
        region = region_of(problem, best, seed, size)
        sub = region.sub_problem(problem)
        instance = Instance.of(sub, flight_j_per_m)
        current = region.sub_routes(best)
        before = sum(sub.route_length(r) for r in current)
        routes = await critic.improve(current, int(rng.integers(2**31)), instance, restarts=0)
        ev = await critic.evaluate(routes, instance)
        improved = ev.feasible and ev.total_length_m < before - 1e-6
        if improved:
            best = region.merged(best, routes)
            length += ev.total_length_m - before
            queue.reset(best, first=[[region.nodes[i - 1] for i in r] for r in routes if r])
        history.append(
            {
                "round": rounds,
                "best_length_m": length,
                "elapsed_s": round(time.monotonic() - t0, 3),
                "improved": improved,
                "region_routes": len(region.routes),
                "region_size": size,
            }
        )
        if progress:
            progress(SearchProgress(time.monotonic() - t0, length, rounds))
    final = await critic.evaluate(best)  # the whole plan, once
    if not final.feasible or final.total_length_m > start_ev.total_length_m + 1e-6:
        return start, start_ev, rounds, why  # never worse than the start
    return best, final, rounds, why


def solve_agentic(
    problem: RoutingProblem,
    flight_j_per_m: float,
    cfg: AgenticConfig,
    backend: Backend | None = None,
    start: list[list[int]] | None = None,
    progress: SearchReport | None = None,
) -> LoopResult:
    return asyncio.run(run_loop(problem, flight_j_per_m, cfg, backend, start, progress))
