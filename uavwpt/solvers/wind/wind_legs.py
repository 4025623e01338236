"""What a leg costs in wind (docs/wind.md): the airspeed a UAV type flies it at, its ground
speed, heading, seconds and joules, for arrays of legs (`fly_legs`) or for every directed
leg between n points (`leg_matrix`). A leg no allowed airspeed can fly costs inf and is
marked not flyable."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from ..threads import pool_threads, run_all
from . import _wind_kernels
from .field import ConstantWind, Wind, WindField
from .power import CONSTANT, TABLE, PowerModel, kernel_model

# the guess table's step in wind along and across a track, m/s
GUESS_STEP = 0.25

# the `field.Locator` the kernels take in a constant wind (they never read it)
_NO_FIELD = (
    np.zeros((1, 2)),
    np.zeros((1, 2)),
    np.zeros((0, 3), np.int64),
    np.zeros((0, 3, 2)),
    np.array([0.0, 0.0, 1.0, 1.0, 1.0, 1.0]),
    np.ones(2, np.int64),
    np.zeros(2, np.int64),
    np.zeros(0, np.int64),
    np.zeros(2, np.int64),
    np.zeros(0, np.int64),
    np.zeros((0, 3), np.int64),
)


@dataclass(frozen=True)
class Legs:
    """Legs in wind, each array of the legs' shape: airspeed and heading (of the nose,
    degrees clockwise from north, crabbed into the wind) are means over the leg's time;
    a leg of length 0 takes 0 s and 0 J (airspeed and heading NaN); a leg that cannot
    be flown takes inf s and inf J."""

    length_m: np.ndarray
    joules: np.ndarray
    seconds: np.ndarray
    airspeed_mps: np.ndarray
    heading_deg: np.ndarray

    @property
    def flyable(self) -> np.ndarray:
        return np.isfinite(self.joules)

    @property
    def ground_speed_mps(self) -> np.ndarray:
        """Length over time (NaN for a leg of length 0 or one not flown)."""
        with np.errstate(invalid="ignore", divide="ignore"):
            g = self.length_m / self.seconds
        return np.where(self.flyable & (self.length_m > 0), g, np.nan)


def one_minimum(model: PowerModel) -> bool:
    """Whether the cost per metre P(V) / V_ground has one minimum on every track: it
    does when P, past where it stops falling, is convex (P falling makes the cost fall;
    a convex P over a ground speed linear in s makes it quasi-convex). A table's P'' is
    linear on each interval: checked at both ends of every interval from the first where
    P rises; the rotary-wing curve is checked on 4001 airspeeds."""
    kind, prm, xs, coef = kernel_model(model)
    if kind == TABLE:
        h = np.diff(xs)
        rise = (coef[2] > 0) | (3 * coef[0] * h * h + 2 * coef[1] * h + coef[2] > 0)
        if not rise.any():
            return True
        first = int(np.argmax(rise))
        ends = np.r_[2 * coef[1, first:], 6 * coef[0, first:] * h[first:] + 2 * coef[1, first:]]
        return bool(np.all(ends >= -1e-12 * np.abs(coef[1:3]).max()))
    v = np.linspace(prm[0], prm[1], 4001)
    _, dp, d2p = _wind_kernels.power_curve(kind, prm, xs, coef, v)
    rising = np.flatnonzero(dp > 0)
    return rising.size == 0 or bool(np.all(d2p[rising[0] :] >= 0))


@lru_cache(maxsize=32)
def kernel_args(model: PowerModel) -> tuple[Any, ...]:
    """The model as the kernels take it (`_wind_kernels.fly_piece`): `kernel_model`'s arrays,
    the airspeeds between which minima are looked for (none when `one_minimum`: a table's
    own, else 65 even steps), then, with one minimum, the table of the best s over winds
    along (-max to max airspeed) and across a track (0 to max), where the Newton steps
    start, and that table's [w0, step, 1 / step]."""
    kind, prm, xs, coef = kernel_model(model)
    no_guess = np.zeros((0, 0)), np.zeros(3)
    if kind == CONSTANT or prm[0] == prm[1]:
        return kind, prm, xs, coef, np.zeros(0), *no_guess
    if not one_minimum(model):
        nodes = xs if kind == TABLE else np.linspace(prm[0], prm[1], 65)
        return kind, prm, xs, coef, nodes, *no_guess
    vmax = float(prm[1])
    n = int(np.ceil(vmax / GUESS_STEP)) + 1
    nodes = np.zeros(0)
    guess = _wind_kernels.guess_table(kind, prm, xs, coef, nodes, -vmax, GUESS_STEP, 2 * n, n)
    return kind, prm, xs, coef, nodes, guess, np.array([-vmax, GUESS_STEP, 1 / GUESS_STEP])


def _wind_args(wind: Wind, extent: np.ndarray) -> tuple[bool, float, float, tuple[Any, ...]]:
    """(in_field, u, v, locator) as the kernels take them."""
    if isinstance(wind, ConstantWind):
        return False, float(wind.u_mps), float(wind.v_mps), _NO_FIELD
    if isinstance(wind, WindField):
        return True, 0.0, 0.0, tuple(wind.locator(extent))
    raise TypeError(f"not a wind: {type(wind).__name__}")


def _points(xy: Any, name: str) -> np.ndarray:
    a = np.ascontiguousarray(np.asarray(xy, dtype=float).reshape(-1, 2))
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: the points must be finite")
    return a


def fly_legs(start: Any, end: Any, wind: Wind, model: PowerModel) -> Legs:
    """The legs start[k] -> end[k] ((..., 2) metre points, +x east, +y north) in wind."""
    shape = np.shape(start)[:-1]
    a, b = _points(start, "start"), _points(end, "end")
    if a.shape != b.shape:
        raise ValueError("as many ends as starts")
    in_field, u, v, loc = _wind_args(wind, np.vstack([a, b]))
    out = np.empty((4, a.shape[0]))
    _wind_kernels.fly_legs(a, b, kernel_args(model), in_field, u, v, loc, out)
    d = b - a
    length = np.sqrt((d**2).sum(axis=1))
    return Legs(length.reshape(shape), *(x.reshape(shape) for x in out))


def _row_chunks(n: int, parts: int) -> list[np.ndarray]:
    """The rows each of `parts` threads fills: row i holds the n - 1 - i pairs i, j > i,
    so rows k and n - 1 - k go together."""
    chunks = []
    for t in range(parts):
        k = np.arange(t, (n + 1) // 2, parts)
        chunks.append(np.unique(np.concatenate([k, n - 1 - k])).astype(np.int64))
    return chunks


def leg_matrix(points: Any, wind: Wind, model: PowerModel) -> Legs:
    """Every directed leg i -> j between the (n, 2) points: (n, n) arrays; the lengths are
    the routing problem's (sqrt of the summed squares), the diagonal 0 s and 0 J."""
    pts = _points(points, "points")
    n = pts.shape[0]
    in_field, u, v, loc = _wind_args(wind, pts)
    km = kernel_args(model)
    out = np.empty((5, n, n))
    chunks = _row_chunks(n, max(1, min(pool_threads(), n)))
    run_all(lambda rows: _wind_kernels.leg_rows(pts, rows, km, in_field, u, v, loc, out), chunks)
    return Legs(out[4], *out[:4])
