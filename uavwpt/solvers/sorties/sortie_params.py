"""The sortie searches' tuning numbers: the schedule's local search, the held-makespan
search, the energy phase and its moves, and their shares of the time."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class SortieParams:
    """The sortie searches' tuning numbers (`uavwpt bench sorties`; what they give is in
    docs/measured.md). A held-search count of iterations is set at K=100 and scaled by
    100 / K above it (`HeldSearch.scaled`)."""

    # the schedule (`assign`)
    eps_s: float = 1e-6  # two landings this close count as the same
    max_work: int = 100_000  # with packs that bind: schedules tried x sorties, at most
    assign_rounds: int = 500  # rounds of the schedule's local search
    # the held-makespan search (`held`)
    penalty_s: float = 200.0  # per second of day over the cap, in J a second of flight costs
    penalty_mb: float = 1000.0  # per MB over storage, in J a second of flight costs
    penalty_m: float = 1000.0  # per metre over battery, in J a metre of flight costs
    ruin: tuple[int, int] = (5, 20)  # hover points taken out per iteration, fewest and most
    p_frame: float = 0.1  # iterations that first move a random sortie to another airframe
    p_sortie: float = 0.05  # iterations whose ruin is a whole random sortie
    threshold: float = 0.02  # acceptance over the current plan's cost, falling to 0 in a call
    step: float = 0.01  # the first cut of the cap below the makespan reached
    # with several UAV types, until a cut is first missed, the next cut after a cap
    # reached: step_growth times the last, at most max_step (the energy routes split the
    # work between the types by energy, not time: their first makespan is often far
    # above the least)
    step_growth: float = 2.0
    max_step: float = 0.16
    least_step: float = 0.001  # a cut below this: the makespan has converged
    tries: int = 1000  # iterations that try to reach a cap
    polish: int = 3000  # iterations that save energy at each cap reached
    hold: int = 3000  # iterations that save energy at the makespan reached
    spare: int = 4  # rows for new sorties, and airframes of an unlimited type, beyond today's
    # the makespan objective (`makespan`)
    search_share: float = 0.5  # of the time routing left: the makespan search's
    runs: int = 2  # held-makespan searches, one a solver thread
    held_share: float = 0.6  # of the time given: the makespan's search, when a tolerance follows
    relax: int = 10000  # held-search iterations per start within the tolerance
    starts: int = 3  # plans the last energy descent starts from
    descent_rounds: int = 3000  # rounds of the energy descent, at most
    polish_rounds: int = 50  # rounds of the schedule's local search after a move ...
    polish_frames: int = 20  # ... with packs that bind, only up to this many airframes
    # the energy descent's moves (`sortie_moves`, `energy_moves`)
    nearest: int = 3  # swap partners per hover point and airframe
    chain: tuple[int, ...] = (2, 3)  # the lengths of the chains moved whole
    gain_m: float = 1e-6  # the least shortening that counts

    def __post_init__(self) -> None:
        """Every number in its range (ValueError naming the first that is not): counts
        of at least 1 where a search needs one, shares in (0, 1], rates and tolerances
        at least 0, the cut's steps ordered."""
        at_least = {
            "max_work": 1,
            "assign_rounds": 0,
            "tries": 1,
            "polish": 1,
            "hold": 1,
            "spare": 1,
            "runs": 1,
            "relax": 1,
            "starts": 1,
            "descent_rounds": 0,
            "polish_rounds": 0,
            "polish_frames": 0,
            "nearest": 1,
        }
        for name, low in at_least.items():
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < low:
                raise ValueError(f"SortieParams.{name} must be an integer >= {low}, not {value!r}")
        for name in ("search_share", "held_share"):
            if not 0.0 < getattr(self, name) <= 1.0:
                raise ValueError(
                    f"SortieParams.{name} must be in (0, 1], not {getattr(self, name)!r}"
                )
        for name in ("p_frame", "p_sortie"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(
                    f"SortieParams.{name} must be in [0, 1], not {getattr(self, name)!r}"
                )
        for name in ("eps_s", "penalty_s", "penalty_mb", "penalty_m", "threshold", "gain_m"):
            if not 0.0 <= getattr(self, name) < math.inf:
                raise ValueError(f"SortieParams.{name} must be >= 0, not {getattr(self, name)!r}")
        if not 0.0 < self.least_step <= self.step <= self.max_step < 1.0:
            raise ValueError(
                "SortieParams: 0 < least_step <= step <= max_step < 1 (the cuts of the cap), "
                f"not {self.least_step!r}, {self.step!r}, {self.max_step!r}"
            )
        if not 1.0 <= self.step_growth < math.inf:
            raise ValueError(f"SortieParams.step_growth must be >= 1, not {self.step_growth!r}")
        lo, hi = self.ruin
        if not (isinstance(lo, int) and isinstance(hi, int) and 1 <= lo <= hi):
            raise ValueError(
                f"SortieParams.ruin must be two integers 1 <= fewest <= most, not {self.ruin!r}"
            )
        if not self.chain or any(not isinstance(n, int) or n < 1 for n in self.chain):
            raise ValueError(f"SortieParams.chain must be lengths >= 1, not {self.chain!r}")


DEFAULT_SORTIE = SortieParams()
