"""The plan being flown, as the re-planner takes it: its routes by `uav` with their fleet
types, their steps' positions and times, its hover points and allocations, and each
started route's state now, in the planning frame. `checks.previous_plan` builds it from a
re-plan request, checked against the request's fleet and depots."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...schema.ids import Id

DEFAULT_DISRUPTION_SHARE = 0.01  # of the previous plan's mean route energy


@dataclass(frozen=True)
class PreviousStep:
    """A step of a previous route: its kind, its hover point (hover steps), where and
    when."""

    type: str  # start | hover | via | end
    hover_point_id: Id | None
    x: float
    y: float
    arrival_s: float
    departure_s: float


@dataclass(frozen=True)
class PreviousRoute:
    """A route of the plan being flown: its UAV, its fleet type (an index into
    Layout.fleet), its hover points and its steps."""

    uav: int
    type: int
    airframe: str | None
    hover_point_ids: tuple[Id, ...]
    served_hover_point_ids: tuple[Id, ...]  # served before that plan (it was a re-plan)
    steps: tuple[PreviousStep, ...]


@dataclass(frozen=True)
class PreviousHoverPoint:
    """A hover point of the plan being flown, with its figures as that plan gave them."""

    id: Id
    x: float
    y: float
    lat: float | None
    lon: float | None
    uav_type: str | None
    iotd_ids: tuple[Id, ...]
    data_mb: float
    charge_s: float
    collect_s: float
    energy_j: float
    served_before: bool


@dataclass(frozen=True)
class PreviousAllocation:
    """An IoTD's allocation in the plan being flown, as that plan gave it."""

    iotd_id: Id
    hover_point_id: Id
    x: float
    y: float
    lat: float | None
    lon: float | None
    charge_s: float
    collect_s: float
    harvested_j: float


@dataclass(frozen=True, eq=False)  # compared by identity: it holds an array
class RouteNow:
    """A started route's state: flying (at `xy` in the planning frame, with the charge and
    data on board), landed or lost, and the hover points it has served."""

    route: int  # the previous route's uav
    status: str  # flying | landed | lost
    xy: np.ndarray | None  # flying: where the UAV is
    battery_left_wh: float | None
    data_mb: float
    done: tuple[Id, ...]


@dataclass(frozen=True)
class PreviousPlan:
    """The plan being flown and its fleet state, read and checked once."""

    routes: dict[int, PreviousRoute]  # by uav, in the plan's order
    route_type: dict[int, int]  # uav -> its route's type (an index into Layout.fleet)
    hover_points: tuple[PreviousHoverPoint, ...]  # in the plan's order
    hover: dict[Id, PreviousHoverPoint]  # by id
    allocation: dict[Id, PreviousAllocation]  # by IoTD
    state: dict[int, RouteNow]  # uav -> its state (started routes)
    disruption_j: float
    disruption_default: bool


def default_disruption_j(route_energies_j: list[float]) -> float:
    """The default energy a change must save: a share of the mean energy of the previous
    routes with hover points (0 without any)."""
    if not route_energies_j:
        return 0.0
    return DEFAULT_DISRUPTION_SHARE * sum(route_energies_j) / len(route_energies_j)
