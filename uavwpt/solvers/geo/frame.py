"""The local metric frame a WGS84 layout is planned in.

Azimuthal equidistant (AEQD) on the WGS84 ellipsoid, centred on the layout: distances
and azimuths from the centre are exact, and the scale error elsewhere grows as
(r / R)^2 / 6 (about 4e-7 at 10 km from the centre), far below the 0.2% the routes are
held to. A local tangent plane would err as much and has no inverse in PROJ's 2D API.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike
from pyproj import CRS, Geod, Transformer

WGS84 = Geod(ellps="WGS84")

# degrees: numbers, or arrays or lists of them (a None is NaN)
Degrees = ArrayLike | Sequence[float | None]


@dataclass(frozen=True)
class LocalFrame:
    """x east, y north, metres, (0, 0) at (origin_lat, origin_lon)."""

    origin_lat: float
    origin_lon: float
    _cache: dict = field(default_factory=dict, compare=False, repr=False)

    @classmethod
    def centred_on(cls, lat: np.ndarray, lon: np.ndarray) -> LocalFrame:
        """The frame centred on the middle of the points' bounding box (longitudes taken
        the short way round, so a layout across the antimeridian stays together)."""
        lat = np.asarray(lat, float)
        lon = np.asarray(lon, float)
        ref = float(lon[0])
        unwrapped = ref + (lon - ref + 180.0) % 360.0 - 180.0
        mid_lon = (float(unwrapped.min()) + float(unwrapped.max())) / 2.0
        mid_lon = (mid_lon + 180.0) % 360.0 - 180.0
        return cls((float(lat.min()) + float(lat.max())) / 2.0, mid_lon)

    @cached_property
    def crs(self) -> str:
        return (
            f"+proj=aeqd +lat_0={self.origin_lat:.9f} +lon_0={self.origin_lon:.9f} "
            "+x_0=0 +y_0=0 +ellps=WGS84 +units=m +no_defs"
        )

    @cached_property
    def _forward(self) -> Transformer:
        return Transformer.from_crs(CRS.from_epsg(4326), CRS.from_proj4(self.crs), always_xy=True)

    @cached_property
    def _inverse(self) -> Transformer:
        return Transformer.from_crs(CRS.from_proj4(self.crs), CRS.from_epsg(4326), always_xy=True)

    def to_xy(self, lat: Degrees, lon: Degrees) -> tuple[np.ndarray, np.ndarray]:
        x, y = self._forward.transform(np.asarray(lon, float), np.asarray(lat, float))
        return np.asarray(x, float), np.asarray(y, float)

    def to_latlon(self, x: ArrayLike, y: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        lon, lat = self._inverse.transform(np.asarray(x, float), np.asarray(y, float))
        return np.asarray(lat, float), np.asarray(lon, float)

    def distance_m(self, lat: ArrayLike, lon: ArrayLike) -> np.ndarray:
        """WGS84 geodesic distance of each point from the origin."""
        lats = np.asarray(lat, float)
        lons = np.asarray(lon, float)
        _, _, d = WGS84.inv(
            np.full(lats.shape, self.origin_lon), np.full(lats.shape, self.origin_lat), lons, lats
        )
        return np.asarray(d, float)


def geodesic_length_m(lat: ArrayLike, lon: ArrayLike) -> float:
    """The WGS84 geodesic length of the polyline through the points, in order."""
    return float(WGS84.line_length(np.asarray(lon, float), np.asarray(lat, float)))


def placed(body: dict, frame: LocalFrame) -> dict:
    """A layout body in metres as the same layout in lat/lon, its (0, 0) at the frame's
    origin (every point with x, y: depot, depots, IoTDs, explicit hover points)."""
    out = json.loads(json.dumps(body))
    points = [
        out.get("depot"),
        *(out.get("depots") or []),
        *out["iotds"],
        *((out.get("hover_points") or {}).get("points") or []),
    ]
    for p in points:
        if p is not None and "x" in p:
            lat, lon = frame.to_latlon(p.pop("x"), p.pop("y"))
            p.update(lat=float(lat), lon=float(lon))
    return out
