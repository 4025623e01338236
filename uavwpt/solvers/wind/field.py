"""The wind over a metre frame (+x east, +y north), as (u, v): the components towards the
east and the north it blows to, m/s (docs/wind.md).

`ConstantWind` is one wind everywhere. `WindField` is a wind given at points: linear over
their Delaunay triangulation, the nearest point's wind outside it. `at(xy)` gives the
wind at points with scipy's interpolators; the leg kernels ask a `Locator` instead: the
same triangles, found through a grid of buckets, in numba.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
from scipy.interpolate import LinearNDInterpolator
from scipy.spatial import Delaunay, QhullError, cKDTree


@dataclass(frozen=True)
class ConstantWind:
    """One wind everywhere: u towards the east, v towards the north, m/s."""

    u_mps: float = 0.0
    v_mps: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.u_mps) and math.isfinite(self.v_mps)):
            raise ValueError("a wind's components must be finite")

    @classmethod
    def blowing_from(cls, speed_mps: float, from_deg: float) -> ConstantWind:
        """The meteorological wind: `speed_mps` from `from_deg` (degrees clockwise from
        true north, where it comes from): it blows towards from_deg + 180."""
        if not (math.isfinite(speed_mps) and speed_mps >= 0 and math.isfinite(from_deg)):
            raise ValueError("a wind's speed must be >= 0 and its direction finite")
        to = math.radians(from_deg)
        return cls(-speed_mps * math.sin(to), -speed_mps * math.cos(to))

    @property
    def speed_mps(self) -> float:
        return math.hypot(self.u_mps, self.v_mps)

    def at(self, xy: Any) -> tuple[np.ndarray, np.ndarray]:
        shape = np.shape(xy)[:-1]
        return np.full(shape, float(self.u_mps)), np.full(shape, float(self.v_mps))


class Locator(NamedTuple):
    """A field's triangles and points for the kernels, bucketed on a grid of nx x ny
    cells from (x0, y0), cells hx x hy: each cell lists the triangles whose bounding box
    meets it and the points that can be nearest to somewhere in it."""

    xy: np.ndarray  # (n, 2) the field's points
    uv: np.ndarray  # (n, 2) their winds
    simplices: np.ndarray  # (t, 3) the triangles' corners
    transform: np.ndarray  # (t, 3, 2) scipy's barycentric transform of each triangle
    grid: np.ndarray  # [x0, y0, hx, hy, x1, y1], x1 = x0 + nx hx, y1 = y0 + ny hy
    shape: np.ndarray  # [nx, ny]
    tri_start: np.ndarray  # (nx ny + 1,) cell c's triangles: tri_idx[tri_start[c]:...]
    tri_idx: np.ndarray
    near_start: np.ndarray  # (nx ny + 1,) cell c's candidate nearest points
    near_idx: np.ndarray
    neighbors: np.ndarray  # (t, 3) the triangle beyond the side facing each corner, or -1


@dataclass(frozen=True)
class WindField:
    """Winds (u, v) at points (x, y) of a metre frame: at least 3 distinct points, not
    all on one line."""

    xy: np.ndarray
    uv: np.ndarray
    _tri: Delaunay = field(init=False, repr=False, compare=False)
    _locators: list = field(init=False, repr=False, compare=False, default_factory=list)

    def __post_init__(self) -> None:
        xy = np.array(self.xy, dtype=float, ndmin=2)
        uv = np.array(self.uv, dtype=float, ndmin=2)
        if xy.shape[1:] != (2,) or uv.shape != xy.shape:
            raise ValueError("a wind field needs (x, y) and (u, v) for each of its points")
        if not (np.all(np.isfinite(xy)) and np.all(np.isfinite(uv))):
            raise ValueError("a wind field's points and winds must be finite")
        if len(np.unique(xy, axis=0)) != len(xy):
            raise ValueError("a wind field's points must be distinct")
        try:
            tri = Delaunay(xy)
        except (QhullError, ValueError) as e:
            raise ValueError("a wind field needs 3 or more points not on one line") from e
        if len(tri.coplanar):
            raise ValueError("a wind field needs 3 or more points not on one line")
        object.__setattr__(self, "xy", xy)
        object.__setattr__(self, "uv", uv)
        object.__setattr__(self, "_tri", tri)

    def at(self, xy: Any) -> tuple[np.ndarray, np.ndarray]:
        """(u, v) at points (..., 2): linear inside the triangulation, the nearest
        point's wind outside it."""
        q = np.asarray(xy, dtype=float)
        flat = q.reshape(-1, 2)
        out = LinearNDInterpolator(self._tri, self.uv)(flat)
        outside = np.isnan(out[:, 0])
        if outside.any():
            _, nearest = cKDTree(self.xy).query(flat[outside])
            out[outside] = self.uv[nearest]
        out = out.reshape(*q.shape[:-1], 2)
        return out[..., 0], out[..., 1]

    def locator(self, extent: np.ndarray) -> Locator:
        """The kernels' buckets over the field's points and the points of `extent`
        ((k, 2): where it will be asked); asked elsewhere a kernel scans every point.
        One built for a box that holds `extent` is used again."""
        pts = np.asarray(extent, dtype=float).reshape(-1, 2)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        for box_lo, box_hi, found in self._locators:
            if np.all(box_lo <= lo) and np.all(hi <= box_hi):
                return found
        made = build_locator(self.xy, self.uv, self._tri, pts)
        self._locators.append((lo, hi, made))
        return made


Wind = ConstantWind | WindField


def _grid(xy: np.ndarray, extent: np.ndarray, n_tri: int) -> tuple[np.ndarray, np.ndarray]:
    """[x0, y0, hx, hy, x1, y1] and [nx, ny]: a grid over both point sets, padded, about
    four cells a triangle (at most 256 x 256)."""
    pts = np.vstack([xy, extent.reshape(-1, 2)])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 1e-6 * max(1.0, float(np.abs(pts).max())) + 1e-3
    lo, hi = lo - pad, hi + pad
    size = hi - lo
    cell = math.sqrt(size[0] * size[1] / (4.0 * n_tri))
    shape = np.clip(np.ceil(size / cell), 1, 256).astype(np.int64)
    h = size / shape
    return np.array([lo[0], lo[1], h[0], h[1], hi[0], hi[1]]), shape


def _cell_triangles(xy: np.ndarray, simplices: np.ndarray, grid: np.ndarray, shape: np.ndarray):
    """For each cell (row-major in x), the triangles whose bounding box meets it, in order."""
    nx, ny = int(shape[0]), int(shape[1])
    corners = xy[simplices]  # (t, 3, 2)
    lo = np.floor((corners.min(axis=1) - grid[:2]) / grid[2:4]).astype(np.int64)
    hi = np.floor((corners.max(axis=1) - grid[:2]) / grid[2:4]).astype(np.int64)
    lo = np.clip(lo, 0, [nx - 1, ny - 1])
    hi = np.clip(hi, 0, [nx - 1, ny - 1])
    tall = hi[:, 1] - lo[:, 1] + 1
    count = (hi[:, 0] - lo[:, 0] + 1) * tall
    t = np.repeat(np.arange(len(simplices), dtype=np.int64), count)
    k = np.arange(int(count.sum()), dtype=np.int64) - np.repeat(np.cumsum(count) - count, count)
    cell = (lo[t, 1] + k % tall[t]) * nx + lo[t, 0] + k // tall[t]
    start = np.zeros(nx * ny + 1, dtype=np.int64)
    start[1:] = np.cumsum(np.bincount(cell, minlength=nx * ny))
    return start, t[np.argsort(cell, kind="stable")]


def _cell_nearest(xy: np.ndarray, grid: np.ndarray, shape: np.ndarray):
    """For each cell, the points that may be nearest to one of its points: those no
    farther from the cell than the farthest corner of the cell's best point."""
    nx, ny = int(shape[0]), int(shape[1])
    ix, iy = np.meshgrid(np.arange(nx), np.arange(ny))  # (ny, nx): row-major in x
    x0 = (grid[0] + ix * grid[2]).ravel()[:, None]
    y0 = (grid[1] + iy * grid[3]).ravel()[:, None]
    x1, y1 = x0 + grid[2], y0 + grid[3]
    px, py = xy[:, 0][None, :], xy[:, 1][None, :]
    gx = np.maximum(0.0, np.maximum(x0 - px, px - x1))
    gy = np.maximum(0.0, np.maximum(y0 - py, py - y1))
    fx = np.maximum(px - x0, x1 - px)
    fy = np.maximum(py - y0, y1 - py)
    bound = np.sqrt((fx * fx + fy * fy).min(axis=1, keepdims=True)) * (1 + 1e-12) + 1e-9
    mask = gx * gx + gy * gy <= bound * bound  # squared: no square root a pair
    start = np.zeros(mask.shape[0] + 1, dtype=np.int64)
    start[1:] = np.cumsum(mask.sum(axis=1))
    return start, np.nonzero(mask)[1].astype(np.int64)


def _barycentric(xy: np.ndarray, simplices: np.ndarray) -> np.ndarray:
    """scipy's `Delaunay.transform` of each triangle ((t, 3, 2): the inverse of T, whose
    columns are corner 0 and corner 1 less corner 2, then corner 2), by the closed form of a
    2 x 2 inverse: scipy's own goes through LAPACK once a triangle, slow while other
    threads hold the cores."""
    c = xy[simplices]  # (t, 3, 2)
    r = c[:, 2]
    a, b = c[:, 0] - r, c[:, 1] - r  # T = [[a_x, b_x], [a_y, b_y]]
    det = a[:, 0] * b[:, 1] - b[:, 0] * a[:, 1]
    out = np.empty((len(simplices), 3, 2))
    out[:, 0, 0], out[:, 0, 1] = b[:, 1] / det, -b[:, 0] / det
    out[:, 1, 0], out[:, 1, 1] = -a[:, 1] / det, a[:, 0] / det
    out[:, 2] = r
    return out


def build_locator(xy: np.ndarray, uv: np.ndarray, tri: Delaunay, extent: np.ndarray) -> Locator:
    simplices = np.ascontiguousarray(tri.simplices, dtype=np.int64)
    grid, shape = _grid(xy, extent, len(simplices))
    tri_start, tri_idx = _cell_triangles(xy, simplices, grid, shape)
    near_start, near_idx = _cell_nearest(xy, grid, shape)
    return Locator(
        np.ascontiguousarray(xy),
        np.ascontiguousarray(uv),
        simplices,
        _barycentric(xy, simplices),
        grid,
        shape,
        tri_start,
        tri_idx,
        near_start,
        near_idx,
        np.ascontiguousarray(tri.neighbors, dtype=np.int64),
    )
