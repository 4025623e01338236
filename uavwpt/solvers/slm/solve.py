"""P2 with the SLM: decode (multi-start, x8 images), then the core's local search as a polish."""

from __future__ import annotations

import time

import numpy as np

from ..progress import SearchReport
from ..routing.flyable import split_unroutable
from ..routing.heuristic import solve_heuristic
from ..routing.problem import RoutingProblem, RoutingResult
from .runtime import SlmRuntime


def sub_problem(problem: RoutingProblem, nodes: list[int]) -> RoutingProblem:
    idx = np.r_[0, nodes]
    return problem.sub(idx, problem.max_routes)


def solve_slm(
    problem: RoutingProblem,
    runtime: SlmRuntime,
    time_limit_s: float = 0.1,
    seed: int = 0,
    starts: int = 16,
    augment: int = 8,
    progress: SearchReport | None = None,
    altitude_m: float = 20.0,
) -> tuple[RoutingResult, dict]:
    """The SLM's best decoded plan (features at the UAV's altitude_m), polished by the
    heuristic's local search for what is left of time_limit_s. Returns the result and
    inference figures; `start` says which start the returned plan grew from (slm, savings
    or a sweep) and `polished` whether it was the SLM's."""
    t0 = time.perf_counter()
    nodes, _ = split_unroutable(problem)
    initial = None
    info: dict = {"model": f"{runtime.name} v{runtime.version}"}
    if nodes:
        sub = sub_problem(problem, nodes)
        decoded = runtime.decode(sub, starts=starts, augment=augment, altitude_m=altitude_m)
        info.update(
            inference_ms=round(decoded.inference_ms, 3),
            decoded_length_m=round(decoded.length, 3),
            candidates=decoded.candidates,
            feasible_candidates=decoded.feasible_candidates,
        )
        if decoded.routes:
            initial = [[nodes[i - 1] for i in r] for r in decoded.routes]
    left = max(0.0, time_limit_s - (time.perf_counter() - t0))
    result = solve_heuristic(
        problem, time_limit_s=left, seed=seed, progress=progress, initial=initial
    )
    info["start"] = "slm" if result.start == "initial" else result.start  # which start won
    info["polished"] = result.start == "initial"
    return result, info
