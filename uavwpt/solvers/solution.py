"""What a planner or the re-planner found, before it is a plan: `assemble.to_plan` builds the
one Plan from it."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..schema.plan import Changes, Solver
from ..schema.reasons import Reason
from ..schema.request import Id
from .airspace.legs import Legs
from .evaluate import PlanEvaluation
from .hover_points import HoverPoints
from .layout import Layout

if TYPE_CHECKING:
    from .sorties.schedule import Schedule


@dataclass(frozen=True)
class Vehicle:
    """A re-plan's route as the vehicle flying it: its UAV id, whether it is in the air, the
    hover points it served before, and, for a route of the previous plan, when that plan
    had it land and when it was where it starts now (its end shift)."""

    uav: int
    flying: bool
    served_hover_point_ids: tuple[Id, ...]
    previous_end_s: float | None = None
    was_at_s: float = 0.0


@dataclass(frozen=True)
class ServedBefore:
    """A re-plan: the hover points served before it and their IoTDs' allocations, as the
    previous plan has them (its figures)."""

    hover_points: tuple[Any, ...]
    allocations: tuple[Any, ...]


@dataclass(frozen=True)
class Solution:
    """The hover points, the routes (hover point indices in visiting order) with their types,
    each IoTD's hover point (`labels`, -1: unassigned with its reason), the evaluation, and
    what the search says of itself. `iotds`: the layout whose IoTDs `labels` index (a
    re-plan's: the remaining work's). schedule: the routes on their airframes (sorties);
    vehicles and served_before and changes: a re-plan's."""

    iotds: Layout
    hover_points: HoverPoints
    labels: np.ndarray
    routes: tuple[tuple[int, ...], ...]
    route_types: tuple[int, ...]
    evaluation: PlanEvaluation
    unassigned: Mapping[int, Reason]
    left_with: Mapping[int, int]
    solver: Solver
    timings_ms: Mapping[str, float]
    legs: Legs | None
    started_s: float  # time.perf_counter() when planning began: the plan's total time
    schedule: Schedule | None = None
    vehicles: tuple[Vehicle, ...] | None = None
    served_before: ServedBefore | None = None
    changes: Changes | None = None
