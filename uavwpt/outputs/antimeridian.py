"""Geometries across the antimeridian, as RFC 7946 wants them: cut at lon = ±180 (3.1.9),
and a bbox whose west is east of its east when it crosses (5.2).

A step between two positions whose longitudes differ by more than 180 degrees is taken to
go the short way round, across ±180 (a route across the Pacific, or round a pole).
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import pairwise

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


def cut_at_antimeridian(coords: Sequence[Sequence[float]]) -> list[list[Position]]:
    """A line's positions as parts that do not cross the antimeridian: one part when it
    does not cross, else one more per crossing, each ending and the next beginning at
    the crossing's latitude (a position on ±180 is not repeated there). A part left
    with a single position (a line that starts or ends on ±180) is dropped."""
    parts: list[list[Position]] = [[[float(c) for c in coords[0]]]] if len(coords) else []
    for a, b in pairwise(coords):
        here = [float(c) for c in b]
        if crosses(a, b):
            end, start = _meeting(a, b)
            if end != parts[-1][-1]:
                parts[-1].append(end)
            parts.append([start])
            if here == start:
                continue
        parts[-1].append(here)
    kept = [p for p in parts if len(p) > 1]
    return kept or [[[float(c) for c in p] for p in coords]]


def _rings_cross(rings: Sequence[Sequence[Sequence[float]]]) -> bool:
    return any(crosses(a, b) for ring in rings for a, b in pairwise(ring))


def _east_of_zero(rings: Sequence[Sequence[Sequence[float]]]) -> Polygon:
    """The polygon with its western longitudes moved past 180 (0..360)."""
    moved = [[(p[0] + 360.0 if p[0] < 0 else p[0], p[1]) for p in ring] for ring in rings]
    return Polygon(moved[0], moved[1:])


def _as_lists(poly: Polygon) -> list[list[Position]]:
    poly = orient(poly, 1.0)  # RFC 7946's right-hand rule: exterior anticlockwise
    return [
        [[float(x), float(y)] for x, y in ring.coords] for ring in [poly.exterior, *poly.interiors]
    ]


def _winding(ring: Sequence[Sequence[float]]) -> float:
    """The ring's net turn in longitude, each step the short way: ±360 round a pole."""
    return sum((b[0] - a[0] + 180.0) % 360.0 - 180.0 for a, b in pairwise(ring))


def _round_pole(rings: Sequence[Sequence[Sequence[float]]]) -> Polygon | None:
    """A polygon whose exterior goes round a pole as RFC 7946 draws one: the exterior cut
    at ±180 into a line from one side to the other, closed along the pole's latitude (the
    pole nearer the ring); None when that is not one valid polygon (a ring that crosses
    ±180 more than once, a hole across it)."""
    parts = cut_at_antimeridian(rings[0])
    if len(parts) > 2 or _rings_cross(rings[1:]):
        return None
    line = parts[0] if len(parts) == 1 else parts[1] + parts[0][1:]  # from ±180 to ∓180
    pole = -90.0 if sum(p[1] for p in line) < 0 else 90.0
    exterior = [(p[0], p[1]) for p in line] + [(line[-1][0], pole), (line[0][0], pole)]
    shape = Polygon(exterior, [[(p[0], p[1]) for p in ring] for ring in rings[1:]])
    return shape if shape.is_valid else None


def _as_given(rings: Sequence[Sequence[Sequence[float]]]) -> list[list[list[Position]]]:
    """The polygon alone, as it is."""
    return [[[[float(c) for c in p] for p in ring] for ring in rings]]


def cut_polygon(rings: Sequence[Sequence[Sequence[float]]]) -> list[list[list[Position]]]:
    """A polygon (its rings of [lon, lat]) as polygons that do not cross the antimeridian:
    itself when no edge crosses, else its parts west and east of ±180, or for one round a
    pole the one polygon `_round_pole` draws (altitudes dropped). One that cannot be cut
    so is left as it is."""
    if not _rings_cross(rings):
        return _as_given(rings)
    if abs(_winding(rings[0])) > 180.0:
        polar = _round_pole(rings)
        return _as_given(rings) if polar is None else [_as_lists(polar)]
    shape = _east_of_zero(rings)
    if not shape.is_valid:  # a ring that is not simple once moved
        return _as_given(rings)
    east = shape.intersection(box(0.0, -90.0, 180.0, 90.0))
    west = translate(shape.intersection(box(180.0, -90.0, 360.0, 90.0)), xoff=-360.0)
    parts = [
        g
        for half in (east, west)
        for g in getattr(half, "geoms", [half])
        if isinstance(g, Polygon) and not g.is_empty
    ]
    return [_as_lists(p) for p in parts]


def _covered(lines: Sequence[Sequence[Sequence[float]]]) -> list[tuple[float, float]]:
    """The longitude intervals the lines' positions and steps cover, merged, in order."""
    spans = sorted(
        [(p[0], p[0]) for line in lines for p in line]
        + [(min(a[0], b[0]), max(a[0], b[0])) for line in lines for a, b in pairwise(line)]
    )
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
    gaps = [wrap] + [(b[0] - a[1], b[0], a[1]) for a, b in pairwise(covered)]
    width, west, east = max(gaps, key=lambda g: g[0])  # ties: the wrap, first
    if width <= 0.0:
        west, east = -180.0, 180.0
    return [float(west), float(min(lats)), float(east), float(max(lats))]
