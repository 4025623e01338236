"""The one place that knows a leg: its length between two points of a plan, straight where
the straight line keeps clear of every zone, else the shortest path around them.

The zones grown by the margin are the obstacles. A leg may not touch `blocked` (the zones
grown by margin + DELTA_M, mitre joins: every point outside it is more than the margin
from a zone); it bends at the corners of the zones grown by margin + 2 DELTA_M, which lie
DELTA_M outside `blocked`. Mitre joins keep every grown edge parallel to its zone edge, so
a grown polygon has about the zone's vertex count (a round join would add a vertex per
arc step) and its own edges stay clear of `blocked`.

Shortest paths around polygons bend only at convex corners, on lines tangent to the
obstacle there (the reduced visibility graph), so only such pairs are tested for
visibility (a segment-against-edges loop in numba, `_cross.py`), the corners' all-pairs
distances come from scipy's Dijkstra, and a blocked leg i-j is
min over corners a visible from i, b visible from j of |i a| + D[a, b] + |b j|.
Only legs whose straight line the zones block are routed; the others keep the same float
as the straight distance.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np
import shapely
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import shortest_path
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.polygon import orient

from ..routing.problem import UNREACHABLE_M
from ..threads import run_all
from ._cross import segments_touch, through_corners, to_corners

_SPLIT = 20_000  # segments above which the test runs on the planner's two threads
DELTA_M = 0.01
MITRE_LIMIT = 2.0


def grown(shape: shapely.Geometry, by_m: float) -> shapely.Geometry:
    return shapely.buffer(shape, by_m, join_style="mitre", mitre_limit=MITRE_LIMIT)


def _cross(ax: np.ndarray, ay: np.ndarray, bx: np.ndarray, by: np.ndarray) -> np.ndarray:
    return ax * by - ay * bx


@dataclass
class Obstacles:
    """The zones that apply, grown: `blocked` no leg may touch; corners legs bend at (each
    with its ring neighbours), and the corners' shortest distances to each other."""

    margin_m: float
    blocked: shapely.Geometry
    allowed_edge: shapely.Geometry  # boundary of the corners' polygons: nearest allowed
    bounds: np.ndarray  # (m, 4) of blocked's parts, for a cheap first test
    edges: np.ndarray  # (E, 4) every ring edge of blocked's parts: x0, y0, x1, y1
    part_start: np.ndarray  # (m + 1,) part p's edges are edges[part_start[p]:part_start[p+1]]
    corners: np.ndarray  # (V, 2)
    prev: np.ndarray  # (V, 2)
    next: np.ndarray  # (V, 2)
    between: np.ndarray = field(repr=False)  # (V, V) shortest corner-to-corner, inf: none
    pred: np.ndarray = field(repr=False)  # (V, V) Dijkstra predecessors

    @classmethod
    def of(cls, shape: shapely.Geometry, margin_m: float) -> Obstacles:
        blocked = grown(shape, margin_m + DELTA_M)
        outer = grown(shape, margin_m + 2 * DELTA_M)
        shapely.prepare(blocked)
        parts = list(getattr(blocked, "geoms", [blocked]))
        bounds = np.array([p.bounds for p in parts], dtype=float).reshape(-1, 4)
        edges, part_start = _edges(parts)
        corners, prev, nxt = _convex_corners(outer)
        between, pred = _corner_paths(corners, prev, nxt, edges, part_start, bounds)
        return cls(
            margin_m,
            blocked,
            outer.boundary,
            bounds,
            edges,
            part_start,
            corners,
            prev,
            nxt,
            between,
            pred,
        )

    def inside(self, xy: np.ndarray) -> np.ndarray:
        """Which points are too close to a zone (within the margin)."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        return shapely.intersects(shapely.points(xy), self.blocked)

    def nearest_allowed(self, xy: np.ndarray) -> np.ndarray:
        """The nearest position outside every grown zone (points outside stay)."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2).copy()
        idx = np.flatnonzero(self.inside(xy))
        if idx.size:
            at = shapely.line_locate_point(self.allowed_edge, shapely.points(xy[idx]))
            q = shapely.get_coordinates(shapely.line_interpolate_point(self.allowed_edge, at))
            out = q - xy[idx]  # a hair further out: off the corners' edge
            norm = np.maximum(np.hypot(out[:, 0], out[:, 1]), 1e-12)
            xy[idx] = q + DELTA_M * out / norm[:, None]
        return xy

    def crosses(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Which segments a[i]-b[i] touch `blocked`."""
        a = np.ascontiguousarray(a, dtype=float).reshape(-1, 2)
        b = np.ascontiguousarray(b, dtype=float).reshape(-1, 2)
        if a.shape[0] < _SPLIT:
            return segments_touch(a, b, self.edges, self.part_start, self.bounds)
        cut = a.shape[0] // 2  # the kernel releases the GIL: both halves at once
        halves = run_all(
            lambda s: segments_touch(a[s], b[s], self.edges, self.part_start, self.bounds),
            [slice(0, cut), slice(cut, None)],
        )
        return np.concatenate(halves)

    def corner_path(self, a: int, b: int) -> list[int]:
        """Corners from a to b along their shortest path (both included)."""
        out = [b]
        while out[-1] != a:
            out.append(int(self.pred[a, out[-1]]))
        return out[::-1]


def _edges(parts: list[shapely.Geometry]) -> tuple[np.ndarray, np.ndarray]:
    edges, start = [], [0]
    for part in parts:
        for ring in [part.exterior, *part.interiors]:
            c = np.asarray(ring.coords, dtype=float)
            edges.append(np.hstack([c[:-1], c[1:]]))
        start.append(start[-1] + sum(len(r.coords) - 1 for r in [part.exterior, *part.interiors]))
    return (
        np.ascontiguousarray(np.vstack(edges)) if edges else np.zeros((0, 4)),
        np.asarray(start, dtype=np.int64),
    )


def _convex_corners(outer: shapely.Geometry) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vertices where the grown zones turn convex (the obstacle's angle under 180 degrees),
    with their neighbours on the ring; interiors on the left of every ring."""
    pts, prev, nxt = [], [], []
    polys = [g for g in getattr(outer, "geoms", [outer]) if isinstance(g, Polygon)]
    for poly in polys:
        poly = orient(poly, 1.0)
        for ring in [poly.exterior, *poly.interiors]:
            c = np.asarray(ring.coords, dtype=float)[:-1]
            if c.shape[0] < 3:
                continue
            p, n = np.roll(c, 1, axis=0), np.roll(c, -1, axis=0)
            turn = _cross(
                c[:, 0] - p[:, 0], c[:, 1] - p[:, 1], n[:, 0] - c[:, 0], n[:, 1] - c[:, 1]
            )
            keep = turn > 0
            pts.append(c[keep])
            prev.append(p[keep])
            nxt.append(n[keep])
    if not pts:
        empty = np.zeros((0, 2))
        return empty, empty, empty
    return np.vstack(pts), np.vstack(prev), np.vstack(nxt)


def _tangent(v: np.ndarray, prev: np.ndarray, nxt: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Whether the line from corner v towards w is tangent to its obstacle at v (both ring
    neighbours on one side): only such lines can carry a shortest path through v."""
    dx, dy = w[..., 0] - v[..., 0], w[..., 1] - v[..., 1]
    px, py = prev[..., 0] - v[..., 0], prev[..., 1] - v[..., 1]
    nx, ny = nxt[..., 0] - v[..., 0], nxt[..., 1] - v[..., 1]
    s1, s2 = _cross(dx, dy, px, py), _cross(dx, dy, nx, ny)
    # along an edge (w on it, or beyond) s is 0 up to rounding: tangent too
    eps = 1e-9 * np.hypot(dx, dy)
    return (
        (s1 * s2 >= 0)
        | (np.abs(s1) <= eps * np.hypot(px, py))
        | (np.abs(s2) <= eps * np.hypot(nx, ny))
    )


def _corner_paths(
    corners: np.ndarray,
    prev: np.ndarray,
    nxt: np.ndarray,
    edges: np.ndarray,
    part_start: np.ndarray,
    bounds: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    v = corners.shape[0]
    if v == 0:
        return np.zeros((0, 0)), np.zeros((0, 0), dtype=np.int32)
    ia, ib = np.triu_indices(v, 1)
    keep = _tangent(corners[ia], prev[ia], nxt[ia], corners[ib]) & _tangent(
        corners[ib], prev[ib], nxt[ib], corners[ia]
    )
    ia, ib = ia[keep], ib[keep]
    ok = ~segments_touch(
        np.ascontiguousarray(corners[ia]),
        np.ascontiguousarray(corners[ib]),
        edges,
        part_start,
        bounds,
    )
    ia, ib = ia[ok], ib[ok]
    w = np.hypot(*(corners[ia] - corners[ib]).T)
    graph = csr_matrix((w, (ia, ib)), shape=(v, v))
    between, pred = shortest_path(graph, method="D", directed=False, return_predecessors=True)
    return between, pred


class Legs:
    """Leg lengths between `points` (a plan's hover points, then its depots) around the
    obstacles: `dist` (n, n), and `path(i, j)` for the bends of a blocked leg."""

    def __init__(self, points: np.ndarray, obstacles: Obstacles | None) -> None:
        self.points = np.asarray(points, dtype=float).reshape(-1, 2)
        diff = self.points[:, None, :] - self.points[None, :, :]
        self.dist = np.sqrt((diff**2).sum(axis=2))  # as RoutingProblem's straight legs
        self.obstacles = obstacles
        self.blocked_legs = 0
        # per point with a blocked leg (its row): metres to each corner it sees (inf: none),
        # and the shortest way to each corner
        self._row = np.full(self.points.shape[0], -1, dtype=np.int64)
        self._sight = np.zeros((0, 0))
        self._to = np.zeros((0, 0))
        if obstacles is not None and self.points.shape[0] > 1:
            self._route_blocked(obstacles)

    def _route_blocked(self, ob: Obstacles) -> None:
        n = self.points.shape[0]
        ia, ib = np.triu_indices(n, 1)
        hit = ob.crosses(self.points[ia], self.points[ib])
        ia, ib = ia[hit], ib[hit]
        self.blocked_legs = int(ia.shape[0])
        if not ia.size:
            return
        nodes = np.unique(np.r_[ia, ib])
        self._row[nodes] = np.arange(nodes.size)
        self._sight = _sight(self.points[nodes], ob)
        self._to = _to_corners(self._sight, ob.between)
        d = _through_corners(self._to, self._sight, self._row[ia], self._row[ib])
        d = np.where(np.isfinite(d), d, UNREACHABLE_M)
        self.dist[ia, ib] = d
        self.dist[ib, ia] = d

    def blocked(self, i: int, j: int) -> bool:
        return self.obstacles is not None and bool(
            self.dist[i, j] > np.hypot(*(self.points[i] - self.points[j])) * (1 + 1e-12)
        )

    def path(self, i: int, j: int) -> np.ndarray:
        """The bends (m, 2) of the leg from point i to point j; empty when it is straight
        or when no path exists (its length is then UNREACHABLE_M)."""
        if i == j or not self.blocked(i, j) or self.dist[i, j] >= UNREACHABLE_M:
            return np.zeros((0, 2))
        a, b = (self._row[i], self._row[j]) if i < j else (self._row[j], self._row[i])
        ob = self.obstacles
        assert ob is not None
        last = int(np.argmin(self._to[a] + self._sight[b]))
        seen = np.flatnonzero(np.isfinite(self._sight[a]))
        first = int(seen[np.argmin(self._sight[a, seen] + ob.between[seen, last])])
        bends = ob.corners[ob.corner_path(first, last)]
        return bends if i < j else bends[::-1]


def _sight(points: np.ndarray, ob: Obstacles) -> np.ndarray:
    """(n, V): metres from each point to each corner it sees on a line tangent to the
    corner's obstacle; inf where it does not."""
    tangent = _tangent(ob.corners[None], ob.prev[None], ob.next[None], points[:, None])
    pi, ci = np.nonzero(tangent)
    clear = ~ob.crosses(points[pi], ob.corners[ci])
    pi, ci = pi[clear], ci[clear]
    out = np.full((points.shape[0], ob.corners.shape[0]), np.inf)
    out[pi, ci] = np.hypot(*(ob.corners[ci] - points[pi]).T)
    return out


def _to_corners(sight: np.ndarray, between: np.ndarray) -> np.ndarray:
    """(n, V): from each point to every corner, the shortest length through a corner it
    sees (inf: none); the rows split over the planner's two threads."""
    n, v = sight.shape
    to = np.full((n, v), np.inf)
    if not n or not v:
        return to
    cut = n // 2 if n * v * v > 4_000_000 else n
    parts = [slice(0, cut), slice(cut, n)] if cut < n else [slice(0, n)]
    run_all(lambda s: to_corners(sight[s], between, to[s]), parts)
    return to


def _through_corners(
    to: np.ndarray, sight: np.ndarray, ra: np.ndarray, rb: np.ndarray
) -> np.ndarray:
    """min over the corners c that point rb[k] sees of to[ra[k], c] + sight[rb[k], c], per
    pair k (inf where it sees none)."""
    rows, seen = np.nonzero(np.isfinite(sight))
    seen_ptr = np.searchsorted(rows, np.arange(sight.shape[0] + 1)).astype(np.int64)
    out = np.full(ra.shape[0], np.inf)
    through_corners(
        to, sight, seen_ptr, seen.astype(np.int64), ra.astype(np.int64), rb.astype(np.int64), out
    )
    return out


def airspace_obstacles(zones: list[shapely.Geometry], margin_m: float) -> Obstacles | None:
    """The obstacles of these zone shapes, None without any. A service is sent the same
    published zones again and again: the last few sets are kept (keyed by their exact
    geometry in the frame and the margin), and a later request with the same set skips
    growing them and building their corner graph."""
    if not zones:
        return None
    key = (tuple(shapely.to_wkb(z) for z in zones), float(margin_m))
    with _KEPT_LOCK:
        kept = _KEPT.get(key)
        if kept is not None:
            _KEPT.move_to_end(key)
            return kept
    shape = shapely.union_all(zones)
    if isinstance(shape, Polygon):
        shape = MultiPolygon([shape])
    made = Obstacles.of(shape, margin_m)
    with _KEPT_LOCK:
        _KEPT[key] = made
        while len(_KEPT) > KEPT_ZONE_SETS:
            _KEPT.popitem(last=False)
    return made


KEPT_ZONE_SETS = 8  # each holds its corner distances, V x V floats for V corners
_KEPT: OrderedDict[tuple, Obstacles] = OrderedDict()
_KEPT_LOCK = threading.Lock()
