"""GeoJSON answers: `Accept: application/geo+json` on a plan, its response, and how the
OpenAPI document describes it."""

from __future__ import annotations

from typing import Any, cast

from fastapi import Response
from fastapi.responses import JSONResponse

from ..outputs.geojson import (
    DepotProperties,
    HoverPointProperties,
    IotdProperties,
    RouteProperties,
    ZoneProperties,
    plan_feature_collection,
)
from ..outputs.unfit import UnfitPlan
from ..schema.plan import Plan
from .problems import ErrorCode, problem

GEOJSON = "application/geo+json"
JSON = "application/json"


def _ranges(accept: str) -> dict[str, float]:
    """The media ranges of an Accept header with their q (1 without one, 0 if unreadable)."""
    out: dict[str, float] = {}
    for part in accept.split(","):
        media, *params = (p.strip() for p in part.split(";"))
        q = 1.0
        for param in params:
            name, _, value = param.partition("=")
            if name.strip().lower() == "q":
                try:
                    q = min(max(float(value), 0.0), 1.0)
                except ValueError:
                    q = 0.0
        if media:
            out[media.lower()] = max(q, out.get(media.lower(), 0.0))
    return out


def _quality(ranges: dict[str, float], media: str) -> float:
    """q of the most specific range that matches `media` (0 if none does)."""
    for key in (media, media.split("/")[0] + "/*", "*/*"):
        if key in ranges:
            return ranges[key]
    return 0.0


def wants_geojson(accept: str | None) -> bool:
    """Whether the client asks for GeoJSON: application/geo+json named, with a q above 0
    and not below JSON's (a tie goes to GeoJSON unless application/json is named too)."""
    ranges = _ranges(accept or "")
    geo, json = _quality(ranges, GEOJSON), _quality(ranges, JSON)
    if GEOJSON not in ranges or geo <= 0:
        return False
    return geo > json or (geo == json and JSON not in ranges)


def geojson_response(
    plan: Plan, under: str = "", headers: dict[str, str] | None = None
) -> Response:
    """The plan as a FeatureCollection; a 422 `not_geographic` (or invalid_layout) naming
    the point, its field under `under` (e.g. `plan.` in a job view), if it cannot be."""
    try:
        features = plan_feature_collection(plan)
    except UnfitPlan as exc:
        return plan_problem(exc, under)
    return Response(features.model_dump_json(), media_type=GEOJSON, headers=headers)


def plan_problem(exc: UnfitPlan, under: str = "") -> JSONResponse:
    """A 422 for a plan these formats cannot be made from, its fields named from the body
    (`under` put before the plan's own field names)."""
    errors = [{"loc": f"{under}{e.loc}", "msg": e.msg} for e in exc.errors]
    return problem(
        422,
        cast(ErrorCode, exc.code),
        getattr(exc, "title", "The plan is not valid"),
        "; ".join(f"{e['loc']}: {e['msg']}" for e in errors),
        errors,
    )


def _properties_schema() -> list[dict[str, Any]]:
    schemas = []
    for model in (
        DepotProperties,
        HoverPointProperties,
        IotdProperties,
        RouteProperties,
        ZoneProperties,
    ):
        schema = model.model_json_schema(ref_template="#/components/schemas/{model}")
        schema.pop("$defs", None)  # EnergyParts: a component already, the plan's
        schemas.append(schema)
    return schemas


GEOJSON_SCHEMA: dict[str, Any] = {
    "type": "object",
    "title": "PlanFeatureCollection",
    "description": "RFC 7946, WGS84 positions [lon, lat]: depots, hover points and IoTDs "
    "as Points, each route a LineString from its depot back to it (a "
    "MultiLineString when cut at the antimeridian), each no-fly zone a "
    "Polygon or MultiPolygon; properties.kind says which",
    "required": ["type", "features"],
    "properties": {
        "type": {"const": "FeatureCollection"},
        "bbox": {
            "type": "array",
            "items": {"type": "number"},
            "minItems": 4,
            "maxItems": 4,
            "description": "[west, south, east, north]; west > east across the antimeridian",
        },
        "features": {
            "type": "array",
            "items": {
                "type": "object",
                "required": ["type", "geometry", "properties"],
                "properties": {
                    "type": {"const": "Feature"},
                    "id": {"type": "string", "description": "kind/id, e.g. hover_point/3"},
                    "geometry": {
                        "anyOf": [
                            {
                                "type": "object",
                                "required": ["type", "coordinates"],
                                "properties": {
                                    "type": {
                                        "enum": [
                                            "Point",
                                            "LineString",
                                            "MultiLineString",
                                            "Polygon",
                                            "MultiPolygon",
                                        ]
                                    },
                                    "coordinates": {"type": "array"},
                                },
                            },
                            {"type": "null"},
                        ]
                    },
                    "properties": {"anyOf": _properties_schema()},
                },
            },
        },
    },
}
GEOJSON_CONTENT = {GEOJSON: {"schema": GEOJSON_SCHEMA}}
VARY = {
    "Vary": {
        "description": "Accept: the answer depends on it (JSON or GeoJSON)",
        "schema": {"type": "string"},
    }
}
