"""The legs' inner loops in numba: which segments touch a set of polygons (a loop
over each segment's polygon edges, in place of shapely's vectorised intersects: the
times of both are in docs/airspace.md), and the shortest way from a point
to each corner and from one end of a blocked leg to the other through the corners."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, inline="always")
def _orient(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> float:
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@njit(cache=True, inline="always")
def _on(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> bool:
    """c, collinear with a-b, lies on the segment a-b."""
    return min(ax, bx) <= cx <= max(ax, bx) and min(ay, by) <= cy <= max(ay, by)


@njit(cache=True)
def _touch(
    px: float, py: float, qx: float, qy: float, ax: float, ay: float, bx: float, by: float
) -> bool:
    """Closed segments p-q and a-b share a point."""
    d1 = _orient(ax, ay, bx, by, px, py)
    d2 = _orient(ax, ay, bx, by, qx, qy)
    d3 = _orient(px, py, qx, qy, ax, ay)
    d4 = _orient(px, py, qx, qy, bx, by)
    if ((d1 > 0 > d2) or (d1 < 0 < d2)) and ((d3 > 0 > d4) or (d3 < 0 < d4)):
        return True
    if d1 == 0 and _on(ax, ay, bx, by, px, py):
        return True
    if d2 == 0 and _on(ax, ay, bx, by, qx, qy):
        return True
    if d3 == 0 and _on(px, py, qx, qy, ax, ay):
        return True
    return d4 == 0 and _on(px, py, qx, qy, bx, by)


@njit(cache=True)
def _inside(px: float, py: float, edges: np.ndarray, start: int, stop: int) -> bool:
    """Even-odd test of a point against the rings whose edges are edges[start:stop]."""
    c = False
    for e in range(start, stop):
        ax, ay, bx, by = edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]
        if (ay > py) != (by > py) and px < ax + (py - ay) * (bx - ax) / (by - ay):
            c = not c
    return c


@njit(cache=True, nogil=True)
def segments_touch(
    a: np.ndarray, b: np.ndarray, edges: np.ndarray, part_start: np.ndarray, bounds: np.ndarray
) -> np.ndarray:
    """For each segment a[i]-b[i]: does it touch a part (a polygon with holes, whose ring
    edges are edges[part_start[p]:part_start[p + 1]] as x0, y0, x1, y1)?"""
    n = a.shape[0]
    out = np.zeros(n, dtype=np.bool_)
    for s in range(n):
        px, py, qx, qy = a[s, 0], a[s, 1], b[s, 0], b[s, 1]
        lox, hix = min(px, qx), max(px, qx)
        loy, hiy = min(py, qy), max(py, qy)
        for p in range(bounds.shape[0]):
            if lox > bounds[p, 2] or hix < bounds[p, 0] or loy > bounds[p, 3] or hiy < bounds[p, 1]:
                continue
            hit = False
            for e in range(part_start[p], part_start[p + 1]):
                ax, ay, bx, by = edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]
                if max(ax, bx) < lox or min(ax, bx) > hix or max(ay, by) < loy or min(ay, by) > hiy:
                    continue
                if _touch(px, py, qx, qy, ax, ay, bx, by):
                    hit = True
                    break
            # no edge crossed: the segment is wholly inside or outside; test one end
            if hit or _inside(px, py, edges, part_start[p], part_start[p + 1]):
                out[s] = True
                break
    return out


@njit(cache=True, nogil=True)
def to_corners(sight: np.ndarray, between: np.ndarray, out: np.ndarray) -> None:
    """out[r, k] = min over the corners c that point r sees (sight[r, c] finite) of
    sight[r, c] + between[c, k]: from point r to corner k through its first corner."""
    v = between.shape[0]
    for r in range(sight.shape[0]):
        for c in range(v):
            m = sight[r, c]
            if m == np.inf:
                continue
            for k in range(v):
                x = m + between[c, k]
                if x < out[r, k]:
                    out[r, k] = x


@njit(cache=True, nogil=True)
def through_corners(
    to: np.ndarray,
    sight: np.ndarray,
    seen_ptr: np.ndarray,
    seen_idx: np.ndarray,
    ra: np.ndarray,
    rb: np.ndarray,
    out: np.ndarray,
) -> None:
    """out[k] = min over the corners c that point rb[k] sees (seen_idx[seen_ptr[rb[k]]:
    seen_ptr[rb[k] + 1]]) of to[ra[k], c] + sight[rb[k], c]."""
    for k in range(ra.shape[0]):
        a = ra[k]
        b = rb[k]
        best = np.inf
        for i in range(seen_ptr[b], seen_ptr[b + 1]):
            c = seen_idx[i]
            x = to[a, c] + sight[b, c]
            if x < best:
                best = x
        out[k] = best
