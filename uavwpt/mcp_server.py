"""The MCP server `uavwpt mcp` serves: the API's own operations (plan, replan, mission,
evaluate), each tool's input one of the API's request bodies and its structured output the
API's response body, beside the planning core's tools (solvers/agentic/tools.py).

The operations run the same functions as the API's routes: a plan is POST /v1/plan's fast
plan (its checks, its planner, its time limit), a mission POST /v1/missions's file. Bad
input is a tool error naming each bad field as the API's 422 does."""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any

from fastapi.exceptions import RequestValidationError
from mcp.server import MCPServer
from mcp.server.mcpserver.exceptions import ToolError
from mcp.server.mcpserver.tools import Tool
from mcp.server.mcpserver.utilities.func_metadata import FuncMetadata
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from .outputs.unfit import UnfitPlan
from .recount import recount
from .schema.errors import FieldError, InvalidInput, field_errors
from .schema.params import J_PER_WH
from .schema.plan import Plan
from .schema.request import LayoutRequest, error_code, parse_layout
from .service.app import load_models
from .service.deps import PlanningResources
from .service.fast import check_fast_budget, fast_limit_s, limits, plan_fast
from .service.mode import choose_mode
from .service.problems import BAD_INPUT, Refused
from .service.routes.missions import MissionRequest, error_under, render, strict_body
from .service.settings import Settings, get_settings
from .solvers.agentic.tools import CORE_INSTRUCTIONS, build_server
from .solvers.planners import NoPlanner
from .solvers.prepare import prepare

INSTRUCTIONS = (
    "uavwpt plans UAV wireless-power-transfer and data-collection missions. The API's "
    "operations, with its request and response bodies: plan (the body of POST /v1/plan, "
    "planned in fast mode), replan (the same body with previous_plan and fleet_state), "
    "mission (the body of POST /v1/missions: a route as a MAVLink mission file) and "
    "evaluate (a plan recounted against its request). " + CORE_INSTRUCTIONS
)


class EvaluateRequest(BaseModel):
    """A plan and the request it was made for."""

    model_config = ConfigDict(extra="forbid")

    layout: LayoutRequest = Field(
        description="the body the plan was made for (a re-plan's with its previous_plan "
        "and fleet_state)"
    )
    plan: Plan = Field(description="a plan as POST /v1/plan, a job or the plan tool gives it")


class PlanCheck(BaseModel):
    """A plan recounted from its JSON and its request alone (uavwpt/recount.py, no code
    shared with the planner): every IoTD served once with its data uploaded, each hover
    point's energy, each route within its battery and storage and clear of the no-fly
    zones, its length, the fleet's counts and the sorties' clock."""

    feasible: bool = Field(description="no problem found")
    problems: list[str] = Field(description="every constraint the plan breaks, in words")
    total_length_m: float = Field(description="the routes' length, recounted")
    total_energy_wh: float = Field(description="the routes' energy from now on, recounted")


class MissionFile(BaseModel):
    """The file POST /v1/missions answers with."""

    file_name: str = Field(description="its Content-Disposition name: uav<N>.waypoints, ...")
    media_type: str = Field(description="text/plain (wpl, fence) or application/json (qgc)")
    content: str = Field(description="the file, byte for byte the API's response body")


BadInput = InvalidInput | UnfitPlan | NoPlanner | Refused  # what the API answers with a 422


def fields_error(code: str, errors: list[FieldError]) -> ToolError:
    """The API's 422 as a tool error: its code, then each bad field with what is wrong."""
    return ToolError(f"{code}: " + "; ".join(f"{e.loc}: {e.msg}" for e in errors))


def tool_error(exc: BadInput, under: str = "") -> ToolError:
    """A 422 the API's code raised, its fields named from the body's top (`under` put
    before them)."""
    return fields_error(exc.code, [FieldError(loc=under + e.loc, msg=e.msg) for e in exc.errors])


def layout_body(body: dict[str, Any]) -> LayoutRequest:
    """A POST /v1/plan body, validated as the API validates it (InvalidInput naming every
    bad field)."""
    return parse_layout(body)


def mission_body(body: dict[str, Any]) -> MissionRequest:
    """A POST /v1/missions body, validated strictly as the route does."""
    try:
        return strict_body(MissionRequest, json.dumps(body).encode())
    except RequestValidationError as exc:
        errors = [
            f
            for e in exc.errors()
            for f in field_errors(".".join(str(p) for p in e["loc"]) or "body", str(e["msg"]))
        ]
        raise fields_error(error_code([e.loc for e in errors]), errors) from None


def evaluate_body(body: dict[str, Any]) -> EvaluateRequest:
    """{layout, plan}, each bad field named from the body's top: the layout's own checks
    (a line per field) under `layout.`, as POST /v1/plan names them at its body's top."""
    try:
        return EvaluateRequest.model_validate(body)
    except ValidationError as exc:
        errors: list[FieldError] = []
        for e in exc.errors():
            if tuple(e["loc"]) == ("layout",):
                errors += [
                    FieldError(loc="layout" if f.loc == "body" else f"layout.{f.loc}", msg=f.msg)
                    for f in field_errors("body", e["msg"])
                ]
            else:
                errors += field_errors(".".join(str(p) for p in e["loc"]) or "body", e["msg"])
        raise fields_error("invalid_layout", errors) from None


def fast_plan(req: LayoutRequest, settings: Settings, resources: PlanningResources) -> Plan:
    """POST /v1/plan's 200 for this body: its checks, the mode it picks, fast mode's budget
    check and its planner and time limit. A body the API would queue as a quality job is
    refused, naming `mode`."""
    layout = prepare(req, limits(settings))
    choice = choose_mode(req, fast_limit_s(req, settings))
    if choice.mode != "fast":
        raise Refused(
            "mode",
            f"POST /v1/plan queues this body as a quality job ({choice.reason}); this tool "
            "plans in fast mode: give mode fast, or post it to the API for a job",
        )
    check_fast_budget(req, settings)
    return plan_fast(req, layout, choice, settings, resources)


def mission_file(req: MissionRequest) -> MissionFile:
    """POST /v1/missions's answer for this body, from the route's own rendering."""
    response = render(req)
    disposition = response.headers["content-disposition"]
    return MissionFile(
        file_name=disposition.partition("filename=")[2],
        media_type=response.media_type or "",
        content=bytes(response.body).decode(),
    )


def check_plan(req: EvaluateRequest) -> PlanCheck:
    """The recount of a plan against its request; a plan that names what neither it nor
    the request has (an IoTD, a hover point, a depot) is refused, naming the id."""
    try:
        rc = recount(
            json.loads(req.layout.model_dump_json()), json.loads(req.plan.model_dump_json())
        )
    except KeyError as exc:
        msg = f"names {exc.args[0]!r}, which neither the plan nor the layout has"
        raise fields_error("invalid_layout", [FieldError(loc="plan", msg=msg)]) from None
    return PlanCheck(
        feasible=rc.feasible,
        problems=rc.problems,
        total_length_m=rc.total_length_m,
        total_energy_wh=rc.total_energy_j / J_PER_WH,
    )


class BodyArguments(FuncMetadata):
    """A tool's arguments that are one API body: handed whole to the tool as `body` (the
    tool validates it as the API does), published as the body's JSON schema."""

    def validate_arguments(self, arguments_to_validate: dict[str, Any]) -> dict[str, Any]:
        return {"body": dict(arguments_to_validate)}


def body_tool(fn: Callable[[dict[str, Any]], BaseModel], name: str, schema: dict[str, Any]) -> Tool:
    """`fn` as the tool `name`: its input the body whose JSON schema is `schema`, its
    structured output what `fn` returns (the docstring is the tool's description)."""
    tool = Tool.from_function(fn, name=name)
    meta = tool.fn_metadata
    arguments = BodyArguments(
        arg_model=meta.arg_model,
        output_schema=meta.output_schema,
        output_model=meta.output_model,
        wrap_output=meta.wrap_output,
    )
    return tool.model_copy(update={"parameters": schema, "fn_metadata": arguments})


def replan_schema() -> dict[str, Any]:
    """The POST /v1/plan body's schema, `previous_plan` required."""
    schema = LayoutRequest.model_json_schema()
    schema["required"] = [*schema.get("required", []), "previous_plan"]
    return schema


class Operations:
    """The API's operations as MCP tools, planning with these settings and resources."""

    def __init__(self, settings: Settings, resources: PlanningResources) -> None:
        self.settings = settings
        self.resources = resources

    def plan(self, body: dict[str, Any]) -> Plan:
        """Plan a layout: the body of POST /v1/plan, the answer its 200 gives (the plan).
        Planned in fast mode, as the API plans a fast request: the body's method (the
        heuristic when none), its time limit (or the service's fast default) capped at
        UAVWPT_FAST_MAX_TIME_S, its seed. A body the API would queue as a quality job
        (mode quality; auto with time_limit_s >= 2 s or many hover points) is an error
        naming `mode`: give mode fast to plan it here. Bad input is an error naming each
        field, as the API's 422."""
        try:
            return fast_plan(layout_body(body), self.settings, self.resources)
        except BAD_INPUT as exc:
            raise tool_error(exc) from None

    def replan(self, body: dict[str, Any]) -> Plan:
        """Re-plan a mission in flight: the body of POST /v1/plan with `previous_plan` (the
        plan being flown, as this service returned it) and `fleet_state` (one entry per
        started route: flying at a position with the battery and data left and the hover
        points done, landed, or lost), the layout as it is now (IoTDs gone or new). The
        re-plan as the API's 200 gives it, in fast mode: routes that go on keep their
        `uav`, `changes` says what moved and why. Bad input is an error naming the field
        (previous_plan.routes.0.uav_type, fleet_state.2.route, ...)."""
        try:
            req = layout_body(body)
            if req.previous_plan is None:
                msg = "a re-plan needs the plan being flown; plan a new layout with plan"
                raise fields_error("invalid_layout", [FieldError(loc="previous_plan", msg=msg)])
            return fast_plan(req, self.settings, self.resources)
        except BAD_INPUT as exc:
            raise tool_error(exc) from None

    def mission(self, body: dict[str, Any]) -> MissionFile:
        """One route of a plan as a MAVLink mission: the body of POST /v1/missions (`plan`
        with lat/lon, `uav` or `airframe` and `sortie`, `format` wpl, qgc or fence), the
        file its 200 answers with (its name, media type and content). wpl: a QGC WPL 110
        waypoint file; qgc: a QGroundControl .plan with the zones in its geoFence; fence:
        the zones as fence items. Home at the depot, take-off, a waypoint per hover point
        holding for its charge and collect time, return to launch. Errors name the field
        (plan.routes.0.steps.1, uav, ...) as the API's 422."""
        req = mission_body(body)
        try:
            return mission_file(req)
        except UnfitPlan as exc:  # NotGeographic, UnknownRoute, a route without hovers
            raise tool_error(exc, error_under(exc)) from None

    def evaluate(self, body: dict[str, Any]) -> PlanCheck:
        """Check a given plan against the request it was made for (`layout`: a POST
        /v1/plan body; `plan`: a plan as the API returns it), recounted independently of
        the planner: feasible or every constraint it breaks, and its length and energy."""
        return check_plan(evaluate_body(body))

    def tools(self) -> list[Tool]:
        """The four operations, each published with its body's JSON schema."""
        return [
            body_tool(self.plan, "plan", LayoutRequest.model_json_schema()),
            body_tool(self.replan, "replan", replan_schema()),
            body_tool(self.mission, "mission", MissionRequest.model_json_schema()),
            body_tool(self.evaluate, "evaluate", EvaluateRequest.model_json_schema()),
        ]


def planning_resources(settings: Settings) -> PlanningResources:
    """What the service plans fast requests with: its model registry and default SLM (no
    thread pool: a tool call plans on the MCP server's worker thread)."""
    registry, slm, registry_error = load_models(settings)
    return PlanningResources(None, slm, registry, registry_error)


def build_full_server(settings: Settings | None = None) -> MCPServer:
    """The API's operations and the planning core's tools, with the service's settings
    (UAVWPT_*) unless given."""
    settings = settings or get_settings()
    tools = Operations(settings, planning_resources(settings)).tools()
    return build_server(tools, INSTRUCTIONS)
