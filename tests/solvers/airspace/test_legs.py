"""Legs around no-fly zones: the shortest path where a zone blocks the straight line, and
never within the margin of a zone (checked with shapely's own distance)."""

import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon, box

from uavwpt.solvers.airspace._cross import segments_touch
from uavwpt.solvers.airspace.legs import UNREACHABLE_M, Legs, airspace_obstacles


def clearance(legs: Legs, zones: list, i: int, j: int) -> float:
    """The least distance from the leg i-j (through its bends) to any zone."""
    pts = np.vstack([legs.points[i], legs.path(i, j), legs.points[j]])
    line = shapely.LineString(pts) if len(pts) > 1 else shapely.Point(pts[0])
    return min(line.distance(z) for z in zones)


def test_a_square_is_flown_round_its_grown_corners():
    ob = airspace_obstacles([box(400, 400, 600, 600)], 10.0)
    legs = Legs(np.array([[300.0, 500.0], [700.0, 500.0], [100.0, 100.0]]), ob)
    # to the corner (389.98, 389.98) of the square grown by 10 m + 2 DELTA_M, along its
    # side to (610.02, 389.98), and on
    expected = 2 * math.hypot(89.98, 110.02) + 220.04
    assert legs.dist[0, 1] == pytest.approx(expected, rel=1e-12)
    assert legs.dist[0, 2] == math.hypot(200.0, 400.0)  # the same float as a straight leg
    assert len(legs.path(0, 1)) == 2
    np.testing.assert_allclose(legs.path(1, 0), legs.path(0, 1)[::-1])
    assert clearance(legs, [box(400, 400, 600, 600)], 0, 1) >= 10.0


def test_an_enclosed_point_is_unreachable():
    ring = Polygon(
        [(0, 0), (1000, 0), (1000, 1000), (0, 1000)],
        [[(300, 300), (700, 300), (700, 700), (300, 700)]],
    )
    legs = Legs(np.array([[500.0, 500.0], [-100.0, -100.0]]), airspace_obstacles([ring], 10.0))
    assert legs.dist[0, 1] == UNREACHABLE_M and len(legs.path(0, 1)) == 0


def test_the_segment_kernel_agrees_with_shapely():
    rng = np.random.default_rng(3)
    zones = [
        shapely.buffer(shapely.Point(rng.uniform(0, 1000, 2)), rng.uniform(20, 120), quad_segs=3)
        for _ in range(6)
    ]
    zones.append(
        Polygon(
            [(100, 100), (900, 100), (900, 900), (100, 900)],
            [[(400, 400), (600, 400), (600, 600), (400, 600)]],
        )
    )
    ob = airspace_obstacles(zones, 5.0)
    a, b = rng.uniform(-100, 1100, (4000, 2)), rng.uniform(-100, 1100, (4000, 2))
    ours = segments_touch(a, b, ob.edges, ob.part_start, ob.bounds)
    theirs = shapely.intersects(shapely.linestrings(np.stack([a, b], axis=1)), ob.blocked)
    assert (ours == theirs).all()


def zone_shapes(draw_rng: np.random.Generator, n: int) -> list:
    """Convex discs, concave stars and U shapes, and a ring with a hole."""
    out = []
    for i in range(n):
        c = draw_rng.uniform(0, 2000, 2)
        r = draw_rng.uniform(30, 250)
        kind = i % 4
        if kind == 0:
            a = np.linspace(0, 2 * np.pi, int(draw_rng.integers(3, 21)), endpoint=False)
            out.append(Polygon(np.c_[c[0] + r * np.cos(a), c[1] + r * np.sin(a)]))
        elif kind == 1:
            a = np.linspace(0, 2 * np.pi, 10, endpoint=False)
            rr = np.where(np.arange(10) % 2, r, r / 2.5)
            out.append(Polygon(np.c_[c[0] + rr * np.cos(a), c[1] + rr * np.sin(a)]))
        elif kind == 2:
            x, y = c
            out.append(
                Polygon(
                    [
                        (x, y),
                        (x + r, y),
                        (x + r, y + r),
                        (x + 0.7 * r, y + r),
                        (x + 0.7 * r, y + 0.3 * r),
                        (x + 0.3 * r, y + 0.3 * r),
                        (x + 0.3 * r, y + r),
                        (x, y + r),
                    ]
                )
            )
        else:
            out.append(
                shapely.buffer(shapely.Point(c), r).difference(
                    shapely.buffer(shapely.Point(c), r / 2)
                )
            )
    return out


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 10_000),
    n_zones=st.integers(1, 50),
    margin=st.sampled_from([0.0, 5.0, 10.0, 30.0]),
)
def test_no_leg_comes_within_the_margin(seed, n_zones, margin):
    rng = np.random.default_rng(seed)
    zones = zone_shapes(rng, n_zones)
    ob = airspace_obstacles(zones, margin)
    pts = rng.uniform(-200, 2200, (40, 2))
    pts = pts[~ob.inside(pts)]
    legs = Legs(pts, ob)
    n = len(pts)
    assert np.array_equal(legs.dist, legs.dist.T)
    straight = np.hypot(*(pts[:, None] - pts[None]).transpose(2, 0, 1))
    assert (legs.dist >= straight - 1e-9).all()
    reach = legs.dist < UNREACHABLE_M
    for i in range(n):
        for j in range(i + 1, n):
            if reach[i, j]:
                assert clearance(legs, zones, i, j) >= margin * (1 - 1e-9)
                bent = np.vstack([pts[i], legs.path(i, j), pts[j]])
                assert np.hypot(*np.diff(bent, axis=0).T).sum() == pytest.approx(
                    legs.dist[i, j], rel=1e-9
                )
    # shortest: no leg is longer than two legs through another point (within rounding)
    d = np.where(reach, legs.dist, np.inf)
    via = (d[:, :, None] + d[None, :, :].transpose(1, 0, 2)).min(axis=1)
    assert (d <= via * (1 + 1e-9) + 1e-6).all()
