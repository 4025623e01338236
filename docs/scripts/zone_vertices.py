"""The zones' corner graph and legs against the number of zone vertices: N discs of 20
vertices in a 20 km square (margin 10 m), then the legs between 200 points.
`python docs/scripts/zone_vertices.py N` (N = 50, 100 and 250 were run for the default of
UAVWPT_MAX_ZONE_VERTICES)."""

from __future__ import annotations

import resource
import sys
import time

import numpy as np
import shapely

from uavwpt.solvers.airspace.legs import Legs, airspace_obstacles


def discs(n: int, rng: np.random.Generator) -> list[shapely.Polygon]:
    out = []
    a = np.linspace(0, 2 * np.pi, 20, endpoint=False)
    for c in rng.uniform(0, 20_000, (n, 2)):
        r = rng.uniform(50, 200)
        out.append(shapely.Polygon(np.c_[c[0] + r * np.cos(a), c[1] + r * np.sin(a)]))
    return out


def main(n: int) -> None:
    rng = np.random.default_rng(0)
    zones = discs(n, rng)
    airspace_obstacles(zones[:3], 10.0)  # the segment kernel loaded outside the timing
    t = time.perf_counter()
    ob = airspace_obstacles(zones, 10.0)
    grow = time.perf_counter() - t
    pts = rng.uniform(0, 20_000, (400, 2))
    pts = pts[~ob.inside(pts)][:200]
    t = time.perf_counter()
    Legs(pts, ob)
    legs = time.perf_counter() - t
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(
        f"{n} zones x 20 vertices: {ob.corners.shape[0]} corners, obstacles {grow:.2f} s, "
        f"legs between 200 points {legs:.2f} s, peak RSS {peak:.0f} MB"
    )


if __name__ == "__main__":
    main(int(sys.argv[1]))
