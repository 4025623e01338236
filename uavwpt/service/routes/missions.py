"""POST /v1/missions: one route of a plan as a MAVLink mission file (QGC WPL 110 or a
QGroundControl .plan), or the plan's geofence as a QGC WPL 110 file."""

from __future__ import annotations

import asyncio
from typing import Annotated, Any, Literal, TypeVar

from fastapi import APIRouter, Request, Response
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from ...outputs.mission import UnknownRoute, fence_wpl, mission_qgc, mission_wpl, route_of
from ...outputs.qgc_plan import QgcPlan
from ...outputs.sortie_route import UnknownSortie, uav_of_sortie
from ...outputs.unfit import UnfitPlan
from ...schema.plan import Plan
from ...schema.request import Integer
from ..deps import CallerDep
from ..geo import plan_problem
from ..problems import Problem

router = APIRouter(tags=["missions"])

Body = TypeVar("Body", bound=BaseModel)
MissionFormat = Literal["wpl", "qgc", "fence"]
FILE_NAMES = {
    "wpl": "uav{uav}.waypoints",
    "qgc": "uav{uav}.plan",
    "fence": "uav{uav}.fence.waypoints",
}


class MissionRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")

    plan: Plan = Field(description="a plan as POST /v1/plan or a job gives it, with lat/lon")
    uav: Integer | None = Field(
        None, description="the `uav` of the route to fly (or give `airframe` and `sortie`)"
    )
    format: MissionFormat = Field(
        "wpl",
        description="wpl: a QGC WPL 110 waypoint file "
        "(text/plain); qgc: a QGroundControl .plan (JSON), the "
        "no-fly zones that apply in its geoFence; fence: those "
        "zones as a QGC WPL 110 file of fence items "
        "(MAV_CMD_NAV_FENCE_POLYGON_VERTEX_EXCLUSION, text/plain; "
        "no items without zones)",
    )
    airframe: Annotated[str, Field(max_length=200)] | None = Field(
        None,
        description="instead of `uav`: the airframe flying the route "
        "(routes[].airframe), with `sortie`",
    )
    sortie: Integer = Field(1, ge=1, description="with `airframe`: its sortie, 1, 2, ...")

    @model_validator(mode="after")
    def _one_route(self) -> MissionRequest:
        if (self.uav is None) == (self.airframe is None):
            raise ValueError("give uav, or airframe (and sortie)")
        return self

    def flown_uav(self) -> int:
        """The uav of the route asked for (UnknownSortie when no route is that sortie)."""
        if self.uav is not None:
            return self.uav
        assert self.airframe is not None
        return uav_of_sortie(self.plan, self.airframe, self.sortie)


REF = "#/components/schemas/{model}"


def _body_schema() -> dict[str, Any]:
    """MissionRequest's schema, for the OpenAPI components (the plan's are there already),
    with what the handler needs of any plan stated: a route at least (the one `uav`
    flies). The rest depends on that route (its start and hover steps in lat/lon) and is
    a 422 that JSON Schema cannot state."""
    schema = {
        k: v for k, v in MissionRequest.model_json_schema(ref_template=REF).items() if k != "$defs"
    }
    plan = schema["properties"]["plan"]
    schema["properties"]["plan"] = {
        "allOf": [{"$ref": plan["$ref"]}, {"properties": {"routes": {"minItems": 1}}}],
        "description": plan["description"] + "; a route flown by `uav`, its start and "
        "hover steps with lat/lon (format fence: the zones' lat/lon)",
    }
    return schema


BODY_SCHEMAS = {"MissionRequest": _body_schema()}
DISPOSITION = {
    "Content-Disposition": {
        "description": "attachment; filename=uav<N>.waypoints, "
        "uav<N>.plan or uav<N>.fence.waypoints",
        "schema": {"type": "string"},
    }
}
WPL_EXAMPLE = (
    "QGC WPL 110\n"
    "0\t1\t0\t16\t0.000000\t0\t0\t0\t48.10000000\t11.50000000\t0.000\t1\n"
    "1\t0\t3\t22\t0.000000\t0\t0\t0\t48.10000000\t11.50000000\t20.000\t1\n"
    "2\t0\t3\t16\t7.172115\t0\t0\t0\t48.10003590\t11.50406144\t20.000\t1\n"
    "3\t0\t2\t20\t0.000000\t0\t0\t0\t0.00000000\t0.00000000\t0.000\t1\n"
)


def strict_body(model: type[Body], raw: bytes) -> Body:
    """The body, validated strictly as its schema says (a number sent as a string is an
    error), as a RequestValidationError otherwise."""
    try:
        return model.model_validate_json(raw or b"null", strict=True)
    except ValidationError as exc:
        raise RequestValidationError(exc.errors(include_url=False)) from None


def render(req: MissionRequest) -> Response:
    """The mission file, as an attachment."""
    uav = req.flown_uav()
    headers = {
        "Content-Disposition": f"attachment; filename={FILE_NAMES[req.format].format(uav=uav)}"
    }
    if req.format == "qgc":
        return JSONResponse(mission_qgc(req.plan, uav), headers=headers)
    if req.format == "fence":
        route_of(req.plan, uav)  # the same plan-wide fence for every route it has
        return Response(fence_wpl(req.plan), media_type="text/plain", headers=headers)
    return Response(mission_wpl(req.plan, uav), media_type="text/plain", headers=headers)


def error_under(exc: UnfitPlan) -> str:
    """Where the fields a mission's error names sit in its body: a route the plan lacks is
    the body's own `uav` (or `airframe`, `sortie`); anything else is in `plan`."""
    return "" if isinstance(exc, UnknownRoute | UnknownSortie) else "plan."


@router.post(
    "/missions",
    response_class=Response,
    openapi_extra={
        "requestBody": {
            "required": True,
            "content": {
                "application/json": {"schema": {"$ref": REF.format(model="MissionRequest")}}
            },
        }
    },
    responses={
        200: {
            "model": QgcPlan,
            "headers": DISPOSITION,
            "description": "the mission file: format wpl (and fence) as "
            "text/plain, qgc as application/json",
            "content": {"text/plain": {"schema": {"type": "string"}, "example": WPL_EXAMPLE}},
        },
        401: {"model": Problem},
        413: {"model": Problem},
        422: {
            "model": Problem,
            "description": "the body is not valid "
            "(invalid_layout), the plan has no lat/lon (not_geographic), "
            "or no route is flown by `uav` or is that sortie of "
            "`airframe` (unknown_route)",
        },
        429: {"model": Problem},
        503: {"model": Problem},
    },
)
async def post_mission(request: Request, caller: CallerDep) -> Response:
    """A route of a plan as a mission: home at its depot, take-off to the hover altitude,
    a waypoint per hover point holding for its charge and collect time (and one at each
    bend round a no-fly zone), return to launch; or, format fence, the zones that apply
    as a geofence. The plan must have lat/lon (a layout in lat/lon, or with `origin`)."""
    loop = asyncio.get_running_loop()
    # the key is checked (CallerDep) before the body is read and parsed
    req = await loop.run_in_executor(None, strict_body, MissionRequest, await request.body())
    try:
        return await loop.run_in_executor(None, render, req)
    except UnfitPlan as exc:  # NotGeographic, UnknownRoute, a route without hovers
        return plan_problem(exc, error_under(exc))
