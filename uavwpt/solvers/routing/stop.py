"""Stopping criteria of the route search, PyVRP style: small callables that combine.

A criterion is called after every batch of iterations with the iterations done so far and
the best length (and once more with the iteration that found a better plan); it answers
whether to stop. The search cuts its batches where a counting criterion would fire
(`iterations_left`). `reason` is what `summary.solver.stopped_by`
says when it fired. Only `MaxRuntime` reads the clock: a search stopped by the others
does the same work, and gives the same plan, on any machine.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import ClassVar, Protocol


class StoppingCriterion(Protocol):
    reason: ClassVar[str]

    def __call__(self, iterations: int, best_length: float) -> bool: ...


@dataclass
class MaxIterations:
    """Stop after this many iterations."""

    max_iterations: int
    reason: ClassVar[str] = "iterations"

    def __call__(self, iterations: int, best_length: float) -> bool:
        return iterations >= self.max_iterations

    def iterations_left(self, iterations: int) -> int:
        return self.max_iterations - iterations


@dataclass
class MaxRuntime:
    """Stop when this many seconds have passed since the criterion was made."""

    max_runtime_s: float
    reason: ClassVar[str] = "time_limit"
    started: float = field(default_factory=time.perf_counter)

    def __call__(self, iterations: int, best_length: float) -> bool:
        return self.elapsed_s() >= self.max_runtime_s

    def elapsed_s(self) -> float:
        return time.perf_counter() - self.started


@dataclass
class NoImprovement:
    """Stop after this many iterations without a shorter best plan (converged)."""

    max_iterations: int
    reason: ClassVar[str] = "converged"
    _best: float = field(default=float("inf"), repr=False)
    _since: int = field(default=0, repr=False)

    def __call__(self, iterations: int, best_length: float) -> bool:
        if best_length < self._best - 1e-7:
            self._best, self._since = best_length, iterations
        return iterations - self._since >= self.max_iterations

    def iterations_left(self, iterations: int) -> int:
        """Until it fires, if the best plan does not improve."""
        return self._since + self.max_iterations - iterations


class FirstOf:
    """Stop when any of the criteria does; `fired` is the one that did."""

    reason: ClassVar[str] = "first_of"

    def __init__(self, *criteria: StoppingCriterion) -> None:
        self.criteria = criteria
        self.fired: StoppingCriterion | None = None

    def __call__(self, iterations: int, best_length: float) -> bool:
        for c in self.criteria:  # every criterion sees every call (NoImprovement counts)
            if c(iterations, best_length) and self.fired is None:
                self.fired = c
        return self.fired is not None

    def stopped_by(self) -> str | None:
        if self.fired is None:
            return None
        return self.fired.stopped_by() if isinstance(self.fired, FirstOf) else self.fired.reason


def iterations_left(stop: StoppingCriterion, iterations: int) -> int | None:
    """After `iterations`, the fewest further ones after which a counting criterion in
    `stop` fires if the best plan does not improve (None: none counts). A search runs its
    batches no longer than this, so that it stops where the criterion says, not at the end
    of a longer batch."""
    if isinstance(stop, MaxIterations | NoImprovement):
        return stop.iterations_left(iterations)
    if isinstance(stop, FirstOf):
        found = [b for c in stop.criteria if (b := iterations_left(c, iterations)) is not None]
        return min(found) if found else None
    return None


def stopped_by(stop: StoppingCriterion) -> str:
    return (stop.stopped_by() or "none") if isinstance(stop, FirstOf) else stop.reason
