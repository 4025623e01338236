"""The layout as the planning core takes it (`Layout`): checked values in the metres of one
frame, built from a parsed request by `prepare.layout_of`."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from datetime import datetime

import numpy as np

from ..schema.air import Wind as WindSpec
from ..schema.ids import Id
from ..schema.params import ChannelParams, Params
from ..schema.points import Located
from ..schema.zones import ZoneGeometry
from .airspace.frame_zones import Zone
from .airspace.legs import Obstacles, airspace_obstacles
from .geo.frame import LocalFrame
from .replanning.previous import PreviousPlan
from .wind.layout_air import Air

MAX_GEO_RADIUS_M = 500_000.0  # AEQD scale error (r / R)^2 / 6: 0.1% at 500 km
FAR_ZONE_M = 2 * MAX_GEO_RADIUS_M  # a zone's nearest vertex at most this far from it


@dataclass(frozen=True)
class FleetMember:
    """A UAV type as the solvers take it: its parameters, its depot (an index into
    Layout.depots_xy) and how many (None: as many as needed)."""

    name: str
    params: Params
    depot: int
    count: int | None


@dataclass(frozen=True)
class PlanOptions:
    """What a request asks of the planner rather than of the layout."""

    method: str | None  # None: the entry's default
    time_limit_s: float | None  # the whole plan's deadline; None: the entry's default
    seed: int
    agentic_config: str
    start_time: datetime | None  # take-off: the steps' clock times
    objective: str = "energy"  # energy | makespan (sorties)
    makespan_limit_s: float | None = None
    makespan_tolerance_pct: float = 0.0  # the energy phase's slack on the best makespan


@dataclass(frozen=True, eq=False)  # compared by identity: it holds arrays
class Layout:
    """The layout as the planning core takes it, alone: every point in metres of one frame
    (a lat/lon request projected onto its local AEQD frame, `geo.frame`), the fleet, the
    zones, the hover point spec, the planner's options and, for a re-plan, the plan being
    flown. Built by `prepare.layout_of`, which runs the checks these values need."""

    frame: LocalFrame | None  # None: a layout in metres without origin
    projected: bool  # the request is in lat/lon (its points projected onto `frame`)
    ids: list[Id]  # the IoTDs'
    xy: np.ndarray  # (n, 2) the IoTDs' positions
    data_mb: np.ndarray
    priority: np.ndarray
    depot_ids: list[Id]
    depots_xy: np.ndarray  # (depots, 2)
    fleet: list[FleetMember]
    design: int  # the fleet type hover points are chosen for
    params: Params  # the design type's (hover points are chosen for it)
    is_fleet: bool  # several types or depots
    given_fleet: bool  # `fleet`, not `uav` (errors name it)
    channel: ChannelParams
    hover_count: int | None  # K for LS-FCM; None: auto K (or explicit points)
    explicit_ids: list[Id]
    explicit_xy: np.ndarray  # (k, 2) the explicit hover points
    # explicit points with their IoTDs: each IoTD's point (-1: none); None: not given
    explicit_labels: np.ndarray | None
    options: PlanOptions
    margin_m: float  # airspace.margin_m
    zones: list[Zone]  # in the planning frame
    zone_polygons: list[ZoneGeometry]  # as given
    flown_zones: list[Zone]  # the zones of any type: one set of legs for the fleet
    previous: PreviousPlan | None = None  # a re-plan: the plan being flown, and its state
    # the wind and the types' power models; None: still air, constant power (docs/model.md)
    air: Air | None = None
    wind: WindSpec | None = None  # the request's wind, as given
    # the zones grown by the margin, built on first use and shared by `only`'s layouts
    _obstacles: dict[str, Obstacles | None] = field(default_factory=dict, compare=False, repr=False)

    def metres(self, points: Sequence[Located]) -> np.ndarray:
        """(n, 2) x, y of the points in the planning frame."""
        if not self.projected:
            return np.array([[p.x, p.y] for p in points], dtype=float).reshape(-1, 2)
        assert self.frame is not None
        x, y = self.frame.to_xy([p.lat for p in points], [p.lon for p in points])
        return np.column_stack([x, y]).reshape(-1, 2)

    def latlon(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """(lat, lon) of planning-frame points; None without a geographic frame."""
        if self.frame is None:
            return None
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        return self.frame.to_latlon(xy[:, 0], xy[:, 1])

    @property
    def n(self) -> int:
        return len(self.ids)

    @property
    def depot(self) -> np.ndarray:
        """The design type's depot."""
        return self.depots_xy[self.fleet[self.design].depot]

    def only(self, iotds: np.ndarray, hover_count: int | None = None) -> Layout:
        """The same layout with only these IoTDs (indices), no explicit hover points, and
        `hover_count` hover points (None: auto K): what a re-plan plans again."""
        idx = np.asarray(iotds, dtype=np.int64)
        return replace(
            self,
            ids=[self.ids[i] for i in idx.tolist()],
            xy=self.xy[idx],
            data_mb=self.data_mb[idx],
            priority=self.priority[idx],
            explicit_ids=[],
            explicit_xy=np.zeros((0, 2)),
            explicit_labels=None,
            hover_count=hover_count,
        )

    @property
    def obstacles(self) -> Obstacles | None:
        """The zones that apply to the fleet, grown by the margin (built once, on use)."""
        if not self.flown_zones:
            return None
        if "grown" not in self._obstacles:
            self._obstacles["grown"] = airspace_obstacles(
                [z.shape for z in self.flown_zones], self.margin_m
            )
        return self._obstacles["grown"]
