"""The air a layout is flown in (`Air`): the wind in the planning frame and each fleet
type's power model, and what the legs between a plan's points cost each type in it,
directed and round the no-fly zones (docs/wind.md)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ...schema.air import RotaryWingModel, TableModel
from ...schema.air import Wind as WindSpec
from ...schema.params import UavParams
from ..airspace.legs import UNREACHABLE_M
from ..airspace.legs import Legs as ZoneLegs
from ..geo.frame import LocalFrame
from .field import ConstantWind, Wind, WindField
from .power import ConstantPower, PowerModel, RotaryWingPower, TablePower, hover_power_w
from .wind_legs import Legs, fly_legs, leg_matrix

NORTH_STEP_DEG = 1e-4  # the finite difference that finds north at a field point


def power_model_of(uav: UavParams) -> PowerModel:
    """The request's power model of a UAV type as the physics takes it."""
    spec = uav.power_model
    if isinstance(spec, RotaryWingModel):
        return RotaryWingPower(**spec.model_dump(exclude={"kind"}))
    if isinstance(spec, TableModel):
        return TablePower(tuple(spec.airspeed_mps), tuple(spec.power_w))
    return ConstantPower(uav.flight_power_w, uav.speed_mps, uav.hover_power_w)


def _north(frame: LocalFrame, lat: np.ndarray, lon: np.ndarray) -> np.ndarray:
    """(n, 2) unit vectors of true north in the frame at each (lat, lon)."""
    lo = np.clip(lat - NORTH_STEP_DEG, -90.0, 90.0)
    hi = np.clip(lat + NORTH_STEP_DEG, -90.0, 90.0)
    x0, y0 = frame.to_xy(lo, lon)
    x1, y1 = frame.to_xy(hi, lon)
    d = np.column_stack([np.asarray(x1) - x0, np.asarray(y1) - y0])
    return d / np.hypot(d[:, 0], d[:, 1])[:, None]


def wind_in_frame(spec: WindSpec, frame: LocalFrame | None) -> Wind:
    """The request's wind in the planning frame: a constant wind's (u, v) are the frame's
    axes (east and north at its origin); a field's points given in lat/lon are projected
    and each (u, v), east and north there, turned into the frame's axes."""
    if spec.points is None:
        if spec.speed_mps is not None and spec.from_deg is not None:
            return ConstantWind.blowing_from(spec.speed_mps, spec.from_deg)
        return ConstantWind(float(spec.u_mps or 0.0), float(spec.v_mps or 0.0))
    uv = np.array([[p.u_mps, p.v_mps] for p in spec.points], dtype=float)
    if not spec.geographic:
        xy = np.array([[p.x, p.y] for p in spec.points], dtype=float)
        return WindField(xy, uv)
    assert frame is not None
    lat = np.array([p.lat for p in spec.points], dtype=float)
    lon = np.array([p.lon for p in spec.points], dtype=float)
    x, y = frame.to_xy(lat, lon)
    north = _north(frame, lat, lon)
    east = np.column_stack([north[:, 1], -north[:, 0]])
    turned = uv[:, :1] * east + uv[:, 1:] * north
    return WindField(np.column_stack([x, y]), turned)


def peak_wind_mps(wind: Wind) -> float:
    """The strongest wind over the layout: a constant wind's speed, a field's largest."""
    if isinstance(wind, ConstantWind):
        return float(wind.speed_mps)
    return float(np.hypot(wind.uv[:, 0], wind.uv[:, 1]).max())


def mean_wind_mps(wind: Wind) -> float:
    """The wind a type hovers in: a constant wind's speed, a field's mean over its points."""
    if isinstance(wind, ConstantWind):
        return float(wind.speed_mps)
    return float(np.hypot(wind.uv[:, 0], wind.uv[:, 1]).mean())


def still(wind: Wind) -> bool:
    if isinstance(wind, ConstantWind):
        return wind.u_mps == 0.0 and wind.v_mps == 0.0
    return not np.any(wind.uv)


@dataclass(frozen=True, eq=False)
class Air:
    """The wind (planning frame) and the power model of each fleet type (Layout.fleet's
    order), with each type's airspeed range and its wind limit."""

    wind: Wind
    models: tuple[PowerModel, ...]
    max_wind_mps: tuple[float | None, ...]
    _legs: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def peak_mps(self) -> float:
        return peak_wind_mps(self.wind)

    def grounded(self, t: int) -> bool:
        """Type t does not fly: the wind is over its limit, or stronger than its fastest
        airspeed can hold a hover in."""
        limit = self.max_wind_mps[t]
        if limit is not None and self.peak_mps > limit:
            return True
        return not math.isfinite(self.hover_power_w(t))

    def hover_power_w(self, t: int) -> float:
        """Type t's hover power: P(|w|) on a curve, the constant model's hover power."""
        return hover_power_w(self.models[t], mean_wind_mps(self.wind))

    def fly(self, t: int, start: np.ndarray, end: np.ndarray) -> Legs:
        """The straight legs start[k] -> end[k] flown by type t."""
        return fly_legs(start, end, self.wind, self.models[t])

    def leg_costs(self, t: int, zone_legs: ZoneLegs) -> tuple[np.ndarray, np.ndarray]:
        """(joules, seconds) of every directed leg between zone_legs.points flown by type
        t, round the zones the way `zone_legs.path` bends them (each bent leg the sum of
        its straight pieces, flown backwards on the way back); inf where no path exists
        or no allowed airspeed flies it. Cached per type and set of points."""
        key = (t, id(zone_legs))
        if key not in self._legs:
            self._legs[key] = (zone_legs, _leg_costs(self, t, zone_legs))
        return self._legs[key][1]


def _leg_costs(air: Air, t: int, zone_legs: ZoneLegs) -> tuple[np.ndarray, np.ndarray]:
    pts = zone_legs.points
    straight = leg_matrix(pts, air.wind, air.models[t])
    joules, seconds = straight.joules.copy(), straight.seconds.copy()
    if zone_legs.obstacles is None:
        return joules, seconds
    geometric = np.hypot(*(pts[:, None, :] - pts[None, :, :]).transpose(2, 0, 1))
    bent = zone_legs.dist > geometric * (1 + 1e-12)
    ia, ib = np.nonzero(np.triu(bent, 1))
    lost = zone_legs.dist[ia, ib] >= UNREACHABLE_M
    for m in (ia[lost], ib[lost]), (ib[lost], ia[lost]):
        joules[m], seconds[m] = np.inf, np.inf
    ia, ib = ia[~lost], ib[~lost]
    if not ia.size:
        return joules, seconds
    starts, ends, owner = _pieces(pts, zone_legs, ia, ib)
    for a, b, sign in ((starts, ends, 0), (ends, starts, 1)):
        flown = air.fly(t, a, b)
        j = np.bincount(owner, weights=flown.joules, minlength=ia.size)
        s = np.bincount(owner, weights=flown.seconds, minlength=ia.size)
        rows, cols = (ia, ib) if sign == 0 else (ib, ia)
        joules[rows, cols], seconds[rows, cols] = j, s
    return joules, seconds


def _pieces(
    pts: np.ndarray, zone_legs: ZoneLegs, ia: np.ndarray, ib: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The straight pieces of the bent legs ia[k] -> ib[k]: (starts, ends, k of each)."""
    starts: list[np.ndarray] = []
    ends: list[np.ndarray] = []
    owner: list[np.ndarray] = []
    for k, (a, b) in enumerate(zip(ia.tolist(), ib.tolist(), strict=True)):
        way = np.vstack([pts[a], zone_legs.path(a, b), pts[b]])
        starts.append(way[:-1])
        ends.append(way[1:])
        owner.append(np.full(way.shape[0] - 1, k, dtype=np.int64))
    return np.vstack(starts), np.vstack(ends), np.concatenate(owner)


def air_of(
    spec: WindSpec | None, frame: LocalFrame | None, uavs: Sequence[UavParams]
) -> Air | None:
    """The air of a request's fleet; None when it is still and every type flies the
    constant model (legs then cost what docs/model.md says, with no wind computed)."""
    wind: Wind = ConstantWind(0.0, 0.0) if spec is None else wind_in_frame(spec, frame)
    models = tuple(power_model_of(u) for u in uavs)
    limits = tuple(u.max_wind_mps for u in uavs)
    if still(wind) and all(isinstance(m, ConstantPower) for m in models):
        return None
    return Air(wind, models, limits)


def flight_metres(
    air: Air, uavs: Sequence[UavParams], zone_legs: ZoneLegs, closed: bool = False
) -> list[np.ndarray]:
    """Each type's directed legs between zone_legs.points in metres of its still-air flight
    (joules over its J per metre: the unit routing counts the battery in); a leg no
    airspeed flies, no path reaches, or a grounded type's, is UNREACHABLE_M.

    closed: every route starts and ends at one depot. A type flying the constant model in
    a constant wind then gets the legs' mean both ways, (D + D^T) / 2: a leg's time is
    L sqrt(v^2 - w_perp^2) / (v^2 - w^2) less (w . d) / (v^2 - w^2) for its displacement
    d, and that second part sums to 0 round any closed route (bends included), so every
    route costs the same on the mean as on the directed legs, and the searches take the
    symmetric problem."""
    out = []
    uniform = isinstance(air.wind, ConstantWind)
    for t, uav in enumerate(uavs):
        joules, _ = air.leg_costs(t, zone_legs)
        metres = joules / uav.flight_j_per_m
        metres[~np.isfinite(metres)] = UNREACHABLE_M
        if air.grounded(t):
            metres = np.where(np.eye(metres.shape[0], dtype=bool), 0.0, UNREACHABLE_M)
        elif closed and uniform and isinstance(air.models[t], ConstantPower):
            # (a wind that stops a leg one way stops every closed route: keep it stopped)
            lost = np.maximum(metres, metres.T) >= UNREACHABLE_M
            metres = np.where(lost, UNREACHABLE_M, (metres + metres.T) / 2)
        out.append(metres)
    return out


def shared_metres(air: Air, uavs: Sequence[UavParams], zone_legs: ZoneLegs) -> np.ndarray:
    """One directed matrix for searches that take one (each type's cost in it scaled by
    its J per metre): the flying types' `flight_metres` averaged (one type's own)."""
    own = flight_metres(air, uavs, zone_legs)
    flying = [t for t in range(len(own)) if not air.grounded(t)] or [0]
    if len(flying) == 1:
        return own[flying[0]]
    return np.mean([own[t] for t in flying], axis=0)
