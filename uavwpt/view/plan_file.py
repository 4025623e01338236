"""`uavwpt view`: a plan (or its GeoJSON) as one HTML file that draws it opened from disk,
with what the page exports offline: the plan's GeoJSON and each route's mission file."""

from __future__ import annotations

import json
from typing import Any

from ..outputs.geojson import plan_feature_collection
from ..outputs.mission import fence_wpl, mission_wpl
from ..outputs.unfit import UnfitPlan
from ..outputs.zone_features import applying_zones
from ..schema.plan import Plan
from .basemap import Basemap
from .page import file_page


def plan_data(plan: Plan, name: str) -> dict[str, Any]:
    """What the file carries: the plan, and when it has lat/lon its GeoJSON, a QGC WPL 110
    mission per route and the geofence of the zones that apply."""
    data: dict[str, Any] = {
        "name": name,
        "plan": plan.model_dump(mode="json"),
        "geojson": None,
        "missions": {},
        "fence": None,
        "not_geographic": None,
    }
    try:
        data["geojson"] = json.loads(plan_feature_collection(plan).model_dump_json())
    except UnfitPlan as exc:  # NotGeographic: metres without origin
        data["not_geographic"] = str(exc)
        return data
    for route in plan.routes:
        try:
            data["missions"][str(route.uav)] = mission_wpl(plan, route.uav)
        except UnfitPlan:  # a route without hovers has no mission
            continue
    if applying_zones(plan):
        data["fence"] = fence_wpl(plan)
    return data


def geojson_data(features: dict[str, Any], name: str) -> dict[str, Any]:
    """A plan's GeoJSON (as `uavwpt plan --format geojson` writes it) without the plan: the
    map and the summary, no timeline."""
    return {
        "name": name,
        "plan": None,
        "geojson": features,
        "missions": {},
        "fence": None,
        "not_geographic": None,
    }


def view_html(text: str, name: str, basemap: Basemap | None = None) -> str:
    """The file for a plan JSON or a plan's GeoJSON FeatureCollection (ValueError, or
    pydantic's ValidationError, when it is neither)."""
    raw = json.loads(text)
    if isinstance(raw, dict) and raw.get("type") == "FeatureCollection":
        if not isinstance(raw.get("features"), list):
            raise ValueError("a FeatureCollection without a features list")
        return file_page(geojson_data(raw, name), basemap)
    return file_page(plan_data(Plan.model_validate(raw), name), basemap)
