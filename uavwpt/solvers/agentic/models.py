"""Typed inputs and outputs of the MCP tools and the agents."""

from __future__ import annotations

import threading
from collections import OrderedDict
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, Field, model_validator

from ...units import j_to_wh, wh_to_j
from ..costs import energy_of_metres
from ..routing.problem import RoutingProblem

KEPT_PROBLEMS = 8  # the instance and its regions' sub-instances of a loop or two
_PROBLEMS: OrderedDict[str, RoutingProblem] = OrderedDict()
_PROBLEMS_LOCK = threading.Lock()


class HoverPointIn(BaseModel):
    id: int = Field(ge=1, description="1..K; 0 is the depot")
    x: float
    y: float
    data_mb: float = Field(ge=0)
    energy_j: float = Field(ge=0, description="hover energy e_k (P1)")


class Instance(BaseModel):
    """P2 with the hover points fixed: what the routing tools work on."""

    depot: tuple[float, float]
    hover_points: list[HoverPointIn]
    battery_wh: float = Field(gt=0)
    storage_mb: float = Field(gt=0)
    flight_j_per_m: float = Field(gt=0)
    max_uavs: int | None = None
    bent_legs: list[tuple[int, int, Annotated[float, Field(ge=0)]]] | None = Field(
        None,
        description="[i, j, metres] for the legs no-fly zones bend (nodes: 0 the "
        "depot, 1..K the hover points; i < j, the leg is the same both "
        "ways); every other leg is straight",
    )

    legs_m: list[list[Annotated[float, Field(ge=0)]]] | None = Field(
        None,
        description="directed legs (in wind): legs_m[i][j] the leg i -> j in metres of "
        "still-air flight (its energy over flight_j_per_m), nodes 0 the depot, 1..K the "
        "hover points; instead of bent_legs",
    )

    @model_validator(mode="after")
    def _legs_known(self) -> Instance:
        n = len(self.hover_points) + 1
        if self.legs_m is not None and (
            len(self.legs_m) != n or any(len(row) != n for row in self.legs_m)
        ):
            raise ValueError(f"legs_m: give {n} rows of {n} legs")
        bad = [leg for leg in self.bent_legs or [] if not 0 <= leg[0] < leg[1] < n]
        if bad:
            raise ValueError(f"bent_legs: {bad[:3]}: give node pairs i < j below {n}")
        return self

    def problem(self) -> RoutingProblem:
        """The routing problem. The loop sends the same instance with every tool call (MCP
        is stateless), so the last few are kept by content: a call neither builds the
        distances again nor loses the neighbour lists the search keeps on the problem."""
        key = self.model_dump_json()
        with _PROBLEMS_LOCK:
            found = _PROBLEMS.get(key)
            if found is not None:
                _PROBLEMS.move_to_end(key)
                return found
        made = self._build()
        with _PROBLEMS_LOCK:
            _PROBLEMS[key] = made
            while len(_PROBLEMS) > KEPT_PROBLEMS:
                _PROBLEMS.popitem(last=False)
        return made

    def _build(self) -> RoutingProblem:
        pts = sorted(self.hover_points, key=lambda h: h.id)
        if [h.id for h in pts] != list(range(1, len(pts) + 1)):
            raise ValueError("hover point ids must be 1..K")
        return RoutingProblem.from_energy(
            np.array(self.depot, dtype=float),
            np.array([(h.x, h.y) for h in pts], dtype=float).reshape(-1, 2),
            np.array([h.data_mb for h in pts]),
            np.array([h.energy_j for h in pts]),
            self.storage_mb,
            wh_to_j(self.battery_wh),
            self.flight_j_per_m,
            self.max_uavs,
            dist=self._dist(),
        )

    def _dist(self) -> np.ndarray | None:
        """The straight legs (RoutingProblem's arithmetic) with the bent ones set, or the
        directed legs as given."""
        if self.legs_m is not None:
            return np.array(self.legs_m, dtype=float)
        if not self.bent_legs:
            return None
        pts = sorted(self.hover_points, key=lambda h: h.id)
        xy = np.array([self.depot, *[(h.x, h.y) for h in pts]], dtype=float)
        diff = xy[:, None, :] - xy[None, :, :]
        dist = np.sqrt((diff**2).sum(axis=2))
        i, j, m = (np.array(c) for c in zip(*self.bent_legs, strict=True))
        dist[i.astype(int), j.astype(int)] = dist[j.astype(int), i.astype(int)] = m
        return dist

    @classmethod
    def of(cls, problem: RoutingProblem, flight_j_per_m: float) -> Instance:
        return cls(
            depot=(float(problem.xy[0, 0]), float(problem.xy[0, 1])),
            hover_points=[
                HoverPointIn(
                    id=i,
                    x=float(problem.xy[i, 0]),
                    y=float(problem.xy[i, 1]),
                    data_mb=float(problem.demand[i]),
                    energy_j=float(energy_of_metres(problem.hover_m[i], flight_j_per_m)),
                )
                for i in range(1, problem.n_hovers + 1)
            ],
            battery_wh=j_to_wh(float(energy_of_metres(problem.cap_len, flight_j_per_m))),
            storage_mb=float(problem.cap_data),
            flight_j_per_m=flight_j_per_m,
            max_uavs=problem.max_routes,
            bent_legs=None if problem.directed else _bent(problem),
            legs_m=problem.dist.tolist() if problem.directed else None,
        )


def _bent(problem: RoutingProblem) -> list[tuple[int, int, float]] | None:
    """The legs that differ from the straight line (i < j), None with straight legs."""
    if not problem.bent:
        return None
    diff = problem.xy[:, None, :] - problem.xy[None, :, :]
    straight = np.sqrt((diff**2).sum(axis=2))
    i, j = np.nonzero(np.triu(problem.dist != straight, 1))
    return [(int(a), int(b), float(problem.dist[a, b])) for a, b in zip(i, j, strict=True)]


class RouteFigures(BaseModel):
    length_m: float
    energy_wh: float
    data_mb: float
    battery_used: float
    storage_used: float


class Evaluation(BaseModel):
    feasible: bool
    total_length_m: float
    total_energy_wh: float
    routes: list[RouteFigures]
    uncovered: list[int]
    duplicated: list[int]
    violations: list[str]
    crossings: int


class RoutesOut(BaseModel):
    routes: list[list[int]]
    total_length_m: float
    feasible: bool


class ClusterOut(BaseModel):
    hover_points: list[tuple[float, float]]
    labels: list[int]


class HoverTimes(BaseModel):
    charge_s: float
    collect_s: list[float]
    energy_j: float


# --- the agents' decisions


Move = Literal["relocate", "swap", "reverse", "split", "merge", "local_search"]


class Suggestion(BaseModel):
    """One targeted move for the next round; code applies it and re-checks."""

    move: Move
    route: int | None = None
    other_route: int | None = None
    node: int | None = None
    other_node: int | None = None
    i: int | None = None
    j: int | None = None
    why: str = ""


class Candidate(BaseModel):
    routes: list[list[int]]
    origin: str


class Score(BaseModel):
    coverage: float = Field(ge=0, le=1)
    closure: float = Field(ge=0, le=1)
    geometry: float = Field(ge=0, le=1, description="1 - crossings per route")
    balance: float = Field(ge=0, le=1)
    constraints: float = Field(ge=0, le=1)
    length_m: float
    feasible: bool


class Reflection(BaseModel):
    diagnosis: list[str]
    suggestions: list[Suggestion]
