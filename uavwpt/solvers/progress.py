"""Progress of long work, one shape for every planner."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class SearchProgress:
    """Where a route search stands: the heuristic's ILS or the agentic loop."""

    elapsed_s: float
    best_length_m: float
    iterations: int  # ILS iterations, or rounds of the agentic loop


SearchReport = Callable[[SearchProgress], None]
StageReport = Callable[[str, dict], None]  # the pipeline's stages: (stage, details)
