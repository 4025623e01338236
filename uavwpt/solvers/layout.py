"""The request body: a layout of IoTDs and a depot, with options. Validated once, here."""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from datetime import datetime
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import (
    AwareDatetime,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from .airspace.legs import Obstacles, airspace_obstacles
from .airspace.zones import (
    AirspaceOptions,
    NoFlyZone,
    Zone,
    ZoneFeatureCollection,
    features_as_zones,
    polygons_of,
    project_zones,
    zone_list,
)
from .geo.frame import LocalFrame
from .params import ChannelParams, Params, UavParams


def _integral(value: Any) -> Any:
    """JSON Schema's integer: 3 and 3.0 (not 3.5, "3" or true)."""
    if isinstance(value, float) and value.is_integer():
        return int(value)
    return value


# strict: true, "3" or 3.5 is an error, not an integer
Integer = Annotated[int, BeforeValidator(_integral), Field(strict=True)]
Id = int | Annotated[str, Field(max_length=200)]
MAX_BODY_BYTES = 8 * 1024 * 1024
Method = Literal["heuristic", "nn2opt", "slm", "agentic"]
Mode = Literal["fast", "quality", "auto"]
COORD_LIMIT_M = 1e7  # |x|, |y| at most 10 000 km: keeps squared distances finite
# strict: a number must be a JSON number ("12.5" or true is an error, not a coordinate)
Finite = Annotated[float, Field(ge=-COORD_LIMIT_M, le=COORD_LIMIT_M, allow_inf_nan=False,
                                strict=True)]
Latitude = Annotated[float, Field(ge=-90, le=90, allow_inf_nan=False, strict=True,
                                  description="WGS84 degrees")]
Longitude = Annotated[float, Field(ge=-180, le=180, allow_inf_nan=False, strict=True,
                                   description="WGS84 degrees")]
ERROR_SEPARATOR = "\n"  # between the request-level errors of one ValueError
MAX_DEPOTS = 100
MAX_GEO_RADIUS_M = 500_000.0  # AEQD scale error (r / R)^2 / 6: 0.1% at 500 km
FAR_ZONE_M = 2 * MAX_GEO_RADIUS_M  # a zone's nearest vertex at most this far from it
DEFAULT_DEPOT_ID = "depot"  # the id of the request's `depot`
DEFAULT_TYPE_ID = "default"  # the UAV type of the request's `uav`


class FieldError(BaseModel):
    loc: str
    msg: str


class InvalidLayout(ValueError):
    """Bad input: every offending field with its reason, and the error's stable code
    (`invalid_layout`, `too_many_iotds`, ...)."""

    def __init__(self, errors: list[FieldError], code: str = "invalid_layout"):
        self.errors = errors
        self.code = code
        super().__init__("; ".join(f"{e.loc}: {e.msg}" for e in errors))

    @classmethod
    def one(cls, loc: str, msg: str, code: str = "invalid_layout") -> InvalidLayout:
        return cls([FieldError(loc=loc, msg=msg)], code)


class Located(BaseModel):
    """A position: x, y in metres (a local frame), or lat, lon in WGS84 degrees."""

    model_config = ConfigDict(extra="forbid")
    x: Finite | None = Field(None, description="metres, with y (or give lat, lon)")
    y: Finite | None = None
    lat: Latitude | None = Field(None, description="WGS84 degrees, with lon (or give x, y)")
    lon: Longitude | None = None

    @model_validator(mode="after")
    def _one_kind(self) -> Located:
        metres = (self.x is not None, self.y is not None)
        geo = (self.lat is not None, self.lon is not None)
        if any(metres) and any(geo):
            raise ValueError("give x, y (metres) or lat, lon (degrees), not both")
        if any(metres) and not all(metres):
            raise ValueError("give both x and y")
        if any(geo) and not all(geo):
            raise ValueError("give both lat and lon")
        if not any(metres) and not any(geo):
            raise ValueError("give x, y (metres) or lat, lon (WGS84 degrees)")
        return self

    @property
    def geographic(self) -> bool:
        return self.lat is not None


class Point(Located):
    pass


class GeoOrigin(BaseModel):
    model_config = ConfigDict(extra="forbid")
    lat: Latitude
    lon: Longitude


class Depot(Located):
    id: Id


class FleetEntry(BaseModel):
    """`count` airframes of one UAV type, based at one depot, each flying one route."""

    model_config = ConfigDict(extra="forbid")
    id: Annotated[str, Field(min_length=1, max_length=100)] = Field(
        description="the type's name: routes[].uav_type")
    depot: Id | None = Field(None, description="a depot id (of `depots`, or 'depot' for "
                             "`depot`); may be left out when there is one depot")
    count: Integer = Field(ge=1, le=10_000, description="airframes of this type there")
    uav: UavParams = UavParams()


class Iotd(Located):
    id: Id
    data_mb: float = Field(ge=1e-6, le=1e6, allow_inf_nan=False, strict=True,
                           description="at least one byte")
    priority: Integer = Field(0, ge=-1_000_000, le=1_000_000,
                          description="higher first: when the UAVs cannot carry everything, "
                                      "the lowest-priority IoTDs are left out first")


class ExplicitHoverPoint(Located):
    id: Id
    iotd_ids: list[Id] | None = None


class HoverPointSpec(BaseModel):
    """Either a count K for LS-FCM, or explicit points (clustering is skipped)."""

    model_config = ConfigDict(extra="forbid")
    count: Integer | None = Field(None, ge=1, le=100_000)
    points: list[ExplicitHoverPoint] | None = Field(None, min_length=1)

    @model_validator(mode="after")
    def _one_of(self) -> HoverPointSpec:
        if (self.count is None) == (self.points is None):
            raise ValueError("give exactly one of 'count' or 'points'")
        return self


class LayoutRequest(BaseModel):
    """The body of POST /plan and the input of `uavwpt plan`."""

    model_config = ConfigDict(extra="forbid")
    depot: Point | None = Field(None, description="the depot (id 'depot'); default x=500, "
                                "y=500 when neither depot nor depots is given")
    depots: list[Depot] | None = Field(None, min_length=1, max_length=MAX_DEPOTS,
                                       description="depots with ids, next to or instead "
                                                   "of `depot`")
    origin: GeoOrigin | None = Field(None, description="metre requests: the (lat, lon) of "
                                     "(0, 0); the plan then carries lat, lon too")
    fleet: list[FleetEntry] | None = Field(None, min_length=1, max_length=100,
                                           description="UAV types by depot, instead of "
                                                       "`uav` and `max_uavs`")
    iotds: list[Iotd] = Field(min_length=1)
    hover_points: HoverPointSpec | None = None
    uav: UavParams = UavParams()
    channel: ChannelParams = ChannelParams()
    max_uavs: Integer | None = Field(None, ge=1, le=10_000)
    mode: Mode = "auto"
    method: Method | None = None
    time_limit_s: float | None = Field(None, ge=0.01, le=3600, allow_inf_nan=False, strict=True,
                                       description="the whole plan's deadline, s: choosing "
                                                   "hover points, P1 and routing together")
    seed: Integer = Field(0, ge=0, le=2**32 - 1)
    callback_url: Annotated[str, Field(max_length=2000, pattern=r"^https?://")] | None = Field(
        None, description="quality jobs: POST the job view here when it ends (signed; see "
                          "the README's callbacks section); a fast answer has none")
    start_time: AwareDatetime | None = Field(
        None, description="take-off time (RFC 3339, with its offset): every step of the "
                          "plan then carries arrival_time and departure_time")
    agentic_config: Literal["A1", "A2", "A3", "A4", "A5", "A6"] = Field(
        "A6", description="quality mode's agent configuration (the paper's A1..A6)")
    no_fly_zones: Annotated[list[NoFlyZone], BeforeValidator(
        features_as_zones, json_schema_input_type=list[NoFlyZone] | ZoneFeatureCollection)
    ] | None = Field(
        None, description="airspace no leg or hover point may enter (with airspace.margin_m): "
                          "a list of zones, or a GeoJSON FeatureCollection of Polygon / "
                          "MultiPolygon features (properties id, floor_m, ceiling_m)")
    airspace: AirspaceOptions = AirspaceOptions()

    @field_validator("start_time", mode="before")
    @classmethod
    def _rfc3339_text(cls, value: Any) -> Any:
        if value is not None and not isinstance(value, str | datetime):
            raise ValueError("give an RFC 3339 date-time string, e.g. 2026-12-14T08:00:00Z")
        return value

    @model_validator(mode="after")
    def _consistent(self) -> LayoutRequest:
        errors: list[str] = []
        dup = [i for i, c in Counter(d.id for d in self.iotds).items() if c > 1]
        if dup:
            errors.append(f"iotds: duplicate ids {dup[:5]}")
        hp = self.hover_points
        if hp is not None and hp.count is not None and hp.count > len(self.iotds):
            errors.append(f"hover_points.count: {hp.count} hover points for "
                          f"{len(self.iotds)} IoTDs")
        if hp is not None and hp.points is not None:
            if len(hp.points) > len(self.iotds):
                errors.append(f"hover_points.points: {len(hp.points)} hover points for "
                              f"{len(self.iotds)} IoTDs")
            errors.extend(_check_explicit(hp.points, {d.id for d in self.iotds}))
        errors += _check_places(self) + _check_fleet(self)
        if errors:
            raise ValueError(ERROR_SEPARATOR.join(errors))
        return self

    @property
    def geographic(self) -> bool:
        """Whether the points are in lat/lon (one kind per request)."""
        return self.iotds[0].geographic

    def depot_list(self) -> list[Depot]:
        """Every depot with its id: `depot` ('depot') first, then `depots`."""
        out = []
        if self.depot is not None or self.depots is None:
            d = self.depot or Point(x=500.0, y=500.0)
            out.append(Depot(id=DEFAULT_DEPOT_ID, x=d.x, y=d.y, lat=d.lat, lon=d.lon))
        return out + list(self.depots or [])

    def fleet_list(self) -> list[FleetEntry]:
        """The UAV types: `fleet`, or `uav` (count max_uavs) at the only depot."""
        if self.fleet is not None:
            return list(self.fleet)
        return [FleetEntry.model_construct(id=DEFAULT_TYPE_ID, depot=None,
                                           count=self.max_uavs, uav=self.uav)]

    @property
    def design_index(self) -> int:
        """The fleet type hover points are chosen for: the largest storage (the first of
        equals), so that a cluster is split only when no type could carry it."""
        fleet = self.fleet_list()
        return max(range(len(fleet)), key=lambda i: (fleet[i].uav.storage_mb, -i))

    @property
    def params(self) -> Params:
        """The model's parameters for the design type (the only one without `fleet`)."""
        return Params(uav=self.fleet_list()[self.design_index].uav, channel=self.channel)

    @property
    def is_fleet(self) -> bool:
        """Several types or depots."""
        return len(self.fleet_list()) > 1 or len(self.depot_list()) > 1


def _check_explicit(points: list[ExplicitHoverPoint], iotd_ids: set[Id]) -> list[str]:
    errors = []
    dup = [i for i, c in Counter(p.id for p in points).items() if c > 1]
    if dup:
        errors.append(f"hover_points.points: duplicate ids {dup[:5]}")
    given = [p for p in points if p.iotd_ids is not None]
    if given and len(given) != len(points):
        errors.append("hover_points.points: give iotd_ids for every point or for none")
    if given:
        seen = Counter(i for p in given for i in p.iotd_ids or [])
        unknown = [i for i in seen if i not in iotd_ids]
        twice = [i for i, c in seen.items() if c > 1]
        missing = [i for i in iotd_ids if i not in seen]
        if unknown:
            errors.append(f"hover_points.points.iotd_ids: unknown IoTDs {unknown[:5]}")
        if twice:
            errors.append(f"hover_points.points.iotd_ids: IoTDs assigned twice {twice[:5]}")
        if missing:
            errors.append(f"hover_points.points.iotd_ids: IoTDs not assigned {missing[:5]}")
    return errors


def _check_places(req: LayoutRequest) -> list[str]:
    """One coordinate kind per request; depot ids unique; origin only with metres."""
    places: list[tuple[str, Located]] = [("depot", req.depot)] if req.depot else []
    places += [(f"depots.{i}", d) for i, d in enumerate(req.depots or [])]
    places += [(f"iotds.{i}", d) for i, d in enumerate(req.iotds)]
    pts = req.hover_points.points if req.hover_points and req.hover_points.points else []
    places += [(f"hover_points.points.{i}", p) for i, p in enumerate(pts)]
    geo = [loc for loc, p in places if p.geographic]
    metres = [loc for loc, p in places if not p.geographic]
    errors = []
    if geo and metres:
        first, other = (metres, geo) if len(metres) <= len(geo) else (geo, metres)
        kind = "x/y" if first is metres else "lat/lon"
        errors.append(f"{first[0]}: mixed coordinate kinds, {', '.join(first[:3])} in {kind} "
                      f"but {', '.join(other[:3])} not (one kind per request)")
    if geo and req.origin is not None:
        errors.append("origin: only for requests in x/y metres (lat/lon requests are "
                      "projected about their own centre)")
    if geo and req.depot is None and req.depots is None:
        errors.append("depot: a lat/lon request must give its depot (or depots) in lat/lon")
    ids = [d.id for d in req.depots or []] + ([DEFAULT_DEPOT_ID] if req.depot else [])
    dup = [i for i, c in Counter(ids).items() if c > 1]
    if dup:
        errors.append(f"depots: duplicate ids {dup[:5]} ('depot' is the id of `depot`)")
    return errors


def _check_fleet(req: LayoutRequest) -> list[str]:
    """Fleet types named once, each at a known depot; fleet replaces uav and max_uavs."""
    depots = [d.id for d in req.depot_list()]
    if req.fleet is None:
        if len(depots) > 1:
            return ["fleet: with several depots, give the fleet (which UAVs are based where)"]
        return []
    errors = []
    for name in ("uav", "max_uavs"):
        if name in req.model_fields_set:
            errors.append(f"{name}: give either fleet or uav and max_uavs, not both")
    dup = [i for i, c in Counter(f.id for f in req.fleet).items() if c > 1]
    if dup:
        errors.append(f"fleet: duplicate type ids {dup[:5]}")
    for i, entry in enumerate(req.fleet):
        if entry.depot is None and len(depots) > 1:
            errors.append(f"fleet.{i}.depot: name one of the depots {depots[:10]}")
        elif entry.depot is not None and entry.depot not in depots:
            errors.append(f"fleet.{i}.depot: unknown depot {entry.depot!r} (depots: "
                          f"{depots[:10]})")
    if sum(f.count for f in req.fleet) > 10_000:
        errors.append("fleet: more than 10000 UAVs in all")
    return errors


def field_errors(loc: str, msg: str) -> list[FieldError]:
    """One validation error as field errors: the request-level checks ("body") say
    "field: what is wrong", one per line, and become one error per named field."""
    msg = msg.removeprefix("Value error, ")
    if loc != "body":
        return [FieldError(loc=loc, msg=msg)]
    out = []
    for part in msg.split(ERROR_SEPARATOR):
        field_loc, sep, rest = part.partition(": ")
        named = bool(sep) and " " not in field_loc
        out.append(FieldError(loc=field_loc if named else "body",
                              msg=rest if named else part))
    return out


def _errors_of(exc: ValidationError) -> list[FieldError]:
    out = []
    for e in exc.errors():
        out += field_errors(".".join(str(p) for p in e["loc"]) or "body", e["msg"])
    return out


def parse_layout(body: bytes | str | dict[str, Any],
                 max_bytes: int = MAX_BODY_BYTES) -> LayoutRequest:
    """Validate a request body; raise InvalidLayout naming every bad field."""
    if isinstance(body, bytes | str):
        size = len(body.encode() if isinstance(body, str) else body)
        if size > max_bytes:
            raise InvalidLayout.one("body", f"{size} bytes is over the limit of {max_bytes}")
        try:
            body = json.loads(body)
        except json.JSONDecodeError as exc:
            raise InvalidLayout.one("body", f"not JSON: {exc.msg} at char {exc.pos}") from None
    if not isinstance(body, dict):
        raise InvalidLayout.one("body", "expected a JSON object")
    try:
        return LayoutRequest.model_validate(body)
    except ValidationError as exc:
        raise InvalidLayout(_errors_of(exc)) from None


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


class Layout:
    """The layout as the planning core takes it, alone: every point in metres of one frame
    (a lat/lon request projected onto its local AEQD frame, `geo.frame`), the fleet, the
    zones, the hover point spec and the planner's options. Built by `prepare.prepare`,
    which also runs the checks that need these numbers."""

    def __init__(self, req: LayoutRequest):
        depots = req.depot_list()
        self.frame: LocalFrame | None = None
        if req.geographic:
            lat = np.array([p.lat for p in [*depots, *req.iotds]], dtype=float)
            lon = np.array([p.lon for p in [*depots, *req.iotds]], dtype=float)
            self.frame = LocalFrame.centred_on(lat, lon)
        elif req.origin is not None:
            self.frame = LocalFrame(req.origin.lat, req.origin.lon)
        self.projected = req.geographic
        self.ids: list[Id] = [d.id for d in req.iotds]
        self.xy = self.metres(req.iotds)
        self.data_mb = np.array([d.data_mb for d in req.iotds], dtype=float)
        self.priority = np.array([d.priority for d in req.iotds], dtype=np.int64)
        self.depot_ids: list[Id] = [d.id for d in depots]
        self.depots_xy = self.metres(depots)
        index = {d: i for i, d in enumerate(self.depot_ids)}
        self.fleet = [FleetMember(f.id, Params(uav=f.uav, channel=req.channel),
                                  0 if f.depot is None else index[f.depot], f.count)
                      for f in req.fleet_list()]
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
        self.options = PlanOptions(req.method, req.time_limit_s, req.seed, req.agentic_config,
                                   req.start_time)
        if self.projected:
            far = float(np.hypot(*np.vstack([self.xy, self.depots_xy]).T).max())
            if far > MAX_GEO_RADIUS_M:
                raise InvalidLayout.one("iotds", f"the layout reaches {far / 1000:.0f} km "
                                        f"from its centre; lat/lon layouts are planned on a "
                                        f"local frame good to 0.1% within "
                                        f"{MAX_GEO_RADIUS_M / 1000:.0f} km")
        self.margin_m = req.airspace.margin_m
        self.zones = _zones_in_frame(req, self)
        self.zone_polygons = [z.polygon for z in zone_list(req.no_fly_zones)]  # as given
        altitudes = {m.params.uav.altitude_m for m in self.fleet}
        # the zones of any type: one set of legs for the fleet (see docs/airspace.md)
        self.flown_zones = [z for z in self.zones if any(z.applies_at(a) for a in altitudes)]
        _check_depots_clear(self)
        self._obstacles: Obstacles | None = None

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
    def obstacles(self) -> Obstacles | None:
        """The zones that apply to the fleet, grown by the margin (built once, on use)."""
        if self._obstacles is None and self.flown_zones:
            self._obstacles = airspace_obstacles([z.shape for z in self.flown_zones],
                                                 self.margin_m)
        return self._obstacles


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
    """The request's zones in the planning frame; a lat/lon request's zones must be in
    [lon, lat] degrees, and within the reach of its frame."""
    zones = zone_list(req.no_fly_zones)
    if not zones:
        return []
    if not layout.projected:
        return project_zones(zones, lambda x, y: (np.asarray(x, float), np.asarray(y, float)),
                             False)
    assert layout.frame is not None
    frame = layout.frame
    for i, zone in enumerate(zones):
        ring_pts = [p for poly in polygons_of(zone.polygon) for r in poly for p in r]
        if any(not (-180 <= p[0] <= 180 and -90 <= p[1] <= 90) for p in ring_pts):
            raise InvalidLayout.one(f"no_fly_zones.{i}.polygon", f"zone {zone.id!r}: the "
                                    "request is in lat/lon, so its zones are [lon, lat] "
                                    "degrees; these positions are not", "invalid_zone")
        near = frame.distance_m([p[1] for p in ring_pts], [p[0] for p in ring_pts]).min()
        if near > FAR_ZONE_M:
            raise InvalidLayout.one(f"no_fly_zones.{i}.polygon", f"zone {zone.id!r} lies "
                                    f"{near / 1000:.0f} km from the layout's centre; zones "
                                    f"must come within {FAR_ZONE_M / 1000:.0f} km of it "
                                    "(leave out the far ones)", "invalid_zone")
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
                raise InvalidLayout.one(z.loc, f"depot {layout.depot_ids[d]!r} is {where} zone "
                                        f"{z.id!r}; routes start and end there, so it must "
                                        f"lie outside it and airspace.margin_m "
                                        f"({layout.margin_m:g} m) away",
                                        "depot_in_no_fly_zone")
