"""The layout as the planning core takes it (`Layout`), built from a parsed request by
`prepare.prepare`."""

from __future__ import annotations

import copy
import json
import threading
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass
from datetime import datetime

import numpy as np

from ..schema.errors import InvalidInput
from ..schema.params import Params, UavParams
from ..schema.request import ExplicitHoverPoint, Id, LayoutRequest, Located
from ..schema.zones import NoFlyZone, polygons_of, zone_list
from .airspace.frame_zones import Zone, project_zones
from .airspace.legs import Obstacles, airspace_obstacles
from .geo.frame import LocalFrame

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


class Layout:
    """The layout as the planning core takes it, alone: every point in metres of one frame
    (a lat/lon request projected onto its local AEQD frame, `geo.frame`), the fleet, the
    zones, the hover point spec and the planner's options. Built by `prepare.prepare`,
    which also runs the checks that need these numbers."""

    def __init__(self, req: LayoutRequest):
        depots = req.depot_list()
        # a re-plan keeps the frame of the plan being flown
        self.frame: LocalFrame | None = _previous_frame(req)
        if self.frame is None and req.geographic:
            lat = np.array([p.lat for p in [*depots, *req.iotds]], dtype=float)
            lon = np.array([p.lon for p in [*depots, *req.iotds]], dtype=float)
            self.frame = LocalFrame.centred_on(lat, lon)
        elif self.frame is None and req.origin is not None:
            self.frame = LocalFrame(req.origin.lat, req.origin.lon)
        self.projected = req.geographic
        self.ids: list[Id] = [d.id for d in req.iotds]
        self.xy = self.metres(req.iotds)
        self.data_mb = np.array([d.data_mb for d in req.iotds], dtype=float)
        self.priority = np.array([d.priority for d in req.iotds], dtype=np.int64)
        self.depot_ids: list[Id] = [d.id for d in depots]
        self.depots_xy = self.metres(depots)
        index = {d: i for i, d in enumerate(self.depot_ids)}
        self.fleet = [
            FleetMember(
                f.id,
                Params(uav=f.uav, channel=req.channel),
                0 if f.depot is None else index[f.depot],
                _route_cap(f.count, f.uav),
            )
            for f in req.fleet_list()
        ]
        self.design = req.design_index
        self.depot = self.depots_xy[self.fleet[self.design].depot]
        self.params = req.params  # the design type's (hover points are chosen for it)
        self.is_fleet = req.is_fleet
        self.given_fleet = req.fleet is not None  # `fleet`, not `uav` (errors name it)
        self.channel = req.channel
        self.hover_count = req.hover_points.count if req.hover_points else None
        pts = req.hover_points.points if req.hover_points and req.hover_points.points else []
        self.explicit_ids: list[Id] = [p.id for p in pts]
        self.explicit_xy = self.metres(pts) if pts else np.zeros((0, 2))
        # explicit points with their IoTDs: each IoTD's point (-1: none); None: not given
        self.explicit_labels = _explicit_labels(pts, self.ids)
        self.options = PlanOptions(
            req.method,
            req.time_limit_s,
            req.seed,
            req.agentic_config,
            req.start_time,
            req.objective,
            req.makespan_limit_s,
            req.makespan_tolerance_pct,
        )
        if self.projected:
            far = float(np.hypot(*np.vstack([self.xy, self.depots_xy]).T).max())
            if far > MAX_GEO_RADIUS_M:
                raise InvalidInput.one(
                    "iotds",
                    f"the layout reaches {far / 1000:.0f} km "
                    f"from its centre; lat/lon layouts are planned on a "
                    f"local frame good to 0.1% within "
                    f"{MAX_GEO_RADIUS_M / 1000:.0f} km",
                )
        self.margin_m = req.airspace.margin_m
        self.zones = _zones_in_frame(req, self)
        self.zone_polygons = [z.polygon for z in zone_list(req.no_fly_zones)]  # as given
        altitudes = {m.params.uav.altitude_m for m in self.fleet}
        # the zones of any type: one set of legs for the fleet (see docs/airspace.md)
        self.flown_zones = [z for z in self.zones if any(z.applies_at(a) for a in altitudes)]
        _check_depots_clear(self)
        self._obstacles: Obstacles | None = None
        self.previous = req.previous  # a re-plan: the plan being flown (and its state)
        self.fleet_state = list(req.fleet_state or [])
        self.disruption_j = req.replan.disruption_j if req.replan else None
        self.previous_read: object | None = None  # prepare's replanning.PreviousPlan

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

    def only(self, iotds: np.ndarray) -> Layout:
        """The same layout with only these IoTDs (indices), no explicit hover points: what
        a re-plan plans again."""
        out = copy.copy(self)
        idx = np.asarray(iotds, dtype=np.int64)
        out.ids = [self.ids[i] for i in idx.tolist()]
        out.xy, out.data_mb, out.priority = self.xy[idx], self.data_mb[idx], self.priority[idx]
        out.explicit_ids, out.explicit_xy, out.explicit_labels = [], np.zeros((0, 2)), None
        out.hover_count = None
        return out

    @property
    def obstacles(self) -> Obstacles | None:
        """The zones that apply to the fleet, grown by the margin (built once, on use)."""
        if self._obstacles is None and self.flown_zones:
            self._obstacles = airspace_obstacles([z.shape for z in self.flown_zones], self.margin_m)
        return self._obstacles


def _previous_frame(req: LayoutRequest) -> LocalFrame | None:
    """A re-plan's frame: the previous plan's, which must be of the request's kind (its
    x, y are the ones the re-plan keeps); None when not a re-plan or a local frame."""
    prev = req.previous
    if prev is None:
        return None
    frame = prev.summary.frame
    loc, code = "previous_plan.summary.frame", "invalid_previous_plan"
    geographic = req.geographic or req.origin is not None
    if (frame.kind == "aeqd") != geographic:
        said = "lat/lon" if frame.kind == "aeqd" else "local metres"
        raise InvalidInput.one(
            loc,
            f"the previous plan is in {said}, the request is not: "
            "give the layout in the previous plan's kind",
            code,
        )
    if frame.kind == "local":
        return None
    assert frame.origin is not None and frame.origin.lat is not None
    if req.origin is not None and (req.origin.lat, req.origin.lon) != (
        frame.origin.lat,
        frame.origin.lon,
    ):
        raise InvalidInput.one(
            "origin",
            "another frame than the previous plan's origin "
            f"({frame.origin.lat}, {frame.origin.lon})",
            code,
        )
    assert frame.origin.lon is not None
    return LocalFrame(frame.origin.lat, frame.origin.lon)


def _route_cap(count: int | None, uav: UavParams) -> int | None:
    """The most routes of a type: its count, and its packs when they are not recharged
    (each sortie flies one)."""
    if uav.packs is None or uav.recharge_s is not None:
        return count
    return uav.packs if count is None else min(count, uav.packs)


def _explicit_labels(points: list[ExplicitHoverPoint], ids: list[Id]) -> np.ndarray | None:
    if not points or points[0].iotd_ids is None:
        return None
    index = {iid: i for i, iid in enumerate(ids)}
    labels = np.full(len(ids), -1, dtype=np.int64)
    for k, p in enumerate(points):
        for iid in p.iotd_ids or []:
            labels[index[iid]] = k
    return labels


def _zones_in_frame(req: LayoutRequest, layout: Layout) -> list[Zone]:
    """The request's zones in the planning frame, checked and projected. A service is sent
    the same zones again and again: the last few projections are kept, keyed by the zones
    as given and the frame, so that a repeated set is not projected again."""
    zones = zone_list(req.no_fly_zones)
    if not zones:
        return []
    frame = layout.frame
    key = (
        json.dumps([z.model_dump(mode="json") for z in zones]),
        layout.projected,
        None if frame is None else (frame.origin_lat, frame.origin_lon),
    )
    with _PROJECTED_LOCK:
        kept = _PROJECTED.get(key)
        if kept is not None:
            _PROJECTED.move_to_end(key)
            return list(kept)
    made = _project(zones, layout)
    with _PROJECTED_LOCK:
        _PROJECTED[key] = made
        while len(_PROJECTED) > KEPT_PROJECTIONS:
            _PROJECTED.popitem(last=False)
    return list(made)


KEPT_PROJECTIONS = 8  # zone sets; a Zone is immutable, so layouts share them
_PROJECTED: OrderedDict[tuple, list[Zone]] = OrderedDict()
_PROJECTED_LOCK = threading.Lock()


def _project(zones: list[NoFlyZone], layout: Layout) -> list[Zone]:
    """The zones in the planning frame; a lat/lon request's zones must be in [lon, lat]
    degrees, and within the reach of its frame."""
    if not layout.projected:
        return project_zones(
            zones, lambda x, y: (np.asarray(x, float), np.asarray(y, float)), False
        )
    assert layout.frame is not None
    frame = layout.frame
    for i, zone in enumerate(zones):
        ring_pts = [p for poly in polygons_of(zone.polygon) for r in poly for p in r]
        if any(not (-180 <= p[0] <= 180 and -90 <= p[1] <= 90) for p in ring_pts):
            raise InvalidInput.one(
                f"no_fly_zones.{i}.polygon",
                f"zone {zone.id!r}: the "
                "request is in lat/lon, so its zones are [lon, lat] "
                "degrees; these positions are not",
                "invalid_zone",
            )
        near = frame.distance_m([p[1] for p in ring_pts], [p[0] for p in ring_pts]).min()
        if near > FAR_ZONE_M:
            raise InvalidInput.one(
                f"no_fly_zones.{i}.polygon",
                f"zone {zone.id!r} lies "
                f"{near / 1000:.0f} km from the layout's centre; zones "
                f"must come within {FAR_ZONE_M / 1000:.0f} km of it "
                "(leave out the far ones)",
                "invalid_zone",
            )
    return project_zones(zones, lambda lon, lat: frame.to_xy(lat, lon), True)


def _check_depots_clear(layout: Layout) -> None:
    """No depot within a zone the fleet avoids, with the margin (the legs keep the margin
    and a little: DELTA_M)."""
    import shapely

    from .airspace.legs import DELTA_M

    for d, xy in enumerate(layout.depots_xy):
        for z in layout.flown_zones:
            gap = float(shapely.distance(shapely.points(xy), z.shape))
            if gap <= layout.margin_m + 2 * DELTA_M:
                where = "inside" if gap == 0 else f"{gap:.3f} m from"
                raise InvalidInput.one(
                    z.loc,
                    f"depot {layout.depot_ids[d]!r} is {where} zone "
                    f"{z.id!r}; routes start and end there, so it must "
                    f"lie outside it and airspace.margin_m "
                    f"({layout.margin_m:g} m) away",
                    "depot_in_no_fly_zone",
                )
