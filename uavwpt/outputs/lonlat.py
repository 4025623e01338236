"""A plan point's WGS84 position, for the formats that need one (GeoJSON, missions)."""

from __future__ import annotations

from ..schema.errors import FieldError
from ..schema.plan import GeoPoint
from .unfit import UnfitPlan


class NotGeographic(UnfitPlan):
    """A plan whose points have no lat/lon: its layout was in metres without an origin."""

    title = "The plan has no lat/lon"

    def __init__(self, loc: str) -> None:
        super().__init__(
            [
                FieldError(
                    loc=loc,
                    msg="no lat/lon: the plan is not geographic "
                    "(send the layout in lat/lon, or give `origin`)",
                )
            ],
            code="not_geographic",
        )


def lonlat(point: GeoPoint, loc: str) -> tuple[float, float]:
    """(lon, lat) in degrees, GeoJSON's order; NotGeographic without them, UnfitPlan
    for degrees off the globe (NaN included)."""
    if point.lat is None or point.lon is None:
        raise NotGeographic(loc)
    if not -90.0 <= point.lat <= 90.0:
        raise UnfitPlan.one(f"{loc}.lat", "not a latitude: give degrees in [-90, 90]")
    if not -180.0 <= point.lon <= 180.0:
        raise UnfitPlan.one(f"{loc}.lon", "not a longitude: give degrees in [-180, 180]")
    return point.lon, point.lat
