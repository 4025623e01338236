"""POST /v1/geojson: a plan as GeoJSON, for a plan the client holds (the operator's view
exports a dropped or posted plan with it)."""

from __future__ import annotations

import asyncio

from fastapi import APIRouter, Request, Response
from pydantic import BaseModel, ConfigDict, Field

from ...schema.plan import Plan
from ..deps import CallerDep
from ..geo import GEOJSON_CONTENT, geojson_response
from ..problems import Problem
from .missions import REF, strict_body

router = APIRouter(tags=["missions"])


class GeojsonRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")

    plan: Plan = Field(description="a plan as POST /v1/plan or a job gives it, with lat/lon")


@router.post(
    "/geojson",
    response_class=Response,
    openapi_extra={
        "requestBody": {
            "required": True,
            "content": {
                "application/json": {"schema": {"$ref": REF.format(model="GeojsonRequest")}}
            },
        }
    },
    responses={
        200: {
            "description": "the plan as a FeatureCollection (RFC 7946), "
            "as a fast plan or a job gives it",
            "content": GEOJSON_CONTENT,
        },
        401: {"model": Problem},
        413: {"model": Problem},
        422: {
            "model": Problem,
            "description": "the body is not valid "
            "(invalid_layout) or the plan has no lat/lon (not_geographic)",
        },
        429: {"model": Problem},
        503: {"model": Problem},
    },
)
async def post_geojson(request: Request, caller: CallerDep) -> Response:
    """A plan's depots, hover points, IoTDs, routes and no-fly zones as GeoJSON, the same
    FeatureCollection `Accept: application/geo+json` gives on POST /v1/plan and jobs. The
    plan must have lat/lon (a layout in lat/lon, or with `origin`)."""
    loop = asyncio.get_running_loop()
    req = await loop.run_in_executor(None, strict_body, GeojsonRequest, await request.body())
    return await loop.run_in_executor(None, geojson_response, req.plan, "plan.")


# the body's schema, for the OpenAPI components (the plan's are there already)
BODY_SCHEMAS = {
    "GeojsonRequest": {
        k: v for k, v in GeojsonRequest.model_json_schema(ref_template=REF).items() if k != "$defs"
    }
}
