"""Geometries across the antimeridian, as RFC 7946 wants them: cut at lon = ±180 (3.1.9),
and a bbox whose west is east of its east when it crosses (5.2).

A step between two positions whose longitudes differ by more than 180 degrees is taken to
go the short way round, across ±180 (a route across the Pacific, or round a pole).
"""

from __future__ import annotations

from collections.abc import Sequence

from shapely.affinity import translate
from shapely.geometry import Polygon, box
from shapely.geometry.polygon import orient

Position = list[float]  # [lon, lat], perhaps an altitude after them


def crosses(a: Sequence[float], b: Sequence[float]) -> bool:
    """Whether the step from a to b goes across the antimeridian."""
    return abs(b[0] - a[0]) > 180.0


def _meeting(a: Sequence[float], b: Sequence[float]) -> tuple[Position, Position]:
    """Where the step from a to b meets the antimeridian: the position on a's side, then
    the same on b's side (lat and any altitude linear in longitude)."""
    side = 180.0 if a[0] > b[0] else -180.0  # a east, b west: across +180 eastwards
    b_lon = b[0] + 2.0 * side  # b's longitude continued past a's side
    t = 0.0 if b_lon == a[0] else (side - a[0]) / (b_lon - a[0])  # 0: a on ±180
    rest = [float(p + t * (q - p)) for p, q in zip(a[1:], b[1:], strict=False)]
    return [side, *rest], [-side, *rest]


def _push(part: list[Position], position: Position) -> None:
    if not part or part[-1] != position:
        part.append(position)


def cut_at_antimeridian(coords: Sequence[Sequence[float]]) -> list[list[Position]]:
    """A line's positions as parts that do not cross the antimeridian: one part when it
    does not cross, else one more per crossing, each ending and the next beginning at
    the crossing's latitude. Parts of a single position (a line starting or ending on
    ±180) are left out."""
    parts: list[list[Position]] = [[]]
    for k, pos in enumerate(coords):
        here = [float(c) for c in pos]
        if k and crosses(coords[k - 1], pos):
            end, start = _meeting(coords[k - 1], pos)
            _push(parts[-1], end)
            parts.append([start])
        _push(parts[-1], here)
    return [p for p in parts if len(p) > 1]


def _rings_cross(rings: Sequence[Sequence[Sequence[float]]]) -> bool:
    return any(crosses(r[k - 1], r[k]) for r in rings for k in range(1, len(r)))


def _east_of_zero(rings: Sequence[Sequence[Sequence[float]]]) -> Polygon:
    """The polygon with its western longitudes moved past 180 (0..360)."""
    moved = [[(p[0] + 360.0 if p[0] < 0 else p[0], p[1]) for p in ring] for ring in rings]
    return Polygon(moved[0], moved[1:])


def _as_lists(poly: Polygon) -> list[list[Position]]:
    poly = orient(poly, 1.0)  # RFC 7946's right-hand rule: exterior anticlockwise
    return [[[float(x), float(y)] for x, y in ring.coords]
            for ring in [poly.exterior, *poly.interiors]]


def cut_polygon(rings: Sequence[Sequence[Sequence[float]]]) -> list[list[list[Position]]]:
    """A polygon (its rings of [lon, lat]) as polygons that do not cross the antimeridian:
    itself when no edge crosses, else its parts west and east of ±180 (altitudes dropped).
    A polygon round a pole cannot be cut so: it is left as it is."""
    if not _rings_cross(rings):
        return [[[list(map(float, p)) for p in ring] for ring in rings]]
    shape = _east_of_zero(rings)
    if not shape.is_valid:  # round a pole, or a ring that is not simple once moved
        return [[[list(map(float, p)) for p in ring] for ring in rings]]
    east = shape.intersection(box(0.0, -90.0, 180.0, 90.0))
    west = translate(shape.intersection(box(180.0, -90.0, 360.0, 90.0)), xoff=-360.0)
    parts = [g for half in (east, west) for g in getattr(half, "geoms", [half])
             if isinstance(g, Polygon) and not g.is_empty]
    return [_as_lists(p) for p in parts]


def _covered(lines: Sequence[Sequence[Sequence[float]]]) -> list[tuple[float, float]]:
    """The longitude intervals the lines' positions and steps cover, merged, in order."""
    spans = sorted((min(a[0], b[0]), max(a[0], b[0]))
                   for line in lines for a, b in zip(line, [*line[1:], line[-1]],
                                                     strict=True))
    merged: list[tuple[float, float]] = []
    for lo, hi in spans:
        if merged and lo <= merged[-1][1]:
            merged[-1] = (merged[-1][0], max(merged[-1][1], hi))
        else:
            merged.append((lo, hi))
    return merged


def bbox(lines: Sequence[Sequence[Sequence[float]]]) -> list[float] | None:
    """[west, south, east, north] of positions and the steps between them (each line cut
    already, a Point a line of one position): the shortest longitude interval on the
    circle that holds them all, the complement of the widest gap; west > east when it
    crosses the antimeridian, -180..180 when nothing is left out. None without
    positions."""
    lines = [line for line in lines if len(line)]
    if not lines:
        return None
    lats = [p[1] for line in lines for p in line]
    covered = _covered(lines)
    # the gap round the back, from the last interval's east over ±180 to the first's west
    wrap = (covered[0][0] + 360.0 - covered[-1][1], covered[0][0], covered[-1][1])
    gaps = [wrap] + [(b[0] - a[1], b[0], a[1]) for a, b in zip(covered, covered[1:],
                                                                 strict=False)]
    width, west, east = max(gaps, key=lambda g: g[0])  # ties: the wrap, first
    if width <= 0.0:
        west, east = -180.0, 180.0
    return [west, min(lats), east, max(lats)]
